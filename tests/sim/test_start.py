"""Where a run starts (Problem.start, the scenario's ``start``): at rest, as the paper's runs, or
at the first stage's operating point x_d(0) (13). The operating point is an exact solution of the
model (4) under a friction law that slips at ω_d and the voltage u_d, so a run started there
without noise stays there to rounding, on the compiled loop and the Python loop alike; a bit–rock
bit started there drills at the closed form's steady state (BitRock.steady) while steady drilling
is stable."""
from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from drillctl.controllers import FiniteHorizonLQR, OpenLoop, PISpeed
from drillctl.errors import InputError
from drillctl.scenario import load_scenario
from drillctl.sim.simulate import ClosedLoop, simulate

SCENARIOS = Path(__file__).resolve().parents[2] / "scenarios"


def _problem(name: str, *changes: str):
    return load_scenario(str(SCENARIOS / name), list(changes)).to_problem()


@pytest.mark.parametrize("compiled", [True, False])
def test_a_run_started_at_the_operating_point_stays_there(compiled):
    at_rest = _problem("single_friction.yaml", "noise.variance=0", "duration=2")
    steady = _problem("single_friction.yaml", "noise.variance=0", "duration=2", "start=operating_point")
    for ctrl in (OpenLoop("ol"), FiniteHorizonLQR("lqr")):
        tr = simulate(steady, ctrl, compiled=compiled)
        assert tr.status == "ok" and tr.events == 0 and np.all(tr.modes == 1)
        assert np.abs(tr.eps).max() < 1e-6 and tr.Jx[-1] < 1e-12
        np.testing.assert_allclose(tr.x[0], steady.stages().at(0.0).ref.at(0.0), rtol=0, atol=0)
        assert simulate(at_rest, ctrl, compiled=compiled).Jx[-1] > 1.0       # from rest it must spin up


def test_the_compiled_and_python_loops_agree_from_the_operating_point():
    pb = _problem("single_friction.yaml", "duration=1", "start=operating_point")         # with its noise
    a, b = (simulate(pb, FiniteHorizonLQR("lqr"), compiled=c) for c in (True, False))
    np.testing.assert_array_equal(a.x, b.x)
    np.testing.assert_array_equal(a.Jx, b.Jx)


def test_a_bit_started_drilling_steadily_above_c_star_drills_at_the_closed_form():
    """Axial damping 5e4 N s/m, above the delay equation's boundary c* ≈ 3.9e4: steady drilling is
    stable, so the open loop's bit turns at ω_d and drills at BitRock.steady's ROP and torque."""
    pb = _problem("bit_rock_rgd.yaml", "start=operating_point", "friction.0.damping=5e4", "friction.0.hook.wob=4000",
                  "duration=1")
    steady = pb.truth.bit_of(pb).steady(pb.omega_d)
    tr = simulate(pb, OpenLoop("ol"))
    assert tr.status == "ok" and np.abs(tr.x[:, pb.plant.velocity_index(3)] - pb.omega_d).max() < 1e-8
    np.testing.assert_allclose(tr.info["bit_rop"][1:], steady.V, rtol=1e-9)
    np.testing.assert_allclose(tr.info["bit_tob"][1:], steady.T, rtol=1e-9)
    rest = simulate(_problem("bit_rock_rgd.yaml", "friction.0.damping=5e4", "friction.0.hook.wob=4000", "duration=1"),
                    OpenLoop("ol"))
    assert abs(rest.x[1, 7]) < 0.5 * pb.omega_d                    # the default still starts at rest


def test_an_unknown_start_is_refused():
    with pytest.raises(InputError, match="start"):
        load_scenario(str(SCENARIOS / "single_friction.yaml"), ["start=moving"])
    pb = _problem("single_friction.yaml")
    import dataclasses

    with pytest.raises(ValueError, match="start must be one of"):
        ClosedLoop(dataclasses.replace(pb, start="moving"))


def _ssi(tr, window: int = 400) -> float:
    w = tr.x[-window:, 7]
    return float((w.max() - w.min()) / (2.0 * w.mean()))


@pytest.mark.slow
def test_at_5_rad_s_the_maps_stick_slip_coexists_with_stable_steady_drilling():
    """The stick-slip map's onset at 5 rad/s (1.2-2 kN, docs/studies.md) lies below the load at
    which the bounce lifts the bit off (2.4-2.8 kN). Without noise, under the rig's PI and the
    map's damping, the string started in steady drilling stays steady at 2 and 3 kN (SSI < 0.01
    over the last 2 s of 8), while started from rest it sticks and slips (SSI > 0.2): a stick-slip
    cycle beside a stable steady state. At 10 rad/s and 3 kN, past the lift-off, it sticks and slips
    from either start."""
    for wob in (2000.0, 3000.0):
        runs = {start: simulate(_problem("bit_rock_rgd.yaml", "friction.0.damping=5000", f"friction.0.hook.wob={wob}",
                                         "omega_d=5", "noise.variance=0", f"start={start}"), PISpeed("pi"))
                for start in ("rest", "operating_point")}
        assert _ssi(runs["operating_point"]) < 0.01 and _ssi(runs["rest"]) > 0.2, wob
    past = simulate(_problem("bit_rock_rgd.yaml", "friction.0.damping=5000", "friction.0.hook.wob=3000", "omega_d=10",
                             "noise.variance=0", "start=operating_point"), PISpeed("pi"))
    assert _ssi(past) > 0.3


def test_the_field_strings_operating_point_is_an_equilibrium_of_its_scheme():
    """The distributed string started at field_reference's x_d(0) (the twist that carries the side
    friction and the bit's torque, every node at ω_d) under the open loop's u_d stays there."""
    pb = _problem("field_well_b.yaml", "start=operating_point", "noise.variance=0", "duration=0.5",
                  "controllers=[{kind: open_loop}]")
    tr = simulate(pb, OpenLoop("ol"))
    assert tr.status == "ok" and tr.events == 0
    assert np.abs(tr.eps).max() < 1e-8 and tr.Jx[-1] < 1e-15
    rest = _problem("field_well_b.yaml", "noise.variance=0", "duration=0.5", "controllers=[{kind: open_loop}]")
    assert simulate(rest, OpenLoop("ol")).Jx[-1] > 1.0
