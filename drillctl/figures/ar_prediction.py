"""Fig 19b: the measured friction signal and its free-run AR(n) forecasts (see :mod:`.common`)."""
from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np
from matplotlib.figure import Figure

from .common import save_png, short_title

if TYPE_CHECKING:  # pragma: no cover
    from ..studies.ar_prediction import ARPredictionSpec, ARStudyResult

__all__ = ["plot_ar_prediction"]


def plot_ar_prediction(res: "ARStudyResult", spec: "ARPredictionSpec", path: str | Path,
                       title: str) -> Path:
    """Fig 19b: the measured friction signal and the free-run AR(n) forecasts over the forecast
    span, one column per window (as the paper's figure: t from t_start to t_end). Top row:
    signal [N m], y limits set by the measurement over the span (an unstable forecast leaves
    the axes); bottom row: the forecast's absolute error [N m], log scale. The fit window is
    named in each column's title."""
    path = Path(path)
    wins = res.windows
    fig = Figure(figsize=(6.5 * len(wins), 7), layout="constrained")
    axes = np.atleast_2d(fig.subplots(2, len(wins), squeeze=False))
    for col, w in enumerate(wins):
        ax, ax_e = axes[0, col], axes[1, col]
        sl = slice(w.i_start, w.i_end + 1)
        t, f = res.t[sl], res.f[sl]
        ax.plot(t, f, color="k", lw=2.5, label="measurement")
        lo, hi = float(np.min(f)), float(np.max(f))
        span = max(hi - lo, 1e-12)
        for k, fc in enumerate(w.forecasts):
            lab = f"n = {fc.n}" + (f" (fitted {fc.order})" if fc.order != fc.n else "")
            ax.plot(fc.t, fc.f_hat, color=f"C{k}", lw=1.2, label=lab)
            err = np.abs(fc.f_hat[1:] - res.f[w.i_start + 1: w.i_end + 1])
            ax_e.semilogy(fc.t[1:], np.maximum(err, 1e-300), color=f"C{k}", lw=1, label=lab)
        ax.set_ylim(lo - 0.15 * span, hi + 0.15 * span)
        ax.set_title(f"{w.name}: AR fit on [{res.t[w.i_window0]:.4g}, {w.t_start:g}] s (N = {w.N}), "
                     f"free run to {w.t_end:g} s", fontsize="medium")
        ax.set_ylabel(r"$T_F^\varepsilon$ [N m]")
        ax_e.set_ylabel(r"$|\hat f - f|$ [N m]")
        ax_e.set_xlabel("t [s]")
        for a in (ax, ax_e):
            a.set_xlim(w.t_start, w.t_end)
            a.grid(True, alpha=0.3)
        ax.legend(fontsize="small", loc="upper right")
    fig.suptitle(short_title(title), fontsize="medium")
    return save_png(fig, path)
