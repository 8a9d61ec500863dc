"""One row per controller: the measured numbers beside the paper's (the columns: docs/results.md).

:func:`summary_rows` builds the rows without pandas (a run writes them with
:func:`drillctl.io.rows.write_csv`, the same bytes as pandas would write); :func:`summary_table`
is the same as a DataFrame."""
from __future__ import annotations

import math
import os
from pathlib import Path
from typing import TYPE_CHECKING, Any, Mapping

from ..analysis.metrics import bit_metrics, summary_metrics
from ..plant.chain import Plant
from ..sim.simulate import Trace
from .atomic import atomic_path

if TYPE_CHECKING:  # pragma: no cover
    import pandas as pd

__all__ = ["summary_rows", "summary_table", "write_summary", "relative_difference_pct"]


def relative_difference_pct(measured: float, paper: float) -> float:
    """100 (measured − paper) / |paper| [%]; NaN when ``paper`` is 0 or NaN."""
    if paper == 0 or math.isnan(paper):
        return float("nan")
    return 100.0 * (measured - paper) / abs(paper)


def summary_rows(scenario: str, traces: Mapping[str, Trace], plant: Plant,
                 paper: Mapping[str, Mapping[str, float]] | None = None) -> list[dict[str, Any]]:
    """Summary of the runs of one scenario, a dict per controller (see :func:`summary_table`)."""
    rows = []
    for name, tr in traces.items():
        row = {"scenario": scenario, "controller": name}
        row.update(summary_metrics(tr, plant))
        row.update(bit_metrics(tr))                   # a bit-rock run: ROP, WOB, TOB; nothing else
        row["status"] = tr.status
        rows.append(row)
    if not rows:
        return rows
    paper = paper or {}
    numeric = [c for c in rows[0] if c not in ("scenario", "controller", "status", "converged", "steady")]
    metrics: list[str] = []
    for values in paper.values():
        for metric in values:
            if metric not in numeric:
                raise ValueError(f"paper metric {metric!r} is not a summary column; known: {numeric}")
            if metric not in metrics:
                metrics.append(metric)
    if not metrics:
        return rows
    out = []
    for row in rows:
        new: dict[str, Any] = {}
        for key, value in row.items():
            new[key] = value
            if key in metrics:
                ref = float(paper.get(row["controller"], {}).get(key, math.nan))
                new[f"paper_{key}"] = ref
                new[f"delta_{key}_pct"] = relative_difference_pct(float(value), ref)
        out.append(new)
    return out


def summary_table(scenario: str, traces: Mapping[str, Trace], plant: Plant,
                  paper: Mapping[str, Mapping[str, float]] | None = None) -> "pd.DataFrame":
    """Summary of the runs of one scenario.

    Columns: scenario, controller, Jx (Q-weighted, see :func:`drillctl.analysis.metrics.summary_metrics`),
    Eu [J], t_end [s], p2p_body0 [rad], p2p_body{n-1} [rad], converged, ctrl_us [µs], events,
    ssi [-], t_stuck [s], i_peak [A], u_peak [V or N m], t_settle [s], the field metrics ssi_cycles
    [-], Jw [rad²/s], tq_p2p [N m], E_drive [J], steady, and status. For every metric that
    ``paper`` gives for some controller, two columns follow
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
    import pandas as pd

    return pd.DataFrame(summary_rows(scenario, traces, plant, paper))


def write_summary(path: str | os.PathLike[str], df: "pd.DataFrame") -> Path:
    """Write ``df`` as CSV (no index) atomically: temporary file, fsync, rename."""
    path = Path(path)
    with atomic_path(path) as tmp:
        with open(tmp, "w", newline="", encoding="utf-8") as fh:
            df.to_csv(fh, index=False)
    return path
