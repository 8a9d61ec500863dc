"""What every figure shares: a :class:`matplotlib.figure.Figure` on an Agg canvas (no pyplot, no
global figure registry, nothing left open), written atomically as a PNG without a ``Software``
tag, so the same data give the same bytes."""
from __future__ import annotations

import os
from pathlib import Path

from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure

from ..io.atomic import atomic_path

__all__ = ["save_png", "short_title", "DPI"]

#: a figure title longer than this is cut (a scenario description may be a paragraph)
MAX_TITLE = 90


def short_title(text: str) -> str:
    """The first line of ``text``, cut to :data:`MAX_TITLE` characters with an ellipsis."""
    line = (text or "").strip().splitlines()[0] if (text or "").strip() else ""
    return line if len(line) <= MAX_TITLE else line[:MAX_TITLE - 1].rstrip() + "…"

DPI = 120
_PNG_METADATA = {"Software": None}


def save_png(fig: Figure, path: str | os.PathLike[str]) -> Path:
    """Render ``fig`` to ``path`` (its folder created if needed), atomically; returns the path."""
    path = Path(path)
    FigureCanvasAgg(fig)
    path.parent.mkdir(parents=True, exist_ok=True)
    with atomic_path(path) as tmp:
        fig.savefig(tmp, format="png", dpi=DPI, metadata=_PNG_METADATA)
    return path
