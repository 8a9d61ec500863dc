#!/usr/bin/env python3
"""The field string's bit speed against its estimate from rig sensing (docs/img/rig_sensing.png,
issue #36): field_well_b measured at the surface only (the top drive's angle, speed and torque),
the estimator on the auto modal truncation, the plain LQR acting on the estimate: (a) a constant
bit torque (no Stribeck drop), noise-free, the bit's torque given; (b) the same with the bit's
torque estimated by the filter (disturbance: observer); (c) the shipped stick-slipping case with
the observer. Solid: the bit's speed; dashed: its estimate.

  scripts/fig_rig_sensing.py [--out docs/img/rig_sensing.png]
"""
from __future__ import annotations

import argparse
from pathlib import Path

from matplotlib.figure import Figure

from drillctl.figures.common import save_png
from drillctl.scenario.load import load_scenario
from drillctl.sim.simulate import simulate

REPO = Path(__file__).resolve().parent.parent
FIELD = REPO / "scenarios" / "field_well_b.yaml"
CASES = [("(a) constant bit torque, bit torque given", ["friction.0.stages.0.T_B=3000.0"]),
         ("(b) constant bit torque, bit torque estimated", ["friction.0.stages.0.T_B=3000.0",
                                                            "sensors.disturbance=observer"]),
         ("(c) the shipped case (Stribeck bit), estimated", ["sensors.disturbance=observer"])]


def draw(out: Path) -> None:
    fig = Figure(figsize=(14, 4.2))
    axes = fig.subplots(1, len(CASES), sharey=True)
    for ax, (title, sets) in zip(axes, CASES):
        sc = load_scenario(FIELD, ["sensors.measured=surface", "controllers=[{kind: lqr}]", *sets])
        problem = sc.to_problem()
        trace = simulate(problem, sc.build_controllers()[0])
        n = problem.plant.n_bodies
        rpm = 60.0 / (2 * 3.141592653589793)
        ax.plot(trace.t, trace.x[:, 2 * n - 1] * rpm, "C0-", lw=1.0, label="bit speed")
        ax.plot(trace.t, trace.x_hat[:, 2 * n - 1] * rpm, "C1--", lw=1.0, label="its estimate (surface only)")
        ax.plot(trace.t, trace.x[:, n] * rpm, "C2-", lw=0.6, alpha=0.6, label="top-drive speed")
        ax.set(title=title, xlabel="t [s]")
        ax.set_ylim(-20, 120)
        ax.grid(alpha=0.3)
    axes[0].set_ylabel("speed [rpm]")
    axes[0].legend(fontsize=7)
    fig.suptitle("field_well_b, measured at the surface: the bit's speed and the Kalman estimate on the auto modal "
                 "truncation (plain LQR on the estimate)")
    fig.tight_layout()
    save_png(fig, out)


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--out", type=Path, default=REPO / "docs" / "img" / "rig_sensing.png")
    a = p.parse_args()
    draw(a.out)
    print(f"wrote {a.out}")


if __name__ == "__main__":
    main()
