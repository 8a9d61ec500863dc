"""Figures of sweeps (Figs 6, 18a, 18b, 19a) and of the AR prediction study (Fig 19b).

Like :mod:`drillctl.plots`: a :class:`matplotlib.figure.Figure` on an Agg canvas, no pyplot,
PNGs without a ``Software`` tag, written atomically.
"""
from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np
import pandas as pd
from matplotlib import colormaps
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure
from matplotlib.lines import Line2D
from matplotlib.transforms import blended_transform_factory

from ..io._atomic import atomic_path

if TYPE_CHECKING:  # pragma: no cover
    from ..sweep import ARPredictionSpec, PlotSpec
    from .ar_prediction import ARStudyResult

__all__ = ["plot_sweep", "plot_ar_prediction"]

_PNG_METADATA = {"Software": None}
_DPI = 120
_LINESTYLES = ("-", "--", ":", "-.")
_FAILED = ("error", "diverged", "non_finite", "invalid", "worker_error")


def _save(fig: Figure, path: Path) -> Path:
    FigureCanvasAgg(fig)
    path.parent.mkdir(parents=True, exist_ok=True)
    with atomic_path(path) as tmp:
        fig.savefig(tmp, format="png", dpi=_DPI, metadata=_PNG_METADATA)
    return path


def _fmt(v: Any) -> str:
    return f"{v:g}" if isinstance(v, (float, np.floating)) else str(v)


def plot_sweep(summary: pd.DataFrame, spec: "PlotSpec", path: str | Path, title: str) -> Path:
    """Draw ``spec.y`` against ``spec.x`` from a sweep's summary table (one line per hue value
    and controller), write it to ``path`` and return the path.

    Rows with a failed status are red crosses on the x axis (their y is missing); rows that ran
    but did not settle (``converged`` false) are open markers (``mark_unsettled``). Rows sharing
    x, hue and controller (other axes, e.g. replicates) are averaged; their standard deviation
    (``errorbars: sd``) or the standard error of the mean (``sem``) is drawn as error bars.
    """
    path = Path(path)
    df = summary.copy()
    if spec.controllers:
        df = df[df["controller"].isin(spec.controllers)]
    fig = Figure(figsize=(7.5, 5), layout="constrained")
    ax = fig.subplots()
    controllers = list(dict.fromkeys(df["controller"])) if len(df) else []
    by_ctrl = len(controllers) > 1 and spec.hue != "controller"
    hue_vals = list(dict.fromkeys(df[spec.hue])) if spec.hue and len(df) else [None]
    numeric_hue = spec.hue not in (None, "controller") and all(
        isinstance(v, (int, float, np.number)) for v in hue_vals)
    if numeric_hue:
        hue_vals = sorted(hue_vals)
        cmap = colormaps["viridis"]
        colors = {v: cmap(0.9 * i / max(len(hue_vals) - 1, 1)) for i, v in enumerate(hue_vals)}
    else:
        cycle = [f"C{i}" for i in range(10)]
        colors = {v: cycle[i % 10] for i, v in enumerate(hue_vals)}
    fail_tf = blended_transform_factory(ax.transData, ax.transAxes)
    n_failed = n_unsettled = 0
    for hv in hue_vals:
        for ci, ctrl in enumerate(controllers if by_ctrl else [None]):
            sub = df
            if spec.hue:
                sub = sub[sub[spec.hue] == hv]
            if ctrl is not None:
                sub = sub[sub["controller"] == ctrl]
            if sub.empty:
                continue
            ok = sub[sub["status"] == "ok"]
            bad = sub[sub["status"].isin(_FAILED)]
            xs = sorted(set(sub[spec.x]))
            ys, es = [], []
            for x in xs:
                vals = ok.loc[ok[spec.x] == x, spec.y].astype(float)
                ys.append(vals.mean() if len(vals) else np.nan)
                sd = vals.std(ddof=1) if len(vals) > 1 else 0.0
                es.append({"sd": sd, "sem": sd / np.sqrt(max(len(vals), 1)), "none": 0.0}[spec.errorbars])
            label_parts = []
            if spec.hue:
                label_parts.append(str(hv) if spec.hue == "controller" else f"{spec.hue} = {_fmt(hv)}")
            if ctrl is not None:
                label_parts.append(str(ctrl))
            color = colors[hv]
            ls = _LINESTYLES[ci % len(_LINESTYLES)]
            x_arr, y_arr, e_arr = np.asarray(xs, dtype=float), np.asarray(ys), np.asarray(es)
            if np.any(e_arr > 0):
                ax.errorbar(x_arr, y_arr, yerr=e_arr, color=color, ls=ls, marker="o", ms=4, capsize=2,
                            label=", ".join(label_parts) or spec.y)
            else:
                ax.plot(x_arr, y_arr, color=color, ls=ls, marker="o", ms=4,
                        label=", ".join(label_parts) or spec.y)
            if spec.mark_unsettled and "converged" in ok.columns:
                unsettled = ok[~ok["converged"].astype(bool)]
                if len(unsettled):
                    n_unsettled += len(unsettled)
                    ax.plot(unsettled[spec.x].astype(float), unsettled[spec.y].astype(float), ls="none",
                            marker="o", ms=9, mfc="none", mec=color, mew=1.5)
            if len(bad):
                n_failed += len(bad)
                ax.plot(bad[spec.x].astype(float), np.full(len(bad), 0.03), ls="none", marker="x",
                        ms=8, mew=2, color="red", transform=fail_tf, clip_on=False)
    ax.set_xscale(spec.xscale)
    ax.set_yscale(spec.yscale)
    ax.set_xlabel(spec.xlabel or spec.x)
    ax.set_ylabel(spec.ylabel or spec.y)
    ax.grid(True, alpha=0.3)
    handles, labels = ax.get_legend_handles_labels()
    if n_unsettled:
        handles.append(Line2D([], [], ls="none", marker="o", ms=9, mfc="none", mec="k"))
        labels.append(f"not settled ({n_unsettled})")
    if n_failed:
        handles.append(Line2D([], [], ls="none", marker="x", ms=8, mew=2, color="red"))
        labels.append(f"failed, no value ({n_failed})")
    if handles:
        ax.legend(handles, labels, fontsize="small")
    ax.set_title(title, fontsize="medium")
    return _save(fig, path)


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
    fig.suptitle(title, fontsize="medium")
    return _save(fig, path)
