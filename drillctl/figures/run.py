"""Figures of a run in the style of the paper's Figs 4-5, 11-12, 14-15 (see :mod:`.common`).

Drawn for a control engineer: every controller stays visible where the lines overlap (its own
line style, drawn in a fixed order, slightly transparent), the voltage is shown twice — whole,
with the limits ±u_max, and zoomed on the operating point after the start-up transient — the
friction stage switches are marked, and every axis has its unit.
"""
from __future__ import annotations

import os
from pathlib import Path
from typing import Iterable, Mapping

import numpy as np
from matplotlib.figure import Figure

from ..core.plant import Plant
from ..core.simulate import Trace
from .common import save_png, short_title

__all__ = ["plot_run", "plot_one", "FIGURES"]

#: the paper's two controllers first, in the paper's colours order; others after them
_STYLES = {"adaptive": dict(color="C0", ls="-", lw=1.6, zorder=3),
           "lqg": dict(color="C3", ls="--", lw=1.4, zorder=2)}
_OTHER_LS = ("-.", ":", (0, (5, 1, 1, 1)), (0, (3, 1)))
_ALPHA = 0.85
_JX_UNIT = r"rad$^2$ s + rad$^2$/s"
# Fixed margins (figure fractions) instead of constrained layout, which cost ~0.1 s a figure
# (a third of drawing it): room for a y tick label of 6 characters and the y label on the left,
# the suptitle on top, each panel's title between the panels.
_MARGINS_COST = dict(left=0.1, right=0.985, bottom=0.06, top=0.955, hspace=0.16)
_MARGINS_ERRORS = dict(left=0.1, right=0.985, bottom=0.08, top=0.91, hspace=0.17)


def _style(i: int, name: str) -> dict:
    base = name.rsplit("/", 1)[-1]
    if base in _STYLES and "/" not in name:
        return dict(_STYLES[base])
    return dict(color=f"C{(i + 1) % 10}", ls=_OTHER_LS[i % len(_OTHER_LS)], lw=1.4, zorder=2)


def _label(name: str, tr: Trace) -> str:
    return name if tr.status == "ok" else f"{name} ({tr.status})"


def _mark_stages(ax, stage_starts: Iterable[float], label: bool) -> None:
    for j, t in enumerate(stage_starts):
        ax.axvline(t, color="0.35", ls=":", lw=1.0, zorder=1,
                   label="friction stage switch" if label and j == 0 else None)


def _zoom_limits(traces: Mapping[str, Trace], t_from: float) -> tuple[float, float] | None:
    """y limits of u after ``t_from`` [s] over every run: the operating point and what moves
    around it, with a margin (None when nothing is left)."""
    vals = [tr.u[tr.t >= t_from] for tr in traces.values() if tr.t.size]
    vals = [v[np.isfinite(v)] for v in vals if v.size]
    if not vals or not any(v.size for v in vals):
        return None
    lo, hi = min(float(v.min()) for v in vals if v.size), max(float(v.max()) for v in vals if v.size)
    pad = max(0.1 * (hi - lo), 0.5)
    return lo - pad, hi + pad


def _cost_control(traces: Mapping[str, Trace], plant: Plant, title: str,
                  stage_starts: tuple[float, ...]) -> Figure:
    fig = Figure(figsize=(8, 8))
    ax_j, ax_u, ax_z = fig.subplots(3, 1, sharex=True, height_ratios=(1.0, 1.0, 1.0),
                                    gridspec_kw=_MARGINS_COST)
    t_end = max((float(tr.t[-1]) for tr in traces.values() if tr.t.size), default=1.0)
    t_zoom = min(2.0, 0.25 * t_end) if not stage_starts else min(2.0, 0.25 * t_end, min(stage_starts))
    for i, (name, tr) in enumerate(traces.items()):
        st = _style(i, name)
        ax_j.plot(tr.t, tr.Jx, alpha=_ALPHA, label=_label(name, tr), **st)
        for ax in (ax_u, ax_z):
            ax.plot(tr.t, tr.u, drawstyle="steps-post", alpha=_ALPHA, label=_label(name, tr), **st)
    for sign in (1, -1):
        ax_u.axhline(sign * plant.u_max, color="k", lw=0.8, ls="--", zorder=1,
                     label=r"$\pm u_{max}$" if sign > 0 else None)
    zoom = _zoom_limits(traces, t_zoom)
    if zoom is not None:
        ax_z.set_ylim(*zoom)
    ax_j.set_ylabel(f"$J_x$ [{_JX_UNIT}]")
    ax_u.set_ylabel("u [V]")
    ax_z.set_ylabel("u [V], zoomed")
    ax_z.set_title(f"voltage on the scale of its values after t = {t_zoom:g} s (the start-up is clipped)",
                   fontsize="small")
    ax_z.set_xlabel("t [s]")
    for k, ax in enumerate((ax_j, ax_u, ax_z)):
        _mark_stages(ax, stage_starts, label=k == 0)
        ax.grid(True, alpha=0.3)
        ax.legend(fontsize="small")
    fig.suptitle(f"{short_title(title)}: cost and control", fontsize="medium")
    return fig


def _errors(traces: Mapping[str, Trace], plant: Plant, title: str,
            stage_starts: tuple[float, ...]) -> Figure:
    last = plant.n_bodies - 1
    fig = Figure(figsize=(8, 6))
    axes = fig.subplots(2, 1, sharex=True, gridspec_kw=_MARGINS_ERRORS)
    for k, (ax, body) in enumerate(zip(axes, (0, last))):
        col = plant.angle_index(body)
        for i, (name, tr) in enumerate(traces.items()):
            ax.plot(tr.t, tr.eps[:, col], alpha=_ALPHA, label=_label(name, tr), **_style(i, name))
        _mark_stages(ax, stage_starts, label=k == 0)
        ax.set_ylabel(rf"$\varepsilon_{{\varphi_{body}}}$ [rad]")
        ax.set_title(f"angle error of body {body}" + (" (motor side)" if body == 0 else " (bit)"),
                     fontsize="small")
        ax.grid(True, alpha=0.3)
        ax.legend(fontsize="small")
    axes[-1].set_xlabel("t [s]")
    fig.suptitle(f"{short_title(title)}: angle errors", fontsize="medium")
    return fig


#: the figures of a run, in the order :func:`plot_run` writes them
FIGURES = ("cost_control.png", "errors.png")


def plot_one(name: str, traces: Mapping[str, Trace], plant: Plant, out_dir: str | os.PathLike[str],
             title: str, stage_starts: Iterable[float] = ()) -> Path:
    """Write the figure ``name`` (one of :data:`FIGURES`) into ``out_dir``; returns its path."""
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    starts = tuple(sorted(float(t) for t in stage_starts))
    draw = {"cost_control.png": _cost_control, "errors.png": _errors}[name]
    return save_png(draw(traces, plant, title, starts), out / name)


def plot_run(traces: Mapping[str, Trace], plant: Plant, out_dir: str | os.PathLike[str],
             title: str, stage_starts: Iterable[float] = ()) -> list[Path]:
    """Write the figures of one scenario into ``out_dir`` (created if needed).

    - ``cost_control.png``: Jx(t) (44) [rad² s + rad²/s], the voltage u(t) [V] with ±u_max, and
      u(t) zoomed after the start-up transient (cf. the paper's Figs 4, 11, 14);
    - ``errors.png``: angle error ε_φ [rad] of body 0 and of the last body vs t [s]
      (cf. Figs 5, 12, 15).

    ``stage_starts`` are the friction stage switches [s], marked on every panel. Returns the
    paths written, in that order.
    """
    return [plot_one(name, traces, plant, out_dir, title, stage_starts) for name in FIGURES]

