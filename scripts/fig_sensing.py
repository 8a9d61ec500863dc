#!/usr/bin/env python3
"""The sensing study at a glance (docs/img/sensing.png): Jx(8 s) of the adaptive LQR, the LQG
and the plain LQR against (a) noise on the (24)-(25) sensors, (b) the disturbance's delay, and
(c) surface-only against full measurement, each point the mean over the sensor seeds with ± one
standard deviation, read from the sweeps' summaries that `make sweeps` writes
(results/sweeps/sensing_{noise,delay,surface}/summary.csv).

  scripts/fig_sensing.py [--sweeps results/sweeps] [--out docs/img/sensing.png]
"""
from __future__ import annotations

import argparse
from pathlib import Path

import pandas as pd
from matplotlib.figure import Figure

from drillctl.figures.common import save_png

REPO = Path(__file__).resolve().parent.parent
NAMES = {"adaptive": "adaptive LQR", "lqg": "LQG", "lqr": "plain LQR"}
COLORS = {"adaptive": "C0", "lqg": "C1", "lqr": "C2"}


def _ok(df: pd.DataFrame) -> pd.DataFrame:
    return df[(df["status"] == "ok") & df["Jx"].notna()]


def _lines(ax, df: pd.DataFrame, x: str, style: str = "-", label: str = "", hollow: bool = False) -> None:
    stats = _ok(df).groupby(["controller", x])["Jx"].agg(["mean", "std", "count"]).reset_index()
    for c, g in stats.groupby("controller"):
        ax.errorbar(g[x], g["mean"], yerr=g["std"].fillna(0.0), fmt=("s" if hollow else "o") + style, ms=4.5,
                    capsize=2, color=COLORS.get(c), mfc="white" if hollow else None, label=f"{NAMES.get(c, c)}{label}")


def draw(sweeps: Path, out: Path) -> None:
    noise = pd.read_csv(sweeps / "sensing_noise" / "summary.csv")
    delay = pd.read_csv(sweeps / "sensing_delay" / "summary.csv")
    surface = pd.read_csv(sweeps / "sensing_surface" / "summary.csv")
    n_seeds = int(noise.groupby(["s", "controller"]).size().max())
    fig = Figure(figsize=(14, 4.4))
    axes = fig.subplots(1, 3)
    _lines(axes[0], noise, "s")
    axes[0].set(xlabel="rms torque error of each (25) sensor, s [N m]", title="(a) noise on the (25) sensors")
    _lines(axes[1], delay, "delay_ms")
    axes[1].set(xlabel="delay of the (25) disturbance [ms]", title="(b) disturbance delay (s = 1 N m)")
    _lines(axes[2], surface[surface["measured"] == "full"], "delay_ms", ":", ", full (hollow)", hollow=True)
    _lines(axes[2], surface[surface["measured"] == "surface"], "delay_ms", "-", ", surface only")
    axes[2].set(xlabel="telemetry delay of the (25) sensors [ms]", title="(c) surface-only vs full measurement")
    top = 130.0
    if axes[1].get_ylim()[1] > top:                 # the longest delays are off this scale: say where
        axes[1].set_ylim(top=top)
        m = _ok(delay).groupby(["controller", "delay_ms"])["Jx"].mean()
        off = [(d, v) for (c, d), v in m.items() if c == "adaptive" and v > top]
        if off:
            axes[1].annotate("off scale: " + ", ".join(f"{v:.0f} at {d:g} ms" for d, v in off),
                             xy=(0.97, 0.95), xycoords="axes fraction", ha="right", va="top", fontsize=8,
                             color=COLORS["adaptive"])
    for ax in axes:
        ax.set_ylabel("$J_x$(8 s) (44)")
        ax.grid(alpha=0.3)
        ax.legend(fontsize=7)
    fig.suptitle(f"Does the adaptive LQR's advantage survive real sensors? (4.1 case; mean ± sd of {n_seeds} "
                 "sensor seeds)")
    fig.tight_layout()
    save_png(fig, out)


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--sweeps", type=Path, default=REPO / "results" / "sweeps")
    p.add_argument("--out", type=Path, default=REPO / "docs" / "img" / "sensing.png")
    a = p.parse_args()
    draw(a.sweeps, a.out)
    print(f"wrote {a.out}")


if __name__ == "__main__":
    main()
