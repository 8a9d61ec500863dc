"""The win map of an atlas (:mod:`drillctl.sweep.atlas`): the focus controller's win rate against
a rival over each pair of sampled parameters, binned, as a triangle of heat maps."""
from __future__ import annotations

import os
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np
from matplotlib.figure import Figure

from ..core.stats import bin_codes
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
                 path: str | os.PathLike[str], bins: int = 5) -> Path:
    """One heat map per pair of parameters (lower triangle): the share of samples in each cell
    where ``focus`` has the lower Jx than ``rival``; ticks are each bin's median value."""
    d = len(params)
    n = max(d - 1, 1)
    fig = Figure(figsize=(1.7 * n + 1.5, 1.7 * n + 0.8), layout="constrained")
    axes = np.atleast_2d(fig.subplots(n, n, squeeze=False))
    coded = {p: _codes(paired[p], bins) for p in params}
    win = paired["win"].to_numpy()
    image = None
    for i in range(n):              # row: parameter i + 1 on y
        for j in range(n):          # column: parameter j on x
            ax = axes[i, j]
            if j > i:
                ax.set_axis_off()
                continue
            (cx, tx), (cy, ty) = coded[params[j]], coded[params[i + 1]]
            rate, _ = win_grid(cx, cy, win, len(tx), len(ty))
            image = ax.imshow(rate, origin="lower", vmin=0.0, vmax=1.0, cmap="RdBu", aspect="auto")
            ax.set_xticks(range(len(tx)), tx if i == n - 1 else [""] * len(tx), fontsize=6, rotation=90)
            ax.set_yticks(range(len(ty)), ty if j == 0 else [""] * len(ty), fontsize=6)
            if i == n - 1:
                ax.set_xlabel(params[j], fontsize=8)
            if j == 0:
                ax.set_ylabel(params[i + 1], fontsize=8)
    if image is not None:
        fig.colorbar(image, ax=axes, shrink=0.6, label=f"share of samples where {focus} beats {rival} (Jx)")
    fig.suptitle(f"{focus} against {rival}: win rate over each pair of parameters ({len(paired)} samples, "
                 f"{bins} quantile bins each)", fontsize="medium")
    return save_png(fig, path)
