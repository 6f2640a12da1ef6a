"""Run a saved cril run on from its first stage's checkpoint under settings that only act from the second stage on
(an end rule for imagined trajectories, a labeller): the stages after it as a fresh run of those settings would make
them, without spending again the stage every such run shares to the last digit.

    python experiments/replay/probes/continue_from.py RUN_DIR OUT_DIR [--as KEY=VALUE]... [KEY=VALUE ...]

The run's own overrides (its .hydra/overrides.yaml), with `--as` ones, must compose under this code to the config
digest its checkpoint was saved under: the proof that the checkpoint is of the run's config here. The KEY=VALUE
overrides then make the config the rest runs under; its checkpoints and results.json land in OUT_DIR, which names
the run it went on from (`continued_from`). The stage-0 figures, timings and data accesses in it are the run's own.
Where the new settings keep something each learned task (the leg cap's longest runs), what the first stage would
have kept is computed from that task's training demonstrations, outside the ledger (it read them in stage 0).
"""
import argparse
import shutil
from pathlib import Path

import torch
import yaml
from omegaconf import OmegaConf

from crilx.config import compose_config
from crilx.continual import Budget, LoopParts, run_continual
from crilx.io import atomic_write_json
from crilx.replay.cril import longest_runs
from crilx.run import build_parts, config_digest, expert_versions, results_of
from crilx.train.fit_cache import FitCache
from crilx.validate import validate

ap = argparse.ArgumentParser()
ap.add_argument("run", type=Path)
ap.add_argument("out", type=Path)
ap.add_argument("--as", dest="as_", action="append", default=[], metavar="KEY=VALUE")
ap.add_argument("overrides", nargs="*", metavar="KEY=VALUE")
args = ap.parse_intermixed_args()

hydra_dirs = sorted((args.run / ".hydra").glob("*/overrides.yaml")) or [args.run / ".hydra" / "overrides.yaml"]
own = [o for o in yaml.safe_load(hydra_dirs[-1].read_text()) if not o.startswith("out_root=")]
ckpt = sorted((args.run / "checkpoints").glob("stage1.*"))
torch_saved = torch.load(args.run / "checkpoints" / "stage1.pt", weights_only=False, map_location="cpu")
was = compose_config(own + args.as_ + [f"out_root={args.out.parent}"])
if config_digest(was) != torch_saved["config_digest"]:
    raise SystemExit(f"{args.run}: its overrides {own + args.as_} compose to digest {config_digest(was)} here, not "
                     f"the checkpoint's {torch_saved['config_digest']}")
cfg = compose_config(own + args.as_ + args.overrides + [f"out_root={args.out.parent}", "fit_cache=null"])
validate(cfg)
if (args.out / "results.json").exists():
    raise SystemExit(f"{args.out} holds results already")
(args.out / "checkpoints").mkdir(parents=True, exist_ok=True)
for p in ckpt:
    shutil.copy(p, args.out / "checkpoints" / p.name)
OmegaConf.save(cfg, args.out / "config.yaml")
digest = config_digest(cfg)
parts = build_parts(cfg, args.out, torch_saved["config_digest"], expert_versions(cfg))
strategy = parts.strategy
if getattr(strategy, "labeller", None) == "previous":
    strategy.learned = {}  # weights a `learned` run kept: this config keeps none
if getattr(strategy, "leg_cap", False):
    for task in strategy.caps:
        if task not in strategy.runs:
            own_demos = parts.stream._demos[task].select(parts.stream._splits[task][0])
            strategy.runs[task] = longest_runs(own_demos.actions, own_demos.episode_ends).tolist()
print(f"continuing {args.run} after stage {parts.state.stages_done} as {digest}; leg runs {getattr(strategy, 'runs', None)}")
loop = LoopParts(parts.tasks, parts.stream, parts.trainer, parts.strategy, parts.evaluator, parts.logger,
                 Budget(cfg.train.steps, cfg.train.epochs, cfg.train.batch_size, cfg.train.curve_every,
                        cfg.train.offline_mix),
                 parts.device, cfg.seed, args.out, progress=cfg.progress, fits=FitCache(None))
origin = {"run": str(args.run), "after_stage": parts.state.stages_done, "config_digest": torch_saved["config_digest"],
          "overrides": args.overrides}


def write(status: str) -> None:
    atomic_write_json(args.out / "results.json", {**results_of(cfg, parts, digest, status), "continued_from": origin})


try:
    run_continual(loop, parts.state, lambda st: (parts.workspace.save(args.out / "checkpoints", st.stages_done),
                                                 write("partial")))
    write("complete")
finally:
    parts.evaluator.close()
    parts.logger.finish()
