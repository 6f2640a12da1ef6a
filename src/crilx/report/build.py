"""The whole report of a sweep: tables, figures, summary.json and a README that links them.

Which runs feed the numbers is decided once, here, and said in the README:
- alpha_ideal comes from the offline runs (`offline: true`); with none, the last row of the
  fallback method (rehearsal by default, as the design allows) stands in; with neither,
  the Omegas are left unnormalised (alpha_ideal = 1). Each metric chooses on its own, since
  an offline run may have accuracy but no success.
- per method, the complete runs; a method that has only partial runs is shown from them,
  marked †, over the tasks they learned. Everything left out is listed as missing.
"""

from __future__ import annotations

import logging
from collections import Counter
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from crilx import metrics
from crilx.io import atomic_write_json, atomic_write_text
from crilx.metrics import MIN_IDEAL
from crilx.report import figures, paper, readouts, tables
from crilx.report.collect import Collection, Row, Run, collect, find_replay, group_by_method

log = logging.getLogger(__name__)

DEFAULT_IDEAL_FALLBACK = "rehearsal"
METRICS = ("accuracy", "success")
PARTIAL_MARK = "†"
CEILING_NAME = "expert"


class NoResultsError(RuntimeError):
    """No usable results.json under the directory; the message is one line."""


@dataclass(frozen=True)
class IdealReference:
    metric: str
    value: float | tuple[float | None, ...]
    source: str  # the runs that supplied it, or "none"
    line: str  # the sentence the README shows


@dataclass(frozen=True)
class Selection:
    """The runs a method's numbers come from."""

    method: str
    runs: tuple[Run, ...]
    partial_only: bool
    left_out: tuple[Run, ...]


@dataclass(frozen=True)
class ReportSummary:
    out: Path
    files: tuple[Path, ...]
    methods: tuple[str, ...]
    runs: int
    ideal_lines: tuple[str, ...]
    missing: tuple[str, ...]
    warnings: tuple[str, ...] = field(default=())


@dataclass(frozen=True)
class ReportData:
    """Everything the report shows, computed before anything is written."""

    run_dir: Path
    tasks: tuple[str, ...]
    runs: tuple[Run, ...]
    selections: dict[str, Selection]
    ideals: dict[str, IdealReference]
    per_run: dict[Path, dict[str, dict[str, Any] | None]]
    table1: dict[str, tables.Table]
    final: dict[str, tables.Table | None]
    bands: tuple[figures.CurveBand, ...]
    references: tuple[figures.Reference, ...]
    boundaries: tuple[int, ...]
    panels: tuple[tuple[str, Path], ...]
    missing: tuple[str, ...]
    warnings: tuple[str, ...]


def build_report(run_dir: Path, out: Path | None = None, ideal_fallback: str = DEFAULT_IDEAL_FALLBACK) -> ReportSummary:
    """Write the report of every run under run_dir into out (default run_dir/report)."""
    run_dir = Path(run_dir)
    out = Path(out) if out is not None else run_dir / "report"
    data = assemble(run_dir, ideal_fallback)
    written = _write_tables(out, data) + _write_figures(out, data)
    files = [p.name for p in written] + ["summary.json", "README.md"]
    written.append(atomic_write_json(out / "summary.json", {**_summary_json(data), "files": files}))
    written.append(atomic_write_text(out / "README.md", _readme(data, written)))
    return ReportSummary(
        out=out,
        files=tuple(written),
        methods=tuple(data.selections),
        runs=len(data.runs),
        ideal_lines=tuple(i.line for i in data.ideals.values()),
        missing=data.missing,
        warnings=data.warnings,
    )


def assemble(run_dir: Path, ideal_fallback: str = DEFAULT_IDEAL_FALLBACK) -> ReportData:
    if not run_dir.is_dir():
        raise NoResultsError(f"{run_dir} is not a directory")
    found = collect(run_dir)
    warnings = tuple(f"skipped {_rel(p, run_dir)}: {why}" for p, why in found.skipped)
    for w in warnings:
        log.warning(w)
    if not found.runs:
        extra = f" ({len(found.skipped)} unreadable)" if found.skipped else ""
        raise NoResultsError(f"no usable results.json under {run_dir}{extra}")
    tasks, runs, mismatched = _common_tasks(found.runs)
    selections = {m: _select(m, rs) for m, rs in group_by_method(runs).items()}
    ideals = {m: choose_ideal(selections, m, ideal_fallback) for m in METRICS}
    per_run = {r.path: _run_metrics(r, ideals) for r in runs}
    final = {m: _final_table(m, tasks, selections) for m in METRICS}
    bands, references = _curve_data(selections)
    panels = _replay_panels(selections, tasks)
    return ReportData(
        run_dir=run_dir,
        tasks=tasks,
        runs=tuple(runs),
        selections=selections,
        ideals=ideals,
        per_run=per_run,
        table1=_table1(selections, per_run),
        final=final,
        bands=tuple(bands),
        references=tuple(references),
        boundaries=_boundaries(selections),
        panels=tuple(panels),
        missing=tuple(_missing(found, run_dir, selections, mismatched, bands, panels, final)),
        warnings=warnings,
    )


def _write_tables(out: Path, data: ReportData) -> list[Path]:
    written = _write_table1(out, data.table1, data.ideals, data.tasks)
    for metric, table in data.final.items():
        if table is not None:
            extra = _success_intervals(data) if metric == "success" else ""
            written += _write_table(out, metric, table, extra)
    by_method = _used_runs(data)
    written.append(atomic_write_text(out / "headline.md", "# Headline: after the last task\n\n" + headline(data)))
    written.append(atomic_write_text(out / "budget.md", "# What each method spent\n\n"
                                     + readouts.budget_table(by_method)))
    memory = readouts.memory_table(by_method, data.tasks)
    if memory is not None:
        written.append(atomic_write_text(out / "memory.md", "# Memory kept after each task\n\n" + memory))
    fidelity = readouts.fidelity_table(by_method, data.tasks)
    if fidelity is not None:
        written.append(atomic_write_text(out / "fidelity.md", "# Replay fidelity\n\n" + fidelity))
    if paper.applies(data.tasks):
        written.append(atomic_write_text(out / "paper.md", "# crilx beside the paper (ten simulated tasks)\n\n"
                                         + paper.comparison_table(_continual_first(by_method))))
    if data.final["success"] is not None:
        written.append(atomic_write_text(out / "end_reasons.md", "# Why closed-loop episodes ended\n\n"
                                         + readouts.end_reasons(by_method, data.tasks)))
    return written


def headline(data: ReportData) -> str:
    """The headline table (final success and accuracy, with intervals and ratios to rehearsal) that headline.md
    and a README's results block hold: one function, so that a test can rebuild a committed block from its record."""
    return readouts.headline(_continual_first(_used_runs(data)))


def _fidelity_series(data: ReportData) -> dict[str, dict[str, list[tuple[int, float]]]]:
    out: dict[str, dict[str, list[tuple[int, float]]]] = {}
    for method, s in data.selections.items():
        for r in s.runs:
            for stage, per_task in r.fidelity:
                for f in per_task.values():
                    for key in readouts.FIDELITY_PLOTTED:
                        if f.get(key) is not None:
                            out.setdefault(method, {}).setdefault(key, []).append((stage + 1, f[key]))
    return out


def _used_runs(data: ReportData) -> dict[str, list[Run]]:
    return {m: list(s.runs) for m, s in data.selections.items()}


def _continual_first(by_method: Mapping[str, list[Run]]) -> dict[str, list[Run]]:
    return dict(sorted(by_method.items(), key=lambda kv: any(r.offline for r in kv[1])))


def _success_intervals(data: ReportData) -> str:
    expert = next((r.expert_success for s in data.selections.values() for r in s.runs if r.expert_success), None)
    return "\n## With Wilson 95% intervals (episodes pooled over seeds)\n\n" + readouts.success_table(
        _used_runs(data), data.tasks, expert)


def _write_figures(out: Path, data: ReportData) -> list[Path]:
    written: list[Path] = []
    if data.bands:
        fig = figures.forgetting_curve_figure(data.bands, data.boundaries, data.tasks, data.references)
        written += figures.save_figure(fig, out, "forgetting_curve")
    if data.final["success"] is not None:
        written += figures.save_figure(_success_bars(data.final["success"]), out, "success_bars")
    if data.panels:
        written += figures.save_figure(figures.replay_figure(data.panels), out, "replay", formats=("png",))
    for metric in METRICS:
        bands, refs = _stage_bands(data.selections, metric)
        if bands:
            fig = figures.stage_curve_figure(bands, data.tasks, metric, refs)
            written += figures.save_figure(fig, out, f"{metric}_by_task")
    memory = _memory_series(_used_runs(data))
    if memory:
        written += figures.save_figure(figures.memory_figure(memory), out, "memory", formats=("png",))
    heatmaps = _mean_matrices(data.selections, "success")
    if heatmaps:
        fig = figures.matrix_heatmaps_figure(heatmaps, "success")
        written += figures.save_figure(fig, out, "success_matrix", formats=("png",))
    series = _fidelity_series(data)
    if series:
        plotted = [(k, h) for k, h in readouts.FIDELITY if k in readouts.FIDELITY_PLOTTED]
        fig = figures.fidelity_figure(series, plotted)
        written += figures.save_figure(fig, out, "fidelity", formats=("png",))
    return written


def choose_ideal(selections: Mapping[str, Selection], metric: str, fallback: str) -> IdealReference:
    offline = [r for s in selections.values() for r in s.runs if r.offline and r.complete and r.matrix(metric)]
    value = _mean_rows([_last_row(r.matrix(metric)) for r in offline])
    if value is not None:
        names = _labels(offline)
        line = (
            f"α_ideal ({metric}): per task, the offline run(s) {names} (mean over {_count(len(offline), 'seed')}); "
            "the Omegas divide each task's entry by its own α_ideal."
        )
        return IdealReference(metric, value, names, line)
    stand_in = [r for r in selections.get(fallback, Selection(fallback, (), False, ())).runs
                if r.complete and not r.offline and r.matrix(metric)]  # fmt: skip
    value = _mean_rows([_last_row(r.matrix(metric)) for r in stand_in])
    if value is not None:
        names = _labels(stand_in)
        line = (
            f"α_ideal ({metric}): no offline run has {metric}; {fallback}'s last row stands in "
            f"({names}, mean over {_count(len(stand_in), 'seed')}); it is an upper bound, not the offline model."
        )
        return IdealReference(metric, value, names, line)
    line = f"α_ideal ({metric}): no offline run and no {fallback} run has {metric}; Omegas use α_ideal = 1 (not normalised)."
    return IdealReference(metric, 1.0, "none", line)


def _select(method: str, runs: Sequence[Run]) -> Selection:
    complete = tuple(r for r in runs if r.complete)
    if complete:
        return Selection(method, complete, False, tuple(r for r in runs if not r.complete))
    return Selection(method, tuple(runs), True, ())


def _common_tasks(runs: Sequence[Run]) -> tuple[tuple[str, ...], list[Run], list[Run]]:
    """The task sequence most runs share; runs on another sequence cannot share a table."""
    counts = Counter(r.tasks for r in runs)
    tasks = max(counts, key=lambda t: (counts[t], len(t)))
    return tasks, [r for r in runs if r.tasks == tasks], [r for r in runs if r.tasks != tasks]


def _run_metrics(run: Run, ideals: Mapping[str, IdealReference]) -> dict[str, dict[str, Any] | None]:
    out: dict[str, dict[str, Any] | None] = {}
    for metric in METRICS:
        matrix = run.matrix(metric)
        out[metric] = None if not matrix else metrics.summarize(matrix, ideals[metric].value, MIN_IDEAL)
    return out


def _marks(selections: Mapping[str, Selection]) -> dict[str, str]:
    return {m: PARTIAL_MARK for m, s in selections.items() if s.partial_only}


def _offline_notes(selections: Mapping[str, Selection]) -> list[str]:
    offline = [m for m, s in selections.items() if any(r.offline for r in s.runs)]
    if not offline:
        return []
    return [f"{', '.join(offline)}: offline (trained once on all tasks), so only the final average applies."]


def _partial_notes(selections: Mapping[str, Selection]) -> list[str]:
    if not any(s.partial_only for s in selections.values()):
        return []
    return [f"{PARTIAL_MARK} only partial runs: measured over the tasks learned so far."]


def _table1(selections: Mapping[str, Selection], per_run: Mapping[Path, Mapping[str, Any]]) -> dict[str, tables.Table]:
    titles = {"accuracy": "Action-prediction accuracy (held-out demonstrations)", "success": "Closed-loop success rate"}
    sections = {}
    notes = _offline_notes(selections) + _partial_notes(selections)
    for metric in METRICS:
        summaries = {
            m: [per_run[r.path][metric] for r in s.runs if per_run[r.path][metric]] for m, s in selections.items()
        }
        if any(summaries.values()):
            sections[metric] = tables.table1(titles[metric], summaries, _marks(selections), notes)
    return sections


def _final_table(metric: str, tasks: Sequence[str], selections: Mapping[str, Selection]) -> tables.Table | None:
    rows = {m: [_last_row(r.matrix(metric)) for r in s.runs if r.matrix(metric)] for m, s in selections.items()}
    if not any(rows.values()):
        return None
    ceiling = None
    if metric == "success":
        per_seed: dict[int, Row] = {}
        for s in selections.values():
            for r in s.runs:
                if r.expert_success is not None:
                    per_seed.setdefault(r.seed, r.expert_success)
        ceiling = (CEILING_NAME, [per_seed[k] for k in sorted(per_seed)])
    matrix = "S" if metric == "success" else "R"
    title = f"Final {metric} per task (last row of {matrix}, mean ± std over seeds)"
    return tables.final_row_table(title, tasks, rows, ceiling, _marks(selections), _partial_notes(selections))


def _write_table1(out: Path, sections: Mapping[str, tables.Table], ideals: Mapping[str, IdealReference],
                  tasks: Sequence[str] = ()) -> list[Path]:
    if not sections:
        return []
    lines = ["# Table I: continual-learning metrics", "", "Mean ± std over seeds (sample std).", ""]
    lines += [f"- {i.line}" for i in ideals.values()]
    lines += [f"- {line}" for line in ideal_floor_notes(ideals, tasks)] + [""]
    md = "\n".join(lines) + "\n" + "\n".join(tables.to_markdown(t) for t in sections.values())
    caption = "Continual-learning metrics (Kemker et al.), mean $\\pm$ std over seeds."
    tex = tables.to_latex(list(sections.values()), caption, "tab:table1")
    return [atomic_write_text(out / "table1.md", md), atomic_write_text(out / "table1.tex", tex)]


def ideal_floor_notes(ideals: Mapping[str, IdealReference], tasks: Sequence[str]) -> list[str]:
    """Which tasks' α_ideal is too small to normalise by: the Omegas that need them print "—"."""
    notes = []
    for metric, ideal in ideals.items():
        values = ideal.value if isinstance(ideal.value, tuple) else (ideal.value,) * len(tasks)
        low = [f"{tasks[j] if j < len(tasks) else j} ({v:.2f})" for j, v in enumerate(values)
               if v is not None and v < MIN_IDEAL]
        if low:
            notes.append(f"— ({metric}): α_ideal below {MIN_IDEAL} for {', '.join(low)}: too small to normalise by, "
                         "so Ω_base (if it is the first task) and Ω_all are not given for this metric.")
    return notes


def _write_table(out: Path, metric: str, table: tables.Table, extra: str = "") -> list[Path]:
    md = f"# Final {metric} per task\n\n" + tables.to_markdown(table) + extra
    tex = tables.to_latex([table], tables.latex_escape(table.title) + ".", f"tab:{metric}")
    return [atomic_write_text(out / f"{metric}.md", md), atomic_write_text(out / f"{metric}.tex", tex)]


def _curve_data(selections: Mapping[str, Selection]) -> tuple[list[figures.CurveBand], list[figures.Reference]]:
    bands, refs = [], []
    for method, s in selections.items():
        offline = [r for r in s.runs if r.offline]
        if offline:
            value = tables.stat(metrics.final_average(r.accuracy) for r in offline).mean
            if value is not None:
                refs.append(figures.Reference(f"{method} (offline, final)", value, figures.method_colour(method)))
            continue
        label = method + (PARTIAL_MARK if s.partial_only else "")
        band = figures.mean_curve(method, [[(p.step, p.accuracy) for p in r.curve] for r in s.runs], label)
        if band is not None:
            bands.append(band)
    return bands, refs


def _stage_bands(selections: Mapping[str, Selection], metric: str
                 ) -> tuple[list[figures.CurveBand], list[figures.Reference]]:
    """Per continual method, the mean over learned tasks of each row of R (or S) against tasks learned; an
    offline model, which has one row, is a reference line."""
    bands, refs = [], []
    for method, s in selections.items():
        if any(r.offline for r in s.runs):
            value = tables.stat(metrics.final_average(r.matrix(metric)) for r in s.runs if r.matrix(metric)).mean
            if value is not None:
                refs.append(figures.Reference(f"{method} (offline, final)", value, figures.method_colour(method)))
            continue
        curves = [[(i + 1, _row_mean(row)) for i, row in enumerate(r.matrix(metric) or ())] for r in s.runs]
        band = figures.mean_curve(method, curves, method + (PARTIAL_MARK if s.partial_only else ""))
        if band is not None:
            bands.append(band)
    return bands, refs


def _mean_matrices(selections: Mapping[str, Selection], metric: str) -> list[tuple[str, np.ndarray]]:
    """Each continual method's R (or S), averaged over seeds entry by entry."""
    panels = []
    for method, s in selections.items():
        mats = [r.matrix(metric) for r in s.runs if not r.offline and r.matrix(metric)]
        if not mats:
            continue
        n = max(len(row) for m in mats for row in m)
        stack = np.full((len(mats), max(len(m) for m in mats), n), np.nan)
        for k, m in enumerate(mats):
            for i, row in enumerate(m):
                stack[k, i, : len(row)] = [np.nan if v is None else v for v in row]
        with np.errstate(invalid="ignore"):
            count = np.sum(~np.isnan(stack), axis=0)
            mean = np.where(count > 0, np.nansum(stack, axis=0) / np.maximum(count, 1), np.nan)
        panels.append((f"{method} (n={len(mats)})", mean))
    return panels


def _memory_series(by_method: Mapping[str, Sequence[Run]]) -> list[tuple[str, list[float]]]:
    """Per continual method that keeps anything (finetune keeps nothing), MB kept after each stage, mean over the
    seeds that reached it."""
    out = []
    for method, runs in by_method.items():
        stages = [r.memory_by_stage for r in runs if r.memory_by_stage and not r.offline]
        if stages:
            width = max(len(p) for p in stages)
            mb = [float(np.mean([p[k] for p in stages if k < len(p)])) / 1e6 for k in range(width)]
            if any(v > 0 for v in mb):
                out.append((method, mb))
    return out


def _row_mean(row: Row) -> float | None:
    vals = [v for v in row if v is not None]
    return sum(vals) / len(vals) if vals else None


def _boundaries(selections: Mapping[str, Selection]) -> tuple[int, ...]:
    """The longest task_boundaries of the continual runs used (all share a schedule in one sweep)."""
    candidates = [r.task_boundaries for s in selections.values() for r in s.runs if not r.offline]
    return max(candidates, key=len, default=())


def _success_bars(table: tables.Table) -> Any:
    series = [
        figures.BarSeries(row.name, row.name + row.mark, row.cells) for row in table.rows if row.name != CEILING_NAME
    ]
    ceiling = next(((row.name, row.cells) for row in table.rows if row.name == CEILING_NAME), None)
    return figures.success_bars_figure(table.header, series, ceiling)


def _replay_panels(selections: Mapping[str, Selection], tasks: Sequence[str]) -> list[tuple[str, Path]]:
    panels = []
    for method, s in selections.items():
        for run in sorted(s.runs, key=lambda r: r.seed):
            img = find_replay(run)
            if img is None:
                continue
            name = f" ({tasks[img.task - 1]})" if 0 < img.task <= len(tasks) else ""
            what = "generated trajectories" if img.kind == "trajectories" else "separately generated images"
            panels.append((f"{method} (seed {run.seed}): {what} replayed before task {img.task}{name}", img.path))
            break
    return panels


def _missing(
    found: Collection,
    run_dir: Path,
    selections: Mapping[str, Selection],
    mismatched: Sequence[Run],
    bands: Sequence[figures.CurveBand],
    panels: Sequence[tuple[str, Path]],
    final_tables: Mapping[str, tables.Table | None],
) -> list[str]:
    lines = [f"{_rel(p, run_dir)} could not be read and was skipped" for p, _ in found.skipped]
    lines += [
        f"{_rel(d, run_dir)} repeats the method and seed of {_rel(k, run_dir)}, which is used"
        for d, k in found.duplicates
    ]
    lines += [f"{r.label} runs another task sequence and is left out" for r in mismatched]
    seeds = {m: {r.seed for r in s.runs} for m, s in selections.items()}
    most = max(len(v) for v in seeds.values())
    every = set().union(*seeds.values())
    for m, have in seeds.items():
        if len(have) < most:
            absent = sorted(every - have)
            lines.append(
                f"{m} has {_count(len(have), 'seed')}, others up to {most} "
                f"(missing {'seed' if len(absent) == 1 else 'seeds'} {', '.join(map(str, absent))})"
            )
    for m, s in selections.items():
        for r in s.left_out:
            lines.append(f"{r.label} is partial ({r.rows} of {len(r.tasks)} tasks); left out, complete {m} runs exist")
        for r in s.runs if s.partial_only else ():
            lines.append(
                f"{r.label} is partial ({r.rows} of {len(r.tasks)} tasks); shown with {PARTIAL_MARK}, over the tasks it learned"
            )
    no_success = [r.label for s in selections.values() for r in s.runs if not r.success]
    if no_success and final_tables["success"] is not None:
        lines.append(f"no success rates in {', '.join(no_success)}")
    elif final_tables["success"] is None:
        lines.append("no run has success rates (evaluation rollouts were off): no success table or bars")
    if final_tables["success"] is not None and not any(r.expert_success for s in selections.values() for r in s.runs):
        lines.append("no expert_success in any run: the success table has no ceiling row")
    if not bands:
        lines.append("no training curve in any continual run: no forgetting curve")
    if not panels:
        lines.append("no replay diagnostics (replay/task*/): no replay figure")
    return lines


def _summary_json(data: ReportData) -> dict[str, Any]:
    methods: dict[str, Any] = {}
    for m, s in data.selections.items():
        entry: dict[str, Any] = {
            "seeds": [r.seed for r in s.runs],
            "offline": any(r.offline for r in s.runs),
            "partial_only": s.partial_only,
            "memory_bytes": tables.stat(r.memory_bytes for r in s.runs).to_dict(),
        }
        for metric, section in data.table1.items():
            row = next((row for row in section.rows if row.name == m), None)
            if row is not None:
                entry[metric] = {k: c.to_dict() for (k, _, _), c in zip(tables.TABLE1_COLUMNS, row.cells, strict=True)}
        methods[m] = entry
    final = {
        metric: {row.name: dict(zip(t.header, (c.to_dict() for c in row.cells), strict=True)) for row in t.rows}
        for metric, t in data.final.items()
        if t is not None
    }
    runs = [
        {
            "path": _rel(r.path, data.run_dir),
            "method": r.method,
            "seed": r.seed,
            "sweep": r.sweep,
            "status": r.status,
            "offline": r.offline,
            "used": r in s.runs,
            "tasks_learned": r.rows,
            "memory_bytes": r.memory_bytes,
            **data.per_run[r.path],
        }
        for s in data.selections.values()
        for r in (*s.runs, *s.left_out)
    ]
    return {
        "source": str(data.run_dir),
        "tasks": list(data.tasks),
        "alpha_ideal": {m: {"value": i.value, "source": i.source, "line": i.line} for m, i in data.ideals.items()},
        "methods": methods,
        "final": final,
        "runs": runs,
        "curves": {b.method: {"seeds": b.seeds, "step": b.steps, "mean": b.mean, "std": b.std} for b in data.bands},
        "task_boundaries": list(data.boundaries),
        "replay": [{"title": title, "image": _rel(path, data.run_dir)} for title, path in data.panels],
        "missing": list(data.missing),
        "warnings": list(data.warnings),
    }


def _readme(data: ReportData, written: Sequence[Path]) -> str:
    names = {p.name for p in written}
    seeds = ", ".join(str(s) for s in sorted({r.seed for r in data.runs}))
    methods = ", ".join(data.selections)
    lines = [
        f"# Report: {data.run_dir.name or data.run_dir}",
        "",
        f"{len(data.runs)} runs of {len(data.selections)} methods ({methods}), seeds {seeds}.",
        f"Tasks in order: {', '.join(f'T({i + 1}) {t}' for i, t in enumerate(data.tasks))}.",
        "",
        *[i.line for i in data.ideals.values()],
        "",
        "Missing: " + ("; ".join(data.missing) + "." if data.missing else "nothing."),
        "",
    ]
    links = [
        ("Headline: success and accuracy against rehearsal, with intervals", "headline"),
        ("What each method spent (policy and generator updates, replayed frames, wall time)", "budget"),
        ("Why closed-loop episodes ended (success, stop, step cap)", "end_reasons"),
        ("Replay fidelity per stage and earlier task (KID, task identifiability, action TV, stop rate)", "fidelity"),
        ("Memory each method keeps after each task", "memory"),
        ("Table I (Omegas, final average, BWT, forgetting)", "table1"),
        ("Final success per task, with the expert ceiling", "success"),
        ("Final accuracy per task", "accuracy"),
        ("crilx beside the paper's reported figures", "paper"),
    ]
    if "headline.md" in names:
        lines += ["## Headline", "", readouts.headline(_continual_first(_used_runs(data)))]
        lines += ["## What each method spent", "", readouts.budget_table(_used_runs(data))]
    lines.append("## Tables")
    lines.append("")
    for title, stem in links:
        if f"{stem}.md" in names:
            tex = f", [{stem}.tex]({stem}.tex)" if f"{stem}.tex" in names else ""
            lines.append(f"- {title}: [{stem}.md]({stem}.md){tex}")
    lines += ["", "## Figures", ""]
    for title, stem, fmt in (
        ("Forgetting curve", "forgetting_curve", "png"),
        ("Success rate per task", "success_bars", "png"),
        ("Success after each task", "success_by_task", "png"),
        ("Accuracy after each task", "accuracy_by_task", "png"),
        ("Success matrix S of each method", "success_matrix", "png"),
        ("Memory each method keeps after each task", "memory", "png"),
        ("Replayed images", "replay", "png"),
        ("Replay fidelity across stages", "fidelity", "png"),
    ):
        if f"{stem}.{fmt}" in names:
            pdf = f" ([pdf]({stem}.pdf))" if f"{stem}.pdf" in names else ""
            lines.append(f"- {title}: [{stem}.{fmt}]({stem}.{fmt}){pdf}")
    lines += ["", "All numbers: [summary.json](summary.json).", ""]
    for t in data.table1.values():
        lines.append(tables.to_markdown(t))
    if "forgetting_curve.png" in names:
        lines.append("![forgetting curve](forgetting_curve.png)\n")
    if data.warnings:
        lines += ["## Warnings", "", *[f"- {w}" for w in data.warnings], ""]
    return "\n".join(lines)


def _last_row(matrix: Sequence[Row] | None) -> Row:
    rows = [r for r in matrix or () if any(v is not None for v in r)]
    return rows[-1] if rows else ()


def _mean_rows(rows: Sequence[Row]) -> tuple[float | None, ...] | None:
    """Per-task mean over rows; None when nothing is defined."""
    width = max((len(r) for r in rows), default=0)
    out = tuple(tables.stat(r[j] if j < len(r) else None for r in rows).mean for j in range(width))
    return out if any(v is not None for v in out) else None


def _labels(runs: Sequence[Run]) -> str:
    """'joint seed 1; rehearsal seeds 1, 2': runs named by method, then their seeds."""
    by_method: dict[str, list[int]] = {}
    for r in runs:
        by_method.setdefault(r.method, []).append(r.seed)
    return "; ".join(
        f"{m} {'seed' if len(s) == 1 else 'seeds'} {', '.join(map(str, sorted(s)))}" for m, s in by_method.items()
    )


def _count(n: int, noun: str) -> str:
    return f"{n} {noun}" + ("" if n == 1 else "s")


def _rel(path: Path, root: Path) -> str:
    try:
        return str(Path(path).relative_to(root))
    except ValueError:
        return str(path)
