"""The tables a reader checks first: the headline (success and accuracy against rehearsal, with intervals),
final success per task with Wilson intervals, why episodes ended, and what every method spent.

They take the selected runs per method and return Markdown; numbers come only from results.json.
"""

from __future__ import annotations

import statistics
from collections.abc import Mapping, Sequence

from crilx import metrics
from crilx.metrics import MIN_IDEAL
from crilx.report import tables
from crilx.report.collect import Run
from crilx.report.intervals import mean_interval, ratio_interval, wilson

REFERENCE = "rehearsal"
ENDS = ("success", "stop", "cap")


def final_average(run: Run, metric: str) -> float | None:
    """The run's last row of R (or S) averaged over tasks: `metrics.final_average`, None without that metric."""
    matrix = run.matrix(metric)
    return metrics.final_average(matrix) if matrix else None


def pooled_success(runs: Sequence[Run], task: int | None = None) -> tuple[int, int] | None:
    """(successes, episodes) after the last stage over `runs`, for one task or all; None without episodes."""
    k = n = 0
    for r in runs:
        for t, (ends, _) in (r.final_episodes or {}).items():
            if task is None or t == task:
                k += sum(e == "success" for e in ends)
                n += len(ends)
    return (k, n) if n else None


def _fmt(v: float | None, digits: int = 3) -> str:
    return "—" if v is None else f"{v:.{digits}f}"


def _proportion(runs: Sequence[Run], task: int | None = None) -> str:
    pooled = pooled_success(runs, task)
    if pooled is None:
        return "—"
    k, n = pooled
    lo, hi = wilson(k, n)  # type: ignore[misc]
    return f"{k / n:.3f} [{lo:.2f}, {hi:.2f}]"


def _ratio(values: Mapping[int, float | None], ref: Mapping[int, float | None]) -> str:
    """The ratio over the seeds both sides have, so that a method with fewer seeds is not read against a mean
    of the reference's other seeds; the number of shared seeds is printed where it is below either side's."""
    shared = sorted(s for s in values.keys() & ref.keys() if values[s] is not None and ref[s] is not None)
    r = ratio_interval([values[s] for s in shared], [ref[s] for s in shared])  # type: ignore[misc]
    if r is None:
        return "—"
    note = "" if len(shared) == len(values) == len(ref) else f" ({len(shared)} shared seeds)"
    if r[1] is None:
        return f"{r[0]:.2f} (1 shared seed)"
    return f"{r[0]:.2f} [{r[1]:.2f}, {r[2]:.2f}]{note}"


def _over_seeds(values: Sequence[float | None]) -> str:
    """Mean over seeds with its 95% t interval (seeds are the replicates)."""
    vals = [v for v in values if v is not None]
    if not vals:
        return "—"
    ci = mean_interval(vals)
    return f"{vals[0]:.3f} (1 seed)" if ci is None else f"{ci[0]:.3f} [{ci[1]:.2f}, {ci[2]:.2f}]"


def headline(runs_by_method: Mapping[str, Sequence[Run]]) -> str:
    """Success beside accuracy after the last task, each with its ratio to rehearsal and an interval."""
    ref = runs_by_method.get(REFERENCE, ())
    ref_s = {r.seed: final_average(r, "success") for r in ref}
    ref_a = {r.seed: final_average(r, "accuracy") for r in ref}
    lines = [
        "| method | seeds | final success [95% CI] | success × rehearsal [95% CI] | final accuracy | "
        "accuracy × rehearsal [95% CI] |",
        "| --- | ---: | ---: | ---: | ---: | ---: |",
    ]
    partial = []
    for method, runs in runs_by_method.items():
        s = [final_average(r, "success") for r in runs]
        a = [final_average(r, "accuracy") for r in runs]
        by_seed_s = {r.seed: v for r, v in zip(runs, s, strict=True)}
        by_seed_a = {r.seed: v for r, v in zip(runs, a, strict=True)}
        complete = all(r.complete for r in runs)
        if not complete:
            partial.append(f"{method} after task {min(r.rows for r in runs)} of {len(runs[0].tasks)}")
        mark = "" if complete else "†"
        lines.append(f"| {method}{mark} | {len(runs)} | {_over_seeds(s)} | {_ratio(by_seed_s, ref_s) if ref else '—'} | "
                     f"{tables.format_stat(tables.stat(a))} | {_ratio(by_seed_a, ref_a) if ref else '—'} |")
    notes = [
        "",
        "Final success: closed-loop success on all tasks after the last task, mean over seeds with its 95% t "
        "interval (seeds are the replicates). Final accuracy: held-out action accuracy on all tasks, mean ± std "
        "over seeds. "
        "Ratios: mean over the seeds both methods ran against rehearsal's mean over the same seeds, with a 95% "
        "interval from resampling seeds; "
        f"'—' where rehearsal's figure is below {MIN_IDEAL} (a ratio over a figure near zero is noise).",
    ]
    if partial:
        notes.append(f"† partial runs, read at their last row, not after the last task ({'; '.join(partial)}): "
                     "not comparable with the complete rows yet.")
    return "\n".join(lines + notes) + "\n"


def success_table(runs_by_method: Mapping[str, Sequence[Run]], tasks: Sequence[str],
                  expert: Sequence[float | None] | None = None) -> str:
    """Final success per task, pooled over seeds, with Wilson 95% intervals."""
    lines = ["| method | seeds | " + " | ".join(tasks) + " | all |",
             "| --- | ---: | " + " | ".join("---:" for _ in tasks) + " | ---: |"]
    for method, runs in runs_by_method.items():
        cells = [_proportion(runs, j) for j in range(len(tasks))]
        cells.append(_over_seeds([final_average(r, "success") for r in runs]))
        lines.append(f"| {method} | {len(runs)} | " + " | ".join(cells) + " |")
    if expert:
        lines.append("| expert | — | " + " | ".join(_fmt(v, 2) for v in expert) + f" | {_fmt(tables.stat(expert).mean, 2)} |")
    lines += ["", "Per task: successes / episodes pooled over seeds after the last task, [Wilson 95% interval]; all: "
              "the mean over seeds of each seed's mean over tasks, [95% t interval over seeds]; expert: the "
              "scripted expert on the same evaluation resets."]
    return "\n".join(lines) + "\n"


def end_reasons(runs_by_method: Mapping[str, Sequence[Run]], tasks: Sequence[str]) -> str:
    """Why final-stage episodes ended: shares of success / stop (the policy stopped early) / cap, and mean length."""
    lines = ["| method | " + " | ".join(tasks) + " |", "| --- | " + " | ".join("---:" for _ in tasks) + " |"]
    for method, runs in runs_by_method.items():
        cells = []
        for j in range(len(tasks)):
            ends: list[str] = []
            lengths: list[int] = []
            for r in runs:
                if r.final_episodes and j in r.final_episodes:
                    ends += r.final_episodes[j][0]
                    lengths += r.final_episodes[j][1]
            if not ends:
                cells.append("—")
                continue
            shares = " / ".join(f"{sum(e == k for e in ends) / len(ends):.2f}" for k in ENDS)
            cells.append(f"{shares} ({statistics.fmean(lengths):.0f})")
        lines.append(f"| {method} | " + " | ".join(cells) + " |")
    lines += ["", "Each cell: share of episodes that ended in success / a stop before success / the step cap, "
              "pooled over seeds after the last task, (mean length in moves)."]
    return "\n".join(lines) + "\n"


def _cpus(runs: Sequence[Run]) -> str:
    counts: dict[str, int] = {}
    for r in runs:
        counts[r.cpu or "not recorded"] = counts.get(r.cpu or "not recorded", 0) + 1
    return "; ".join(f"{cpu} ({n})" for cpu, n in sorted(counts.items()))


def budget_table(runs_by_method: Mapping[str, Sequence[Run]]) -> str:
    """What each method spent per run (mean over seeds): parity is read off this table."""
    cols = ("policy updates", "policy samples", "generator updates", "generator samples", "predictor updates",
            "replayed frames / earlier task", "wall min (mean, max)", "evaluation share", "CPU")
    lines = ["| method | seeds | " + " | ".join(cols) + " |", "| --- | ---: | " + " | ".join("---:" for _ in cols) + " |"]
    for method, runs in runs_by_method.items():
        spent = [r.spent for r in runs if r.spent]
        if not spent:
            lines.append(f"| {method} | {len(runs)} | " + " | ".join("—" for _ in cols) + " |")
            continue

        def mean(key: str, model: str | None = None, s=spent) -> str:
            vals = [(x["models"].get(model, {}) if model else x).get(key) for x in s]
            vals = [v for v in vals if v is not None]
            return f"{statistics.fmean(vals):,.0f}" if vals else "0"

        walls = [x["wall_seconds"] / 60 for x in spent]
        shares = [r.eval_seconds / r.spent["wall_seconds"] for r in runs
                  if r.spent and r.eval_seconds is not None and r.spent["wall_seconds"] > 0]
        cells = [mean("policy_updates"), mean("policy_samples"), mean("updates", "generator"),
                 mean("samples", "generator"), mean("updates", "predictor"), mean("replay_frames_per_task_mean"),
                 f"{statistics.fmean(walls):.1f}, {max(walls):.1f}",
                 f"{statistics.fmean(shares):.2f}" if shares else "—", _cpus(runs)]
        lines.append(f"| {method} | {len(runs)} | " + " | ".join(cells) + " |")
    lines += ["", "Per run, summed over stages: policy updates and the frames they drew; generator updates (a critic "
              "update for a GAN, an optimiser step for a VAE) and the real frames they scored; predictor updates; "
              "replayed frames per earlier task and stage; wall time of the whole run (evaluation included) and the share of "
              "it spent evaluating (held-out accuracy, the forgetting curve's points and closed-loop rollouts); the CPU "
              "models the runs were measured on, with their number of runs ('not recorded' for runs from before "
              "results kept it): wall times compare only within one CPU model."]
    return "\n".join(lines) + "\n"


FIDELITY = (("kid", "KID ↓"), ("identifiability", "task identified ↑"), ("variety", "first-frame variety (real 1)"),
            ("action_tv", "action TV ↓"), ("stop_rate", "stop rate"), ("length_mean", "length"),
            ("real_length_mean", "real length"))
FIDELITY_PLOTTED = ("kid", "identifiability", "variety", "action_tv", "stop_rate")  # the per-stage panels


def _figure(v: float) -> str:
    """Three decimals, or three significant digits below 0.001: KIDs over the fixed features are often ~1e-4,
    and printed as 0.000 they would hide which replay is closer."""
    return f"{v:.3f}" if v == 0 or abs(v) >= 1e-3 else f"{v:.2e}"


def fidelity_table(runs_by_method: Mapping[str, Sequence[Run]], tasks: Sequence[str]) -> str | None:
    """Replay fidelity per method, stage and earlier task, mean over seeds; None if no run measured it."""
    header = "| method | before task | replayed task | " + " | ".join(h for _, h in FIDELITY) + " |"
    lines = [header, "| --- | --- | --- | " + " | ".join("---:" for _ in FIDELITY) + " |"]
    any_row = False
    for method, runs in runs_by_method.items():
        cells: dict[tuple[int, int], dict[str, list[float]]] = {}
        for r in runs:
            for stage, per_task in r.fidelity:
                for t, f in per_task.items():
                    slot = cells.setdefault((stage, t), {})
                    for k, _ in FIDELITY:
                        if f.get(k) is not None:
                            slot.setdefault(k, []).append(f[k])
        for (stage, t), vals in sorted(cells.items()):
            any_row = True
            name = tasks[t] if t < len(tasks) else str(t)
            row = [_figure(statistics.fmean(vals[k])) if vals.get(k) else "—" for k, _ in FIDELITY]
            lines.append(f"| {method} | {stage + 1} | {name} | " + " | ".join(row) + " |")
    if not any_row:
        return None
    lines += ["", "Measured on what was replayed before each task, against the replayed task's held-out real frames "
              "(diagnostics only): KID over a fixed random conv net's features (0 = same distribution); the share "
              "of replayed frames a nearest-mean classifier fitted on held-out real frames of every learned task "
              "assigns to the replayed task; how much the replayed first frames differ from one another against the "
              "real ones (mean pairwise pixel distance, replayed over real: 0 = one frame repeated, 1 = as varied as "
              "the task, '—' for runs from before it was measured); total-variation distance of the replayed action histogram from the "
              "real one; the share of replayed episodes ending with stop (1.0 for real demonstrations); mean "
              "replayed length beside the real mean. Mean over seeds."]
    return "\n".join(lines) + "\n"


def memory_table(runs_by_method: Mapping[str, Sequence[Run]], tasks: Sequence[str]) -> str | None:
    """MB each method keeps after each task (mean over seeds): rehearsal grows with the tasks, a generator should not."""
    rows = []
    for method, runs in runs_by_method.items():
        per_stage = [r.memory_by_stage for r in runs if r.memory_by_stage]
        if not per_stage:
            continue
        width = max(len(p) for p in per_stage)
        cells = []
        for k in range(width):
            vals = [p[k] / 1e6 for p in per_stage if k < len(p)]
            cells.append(f"{statistics.fmean(vals):.1f}")
        rows.append((method, len(per_stage), cells))
    if not rows:
        return None
    width = max(len(c) for _, _, c in rows)
    heads = [f"after stage {k + 1}" for k in range(width)]
    lines = ["| method | seeds | " + " | ".join(heads) + " |", "| --- | ---: | " + " | ".join("---:" for _ in heads) + " |"]
    lines += [f"| {m} | {n} | " + " | ".join(c + [""] * (width - len(c))) + " |" for m, n, c in rows]
    lines += ["", "MB the method keeps between tasks (`memory_bytes` after each stage, i.e. task; an offline run has "
              "one stage over all tasks: demonstrations for rehearsal, "
              "generator, EMA copy, critics and predictor for the generative methods), mean over seeds."]
    return "\n".join(lines) + "\n"
