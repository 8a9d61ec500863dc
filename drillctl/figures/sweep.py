"""Figures of sweeps (Figs 6, 18a, 18b, 19a) from their tidy summary table (see :mod:`.common`)."""
from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np
import pandas as pd
from matplotlib import colormaps
from matplotlib.figure import Figure
from matplotlib.lines import Line2D
from matplotlib.transforms import blended_transform_factory

from ..errors import POINT_FAILED
from .common import save_png, short_title

if TYPE_CHECKING:  # pragma: no cover
    from ..sweep.spec import PlotSpec

__all__ = ["plot_sweep"]

_LINESTYLES = ("-", "--", ":", "-.")
#: the unit of each numeric summary column, for a y label the plot does not give
_UNITS = {"Jx": "rad$^2$ s + rad$^2$/s", "Eu": "J", "t_end": "s", "ctrl_us": "µs", "wall_s": "s", "events": "-",
          "ssi": "-", "t_stuck": "s", "t_settle": "s", "i_peak": "A", "u_peak": "V",
          "ssi_cycles": "-", "Jw": "rad$^2$/s", "tq_p2p": "N m", "E_drive": "J"}
#: lines with error bars at the same x are drawn this fraction of the x span apart
_DODGE = 0.008


def _unit(column: str) -> str:
    return "rad" if column.startswith("p2p_body") else _UNITS.get(column, "")


def _dodged(x: np.ndarray, k: int, n: int, log: bool) -> np.ndarray:
    """``x`` moved by the k-th of n offsets (centred on 0), so that error bars do not hide each other."""
    if n < 2 or x.size < 1:
        return x
    shift = _DODGE * (k - (n - 1) / 2)
    finite = x[np.isfinite(x) & (x > 0)] if log else x[np.isfinite(x)]
    if log and finite.size:
        return x * 10 ** (shift * max(np.log10(finite.max() / finite.min()), 1.0))
    span = float(finite.max() - finite.min()) if finite.size else 0.0
    return x + shift * (span or 1.0)


def _fmt(v: Any) -> str:
    return f"{v:g}" if isinstance(v, (float, np.floating)) else str(v)


def _hue_colors(df: pd.DataFrame, spec: "PlotSpec") -> tuple[list, dict]:
    """The hue values in drawing order and a colour each (viridis for a numeric hue)."""
    hue_vals = list(dict.fromkeys(df[spec.hue])) if spec.hue and len(df) else [None]
    numeric_hue = spec.hue not in (None, "controller") and all(
        isinstance(v, (int, float, np.number)) for v in hue_vals)
    if numeric_hue:
        hue_vals = sorted(hue_vals)
        cmap = colormaps["viridis"]
        return hue_vals, {v: cmap(0.9 * i / max(len(hue_vals) - 1, 1)) for i, v in enumerate(hue_vals)}
    cycle = [f"C{i}" for i in range(10)]
    return hue_vals, {v: cycle[i % 10] for i, v in enumerate(hue_vals)}


def _draw_line(ax, sub: pd.DataFrame, spec: "PlotSpec", color, ls: str, label: str,
               dodge: tuple[int, int] = (0, 1)) -> tuple[int, int]:
    """One line: the mean of the ok rows at each x (error bars: their spread), open markers on
    the unsettled runs, red crosses on the x axis for the failed ones. Returns the numbers of
    unsettled and failed rows drawn."""
    ok = sub[sub["status"] == "ok"]
    bad = sub[sub["status"].isin(POINT_FAILED)]
    xs = sorted(set(sub[spec.x]))
    ys, es = [], []
    for x in xs:
        vals = ok.loc[ok[spec.x] == x, spec.y].astype(float)
        ys.append(vals.mean() if len(vals) else np.nan)
        sd = vals.std(ddof=1) if len(vals) > 1 else 0.0
        if spec.errorbars == "ci95":              # the half-width of the t interval of the mean
            from ..analysis.stats import t_interval

            mean, lo, hi = t_interval(vals.to_numpy())
            es.append((hi - mean) if np.isfinite(hi) else 0.0)
        else:
            es.append({"sd": sd, "sem": sd / np.sqrt(max(len(vals), 1)), "none": 0.0}[spec.errorbars])
    x_arr, y_arr, e_arr = np.asarray(xs, dtype=float), np.asarray(ys), np.asarray(es)
    if np.any(e_arr > 0):
        x_arr = _dodged(x_arr, *dodge, log=spec.xscale == "log")
        ax.errorbar(x_arr, y_arr, yerr=e_arr, color=color, ls=ls, marker="o", ms=4, capsize=2, label=label)
    else:
        ax.plot(x_arr, y_arr, color=color, ls=ls, marker="o", ms=4, label=label)
    n_unsettled = 0
    if spec.mark_unsettled and "converged" in ok.columns:
        unsettled = ok[~ok["converged"].astype(bool)]
        n_unsettled = len(unsettled)
        if n_unsettled:
            ax.plot(unsettled[spec.x].astype(float), unsettled[spec.y].astype(float), ls="none",
                    marker="o", ms=9, mfc="none", mec=color, mew=1.5)
    if len(bad):
        fail_tf = blended_transform_factory(ax.transData, ax.transAxes)
        ax.plot(bad[spec.x].astype(float), np.full(len(bad), 0.03), ls="none", marker="x",
                ms=8, mew=2, color="red", transform=fail_tf, clip_on=False)
    return n_unsettled, len(bad)


def plot_sweep(summary: pd.DataFrame, spec: "PlotSpec", path: str | Path, title: str) -> Path:
    """Draw ``spec.y`` against ``spec.x`` from a sweep's summary table (one line per hue value
    and controller), write it to ``path`` and return the path.

    Rows with a failed status are red crosses on the x axis (their y is missing); rows that ran
    but did not settle (``converged`` false) are open markers (``mark_unsettled``). Rows sharing
    x, hue and controller (other axes, e.g. replicates) are averaged; their standard deviation
    (``errorbars: sd``), the standard error of the mean (``sem``) or the half-width of the 95 % t
    interval of the mean (``ci95``) is drawn as error bars; the
    lines with error bars are set a little apart along x (0.8 % of its span each) so that no
    bar hides another. The legend stands beside the axes, where it covers no curve.
    """
    path = Path(path)
    df = summary.copy()
    if spec.controllers:
        df = df[df["controller"].isin(spec.controllers)]
    if spec.y not in df.columns:           # no point finished (every one invalid or failed): crosses only
        df[spec.y] = np.nan
    fig = Figure(figsize=(9, 5), layout="constrained")
    ax = fig.subplots()
    controllers = list(dict.fromkeys(df["controller"])) if len(df) else []
    by_ctrl = len(controllers) > 1 and spec.hue != "controller"
    hue_vals, colors = _hue_colors(df, spec)
    n_failed = n_unsettled = 0
    groups = [(hv, ci, ctrl) for hv in hue_vals for ci, ctrl in enumerate(controllers if by_ctrl else [None])]
    for k, (hv, ci, ctrl) in enumerate(groups):
        sub = df
        if spec.hue:
            sub = sub[sub[spec.hue] == hv]
        if ctrl is not None:
            sub = sub[sub["controller"] == ctrl]
        if sub.empty:
            continue
        label_parts = []
        if spec.hue:
            unit = f" {spec.hue_unit}" if spec.hue_unit else ""
            label_parts.append(str(hv) if spec.hue == "controller" else f"{spec.hue} = {_fmt(hv)}{unit}")
        if ctrl is not None:
            label_parts.append(str(ctrl))
        u, f = _draw_line(ax, sub, spec, colors[hv], _LINESTYLES[ci % len(_LINESTYLES)],
                          ", ".join(label_parts) or _only(controllers) or spec.y, dodge=(k, len(groups)))
        n_unsettled, n_failed = n_unsettled + u, n_failed + f
    ax.set_xscale(spec.xscale)
    ax.set_yscale(spec.yscale)
    ax.set_xlabel(spec.xlabel or spec.x)
    ax.set_ylabel(spec.ylabel or (f"{spec.y} [{_unit(spec.y)}]" if _unit(spec.y) else spec.y))
    ax.grid(True, alpha=0.3)
    handles, labels = ax.get_legend_handles_labels()
    if n_unsettled:
        handles.append(Line2D([], [], ls="none", marker="o", ms=9, mfc="none", mec="k"))
        labels.append(f"not settled ({n_unsettled})")
    if n_failed:
        handles.append(Line2D([], [], ls="none", marker="x", ms=8, mew=2, color="red"))
        labels.append(f"failed, no value ({n_failed})")
    if handles:          # beside the axes: a legend inside covers the curves somewhere (Fig 21)
        ax.legend(handles, labels, fontsize="small", loc="upper left", bbox_to_anchor=(1.01, 1.0), borderaxespad=0)
    ax.set_title(short_title(title), fontsize="medium")
    return save_png(fig, path)


def _only(controllers: list) -> str:
    """The one controller's name, a line's label when nothing else tells the lines apart; else ""."""
    return str(controllers[0]) if len(controllers) == 1 else ""
