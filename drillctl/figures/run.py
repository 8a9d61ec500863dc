"""Figures of a run in the style of the paper's Figs 4-5, 11-12, 14-15 (see :mod:`.common`), and
the two a stick-slip researcher reads first: the speeds of the bit and of the top drive against
time, and the bit's phase portrait.

Drawn for a control engineer: every controller stays visible where the lines overlap (its own
line style, drawn in a fixed order, slightly transparent), the voltage is shown twice — whole,
with the limits ±u_max, and zoomed on the operating point after the start-up transient — the
friction stage switches are marked with their times, every axis has its unit, and the changes
a run was made with (``--set``) are written out in full under each figure's title.
"""
from __future__ import annotations

import os
import textwrap
from pathlib import Path
from typing import Iterable, Mapping, Sequence

import numpy as np
from matplotlib.figure import Figure

from ..plant.chain import Plant
from ..sim.simulate import Trace
from .common import DPI, decimate, save_png, short_title

__all__ = ["plot_run", "plot_one", "draw_figure", "FIGURES", "SENSING_FIGURE"]

#: the paper's two controllers first, in the paper's colours order; others after them
_STYLES = {"adaptive": dict(color="C0", ls="-", lw=1.6, zorder=3),
           "lqg": dict(color="C3", ls="--", lw=1.4, zorder=2)}
_OTHER_LS = ("-.", ":", (0, (5, 1, 1, 1)), (0, (3, 1)))
#: the other controllers' colours: the cycle without the adaptive LQR's and the LQG's own
_OTHER_COLORS = tuple(f"C{k}" for k in range(10) if f"C{k}" not in {st["color"] for st in _STYLES.values()})
_ALPHA = 0.85
_JX_UNIT = r"rad$^2$ s + rad$^2$/s"
# Fixed margins (figure fractions) instead of constrained layout, which cost ~0.1 s a figure
# (a third of drawing it): room for a y tick label of 6 characters and the y label on the left,
# the suptitle on top, each panel's title between the panels.
_MARGINS_COST = dict(left=0.1, right=0.985, bottom=0.06, top=0.955, hspace=0.16)
_MARGINS_ERRORS = dict(left=0.1, right=0.985, bottom=0.08, top=0.91, hspace=0.17)
# the speeds and the phase portrait have a second y axis in rpm on the right
_MARGINS_SPEEDS = dict(left=0.1, right=0.9, bottom=0.08, top=0.91, hspace=0.17)
_MARGINS_PHASE = dict(left=0.1, right=0.97, bottom=0.1, top=0.9)
_MARGINS_SENSING = dict(left=0.1, right=0.985, bottom=0.06, top=0.93, hspace=0.22)
#: the height of one more title line [in] (fontsize medium)
_TITLE_LINE = 0.19
#: characters of a line of --set changes (fontsize medium) per inch of figure width
_CHARS_PER_INCH = 13
_RPM = 60.0 / (2.0 * np.pi)          # rpm per rad/s


def _thin(fig: Figure, t: np.ndarray, y: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """``(t, y)`` decimated to the figure's pixel columns (:func:`.common.decimate`: every
    column's extremes kept)."""
    return decimate(t, y, int(fig.get_figwidth() * DPI))


def _add_rpm_axis(ax) -> None:
    """A second y axis on the right in rpm = rad/s · 60/(2π)."""
    sec = ax.secondary_yaxis("right", functions=(lambda w: w * _RPM, lambda n: n / _RPM))
    sec.set_ylabel("speed [rpm]")


def _suptitle(fig: Figure, heading: str, changes: Sequence[str], margins: dict) -> dict:
    """Write ``heading`` and, on their own lines, the ``--set`` items in full as the figure's
    title, each wrapped to the figure's width (never cut at its edges: the heading is measured
    once, and wrapped when it is wider than the figure); returns ``margins`` with ``top``
    lowered by the extra lines."""
    from matplotlib.backends.backend_agg import FigureCanvasAgg

    title = fig.suptitle(heading, fontsize="medium")
    room = 0.96 * fig.bbox.width                    # [px]
    wide = title.get_window_extent(FigureCanvasAgg(fig).get_renderer()).width
    lines = [heading] if wide <= room else textwrap.wrap(heading, width=max(20, int(len(heading) * room / wide)))
    if changes:
        width = int(fig.get_figwidth() * _CHARS_PER_INCH)
        lines += textwrap.wrap("changed by --set: " + "  ".join(changes), width=width)
    title.set_text("\n".join(lines))
    extra = (len(lines) - 1) * _TITLE_LINE / fig.get_figheight()
    return {**margins, "top": margins["top"] - extra}


def _style(i: int, name: str) -> dict:
    base = name.rsplit("/", 1)[-1]
    if base in _STYLES and "/" not in name:
        return dict(_STYLES[base])
    return dict(color=_OTHER_COLORS[i % len(_OTHER_COLORS)], ls=_OTHER_LS[i % len(_OTHER_LS)], lw=1.4, zorder=2)


def _label(name: str, tr: Trace) -> str:
    return name if tr.status == "ok" else f"{name} ({tr.status})"


def _stage_label(stage_starts: Sequence[float]) -> str:
    """The legend entry of the stage marks, with the switch times of the run itself."""
    times = ", ".join(f"{t:g}" for t in stage_starts)
    return f"friction stage switch{'es' if len(stage_starts) > 1 else ''} at t = {times} s"


def _mark_stages(ax, stage_starts: Sequence[float], label: bool) -> None:
    for j, t in enumerate(stage_starts):
        ax.axvline(t, color="0.35", ls=":", lw=1.0, zorder=1,
                   label=_stage_label(stage_starts) if label and j == 0 else None)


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
                  stage_starts: tuple[float, ...], changes: Sequence[str] = ()) -> Figure:
    fig = Figure(figsize=(8, 8))
    margins = _suptitle(fig, f"{short_title(title)}: cost and control", changes, _MARGINS_COST)
    ax_j, ax_u, ax_z = fig.subplots(3, 1, sharex=True, height_ratios=(1.0, 1.0, 1.0), gridspec_kw=margins)
    t_end = max((float(tr.t[-1]) for tr in traces.values() if tr.t.size), default=1.0)
    t_zoom = min(2.0, 0.25 * t_end) if not stage_starts else min(2.0, 0.25 * t_end, min(stage_starts))
    # a torque drive's command is a torque: drawn in kN m, as a driller reads it
    scale, unit, what = (1e-3, "kN m", "torque") if plant.drive_lag > 0 else (1.0, "V", "voltage")
    for i, (name, tr) in enumerate(traces.items()):
        st = _style(i, name)
        ax_j.plot(*_thin(fig, tr.t, tr.Jx), alpha=_ALPHA, label=_label(name, tr), **st)
        t_u, u = _thin(fig, tr.t, tr.u * scale)
        for ax in (ax_u, ax_z):
            ax.plot(t_u, u, drawstyle="steps-post", alpha=_ALPHA, label=_label(name, tr), **st)
    for sign in (1, -1):
        ax_u.axhline(sign * plant.u_max * scale, color="k", lw=0.8, ls="--", zorder=1,
                     label=r"$\pm u_{max}$" if sign > 0 else None)
    zoom = _zoom_limits(traces, t_zoom)
    if zoom is not None:
        ax_z.set_ylim(zoom[0] * scale, zoom[1] * scale)
    ax_j.set_ylabel(f"$J_x$ [{_JX_UNIT}]")
    # a Jx of 10^5 (the field string) as 1.5 with ×10^5 above the axis: tick labels of six digits
    # pushed the label off the figure's fixed left margin
    ax_j.ticklabel_format(axis="y", style="sci", scilimits=(-3, 4))
    ax_u.set_ylabel(f"u [{unit}]")
    ax_z.set_ylabel(f"u [{unit}], zoomed")
    ax_z.set_title(f"{what} on the scale of its values after t = {t_zoom:g} s (the start-up is clipped)",
                   fontsize="small")
    ax_z.set_xlabel("t [s]")
    for k, ax in enumerate((ax_j, ax_u, ax_z)):
        _mark_stages(ax, stage_starts, label=k == 0)
        ax.grid(True, alpha=0.3)
        ax.legend(fontsize="small")
    return fig


def _errors(traces: Mapping[str, Trace], plant: Plant, title: str,
            stage_starts: tuple[float, ...], changes: Sequence[str] = ()) -> Figure:
    last = plant.n_bodies - 1
    fig = Figure(figsize=(8, 6))
    margins = _suptitle(fig, f"{short_title(title)}: angle errors", changes, _MARGINS_ERRORS)
    axes = fig.subplots(2, 1, sharex=True, gridspec_kw=margins)
    for k, (ax, body) in enumerate(zip(axes, (0, last))):
        col = plant.angle_index(body)
        for i, (name, tr) in enumerate(traces.items()):
            ax.plot(*_thin(fig, tr.t, tr.eps[:, col]), alpha=_ALPHA, label=_label(name, tr), **_style(i, name))
        _mark_stages(ax, stage_starts, label=k == 0)
        ax.set_ylabel(rf"$\varepsilon_{{\varphi_{{{body}}}}}$ [rad]")
        ax.set_title(f"angle error of body {body}" + (" (motor side)" if body == 0 else " (bit)"),
                     fontsize="small")
        ax.grid(True, alpha=0.3)
        ax.legend(fontsize="small")
    axes[-1].set_xlabel("t [s]")
    return fig


def _speeds(traces: Mapping[str, Trace], plant: Plant, title: str,
            stage_starts: tuple[float, ...], changes: Sequence[str] = ()) -> Figure:
    """φ̇ of the bit (last body) and of the top drive (body 0) against t, in rad/s and rpm, with
    the set point (x_d's speed, x − ε) as a reference."""
    last = plant.n_bodies - 1
    fig = Figure(figsize=(8, 6))
    margins = _suptitle(fig, f"{short_title(title)}: speeds", changes, _MARGINS_SPEEDS)
    axes = fig.subplots(2, 1, sharex=True, gridspec_kw=margins)
    ref = next(iter(traces.values()))
    for k, (ax, body, what) in enumerate(zip(axes, (last, 0), ("bit", "top drive"))):
        col = plant.velocity_index(body)
        ax.plot(*_thin(fig, ref.t, ref.x[:, col] - ref.eps[:, col]), color="k", lw=0.9, ls=(0, (6, 3)), zorder=1,
                label=r"set point $\omega_d$")
        for i, (name, tr) in enumerate(traces.items()):
            ax.plot(*_thin(fig, tr.t, tr.x[:, col]), alpha=_ALPHA, label=_label(name, tr), **_style(i, name))
        _mark_stages(ax, stage_starts, label=k == 0)
        ax.axhline(0.0, color="0.6", lw=0.6, zorder=0)
        ax.set_ylabel(rf"{what} speed $\dot\varphi_{{{body}}}$ [rad/s]")
        _add_rpm_axis(ax)
        ax.grid(True, alpha=0.3)
    axes[0].legend(fontsize="small")          # one legend: the same lines in both panels
    axes[-1].set_xlabel("t [s]")
    return fig


def _phase_portrait(traces: Mapping[str, Trace], plant: Plant, title: str,
                    stage_starts: tuple[float, ...], changes: Sequence[str] = ()) -> Figure:
    """The bit's phase portrait as stick-slip studies draw it: bit speed φ̇_bit [rad/s] against
    the twist of the string φ_0 − φ_bit [rad] (stick-slip is a closed orbit that touches
    φ̇_bit = 0; a controlled run spirals into the point (T_F(ω_d)/k, ω_d)); a dot marks each
    run's start and a cross its end; the set point is given in rad/s and rpm. ``stage_starts`` is
    unused (no time axis)."""
    last = plant.n_bodies - 1
    fig = Figure(figsize=(7.5, 6))
    margins = _suptitle(fig, f"{short_title(title)}: bit phase portrait", changes, _MARGINS_PHASE)
    ax = fig.subplots(gridspec_kw=margins)
    a0, ab, wb = plant.angle_index(0), plant.angle_index(last), plant.velocity_index(last)
    ref = next(iter(traces.values()))
    w_d = float(ref.x[-1, wb] - ref.eps[-1, wb])
    ax.axhline(w_d, color="k", lw=0.9, ls=(0, (6, 3)), zorder=1,
               label=rf"set point $\omega_d$ = {w_d:.3g} rad/s = {w_d * _RPM:.3g} rpm")
    ax.axhline(0.0, color="0.6", lw=0.6, zorder=0)
    for i, (name, tr) in enumerate(traces.items()):
        st = _style(i, name)
        twist, speed = tr.x[:, a0] - tr.x[:, ab], tr.x[:, wb]
        ax.plot(twist, speed, alpha=_ALPHA, label=_label(name, tr), **st)
        ax.plot(twist[:1], speed[:1], ls="none", marker="o", ms=5, color=st["color"], zorder=4)
        ax.plot(twist[-1:], speed[-1:], ls="none", marker="x", ms=7, mew=2, color=st["color"], zorder=4)
    ax.set_xlabel(rf"twist $\varphi_0 - \varphi_{{{last}}}$ [rad]")
    ax.set_ylabel(rf"bit speed $\dot\varphi_{{{last}}}$ [rad/s]")      # rpm in the legend: a second axis costs ~0.04 s
    ax.set_title("o: start of a run, x: its end", fontsize="small")
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize="small")
    return fig


def _sensing(traces: Mapping[str, Trace], plant: Plant, title: str,
             stage_starts: tuple[float, ...], changes: Sequence[str] = ()) -> Figure:
    """What the controllers knew against what was: per controller, the truth (solid) and its
    estimate x̂ (dashed, same colour) of the top drive's angle error ε_φ0 [rad], its speed φ̇_0
    and the bit's speed φ̇_bit [rad/s], then the disturbance the controllers were given (f,
    dashed) against the one read off the plant (f_true, solid) [N m], each friction. Only the
    runs that recorded an estimate (sensors on) are drawn."""
    sensed = {name: tr for name, tr in traces.items() if tr.x_hat is not None}
    last = plant.n_bodies - 1
    a0, w0, wb = plant.angle_index(0), plant.velocity_index(0), plant.velocity_index(last)
    fig = Figure(figsize=(8, 10))
    margins = _suptitle(fig, f"{short_title(title)}: estimate vs truth", changes, _MARGINS_SENSING)
    axes = fig.subplots(4, 1, sharex=True, gridspec_kw=margins)
    panels = ((a0, True, r"$\varepsilon_{\varphi_0}$ [rad]", "top-drive angle error (x - x_d)"),
              (w0, False, r"$\dot\varphi_0$ [rad/s]", "top-drive speed"),
              (wb, False, rf"$\dot\varphi_{{{last}}}$ [rad/s]", f"bit speed (body {last})"))
    for ax, (col, error, ylabel, what) in zip(axes, panels):
        for i, (name, tr) in enumerate(sensed.items()):
            st = _style(i, name)
            x_d = tr.x[:, col] - tr.eps[:, col]
            true, est = (tr.eps[:, col], tr.x_hat[:, col] - x_d) if error else (tr.x[:, col], tr.x_hat[:, col])
            ax.plot(*_thin(fig, tr.t, true), alpha=_ALPHA, label=f"{_label(name, tr)}: true", **{**st, "ls": "-"})
            ax.plot(*_thin(fig, tr.t, est), alpha=_ALPHA, label=f"{_label(name, tr)}: estimate", **{**st, "ls": "--"})
        ax.set_ylabel(ylabel)
        ax.set_title(f"{what}: true (solid) and estimated (dashed)", fontsize="small")
    ax_f = axes[-1]
    for i, (name, tr) in enumerate(sensed.items()):
        st = _style(i, name)
        for j in range(tr.f.shape[1]):
            tag = f" [{j}]" if tr.f.shape[1] > 1 else ""
            ax_f.plot(*_thin(fig, tr.t, tr.f_true[:, j]), alpha=_ALPHA, label=f"{_label(name, tr)}{tag}: true",
                      **{**st, "ls": "-"})
            ax_f.plot(*_thin(fig, tr.t, tr.f[:, j]), alpha=_ALPHA, label=f"{_label(name, tr)}{tag}: measured",
                      **{**st, "ls": "--", "lw": 0.9})
    ax_f.set_ylabel(r"$T_F^\varepsilon$ [N m]")
    ax_f.set_title("disturbance: read off the plant (solid) and as the sensors read it (dashed)", fontsize="small")
    ax_f.set_xlabel("t [s]")
    for k, ax in enumerate(axes):
        _mark_stages(ax, stage_starts, label=k == 0)
        ax.grid(True, alpha=0.3)
        ax.legend(fontsize="x-small", ncol=2)
    return fig


_DRAW = {"speeds.png": _speeds, "phase_portrait.png": _phase_portrait,
         "cost_control.png": _cost_control, "errors.png": _errors}
#: the figures of a run, in the order :func:`plot_run` writes them
FIGURES = tuple(_DRAW)
#: the figure :func:`plot_run` adds after them when a run has sensors (its traces hold x̂)
SENSING_FIGURE = "sensing.png"
_DRAW[SENSING_FIGURE] = _sensing


def draw_figure(name: str, traces: Mapping[str, Trace], plant: Plant, title: str,
                stage_starts: Iterable[float] = (), changes: Sequence[str] = ()) -> Figure:
    """The Figure ``name`` (one of :data:`FIGURES` or :data:`SENSING_FIGURE`), drawn but not
    rendered (see :func:`plot_run`)."""
    starts = tuple(sorted(float(t) for t in stage_starts))
    return _DRAW[name](traces, plant, title, starts, tuple(changes))


def plot_one(name: str, traces: Mapping[str, Trace], plant: Plant, out_dir: str | os.PathLike[str],
             title: str, stage_starts: Iterable[float] = (), changes: Sequence[str] = ()) -> Path:
    """Write the figure ``name`` (one of :data:`FIGURES`) into ``out_dir``; returns its path."""
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    return save_png(draw_figure(name, traces, plant, title, stage_starts, changes), out / name)


def plot_run(traces: Mapping[str, Trace], plant: Plant, out_dir: str | os.PathLike[str],
             title: str, stage_starts: Iterable[float] = (), changes: Sequence[str] = ()) -> list[Path]:
    """Write the figures of one scenario into ``out_dir`` (created if needed).

    - ``speeds.png``: the speed φ̇ [rad/s, and rpm on the right axis] of the bit (last body)
      and of the top drive (body 0) vs t [s], with the set point ω_d;
    - ``phase_portrait.png``: the bit speed φ̇_bit [rad/s, rpm] against the twist
      φ_0 − φ_bit [rad] of the string;
    - ``cost_control.png``: Jx(t) (44) [rad² s + rad²/s], the voltage u(t) [V] with ±u_max, and
      u(t) zoomed after the start-up transient (cf. the paper's Figs 4, 11, 14);
    - ``errors.png``: angle error ε_φ [rad] of body 0 and of the last body vs t [s]
      (cf. Figs 5, 12, 15);
    - ``sensing.png``, only when a run has sensors (a trace holds ``x_hat``): the estimate x̂
      against the true state (top-drive angle error, top-drive and bit speed) and the measured
      disturbance against the true one (:data:`SENSING_FIGURE`).

    ``title`` is the run's description (its first line is shown); ``changes`` are the ``--set``
    items the run was made with, written out in full under it. ``stage_starts`` are the
    friction stage switches [s], marked on every panel against time with their times in the
    legend. Returns the paths written, in that order.
    """
    names = FIGURES + ((SENSING_FIGURE,) if any(tr.x_hat is not None for tr in traces.values()) else ())
    return [plot_one(name, traces, plant, out_dir, title, stage_starts, changes) for name in names]

