"""The win map of an atlas (:mod:`drillctl.sweep.atlas`): the focus controller's win rate against
a rival over each pair of sampled parameters, binned, as a triangle of heat maps."""
from __future__ import annotations

import os
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np
from matplotlib.figure import Figure

from ..analysis.stats import bin_codes
from .common import save_png

if TYPE_CHECKING:  # pragma: no cover
    import pandas as pd

__all__ = ["plot_win_map", "win_grid"]


def win_grid(codes_x: np.ndarray, codes_y: np.ndarray, win: np.ndarray, bins_x: int, bins_y: int):
    """(rate, count): the mean of ``win`` in each (y bin, x bin) cell, NaN where a cell is empty."""
    count = np.zeros((bins_y, bins_x))
    wins = np.zeros((bins_y, bins_x))
    np.add.at(count, (codes_y, codes_x), 1.0)
    np.add.at(wins, (codes_y, codes_x), win)
    with np.errstate(invalid="ignore", divide="ignore"):
        rate = np.where(count > 0, wins / np.maximum(count, 1.0), np.nan)
    return rate, count


def _codes(x: "pd.Series", bins: int) -> tuple[np.ndarray, list[str]]:
    values = x.to_numpy()
    numeric = np.issubdtype(values.dtype, np.number)
    codes = bin_codes(values if numeric else values.astype(str), bins)
    ticks = []
    for c in range(int(codes.max()) + 1):
        v = values[codes == c]
        ticks.append(f"{np.median(v):.3g}" if numeric and len(np.unique(v)) > 1 else str(v[0]))
    return codes, ticks


def plot_win_map(paired: "pd.DataFrame", params: list[str], focus: str, rival: str,
                 path: str | os.PathLike[str], bins: int = 5, units: dict[str, str] | None = None) -> Path:
    """One heat map per pair of parameters (lower triangle): the share of samples in each cell
    where ``focus`` has the lower Jx than ``rival``, each cell with its number of samples; ticks
    are each bin's median value, axis labels carry each parameter's unit (``units``: name ->
    unit). Laid out on fixed margins (a layout engine that measured every tick label of the ~45
    panels took ~4 s a map)."""
    d = len(params)
    n = max(d - 1, 1)
    units = units or {}
    width, height = 1.7 * n + 1.9, 1.7 * n + 1.2                 # [in]
    left, bottom, top, right = 0.8, 0.8, 0.45, 1.3             # margins [in]: ticks and labels, title, colour bar
    fig = Figure(figsize=(width, height))
    grid = fig.add_gridspec(n, n, left=left / width, right=1.0 - right / width, bottom=bottom / height,
                            top=1.0 - top / height, wspace=0.08, hspace=0.08)
    coded = {p: _codes(paired[p], bins) for p in params}
    win = paired["win"].to_numpy()
    image = None
    for i in range(n):              # row: parameter i + 1 on y
        for j in range(i + 1):      # column: parameter j on x (the lower triangle only)
            ax = fig.add_subplot(grid[i, j])
            (cx, tx), (cy, ty) = coded[params[j]], coded[params[i + 1]]
            rate, count = win_grid(cx, cy, win, len(tx), len(ty))
            image = ax.imshow(rate, origin="lower", vmin=0.0, vmax=1.0, cmap="RdBu", aspect="auto")
            for (yc, xc), c in np.ndenumerate(count):           # the samples behind each share
                if c:
                    dark = abs(rate[yc, xc] - 0.5) > 0.3
                    ax.text(xc, yc, f"{int(c)}", ha="center", va="center", fontsize=4.5,
                            color="white" if dark else "0.2")
            # tick labels on the outer panels only (an inner panel's cells line up with them)
            if i == n - 1:
                ax.set_xticks(range(len(tx)), tx, fontsize=6, rotation=90)
                ax.set_xlabel(_with_unit(params[j], units), fontsize=8)
            else:
                ax.set_xticks([])
            if j == 0:
                ax.set_yticks(range(len(ty)), ty, fontsize=6)
                ax.set_ylabel(_with_unit(params[i + 1], units), fontsize=8)
            else:
                ax.set_yticks([])
    if image is not None:
        bar = fig.add_axes((1.0 - 0.85 / width, 0.25, 0.18 / width, 0.5))
        fig.colorbar(image, cax=bar, label=f"share of samples where {focus} beats {rival} (lower Jx)")
    fig.suptitle(f"{focus} against {rival}: win rate over each pair of parameters ({len(paired)} samples, "
                 f"{bins} quantile bins each; the number in a cell is its samples)", fontsize="medium",
                 y=1.0 - 0.12 / height, va="top")
    return save_png(fig, path)


def _with_unit(name: str, units: dict[str, str]) -> str:
    unit = units.get(name, "")
    return f"{name} [{unit}]" if unit else name
