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


def test_an_estimator_started_at_the_operating_point_knows_it():
    """With sensors the Kalman estimator starts from the error it believes: −x_d(0) at rest, 0 at the
    operating point. Surface-only sensing, no noise, started steady: the LQR stays there (it was
    thrown off, Jx 124, when the estimator assumed a rig at rest)."""
    pb = _problem("surface_only.yaml", "start=operating_point", "noise.variance=0", "duration=2")
    tr = simulate(pb, FiniteHorizonLQR("lqr"))
    assert tr.status == "ok" and tr.Jx[-1] < 0.1 and np.abs(tr.eps[:, 7]).max() < 0.1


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
def test_at_5_rad_s_steady_drilling_is_unstable_and_its_bounce_grows_into_stick_slip_on_bottom():
    """The map's onset at 5 rad/s (1.2-2 kN, docs/studies.md) lies below the load at which the bounce
    lifts a rigidly turning bit off (2.4-2.8 kN). Started in steady drilling without noise, under
    the rig's PI and the map's damping, at 2 kN: rounding grows at the rate of the linearisation's
    rightmost (axial) root (5.17 1/s; the scheme at dt = 2.5e-4 s is slower by up to a fifth, as
    test_bitrock_stability measures), and by 24 s the string sticks and slips (SSI > 0.5 over the
    last 2 s), while the rigidly turning bit's bounce never leaves the bottom: the torsion turns the
    on-bottom bounce into stick-slip. At 1.2 kN, below the map's onset, the bounce grows and
    saturates as well and the string keeps turning (SSI < 0.05). At 10 rad/s and 3 kN, past the
    lift-off, it sticks and slips within the map's 8 s from either start."""
    from drillctl.studies import bitrock_stability as bs

    pb = _problem("bit_rock_rgd.yaml", "friction.0.damping=5000", "friction.0.hook.wob=2000", "omega_d=5",
                  "noise.variance=0", "start=operating_point", "duration=24")
    tr = simulate(pb, PISpeed("pi"))
    w, t = tr.x[:, 7], tr.t
    dev = [np.abs(w[(t >= a) & (t < a + 2.0)] - 5.0).max() for a in (2.0, 4.0)]
    bit = pb.truth.bit_of(pb)
    root = bs.newton_root(bs.linearise(pb.plant, bit, 5.0, "pi_speed"), bit.axial_roots(5.0)[0])
    rate = np.log(dev[1] / dev[0]) / 2.0
    assert 0.8 * root.real < rate < 1.05 * root.real, (rate, root)
    assert _ssi(tr) > 0.5
    assert bs.rigid_bounce(pb.plant, bit, 5.0, duration=24.0, window=22.0).off_bottom == 0.0
    light = simulate(_problem("bit_rock_rgd.yaml", "friction.0.damping=5000", "friction.0.hook.wob=1200", "omega_d=5",
                              "noise.variance=0", "start=operating_point", "duration=24"), PISpeed("pi"))
    assert _ssi(light) < 0.05                       # its bounce saturates too, and the string turns on
    past = simulate(_problem("bit_rock_rgd.yaml", "friction.0.damping=5000", "friction.0.hook.wob=3000", "omega_d=10",
                             "noise.variance=0", "start=operating_point"), PISpeed("pi"))
    assert _ssi(past) > 0.3
