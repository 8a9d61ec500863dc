"""The figure of a bit-rock run (issue #37): the bit's speed, the weight on bit and the rate of
penetration against time, every controller on each panel, with the steady drilling state at the
set-point as a dotted line (the operating point every controller is designed around)."""
from __future__ import annotations

import os
from pathlib import Path
from typing import Mapping

from matplotlib.figure import Figure

from ..plant.bitrock import SteadyDrilling
from ..plant.chain import Plant
from ..sim.simulate import Trace
from .common import save_png, short_title

__all__ = ["plot_bit", "BIT_FIGURE"]

#: the file the figure is written to
BIT_FIGURE = "bit_rock.png"
_MPH = 3600.0                                   # m/h per m/s


def plot_bit(traces: Mapping[str, Trace], plant: Plant, out_dir: str | os.PathLike[str], title: str,
             steady: SteadyDrilling | None = None, omega_d: float | None = None) -> list[Path]:
    """Draw the bit's speed [rad/s], WOB [kN] and ROP [m/h] of every run in ``traces`` that
    has them (a bit-rock plant) into ``out_dir``/:data:`BIT_FIGURE`; returns [path], or []
    when no run has them. ``steady`` and ``omega_d`` [rad/s] draw the steady drilling state."""
    runs = {k: tr for k, tr in traces.items() if "bit_rop" in tr.info and tr.t.size}
    if not runs:
        return []
    fig = Figure(figsize=(8.0, 7.5))
    axes = fig.subplots(3, 1, sharex=True)
    bit = plant.velocity_index(plant.n_bodies - 1)
    for j, (name, tr) in enumerate(runs.items()):
        style = dict(color=f"C{j % 10}", lw=1.0, alpha=0.85, label=name)
        axes[0].plot(tr.t, tr.x[:, bit], **style)
        axes[1].plot(tr.t[1:], tr.info["bit_wob"][1:] / 1e3, **style)
        axes[2].plot(tr.t[1:], tr.info["bit_rop"][1:] * _MPH, **style)
    if steady is not None:
        for ax, value in zip(axes, (omega_d, steady.W / 1e3, steady.V * _MPH)):
            if value is not None:
                ax.axhline(value, color="k", ls=":", lw=1.0, label="steady drilling")
    axes[0].set_ylabel("bit speed [rad/s]")
    axes[1].set_ylabel("WOB [kN]\n(mean over Ts)")
    axes[2].set_ylabel("ROP [m/h]\n(mean over Ts)")
    axes[2].set_xlabel("time [s]")
    axes[0].legend(loc="best", fontsize="small", ncol=2)
    for ax in axes:
        ax.grid(True, alpha=0.3)
    fig.suptitle(f"{short_title(title)}\nbit speed, weight on bit, rate of penetration")
    fig.subplots_adjust(left=0.12, right=0.98, bottom=0.07, top=0.92, hspace=0.12)
    return [save_png(fig, Path(out_dir) / BIT_FIGURE)]
