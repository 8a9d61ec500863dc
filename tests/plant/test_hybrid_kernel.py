"""The compiled interval of drillctl.plant.hybrid_kernel (friction events and stage starts inside
the kernel, issue #38) against the Python reference path of HybridIntegrator (fast=False: numpy
sub-steps, scipy's expm, regula falsi in Python), on generated stick-slip inputs with many mode
changes per run; and the compiled loop, which integrates with it, never handing a stick-slip
run back to Python."""
from __future__ import annotations

import numpy as np
import pytest
from conftest import Q_DEFAULT, TS, rel_err
from generators import assert_same_run, integrate, jitter_case
from scipy.linalg import expm as scipy_expm

from drillctl.controllers import AdaptiveLQR, FiniteHorizonLQR, OpenLoop
from drillctl.controllers.industry import PISpeed, TorqueFeedback
from drillctl.plant.chain import Plant
from drillctl.plant.friction import FrictionLaw, FrictionSchedule, Sinusoid
from drillctl.plant.hybrid_kernel import expm
from drillctl.plant.integrator import HybridIntegrator
from drillctl.sim.simulate import NoiseSpec, Problem, simulate


@pytest.mark.parametrize("seed", [2])
def test_many_events_in_the_kernel_equal_the_python_path(seed):
    frictions, u_seq, noise = jitter_case(seed, 100)
    assert_same_run(integrate(frictions, u_seq, noise, True), integrate(frictions, u_seq, noise, False), 40)


def test_two_frictions_and_stage_starts_inside_samples_equal_the_python_path():
    frictions, u_seq, noise = jitter_case(3, 60, bodies=(3, 2), stages=3)
    starts = [t for fr in frictions for t in fr.t_starts[1:]]
    assert all(abs(t / TS - round(t / TS)) > 1e-3 for t in starts)  # every stage starts inside a sample
    assert_same_run(integrate(frictions, u_seq, noise, True), integrate(frictions, u_seq, noise, False), 20)


@pytest.mark.slow
@pytest.mark.parametrize("seed", range(10))
def test_many_generated_stick_slip_runs_equal_the_python_path(seed):
    frictions, u_seq, noise = jitter_case(100 + seed, 200, bodies=((3,), (3, 2))[seed % 2], stages=1 + seed % 3)
    assert_same_run(integrate(frictions, u_seq, noise, True), integrate(frictions, u_seq, noise, False), 1)


def test_the_compiled_expm_is_scipys_to_rounding():
    """The exponentials the kernel takes on the way (τ of a crossing, a short sub-step) against
    scipy.linalg.expm, in every mode of the Table 1 chain, for τ from 0 to 2 h."""
    law = FrictionLaw(60.0, 190.0, 0.05, 0.001, 1e-4)
    integ = HybridIntegrator(Plant(), (3,), TS, 5, Q_DEFAULT)
    for modes in [(0,), (1,), (-1,)]:
        Mz = integ._aug_matrix(modes, (law,))
        assert np.array_equal(expm(Mz * 0.0), np.eye(len(Mz)))
        for tau in np.geomspace(1e-9, 2 * integ.h, 12):
            ref = scipy_expm(Mz * tau)
            assert np.abs(expm(Mz * tau) - ref).max() <= 1e-13 * np.abs(ref).max()



def _pade_by_expressions():
    """The kernel's Padé exponential written with numpy's array expressions (every power, sum and
    product a new array), compiled the same way: the form :func:`expm_into` spells out on its
    workspace, to hold it to the bit."""
    from numba import njit

    from drillctl.plant.hybrid_kernel import _B3, _B5, _B7, _B9, _B13, _THETA, _norm1

    @njit
    def pade(A):
        eye = np.eye(A.shape[0])
        A2 = A @ A
        A4 = A2 @ A2
        A6 = A4 @ A2
        eta1 = max(_norm1(A4) ** 0.25, _norm1(A6) ** (1.0 / 6.0))
        if eta1 <= _THETA[0]:
            U, V = A @ (_B3[3] * A2 + _B3[1] * eye), _B3[2] * A2 + _B3[0] * eye
            return np.linalg.solve(V - U, V + U)
        if eta1 <= _THETA[1]:
            U, V = A @ (_B5[5] * A4 + _B5[3] * A2 + _B5[1] * eye), _B5[4] * A4 + _B5[2] * A2 + _B5[0] * eye
            return np.linalg.solve(V - U, V + U)
        A8 = A4 @ A4
        d6, d8 = _norm1(A6) ** (1.0 / 6.0), _norm1(A8) ** 0.125
        eta3 = max(d6, d8)
        if eta3 <= _THETA[2]:
            U = A @ (_B7[7] * A6 + _B7[5] * A4 + _B7[3] * A2 + _B7[1] * eye)
            V = _B7[6] * A6 + _B7[4] * A4 + _B7[2] * A2 + _B7[0] * eye
            return np.linalg.solve(V - U, V + U)
        if eta3 <= _THETA[3]:
            U = A @ (_B9[9] * A8 + _B9[7] * A6 + _B9[5] * A4 + _B9[3] * A2 + _B9[1] * eye)
            V = _B9[8] * A8 + _B9[6] * A6 + _B9[4] * A4 + _B9[2] * A2 + _B9[0] * eye
            return np.linalg.solve(V - U, V + U)
        eta5 = min(eta3, max(d8, _norm1(A4 @ A6) ** 0.1))
        s = max(0, int(np.ceil(np.log2(eta5 / _THETA[4])))) if eta5 > _THETA[4] else 0
        A, A2, A4, A6 = A * 2.0 ** -s, A2 * 2.0 ** (-2 * s), A4 * 2.0 ** (-4 * s), A6 * 2.0 ** (-6 * s)
        U = A @ (A6 @ (_B13[13] * A6 + _B13[11] * A4 + _B13[9] * A2) + _B13[7] * A6 + _B13[5] * A4
                 + _B13[3] * A2 + _B13[1] * eye)
        V = A6 @ (_B13[12] * A6 + _B13[10] * A4 + _B13[8] * A2) + _B13[6] * A6 + _B13[4] * A4 + _B13[2] * A2 \
            + _B13[0] * eye
        R = np.ascontiguousarray(np.linalg.solve(V - U, V + U))
        for _ in range(s):
            R = R @ R
        return R

    return pade


@pytest.mark.slow
def test_the_exponential_on_its_workspace_is_the_expressions_to_the_bit():
    """expm_into (no array allocated but the solve's) against the same Padé written as numpy
    expressions: equal to the bit in every degree and with squaring (issue #38: the workspace
    must not change a number), on the chain's mode matrices and on random matrices."""
    pade = _pade_by_expressions()
    law = FrictionLaw(60.0, 190.0, 0.05, 0.001, 1e-4)
    integ = HybridIntegrator(Plant(), (2, 3), TS, 5, Q_DEFAULT)
    rng = np.random.default_rng(38)
    cases = [integ._aug_matrix(modes, (law, law)) * tau for modes in [(0, 0), (1, 0), (-1, 1)]
             for tau in np.geomspace(1e-8, 0.05, 25)]
    cases += [rng.normal(size=(7, 7)) * scale for scale in np.geomspace(1e-3, 30.0, 40)]
    taken = {_degree(A) for A in cases}
    for A in cases:
        assert np.array_equal(expm(A), pade(A))
    assert {d for d, _ in taken} == {3, 5, 7, 9, 13} and max(s for _, s in taken) >= 3


def _degree(A):
    """(Padé degree, squarings) that Al-Mohy & Higham's selection takes for A."""
    from drillctl.plant.hybrid_kernel import _THETA

    d = {k: np.abs(np.linalg.matrix_power(A, k)).sum(0).max() ** (1 / k) for k in (4, 6, 8, 10)}
    eta1, eta3 = max(d[4], d[6]), max(d[6], d[8])
    for degree, eta, theta in ((3, eta1, _THETA[0]), (5, eta1, _THETA[1]), (7, eta3, _THETA[2]), (9, eta3, _THETA[3])):
        if eta <= theta:
            return degree, 0
    eta5 = min(eta3, max(d[8], d[10]))
    return 13, max(0, int(np.ceil(np.log2(eta5 / _THETA[4])))) if eta5 > _THETA[4] else 0


def test_the_kernels_eps_q_is_the_full_double_sum_to_the_bit():
    """εᵀQε of the kernel, which skips Q's zero entries while ε is finite, against the whole
    double sum Σ_i ε_i Σ_j Q_ij ε_j in Python floats; a non-finite ε gives the whole sum's NaN."""
    from drillctl.plant.kernels import _eps_q

    rng = np.random.default_rng(7)
    nx = 9
    for trial in range(40):
        Q = np.diag(rng.uniform(0.0, 2.0, nx)) * (rng.uniform(size=nx) < 0.7)
        Q[0, 3] = Q[3, 0] = rng.normal() if trial % 2 else 0.0
        x, xd0, vd = rng.normal(size=nx) * 10.0 ** rng.uniform(-6, 3), rng.normal(size=nx), rng.normal(size=nx)
        e = x - (xd0 + vd * 0.37)
        full = 0.0
        for i in range(nx):
            row = 0.0
            for j in range(nx):
                row += float(Q[i, j]) * float(e[j])
            full += float(e[i]) * row
        assert _eps_q(x, xd0, vd, 0.37, Q, np.empty(nx)) == full
    x[8], Q = np.inf, np.diag([1.0] * 8 + [0.0])
    assert np.isnan(_eps_q(x, xd0, vd, 0.37, Q, np.empty(nx)))           # 0·∞ in the whole sum

def _stick_slip_problem(duration: float, u_max: float = 200.0) -> Problem:
    """Stick-slip from rest under two frictions whose laws switch inside samples; a driven torque
    on body 1."""
    law1, law2 = FrictionLaw(60.0, 190.0, 0.05, 0.001, 1e-4), FrictionLaw(100.0, 320.0, 0.08, 0.002, 1e-3)
    frictions = (FrictionSchedule(3, (0.0, 0.3123), (law1, law2)),
                 FrictionSchedule(2, (0.0, 0.2071), (FrictionLaw(100.0, 160.0, 0.05, 0.001, 1e-4), law1)),
                 FrictionSchedule.constant(1, Sinusoid(30.0, 7.0)))
    return Problem(Plant(u_max=u_max), frictions, omega_d=10.0, Ts=TS, duration=duration, Q=np.diag([1.0] * 8 + [0.0]),
                   R=1e-4, noise=NoiseSpec(variance=50.0, seed=7))


@pytest.mark.parametrize("make", [lambda: OpenLoop("ol"), lambda: FiniteHorizonLQR("lqr"),
                                  lambda: AdaptiveLQR("a")])
def test_a_stick_slip_run_never_leaves_the_compiled_loop(spy, make):
    problem = _stick_slip_problem(0.6)
    fast = simulate(problem, make())
    assert spy and spy[0].handed_back == 0 and spy[0].calls == 1
    assert fast.events >= 10
    ref = simulate(problem, make(), compiled=False)              # the Python loop: the same numbers
    assert ref.events == fast.events
    for key in ("x", "eps", "u", "f", "Jx", "Eu", "modes"):
        np.testing.assert_array_equal(getattr(fast, key), getattr(ref, key), err_msg=key)


def test_the_compiled_loop_equals_the_python_reference_integrator(spy):
    """Open loop (no feedback to amplify rounding) on the compiled path against the Python loop
    with the Python integrator (fast_integrator=False), through a stage start and the first
    events. Not longer: an exponential of a sticking mode is good to ~5e-14 of its norm, in
    scipy's Padé as in the kernel's, each off in its own way, and stick-slip grows that by a
    factor ~10 an event (0.4 s: 1.3e-12)."""
    problem = _stick_slip_problem(0.22)
    fast = simulate(problem, OpenLoop("ol"))
    ref = simulate(problem, OpenLoop("ol"), fast_integrator=False)
    assert len(spy) == 1 and fast.events == ref.events >= 2
    np.testing.assert_array_equal(fast.modes, ref.modes)
    assert rel_err(fast.x, ref.x) < 1e-12
    np.testing.assert_allclose(fast.Jx, ref.Jx, rtol=1e-12, atol=1e-12 * ref.Jx[-1])


@pytest.mark.parametrize("make", [lambda: PISpeed("pi"), lambda: TorqueFeedback("tf")])
def test_the_baselines_take_the_compiled_loop_with_the_python_numbers(spy, make):
    """The PI speed loop and torque feedback compiled (issue #38): the same trace, info and end
    state as their Python step, on a stick-slip run whose voltage saturates (conditional
    integration holds the integrator there)."""
    problem = _stick_slip_problem(0.6, u_max=75.0)
    ref_ctrl, fast_ctrl = make(), make()
    ref = simulate(problem, ref_ctrl, compiled=False)
    fast = simulate(problem, fast_ctrl)
    assert spy and spy[0].handed_back == 0 and fast.events >= 5
    for key in ("x", "eps", "u", "f", "Jx", "Eu", "modes"):
        np.testing.assert_array_equal(getattr(fast, key), getattr(ref, key), err_msg=key)
    assert ref.info.keys() == fast.info.keys() and ref.info
    for key in ref.info:
        np.testing.assert_array_equal(fast.info[key], ref.info[key], err_msg=key)
    assert np.any(np.abs(ref.u) == problem.plant.u_max)        # saturated: the anti-windup acts
    np.testing.assert_array_equal(fast_ctrl._pi, ref_ctrl._pi)   # the state record: I, filters, τ_prev
    assert fast_ctrl.I == ref_ctrl.I
    for key, val in ref_ctrl.info().items():
        np.testing.assert_array_equal(fast_ctrl.info()[key], val)
