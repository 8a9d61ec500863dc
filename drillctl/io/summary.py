"""One row per controller: the measured numbers beside the paper's (the columns: docs/results.md)."""
from __future__ import annotations

import math
import os
from pathlib import Path
from typing import Mapping

import pandas as pd

from ..core.metrics import summary_metrics
from ..core.plant import Plant
from ..core.simulate import Trace
from ..atomic import atomic_path

__all__ = ["summary_table", "write_summary", "relative_difference_pct"]


def relative_difference_pct(measured: float, paper: float) -> float:
    """100 (measured − paper) / |paper| [%]; NaN when ``paper`` is 0 or NaN."""
    if paper == 0 or math.isnan(paper):
        return float("nan")
    return 100.0 * (measured - paper) / abs(paper)


def summary_table(scenario: str, traces: Mapping[str, Trace], plant: Plant,
                  paper: Mapping[str, Mapping[str, float]] | None = None) -> pd.DataFrame:
    """Summary of the runs of one scenario.

    Columns: scenario, controller, Jx (Q-weighted, see :func:`drillctl.core.metrics.summary_metrics`),
    Eu [J], t_end [s], p2p_body0 [rad], p2p_body{n-1} [rad], converged, ctrl_us [µs], events,
    status. For every metric that ``paper`` gives for some controller, two columns follow
    that metric: ``paper_<metric>`` (the paper's value, NaN for a controller it does not give)
    and ``delta_<metric>_pct`` = 100 (measured − paper)/|paper| [%].

    Parameters
    ----------
    scenario : scenario name, repeated on every row.
    traces : controller name → its run, one row each in this order.
    plant : the simulated plant.
    paper : controller name → {metric: paper value}, e.g. ``{"adaptive": {"Jx": 91.73}}``;
        a metric must be one of the numeric columns above. Controllers not in ``traces``
        are ignored.
    """
    rows = []
    for name, tr in traces.items():
        row = {"scenario": scenario, "controller": name}
        row.update(summary_metrics(tr, plant))
        row["status"] = tr.status
        rows.append(row)
    df = pd.DataFrame(rows)
    if df.empty:
        return df
    paper = paper or {}
    numeric = [c for c in df.columns if c not in ("scenario", "controller", "status", "converged")]
    metrics: list[str] = []
    for values in paper.values():
        for metric in values:
            if metric not in numeric:
                raise ValueError(f"paper metric {metric!r} is not a summary column; known: {numeric}")
            if metric not in metrics:
                metrics.append(metric)
    for metric in metrics:
        ref = [float(paper.get(name, {}).get(metric, math.nan)) for name in df["controller"]]
        delta = [relative_difference_pct(m, p) for m, p in zip(df[metric].astype(float), ref)]
        at = df.columns.get_loc(metric) + 1
        df.insert(at, f"paper_{metric}", ref)
        df.insert(at + 1, f"delta_{metric}_pct", delta)
    return df


def write_summary(path: str | os.PathLike[str], df: pd.DataFrame) -> Path:
    """Write ``df`` as CSV (no index) atomically: temporary file, fsync, rename."""
    path = Path(path)
    with atomic_path(path) as tmp:
        with open(tmp, "w", newline="", encoding="utf-8") as fh:
            df.to_csv(fh, index=False)
    return path
