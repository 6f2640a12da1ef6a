"""Where imagined trajectories end, argmax against peak, on a saved cril run (its last checkpoint), beside the real
demonstrations: `python experiments/replay/probes/stop.py RUN_DIR [N]` prints stop rate, lengths and action shares."""
import json, shutil, sys, tempfile
from pathlib import Path
import numpy as np, torch
from omegaconf import OmegaConf
torch.set_num_threads(1)
from crilx.run import build_parts, expert_versions
from crilx.replay.cril import imagine
from crilx.sim.actions import STOP, NUM_ACTIONS

src = Path(sys.argv[1]); n = int(sys.argv[2]) if len(sys.argv) > 2 else 40
# each command's Hydra record lies in .hydra/<time>/ (older runs: .hydra/ itself); the latest is the run's config
cfg = OmegaConf.load((sorted((src / ".hydra").glob("*/config.yaml")) or [src / ".hydra" / "config.yaml"])[-1])
cfg.replay.imagine_end = "argmax"
tmp = Path(tempfile.mkdtemp()); shutil.copytree(src / "checkpoints", tmp / "checkpoints")
# checkpoints carry the digest of the run's config (without imagine_end)
saved_digest = torch.load(sorted((tmp / "checkpoints").glob("stage*.pt"))[-1], weights_only=False, map_location="cpu")["config_digest"]
parts = build_parts(cfg, tmp, saved_digest, expert_versions(cfg))
strat, policy = parts.strategy, parts.trainer.policy
out = {}
for task in sorted(strat.caps):
    real = parts.stream.heldout(task, "diagnostics")
    ends = real.episode_ends
    torch.manual_seed(0)
    first = strat.generator.sample(n, task)
    cap = strat.caps[task]
    lengths_real = parts.stream.lengths(task)
    row = {"cap": cap, "real_lengths": None if lengths_real is None else [int(lengths_real.min()), float(lengths_real.mean()), int(lengths_real.max())]}
    for end in ("argmax", "peak"):
        eps = imagine(first, task, policy, strat.predictor, cap, parts.device, end, int(lengths_real.min()) if lengths_real is not None else 1)
        L = np.array([len(a) for _, a in eps]); acts = np.concatenate([a for _, a in eps])
        hist = np.bincount(acts, minlength=NUM_ACTIONS) / len(acts)
        row[end] = {"stop_rate": float(np.mean([a[-1] == STOP for _, a in eps])), "length": [int(L.min()), float(L.mean()), int(L.max())],
                    "hist": hist.round(3).tolist()}
    ra = np.asarray(real.actions); row["real_hist"] = (np.bincount(ra, minlength=NUM_ACTIONS) / len(ra)).round(3).tolist()
    out[parts.tasks[task]] = row
print(json.dumps(out, indent=1))
