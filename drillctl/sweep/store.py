"""The summary store of a sweep whose points keep only their summary rows (``store: summary``,
the default with ``sample:``; issue #26).

Layout of the output folder::

    <out>/journal.jsonl      a line per point as it finishes: its id, index, scenario hash and rows
    <out>/summary.parquet    every finished point's rows, in point order (pyarrow, zstd)
    <out>/summary.csv        the same table, for sweeps of at most CSV_MAX_POINTS points

The journal is the record while the sweep runs: the sweep's process appends one line per point
with a single ``write`` on a file opened for appending, so a process killed at any moment (even
SIGKILL: the kernel keeps what was written) leaves every finished point but the one being
written, whose partial line a reader drops. When the sweep ends (or is interrupted) the
journal's rows and those of the previous summary.parquet are written to a new summary.parquet
(by rename), and only then is the journal emptied; a point in both is read once. Resuming reads
the two and skips every point recorded with the scenario hash it has now.

Rows carry no wall times (``wall_s``, ``ctrl_us``): the same sweep file gives the same bytes of
summary.parquet however it was computed, interrupted or resumed, on any number of workers.
"""
from __future__ import annotations

import json
import math
import os
from pathlib import Path
from typing import TYPE_CHECKING, Any, Iterator

from ..io.atomic import atomic_path

if TYPE_CHECKING:  # pragma: no cover
    import pandas as pd

__all__ = ["JOURNAL", "PARQUET", "CSV_MAX_POINTS", "TIMING_COLUMNS", "Journal", "recorded", "read_table",
           "compact"]

JOURNAL = "journal.jsonl"
PARQUET = "summary.parquet"
#: summary.csv is written besides summary.parquet for sweeps of at most this many points
CSV_MAX_POINTS = 20_000
#: columns that differ from one computation of a point to the next; not stored
TIMING_COLUMNS = ("wall_s", "ctrl_us")


def _clean(v: Any) -> Any:
    """A value as JSON keeps it (NaN as null: JSON has no NaN)."""
    if isinstance(v, float) and not math.isfinite(v):
        return None if math.isnan(v) else v
    if hasattr(v, "item"):                      # a numpy scalar
        return _clean(v.item())
    return v


class Journal:
    """The journal of a sweep's finished points, opened for appending."""

    def __init__(self, out_dir: Path):
        self.path = Path(out_dir) / JOURNAL
        self._fd = os.open(self.path, os.O_WRONLY | os.O_APPEND | os.O_CREAT, 0o644)
        if os.fstat(self._fd).st_size:          # a partial last line (a killed writer): end it
            with open(self.path, "rb") as fh:
                fh.seek(-1, os.SEEK_END)
                if fh.read(1) != b"\n":
                    os.write(self._fd, b"\n")

    def append(self, point_id: str, index: int, scenario_sha: str, rows: list[dict[str, Any]]) -> None:
        """Record one finished point (one write of one line)."""
        rows = [{k: _clean(v) for k, v in r.items() if k not in TIMING_COLUMNS} for r in rows]
        line = json.dumps({"point_id": point_id, "point": index, "scenario_sha": scenario_sha, "rows": rows},
                          separators=(",", ":"))               # ±inf as Infinity, which json reads back
        data = memoryview(line.encode() + b"\n")
        while data:                             # a short write (a full disk) writes the rest or raises
            data = data[os.write(self._fd, data):]

    def close(self) -> None:
        if self._fd >= 0:
            os.close(self._fd)
            self._fd = -1


def _journal_entries(out_dir: Path) -> Iterator[dict]:
    """The journal's complete lines (a partial or damaged one is dropped)."""
    path = Path(out_dir) / JOURNAL
    if not path.exists():
        return
    with open(path, "rb") as fh:
        for line in fh:
            if not line.endswith(b"\n"):
                break
            try:
                entry = json.loads(line)
            except ValueError:
                continue
            if isinstance(entry, dict) and {"point_id", "point", "scenario_sha", "rows"} <= set(entry):
                yield entry


def _parquet(path: Path, columns: list[str] | None = None):
    """summary.parquet as an Arrow table, or None when it is absent or cannot be read (cut short,
    damaged, without the store's columns): its points are then computed again."""
    if not path.exists():
        return None
    import pyarrow as pa
    import pyarrow.parquet as pq

    try:
        return pq.read_table(path, columns=columns)
    except (OSError, ValueError, pa.ArrowException):
        return None


def recorded(out_dir: Path) -> dict[str, tuple[str, bool]]:
    """Point id -> (the key it was computed with, whether it failed), of every point in
    summary.parquet and the journal (the journal's, newer, wins)."""
    from ..errors import POINT_FAILED

    out: dict[str, tuple[str, bool]] = {}
    path = Path(out_dir) / PARQUET
    t = _parquet(path, ["point_id", "scenario_sha", "status"])
    if t is not None:
        t = t.to_pydict()
        for pid, sha, status in zip(t["point_id"], t["scenario_sha"], t["status"]):
            failed = out.get(pid, ("", False))[1] or status in POINT_FAILED
            out[pid] = (sha, failed)
    for e in _journal_entries(out_dir):
        out[e["point_id"]] = (e["scenario_sha"], any(r.get("status") in POINT_FAILED for r in e["rows"]))
    return out


def _journal_frame(out_dir: Path) -> "pd.DataFrame":
    """The journal's rows, of each point its last entry only (a point recomputed after a change of
    the file's controllers keeps none of its old rows)."""
    import pandas as pd

    last = {e["point_id"]: e for e in _journal_entries(out_dir)}
    rows = [{**r, "point_id": e["point_id"], "point": e["point"], "scenario_sha": e["scenario_sha"]}
            for e in last.values() for r in e["rows"]]
    return pd.DataFrame(rows)


def read_table(out_dir: Path) -> "pd.DataFrame":
    """summary.parquet and the journal as one table, a point's newest rows only, in point order."""
    import pandas as pd

    journal = _journal_frame(out_dir)
    parts = []
    t = _parquet(Path(out_dir) / PARQUET)
    if t is not None and "point_id" in t.column_names:
        old = t.to_pandas()                     # a point in the journal is newer: all its rows are
        parts.append(old[~old["point_id"].isin(journal["point_id"])] if not journal.empty else old)
    parts = [p for p in (*parts, journal) if not p.empty]
    if not parts:
        return pd.DataFrame()
    table = pd.concat(parts, ignore_index=True) if len(parts) > 1 else parts[0]
    return table.sort_values("point", kind="stable").reset_index(drop=True)


def compact(out_dir: Path, index_of: dict[str, int], columns: list[str], n_points: int,
            controllers: list[str] | tuple[str, ...] | None = None) -> list[Path]:
    """Write summary.parquet (and summary.csv for a small sweep) from the previous one and the
    journal, then empty the journal. ``index_of``: point id -> index of every point of this
    sweep: rows of other points (from before a change of the file) are dropped, and each point
    takes its index in this sweep (a reordered grid renumbers them); ``columns``: the leading
    columns in order (the others follow sorted by name, then status, message, scenario_sha);
    ``controllers``: those the sweep runs (rows of others are dropped). Nothing is written while
    no point is recorded."""
    table = read_table(out_dir)
    out_dir = Path(out_dir)
    if not table.empty:
        table = table[table["point_id"].isin(index_of.keys())].copy()
        table["point"] = table["point_id"].map(index_of)
        table = table.sort_values("point", kind="stable").reset_index(drop=True)
    if table.empty:
        return []
    if controllers is not None:                 # a controller the file no longer runs
        table = table[table["controller"].isin(controllers)].reset_index(drop=True)
    lead = [c for c in columns if c in table.columns]
    tail = [c for c in ("status", "message", "scenario_sha") if c in table.columns]
    # one column order whatever the order the rows arrived in (an invalid point's rows lack the metrics)
    table = table[lead + sorted(c for c in table.columns if c not in lead and c not in tail) + tail]
    with atomic_path(out_dir / PARQUET) as tmp:
        table.to_parquet(tmp, engine="pyarrow", compression="zstd", index=False)
    files = [out_dir / PARQUET]
    if n_points <= CSV_MAX_POINTS:
        from ..io.summary import write_summary

        files.append(write_summary(out_dir / "summary.csv", table.drop(columns=["scenario_sha"], errors="ignore")))
    else:                                       # an earlier, smaller version of the file wrote one
        (out_dir / "summary.csv").unlink(missing_ok=True)
    (out_dir / JOURNAL).write_bytes(b"")
    return files
