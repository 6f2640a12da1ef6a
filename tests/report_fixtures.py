"""Synthetic results.json sweeps for the report tests, with numbers small enough to check by hand."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np
from matplotlib.image import imsave

from crilx.io import atomic_write_json

TASKS = ["reach-v3", "button-press-v3", "drawer-open-v3"]
STEPS_PER_TASK = 100
EVALS_PER_TASK = 5
EXPERT = [1.0, 0.9, 0.95]

# accuracy R per (method, seed); success is half of it, so success checks stay hand-computable
ACCURACY: dict[tuple[str, int], list[list[float]]] = {
    ("finetune", 1): [[0.9], [0.3, 0.8], [0.1, 0.2, 0.9]],
    ("finetune", 2): [[0.8], [0.2, 0.9], [0.0, 0.3, 0.7]],
    ("cril", 1): [[0.9], [0.8, 0.9], [0.7, 0.8, 0.9]],
    ("cril", 2): [[0.9], [0.7, 0.8], [0.7, 0.7, 0.8]],
    ("rehearsal", 1): [[0.9], [0.9, 0.9], [0.9, 0.9, 0.9]],
    ("rehearsal", 2): [[1.0], [0.9, 1.0], [0.9, 0.9, 1.0]],
}
JOINT = [1.0, 1.0, 0.8]
PARTIAL = ("cril", 3, [[0.9], [0.6, 0.9]])


def lower_triangular(rows: list[list[float]], n: int) -> list[list[float | None]]:
    return [list(r) + [None] * (n - len(r)) for r in rows]


def continual_curve(rows: list[list[float]]) -> list[dict[str, Any]]:
    """Evaluations during each task: old tasks drift from their previous row, the new one rises from chance."""
    curve = []
    for t, row in enumerate(rows):
        prev = rows[t - 1] if t else []
        for k in range(EVALS_PER_TASK):
            frac = (k + 1) / EVALS_PER_TASK
            start = [*prev, 1 / 7]
            per_task = [start[j] + (row[j] - start[j]) * frac for j in range(t + 1)]
            curve.append(
                {
                    "step": t * STEPS_PER_TASK + k * STEPS_PER_TASK // EVALS_PER_TASK,
                    "task": t,
                    "accuracy": sum(per_task) / len(per_task),
                    "per_task": per_task + [None] * (len(TASKS) - t - 1),
                }
            )
    return curve


EPISODES = 10  # closed-loop episodes per task after the last stage in the fixtures


def rollouts(success_rows: list[list[float | None]]) -> list[dict[str, Any]]:
    """Episodes behind each row of S: round(10 x rate) successes, the rest stop early, then hit the cap."""
    out = []
    for stage, row in enumerate(success_rows):
        episodes = {}
        for j, v in enumerate(row):
            if v is None:
                continue
            k = round(EPISODES * v)
            ends = ["success"] * k + ["stop"] * ((EPISODES - k) // 2)
            ends += ["cap"] * (EPISODES - len(ends))
            episodes[str(j)] = {"end": ends, "length": [20 if e == "success" else 80 for e in ends]}
        out.append({"stage": stage, "episodes": episodes})
    return out


def spent(method: str, seed: int, stages: int) -> dict[str, Any]:
    gen = {"generator": {"updates": 200 * (stages - 1), "samples": 6400 * (stages - 1), "seconds": 1.0}}
    return {"policy_updates": 400 * len(TASKS), "policy_samples": 12800 * len(TASKS),
            "models": gen if method in ("cril", "dgr", "tdgr") else {}, "replay_frames": 0,
            "replay_frames_per_task_mean": 900.0 if method != "finetune" else 0.0,
            "wall_seconds": 60.0 * seed, "stages": []}


def results(method: str, seed: int, rows: list[list[float]], *, success: bool = True, **extra: Any) -> dict[str, Any]:
    n = len(TASKS)
    acc = lower_triangular(rows, n)
    s_rows = [[None if v is None else v / 2 for v in r] for r in acc]
    data: dict[str, Any] = {
        "method": method,
        "seed": seed,
        "sweep": "fixture",
        "tasks": TASKS,
        "accuracy": acc,
        "success": s_rows if success else None,
        "rollouts": rollouts(s_rows) if success else [],
        "spent": spent(method, seed, len(rows)),
        "expert_success": EXPERT,
        "curve": continual_curve(rows),
        "task_boundaries": [t * STEPS_PER_TASK for t in range(n)],
        "offline": False,
        "status": "complete" if len(rows) == n else "partial",
        "timings": {"total_s": 1.0},
        "memory_bytes": 1000 * seed,
        "config": {"method": method},
        "versions": {"crilx": "0.1.0"},
    }
    if seed == 1:  # seed 2 stands for a run from before results kept the machine
        data["machine"] = {"cpu": "Fixture CPU", "cores": 2, "isa": ["avx2"]}
    data.update(extra)
    return data


def joint_results(seed: int = 1) -> dict[str, Any]:
    curve = [
        {"step": s, "task": len(TASKS) - 1, "accuracy": min(0.93, 0.2 + s / 300), "per_task": [None] * len(TASKS)}
        for s in range(0, 301, 50)
    ]
    return results(
        "joint", seed, [JOINT], offline=True, status="complete", accuracy=[JOINT], success=[[v / 2 for v in JOINT]],
        curve=curve, task_boundaries=[0], rollouts=rollouts([[v / 2 for v in JOINT]]),
    )  # fmt: skip


def write_run(root: Path, data: dict[str, Any], folder: str | None = None) -> Path:
    run_dir = root / (folder or f"{data['method']}/seed={data['seed']}")
    atomic_write_json(run_dir / "results.json", data)
    return run_dir


def write_replay(run_dir: Path, task: int, kinds: tuple[str, ...] = ("first_frames", "trajectories")) -> None:
    """Coloured tiles standing in for generated frames: a grid of first frames, strips of trajectories."""
    rng = np.random.default_rng(task)
    for kind in kinds:
        rows, cols = (task - 1, 6) if kind == "first_frames" else (2 * (task - 1), 10)
        tiles = rng.uniform(0.2, 1.0, size=(rows, cols, 1, 1, 3)) * np.ones((1, 1, 32, 32, 1))
        tiles[..., :2, :, :] = 1.0
        tiles[..., :, :2, :] = 1.0
        image = tiles.transpose(0, 2, 1, 3, 4).reshape(rows * 32, cols * 32, 3)
        path = run_dir / "replay" / f"task{task}" / f"{kind}.png"
        path.parent.mkdir(parents=True, exist_ok=True)
        imsave(path, image)


def build_sweep(root: Path, *, joint: bool = True, partial: bool = True, success: bool = True) -> Path:
    """3 methods x 2 seeds, an offline joint run, a partial cril run; cril has replay diagnostics.

    One run sits in a folder whose name says nothing, to prove runs are grouped by their keys.
    """
    for (method, seed), rows in ACCURACY.items():
        folder = "misc/run-7" if (method, seed) == ("finetune", 2) else None
        run_dir = write_run(root, results(method, seed, rows, success=success), folder)
        if method == "cril":
            write_replay(run_dir, 2, ("first_frames",))
            write_replay(run_dir, 3)
    if joint:
        write_run(root, joint_results() if success else {**joint_results(), "success": None})
    if partial:
        method, seed, rows = PARTIAL
        write_run(root, results(method, seed, rows, success=success))
    return root
