#!/usr/bin/env python3
"""Where each controller holds the bit out of stick-slip under rig sensing (issue #36,
docs/img/rig_speed_depth.png), from the sweep `drillctl sweep scenarios/sweeps/rig_speed_depth.yaml`
(results/sweeps/rig_speed_depth/): Well B measured at the surface only, set-point x measured depth,
3 replicates a point; with ``--axis inclination`` the same for
scenarios/sweeps/rig_speed_inclination.yaml (set-point x the tangent section's inclination, at 2500 m).

(a) the bit's and (b) the top drive's speed in rpm and (c) the top drive's torque in kN m against
time for each controller at one point of the sweep (40 rpm, 2500 m or 60 degrees, replicate 0 by
default); below, one map per controller: the share of replicates in stick-slip at each set-point and
depth (or inclination), with its 95 % Wilson interval. A replicate is in stick-slip when its bit
stops (|w_bit| < 0.1 rad/s, the metrics' STUCK_SPEED) anywhere in the last two periods of the
string's first mode (the window of ssi_cycles, which follows the depth). Writes the map's numbers to
<sweep>/map.csv as well.

  scripts/fig_rig_map.py [--axis md|inclination] [--sweep results/sweeps/rig_speed_<axis>]
                         [--out docs/img/rig_speed_<axis>.png] [--rpm 40] [--at 2500 | 60]
"""
from __future__ import annotations

import argparse
import json
from pathlib import Path

import numpy as np
import pandas as pd
from matplotlib.figure import Figure

from drillctl.analysis.metrics import STUCK_SPEED, cycles_window, window_slice
from drillctl.analysis.stats import t_interval, wilson_interval
from drillctl.figures.common import save_png
from drillctl.io.traces import load_traces
from drillctl.run.scenario import scenario_of

REPO = Path(__file__).resolve().parent.parent
RPM = 60.0 / (2.0 * np.pi)
#: the second axis of each map: its sweep's name, its label, the value the time panels show by default
AXES = {"md": ("rig_speed_depth", "measured depth [m]", "m MD", 2500.0),
        "inclination": ("rig_speed_inclination", "inclination of the tangent section [deg]", "deg", 60.0)}
STYLE = {"adaptive": ("C0", "-"), "lqg": ("C1", "--"), "lqr": ("C2", "-."), "pi_speed": ("C3", ":"),
         "torque_feedback": ("C4", "-"), "soft_speed": ("C5", "-"), "soft_torque": ("C6", "--"),
         "z_torque": ("C7", "-.")}


def stuck_in_window(tr, window: float) -> bool:
    """Whether the bit stops (|w_bit| < STUCK_SPEED) in the trace's last ``window`` seconds."""
    n = (tr.x.shape[1] - 1) // 2
    w = tr.x[window_slice(tr.t, window), 2 * n - 1]
    return bool(w.size) and bool(np.any(np.abs(w) < STUCK_SPEED))


def runs(sweep: Path, axis: str = "md") -> pd.DataFrame:
    """One row per point and controller: rpm, ``axis``, replicate, stuck (bool), ssi_cycles, status."""
    rows = []
    for point in sorted((sweep / "points").iterdir()):
        meta = json.loads((point / "point.json").read_text())
        if not (point / "traces.h5").exists():
            continue
        window = cycles_window(scenario_of(point / "traces.h5").to_problem().plant)
        summary = pd.read_csv(point / "summary.csv").set_index("controller")
        for name, tr in load_traces(point / "traces.h5").items():
            v = meta["values"]
            ok = tr.status == "ok"
            rows.append({"rpm": v["rpm"], axis: v[axis], "replicate": v["replicate"], "controller": name,
                         "status": tr.status, "stuck": ok and stuck_in_window(tr, window),
                         "ssi_cycles": float(summary.loc[name, "ssi_cycles"]), "window_s": window,
                         "point": point.name})
    return pd.DataFrame(rows)


def table(df: pd.DataFrame, axis: str = "md") -> pd.DataFrame:
    """Per controller, set-point and ``axis`` value: replicates, how many stuck, the Wilson interval
    of the stuck share, and the mean SSI with its 95 % t interval."""
    out = []
    for (name, rpm, value), g in df.groupby(["controller", "rpm", axis], sort=False):
        ok = g[g["status"] == "ok"]
        k, n = int(ok["stuck"].sum()), len(ok)
        share, lo, hi = wilson_interval(k, n)
        m, slo, shi = t_interval(ok["ssi_cycles"].to_numpy(dtype=float))
        out.append({"controller": name, "rpm": rpm, axis: value, "n": n, "failed": len(g) - n, "stuck": k,
                    "share": share, "share_low": lo, "share_high": hi, "ssi_mean": m, "ssi_low": slo,
                    "ssi_high": shi})
    return pd.DataFrame(out)


def draw(sweep: Path, out: Path, rpm: float, at: float, axis: str = "md") -> pd.DataFrame:
    _, label, unit, _ = AXES[axis]
    df = runs(sweep, axis)
    tab = table(df, axis)
    tab.to_csv(sweep / "map.csv", index=False)
    shown = [c for c in STYLE if c in set(df["controller"])]
    pick = df[(df["rpm"] == rpm) & (df[axis] == at) & (df["replicate"] == 0)]
    traces = load_traces(sweep / "points" / pick["point"].iloc[0] / "traces.h5")
    cols = 3
    rows = 1 + -(-len(shown) // cols)
    fig = Figure(figsize=(13, 3.3 * rows))
    grid = fig.add_gridspec(rows, cols)
    ax_b, ax_t, ax_q = (fig.add_subplot(grid[0, j]) for j in range(3))
    for name in shown:
        tr = traces.get(name)
        if tr is None:
            continue
        n = (tr.x.shape[1] - 1) // 2
        color, ls = STYLE[name]
        kw = dict(color=color, ls=ls, lw=0.9, alpha=0.85, label=name)
        ax_b.plot(tr.t, tr.x[:, 2 * n - 1] * RPM, **kw)
        ax_t.plot(tr.t, tr.x[:, n] * RPM, **kw)
        ax_q.plot(tr.t, tr.x[:, 2 * n] / 1e3, **kw)
    for ax in (ax_b, ax_t):
        ax.axhline(rpm, color="k", lw=0.8, ls="--")
    ax_b.set(xlabel="t [s]", ylabel="bit speed [rpm]", title=f"(a) bit speed at {rpm:g} rpm, {at:g} {unit}")
    ax_t.set(xlabel="t [s]", ylabel="top-drive speed [rpm]", title="(b) top-drive (surface) speed")
    ax_q.set(xlabel="t [s]", ylabel="top-drive torque [kN m]", title="(c) surface torque")
    for ax in (ax_b, ax_t, ax_q):
        ax.grid(alpha=0.3)
    ax_b.legend(fontsize=7, loc="upper left")
    rpms, mds = sorted(tab["rpm"].unique()), sorted(tab[axis].unique())
    for i, name in enumerate(shown):
        ax = fig.add_subplot(grid[1 + i // cols, i % cols])
        sub = tab[tab["controller"] == name].set_index([axis, "rpm"])
        share = np.array([[sub.loc[(d, r), "share"] if (d, r) in sub.index else np.nan for r in rpms] for d in mds])
        ax.imshow(share, cmap="Reds", vmin=0.0, vmax=1.0, origin="lower", aspect="auto")
        for a, d in enumerate(mds):
            for b, r in enumerate(rpms):
                if (d, r) not in sub.index:
                    ax.text(b, a, "not run", ha="center", va="center", fontsize=7)
                    continue
                s = sub.loc[(d, r)]
                ax.text(b, a, f"{s['stuck']}/{s['n']}\n[{s['share_low']:.2f}, {s['share_high']:.2f}]"
                        f"\nSSI {s['ssi_mean']:.2f}", ha="center", va="center", fontsize=7,
                        color="white" if s["share"] > 0.6 else "black")
        ax.set_xticks(range(len(rpms)), [f"{r:g}" for r in rpms])
        ax.set_yticks(range(len(mds)), [f"{d:g}" for d in mds])
        k, n = int(sub["stuck"].sum()), int(sub["n"].sum())
        _, lo, hi = wilson_interval(k, n)
        ax.set(xlabel="bit-speed set-point [rpm]", ylabel=label,
               title=f"({chr(ord('d') + i)}) {name}: {k}/{n} runs stuck [{lo:.2f}, {hi:.2f}]")
    fig.suptitle("Well B under rig sensing (surface only: top-drive angle, speed, torque): where each controller "
                 "holds the bit out of stick-slip\nstuck share k/n with its 95 % Wilson interval, mean SSI over two "
                 "first-mode periods (beyond the paper)", fontsize=10)
    fig.tight_layout()
    save_png(fig, out)
    return tab


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--axis", choices=tuple(AXES), default="md")
    p.add_argument("--sweep", type=Path, default=None)
    p.add_argument("--out", type=Path, default=None)
    p.add_argument("--rpm", type=float, default=40.0)
    p.add_argument("--at", type=float, default=None, help="the depth [m] or inclination [deg] of panels (a)-(c)")
    a = p.parse_args()
    name, _, _, at = AXES[a.axis]
    sweep = a.sweep or REPO / "results" / "sweeps" / name
    out = a.out or REPO / "docs" / "img" / f"{name}.png"
    tab = draw(sweep, out, a.rpm, at if a.at is None else a.at, a.axis)
    with pd.option_context("display.width", 200, "display.max_rows", 500):
        print(tab.sort_values(["controller", a.axis, "rpm"]).to_string(index=False,
                                                                       float_format=lambda v: f"{v:.3g}"))
    for name, g in tab.groupby("controller", sort=False):                 # every cell pooled
        k, n = int(g["stuck"].sum()), int(g["n"].sum())
        share, lo, hi = wilson_interval(k, n)
        print(f"{name}: {k}/{n} runs in stick-slip, {share:.2f} [{lo:.2f}, {hi:.2f}] (95 % Wilson)")
    print(f"wrote {out} and {sweep / 'map.csv'}")


if __name__ == "__main__":
    main()
