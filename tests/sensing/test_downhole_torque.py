"""The downhole torque reading ``tob`` (issue #36): a near-bit sub's strain gauge, the torque the
string applies to the bit. It is an output, not a state of the chain: a row of C that is not a row
of the identity. Each test holds the code to something independent of it: the torque of a spring
and a damper written out, the force balance of a bit turning steadily, G J / Δx of the scenario's
own section, the PBH test of a symmetric chain, a noise-free run of the linear model."""
from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

from drillctl.control.contract import Design
from drillctl.control.estimator import Outputs, StateEstimator
from drillctl.control.reduced import largest_seen
from drillctl.errors import ScenarioError
from drillctl.plant.chain import Plant, discretise, state_labels
from drillctl.sensing.sensors import SensorModel, Sensors, bit_torque_row, observability_problem, unobservable_states

ROOT = Path(__file__).resolve().parents[2]


def _chain(n=3, I=1.0, k=4.0, c=0.0):
    return Plant(inertias=(I,) * n, stiffness=(k,) * (n - 1), damping=(c,) * (n - 1), drive_lag=0.01, u_max=1.0)


def _load(name, *sets):
    from drillctl.scenario.load import load_scenario

    return load_scenario(ROOT / "scenarios" / name, list(sets))


# ---- the reading -------------------------------------------------------------------------------
def test_the_tob_row_is_the_torque_of_the_bits_spring_and_damper():
    p = Plant(inertias=(2.0, 1.0, 0.5), stiffness=(3.0, 7.0), damping=(0.2, 0.9), drive_lag=0.01, u_max=1.0)
    x = np.array([0.3, -0.1, 0.25, 4.0, 1.5, -2.0, 11.0])         # φ0..φ2, φ̇0..φ̇2, T_D
    # k_2 (φ1 − φ2) + c_2 (φ̇1 − φ̇2), by hand: 7 (−0.35) + 0.9 (3.5) = 0.7
    assert float(bit_torque_row(p) @ x) == pytest.approx(7.0 * (-0.1 - 0.25) + 0.9 * (1.5 + 2.0), abs=1e-12)
    C = Sensors(measured=("phi0", "tob")).output_matrix(3, p)
    assert C.shape == (2, 7) and np.array_equal(C[0], np.eye(7)[0])


def test_on_the_lab_chain_the_reading_at_rest_is_minus_the_bits_friction_at_the_set_point():
    # the reference is the chain turning steadily at ω_d: the bit does not accelerate, so the string
    # carries its friction, T_B(x_d) = T_F(ω_d) (Table 2's law); at rest T_B = 0, so y_tob = −T_F(ω_d).
    # A hold of u_d then twists the string: the reading follows k_3 (φ2 − φ3) + c_3 (φ̇2 − φ̇3)
    from drillctl.plant.friction import FrictionLaw, FrictionSchedule
    from drillctl.sim.simulate import ClosedLoop, Problem

    law = FrictionLaw(T_C=60.0, T_B=190.0, c_v=0.05, f_T=0.001, phi_c=1e-4)
    plant = Plant()
    sensors = Sensors(measured=("phi0", "dphi0", "current", "tob"))
    problem = Problem(plant, (FrictionSchedule.constant(3, law),), omega_d=10.0, Ts=0.005, duration=0.2,
                      Q=np.eye(9), R=1.0, sensors=sensors)
    loop = ClosedLoop(problem)
    obs = loop.reset()
    assert obs.y[-1] == pytest.approx(-law.torque(10.0), rel=1e-12)
    for _ in range(30):
        obs = loop.advance(obs.u_d)
    x = obs.x
    k3, c3 = plant.stiffness[2], plant.damping[2]
    by_hand = k3 * (x[2] - x[3]) + c3 * (x[6] - x[7])
    assert abs(by_hand) > 1.0                                     # the string is twisted by now
    assert obs.y[-1] + law.torque(10.0) == pytest.approx(by_hand, rel=1e-12)


def test_on_the_field_string_the_reading_is_g_j_over_dx_times_the_last_cells_twist():
    # Well B's string without side friction (its static band would hold the string), measured by an
    # at-bit tool (surface_downhole, perfect): after 1.5 s of a constant
    # torque at the top (the wave reaches the bit in 0.89 s) the reading's change is the
    # torque in the last cell, G J / Δx (θ_{N−1} − θ_N), from the scenario's BHA 4 section by hand
    from drillctl.sim.simulate import ClosedLoop

    sc = _load("field_well_b.yaml", "sensors.measured=surface_downhole", "plant.side_friction.mu=0.0",
               "controllers=[{kind: pi_speed}]")
    problem = sc.to_problem()
    assert problem.sensors.measured[-1] == "tob"
    loop = ClosedLoop(problem)
    obs = loop.reset()
    y0 = obs.y[-1]
    for _ in range(150):
        obs = loop.advance(8000.0)                                 # [N m] at the top
    od, i_d, G, length = 0.247280, 0.123391, 67.0e9, 38.88          # BHA 4 of field_well_b.yaml
    J = math.pi * (od ** 4 - i_d ** 4) / 32.0
    dx = length / problem.truth.string.string.cells_per_section()[-1]
    n = problem.truth.string.string.n_nodes
    theta = loop._x[:n]                                            # the simulated string's node angles
    by_hand = G * J / dx * (theta[-2] - theta[-1])
    assert abs(by_hand) > 10.0                                     # the bit is being driven by now
    assert obs.y[-1] - y0 == pytest.approx(by_hand, rel=1e-9)


# ---- what it lets the estimator see ---------------------------------------------------------------
def test_a_mode_the_middle_body_misses_is_seen_by_the_bits_torque():
    # the symmetric 3-body chain measured at its middle body: the antisymmetric mode (1, 0, −1) does not
    # move it (PBH fails); the bit's joint twists by 1 in that mode, so adding tob makes the pair observable
    p = _chain()
    labels = state_labels(3)
    A, _, _ = p.matrices((2,))
    mid = Sensors(measured=("phi1", "dphi1"))
    both = Sensors(measured=("phi1", "dphi1", "tob"))
    assert unobservable_states(A, mid.output_matrix(3), labels)
    assert unobservable_states(A, both.output_matrix(3, p), labels) == []
    assert largest_seen(p, (2,), mid.measured, mid.output_matrix(3)) is None
    assert largest_seen(p, (2,), both.measured, both.output_matrix(3, p)) == 2


def _estimate_errors(measured, K=1000):
    """|x̂_k − x_k| on a noise-free run of the damped symmetric chain (ZOH at 10 ms) from a wrong prior,
    random inputs u and f known to the filter; and |x_0|."""
    p = _chain(c=0.3)
    A, B, D = p.matrices((2,))
    disc = discretise(A, B, D, 0.01)
    sensors = Sensors(measured=measured, models={s: SensorModel(variance=1e-6) for s in measured})
    C = sensors.output_matrix(3, p)
    out = Outputs(C=C, names=sensors.measured, noise_cov=sensors.noise_cov(p), process_cov=sensors.process_cov(D),
                  prior=np.zeros(7))
    est = StateEstimator(Design(disc, np.eye(7), 1.0, 1.0, plant=p, outputs=out))
    rng = np.random.default_rng(36)
    x = rng.normal(0.0, 1.0, 7)
    x0, errs = np.linalg.norm(x), []
    for _ in range(K):
        u, f = rng.normal(0.0, 0.5), rng.normal(0.0, 0.5, 1)
        errs.append(np.linalg.norm(est.update(C @ x, f) - x))
        est.applied(u)
        x = disc.A_d @ x + disc.B_d[:, 0] * u + disc.D_d @ f
    return np.array(errs), x0


def test_the_estimator_from_the_middle_body_converges_only_with_the_bits_torque():
    # with tob the error forgets the prior geometrically (measured: 7e-4 after 4 s, 2e-9 after 10 s);
    # without, the antisymmetric mode is left to its own damping (measured: 0.63 after 10 s, from 3.0)
    errs, x0 = _estimate_errors(("phi1", "dphi1", "tob"))
    assert errs[-1] < 1e-6 * x0
    errs, x0 = _estimate_errors(("phi1", "dphi1"))
    assert errs[-1] > 0.05 * x0


def test_on_the_field_string_tob_makes_the_whole_design_model_observable_from_the_surface():
    # the top drive alone cannot see the 11-body design model (its higher modes barely move a 2900 kg m^2
    # top drive: refused, the largest truncation it sees keeps 2 modes); with the bit's torque every mode
    # passes the PBH test, and the truncation that auto picks keeps 4
    sc = _load("field_surface.yaml", "sensors.design_model=auto")
    plant, bodies = sc.to_problem().plant, sc.to_problem().friction_bodies
    n = plant.n_bodies
    surface = Sensors(measured=("phi0", "dphi0", "current"))
    with_tob = Sensors(measured=("phi0", "dphi0", "current", "tob"))
    assert "cannot be seen" in observability_problem(surface, plant, bodies)
    assert observability_problem(with_tob, plant, bodies) == ""
    assert largest_seen(plant, bodies, surface.measured, surface.output_matrix(n)) == 2
    assert largest_seen(plant, bodies, with_tob.measured, with_tob.output_matrix(n, plant)) == 4


# ---- telemetry and bad input ------------------------------------------------------------------------
def test_the_mud_pulse_scenario_sends_the_bits_torque_up_the_mud():
    from drillctl.scenario.sensing import LINKS

    sensors = _load("field_mud_pulse.yaml").to_problem().sensors
    link, tob = LINKS["mud_pulse"], sensors.model("tob")
    assert sensors.measured[-2:] == ("current", "tob")
    assert (tob.every, tob.delay) == (round(link.period / 0.01), round(link.latency / 0.01))
    assert tob.resolution == pytest.approx(2.0 * 20000.0 / 2 ** link.bits)      # +-20 kN m in 12 bits


@pytest.mark.parametrize("sets, match", [
    (["sensors.measured=[tob]"], "no modal truncation"),                  # a torque never sees the rotation
    (["sensors.measured=[phi0, tob, tob]"], "listed twice"),
    (["sensors.measured=[phi0, dphi0, current, tobb]"], "did you mean 'tob'"),
    (["sensors.measured=surface_downhole", "sensors.models.tob.period=0.001"], "shorter than the sample"),
    (["sensors.measured=surface_downhole", "sensors.models.tob.latency=40.0"], "not shorter than the run"),
])
def test_bad_torque_readings_are_refused_before_any_work(sets, match):
    with pytest.raises(ScenarioError, match=match):
        _load("field_surface.yaml", *sets)


def test_a_whole_model_the_filter_cannot_solve_for_is_refused_with_the_largest_it_can():
    # perfect sensors (field_well_b's): the 11-body model passes PBH from the surface and tob, but the
    # Riccati equation with their variance floor is too ill-conditioned to solve (found by running it);
    # with field_surface's noisy sensors the same model is solved and accepted
    with pytest.raises(ScenarioError, match="cannot be computed.*at most 4 flexible modes"):
        _load("field_well_b.yaml", "sensors.measured=[phi0, dphi0, current, tob]", "sensors.design_model=full")
    _load("field_surface.yaml", "sensors.measured=[phi0, dphi0, current, tob]", "sensors.design_model=full")


def test_the_torque_comes_after_the_states_and_its_row_needs_the_chain():
    with pytest.raises(ValueError, match="state signals come first"):
        Sensors(measured=("tob", "phi0"))
    with pytest.raises(ValueError, match="needs the design chain"):
        Sensors(measured=("phi0", "tob")).output_matrix(3)
    assert not Sensors(measured=(*state_labels(3)[:-1], "current", "tob")).full_state(3)


@pytest.mark.slow
def test_on_the_field_string_the_bits_torque_speeds_up_the_estimate_of_the_bits_speed():
    # the noise-free field run of tests/sensing/test_rig_sensing.py (constant bit torque, no side friction, the LQR
    # on the estimate): the largest bit-speed error in each 5 s window from the surface alone (measured
    # 0.39, 0.16, 0.077, 0.038, 0.020 rad/s over 5-10 ... 25-30 s) and with tob read every sample as well
    # (0.33, 0.072, 0.025, 0.0057, 0.0013 rad/s: the truncation keeps 4 modes, not 2); with tob each window
    # from 10 s on is below half of the surface's, and the last below 0.005 rad/s
    from drillctl.sim.simulate import simulate

    peaks = {}
    for measured in ("surface", "[phi0, dphi0, current, tob]"):
        sc = _load("field_well_b.yaml", f"sensors.measured={measured}", "friction.0.stages.0.T_B=3000.0",
                   "plant.side_friction.mu=0.0", "controllers=[{kind: lqr}]")
        problem = sc.to_problem()
        trace = simulate(problem, sc.build_controllers()[0])
        assert trace.status == "ok"
        n = problem.plant.n_bodies
        err = np.abs(trace.x_hat[:, 2 * n - 1] - trace.x[:, 2 * n - 1])
        peaks[measured] = np.array([err[(trace.t >= t0) & (trace.t < t0 + 5.0)].max() for t0 in (10.0, 15.0, 20.0,
                                                                                                    25.0)])
    surface, tob = peaks["surface"], peaks["[phi0, dphi0, current, tob]"]
    assert np.all(tob < 0.5 * surface), peaks
    assert tob[-1] < 0.005, peaks
