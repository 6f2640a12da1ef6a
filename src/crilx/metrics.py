"""Continual-learning metrics on a result matrix R (Kemker et al. 2018, plus BWT and forgetting).

R[i][j] is a metric (accuracy or success) on task j after learning task i, 0-based here:
row 0 is "after task 1". Rows may be shorter than the task count, and entries above the
diagonal are None (lists) or NaN (arrays). A run that stopped early simply has fewer rows;
every metric is then taken over the tasks it did learn.

Undefined is None, never NaN or 0: an Omega over N = 1 sums nothing, and a zero ideal
cannot normalise. A missing entry of R is left out of its sum (the mean is over the terms
that exist), and a metric with no terms left is None.

alpha_ideal, the offline (joint) model's score, is either
- a scalar: the offline model's mean over tasks; every entry is divided by it, or
- a per-task vector: Omega_base uses R[i][1] / alpha_1 and Omega_all uses
  mean_{j<=i} R[i][j] / alpha_j, so each task is measured against its own ceiling.
If an ideal that a metric needs is None or below `min_ideal`, that metric is None: dividing by
a figure near zero makes a ratio of noise (one success in 30 episodes as the ideal turns one
lucky episode into an Omega of 3). The report uses MIN_IDEAL and says so in a footnote.
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Sequence
from typing import Any

import numpy as np

Matrix = Sequence[Sequence[float | None]] | np.ndarray
Ideal = float | Sequence[float | None] | np.ndarray | None

MIN_IDEAL = 0.3  # an alpha_ideal below this cannot normalise (its relative standard error at 30 episodes > 0.28)


def as_matrix(R: Matrix) -> np.ndarray:
    """(rows, tasks) float array with NaN for undefined; trailing rows without data are dropped."""
    if isinstance(R, np.ndarray):
        arr = np.array(R, dtype=float, ndmin=2)
        if arr.ndim != 2:
            raise ValueError(f"R must be 2-D, got shape {arr.shape}")
    else:
        rows = [list(r) if r is not None else [] for r in R]
        width = max((len(r) for r in rows), default=0)
        arr = np.full((len(rows), width), np.nan)
        for i, row in enumerate(rows):
            for j, v in enumerate(row):
                arr[i, j] = _to_float(v)
    arr[~np.isfinite(arr)] = np.nan
    keep = len(arr)
    while keep > 0 and np.isnan(arr[keep - 1]).all():
        keep -= 1
    return arr[:keep]


def omega_base(R: Matrix, alpha_ideal: Ideal, min_ideal: float = 0.0) -> float | None:
    """How well the first task is retained while later tasks are learned, relative to the ideal."""
    arr = as_matrix(R)
    n = arr.shape[0]
    if n < 2:
        return None
    ideal = _ideal_vector(alpha_ideal, n, min_ideal)
    if ideal is None or math.isnan(ideal[0]):
        return None
    return _mean(arr[i, 0] / ideal[0] for i in range(1, n))


def omega_new(R: Matrix) -> float | None:
    """How well each new task is learned right after training on it (plasticity)."""
    arr = as_matrix(R)
    n = arr.shape[0]
    if n < 2:
        return None
    return _mean(arr[i, i] for i in range(1, n) if i < arr.shape[1])


def omega_all(R: Matrix, alpha_ideal: Ideal, min_ideal: float = 0.0) -> float | None:
    """Overall retention: the mean over learned tasks after each task, relative to the ideal."""
    arr = as_matrix(R)
    n = arr.shape[0]
    if n < 2:
        return None
    ideal = _ideal_vector(alpha_ideal, n, min_ideal)
    if ideal is None:
        return None
    terms: list[float | None] = []
    for i in range(1, n):
        row = arr[i, : min(i + 1, arr.shape[1])]
        defined = [j for j in range(len(row)) if not math.isnan(row[j])]
        if any(math.isnan(ideal[j]) for j in defined):
            return None
        terms.append(_mean(row[j] / ideal[j] for j in defined))
    return _mean(terms)


def final_average(R: Matrix) -> float | None:
    """Mean of the last row's defined entries; an offline run's single row covers every task."""
    arr = as_matrix(R)
    if arr.shape[0] == 0:
        return None
    return _mean(arr[-1])


def bwt(R: Matrix) -> float | None:
    """Backward transfer: how the final model scores on old tasks against when each was new."""
    arr = as_matrix(R)
    n = arr.shape[0]
    if n < 2:
        return None
    return _mean(arr[n - 1, j] - arr[j, j] for j in range(n - 1) if j < arr.shape[1])


def forgetting(R: Matrix) -> list[float | None]:
    """f_j = best score task j ever had before the last task, minus its final score; j < N."""
    arr = as_matrix(R)
    n = arr.shape[0]
    out: list[float | None] = []
    for j in range(max(n - 1, 0)):
        if j >= arr.shape[1]:
            out.append(None)
            continue
        before = [v for v in arr[j : n - 1, j] if not math.isnan(v)]
        last = arr[n - 1, j]
        out.append(None if not before or math.isnan(last) else float(max(before) - last))
    return out


def summarize(R: Matrix, alpha_ideal: Ideal, min_ideal: float = 0.0) -> dict[str, Any]:
    """Every metric of one run, JSON-ready (floats or None, never NaN)."""
    arr = as_matrix(R)
    f = forgetting(arr)
    return {
        "omega_base": omega_base(arr, alpha_ideal, min_ideal),
        "omega_new": omega_new(arr),
        "omega_all": omega_all(arr, alpha_ideal, min_ideal),
        "final_average": final_average(arr),
        "bwt": bwt(arr),
        "forgetting": f,
        "forgetting_mean": _mean(f),
        "tasks_learned": int(arr.shape[0]),
    }


def _ideal_vector(alpha_ideal: Ideal, n: int, min_ideal: float = 0.0) -> np.ndarray | None:
    """Per-task ideal for the first n tasks, NaN where it cannot normalise (not positive, or below
    `min_ideal`); None if there is none."""
    if alpha_ideal is None:
        return None
    if np.ndim(alpha_ideal) == 0:
        values = np.full(n, _to_float(alpha_ideal))  # type: ignore[arg-type]
    else:
        given = [_to_float(v) for v in alpha_ideal]  # type: ignore[union-attr]
        if len(given) < n:
            raise ValueError(f"alpha_ideal has {len(given)} entries for {n} tasks")
        values = np.array(given[:n], dtype=float)
    values[~((values > 0) & (values >= min_ideal))] = np.nan
    return values


def _to_float(v: Any) -> float:
    if v is None:
        return math.nan
    f = float(v)
    return f if math.isfinite(f) else math.nan


def _mean(values: Iterable[float | None]) -> float | None:
    kept = [float(v) for v in values if v is not None and math.isfinite(v)]
    return sum(kept) / len(kept) if kept else None
