"""The compiled path of the closed loop (drillctl.sim.fastloop) against the Python loop, the
reference: every shipped scenario it applies to, every built-in controller, to 1e-12 in every
trace array, the status, the message and the events; it is taken where it applies and not
where it does not (user controllers, sensors, subclasses)."""
from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from drillctl.controllers import LQG, AdaptiveLQR, FiniteHorizonLQR, OpenLoop
from drillctl.plant.chain import Plant
from drillctl.plant.friction import FrictionLaw, FrictionSchedule
from drillctl.scenario import load_scenario
from drillctl.sim import fastloop
from drillctl.sim.simulate import ClosedLoop, NoiseSpec, Problem, simulate

SCENARIOS = Path(__file__).resolve().parents[2] / "scenarios"
#: the shipped scenarios of a lumped chain without sensors; 3 s covers their stage starts (1 s, 2 s)
COMPILED = ("single_friction", "friction_noise_g1", "friction_noise_g200", "step_friction", "two_frictions",
            "sinusoid", "guard_cond", "guard_rho")
DURATION = 3.0
TRACE_ARRAYS = ("t", "x", "eps", "u", "f", "Jx", "Eu", "modes")


def controllers() -> list:
    return [AdaptiveLQR("adaptive"), AdaptiveLQR("adaptive_ol", warmup="open_loop"),
            AdaptiveLQR("adaptive_hold", warmup="hold"), LQG("lqg"), FiniteHorizonLQR("lqr"), OpenLoop("ol")]


def problem_of(name: str, *extra: str):
    return load_scenario(SCENARIOS / f"{name}.yaml", [f"duration={DURATION}", *extra]).to_problem()


def close(a: np.ndarray, b: np.ndarray, rtol: float = 1e-12) -> bool:
    """|a − b| ≤ rtol (|b| + max |b|) elementwise; equal values (inf, NaN in the same places) agree."""
    a, b = np.asarray(a, dtype=float), np.asarray(b, dtype=float)
    if a.shape != b.shape:
        return False
    finite = np.isfinite(b)
    if not np.array_equal(a[~finite], b[~finite], equal_nan=True):
        return False
    a, b = a[finite], b[finite]
    scale = np.abs(b).max() if b.size else 0.0
    return bool(np.all(np.abs(a - b) <= rtol * (np.abs(b) + scale)))


def assert_same(ref, fast) -> None:
    assert (fast.status, fast.message, fast.events) == (ref.status, ref.message, ref.events)
    for key in TRACE_ARRAYS:
        assert close(getattr(fast, key), getattr(ref, key)), key
    assert ref.info.keys() == fast.info.keys()
    for key in ref.info:
        assert close(fast.info[key], ref.info[key]), key


@pytest.mark.parametrize("name", COMPILED)
def test_the_compiled_path_is_the_python_loop(name, spy):
    problem = problem_of(name)
    for ctrl in controllers():
        ref = simulate(problem, ctrl, compiled=False)
        assert not spy
        fast = simulate(problem, ctrl)
        assert len(spy) == 1, ctrl.name
        assert_same(ref, fast)
        assert np.all(fast.ctrl_ns == fastloop.NOT_TIMED) and np.all(ref.ctrl_ns >= 0)
        # most samples stay in the kernel: only event samples and stage starts are handed back
        assert spy[0].handed_back <= fast.events + 2 * len(problem.stages().breaks) + 1
        spy.clear()


def test_a_refined_string_and_a_torque_drive_take_the_compiled_path(spy):
    refined = problem_of("single_friction", "plant.kind=refined_chain", "plant.elements=3")
    torque = _tiny_problem(2.0, plant=Plant(drive_lag=0.02, u_max=2000.0))
    for problem in (refined, torque):
        for ctrl in (AdaptiveLQR("adaptive"), LQG("lqg")):
            assert_same(simulate(problem, ctrl, compiled=False), simulate(problem, ctrl))
    assert len(spy) == 4


def test_the_controller_ends_in_the_same_state(spy):
    problem = problem_of("friction_noise_g1")
    for make in (lambda: AdaptiveLQR("a"), lambda: LQG("l")):
        ref, fast = make(), make()
        simulate(problem, ref, compiled=False)
        simulate(problem, fast)
        for key, val in vars(ref._law).items():            # the law's record: window, count, x̂, u_prev
            np.testing.assert_array_equal(getattr(fast._law, key), val, err_msg=key)
        if isinstance(ref, AdaptiveLQR):
            for key, val in ref.info().items():
                np.testing.assert_array_equal(fast.info()[key], val)


def _tiny_problem(duration: float, u_max: float = 200.0, plant: Plant | None = None) -> Problem:
    law = FrictionLaw(T_C=60.0, T_B=190.0, c_v=0.05, f_T=0.001, phi_c=1e-4)     # Table 2
    return Problem(plant or Plant(u_max=u_max), (FrictionSchedule.constant(3, law),), omega_d=10.0, Ts=0.005,
                   duration=duration, Q=np.diag([1.0] * 8 + [0.0]), R=1e-4,
                   noise=NoiseSpec(variance=1.0, seed=4))


class _Unstable(FiniteHorizonLQR):
    """A gain of the wrong sign: the run must diverge (a subclass, so its step is the LQR's)."""

    def _reset_impl(self, design):
        super()._reset_impl(design)
        self._law.k_x[:] = -50.0 * self._law.k_x

    _compiled_law = FiniteHorizonLQR._compiled_law


class _Runaway(FiniteHorizonLQR):
    """Positive feedback on the motor speed alone: the chain runs away in one direction, no
    friction mode changes on the way, so the kernel itself must see the divergence."""

    def _reset_impl(self, design):
        super()._reset_impl(design)
        self._law.k_x[:] = 0.0
        self._law.k_x[4] = -6.0                  # [V per rad/s] of the motor speed error: beats the back-emf 4.9

    _compiled_law = FiniteHorizonLQR._compiled_law


@pytest.mark.parametrize("make", [_Unstable, _Runaway])
def test_a_diverging_run_stops_at_the_same_sample_with_the_same_message(spy, make):
    problem = _tiny_problem(20.0, u_max=1e12)
    ref = simulate(problem, make("bad"), compiled=False)
    fast = simulate(problem, make("bad"))
    assert ref.status == "diverged" and len(ref.t) < problem.n_samples
    assert spy and spy[0].handed_back >= 1
    assert_same(ref, fast)
    if make is _Runaway:                                        # the kernel saw it, not an event
        assert spy[0].handed_back <= fast.events + 1 and len(fast.t) > 50


def test_user_controllers_sensors_and_subclasses_take_the_python_loop(spy):
    class Mine(FiniteHorizonLQR):
        """A subclass: it may change the law, so it never takes the compiled path."""

    problem = _tiny_problem(0.2)
    simulate(problem, Mine("mine"))
    simulate(problem, AdaptiveLQR("structured", path="structured"))
    simulate(load_scenario(SCENARIOS / "surface_only.yaml", ["duration=0.2"]).to_problem(), LQG("lqg"))
    assert not spy
    simulate(problem, FiniteHorizonLQR("lqr"))
    assert len(spy) == 1


def test_a_user_class_takes_the_python_loop_even_when_it_is_a_built_in(spy):
    from drillctl.controllers.user import UserController

    problem = _tiny_problem(0.3)
    ref = simulate(problem, FiniteHorizonLQR("lqr"), compiled=False)
    user = simulate(problem, UserController("lqr", FiniteHorizonLQR))
    assert not spy and np.all(user.ctrl_ns >= 0)
    assert_same(ref, user)
    assert fastloop.compiled_law_of(problem, OpenLoop("x")) is None          # not designed yet


def test_progress_is_reported_on_the_compiled_path(spy):
    problem = _tiny_problem(3.0)
    seen = []
    trace = simulate(problem, AdaptiveLQR("a"), progress=seen.append)
    assert spy and seen[-1] == problem.n_samples == len(trace.t) - 1
    assert seen == sorted(seen) and len(seen) >= problem.n_samples // fastloop.PROGRESS_EVERY
    assert_same(simulate(problem, AdaptiveLQR("a"), compiled=False), trace)


@pytest.mark.parametrize("distribution", ["uniform", "gaussian"])
def test_the_noise_drawn_at_once_is_the_noise_drawn_per_sample(distribution):
    spec = NoiseSpec(variance=7.0, distribution=distribution, seed=11)
    per_sample = np.array([spec.draw(rng, 3) for rng in [np.random.default_rng(11)] for _ in range(500)])
    rng = np.random.default_rng(11)
    at_once = spec.draw(rng, 3, 500)
    assert at_once.tobytes() == per_sample.tobytes()
    problem = _tiny_problem(0.5)
    a, b = ClosedLoop(problem), ClosedLoop(problem)
    a.reset(), b.reset()
    block = b.predraw_noise()
    for k in range(problem.n_samples + 1):
        if k:
            a.k = b.k = k
            a._observe(), b._observe()
        assert a._noise.tobytes() == b._noise.tobytes() == block[k].tobytes()
    assert not block[-1].any()


@pytest.mark.parametrize("name", ["single_friction", "two_frictions"])
def test_the_design_recursions_are_their_textbook_loops(name):
    """finite_horizon_lqr (Aᵀ P once, the reciprocal for one input) and the β of
    StructuredGain.design (the products stacked) against the plain per-step loops, to 1e-12."""
    from drillctl.control.lqr import StructuredGain, finite_horizon_lqr
    from drillctl.sim.simulate import design_for

    d = design_for(problem_of(name))
    A, B, D, Q, R, S = d.disc.A_d, d.disc.B_d, d.disc.D_d, d.Q, np.atleast_2d(d.R), 300
    P, K = np.zeros((S + 1, 9, 9)), np.zeros((S, 1, 9))
    for i in range(S - 1, -1, -1):                                  # (29)-(30) as printed
        K[i] = np.linalg.solve(R + B.T @ P[i + 1] @ B, B.T @ P[i + 1] @ A)
        Pi = Q + A.T @ P[i + 1] @ A - A.T @ P[i + 1] @ B @ K[i]
        P[i] = 0.5 * (Pi + Pi.T)
    c, r, beta = np.linalg.inv(R + B.T @ P[1] @ B), B.copy(), np.zeros((D.shape[1], S))
    for j in range(S):
        r = r if j == 0 else (A - B @ K[j]) @ r
        beta[:, j] = (c @ r.T @ P[j + 1] @ D).ravel()
    K_f, P_f = finite_horizon_lqr(A, B, Q, d.R, S)
    gain = StructuredGain.design(A, B, D, Q, d.R, S)
    assert close(K_f, K) and close(P_f, P) and close(gain.K_x, K[0]) and close(gain.beta, beta)
