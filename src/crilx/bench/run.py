"""Benchmarks: each figure is measured here, now, on this machine; ratios compare two figures of the same run.

Pipeline figures (training through the real data path) are set beside the model's
own forward+backward on tensors already in memory, so a ratio under 0.9 means the
data path, not the model, limits training. Run with `python -m crilx.bench`.
"""

from __future__ import annotations

import argparse
import json
import resource
import tempfile
import time
from collections.abc import Callable
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np
import torch
from torch.utils.flop_counter import FlopCounterMode

from crilx import machine
from crilx.io import atomic_write_json

if TYPE_CHECKING:
    from crilx.train.policy_trainer import PolicyTrainer


def _rate(n: float, fn: Callable[[], Any]) -> float:
    t = time.perf_counter()
    fn()
    return n / (time.perf_counter() - t)


class _TotalOnly:
    """Stands in for FlopCounterMode's per-module tracker, whose hooks make `autograd.grad` on a leaf input fail
    (pytorch/pytorch#131753; the critic's gradient penalty is one): only the total is counted here."""

    parents = frozenset({"Global"})

    def __enter__(self) -> _TotalOnly:
        return self

    def __exit__(self, *args: object) -> None:
        return None


def _flops(fn: Callable[[], Any]) -> int:
    """FLOPs of one call of fn as torch counts them (convs and matmuls, forward and backward)."""
    counter = FlopCounterMode(display=False)
    counter.mod_tracker = _TotalOnly()
    with counter:
        fn()
    return counter.get_total_flops()


def _fake(n: int, tasks: int = 2, seed: int = 0):
    from crilx.trajectories import Trajectories

    rng = np.random.default_rng(seed)
    frames = rng.integers(0, 255, (n, 64, 64, 3), dtype=np.uint8)
    per = n // (tasks * 5)
    ends = np.arange(per, n + 1, per)[: tasks * 5]
    ends[-1] = n
    return Trajectories(frames, rng.integers(0, 7, n), ends.astype(np.int64), np.repeat(np.arange(tasks), 5))


def bench_collection(frames: int) -> dict[str, Any]:
    """Frames/s of `collect` (expert + physics + rendering + store, one worker) vs rendering alone.

    Physics alone is measured too: each frame costs 21 env steps (a move and 20 settle
    steps) that rendering-only does not pay, so render and physics together set the
    limit a collector can reach; both ratios are reported.
    """
    from crilx.data.collect import collect
    from crilx.data.store import DemoSpec, DemoStore
    from crilx.experts import make_expert
    from crilx.sim.env import DiscreteEnv, EnvSettings

    env = DiscreteEnv("reach-v3")
    env.reset(0)
    render_fps = _rate(frames, lambda: [env.render() for _ in range(frames)])
    env.close()
    physics = DiscreteEnv("reach-v3", render=False)
    rng = np.random.default_rng(0)
    physics.reset(0)
    moves = max(20, frames // 4)
    physics_fps = _rate(moves, lambda: [physics.step(int(a)) for a in rng.integers(1, 7, moves)])
    physics.close()
    with tempfile.TemporaryDirectory() as tmp:
        spec = DemoSpec("reach-v3", max(1, frames // 38), 123, EnvSettings(), make_expert("reach-v3").version)
        t = time.perf_counter()
        out = collect([spec], DemoStore(tmp), workers=1, progress=False)
        n = out["reach-v3"].num_frames
        collect_fps = n / (time.perf_counter() - t)
    limit = 1.0 / (1.0 / render_fps + 1.0 / physics_fps)
    return {"render_fps": render_fps, "physics_fps": physics_fps, "render_plus_physics_fps": limit,
            "collect_fps": collect_fps, "ratio": collect_fps / render_fps, "ratio_vs_simulator": collect_fps / limit,
            "note": "one worker; collect also steps the physics (21 env steps per frame) and builds the env once"}


def conv_limit(reps: int, device: torch.device, batch: int = 64) -> dict[str, Any]:
    """FLOP/s of a large conv's forward+backward in fp32, measured now: what this device reaches on conv work.

    Conv2d(64, 128, 3, padding=1) on (batch, 64, 32, 32) with the input's gradient too (an inner layer's
    backward); the training figures are set against it as a share of the machine's own limit.
    """
    conv = torch.nn.Conv2d(64, 128, 3, padding=1).to(device)
    x = torch.randn(batch, 64, 32, 32, device=device, requires_grad=True)

    def step() -> None:
        torch.autograd.grad(conv(x).sum(), [x, *conv.parameters()])

    flops = _flops(step)
    step()  # warm-up: kernel choice
    _sync(device)
    rate = _rate(reps, lambda: ([step() for _ in range(reps)], _sync(device)))
    return {"flop_s": rate * flops, "flops_per_step": flops, "reps": reps,
            "shape": f"Conv2d(64,128,3,padding=1) fwd+bwd on ({batch},64,32,32) float32"}


def _policy_model_step(trainer: PolicyTrainer, x: torch.Tensor, y: torch.Tensor) -> None:
    """One update of the trainer's policy on tensors already in memory, in the trainer's format and precision."""
    trainer.optimizer.zero_grad(set_to_none=True)
    trainer._loss(x, y).backward()
    trainer.optimizer.step()


def _policy_model_rate(trainer: PolicyTrainer, steps: int, batch: int, device: torch.device) -> float:
    x = torch.rand(batch, 3, 64, 64, device=device) * 2 - 1
    y = torch.randint(0, 7, (batch,), device=device)
    for _ in range(2):  # warm-up: kernel choice for this format and precision
        _policy_model_step(trainer, x, y)
    _sync(device)
    return _rate(steps * batch, lambda: ([_policy_model_step(trainer, x, y) for _ in range(steps)], _sync(device)))


def bench_policy(steps: int, batch: int, device: torch.device) -> dict[str, Any]:
    from crilx.models.policy import CNNPolicy
    from crilx.train.augment import AugmentConfig
    from crilx.train.policy_trainer import PolicyTrainer

    data = _fake(4000)
    trainer = PolicyTrainer(CNNPolicy(), 1e-3, AugmentConfig(), device, seed=0)
    trainer.fit(data, 3, batch)
    pipeline = _rate(steps * batch, lambda: trainer.fit(data, steps, batch))
    model = _policy_model_rate(trainer, steps, batch, device)
    x = torch.rand(batch, 3, 64, 64, device=device) * 2 - 1
    y = torch.randint(0, 7, (batch,), device=device)
    flops = _flops(lambda: _policy_model_step(trainer, x, y)) / batch
    return {"pipeline_samples_s": pipeline, "model_samples_s": model, "ratio": pipeline / model, "batch": batch,
            "flops_per_sample": flops}


def bench_policy_precision(steps: int, batch: int, device: torch.device) -> dict[str, Any]:
    """Model-only policy samples/s with PolicyTrainer's channels_last and bf16 settings, each beside fp32.

    bf16 is measured only where it is native (`native_bf16`): emulated, it is slower than fp32 and says nothing.
    """
    from crilx.models.policy import CNNPolicy
    from crilx.train.augment import AugmentConfig
    from crilx.train.policy_trainer import PolicyTrainer, native_bf16

    native = native_bf16(device)
    rows: dict[str, dict[str, Any]] = {}
    for name, channels_last, bf16 in (("fp32", False, False), ("channels_last", True, False),
                                      ("bf16", False, True), ("bf16_channels_last", True, True)):
        if bf16 and not native:
            rows[name] = {"skipped": "no native bf16 here (CPU flags lack amx_bf16 and avx512_bf16, or the GPU "
                                     "lacks bf16): autocast would emulate it"}
            continue
        torch.manual_seed(0)
        trainer = PolicyTrainer(CNNPolicy(), 1e-3, AugmentConfig(), device, seed=0,
                                channels_last=channels_last, bf16=bf16)
        rows[name] = {"model_samples_s": _policy_model_rate(trainer, steps, batch, device)}
    for row in rows.values():
        if "model_samples_s" in row:
            row["vs_fp32"] = row["model_samples_s"] / rows["fp32"]["model_samples_s"]
    return {"batch": batch, "steps": steps, "native_bf16": native, "rows": rows}


def bench_predictor(steps: int, batch: int, device: torch.device, width: int, name: str = "encdec") -> dict[str, Any]:
    from crilx.models.registry import PREDICTORS

    data = _fake(2000)
    pred = PREDICTORS.build(name, num_tasks=2, num_actions=7, device=device, seed=0, base_channels=width)
    pred.fit(data, 2, batch)
    pipeline = _rate(steps * batch, lambda: pred.fit(data, steps, batch))
    x = torch.rand(batch, 3, 64, 64, device=device) * 2 - 1
    a = torch.randint(0, 7, (batch,), device=device)
    t = torch.randint(0, 2, (batch,), device=device)

    def model_only() -> None:
        for _ in range(steps):
            pred.opt.zero_grad(set_to_none=True)
            torch.nn.functional.mse_loss(pred.net(x, a, t), x).backward()
            pred.opt.step()
        _sync(device)

    model = _rate(steps * batch, model_only)
    return {"pipeline_samples_s": pipeline, "model_samples_s": model, "ratio": pipeline / model, "batch": batch,
            "width": width}


def _gan_model_rate(gan: Any, steps: int, real: torch.Tensor, task: torch.Tensor, device: torch.device) -> float:
    """Critic samples/s of the critic/generator schedule on tensors already in memory."""

    def model_only() -> None:
        for i in range(steps):
            gan._critic_step(real, task)
            if (i + 1) % gan.n_critic == 0:
                gan._generator_step(task)
        _sync(device)

    gan._critic_step(real, task)  # warm-up: kernel choice for these shapes
    return _rate(steps * len(real), model_only)


def bench_wgangp(steps: int, batch: int, device: torch.device, width: int) -> dict[str, Any]:
    """Critic samples/s of `fit` vs the same critic/generator schedule on tensors already in memory, and the
    same schedule with the gradient penalty on a quarter of each batch (`gp_samples`, a speed setting)."""
    from crilx.models.registry import FRAME_GENERATORS

    data = _fake(2000)
    gan = FRAME_GENERATORS.build("wgangp", num_tasks=2, device=device, seed=0, base_channels=width)
    gan.fit(data.frames, data.frame_task(), 2, batch)
    pipeline = _rate(steps * batch, lambda: gan.fit(data.frames, data.frame_task(), steps, batch))
    real = torch.rand(batch, 3, 64, 64, device=device) * 2 - 1
    task = torch.randint(0, 2, (batch,), device=device)
    model = _gan_model_rate(gan, steps, real, task, device)
    quarter = max(1, batch // 4)
    subset = FRAME_GENERATORS.build("wgangp", num_tasks=2, device=device, seed=0, base_channels=width,
                                    gp_samples=quarter)
    gp_quarter = _gan_model_rate(subset, steps, real, task, device)
    critic = _flops(lambda: gan._critic_step(real, task))  # generator's fake, both critic passes, penalty's backward
    generator = _flops(lambda: gan._generator_step(task))
    return {"pipeline_samples_s": pipeline, "model_samples_s": model, "ratio": pipeline / model, "batch": batch,
            "width": width, "critic_step_flops_per_sample": critic / batch,
            "gp_samples": quarter, "gp_subset_samples_s": gp_quarter, "gp_subset_vs_full": gp_quarter / model,
            # the samples/s above pay for a generator step every n_critic critic steps: so do these FLOPs
            "flops_per_sample": (critic + generator / gan.n_critic) / batch}


def flops_figures(results: dict[str, Any], limit: dict[str, Any]) -> dict[str, Any]:
    """Achieved FLOP/s (samples/s x FLOPs/sample) of the policy and critic training, as shares of the conv limit."""
    out: dict[str, Any] = {"limit": limit}
    for key in ("policy", "wgangp_critic"):
        r = results[key]
        model, pipeline = r["model_samples_s"] * r["flops_per_sample"], r["pipeline_samples_s"] * r["flops_per_sample"]
        out[key] = {"flops_per_sample": r["flops_per_sample"], "model_flop_s": model, "pipeline_flop_s": pipeline,
                    "model_ratio": model / limit["flop_s"], "pipeline_ratio": pipeline / limit["flop_s"]}
    return out


def bench_cril_generation(n: int, cap: int, device: torch.device, width: int) -> dict[str, Any]:
    """Generated frames/s of CRIL's replay: generator first frames, then policy + predictor, batched."""
    from crilx.models.policy import CNNPolicy
    from crilx.models.registry import FRAME_GENERATORS, PREDICTORS
    from crilx.replay.cril import imagine

    gan = FRAME_GENERATORS.build("wgangp", num_tasks=2, device=device, seed=0, base_channels=width)
    pred = PREDICTORS.build("encdec", num_tasks=2, num_actions=7, device=device, seed=0, base_channels=width)
    policy = CNNPolicy().to(device)
    with torch.no_grad():
        policy.head[-1].bias.fill_(0.0)
        policy.head[-1].bias[1] = 10.0  # never stop: every trajectory runs to the cap
    t = time.perf_counter()
    episodes = imagine(gan.sample(n, 0), 0, policy, pred, cap, device)
    frames = sum(len(a) for _, a in episodes)
    return {"frames_s": frames / (time.perf_counter() - t), "trajectories": n, "cap": cap, "width": width}


def bench_rollouts(episodes: int, device: torch.device) -> dict[str, Any]:
    from crilx.eval.success import RolloutJob, eval_seeds, run_policy
    from crilx.models.policy import CNNPolicy
    from crilx.sim.actions import STOP
    from crilx.sim.env import DiscreteEnv

    class NeverStops(torch.nn.Module):
        """An untrained policy that cannot say stop, so every episode runs to the cap: the slow case."""

        def __init__(self) -> None:
            super().__init__()
            self.net = CNNPolicy()

        def forward(self, x: torch.Tensor) -> torch.Tensor:
            logits = self.net(x).clone()
            logits[:, STOP] = float("-inf")
            return logits

    env = DiscreteEnv("reach-v3")
    job = RolloutJob("reach-v3", eval_seeds(1000, "reach-v3", episodes), 80)
    policy = NeverStops().to(device)
    t = time.perf_counter()
    eps = run_policy(env, policy, device, job)
    seconds = time.perf_counter() - t
    moves = sum(e.length for e in eps)
    env.close()
    return {"episodes_s": episodes / seconds, "moves_s": moves / seconds, "mean_moves": moves / episodes,
            "note": "an untrained policy that never says stop: every episode runs to the 80-move cap"}


def paper_data_bytes(episodes: int) -> dict[str, Any]:
    """uint8 size of 10 tasks x 100 demonstrations, from expert episode lengths measured now (physics only)."""
    from crilx.data.collect import expert_report
    from crilx.experts import known_tasks

    rows = expert_report(known_tasks(), episodes, seed=0, workers=1)
    frames = sum(100 * row["mean_len"] for row in rows)
    return {"frames": frames, "bytes": frames * 64 * 64 * 3, "gib": frames * 64 * 64 * 3 / 2**30,
            "mean_len": {row["task"]: row["mean_len"] for row in rows}}


def sweep_figures(sweep: Path) -> list[dict[str, Any]]:
    """Wall time and peak memory of the runs of a finished sweep (one row per method, mean over seeds)."""
    rows: dict[str, list[dict]] = {}
    for p in sorted(sweep.rglob("results.json")):
        r = json.loads(p.read_text())
        if r.get("status") == "complete":
            rows.setdefault(r["method"], []).append(r)
    out = []
    for method, runs in rows.items():
        out.append({"method": method, "runs": len(runs),
                    "wall_s": float(np.mean([r["timings"]["total"] for r in runs])),
                    "peak_rss_gib": float(np.max([r.get("peak_rss_bytes", 0) for r in runs])) / 2**30})
    return out


def _sync(device: torch.device) -> None:
    if device.type == "cuda":
        torch.cuda.synchronize()


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(prog="python -m crilx.bench", description=__doc__)
    ap.add_argument("--out", default="bench.json")
    ap.add_argument("--device", default="auto")
    ap.add_argument("--threads", type=int, default=0)
    ap.add_argument("--sweep", default="multirun/quick", help="a finished sweep to read wall times and memory from")
    ap.add_argument("--scale", type=float, default=1.0, help="multiply the amount of work (0.2 for a quick look)")
    args = ap.parse_args(argv)
    if args.threads:
        torch.set_num_threads(args.threads)
    device = torch.device("cuda" if args.device == "auto" and torch.cuda.is_available() else
                          ("cpu" if args.device == "auto" else args.device))
    s = args.scale
    big = device.type == "cuda"
    k = lambda n: max(2, int(n * s))  # noqa: E731
    results: dict[str, Any] = {
        "machine": {"device": str(device), "gpu": torch.cuda.get_device_name() if big else None,
                    **machine.describe(), "threads": torch.get_num_threads(),
                    "torch": torch.__version__},
    }
    steps = [
        ("collection", lambda: bench_collection(k(400))),
        ("conv_limit", lambda: conv_limit(k(200 if big else 10), device)),
        ("policy", lambda: bench_policy(k(60 if big else 15), 1024 if big else 64, device)),
        ("policy_precision", lambda: bench_policy_precision(k(60 if big else 15), 1024 if big else 64, device)),
        ("predictor", lambda: bench_predictor(k(60 if big else 10), 256 if big else 64, device, 64)),
        ("predictor_unet", lambda: bench_predictor(k(60 if big else 10), 256 if big else 64, device, 64, "unet")),
        ("wgangp_critic", lambda: bench_wgangp(k(60 if big else 10), 64 if big else 32, device, 64)),
        ("cril_generation", lambda: bench_cril_generation(k(200 if big else 20), 40, device, 64)),
        ("rollouts", lambda: bench_rollouts(k(4), device)),
        ("paper_data", lambda: paper_data_bytes(k(3))),
    ]
    for name, fn in steps:
        print(f"measuring {name} ...", flush=True)
        results[name] = fn()
    results["flops"] = flops_figures(results, results.pop("conv_limit"))
    sweep = Path(args.sweep)
    results["quick_runs"] = sweep_figures(sweep) if sweep.is_dir() else []
    results["peak_rss_bytes"] = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss * 1024
    if big:
        results["peak_gpu_bytes"] = torch.cuda.max_memory_allocated()
    atomic_write_json(args.out, results)
    print(format_table(results))
    print(f"wrote {args.out}")
    return 0


def format_table(r: dict[str, Any]) -> str:
    m = r["machine"]
    cpu = f", CPU {m['cpu']} ({m['cores']} cores; {' '.join(m['isa']) or 'no AVX2'})" if m.get("cpu") else ""
    lines = [f"device: {m['device']}{' (' + m['gpu'] + ')' if m['gpu'] else ''}{cpu}, torch threads {m['threads']}", ""]
    lines.append(f"{'figure':<34}{'measured':>14}{'limit':>14}{'ratio':>8}  target")
    c = r["collection"]
    lines.append(f"{'collect frames/s vs render-only':<34}{c['collect_fps']:>14.1f}{c['render_fps']:>14.1f}"
                 f"{c['ratio']:>8.2f}  >= 0.9")
    lines.append(f"{'collect vs render+physics':<34}{c['collect_fps']:>14.1f}{c['render_plus_physics_fps']:>14.1f}"
                 f"{c['ratio_vs_simulator']:>8.2f}  (physics alone {c['physics_fps']:.0f} frames/s: it limits the first ratio)")
    for key, label in (("policy", "policy train samples/s"), ("predictor", "predictor train samples/s"),
                       ("predictor_unet", "U-Net predictor samples/s"), ("wgangp_critic", "WGAN-GP critic samples/s")):
        v = r[key]
        lines.append(f"{label + ' (b' + str(v['batch']) + ')':<34}{v['pipeline_samples_s']:>14.1f}"
                     f"{v['model_samples_s']:>14.1f}{v['ratio']:>8.2f}  >= 0.9")
    fl = r["flops"]
    lim = fl["limit"]["flop_s"]
    lines.append(f"{'conv limit GFLOP/s (fwd+bwd, fp32)':<34}{lim / 1e9:>14.1f}{'':>14}{'':>8}  "
                 f"{fl['limit']['shape']}")
    for key, label in (("policy", "policy"), ("wgangp_critic", "WGAN-GP critic")):
        f = fl[key]
        for kind in ("model", "pipeline"):
            lines.append(f"{label + ' ' + kind + ' GFLOP/s':<34}{f[kind + '_flop_s'] / 1e9:>14.1f}{lim / 1e9:>14.1f}"
                         f"{f[kind + '_ratio']:>8.2f}  ({f['flops_per_sample'] / 1e6:.0f} MFLOP/sample)")
    w = r["wgangp_critic"]
    if "gp_subset_samples_s" in w:
        lines.append(f"{'WGAN-GP critic, penalty on ' + str(w['gp_samples']):<34}{w['gp_subset_samples_s']:>14.1f}"
                     f"{w['model_samples_s']:>14.1f}{w['gp_subset_vs_full']:>8.2f}  model only vs the whole batch "
                     f"(generator.gp_samples={w['gp_samples']})")
    pp = r["policy_precision"]
    fp32 = pp["rows"]["fp32"]["model_samples_s"]
    names = {"fp32": "fp32", "channels_last": "channels-last", "bf16": "bf16", "bf16_channels_last": "bf16+ch-last"}
    for name, row in pp["rows"].items():
        label = f"policy samples/s {names[name]}"
        if "skipped" in row:
            lines.append(f"{label:<34}{'skipped':>14}{'':>14}{'':>8}  {row['skipped']}")
        else:
            lines.append(f"{label:<34}{row['model_samples_s']:>14.1f}{fp32:>14.1f}{row['vs_fp32']:>8.2f}"
                         f"  model only vs fp32 (b{pp['batch']}, native bf16: {pp['native_bf16']})")
    lines.append(f"{'CRIL replay frames/s':<34}{r['cril_generation']['frames_s']:>14.1f}")
    lines.append(f"{'closed-loop episodes/s (reach)':<34}{r['rollouts']['episodes_s']:>14.3f}"
                 f"   ({r['rollouts']['moves_s']:.1f} moves/s; rendering limits it)")
    pd = r["paper_data"]
    lines.append(f"{'paper data in memory (GiB)':<34}{pd['gib']:>14.2f}{'1.00':>14}{'':>8}  < 1 GiB")
    for q in r["quick_runs"]:
        lines.append(f"quick {q['method']:<10} wall {q['wall_s'] / 60:6.1f} min  peak RSS {q['peak_rss_gib']:.2f} GiB"
                     f"  ({q['runs']} runs)")
    if not r["quick_runs"]:
        lines.append("quick runs: none found (run `make sweep` first, then `make bench`)")
    return "\n".join(lines)
