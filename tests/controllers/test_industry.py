"""The industry baselines (drillctl.controllers.industry) against independent results: the PI's
closed loop on the linear plant against its transfer function, the torque filter against its
first-order frequency responses, the tuning rules against closed forms."""
from __future__ import annotations

import math

import numpy as np
import pytest
from scipy import signal

from drillctl.controllers import PISpeed, TorqueFeedback
from drillctl.controllers.industry import (
    AARSNES_SHOR_BANDWIDTH,
    AARSNES_SHOR_KI_OVER_KP,
    impedance,
    pi_gains,
    stick_slip_frequency,
)
from drillctl.plant.chain import Plant
from drillctl.plant.friction import FrictionLaw, FrictionSchedule
from drillctl.sim.simulate import Problem, design_for, simulate

F_T = 0.5                        # viscous friction only: T_F(ω) = f_T ω, a linear plant [N m s/rad]


def _linear_problem(plant: Plant, duration: float = 3.0) -> Problem:
    law = FrictionLaw(T_C=0.0, T_B=0.0, c_v=0.05, f_T=F_T, phi_c=1e-4)   # T_C = T_B = 0: f_T ω in and out of the band
    return Problem(plant=plant, frictions=(FrictionSchedule.constant(3, law),), omega_d=10.0, Ts=0.005,
                   duration=duration, Q=np.diag([1.0] * 8 + [0.0]), R=1e-4)


@pytest.mark.parametrize("Kp, Ki", [(5.0, 40.0), (None, None), (0.0, 100.0)])
def test_pi_closed_loop_on_the_linear_plant_matches_its_transfer_function(Kp, Ki):
    """Y(z) = Z{ω_0(t_k)} of the simulated run equals T(z) z/(z − 1), the closed loop's transfer
    function times the z-transform of the step: T = P (C ω_d + u_d)/(1 + P C), with P(z) = c (zI − Φ)⁻¹ Γ
    of the ZOH plant (viscous friction folded into A) and C(z) = (R_DC/K_e)(Kp + Ki Ts z/(z − 1));
    the sum converges on |z| = 1.05 (600 samples: ρ^-600 ≈ 2e-13)."""
    plant = Plant(u_max=1e6)                                   # no saturation: the loop is linear
    prob = _linear_problem(plant)
    ctrl = PISpeed("pi", Kp=Kp, Ki=Ki)
    tr = simulate(prob, ctrl)
    kp, ki = ctrl.Kp, ctrl.Ki
    n, Ts = plant.n_bodies, prob.Ts
    A, B, D = plant.matrices((3,))
    Ac = A + F_T * D @ np.eye(1, 2 * n + 1, n + 3)            # friction −f_T φ̇_3 through D = −e/I_3
    c = np.eye(1, 2 * n + 1, n)
    Phi, Gam, *_ = signal.cont2discrete((Ac, B, c, np.zeros((1, 1))), Ts, method="zoh")
    g = plant.R_DC / plant.K_e
    u_d = prob.stages().at(0.0).ref.u_d
    y = tr.x[:, n]
    k = np.arange(y.size)
    for theta in np.linspace(0.1, 3.0, 7):
        z = 1.05 * np.exp(1j * theta)
        P = (c @ np.linalg.solve(z * np.eye(2 * n + 1) - Phi, Gam))[0, 0]
        C = g * (kp + ki * Ts * z / (z - 1))
        expected = P * (C * prob.omega_d + u_d) / (1 + P * C) * z / (z - 1)
        got = np.sum(y * z ** (-k))
        assert abs(got - expected) <= 1e-9 * abs(expected), (theta, got, expected)


def test_anti_windup_holds_the_integral_while_saturated():
    """Kp = 0: u = u_d + (R/K_e) Ki I. A long positive error saturates u; when the error turns
    negative the voltage falls at once by (R/K_e) Ki Ts |e| (the integral was held); without the
    hold I would be 1000 Ts · 10 = 50 rad and u would stay at u_max for seconds."""
    prob = _linear_problem(Plant())
    design = design_for(prob)
    ctrl = PISpeed("pi", Kp=0.0, Ki=100.0)
    ctrl.reset(design)
    n = prob.plant.n_bodies
    eps = np.zeros(2 * n + 1)
    eps[n] = -10.0                                              # e = −ε̇_0 = +10 rad/s
    us = [ctrl.step(eps, np.zeros(1), 0.0) for _ in range(1000)]
    g = prob.plant.R_DC / prob.plant.K_e
    one_step = g * 100.0 * design.Ts * 10.0                     # what one more step would add [V]
    assert design.u_max - one_step <= us[-1] <= design.u_max    # held within one step of the limit
    assert ctrl.I <= design.u_max / (g * 100.0)
    eps[n] = 1.0                                                # e = −1 rad/s
    assert ctrl.step(eps, np.zeros(1), 0.0) == pytest.approx(us[-1] - g * 100.0 * design.Ts, rel=1e-12)


def test_tuning_rules_from_the_plant_data():
    """ζ = √(k_1 I_1); ω_s of a 2-body chain with body 0 clamped is √(k/I_1); the PI gains are
    Aarsnes & Shor's bandwidth and ratio (38 kN m s/rad / 2900 kg m², 100/38 1/s) times I_0."""
    p = Plant()
    assert impedance(p) == pytest.approx(math.sqrt(200.0 * 0.1), rel=1e-15)
    two = Plant(inertias=(0.05, 0.7), stiffness=(150.0,), damping=(1.0,))
    assert stick_slip_frequency(two) == pytest.approx(math.sqrt(150.0 / 0.7), rel=1e-12)
    kp, ki = pi_gains(p)
    assert kp == pytest.approx(38e3 / 2900 * 5.56e-2, rel=1e-12)
    assert ki == pytest.approx(100e3 / 38e3 * kp, rel=1e-12)
    assert AARSNES_SHOR_BANDWIDTH * 2900 == pytest.approx(38e3) and AARSNES_SHOR_KI_OVER_KP == pytest.approx(100 / 38)


def _drive(ctrl: TorqueFeedback, design, tau: np.ndarray) -> np.ndarray:
    """Feed a top-segment torque deviation τ̃_k (through ε_φ0 = τ̃/k_1) and record Δω_ref."""
    n = design.plant.n_bodies
    ctrl.reset(design)
    out = []
    for t in tau:
        eps = np.zeros(2 * n + 1)
        eps[0] = t / design.plant.stiffness[0]
        ctrl.step(eps, np.zeros(1), 0.0)
        out.append(float(ctrl.info()["omega_ref"]))
    return np.array(out)


def test_torque_feedback_filters_match_their_frequency_responses():
    """Δω_ref = −α H_lp(z) H_hp(z) τ̃/ζ with H_hp = a(1 − z⁻¹)/(1 − a z⁻¹), H_lp = (1 − b)/(1 − b z⁻¹):
    a sinusoid's steady-state amplitude, and zero for a constant torque (the high-pass blocks DC)."""
    prob = _linear_problem(Plant())
    design = design_for(prob)
    ctrl = TorqueFeedback("tf", alpha=0.5)
    Ts = design.Ts
    assert not np.any(_drive(ctrl, design, np.full(400, 37.0)))
    w = 2 * math.pi * 3.0                                       # 3 Hz [rad/s]
    k = np.arange(4000)
    got = _drive(ctrl, design, 10.0 * np.sin(w * Ts * k))
    a = math.exp(-2 * math.pi * Ts * 0.25 * stick_slip_frequency(design.plant) / (2 * math.pi))
    b = math.exp(-2 * math.pi * Ts * 200.0)
    zi = np.exp(-1j * w * Ts)
    H = a * (1 - zi) / (1 - a * zi) * (1 - b) / (1 - b * zi)
    amp = np.max(np.abs(got[-400:]))                            # last 2 s: six periods
    assert amp == pytest.approx(0.5 * 10.0 * abs(H) / impedance(design.plant), rel=2e-3)


def test_torque_feedback_with_alpha_zero_is_the_pi():
    """α = 0 removes the set-point correction: the same voltages as PISpeed, sample for sample."""
    prob = _linear_problem(Plant(), duration=1.0)
    a = simulate(prob, TorqueFeedback("tf", alpha=0.0))
    b = simulate(prob, PISpeed("pi"))
    np.testing.assert_array_equal(a.u, b.u)
