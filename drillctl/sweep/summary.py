"""The tidy table of a sweep (``<out>/summary.csv``): one row per point x controller, in point
order, with the point's values as columns.

Two ways to the same bytes: :func:`collect_summary`, a DataFrame that reads the rows of the
points finished before this call back from their summary.csv (pandas), and
:func:`summary_rows`, the same table as rows (dicts) without pandas (~0.2 s of CPU the sweep's
process would otherwise spend while its workers compute), possible when every row is at hand:
those of the points this call computed and of the invalid points. :func:`write_summary_csv`
writes whichever it gets. ``tests/test_sweep_summary.py`` checks that both give the same file.
"""
from __future__ import annotations

import math
import os
from pathlib import Path
from typing import TYPE_CHECKING, Any, Mapping

from ..io.rows import Rows
from .plan import Point, SweepPlan, point_dir, read_point_meta

if TYPE_CHECKING:  # pragma: no cover
    import pandas as pd

__all__ = ["collect_summary", "summary_rows", "write_summary_csv", "failed_points"]

#: point id -> its rows (those this call computed, or its workers' errors)
Extra = Mapping[str, Rows]


def _lead(plan: SweepPlan) -> list[str]:
    return ["point", "point_id", *plan.value_names, "seed", "controller", "Jx", "Eu"]


_TAIL = ["status", "message"]


def _invalid_rows(plan: SweepPlan, p: Point) -> Rows:
    return [{"controller": c, "status": "invalid", "message": p.error} for c in plan.controllers]


def _point_frame(plan: SweepPlan, p: Point, extra: Extra | None) -> "pd.DataFrame | None":
    """The summary rows of point ``p`` (None when it is not finished)."""
    import pandas as pd

    if p.error:
        return pd.DataFrame(_invalid_rows(plan, p))
    if extra and p.point_id in extra:
        return pd.DataFrame(extra[p.point_id])
    if read_point_meta(plan.out_dir, p) is None:
        return None
    return pd.read_csv(point_dir(plan.out_dir, p.point_id) / "summary.csv",
                       converters={"status": str, "message": str})


def collect_summary(plan: SweepPlan, extra: Extra | None = None) -> "pd.DataFrame":
    """The tidy table of the sweep as a DataFrame. Invalid points get one row per controller
    with status ``invalid``; points not finished (interrupted) have no rows unless in
    ``extra`` (point id -> its rows, e.g. those just computed, which are then not read back
    from disk)."""
    import pandas as pd

    frames = []
    for p in plan.points:
        df = _point_frame(plan, p, extra)
        if df is None:
            continue
        df = df.drop(columns=[c for c in ("scenario",) if c in df.columns]).copy()
        for i, (k, v) in enumerate(_head(plan, p).items()):
            df.insert(i, k, [v] * len(df))
        frames.append(df)
    if not frames:
        return pd.DataFrame(columns=_lead(plan) + _TAIL)
    out = pd.concat(frames, ignore_index=True)
    if "message" in out.columns:
        out["message"] = ["" if isinstance(m, float) and math.isnan(m) else str(m) for m in out["message"]]
    return out[_order(plan, list(out.columns))]


def _head(plan: SweepPlan, p: Point) -> dict[str, Any]:
    """The columns that lead each row of point ``p``: its index, id, values and seed."""
    return {"point": p.index, "point_id": p.point_id, **{n: p.values.get(n) for n in plan.value_names},
            "seed": p.seed}


def _order(plan: SweepPlan, present: list[str]) -> list[str]:
    """The columns in the table's order: the lead ones, the others as they first appear, then
    status and message."""
    cols = [c for c in _lead(plan) if c in present]
    return cols + [c for c in present if c not in cols and c not in _TAIL] + [c for c in _TAIL if c in present]


def summary_rows(plan: SweepPlan, extra: Extra) -> Rows | None:
    """:func:`collect_summary` as rows, without pandas; None when a finished point's rows are
    on disk only (a point done before this call: its summary.csv is read by
    :func:`collect_summary`)."""
    rows: list[dict[str, Any]] = []
    for p in plan.points:
        if p.error:
            point_rows = _invalid_rows(plan, p)
        elif p.point_id in extra:
            point_rows = list(extra[p.point_id])
        elif read_point_meta(plan.out_dir, p) is None:
            continue
        else:
            return None
        head = _head(plan, p)
        rows += [{**head, **{k: v for k, v in r.items() if k not in head and k != "scenario"}}
                 for r in point_rows]
    present = list(dict.fromkeys(k for r in rows for k in r))
    if "message" in present:
        for r in rows:
            m = r.get("message", math.nan)
            r["message"] = "" if isinstance(m, float) and math.isnan(m) else str(m)
    cols = _order(plan, present)
    return [{c: r.get(c, math.nan) for c in cols} for r in rows]


def failed_points(rows: Rows) -> int:
    """How many points have a row whose status is a failure (``drillctl.errors.POINT_FAILED``)."""
    from ..errors import POINT_FAILED

    return len({r["point_id"] for r in rows if r["status"] in POINT_FAILED})


def write_summary_csv(path: str | os.PathLike[str], plan: SweepPlan, table: "Rows | pd.DataFrame") -> Path:
    """Write the table (rows or a DataFrame) as ``path`` atomically: the same bytes either way."""
    from ..io.rows import csv_text, write_csv

    if not isinstance(table, list):
        from ..io.summary import write_summary

        return write_summary(path, table)
    if table:
        return write_csv(path, table)
    from ..atomic import atomic_path

    path = Path(path)
    with atomic_path(path) as tmp:       # no rows: the header only, as pandas writes it
        with open(tmp, "w", newline="", encoding="utf-8") as fh:
            fh.write(csv_text([dict.fromkeys(_lead(plan) + _TAIL)]).splitlines(keepends=True)[0])
    return path
