"""What every figure shares: a :class:`matplotlib.figure.Figure` on an Agg canvas (no pyplot, no
global figure registry, nothing left open), written atomically as a PNG without a ``Software``
tag, so the same data give the same bytes; and :func:`decimate`, which thins a time series to
what its pixel columns can show, keeping every column's extremes."""
from __future__ import annotations

import os
from pathlib import Path

import numpy as np
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure

from ..io.atomic import atomic_path

__all__ = ["save_png", "short_title", "decimate", "DPI"]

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


def decimate(x: np.ndarray, y: np.ndarray, columns: int) -> tuple[np.ndarray, np.ndarray]:
    """``(x, y)`` thinned to what ``columns`` pixel columns across ``x``'s range can show: of the
    samples that land in each column, the first, the last, the smallest and the largest ``y``, in
    their order (min/max decimation: a peak or a dip never disappears, and the line drawn through
    them covers the same pixels as the whole series). The series as it is when it has no more than
    4 samples per column, ``x`` is not increasing, or ``y`` holds a NaN or an infinity (a diverged
    run is drawn whole).

    Parameters
    ----------
    x : sample times [s] (non-decreasing), shape (N,).
    y : the values at them, shape (N,).
    columns : pixel columns the axis spans (an upper bound is safe: more columns keep more).

    Examples
    --------
    >>> t = np.linspace(0.0, 1.0, 10_001)
    >>> y = np.where(np.arange(t.size) == 5_003, 9.0, np.sin(2 * np.pi * t))
    >>> tx, ty = decimate(t, y, 100)
    >>> bool(tx.size <= 400 and ty.max() == 9.0 and ty.min() == y.min())
    True
    """
    x, y = np.asarray(x), np.asarray(y)
    n = x.size
    if n <= 4 * columns or not np.all(np.isfinite(y)) or np.any(np.diff(x) < 0):
        return x, y
    span = float(x[-1] - x[0])
    if not span > 0.0:
        return x, y
    col = np.minimum(((x - x[0]) * (columns / span)).astype(np.int64), columns - 1)
    starts = np.flatnonzero(np.r_[True, col[1:] != col[:-1]])      # the first sample of each column
    ends = np.r_[starts[1:], n] - 1
    order = np.lexsort((y, col))                                     # by column, then by value
    keep = np.concatenate([starts, ends, order[starts], order[ends]])
    keep = np.unique(keep)
    return x[keep], y[keep]
