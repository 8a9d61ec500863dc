"""Accuracy of the plant integrator on every shipped scenario: Jx within 1e-4 relative of the
same closed-loop run integrated with 16× finer sub-steps (the integrator is order 4, so the
finer run is ~65 000× more accurate and serves as the reference)."""
from __future__ import annotations

from pathlib import Path

import pytest

from drillctl.scenario import load_scenario
from drillctl.sim.simulate import simulate

SCENARIOS = Path(__file__).resolve().parents[2] / "scenarios"
SHIPPED = ["single_friction", "friction_noise_g1", "friction_noise_g200", "step_friction", "two_frictions"]


@pytest.mark.parametrize("controller", ["adaptive", "lqg"])
@pytest.mark.parametrize("name", SHIPPED)
def test_jx_converged_against_16x_finer_integration(name, controller):
    scn = load_scenario(SCENARIOS / f"{name}.yaml")
    fine = load_scenario(SCENARIOS / f"{name}.yaml", [f"integrator.substeps={16 * scn.integrator.substeps}"])
    pick = lambda s: next(c for c in s.build_controllers() if c.name == controller)
    coarse_tr = simulate(scn.to_problem(), pick(scn))
    fine_tr = simulate(fine.to_problem(), pick(fine))
    assert coarse_tr.status == fine_tr.status == "ok"
    assert coarse_tr.Jx[-1] == pytest.approx(fine_tr.Jx[-1], rel=1e-4)
    # and the trajectory, not only its cost: angle errors agree to 1e-4 rad at every sample
    assert abs(coarse_tr.eps[:, :4] - fine_tr.eps[:, :4]).max() < 1e-4
