"""Intervals the report prints beside its means: Wilson for success proportions, a seed bootstrap for ratios.

A success rate from 30 episodes has a standard error of up to 0.09, so a table that shows it without an
interval invites reading noise. A ratio to rehearsal is only shown where rehearsal's figure is not near zero
(the same floor as alpha_ideal), since a ratio over a figure near zero is noise too.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np

from crilx.metrics import MIN_IDEAL

Z95 = 1.959964


def wilson(successes: int, n: int, z: float = Z95) -> tuple[float, float] | None:
    """95% Wilson score interval of a proportion; None for n = 0. Stays inside [0, 1] at 0 and n."""
    if n <= 0:
        return None
    p = successes / n
    denom = 1 + z * z / n
    centre = (p + z * z / (2 * n)) / denom
    half = z * math.sqrt(p * (1 - p) / n + z * z / (4 * n * n)) / denom
    return max(0.0, centre - half), min(1.0, centre + half)


# two-sided 95% Student t quantiles by degrees of freedom (1..30); beyond, the normal's
_T95 = (12.706, 4.303, 3.182, 2.776, 2.571, 2.447, 2.365, 2.306, 2.262, 2.228, 2.201, 2.179, 2.160, 2.145, 2.131,
        2.120, 2.110, 2.101, 2.093, 2.086, 2.080, 2.074, 2.069, 2.064, 2.060, 2.056, 2.052, 2.048, 2.045, 2.042)


def mean_interval(values: Sequence[float], lo: float = 0.0, hi: float = 1.0) -> tuple[float, float, float] | None:
    """Mean over seeds with its 95% t interval, clipped to [lo, hi]; None with fewer than 2 values.

    Seeds are the unit of replication (each trains its own policy), so a figure pooled over tasks is
    given this interval rather than a Wilson interval that would treat every episode as one draw."""
    v = np.asarray([x for x in values if x is not None and np.isfinite(x)], float)
    if len(v) < 2:
        return None
    half = (_T95[len(v) - 2] if len(v) - 1 <= len(_T95) else Z95) * v.std(ddof=1) / math.sqrt(len(v))
    return float(v.mean()), max(lo, float(v.mean() - half)), min(hi, float(v.mean() + half))


def ratio_interval(
    num: Sequence[float], den: Sequence[float], draws: int = 4000, seed: int = 0, floor: float = MIN_IDEAL
) -> tuple[float, float, float] | None:
    """mean(num) / mean(den) with a 95% percentile interval from resampling each side's seeds.

    None when either side is empty or the denominator's mean is below `floor`; the interval's ends are None
    when either side has fewer than 2 seeds (nothing to resample)."""
    a, b = np.asarray(num, float), np.asarray(den, float)
    a, b = a[np.isfinite(a)], b[np.isfinite(b)]
    if not len(a) or not len(b) or b.mean() < floor:
        return None
    ratio = float(a.mean() / b.mean())
    if len(a) < 2 or len(b) < 2:
        return ratio, None, None  # type: ignore[return-value]
    rng = np.random.default_rng(seed)
    ra = a[rng.integers(0, len(a), (draws, len(a)))].mean(1)
    rb = b[rng.integers(0, len(b), (draws, len(b)))].mean(1)
    ok = rb > 0
    lo, hi = np.percentile(ra[ok] / rb[ok], [2.5, 97.5])
    return ratio, float(lo), float(hi)
