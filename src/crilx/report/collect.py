"""Find the runs under a directory and load their results.json.

Runs are found by globbing, and grouped by the `method` and `seed` written inside each
file, so that a sweep reorganised on disk (or several sweeps in one folder) still reports
correctly. A file that does not parse is skipped with its reason, never fatal.
"""

from __future__ import annotations

import json
import math
import re
from collections.abc import Iterable, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

RESULTS_NAME = "results.json"

# The paper's Table I order (cril_vae beside cril); methods not listed follow alphabetically.
METHOD_ORDER: tuple[str, ...] = ("finetune", "dgr", "tdgr", "cril", "cril_vae", "rehearsal", "joint")

Row = tuple[float | None, ...]


class ResultsError(ValueError):
    """A results.json that cannot be used; the message is one line."""


@dataclass(frozen=True)
class CurvePoint:
    step: int
    task: int
    accuracy: float | None
    per_task: Row


@dataclass(frozen=True)
class Run:
    """One run's results; `accuracy` and `success` are R matrices (offline: one row of all tasks)."""

    path: Path
    method: str
    seed: int
    sweep: str
    tasks: tuple[str, ...]
    accuracy: tuple[Row, ...]
    success: tuple[Row, ...] | None
    expert_success: Row | None
    curve: tuple[CurvePoint, ...]
    task_boundaries: tuple[int, ...]
    offline: bool
    status: str
    memory_bytes: int | None
    final_episodes: dict[int, tuple[tuple[str, ...], tuple[int, ...]]] | None = None
    """after the last stage, per task index: every evaluation episode's end reason and length"""
    spent: dict[str, Any] | None = None
    """what the run consumed (policy and model updates, samples, replayed frames, wall seconds)"""
    eval_seconds: float | None = None
    """wall seconds spent evaluating: accuracy rows, rollouts and the forgetting curve's points"""
    memory_by_stage: tuple[int, ...] = ()
    """bytes the method keeps after each task"""
    fidelity: tuple[tuple[int, dict[int, dict[str, float | None]]], ...] = ()
    """per stage (0-based) with replay: per earlier task, the replay-fidelity figures"""
    demonstrations: dict[int, dict[str, Any]] | None = None
    """per task index: a few numbers of its training demonstrations (episodes, length mean/min/max, actions)"""
    train_episodes: int | None = None
    """training demonstrations per task, from the run's config"""
    cpu: str | None = None
    """the CPU model the run was measured on (results.json's machine; None in records made before it was kept)"""

    @property
    def directory(self) -> Path:
        return self.path.parent

    @property
    def label(self) -> str:
        return f"{self.method} seed={self.seed}"

    @property
    def rows(self) -> int:
        return len(self.accuracy)

    @property
    def complete(self) -> bool:
        """Trust the status only when the rows agree: a crashed writer may leave 'complete'."""
        return self.status == "complete" and (self.offline or self.rows >= len(self.tasks))

    def matrix(self, metric: str) -> tuple[Row, ...] | None:
        return self.accuracy if metric == "accuracy" else self.success


@dataclass(frozen=True)
class ReplayImage:
    """A replay diagnostic; `task` is the 1-based task about to be trained when it was drawn."""

    task: int
    path: Path
    kind: str  # "trajectories" or "first_frames"


@dataclass(frozen=True)
class Collection:
    runs: tuple[Run, ...]
    skipped: tuple[tuple[Path, str], ...]
    duplicates: tuple[tuple[Path, Path], ...]  # (dropped, kept)


def find_results(root: Path) -> list[Path]:
    return sorted(p for p in Path(root).glob(f"**/{RESULTS_NAME}") if p.is_file())


def load_run(path: Path) -> Run:
    try:
        data = json.loads(Path(path).read_text())
    except (OSError, UnicodeDecodeError, json.JSONDecodeError) as e:
        raise ResultsError(f"does not parse: {_one_line(e)}") from None
    if not isinstance(data, dict):
        raise ResultsError("is not a JSON object")
    try:
        return _run_from_dict(Path(path), data)
    except (KeyError, TypeError, ValueError) as e:
        raise ResultsError(f"malformed: {_one_line(e)}") from None


def collect(root: Path) -> Collection:
    """Load every run under root; keep one run per (method, seed), preferring complete and fuller."""
    runs: dict[tuple[str, int], Run] = {}
    skipped: list[tuple[Path, str]] = []
    duplicates: list[tuple[Path, Path]] = []
    for path in find_results(root):
        try:
            run = load_run(path)
        except ResultsError as e:
            skipped.append((path, str(e)))
            continue
        key = (run.method, run.seed)
        if key in runs:
            keep, drop = _better(runs[key], run)
            duplicates.append((drop.path, keep.path))
            runs[key] = keep
        else:
            runs[key] = run
    ordered = sorted(runs.values(), key=lambda r: (method_rank(r.method), r.seed))
    return Collection(tuple(ordered), tuple(skipped), tuple(duplicates))


def method_rank(name: str) -> tuple[int, str]:
    return (METHOD_ORDER.index(name), "") if name in METHOD_ORDER else (len(METHOD_ORDER), name)


def order_methods(names: Iterable[str]) -> list[str]:
    return sorted(set(names), key=method_rank)


def group_by_method(runs: Sequence[Run]) -> dict[str, list[Run]]:
    groups: dict[str, list[Run]] = {m: [] for m in order_methods(r.method for r in runs)}
    for run in sorted(runs, key=lambda r: r.seed):
        groups[run.method].append(run)
    return groups


def find_replay(run: Run) -> ReplayImage | None:
    """The latest task's replay diagnostic: whole trajectories if drawn, else first frames."""
    found: list[ReplayImage] = []
    for d in (run.directory / "replay").glob("task*"):
        m = re.fullmatch(r"task(\d+)", d.name)
        if not m or not d.is_dir():
            continue
        for kind in ("trajectories", "first_frames"):
            if (d / f"{kind}.png").is_file():
                found.append(ReplayImage(int(m.group(1)), d / f"{kind}.png", kind))
                break
    return max(found, key=lambda r: r.task, default=None)


def _run_from_dict(path: Path, d: dict[str, Any]) -> Run:
    tasks = tuple(str(t) for t in _list(d["tasks"], "tasks"))
    accuracy = _matrix(d["accuracy"], "accuracy")
    success = None if d.get("success") is None else _matrix(d["success"], "success")
    expert = d.get("expert_success")
    offline = bool(d.get("offline", False))
    status = d.get("status") or ("complete" if offline or len(accuracy) >= len(tasks) else "partial")
    memory = d.get("memory_bytes")
    return Run(
        path=path,
        method=_str(d["method"], "method"),
        seed=_int(d["seed"], "seed"),
        sweep=str(d.get("sweep") or ""),
        tasks=tasks,
        accuracy=accuracy,
        success=success,
        expert_success=None if expert is None else _row(expert, "expert_success"),
        curve=tuple(_curve_point(p) for p in _list(d.get("curve") or [], "curve")),
        task_boundaries=tuple(_int(b, "task_boundaries") for b in _list(d.get("task_boundaries") or [], "")),
        offline=offline,
        status=str(status),
        memory_bytes=None if memory is None else _int(memory, "memory_bytes"),
        final_episodes=_final_episodes(d.get("rollouts")),
        spent=d.get("spent") if isinstance(d.get("spent"), dict) else None,
        fidelity=_fidelity(d.get("replay_stats")),
        eval_seconds=_eval_seconds(d.get("timings")),
        cpu=str(d["machine"]["cpu"]) if isinstance(d.get("machine"), dict) and d["machine"].get("cpu") else None,
        memory_by_stage=tuple(int(s["memory_bytes"]) for s in (d.get("spent") or {}).get("stages", [])
                              if isinstance(s, dict) and "memory_bytes" in s),
        demonstrations={int(t): dict(v) for t, v in d["demonstrations"].items()} if d.get("demonstrations") else None,
        train_episodes=((d.get("config") or {}).get("data") or {}).get("train_episodes"),
    )


def _eval_seconds(timings: Any) -> float | None:
    if not isinstance(timings, dict) or "eval_success" not in timings:
        return None
    return sum(float(timings.get(k, 0.0)) for k in ("eval_success", "eval_accuracy", "eval_curve"))


def _fidelity(stats: Any) -> tuple[tuple[int, dict[int, dict[str, float | None]]], ...]:
    out = []
    for st in stats or []:
        if isinstance(st, dict) and st.get("fidelity"):
            out.append((_int(st["stage"], "replay_stats stage"),
                        {int(t): {k: _num(v) for k, v in f.items()} for t, f in st["fidelity"].items()}))
    return tuple(out)


def _final_episodes(rollouts: Any) -> dict[int, tuple[tuple[str, ...], tuple[int, ...]]] | None:
    if not rollouts:
        return None
    last = max(_list(rollouts, "rollouts"), key=lambda r: _int(r["stage"], "rollouts stage"))
    out = {}
    for task, ep in last["episodes"].items():
        ends = tuple(str(e) for e in _list(ep["end"], "rollouts end"))
        lengths = tuple(_int(n, "rollouts length") for n in _list(ep["length"], "rollouts length"))
        if len(ends) != len(lengths):
            raise ValueError("rollouts: end and length differ in count")
        out[int(task)] = (ends, lengths)
    return out


def _curve_point(p: Any) -> CurvePoint:
    if not isinstance(p, dict):
        raise TypeError("curve entries must be objects")
    return CurvePoint(
        step=_int(p["step"], "curve step"),
        task=_int(p.get("task", 0), "curve task"),
        accuracy=_num(p.get("accuracy")),
        per_task=_row(p.get("per_task") or [], "curve per_task"),
    )


def _matrix(v: Any, name: str) -> tuple[Row, ...]:
    return tuple(_row(r, name) for r in _list(v, name))


def _row(v: Any, name: str) -> Row:
    return tuple(_num(x) for x in _list(v, name))


def _num(x: Any) -> float | None:
    if x is None:
        return None
    if isinstance(x, bool) or not isinstance(x, int | float):
        raise TypeError(f"expected a number, got {x!r}")
    return float(x) if math.isfinite(x) else None


def _list(v: Any, name: str) -> list[Any]:
    if not isinstance(v, list):
        raise TypeError(f"'{name}' must be a list")
    return v


def _str(v: Any, name: str) -> str:
    if not isinstance(v, str) or not v:
        raise TypeError(f"'{name}' must be a non-empty string")
    return v


def _int(v: Any, name: str) -> int:
    if isinstance(v, bool) or not isinstance(v, int):
        raise TypeError(f"'{name}' must be an integer")
    return v


def _better(a: Run, b: Run) -> tuple[Run, Run]:
    """(kept, dropped): a complete run beats a partial one, then more rows, then the later path."""
    ka, kb = (a.complete, a.rows, str(a.path)), (b.complete, b.rows, str(b.path))
    return (a, b) if ka >= kb else (b, a)


def _one_line(e: BaseException) -> str:
    text = str(e) if not isinstance(e, KeyError) else f"missing key {e.args[0]!r}"
    return " ".join(text.split())
