"""Confidence intervals the statistics of sweeps use (drillctl.sweep.stats) and their figures
draw (``errorbars: ci95``): one definition of each."""
from __future__ import annotations

import math

import numpy as np

__all__ = ["LEVEL", "t_interval", "wilson_interval", "bin_codes", "first_order_index", "first_order_interval"]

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
    low = 0.0 if wins == 0 else max(0.0, centre - half)                # exactly 0 and 1 at the ends
    return p, low, 1.0 if wins == n else min(1.0, centre + half)


def bin_codes(x: np.ndarray, bins: int) -> np.ndarray:
    """The bin of each value of ``x``: ``bins`` equal-count (quantile) bins of its values, equal
    values always in the same bin; the index of its distinct value when ``x`` takes at most
    ``bins`` values or is not numeric (a choice). Codes are 0, 1, ... without gaps.

    Examples
    --------
    >>> bin_codes(np.array([0.1, 0.9, 0.5, 0.3]), 2).tolist(), bin_codes(np.array([2, 1, 2]), 5).tolist()
    ([0, 1, 1, 0], [1, 0, 1])
    >>> bin_codes(np.array([1.0, 1.0, 1.0, 2.0, 3.0, 4.0]), 2).tolist()     # the tie stays together
    [0, 0, 0, 1, 1, 1]
    """
    x = np.asarray(x)
    values, inverse, counts = np.unique(x, return_inverse=True, return_counts=True)
    inverse = inverse.reshape(-1)
    if values.size <= bins or not np.issubdtype(values.dtype, np.number):
        return inverse
    before = np.cumsum(counts) - counts                   # values below each distinct value
    code_of_value = before * bins // x.size
    return np.unique(code_of_value, return_inverse=True)[1].reshape(-1)[inverse]


def first_order_index(codes: np.ndarray, y: np.ndarray) -> float:
    """The first-order Sobol' index S = Var(E[y | X]) / Var(y) of a parameter X from given data,
    by binning X (``codes``, :func:`bin_codes`): the correlation ratio η² = Σ_b n_b (ȳ_b − ȳ)² /
    Σ (y − ȳ)² (Pearson; as a Sobol' estimator, Plischke, Borgonovo & Smith 2013, "Global
    sensitivity measures from given data"), less its bias under independence, (B − 1)/(n − 1)
    for B bins, adjusted as R² is. Any sample of the box serves (Sobol', Latin hypercube),
    without the N (d + 2) runs of Saltelli's design. NaN when y does not vary, or with fewer
    than two samples a bin on average (n < 2B).

    Examples
    --------
    y = x1 + 2 x2 with independent uniform x1, x2: S_1 = 1/5, S_2 = 4/5.

    >>> rng = np.random.default_rng(0)
    >>> x1, x2 = rng.random(20000), rng.random(20000)
    >>> y = x1 + 2 * x2
    >>> s1, s2 = (first_order_index(bin_codes(x, 20), y) for x in (x1, x2))
    >>> abs(s1 - 0.2) < 0.01, abs(s2 - 0.8) < 0.01
    (True, True)
    """
    y = np.asarray(y, dtype=float)
    n = y.size
    codes = np.asarray(codes)
    B = int(codes.max()) + 1 if n else 0
    total = float(((y - y.mean()) ** 2).sum()) if n else 0.0
    if n < 2 * B or B < 2 or total == 0.0:
        return math.nan
    counts = np.bincount(codes, minlength=B)
    means = np.bincount(codes, weights=y, minlength=B) / np.maximum(counts, 1)
    eta2 = float((counts * (means - y.mean()) ** 2).sum()) / total
    bias = (B - 1) / (n - 1)
    return (eta2 - bias) / (1.0 - bias)


def first_order_interval(codes: np.ndarray, y: np.ndarray, rng: np.random.Generator, resamples: int = 200,
                         level: float = LEVEL) -> tuple[float, float, float]:
    """(S, low, high): :func:`first_order_index` with a percentile bootstrap interval (the
    samples drawn with replacement ``resamples`` times from ``rng``)."""
    y = np.asarray(y, dtype=float)
    s = first_order_index(codes, y)
    if math.isnan(s):
        return s, math.nan, math.nan
    boot = np.empty(resamples)
    for r in range(resamples):                  # one resample at a time: (resamples, n) would be GBs at 10^6
        i = rng.integers(0, y.size, size=y.size)
        boot[r] = first_order_index(codes[i], y[i])
    lo, hi = np.nanquantile(boot, [0.5 - level / 2, 0.5 + level / 2])
    return s, float(lo), float(hi)
