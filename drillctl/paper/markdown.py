"""The tables' common form: rows of (study, quantity, paper, measured, claim holds), rendered
as markdown and written between markers into a README (so no table is ever typed in)."""
from __future__ import annotations

import re
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from ..errors import InputError
from ..io.atomic import atomic_path

__all__ = ["Row", "render_markdown", "update_block", "read_block", "block_rows", "row_key", "fmt", "readme_text"]


@dataclass(frozen=True)
class Row:
    """One row: a number or claim of the paper beside the measured one."""

    study: str
    quantity: str
    paper: str
    measured: str
    holds: str   # "yes", "no", "partly", "error", or "" when the paper gives a number, not a claim


def fmt(v: float, digits: int = 4) -> str:
    """``digits`` significant digits; thousands with a thin space; "n/a" for NaN/inf."""
    if not np.isfinite(v):
        return "n/a"
    return f"{v:.{digits}g}" if abs(v) < 1e4 else f"{v:,.0f}".replace(",", " ")


def _cell(text: str) -> str:
    """A markdown table cell: a ``|`` not already escaped becomes ``\\|``; no line breaks."""
    return re.sub(r"(?<!\\)\|", r"\\|", str(text)).replace("\n", " ")


HEADER = ("| study | quantity | paper | measured | claim holds |", "|---|---|---|---|---|")


def render_markdown(rows: list[Row | str]) -> str:
    """The table of ``rows``; a ``str`` is a row line kept as it is (one of :func:`block_rows`)."""
    out = list(HEADER)
    out += [r if isinstance(r, str) else
            "| " + " | ".join(_cell(c) for c in (r.study, r.quantity, r.paper, r.measured, r.holds)) + " |"
            for r in rows]
    return "\n".join(out) + "\n"


def _cells(line: str) -> list[str]:
    """The cells of a markdown table line, split at the ``|`` that are not escaped."""
    return [c.strip() for c in re.split(r"(?<!\\)\|", line.strip())[1:-1]]


def block_rows(block: str) -> dict[tuple[str, str], str]:
    """The row lines of a table that :func:`render_markdown` wrote, by (study, quantity) as their
    first two cells read (escapes kept, as :func:`_cell` writes them); the header, the separator
    and any other line are left out."""
    rows = {}
    for line in block.splitlines():
        if not line.startswith("|") or line in HEADER:
            continue
        cells = _cells(line)
        if len(cells) == len(HEADER[0].split("|")) - 2:
            rows.setdefault((cells[0], cells[1]), line)
    return rows


def row_key(r: Row) -> tuple[str, str]:
    """The key of ``r`` in :func:`block_rows`."""
    return _cell(r.study).strip(), _cell(r.quantity).strip()


def read_block(readme: Path, begin: str, end: str) -> str:
    """What lies between ``begin`` and ``end`` in ``readme`` ("" without the file or the block)."""
    try:
        text = readme.read_text()
    except FileNotFoundError:
        return ""
    m = re.search(re.escape(begin) + "(.*?)" + re.escape(end), text, flags=re.S)
    return m.group(1) if m else ""


def _block(text: str, begin: str, end: str) -> re.Match | None:
    """The first ``begin`` … ``end`` block of ``text`` (None when no ``end`` follows a ``begin``)."""
    return re.search(re.escape(begin) + ".*?" + re.escape(end), text, flags=re.S)


def _out_of_order(readme: Path, begin: str, end: str) -> str:
    return f"--readme {readme}: its {end} comes before its {begin}; put the end marker after the begin marker"


def readme_text(readme: Path, blocks: list[tuple[str, str]]) -> str:
    """The text of ``readme`` (its line endings as they are: CRLF is kept), or InputError naming
    it when it cannot be the README a report rewrites (checked before any work): not an
    existing regular file, unreadable, not UTF-8, holding none of the ``(begin, end)`` blocks,
    or one whose end marker comes before its begin marker."""
    if not readme.is_file():
        why = "no such file" if not readme.exists() else "not a regular file"
        raise InputError(f"--readme {readme}: {why}; give the README that holds the tables' blocks")
    try:
        text = readme.read_bytes().decode("utf-8")
    except (OSError, UnicodeDecodeError) as err:
        raise InputError(f"--readme {readme}: cannot be read as UTF-8 text: {err}") from None
    for b, e in blocks:
        if b in text and e in text and _block(text, b, e) is None:
            raise InputError(_out_of_order(readme, b, e))
    if blocks and not any(b in text and e in text for b, e in blocks):
        raise InputError(f"--readme {readme}: holds none of the blocks a report rewrites "
                         f"({', '.join(f'{b} … {e}' for b, e in blocks)})")
    return text


def update_block(readme: Path, table: str, begin: str, end: str) -> bool:
    """Replace the block between ``begin`` and ``end`` in ``readme``; returns whether it changed.
    Every byte outside the block is kept (CRLF line endings too), and a symlinked README is
    written through (its target replaced, the link kept). ValueError when ``readme`` has no
    such block, or its end marker comes before its begin marker."""
    text = readme_text(readme, [])
    if begin not in text or end not in text:
        raise ValueError(f"{readme} has no {begin} … {end} block")
    if _block(text, begin, end) is None:
        raise ValueError(_out_of_order(readme, begin, end))
    new = re.sub(re.escape(begin) + ".*?" + re.escape(end), lambda _: f"{begin}\n{table}{end}", text,
                 flags=re.S)
    if new != text:
        with atomic_path(readme.resolve()) as tmp:
            tmp.write_bytes(new.encode("utf-8"))
    return new != text
