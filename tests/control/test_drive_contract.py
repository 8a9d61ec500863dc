"""The contract tells a controller what its u drives (issue #35): a torque drive [N m] on the
field case, the paper's DC motor [V] on the lab chain, so that one class can serve both; the
league's u-peak heading carries each scenario's unit."""
from __future__ import annotations

from pathlib import Path

import numpy as np

from drillctl.control.contract import Controller, Design, drive_kind
from drillctl.league.table import u_unit
from drillctl.plant.chain import Plant
from drillctl.scenario import load_scenario
from drillctl.sim.simulate import design_for, simulate

ROOT = Path(__file__).resolve().parents[2]


class TorqueLoop(Controller):
    """One speed loop for both drives: the top-drive torque it wants, ΔT = −Kp ε̇_0 [N m], sent as
    a torque on a torque drive and, on a DC motor, as the voltage that gives it at the present
    speed, Δu = R_DC ΔT / K_e (T_D = K_e i, i = (u − K_e ω_0)/R_DC)."""

    def __init__(self, name, Kp):
        super().__init__(name)
        self.Kp = Kp

    def _reset_impl(self, design: Design) -> None:
        self.n = design.disc.A_d.shape[0] // 2
        self.seen = (design.drive, design.u_unit)
        p = design.plant
        self.per_torque = 1.0 if design.drive == "torque" else p.R_DC / p.K_e     # [u per N m]

    def _step_impl(self, eps, f, u_d):
        return u_d - self.per_torque * self.Kp * float(eps[self.n])


def test_the_design_names_the_drive_and_the_unit_of_u():
    """The field scenario's drive is `kind: torque` (its YAML), the paper's chain a DC motor."""
    field = design_for(load_scenario(ROOT / "scenarios" / "field_well_b.yaml").to_problem())
    lab = design_for(load_scenario(ROOT / "scenarios" / "single_friction.yaml").to_problem())
    assert (field.drive, field.u_unit) == ("torque", "N m")
    assert (lab.drive, lab.u_unit) == ("dc_motor", "V")
    assert drive_kind(None) == "dc_motor" and drive_kind(Plant(drive_lag=0.02)) == "torque"


def test_one_controller_class_runs_on_both_drives_knowing_which():
    """The same class on the lab chain (volts) and on the field string (newton metres): each run
    is told its drive and ends ok; on the field its u stays within the torque drive's 60 kN m."""
    for name, want in (("single_friction", ("dc_motor", "V")), ("field_well_b", ("torque", "N m"))):
        problem = load_scenario(ROOT / "scenarios" / f"{name}.yaml", ["duration=0.1"]).to_problem()
        c = TorqueLoop("loop", Kp=50.0 if name == "single_friction" else 5e4)
        tr = simulate(problem, c, compiled=False)
        assert c.seen == want and tr.status == "ok" and np.all(np.isfinite(tr.u))
        assert np.abs(tr.u).max() <= problem.plant.u_max


def test_the_league_heads_u_peak_with_each_scenarios_unit():
    from drillctl.league.table import METRICS

    assert u_unit(load_scenario(ROOT / "scenarios" / "field_well_b.yaml")) == "N m"
    assert u_unit(load_scenario(ROOT / "scenarios" / "single_friction.yaml")) == "V"
    assert METRICS["u_peak"].format(unit="N m") == "u peak [N m]"
