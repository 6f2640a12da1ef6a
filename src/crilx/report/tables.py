"""Tables of mean ± std over seeds, rendered to Markdown and to LaTeX (booktabs).

The tables take plain numbers (per-run metric dicts and final rows), not runs, so the
same code renders accuracy and success and is testable without files.
Std is the sample std (ddof = 1); one seed has no std and shows its mean alone.
"""

from __future__ import annotations

import math
import statistics
from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass

# (key in metrics.summarize, Markdown header, LaTeX header)
TABLE1_COLUMNS: tuple[tuple[str, str, str], ...] = (
    ("omega_base", "Ω_base", r"$\Omega_{\mathrm{base}}$"),
    ("omega_new", "Ω_new", r"$\Omega_{\mathrm{new}}$"),
    ("omega_all", "Ω_all", r"$\Omega_{\mathrm{all}}$"),
    ("final_average", "Final avg.", "Final avg."),
    ("bwt", "BWT", "BWT"),
    ("forgetting_mean", "Forgetting", "Forgetting"),
)
DIGITS = 3


@dataclass(frozen=True)
class Stat:
    mean: float | None
    std: float | None
    n: int

    def to_dict(self) -> dict[str, float | int | None]:
        return {"mean": self.mean, "std": self.std, "n": self.n}


@dataclass(frozen=True)
class TableRow:
    name: str
    seeds: int
    cells: tuple[Stat, ...]
    mark: str = ""  # a footnote mark after the name, explained in the table's notes


@dataclass(frozen=True)
class Table:
    title: str
    header: tuple[str, ...]
    latex_header: tuple[str, ...]
    rows: tuple[TableRow, ...]
    notes: tuple[str, ...] = ()


def stat(values: Iterable[float | None]) -> Stat:
    kept = [float(v) for v in values if v is not None and math.isfinite(v)]
    if not kept:
        return Stat(None, None, 0)
    std = statistics.stdev(kept) if len(kept) > 1 else None
    return Stat(statistics.fmean(kept), std, len(kept))


def table1(
    title: str,
    summaries: Mapping[str, Sequence[Mapping[str, object]]],
    marks: Mapping[str, str] | None = None,
    notes: Sequence[str] = (),
) -> Table:
    """Rows = methods (in the mapping's order), cells = mean ± std of each metric over seeds."""
    marks = marks or {}
    rows = tuple(
        TableRow(
            name=method,
            seeds=len(runs),
            cells=tuple(stat(_number(r.get(key)) for r in runs) for key, _, _ in TABLE1_COLUMNS),
            mark=marks.get(method, ""),
        )
        for method, runs in summaries.items()
        if runs
    )
    return Table(
        title=title,
        header=tuple(h for _, h, _ in TABLE1_COLUMNS),
        latex_header=tuple(h for _, _, h in TABLE1_COLUMNS),
        rows=rows,
        notes=tuple(notes),
    )


def final_row_table(
    title: str,
    tasks: Sequence[str],
    final_rows: Mapping[str, Sequence[Sequence[float | None]]],
    ceiling: tuple[str, Sequence[Sequence[float | None]]] | None = None,
    marks: Mapping[str, str] | None = None,
    notes: Sequence[str] = (),
) -> Table:
    """Per method and task, the final row over seeds; 'all' is each seed's task mean, then over seeds.

    `ceiling` is an extra last row (name, one row per seed), e.g. the scripted expert.
    """
    marks = marks or {}
    entries = list(final_rows.items()) + ([ceiling] if ceiling and ceiling[1] else [])
    rows = []
    for name, per_seed in entries:
        if not per_seed:
            continue
        cells = [stat(_at(r, j) for r in per_seed) for j in range(len(tasks))]
        cells.append(stat(_row_mean(r[: len(tasks)]) for r in per_seed))
        rows.append(TableRow(name, len(per_seed), tuple(cells), marks.get(name, "")))
    header = (*tasks, "all")
    return Table(title, header, tuple(latex_escape(h) for h in header), tuple(rows), tuple(notes))


def to_markdown(table: Table) -> str:
    lines = [f"**{table.title}**", ""]
    lines.append("| method | seeds | " + " | ".join(table.header) + " |")
    lines.append("| --- | ---: | " + " | ".join("---:" for _ in table.header) + " |")
    for row in table.rows:
        cells = " | ".join(format_stat(c) for c in row.cells)
        lines.append(f"| {row.name}{row.mark} | {row.seeds} | {cells} |")
    lines.extend(["", *table.notes] if table.notes else [])
    return "\n".join(lines) + "\n"


def to_latex(sections: Sequence[Table], caption: str, label: str) -> str:
    """One booktabs table; several sections (same columns) are stacked under italic sub-headings.

    `caption` is LaTeX as given; the sections' notes are plain text and are escaped.
    """
    if not sections:
        raise ValueError("no table to render")
    header = sections[0].latex_header
    if any(s.latex_header != header for s in sections):
        raise ValueError("stacked sections must share their columns")
    width = len(header) + 2
    out = [
        r"\begin{table}[t]",
        r"\centering",
        r"\small",
        r"\begin{tabular}{l" + "r" * (width - 1) + "}",
        r"\toprule",
        "Method & Seeds & " + " & ".join(header) + r" \\",
    ]
    for section in sections:
        out.append(r"\midrule")
        if len(sections) > 1:
            out.append(rf"\multicolumn{{{width}}}{{l}}{{\emph{{{latex_escape(section.title)}}}}} \\")
        for row in section.rows:
            name = latex_escape(row.name + row.mark)
            cells = " & ".join(format_stat_latex(c) for c in row.cells)
            out.append(f"{name} & {row.seeds} & {cells} " + r"\\")
    out.append(r"\bottomrule")
    out.append(r"\end{tabular}")
    notes = list(dict.fromkeys(n for s in sections for n in s.notes))
    out.append(rf"\caption{{{' '.join([caption, *map(latex_escape, notes)])}}}")
    out.append(rf"\label{{{label}}}")
    out.append(r"\end{table}")
    return "\n".join(out) + "\n"


def format_stat(s: Stat) -> str:
    if s.mean is None:
        return "—"
    if s.std is None:
        return f"{s.mean:.{DIGITS}f}"
    return f"{s.mean:.{DIGITS}f} ± {s.std:.{DIGITS}f}"


def format_stat_latex(s: Stat) -> str:
    if s.mean is None:
        return "--"
    if s.std is None:
        return f"${s.mean:.{DIGITS}f}$"
    return rf"${s.mean:.{DIGITS}f} \pm {s.std:.{DIGITS}f}$"


_LATEX_SPECIAL = {
    "\\": r"\textbackslash{}",
    "&": r"\&",
    "%": r"\%",
    "$": r"\$",
    "#": r"\#",
    "_": r"\_",
    "{": r"\{",
    "}": r"\}",
    "~": r"\textasciitilde{}",
    "^": r"\textasciicircum{}",
    "†": r"$^\dagger$",
    "±": r"$\pm$",
    "α": r"$\alpha$",
}


def latex_escape(text: str) -> str:
    return "".join(_LATEX_SPECIAL.get(ch, ch) for ch in text)


def _number(v: object) -> float | None:
    return float(v) if isinstance(v, int | float) and not isinstance(v, bool) else None


def _at(row: Sequence[float | None], j: int) -> float | None:
    return row[j] if j < len(row) else None


def _row_mean(row: Sequence[float | None]) -> float | None:
    return stat(row).mean
