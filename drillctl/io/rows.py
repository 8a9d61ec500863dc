"""Small tables as lists of rows (dicts), written and printed as pandas writes and prints a
DataFrame of them, without importing pandas (~0.15 s): a run and a sweep worker write one
small summary.csv each and would otherwise load pandas for it.

The column types are inferred as ``pandas.DataFrame(rows)`` infers them, for the values a
summary holds (bool, int, float, str, None, NaN and their numpy scalars): a column of ints
with a missing value is a float column (``1.0``), a column of bools with a missing value an
object column. ``tests/io/test_io.py`` checks the output against pandas itself.
"""
from __future__ import annotations

import csv
import io
import math
import numbers
import os
from pathlib import Path
from typing import Any, Callable, Iterable, Mapping

from .atomic import atomic_path

__all__ = ["Rows", "columns", "csv_text", "write_csv", "to_string"]

Rows = list[Mapping[str, Any]]


def columns(rows: Iterable[Mapping[str, Any]]) -> list[str]:
    """Every key of ``rows``, in the order of first appearance (as pandas orders them)."""
    seen: dict[str, None] = {}
    for row in rows:
        seen.update(dict.fromkeys(row))
    return list(seen)


def _missing(v: Any) -> bool:
    return v is None or (isinstance(v, float) and math.isnan(v))


def _kind(values: list[Any]) -> str:
    """pandas' dtype of a column of ``values``: 'bool', 'int', 'float', 'str' or 'object'."""
    kinds = set()
    for v in values:
        if _missing(v):
            kinds.add("none" if v is None else "nan")
        elif _is_bool(v):
            kinds.add("b")
        elif isinstance(v, numbers.Integral):
            kinds.add("i")
        elif isinstance(v, numbers.Real):
            kinds.add("f")
        elif isinstance(v, str):
            kinds.add("s")
        else:
            kinds.add("o")
    present = kinds - {"none", "nan"}
    if present == {"b"} and kinds == present:
        return "bool"
    if present == {"i"} and kinds == present:
        return "int"
    if (present and present <= {"i", "f"}) or (not present and "nan" in kinds):
        return "float"
    if present == {"s"}:
        return "str"
    return "object"


def _column(rows: Rows, name: str) -> list[Any]:
    return [row.get(name, math.nan) for row in rows]


def _is_bool(v: Any) -> bool:
    return isinstance(v, bool) or type(v).__name__ == "bool_"


def _is_float(v: Any) -> bool:
    return isinstance(v, numbers.Real) and not isinstance(v, numbers.Integral) and not _is_bool(v)


def _csv_cell(v: Any, kind: str) -> str:
    if _missing(v):
        return ""
    if _is_bool(v):
        return str(bool(v))
    if _is_float(v) or kind == "float":
        return repr(float(v))
    if isinstance(v, numbers.Integral):
        return str(int(v))
    return str(v)


def csv_text(rows: Rows) -> str:
    """``pandas.DataFrame(rows).to_csv(index=False)``."""
    cols = columns(rows)
    cells = []
    for name in cols:
        values = _column(rows, name)
        kind = _kind(values)
        cells.append([_csv_cell(v, kind) for v in values])
    buf = io.StringIO()
    writer = csv.writer(buf, lineterminator="\n")
    writer.writerow(cols)
    writer.writerows(zip(*cells))
    return buf.getvalue()


def write_csv(path: str | os.PathLike[str], rows: Rows) -> Path:
    """Write :func:`csv_text` of ``rows`` atomically (temporary file, fsync, rename), as
    :func:`drillctl.io.summary.write_summary` writes a DataFrame."""
    path = Path(path)
    with atomic_path(path) as tmp:
        with open(tmp, "w", newline="", encoding="utf-8") as fh:
            fh.write(csv_text(rows))
    return path


def _shown(v: Any, kind: str, float_format: Callable[[float], str], na_rep: str) -> str:
    if v is None and kind == "object":
        return "None"
    if _missing(v):
        return na_rep
    if kind == "int":
        return str(int(v))
    if kind == "float" or (kind == "object" and _is_float(v)):
        return float_format(float(v))
    return str(v)


def to_string(rows: Rows, cols: list[str], float_format: Callable[[float], str], na_rep: str) -> str:
    """``pandas.DataFrame(rows)[cols].to_string(index=False, float_format=..., na_rep=...)``:
    each column right-aligned to its widest cell, numeric columns' headers led by a space."""
    out = []
    for name in cols:
        values = _column(rows, name)
        kind = _kind(values)
        cells = [(" " + name) if kind in ("bool", "int", "float") else name]
        cells += [_shown(v, kind, float_format, na_rep) for v in values]
        width = max(len(c) for c in cells)
        out.append([c.rjust(width) for c in cells])
    return "\n".join(" ".join(line) for line in zip(*out))
