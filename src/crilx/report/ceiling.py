"""The imitation ceiling: per task, a policy trained on that task alone, read beside the scripted expert.

Every continual figure is bounded by how well one task can be imitated at all; this table says it per task and
per number of demonstrations, with the episode end reasons that say how the misses happen.
"""

from __future__ import annotations

from collections.abc import Iterable, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from crilx.report.collect import ResultsError, Run, find_results, load_run
from crilx.report.intervals import wilson
from crilx.report.paper import PAPER_TASKS

# the paper's demonstration lengths (frames), over its ten tasks
PAPER_LENGTHS = (23, 124)


class _Ends:
    """Success read off a cell's episode end reasons (`ends`), as Meta-World flagged each episode."""

    ends: tuple[str, ...]

    @property
    def successes(self) -> int:
        return self.ends.count("success")

    @property
    def success(self) -> float:
        return self.successes / len(self.ends) if self.ends else float("nan")


@dataclass(frozen=True)
class CeilingCell(_Ends):
    """One single-task run: `task`, trained on `demos` demonstrations (seed `seed`)."""

    task: str
    demos: int
    seed: int
    accuracy: float
    ends: tuple[str, ...]
    lengths: tuple[int, ...]
    expert: float | None
    demo_lengths: dict[str, float]
    epochs: float
    seconds: float


def cell_of(run: Run) -> CeilingCell:
    """A single-task run (one task, offline or not) read as a ceiling cell."""
    if len(run.tasks) != 1:
        raise ValueError(f"a ceiling run has one task; this one has {len(run.tasks)}")
    ends, lengths = (run.final_episodes or {}).get(0, ((), ()))
    demo = (run.demonstrations or {}).get(0, {})
    stages = (run.spent or {}).get("stages", [])
    return CeilingCell(
        task=run.tasks[0], demos=int(run.train_episodes or 0), seed=run.seed, accuracy=float(run.accuracy[-1][0]),
        ends=ends, lengths=lengths, expert=run.expert_success[0] if run.expert_success else None,
        demo_lengths={k: demo[k] for k in ("length_mean", "length_min", "length_max") if k in demo},
        epochs=float(sum(st.get("policy_epochs", 0.0) for st in stages)),
        seconds=float(stages[-1]["policy_seconds"]) if stages else 0.0,
    )


def collect(root: Path) -> list[CeilingCell]:
    """Every complete single-task run under root (anything else there is not a ceiling run and is left out)."""
    runs = []
    for path in find_results(root):
        try:
            runs.append(load_run(path))
        except ResultsError:
            continue
    return [cell_of(r) for r in runs if r.complete and len(r.tasks) == 1]


@dataclass(frozen=True)
class PooledCell(_Ends):
    """Every seed recorded of one task at one number of demonstrations: a single run spreads by 0.1-0.3 in
    success between seeds at 20 demonstrations, so a cell read from one seed says little; the episodes pool (each
    an independent reset), the accuracy is the seeds' mean."""

    task: str
    demos: int
    seeds: tuple[int, ...]
    accuracy: float
    ends: tuple[str, ...]
    first: CeilingCell  # the lowest seed's run: the expert and the demonstrations' lengths are read from it


def pool(cells: Iterable[CeilingCell]) -> dict[tuple[str, int], PooledCell]:
    """(task, demos) -> the pooled cell of every seed recorded there."""
    groups: dict[tuple[str, int], list[CeilingCell]] = {}
    for c in cells:
        groups.setdefault((c.task, c.demos), []).append(c)
    out = {}
    for key, group in groups.items():
        group.sort(key=lambda c: c.seed)
        out[key] = PooledCell(task=key[0], demos=key[1], seeds=tuple(c.seed for c in group),
                              accuracy=sum(c.accuracy for c in group) / len(group),
                              ends=tuple(e for c in group for e in c.ends), first=group[0])
    return out


def _fmt_success(c: PooledCell) -> str:
    ci = wilson(c.successes, len(c.ends))
    return f"{c.success:.2f} [{ci[0]:.2f}, {ci[1]:.2f}]" if ci else "—"


def _ends(c: PooledCell) -> str:
    return "/".join(str(c.ends.count(k)) for k in ("success", "stop", "cap"))


def paper_order(tasks: Iterable[str]) -> list[str]:
    """The paper's ten tasks in its order, then any others in the order given: a record built up a few tasks at a
    time still reads as the paper's sequence."""
    given = list(dict.fromkeys(tasks))
    return [t for t in PAPER_TASKS if t in given] + [t for t in given if t not in PAPER_TASKS]


def table(cells: Iterable[CeilingCell], task_order: Sequence[str] | None = None) -> str:
    """Markdown: a row per task, a column group per number of demonstrations, each cell pooled over every seed
    recorded (`pool`); where any cell holds more than one seed, each group also says which seeds."""
    by = pool(cells)
    tasks = list(dict.fromkeys(task_order or (k[0] for k in by)))  # a task named twice is still one row
    tasks = [t for t in tasks if any(k[0] == t for k in by)]
    sizes = sorted({k[1] for k in by})
    several = any(len(c.seeds) > 1 for c in by.values())
    head = ["task", "expert", f"demo length mean [min, max] (paper: {PAPER_LENGTHS[0]} to {PAPER_LENGTHS[1]})"]
    for n in sizes:
        head += [f"{n} demos: accuracy", f"{n}: success [95%]", f"{n}: ends s/stop/cap"]
        head += [f"{n}: seeds"] if several else []
    lines = ["| " + " | ".join(head) + " |", "| " + " | ".join(["---"] + ["---:"] * (len(head) - 1)) + " |"]
    for t in tasks:
        first = next(by[(t, n)].first for n in sizes if (t, n) in by)
        d = first.demo_lengths
        length = f"{d['length_mean']:.1f} [{d['length_min']}, {d['length_max']}]" if d else "—"
        expert = f"{first.expert:.2f}" if first.expert is not None else "—"
        row = [t, expert, length]
        for n in sizes:
            c = by.get((t, n))
            row += [f"{c.accuracy:.3f}", _fmt_success(c), _ends(c)] if c else ["", "", ""]
            row += [(",".join(map(str, c.seeds)) if c else "")] if several else []
        lines.append("| " + " | ".join(row) + " |")
    return "\n".join(lines) + "\n"


def summary(cells: Iterable[CeilingCell]) -> list[dict[str, Any]]:
    return [{"task": c.task, "demos": c.demos, "seed": c.seed, "accuracy": c.accuracy, "success": c.success,
             "success_interval": wilson(c.successes, len(c.ends)), "ends": list(c.ends), "lengths": list(c.lengths),
             "expert": c.expert, "demo_lengths": c.demo_lengths, "epochs": c.epochs, "policy_seconds": c.seconds}
            for c in cells]
