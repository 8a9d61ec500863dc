"""The tables' common form: rows of (study, quantity, paper, measured, claim holds), rendered
as markdown and written between markers into a README (so no table is ever typed in)."""
from __future__ import annotations

import re
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from ..io.atomic import write_text_atomic

__all__ = ["Row", "render_markdown", "update_block", "fmt"]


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


def render_markdown(rows: list[Row]) -> str:
    out = ["| study | quantity | paper | measured | claim holds |", "|---|---|---|---|---|"]
    out += ["| " + " | ".join(_cell(c) for c in (r.study, r.quantity, r.paper, r.measured, r.holds)) + " |"
            for r in rows]
    return "\n".join(out) + "\n"


def update_block(readme: Path, table: str, begin: str, end: str) -> bool:
    """Replace the block between ``begin`` and ``end`` in ``readme``; returns whether it changed."""
    text = readme.read_text()
    if begin not in text or end not in text:
        raise ValueError(f"{readme} has no {begin} … {end} block")
    new = re.sub(re.escape(begin) + ".*?" + re.escape(end), lambda _: f"{begin}\n{table}{end}", text,
                 flags=re.S)
    if new != text:
        write_text_atomic(readme, new)
    return new != text
