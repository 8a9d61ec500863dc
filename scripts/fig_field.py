#!/usr/bin/env python3
"""The field case at a glance (docs/img/field_well_b.png): on Well B (scenarios/field_well_b.yaml,
a 2500 m distributed string), (a) the bit's and (b) the top drive's speed in rpm and (c) the top
drive's torque in kN m against time for each controller, from the run that `drillctl run
scenarios/field_well_b.yaml --out results/field_well_b` writes; (d) the stick-slip severity
against the set-point at each measured depth, from the sweep
`drillctl sweep scenarios/sweeps/field_speed_length.yaml` (results/sweeps/field_speed_length/).

  scripts/fig_field.py [--run results/field_well_b] [--sweep results/sweeps/field_speed_length]
                       [--out docs/img/field_well_b.png]
"""
from __future__ import annotations

import argparse
from pathlib import Path

import numpy as np
import pandas as pd
from matplotlib.figure import Figure

from drillctl.analysis.stats import t_interval
from drillctl.figures.common import save_png
from drillctl.io.traces import load_traces
from drillctl.run.scenario import scenario_of

REPO = Path(__file__).resolve().parent.parent
RPM = 60.0 / (2.0 * np.pi)
SHOWN = ("adaptive", "lqg", "lqr", "pi_speed", "torque_feedback")
STYLE = {"adaptive": ("C0", "-"), "lqg": ("C1", "--"), "lqr": ("C2", "-."), "pi_speed": ("C3", ":"),
         "torque_feedback": ("C4", "-")}


def draw(run: Path, sweep: Path, out: Path) -> None:
    traces = load_traces(run / "traces.h5")
    n = (traces["adaptive"].x.shape[1] - 1) // 2                 # bodies of the design model
    fig = Figure(figsize=(13, 8.5))
    (ax_b, ax_t), (ax_q, ax_s) = fig.subplots(2, 2)
    for name in SHOWN:
        tr = traces.get(name)
        if tr is None:
            continue
        color, ls = STYLE[name]
        kw = dict(color=color, ls=ls, lw=0.9, alpha=0.85, label=name)
        ax_b.plot(tr.t, tr.x[:, 2 * n - 1] * RPM, **kw)
        ax_t.plot(tr.t, tr.x[:, n] * RPM, **kw)
        ax_q.plot(tr.t, tr.x[:, 2 * n] / 1e3, **kw)
    set_rpm = scenario_of(run / "traces.h5").omega_d * RPM              # the run's own set-point
    for ax in (ax_b, ax_t):
        ax.axhline(set_rpm, color="k", lw=0.8, ls="--")
    ax_b.set(ylabel="bit speed [rpm]", title=f"(a) bit speed, Well B at {set_rpm:.0f} rpm")
    ax_t.set(ylabel="top-drive speed [rpm]", title="(b) top-drive speed")
    ax_q.set(ylabel="top-drive torque T_D [kN m]", xlabel="t [s]", title="(c) top-drive torque")
    df = pd.read_csv(sweep / "summary.csv")
    df = df[df["status"] == "ok"]
    for (name, md), g in df.groupby(["controller", "md"]):
        if name not in SHOWN:
            continue
        color, _ = STYLE[name]
        ls = {1500: ":", 2500: "-", 3500: "--"}.get(int(md), "-")
        stats = [(rpm, *t_interval(r["ssi_cycles"].to_numpy())) for rpm, r in g.groupby("rpm")]
        rpm, m, lo, hi = (np.array(v) for v in zip(*stats))
        ax_s.errorbar(rpm, m, yerr=np.nan_to_num([m - lo, hi - m]), ls=ls, marker="o", ms=3, color=color,
                      capsize=2, label=f"{name}, {md:g} m" if md == 2500 else None)
    ax_s.set(xlabel="set-point [rpm]", ylabel="SSI over two first-mode periods",
             title="(d) stick-slip severity, mean and 95 % CI over 5 replicates\n(1500 m dotted, 2500 m solid, "
                   "3500 m dashed)")
    for ax in (ax_b, ax_t, ax_q, ax_s):
        ax.grid(alpha=0.3)
    ax_b.legend(fontsize=7, loc="upper left")
    ax_s.legend(fontsize=7)
    ax_b.set_xlabel("t [s]")
    ax_t.set_xlabel("t [s]")
    fig.suptitle("A field-scale string: Well B of Aarsnes & Shor (2018), every controller (beyond the paper)")
    fig.tight_layout()
    save_png(fig, out)


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--run", type=Path, default=REPO / "results" / "field_well_b")
    p.add_argument("--sweep", type=Path, default=REPO / "results" / "sweeps" / "field_speed_length")
    p.add_argument("--out", type=Path, default=REPO / "docs" / "img" / "field_well_b.png")
    a = p.parse_args()
    draw(a.run, a.sweep, a.out)
    print(f"wrote {a.out}")


if __name__ == "__main__":
    main()
