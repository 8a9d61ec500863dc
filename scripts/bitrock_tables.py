#!/usr/bin/env python3
"""The tables of docs/studies.md's RGD section (issue #37), printed as markdown:

- ``linear``: what the linearisation of drillctl/studies/bitrock_stability.py says of each
  set-point of the stick-slip map (scenarios/sweeps/bit_rock_map.yaml: the Table 1 rig, the RGD
  bit, c_a = 5e3 N s/m): the rightmost root, the first hook load at which another root crosses
  the axis, and the axial damping's crossings (the least damping that stabilises steady drilling,
  and the one beyond which the torsion loses it);
- ``map``: the map's SSI per point and controller, the mean over the replicates and its 95 %
  Student-t interval (drillctl.analysis.stats.t_interval), from the sweep's summary.csv (``--sweep``
  results/sweeps/bit_rock_onset for the onset's finer sweep, scenarios/sweeps/bit_rock_onset.yaml);
- ``liftoff``: per set-point, the least hook load at which the bit, turned at the set speed by a
  rigid string, leaves the bottom (bitrock_stability.lift_off_load) at the scenario's dt and at
  half of it.

  scripts/bitrock_tables.py linear
  scripts/bitrock_tables.py map [--sweep results/sweeps/bit_rock_map]
  scripts/bitrock_tables.py liftoff
"""
from __future__ import annotations

import argparse
from pathlib import Path

from drillctl.analysis.stats import t_interval
from drillctl.plant.bitrock import BitRock
from drillctl.scenario.load import load_scenario
from drillctl.studies import bitrock_stability as bs

REPO = Path(__file__).resolve().parent.parent
SCENARIO = REPO / "scenarios" / "bit_rock_rgd.yaml"
MAP_DAMPING = 5000.0                                     # [N s/m], the map's friction.0.damping
SET_POINTS = (5.0, 10.0, 20.0)                           # [rad/s], the map's omega_d
WOBS = (1200.0, 2000.0, 3000.0, 4000.0)                  # [N], the map's hook loads


def _bit(wob: float, damping: float) -> tuple:
    scn = load_scenario(SCENARIO, [f"friction.0.hook.wob={wob}", f"friction.0.damping={damping}"])
    prob = scn.to_problem()
    bit = prob.truth.bit_of(prob)
    assert isinstance(bit, BitRock)
    return prob.plant, bit


def linear_table() -> str:
    """One row per set-point and controller; c* checked by the spectral method (every root but the
    trivial in the left half-plane at 1.02 c*, one in the right at 0.98 c*)."""
    rows = ["| ω_d [rad/s] | controller | rightmost root at 1.2 / 4 kN [1/s] "
            "| first load another root crosses at [kN] (Ω [rad/s]) | c* [N s/m] (Ω) "
            "| torsion unstable beyond c_a [N s/m] (Ω) |",
            "|---|---|---|---|---|---|"]
    for omega in SET_POINTS:
        for ctrl in ("open_loop", "pi_speed", "torque_feedback"):
            roots = []
            for wob in (1200.0, 4000.0):
                plant, bit = _bit(wob, MAP_DAMPING)
                roots.append(bs.newton_root(bs.linearise(plant, bit, omega, ctrl), bit.axial_roots(omega)[0]))
            plant, bit = _bit(3000.0, MAP_DAMPING)
            W, Om = bs.wob_crossings(plant, bit, omega, ctrl)[0]
            cross = bs.damping_crossings(plant, bit, omega, ctrl)
            leave = [c for c in cross if c[2] < 0]
            enter = [c for c in cross if c[2] > 0]
            c_star = max(leave)
            tors = f"{min(enter)[0]:.4g} ({min(enter)[1]:.2f})" if enter else "–"
            for f, stable in ((1.02, True), (0.98, False)):
                dde = bs.linearise(plant, bs._with_damping(bit, f * c_star[0]), omega, ctrl)
                right = bs.roots(dde, nodes=int(250.0 * dde.tau) + 20)[0]      # resolves ℑs up to ~250 1/s
                assert (right.real < 0) == stable, (omega, ctrl, f, right)
            rows.append(f"| {omega:g} | {ctrl} | {roots[0].real:.3f} ± {roots[0].imag:.1f}i / {roots[1].real:.3f} ± "
                        f"{roots[1].imag:.1f}i | {W / 1e3:.1f} ({Om:.2f}) | {c_star[0]:.4g} ({c_star[1]:.1f}) | "
                        f"{tors} |")
    return "\n".join(rows)


def lift_off_table() -> str:
    """Per set-point, the rigidly turning bit's lift-off load (bitrock_stability.lift_off_load, 8 s
    runs from steady drilling, brackets of 50 N) at the scenario's dt and at half of it."""
    import dataclasses

    rows = ["| ω_d [rad/s] | lift-off load, dt = 2.5e-4 s [kN] | dt = 1.25e-4 s [kN] |", "|---|---|---|"]
    for omega in SET_POINTS:
        plant, bit = _bit(1528.0, MAP_DAMPING)
        fine = dataclasses.replace(bit, dt=bit.dt / 2, history_cells=2 * bit.history_cells)
        got = [bs.lift_off_load(plant, b, omega, WOBS[0], WOBS[-1]) for b in (bit, fine)]
        cells = ["–" if g is None else f"{g[0] / 1e3:.3f}–{g[1] / 1e3:.3f}" for g in got]
        rows.append(f"| {omega:g} | {cells[0]} | {cells[1]} |")
    return "\n".join(rows)


def map_table(sweep: Path) -> str:
    """The sweep's SSI per hook load, set-point and controller (the loads and set-points sorted,
    the controllers in the sweep file's order, sweep.json's): the map's, or bit_rock_onset's."""
    import json

    import pandas as pd

    df = pd.read_csv(sweep / "summary.csv")
    df = df[df["status"] == "ok"]
    controllers = json.loads((sweep / "sweep.json").read_text())["controllers"]
    head = "| WOB [N] | ω_d [rad/s] | " + " | ".join(controllers) + " |"
    rows = [head, "|" + "---|" * (2 + len(controllers))]
    for wob in sorted(df["hook_load"].unique()):
        for omega in sorted(df["omega_d"].unique()):
            cells = []
            for ctrl in controllers:
                at = (df["hook_load"] == wob) & (df["omega_d"] == omega) & (df["controller"] == ctrl)
                vals = df[at]["ssi"].to_numpy()
                m, lo, hi = t_interval(vals)
                cells.append(f"{m:.3f} [{max(lo, 0.0):.3f}, {hi:.3f}] ({vals.size})")
            rows.append(f"| {wob:g} | {omega:g} | " + " | ".join(cells) + " |")
    return "\n".join(rows)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("table", choices=("linear", "map", "liftoff"))
    ap.add_argument("--sweep", type=Path, default=REPO / "results" / "sweeps" / "bit_rock_map")
    args = ap.parse_args()
    tables = {"linear": linear_table, "map": lambda: map_table(args.sweep), "liftoff": lift_off_table}
    print(tables[args.table]())


if __name__ == "__main__":
    main()
