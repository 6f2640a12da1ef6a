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


def ratio_interval(
    num: Sequence[float], den: Sequence[float], draws: int = 4000, seed: int = 0, floor: float = MIN_IDEAL
) -> tuple[float, float, float] | None:
    """mean(num) / mean(den) with a 95% percentile interval from resampling each side's seeds.

    None when either side is empty or the denominator's mean is below `floor`."""
    a, b = np.asarray(num, float), np.asarray(den, float)
    a, b = a[np.isfinite(a)], b[np.isfinite(b)]
    if not len(a) or not len(b) or b.mean() < floor:
        return None
    ratio = float(a.mean() / b.mean())
    if len(a) < 2 and len(b) < 2:
        return ratio, ratio, ratio
    rng = np.random.default_rng(seed)
    ra = a[rng.integers(0, len(a), (draws, len(a)))].mean(1)
    rb = b[rng.integers(0, len(b), (draws, len(b)))].mean(1)
    ok = rb > 0
    lo, hi = np.percentile(ra[ok] / rb[ok], [2.5, 97.5])
    return ratio, float(lo), float(hi)
