"""The report's figures: forgetting curve, success bars, replayed images.

Figures are built as `matplotlib.figure.Figure` objects, not through pyplot, so no global
state or display backend is involved and each function returns what it drew.
Colours are fixed per method name so that figures from different sweeps compare.
"""

from __future__ import annotations

import textwrap
import zlib
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path

import numpy as np
from matplotlib.figure import Figure
from matplotlib.image import imread
from matplotlib.ticker import MaxNLocator

from crilx.io import atomic_write
from crilx.report.tables import Stat

METHOD_COLOURS: dict[str, str] = {
    "finetune": "#7f7f7f",
    "dgr": "#1f77b4",
    "tdgr": "#ff7f0e",
    "cril": "#d62728",
    "rehearsal": "#2ca02c",
    "joint": "#000000",
}
_EXTRA_COLOURS = ("#9467bd", "#8c564b", "#e377c2", "#bcbd22", "#17becf", "#393b79", "#637939")
CEILING_COLOUR = "#444444"
SAVE_DPI = 150


@dataclass(frozen=True)
class CurveBand:
    """A method's curve over seeds; `std` is 0 where fewer than two seeds reach a step."""

    method: str
    label: str
    steps: np.ndarray
    mean: np.ndarray
    std: np.ndarray
    seeds: int


@dataclass(frozen=True)
class Reference:
    """A horizontal line, e.g. the offline model's final accuracy."""

    label: str
    value: float
    colour: str


@dataclass(frozen=True)
class BarSeries:
    method: str
    label: str
    stats: tuple[Stat, ...]  # one per bar group


def method_colour(name: str) -> str:
    """A stable colour: fixed for the known methods, and a hash of the name (not `hash`) for others."""
    if name in METHOD_COLOURS:
        return METHOD_COLOURS[name]
    return _EXTRA_COLOURS[zlib.crc32(name.encode()) % len(_EXTRA_COLOURS)]


def mean_curve(
    method: str, curves: Sequence[Sequence[tuple[int, float | None]]], label: str | None = None
) -> CurveBand | None:
    """Mean and sample std over seeds on the union of their steps.

    Each seed is linearly interpolated onto the union grid inside its own step range only,
    so seeds logged at slightly different steps still average, and a shorter seed does not
    pull the tail of the band down.
    """
    cleaned = [c for c in (_clean_curve(c) for c in curves) if len(c[0])]
    if not cleaned:
        return None
    grid = np.unique(np.concatenate([xs for xs, _ in cleaned]))
    values = np.full((len(cleaned), len(grid)), np.nan)
    for k, (xs, ys) in enumerate(cleaned):
        inside = (grid >= xs[0]) & (grid <= xs[-1])
        values[k, inside] = np.interp(grid[inside], xs, ys)
    count = np.sum(~np.isnan(values), axis=0)
    mean = np.nansum(values, axis=0) / count
    dev = np.nansum((values - mean) ** 2, axis=0)
    std = np.where(count > 1, np.sqrt(dev / np.maximum(count - 1, 1)), 0.0)
    return CurveBand(method, label or method, grid, mean, std, len(cleaned))


def forgetting_curve_figure(
    bands: Sequence[CurveBand],
    boundaries: Sequence[int],
    task_names: Sequence[str],
    references: Sequence[Reference] = (),
) -> Figure:
    fig = Figure(figsize=(10.0, 4.8), layout="constrained")
    ax = fig.add_subplot()
    for t, step in enumerate(boundaries):
        ax.axvline(step, color="0.6", linewidth=0.8, linestyle=":", zorder=0)
        ax.annotate(
            f"T({t + 1})",
            xy=(step, 1.0),
            xycoords=("data", "axes fraction"),
            xytext=(3, -3),
            textcoords="offset points",
            ha="left",
            va="top",
            fontsize=8,
            color="0.35",
        )
    _draw_bands(ax, bands, references)
    ax.set_xlim(left=min([0, *boundaries]))
    _style(ax, "training step", "held-out accuracy on all learned tasks", "Forgetting curve (mean ± std over seeds)")
    if task_names:
        key = ", ".join(f"T({i + 1}) {name}" for i, name in enumerate(task_names))
        ax.text(
            0.0, -0.16, "\n".join(textwrap.wrap(key, 130)),
            transform=ax.transAxes, fontsize=7, color="0.35", va="top",
        )  # fmt: skip
    return fig


def _style(ax, xlabel: str, ylabel: str, title: str) -> None:
    """The look every line figure shares: labels, a light y grid, no top or right spine, the legend outside."""
    ax.set_xlabel(xlabel)
    ax.set_ylabel(ylabel)
    ax.set_title(title)
    ax.grid(axis="y", color="0.9", linewidth=0.6)
    ax.spines[["top", "right"]].set_visible(False)
    ax.legend(loc="upper left", bbox_to_anchor=(1.01, 1.0), fontsize=8, frameon=False)


def _draw_bands(ax, bands: Sequence[CurveBand], references: Sequence[Reference], marker: str | None = None) -> None:
    """Each method's mean with a ±std band clipped to [0, 1], and the references as dashed lines, on a 0-1 axis."""
    for band in bands:
        colour = method_colour(band.method)
        ax.plot(band.steps, band.mean, color=colour, linewidth=1.6, marker=marker, markersize=3,
                label=f"{band.label} (n={band.seeds})")
        if np.any(band.std > 0):
            lo, hi = np.clip(band.mean - band.std, 0, 1), np.clip(band.mean + band.std, 0, 1)
            ax.fill_between(band.steps, lo, hi, color=colour, alpha=0.18, linewidth=0)
    for ref in references:
        ax.axhline(ref.value, color=ref.colour, linestyle="--", linewidth=1.0, label=ref.label)
    ax.set_ylim(0.0, 1.08)


def success_bars_figure(
    groups: Sequence[str],
    series: Sequence[BarSeries],
    ceiling: tuple[str, Sequence[Stat]] | None = None,
    ylabel: str = "success rate",
) -> Figure:
    """Grouped bars (one group per task plus 'all'), std error bars; the ceiling as a black tick."""
    fig = Figure(
        figsize=(min(12.0, max(6.0, 1.0 + 0.25 * len(groups) * max(1, len(series)))), 4.5), layout="constrained"
    )
    ax = fig.add_subplot()
    x = np.arange(len(groups))
    width = 0.8 / max(1, len(series))
    for k, s in enumerate(series):
        means = np.array([np.nan if st.mean is None else st.mean for st in s.stats])
        errs = np.array([np.nan if st.std is None else st.std for st in s.stats])
        offset = (k - (len(series) - 1) / 2) * width
        ax.bar(
            x + offset, means, width * 0.92, yerr=errs, capsize=2,
            color=method_colour(s.method), label=s.label, error_kw={"elinewidth": 0.8},
        )  # fmt: skip
    if ceiling is not None:
        name, stats = ceiling
        for g, st in enumerate(stats):
            if st.mean is not None:
                ax.hlines(st.mean, g - 0.44, g + 0.44, color=CEILING_COLOUR, linewidth=1.4, linestyle="--",
                          label=f"{name} (ceiling)" if g == 0 else None)  # fmt: skip
    ax.set_xticks(x, groups, rotation=30, ha="right", fontsize=8)
    ax.set_ylim(0.0, 1.08)
    ax.set_ylabel(ylabel)
    ax.set_title(f"Final {ylabel} per task (mean ± std over seeds)")
    ax.grid(axis="y", color="0.9", linewidth=0.6)
    ax.set_axisbelow(True)
    ax.spines[["top", "right"]].set_visible(False)
    ax.legend(fontsize=8, ncols=min(len(series) + 1, 4), loc="upper center", bbox_to_anchor=(0.5, -0.28), frameon=False)
    return fig


def fidelity_figure(series: dict[str, dict[str, list[tuple[int, float]]]],
                    metrics: Sequence[tuple[str, str]]) -> Figure:
    """One panel per fidelity figure: per method, its mean over earlier tasks and seeds against the stage.

    series: method -> figure key -> [(task about to be trained, 1-based), value]."""
    fig = Figure(figsize=(3.2 * len(metrics), 3.2), layout="constrained")
    axes = fig.subplots(1, len(metrics), squeeze=False)[0]
    for ax, (key, title) in zip(axes, metrics, strict=True):
        for method, per_key in series.items():
            pts = sorted(per_key.get(key, []))
            if not pts:
                continue
            stages = sorted({s for s, _ in pts})
            means = [np.mean([v for s, v in pts if s == st]) for st in stages]
            ax.plot(stages, means, marker="o", color=method_colour(method), label=method)
        ax.set_title(title, fontsize=10)
        ax.set_xlabel("before task")
        ax.xaxis.set_major_locator(MaxNLocator(integer=True))
        if key not in ("kid", "variety"):
            ax.set_ylim(-0.03, 1.03)  # shares and distances of distributions
        if key == "variety":
            ax.axhline(1.0, color="0.6", linewidth=0.8, linestyle="--")  # as varied as the real first frames
        ax.grid(color="0.9", linewidth=0.6)
        ax.spines[["top", "right"]].set_visible(False)
    axes[0].legend(fontsize=8, frameon=False)
    return fig


def replay_figure(panels: Sequence[tuple[str, Path]]) -> Figure:
    """Replay diagnostics stacked top to bottom, each under its title, at their own aspect ratio."""
    images = [imread(path) for _, path in panels]
    # wide enough to show the widest image near its own pixels at the saved dpi, within reason
    width = min(40.0, max(8.0, max(img.shape[1] for img in images) / SAVE_DPI))
    heights = [width * img.shape[0] / img.shape[1] for img in images]
    fig = Figure(figsize=(width, sum(heights) + 0.45 * len(images)), layout="constrained")
    axes = fig.subplots(len(images), 1, squeeze=False, height_ratios=heights)[:, 0]
    for ax, (title, _), img in zip(axes, panels, images, strict=True):
        ax.imshow(img, interpolation="nearest")
        ax.set_title(title, fontsize=10, loc="left")
        ax.set_axis_off()
    return fig


def save_figure(fig: Figure, out: Path, stem: str, formats: Sequence[str] = ("png", "pdf")) -> list[Path]:
    """Write each format atomically; metadata without dates so reruns give identical files."""
    written = []
    for fmt in formats:
        meta = {"CreationDate": None} if fmt == "pdf" else {"Software": None}
        written.append(
            atomic_write(
                out / f"{stem}.{fmt}",
                lambda f, fmt=fmt, meta=meta: fig.savefig(f, format=fmt, dpi=SAVE_DPI, metadata=meta, bbox_inches="tight"),
            )
        )
    return written


def _clean_curve(points: Sequence[tuple[int, float | None]]) -> tuple[np.ndarray, np.ndarray]:
    """Sorted by step, one value per step (the last logged), undefined points dropped."""
    by_step: dict[int, float] = {}
    for step, acc in points:
        if acc is not None and np.isfinite(acc):
            by_step[int(step)] = float(acc)
    steps = sorted(by_step)
    return np.array(steps, dtype=float), np.array([by_step[s] for s in steps], dtype=float)


def stage_curve_figure(bands: Sequence[CurveBand], task_names: Sequence[str], ylabel: str,
                       references: Sequence[Reference] = ()) -> Figure:
    """A metric averaged over the learned tasks after each task: the paper's forgetting curve drawn at task
    ends, the only points where closed-loop success is measured."""
    fig = Figure(figsize=(8.0, 4.4), layout="constrained")
    ax = fig.add_subplot()
    _draw_bands(ax, bands, references, marker="o")
    ax.xaxis.set_major_locator(MaxNLocator(integer=True))
    _style(ax, "tasks learned", f"{ylabel} on all learned tasks", f"{ylabel.capitalize()} after each task (mean ± std over seeds)")
    if task_names:
        key = ", ".join(f"T({i + 1}) {name}" for i, name in enumerate(task_names))
        ax.text(0.0, -0.16, "\n".join(textwrap.wrap(key, 110)), transform=ax.transAxes, fontsize=7,
                color="0.35", va="top")
    return fig


def matrix_heatmaps_figure(panels: Sequence[tuple[str, np.ndarray]], metric: str) -> Figure:
    """One lower-triangular R (or S) per method, mean over seeds: row i is after task i, column j is task j."""
    cols = min(4, max(1, len(panels)))
    rows = -(-len(panels) // cols)
    n = max((m.shape[1] for _, m in panels), default=1)
    cell = 0.32 if n > 5 else 0.6
    fig = Figure(figsize=(cols * (1.2 + cell * n), rows * (1.1 + cell * n)), layout="constrained")
    axes = fig.subplots(rows, cols, squeeze=False)
    image = None
    for ax, (title, matrix) in zip(axes.flat, panels):
        shown = np.ma.masked_invalid(np.asarray(matrix, dtype=float))
        image = ax.imshow(shown, vmin=0.0, vmax=1.0, cmap="viridis", interpolation="nearest")
        for (i, j), v in np.ndenumerate(matrix):
            if np.isfinite(v):
                ax.text(j, i, f"{v:.2f}"[1:] if v < 1 else "1", ha="center", va="center",
                        fontsize=6 if n > 5 else 8, color="white" if v < 0.6 else "black")
        ticks = np.arange(matrix.shape[1])
        ax.set_xticks(ticks, [str(t + 1) for t in ticks], fontsize=7)
        ax.set_yticks(np.arange(matrix.shape[0]), [str(t + 1) for t in range(matrix.shape[0])], fontsize=7)
        ax.set_xlabel("task", fontsize=8)
        ax.set_ylabel("after task", fontsize=8)
        ax.set_title(title, fontsize=9)
    for ax in list(axes.flat)[len(panels):]:
        ax.set_axis_off()
    if image is not None:
        fig.colorbar(image, ax=axes, shrink=0.6, label=metric)
    return fig


def memory_figure(series: Sequence[tuple[str, Sequence[float]]]) -> Figure:
    """MB each method keeps after each task (mean over seeds), log scale: the paper's storage argument, in which
    rehearsal grows with every task and a generator's weights stay the same size."""
    fig = Figure(figsize=(7.0, 4.0), layout="constrained")
    ax = fig.add_subplot()
    for method, mb in series:
        ax.plot(np.arange(1, len(mb) + 1), mb, color=method_colour(method), marker="o", markersize=3,
                linewidth=1.6, label=method)
    ax.set_yscale("log")
    ax.xaxis.set_major_locator(MaxNLocator(integer=True))
    _style(ax, "tasks learned", "MB kept between tasks", "Memory each method keeps (mean over seeds)")
    return fig
