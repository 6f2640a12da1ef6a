"""The paper's reported figures, and the table that puts crilx's beside them.

The paper gives its ten-task simulation results as curves, not numbers: the figures here are the accuracy on
all learned tasks after the last task, read off its forgetting-curve figure (mean of 5 seeds). They compare
only with a sweep over the same ten tasks in the same order, so the table is written for that sweep alone.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence

from crilx import metrics
from crilx.report import tables
from crilx.report.collect import Run

PAPER_TASKS: tuple[str, ...] = (
    "reach-v3", "button-press-v3", "drawer-open-v3", "door-open-v3", "sweep-v3", "push-v3", "sweep-into-v3",
    "coffee-button-v3", "faucet-open-v3", "window-open-v3",
)  # fmt: skip

# accuracy on all learned tasks after task 10, read off the paper's forgetting curves (simulation)
PAPER_FINAL_ACCURACY: dict[str, float] = {
    "rehearsal": 1.00,
    "cril": 0.96,
    "tdgr": 0.60,
    "dgr": 0.59,
    "finetune": 0.42,
}


def applies(tasks: Sequence[str]) -> bool:
    """The paper's figures compare only with its own ten tasks in its order (Meta-World v3 names here)."""
    return tuple(tasks) == PAPER_TASKS


def comparison_table(runs_by_method: Mapping[str, Sequence[Run]]) -> str:
    """Markdown: per method, the paper's final accuracy beside crilx's final average accuracy and success."""
    lines = [
        "| method | paper: accuracy | crilx: accuracy | crilx minus paper | crilx: success | seeds |",
        "| --- | ---: | ---: | ---: | ---: | ---: |",
    ]
    for method, every in runs_by_method.items():
        runs = [r for r in every if r.complete]  # after the tenth task only; a partial run is not yet comparable
        paper = PAPER_FINAL_ACCURACY.get(method)
        acc = tables.stat(metrics.final_average(r.accuracy) for r in runs if r.accuracy)
        suc = tables.stat(metrics.final_average(r.success) for r in runs if r.success)
        diff = "" if paper is None or acc.mean is None else f"{acc.mean - paper:+.2f}"
        lines.append(f"| {method} | {'' if paper is None else f'{paper:.2f}'} | {tables.format_stat(acc)} | "
                     f"{diff} | {tables.format_stat(suc)} | {len(runs)} |")
    lines += [
        "",
        "Paper: the accuracy on all learned tasks after the tenth task, read off its simulation forgetting curve "
        "(mean of 5 seeds; it reports no success rates as numbers, and no cril_vae or offline model). crilx: the "
        "final average of the last row of R (held-out accuracy) and of S (closed-loop success), mean ± std over "
        "the complete runs (seeds: how many); '—' where no run has finished the ten tasks yet.",
    ]
    return "\n".join(lines) + "\n"
