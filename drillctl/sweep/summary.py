"""The tidy table of a sweep (``<out>/summary.csv``): one row per point x controller, in point
order, with the point's values as columns.

The table is rows (dicts, :func:`summary_rows`), written by :mod:`drillctl.io.rows` (the bytes
pandas writes) and made a DataFrame only when asked (:func:`summary_frame`,
:func:`collect_summary`). When every row is at hand (those of the points this call computed and
of the invalid points) no pandas is imported (~0.2 s of CPU the sweep's process would otherwise
spend while its workers compute); the rows of points finished before are read back from their
summary.csv with pandas. ``tests/sweep/test_sweep_summary.py`` checks that a sweep computed in one
call and one resumed write the same file.
"""
from __future__ import annotations

import math
import os
from pathlib import Path
from typing import TYPE_CHECKING, Any, Callable, Mapping

from ..io.rows import Rows
from .plan import Point, SweepPlan, point_dir, read_point_meta

if TYPE_CHECKING:  # pragma: no cover
    import pandas as pd

__all__ = ["summary_rows", "summary_frame", "collect_summary", "write_summary_csv", "failed_points"]

#: point id -> its rows (those this call computed, or its workers' errors)
Extra = Mapping[str, Rows]


def _lead(plan: SweepPlan) -> list[str]:
    return ["point", "point_id", *plan.value_names, "seed", "controller", "Jx", "Eu"]


_TAIL = ["status", "message"]


def _point_rows(plan: SweepPlan, p: Point, extra: Extra | None, read: Callable[[Point], Rows]) -> Rows | None:
    """The summary rows of point ``p``: its invalid rows, those in ``extra``, those of its
    summary.csv (``read``), or None when it is not finished."""
    if p.error:
        return [{"controller": c, "status": "invalid", "message": p.error} for c in plan.controllers]
    if extra and p.point_id in extra:
        return list(extra[p.point_id])
    if read_point_meta(plan.out_dir, p) is None:
        return None
    return read(p)


def _table(plan: SweepPlan, points: list[tuple[Point, Rows]]) -> Rows:
    """The rows of the tidy table: each point's rows led by its index, id, values and seed, the
    columns in the table's order (the lead ones, the others as they first appear, then status
    and message), a gap NaN, every message a string."""
    rows: list[dict[str, Any]] = []
    for p, point_rows in points:
        head = {"point": p.index, "point_id": p.point_id, **{n: p.values.get(n) for n in plan.value_names},
                "seed": p.seed}
        rows += [{**head, **{k: v for k, v in r.items() if k not in head and k != "scenario"}}
                 for r in point_rows]
    present = list(dict.fromkeys(k for r in rows for k in r))
    if "message" in present:
        for r in rows:
            m = r.get("message", math.nan)
            r["message"] = "" if isinstance(m, float) and math.isnan(m) else str(m)
    cols = [c for c in _lead(plan) if c in present]
    cols += [c for c in present if c not in cols and c not in _TAIL] + [c for c in _TAIL if c in present]
    return [{c: r.get(c, math.nan) for c in cols} for r in rows]


class _OnDisk(Exception):
    """A finished point whose rows are in its summary.csv only."""


def _on_disk(p: Point) -> Rows:
    raise _OnDisk(p.point_id)


def _read_back(plan: SweepPlan) -> Callable[[Point], Rows]:
    import pandas as pd

    def read(p: Point) -> Rows:
        return pd.read_csv(point_dir(plan.out_dir, p.point_id) / "summary.csv",
                           converters={"status": str, "message": str}).to_dict("records")
    return read


def summary_rows(plan: SweepPlan, extra: Extra | None = None, *, read_back: bool = True) -> Rows | None:
    """The tidy table as rows: one per point x controller, in point order. Invalid points get
    one row per controller with status ``invalid``; points not finished (interrupted) have no
    rows unless in ``extra`` (point id -> its rows, e.g. those just computed, which are then not
    read back from disk). The rows of the points finished before are read back from their
    summary.csv (pandas); with ``read_back=False`` pandas is not imported and the answer is None
    when there are such points."""
    read = _read_back(plan) if read_back else _on_disk
    try:
        points = [(p, rows) for p in plan.points if (rows := _point_rows(plan, p, extra, read)) is not None]
    except _OnDisk:
        return None
    return _table(plan, points)


def summary_frame(plan: SweepPlan, rows: Rows) -> "pd.DataFrame":
    """The rows as a DataFrame (the columns of an empty table as pandas reads its header)."""
    import pandas as pd

    return pd.DataFrame(rows) if rows else pd.DataFrame(columns=_lead(plan) + _TAIL)


def collect_summary(plan: SweepPlan, extra: Extra | None = None) -> "pd.DataFrame":
    """:func:`summary_rows` as a DataFrame. Its column types are inferred over the whole table
    (not point by point: a column of ints with a gap in one point is a column of floats)."""
    return summary_frame(plan, summary_rows(plan, extra) or [])


def failed_points(rows: Rows) -> int:
    """How many points have a row whose status is a failure (``drillctl.errors.POINT_FAILED``)."""
    from ..errors import POINT_FAILED

    return len({r["point_id"] for r in rows if r["status"] in POINT_FAILED})


def write_summary_csv(path: str | os.PathLike[str], plan: SweepPlan, rows: Rows) -> Path:
    """Write the rows as CSV atomically, with :mod:`drillctl.io.rows` (the bytes pandas writes
    of :func:`summary_frame`); an empty table as its header."""
    from ..io.rows import csv_text, write_csv

    if rows:
        return write_csv(path, rows)
    from ..io.atomic import atomic_path

    path = Path(path)
    with atomic_path(path) as tmp:
        with open(tmp, "w", newline="", encoding="utf-8") as fh:
            fh.write(csv_text([dict.fromkeys(_lead(plan) + _TAIL)]).splitlines(keepends=True)[0])
    return path
