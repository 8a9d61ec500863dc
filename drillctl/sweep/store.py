"""The summary store of a sweep whose points keep only their summary rows (``store: summary``,
the default with ``sample:``; issue #26).

Layout of the output folder::

    <out>/journal.jsonl      a line per point as it finishes: its id, index, scenario hash and rows
    <out>/summary.parquet    every finished point's rows, in point order (pyarrow, zstd)
    <out>/summary.parquet.sha256   its sha256 (``sha256sum`` format), written with it: the seal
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

Each row carries the sha256 of its content (``row_sha256``, :func:`row_digest`: its values, its
point's id and scenario hash), computed when its journal line is written and carried unchanged
into summary.parquet. A row is trusted only while it matches: a point with a row that does not
(edited or damaged since drillctl wrote it, or a journal line of the wrong shape) is not
recorded, so a resume computes it again, and :attr:`Store.damaged` says why
(``drillctl report`` refuses such a store). Checking every row of 10^5 points takes seconds,
so summary.parquet is sealed when written: while its bytes are those its seal records, its rows
(each checked before it was written) are trusted without being checked again.
"""
from __future__ import annotations

import errno
import json
import math
import os
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Any, Iterator

from ..io.atomic import atomic_path

if TYPE_CHECKING:  # pragma: no cover
    import pandas as pd

__all__ = ["JOURNAL", "PARQUET", "SEAL", "CSV_MAX_POINTS", "TIMING_COLUMNS", "ROW_SHA", "row_digest", "Journal",
           "Store", "read_store", "recorded", "read_table", "compact"]

JOURNAL = "journal.jsonl"
PARQUET = "summary.parquet"
SEAL = "summary.parquet.sha256"
#: summary.csv is written besides summary.parquet for sweeps of at most this many points
CSV_MAX_POINTS = 20_000
#: columns that differ from one computation of a point to the next; not stored
TIMING_COLUMNS = ("wall_s", "ctrl_us")
#: the column of each row's sha256 (:func:`row_digest`)
ROW_SHA = "row_sha256"
#: what a row's digest leaves out: the digest, and the point's index (a reordered file renumbers it)
_UNSIGNED = (ROW_SHA, "point")


def _clean(v: Any) -> Any:
    """A value as JSON keeps it (NaN as null: JSON has no NaN)."""
    if isinstance(v, float) and not math.isfinite(v):
        return None if math.isnan(v) else v
    if hasattr(v, "item"):                      # a numpy scalar
        return _clean(v.item())
    return v


def _canonical(v: Any) -> Any:
    """A value as the digest sees it: the same whether it went through JSON or Parquet (NaN as
    None, an integral float as the int, a numpy scalar as Python's)."""
    t = type(v)
    if t is str or t is int or t is bool or v is None:
        return v
    if t is float:
        if v != v:                              # NaN
            return None
        return int(v) if v.is_integer() and abs(v) < 2 ** 53 else v
    return _canonical(_clean(v)) if hasattr(v, "item") else v


def row_digest(row: dict[str, Any]) -> str:
    """The sha256 of a row (its ``point_id`` and ``scenario_sha`` among its values), blind to
    what a store's round trip changes: the index ``point``, the absent values (None, NaN) a
    table fills in, and an int read back as a float."""
    import hashlib

    body = []
    for k, v in row.items():
        if k not in _UNSIGNED and (v := _canonical(v)) is not None:
            body.append((str(k), v))
    body.sort()
    return hashlib.sha256(json.dumps(body, separators=(",", ":"), default=str).encode()).hexdigest()


class Journal:
    """The journal of a sweep's finished points, opened for appending."""

    def __init__(self, out_dir: Path):
        self.path = Path(out_dir) / JOURNAL
        try:                                    # never through a link: a file elsewhere is not the store's
            self._fd = os.open(self.path, os.O_WRONLY | os.O_APPEND | os.O_CREAT | os.O_NOFOLLOW, 0o644)
        except OSError as err:
            if err.errno != errno.ELOOP:
                raise
            raise OSError(errno.ELOOP, "it is a symlink; the journal must be a file of the folder itself",
                          str(self.path)) from None
        if os.fstat(self._fd).st_size:          # a partial last line (a killed writer): end it
            with open(self.path, "rb") as fh:
                fh.seek(-1, os.SEEK_END)
                if fh.read(1) != b"\n":
                    os.write(self._fd, b"\n")

    def append(self, point_id: str, index: int, scenario_sha: str, rows: list[dict[str, Any]]) -> None:
        """Record one finished point (one write of one line)."""
        rows = [{k: _clean(v) for k, v in r.items() if k not in TIMING_COLUMNS} for r in rows]
        rows = [{**r, ROW_SHA: row_digest({**r, "point_id": point_id, "scenario_sha": scenario_sha})} for r in rows]
        line = json.dumps({"point_id": point_id, "point": index, "scenario_sha": scenario_sha, "rows": rows},
                          separators=(",", ":"))               # ±inf as Infinity, which json reads back
        data = memoryview(line.encode() + b"\n")
        while data:                             # a short write (a full disk) writes the rest or raises
            data = data[os.write(self._fd, data):]

    def close(self) -> None:
        if self._fd >= 0:
            os.close(self._fd)
            self._fd = -1


#: a journal entry's keys and their types
_ENTRY = {"point_id": str, "point": int, "scenario_sha": str, "rows": list}
#: the types a row's values may have (as JSON and Parquet keep them)
_VALUE = (str, int, float, bool, type(None))


def _row_damage(row: Any, point_id: str, scenario_sha: str) -> str:
    """Why a row of a point cannot be trusted ("" when it can): not a mapping of a controller's
    values, or not the row whose sha256 it carries."""
    if not isinstance(row, dict) or not isinstance(row.get("controller"), str):
        return "a row is not a controller's"
    if not all(isinstance(v, _VALUE) for v in row.values()):
        return f"the row of {row['controller']!r} holds a value that is neither a number nor a text"
    if row.get(ROW_SHA) != row_digest({**row, "point_id": point_id, "scenario_sha": scenario_sha}):
        return f"the row of {row['controller']!r} does not match its sha256 (edited or damaged since it was written)"
    return ""


def _entry_damage(entry: dict) -> str:
    """Why a journal line (a JSON object) cannot be trusted ("" when it can)."""
    for key, kind in _ENTRY.items():
        if not isinstance(entry.get(key), kind) or isinstance(entry.get(key), bool):
            return f"the line has no {key} of type {kind.__name__}"
    return next((why for r in entry["rows"] if (why := _row_damage(r, entry["point_id"], entry["scenario_sha"]))), "")


def _journal_entries(out_dir: Path) -> Iterator[tuple[dict, str]]:
    """The journal's complete lines that are JSON objects, each with why it cannot be trusted
    ("" when it can); a partial last line, or one that is not JSON, is dropped."""
    path = Path(out_dir) / JOURNAL
    if not path.is_file():
        return
    with open(path, "rb") as fh:
        for line in fh:
            if not line.endswith(b"\n"):
                break
            try:
                entry = json.loads(line)
            except ValueError:
                continue
            if isinstance(entry, dict):
                yield entry, _entry_damage(entry)


def _parquet(path: Path):
    """summary.parquet as an Arrow table and the sha256 of its bytes, or (None, "") when it is
    absent; ValueError saying why when it is not a file, cannot be read (cut short, damaged) or
    lacks the store's columns."""
    if not path.exists() and not path.is_symlink():
        return None, ""
    if path.is_symlink() or not path.is_file():
        raise ValueError("is not a regular file")
    import hashlib

    import pyarrow as pa
    import pyarrow.parquet as pq

    try:
        data = path.read_bytes()
        table = pq.read_table(pa.BufferReader(data))
    except (OSError, pa.ArrowException) as err:
        raise ValueError(f"cannot be read ({str(err)[:200]})") from None
    missing = {"point_id", "point", "scenario_sha", "controller", "status", ROW_SHA} - set(table.column_names)
    if missing:
        raise ValueError(f"lacks the store's column {sorted(missing)[0]!r}")
    return table, hashlib.sha256(data).hexdigest()


def _seal(out_dir: Path) -> str:
    """The sha256 the seal records for summary.parquet ("" when there is none to read)."""
    path = Path(out_dir) / SEAL
    try:
        return path.read_text().split()[0] if path.is_file() and not path.is_symlink() else ""
    except (OSError, ValueError, IndexError):
        return ""


@dataclass
class Store:
    """What a sweep's folder holds of its points: the rows that match their sha256 (summary.parquet's,
    then the journal's, each point's newest only, in point order) and, of every point whose newest
    rows do not, why (point id, or a file's name for a whole file -> why): those are not recorded."""

    table: "pd.DataFrame"
    damaged: dict[str, str]

    def recorded(self) -> dict[str, tuple[str, bool]]:
        """Point id -> (the key it was computed with, whether it failed), of every point whose
        rows are trusted."""
        from ..errors import POINT_FAILED

        if self.table.empty:
            return {}
        t = self.table
        failed = t["status"].isin(POINT_FAILED).groupby(t["point_id"], sort=False).any()
        sha = t.groupby("point_id", sort=False)["scenario_sha"].first()
        return {pid: (sha[pid], bool(f)) for pid, f in failed.items()}


def _parquet_rows(out_dir: Path, damaged: dict[str, str]) -> "pd.DataFrame":
    """summary.parquet's trusted rows; ``damaged`` gets the points (or the file) that are not."""
    import pandas as pd

    path = Path(out_dir) / PARQUET
    try:
        t, sha256 = _parquet(path)
    except ValueError as err:
        damaged[PARQUET] = f"{path} {err}"
        return pd.DataFrame()
    if t is None:
        return pd.DataFrame()
    if sha256 == _seal(out_dir):                # the bytes it was written as: every row checked then
        return t.to_pandas()
    bad = set()
    for row in t.to_pylist():
        pid, sha = row.get("point_id"), row.get("scenario_sha")
        why = (_row_damage(row, pid, sha) if isinstance(pid, str) and isinstance(sha, str)
               else "a row has no point id or scenario hash")
        if why:
            bad.add(pid)
            damaged.setdefault(str(pid), f"{path}: point {pid}: {why}")
    frame = t.to_pandas()
    return frame[~frame["point_id"].isin(bad)] if bad else frame


def read_store(out_dir: Path) -> Store:
    """The store of ``out_dir`` (:class:`Store`): every row checked against its sha256."""
    import pandas as pd

    damaged: dict[str, str] = {}
    old = _parquet_rows(out_dir, damaged)
    last: dict[str, tuple[dict, str]] = {}
    for entry, why in _journal_entries(out_dir):
        pid = entry.get("point_id")
        if isinstance(pid, str):
            last[pid] = (entry, why)
    for pid, (_, why) in last.items():
        if why:
            damaged[pid] = f"{Path(out_dir) / JOURNAL}: point {pid}: {why}"
        else:
            damaged.pop(pid, None)
    rows = [{**r, "point_id": e["point_id"], "point": e["point"], "scenario_sha": e["scenario_sha"]}
            for e, why in last.values() if not why for r in e["rows"]]
    journal = pd.DataFrame(rows)
    if not old.empty:                           # a point in the journal is newer: all its rows are
        old = old[~old["point_id"].isin(last.keys())]
    parts = [p for p in (old, journal) if not p.empty]
    if not parts:
        return Store(pd.DataFrame(), damaged)
    table = pd.concat(parts, ignore_index=True) if len(parts) > 1 else parts[0]
    return Store(table.sort_values("point", kind="stable").reset_index(drop=True), damaged)


def recorded(out_dir: Path) -> dict[str, tuple[str, bool]]:
    """Point id -> (the key it was computed with, whether it failed), of every point the store
    holds trusted rows of (:meth:`Store.recorded`)."""
    return read_store(out_dir).recorded()


def read_table(out_dir: Path) -> "pd.DataFrame":
    """The store's trusted rows (:attr:`Store.table`)."""
    return read_store(out_dir).table


def compact(out_dir: Path, index_of: dict[str, int], columns: list[str], n_points: int,
            controllers: list[str] | tuple[str, ...] | None = None, reached_only: bool = False) -> list[Path]:
    """Write summary.parquet (and summary.csv for a small sweep) from the previous one and the
    journal, then empty the journal. ``index_of``: point id -> index of every point of this
    sweep: rows of other points (from before a change of the file) are dropped, and each point
    takes its index in this sweep (a reordered grid renumbers them); ``columns``: the leading
    columns in order (the others follow sorted by name, then status, message, scenario_sha,
    row_sha256); ``controllers``: those the sweep runs (rows of others are dropped);
    ``reached_only``: ``index_of`` holds only the points an interrupted run reached, and the
    rows of the others are kept as they were (the next complete run drops or renumbers them).
    Nothing is written while no point is recorded. The journal is emptied by putting an empty
    file in its place (a journal that is a symlink is replaced, its target left as it is)."""
    table = read_table(out_dir)
    out_dir = Path(out_dir)
    if not table.empty:
        if not reached_only:
            table = table[table["point_id"].isin(index_of.keys())]
        table = table.copy()
        reached = table["point_id"].isin(index_of.keys())
        table.loc[reached, "point"] = table.loc[reached, "point_id"].map(index_of)
        table = table.sort_values("point", kind="stable").reset_index(drop=True)
    if table.empty:
        return []
    if controllers is not None:                 # a controller the file no longer runs
        table = table[table["controller"].isin(controllers)].reset_index(drop=True)
    lead = [c for c in columns if c in table.columns]
    tail = [c for c in ("status", "message", "scenario_sha", ROW_SHA) if c in table.columns]
    # one column order whatever the order the rows arrived in (an invalid point's rows lack the metrics)
    table = table[lead + sorted(c for c in table.columns if c not in lead and c not in tail) + tail]
    from ..io.digest import file_sha256

    with atomic_path(out_dir / PARQUET) as tmp:
        table.to_parquet(tmp, engine="pyarrow", compression="zstd", index=False)
        sha256 = file_sha256(tmp)
    with atomic_path(out_dir / SEAL) as tmp:    # after it: a kill between leaves a seal that does not match
        Path(tmp).write_text(f"{sha256}  {PARQUET}\n")
    files = [out_dir / PARQUET, out_dir / SEAL]
    if n_points <= CSV_MAX_POINTS:
        from ..io.summary import write_summary

        csv = table.drop(columns=["scenario_sha", ROW_SHA], errors="ignore")
        files.append(write_summary(out_dir / "summary.csv", csv))
    else:                                       # an earlier, smaller version of the file wrote one
        (out_dir / "summary.csv").unlink(missing_ok=True)
    with atomic_path(out_dir / JOURNAL):        # an empty file in its place: a link is replaced, not
        pass                                    # written through (a file elsewhere is never emptied)
    return files
