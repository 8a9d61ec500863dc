"""Friction figures of the paper (see :mod:`.common`): the friction characteristics T_F(ω) of a
scenario's laws (Figs 3, 10, 13) and the measured friction torque of runs over time (Fig 7)."""
from __future__ import annotations

import os
from pathlib import Path
from typing import Mapping, Sequence

import numpy as np
from matplotlib.figure import Figure
from matplotlib.ticker import MaxNLocator

from ..plant.friction import FrictionLaw
from .common import save_png, short_title

__all__ = ["plot_friction_laws", "plot_friction_torque"]


def plot_friction_laws(laws: Sequence[tuple[str, FrictionLaw]], omega_d: float,
                       path: str | os.PathLike[str], title: str) -> Path:
    """T_F(ω) (1) [N m] of each labelled law over ω ∈ [−2ω_d, 2ω_d] [rad/s], the set point
    ω_d marked; a second panel zooms on |ω| ≤ 1 rad/s, where the static torque T_B acts."""
    fig = Figure(figsize=(9, 3.8))
    axes = fig.subplots(1, 2)
    span = max(2 * abs(omega_d), 1.0)
    for ax, lim in zip(axes, (span, 1.0)):
        w = np.linspace(-lim, lim, 2001)
        for i, (label, law) in enumerate(laws):
            ax.plot(w, law.torque_array(w), color=f"C{i}", lw=1.5, ls=("-", "--", "-.", ":")[i % 4], label=label)
        if abs(omega_d) <= lim:
            ax.axvline(omega_d, color="0.4", ls=":", lw=1.0, label=f"ω_d = {omega_d:g} rad/s")
        ax.set_xlim(-lim, lim)
        ax.xaxis.set_major_locator(MaxNLocator(nbins=5, steps=[1, 2, 2.5, 5, 10]))  # labels that do not touch
    return _finish(fig, axes, "angular velocity ω [rad/s]", "friction torque $T_F$ [N m]",
                   "zoom: |ω| ≤ 1 rad/s", title, path)


def plot_friction_torque(series: Mapping[str, tuple[np.ndarray, np.ndarray]],
                         path: str | os.PathLike[str], title: str) -> Path:
    """The measured disturbance T_F^ε(t) (20) [N m] of each labelled run, t [s], whole and
    zoomed on the last half of the run; the first run is drawn on top."""
    fig = Figure(figsize=(9, 3.8))
    axes = fig.subplots(1, 2)
    for i, (label, (t, f)) in enumerate(series.items()):
        for ax, keep in zip(axes, (np.ones_like(t, bool), t >= t[-1] / 2)):
            ax.plot(t[keep], f[keep], color=f"C{i}", lw=0.9, alpha=0.8, label=label,
                    zorder=len(series) - i)          # the first run on top: the quieter one stays visible
    return _finish(fig, axes, "t [s]", r"$T_F^\varepsilon$ [N m]", "second half of the run", title, path)


def _finish(fig: Figure, axes, xlabel: str, ylabel: str, zoom_title: str, title: str,
            path: str | os.PathLike[str]) -> Path:
    """What both two-panel figures share: labels and grid on each panel, the legend on the
    first, the zoom's title on the second, the figure's title; then the PNG."""
    for ax in axes:
        ax.set_xlabel(xlabel)
        ax.set_ylabel(ylabel)
        ax.grid(alpha=0.3)
    axes[0].legend(fontsize=8)
    axes[1].set_title(zoom_title, fontsize=9)
    fig.suptitle(short_title(title), fontsize=10)
    fig.tight_layout()
    return save_png(fig, path)
