"""Replicates and paired statistics of a sweep (issue #26, first part).

A sweep with ``replicates: k`` runs each point k times, the replicate index a value of its own
(``replicate`` = 0..k−1), so that each replicate has its own noise seed (derived from the sweep's
seed and the point's values by :func:`drillctl.sweep.plan.point_seed`) and every controller of
a replicate runs on the same noise. From the summary this module writes

- ``stats.csv``: per point (its axes but the replicate) and controller, the number of replicates
  that ended ok, the mean and standard deviation of Jx and the Student-t confidence interval of
  the mean, mean ± t_{1−α/2, n−1} s/√n;
- ``paired.csv``: per point and pair of controllers (a, b), the paired differences
  d_r = Jx_a,r − Jx_b,r over the replicates both finished (the same noise: an identical pair
  gives d = 0 exactly), their mean with its t interval, and the win rate of a, the share of
  replicates with d_r < 0, with its Wilson score interval.

The t interval assumes the replicates' Jx (or their differences) are independent and roughly
normal; ``tests/sweep/test_sweep_stats.py`` checks its coverage on synthetic data.
"""
from __future__ import annotations

import math
from itertools import combinations
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

from ..analysis.stats import t_interval, wilson_interval

if TYPE_CHECKING:  # pragma: no cover
    import pandas as pd

__all__ = ["REPLICATE", "replicate_stats", "paired_stats", "write_replicate_stats"]

#: the value a sweep's ``replicates: k`` adds
REPLICATE = "replicate"
def _ok(summary: "pd.DataFrame") -> "pd.DataFrame":
    return summary[(summary["status"] == "ok") & np.isfinite(summary["Jx"].astype(float))]


def replicate_stats(summary: "pd.DataFrame", axes: list[str], metric: str = "Jx") -> "pd.DataFrame":
    """Per value of ``axes`` (the point's axes but the replicate) and controller: n, mean, sd and
    the t interval of ``metric`` over the replicates that ended ok."""
    import pandas as pd

    rows = []
    keys = [*axes, "controller"]
    for key, g in _ok(summary).groupby(keys, sort=False):
        x = g[metric].to_numpy(dtype=float)
        mean, lo, hi = t_interval(x)
        rows.append({**dict(zip(keys, key if isinstance(key, tuple) else (key,))), "n": x.size,
                     f"{metric}_mean": mean, f"{metric}_sd": float(x.std(ddof=1)) if x.size > 1 else math.nan,
                     f"{metric}_ci_low": lo, f"{metric}_ci_high": hi})
    return pd.DataFrame(rows)


def paired_stats(summary: "pd.DataFrame", axes: list[str], controllers: list[str],
                 metric: str = "Jx") -> "pd.DataFrame":
    """Per value of ``axes`` and pair (a, b) of ``controllers`` (in their order): the paired
    differences of ``metric`` over the replicates both ended ok, their mean and t interval, and
    a's win rate (d < 0) with its Wilson interval."""
    import pandas as pd

    ok = _ok(summary)
    rows = []
    groups = ok.groupby(axes, sort=False) if axes else [((), ok)]
    for key, g in groups:
        wide = g.pivot_table(index=REPLICATE, columns="controller", values=metric, aggfunc="first")
        head = dict(zip(axes, key if isinstance(key, tuple) else (key,)))
        for a, b in combinations([c for c in controllers if c in wide.columns], 2):
            d = (wide[a] - wide[b]).dropna().to_numpy(dtype=float)
            mean, lo, hi = t_interval(d)
            rate, rlo, rhi = wilson_interval(int((d < 0).sum()), d.size)
            rows.append({**head, "a": a, "b": b, "n": d.size, f"{metric}_diff_mean": mean,
                         f"{metric}_diff_ci_low": lo, f"{metric}_diff_ci_high": hi,
                         "win_rate_a": rate, "win_ci_low": rlo, "win_ci_high": rhi})
    return pd.DataFrame(rows)


def write_replicate_stats(summary: "pd.DataFrame", axes: list[str], controllers: list[str],
                          out_dir: Path) -> list[Path]:
    """``stats.csv`` and ``paired.csv`` of a sweep with replicates (nothing without them)."""
    from ..io.summary import write_summary

    if REPLICATE not in axes or summary.empty:
        return []
    rest = [a for a in axes if a != REPLICATE]
    out = [write_summary(Path(out_dir) / "stats.csv", replicate_stats(summary, rest))]
    if len(controllers) > 1:
        out.append(write_summary(Path(out_dir) / "paired.csv", paired_stats(summary, rest, controllers)))
    return out
