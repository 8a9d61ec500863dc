"""Confidence intervals the statistics of sweeps use (drillctl.sweep.stats) and their figures
draw (``errorbars: ci95``): one definition of each."""
from __future__ import annotations

import math

import numpy as np

__all__ = ["LEVEL", "t_interval", "wilson_interval", "bin_codes", "first_order_index", "first_order_interval",
           "first_order_p", "holm", "two_proportion_p"]

#: confidence level of every interval
LEVEL = 0.95


def t_interval(x: np.ndarray, level: float = LEVEL) -> tuple[float, float, float]:
    """(mean, low, high): the Student-t confidence interval of the mean of ``x`` (NaN bounds for
    fewer than two values; a zero-width interval when every value is the same).

    Parameters
    ----------
    x : numpy.ndarray
        The values.
    level : float, optional
        Confidence level [-].

    Returns
    -------
    mean, low, high : float
        The mean and the interval's bounds, in x's unit.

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

    Parameters
    ----------
    wins : int
        Successes.
    n : int
        Trials.
    level : float, optional
        Confidence level [-].

    Returns
    -------
    rate, low, high : float
        wins / n and the interval's bounds [-]; NaN for n = 0.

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

    Parameters
    ----------
    x : numpy.ndarray
        The values of a parameter, one per sample.
    bins : int
        Number of bins.

    Returns
    -------
    numpy.ndarray
        The bin of each value, int.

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

    Parameters
    ----------
    codes : numpy.ndarray
        The bin of each sample, 0, 1, ... (:func:`bin_codes`).
    y : numpy.ndarray
        The outcome of each sample.

    Returns
    -------
    float
        S [-]; NaN as above.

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
                         level: float = LEVEL) -> tuple[float, float, float, float]:
    """(S, low, high, se): :func:`first_order_index` with its bootstrap standard error ``se``
    (the samples drawn with replacement ``resamples`` times from ``rng``) and the normal
    interval S ± z_{(1+level)/2} se, which holds S by construction. (A percentile interval
    does not: a resample repeats samples, which raises its η² above the (B − 1)/(n − 1) the
    estimator subtracts, so near S = 0 the percentiles lie above the estimate.)

    Parameters
    ----------
    codes : numpy.ndarray
        The bin of each sample, 0, 1, ... (:func:`bin_codes`).
    y : numpy.ndarray
        The outcome of each sample.
    rng : numpy.random.Generator
        Draws the resamples.
    resamples : int, optional
        Number of bootstrap resamples.
    level : float, optional
        Confidence level [-].

    Returns
    -------
    S, low, high, se : float
        The index, the interval's bounds and the bootstrap standard error [-].
    """
    from scipy.stats import norm

    y = np.asarray(y, dtype=float)
    s = first_order_index(codes, y)
    if math.isnan(s):
        return s, math.nan, math.nan, math.nan
    boot = np.empty(resamples)
    for r in range(resamples):                  # one resample at a time: (resamples, n) would be GBs at 10^6
        i = rng.integers(0, y.size, size=y.size)
        boot[r] = first_order_index(codes[i], y[i])
    se = float(np.nanstd(boot, ddof=1))
    half = float(norm.ppf(0.5 + level / 2)) * se
    return s, s - half, s + half, se


def first_order_p(codes: np.ndarray, y: np.ndarray) -> float:
    """The p-value of "y does not depend on the bins" (every bin the same distribution): for a
    0/1 outcome Pearson's χ² test of the B × 2 table, χ² = n η² (the correlation ratio of
    :func:`first_order_index`) with B − 1 degrees of freedom; otherwise the Kruskal-Wallis test
    of the bins' ranks, which a heavy tail (a ratio of two Jx) does not fool as it does the
    F test. NaN where the index is NaN.

    Parameters
    ----------
    codes : numpy.ndarray
        The bin of each sample, 0, 1, ... (:func:`bin_codes`).
    y : numpy.ndarray
        The outcome of each sample.

    Returns
    -------
    float
        The p-value; NaN where the index is NaN.

    Examples
    --------
    >>> round(first_order_p(np.array([0, 0, 1, 1]), np.array([0.0, 0.0, 1.0, 1.0])), 4)  # χ² = 4, 1 dof
    0.0455
    """
    from scipy.special import chdtrc  # chi2.sf(x, k) without scipy.stats' per-call overhead
    from scipy.stats import kruskal

    y = np.asarray(y, dtype=float)
    codes = np.asarray(codes)
    n = y.size
    if math.isnan(first_order_index(codes, y)):
        return math.nan
    B = int(codes.max()) + 1
    if np.isin(y, (0.0, 1.0)).all():
        counts = np.bincount(codes, minlength=B)
        means = np.bincount(codes, weights=y, minlength=B) / np.maximum(counts, 1)
        eta2 = float((counts * (means - y.mean()) ** 2).sum()) / float(((y - y.mean()) ** 2).sum())
        return float(chdtrc(B - 1, n * eta2))
    return float(kruskal(*(y[codes == b] for b in range(B) if (codes == b).any())).pvalue)


def holm(p: np.ndarray) -> np.ndarray:
    """Holm's step-down adjustment of the p-values ``p`` (NaN kept, and not counted): reject
    where the adjusted value < α and the family-wise error rate is at most α.

    Parameters
    ----------
    p : numpy.ndarray
        The p-values (NaN allowed).

    Returns
    -------
    numpy.ndarray
        The adjusted p-values, of p's shape.

    Examples
    --------
    >>> holm(np.array([0.01, 0.04, 0.03, np.nan])).round(2).tolist()
    [0.03, 0.06, 0.06, nan]
    """
    p = np.asarray(p, dtype=float)
    out = np.full(p.shape, math.nan)
    ok = np.flatnonzero(~np.isnan(p))
    order = ok[np.argsort(p[ok], kind="stable")]
    m = order.size
    adjusted = np.minimum(1.0, np.maximum.accumulate((m - np.arange(m)) * p[order]))
    out[order] = adjusted
    return out


def two_proportion_p(k1: int, n1: int, k2: int, n2: int) -> float:
    """Two-sided p-value of "the rates k1/n1 and k2/n2 are the same": the pooled z test (NaN
    when a group is empty; 1 when the pooled rate is 0 or 1).

    Parameters
    ----------
    k1, n1 : int
        Successes and trials of the first group.
    k2, n2 : int
        Successes and trials of the second group.

    Returns
    -------
    float
        The p-value.

    Examples
    --------
    >>> round(two_proportion_p(30, 50, 20, 50), 4)          # z = 0.2 / √(0.25 · 0.04) = 2
    0.0455
    """
    from scipy.stats import norm

    if n1 == 0 or n2 == 0:
        return math.nan
    pooled = (k1 + k2) / (n1 + n2)
    if pooled in (0.0, 1.0):
        return 1.0
    z = (k1 / n1 - k2 / n2) / math.sqrt(pooled * (1 - pooled) * (1 / n1 + 1 / n2))
    return float(2 * norm.sf(abs(z)))
