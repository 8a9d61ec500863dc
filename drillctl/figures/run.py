"""Figures of a run in the style of the paper's Figs 4-5, 11-12, 14-15 (see :mod:`.common`)."""
from __future__ import annotations

import os
from pathlib import Path
from typing import Mapping

from matplotlib.figure import Figure

from ..core.plant import Plant
from ..core.simulate import Trace
from .common import save_png

__all__ = ["plot_run"]


def _label(name: str, tr: Trace) -> str:
    return name if tr.status == "ok" else f"{name} ({tr.status})"


def _cost_control(traces: Mapping[str, Trace], title: str) -> Figure:
    fig = Figure(figsize=(8, 6), layout="constrained")
    ax_j, ax_u = fig.subplots(2, 1, sharex=True)
    for name, tr in traces.items():
        ax_j.plot(tr.t, tr.Jx, label=_label(name, tr))
        ax_u.plot(tr.t, tr.u, drawstyle="steps-post", label=_label(name, tr))
    ax_j.set_ylabel(r"$J_x$ (44) [rad$^2$ s + rad$^2$/s]")
    ax_u.set_ylabel("u [V]")
    ax_u.set_xlabel("t [s]")
    for ax in (ax_j, ax_u):
        ax.grid(True, alpha=0.3)
        ax.legend()
    fig.suptitle(f"{title}: cost and control")
    return fig


def _errors(traces: Mapping[str, Trace], plant: Plant, title: str) -> Figure:
    last = plant.n_bodies - 1
    fig = Figure(figsize=(8, 6), layout="constrained")
    axes = fig.subplots(2, 1, sharex=True)
    for ax, body in zip(axes, (0, last)):
        col = plant.angle_index(body)
        for name, tr in traces.items():
            ax.plot(tr.t, tr.eps[:, col], label=_label(name, tr))
        ax.set_ylabel(rf"$\varepsilon_{{\varphi_{body}}}$ [rad]")
        ax.set_title(f"angle error of body {body}")
        ax.grid(True, alpha=0.3)
        ax.legend()
    axes[-1].set_xlabel("t [s]")
    fig.suptitle(f"{title}: angle errors")
    return fig


def plot_run(traces: Mapping[str, Trace], plant: Plant, out_dir: str | os.PathLike[str],
             title: str) -> list[Path]:
    """Write the figures of one scenario into ``out_dir`` (created if needed).

    - ``cost_control.png``: Jx(t) (44) and the voltage u(t) [V], one line per controller
      (cf. the paper's Figs 4, 11, 14);
    - ``errors.png``: angle error ε_φ [rad] of body 0 and of the last body vs t [s]
      (cf. Figs 5, 12, 15).

    Returns the paths written, in that order.
    """
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    return [save_png(_cost_control(traces, title), out / "cost_control.png"),
            save_png(_errors(traces, plant, title), out / "errors.png")]
