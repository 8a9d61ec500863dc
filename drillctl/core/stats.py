"""Confidence intervals the statistics of sweeps use (drillctl.sweep.stats) and their figures
draw (``errorbars: ci95``): one definition of each."""
from __future__ import annotations

import math

import numpy as np

__all__ = ["LEVEL", "t_interval", "wilson_interval"]

#: confidence level of every interval
LEVEL = 0.95


def t_interval(x: np.ndarray, level: float = LEVEL) -> tuple[float, float, float]:
    """(mean, low, high): the Student-t confidence interval of the mean of ``x`` (NaN bounds for
    fewer than two values; a zero-width interval when every value is the same).

    Examples
    --------
    >>> m, lo, hi = t_interval(np.array([1.0, 2.0, 3.0]))
    >>> m, round(lo, 4), round(hi, 4)                      # 2 ± 4.303 · 1/√3
    (2.0, -0.4841, 4.4841)
    """
    from scipy.stats import t

    x = np.asarray(x, dtype=float)
    n = x.size
    if n == 0:
        return math.nan, math.nan, math.nan
    mean = float(x.mean())
    if n < 2:
        return mean, math.nan, math.nan
    half = float(t.ppf(0.5 + level / 2, n - 1) * x.std(ddof=1) / math.sqrt(n))
    return mean, mean - half, mean + half


def wilson_interval(wins: int, n: int, level: float = LEVEL) -> tuple[float, float, float]:
    """(rate, low, high): the Wilson score interval of a proportion ``wins`` / ``n``.

    Examples
    --------
    >>> [round(v, 4) for v in wilson_interval(8, 10)]
    [0.8, 0.4902, 0.9433]
    """
    from scipy.stats import norm

    if n == 0:
        return math.nan, math.nan, math.nan
    z = float(norm.ppf(0.5 + level / 2))
    p = wins / n
    centre = (p + z * z / (2 * n)) / (1 + z * z / n)
    half = z / (1 + z * z / n) * math.sqrt(p * (1 - p) / n + z * z / (4 * n * n))
    return p, centre - half, centre + half
