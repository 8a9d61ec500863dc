"""Inputs the tests draw from a seeded Generator, shared by the detailed tests of a fast path
(test_fast_paths.py, test_hybrid_kernel.py) and the conformance registry (test_conformance.py):
AR windows of every kind the adaptive LQR's guards meet, and stick-slip interval sequences with
many friction mode changes and stage starts inside samples."""
from __future__ import annotations

import numpy as np
from conftest import OMEGA_D, Q_DEFAULT, TS, rel_err

from drillctl.plant.chain import Plant
from drillctl.plant.friction import FrictionLaw, FrictionSchedule
from drillctl.plant.integrator import HybridIntegrator
from drillctl.plant.stages import StageTable


def ar_signal(rng, theta, N, noise, scale):
    """N values of the AR process f_t = Σ θ_l f_{t−l} + e_t after a burn-in."""
    n, burn = len(theta), 100
    f = np.zeros(N + burn)
    f[:n] = rng.normal(size=n)
    e = rng.normal(scale=noise, size=N + burn)
    for t in range(n, N + burn):
        f[t] = theta @ f[t - n:t][::-1] + e[t]
    return scale * f[burn:]


def random_window(rng, kind: str, N: int) -> np.ndarray:
    k = np.arange(N)
    if kind == "ar3":             # a stable AR(3) with noise, over eleven decades of scale
        r = rng.uniform(0.3, 0.999, 2)
        a = rng.uniform(0.05, 3.0)
        roots = [r[0] * np.exp(1j * a), r[0] * np.exp(-1j * a), rng.choice([-1.0, 1.0]) * r[1]]
        theta = -np.real(np.poly(roots))[1:]
        return ar_signal(rng, theta, N, 10 ** rng.uniform(-3, 0), 10 ** rng.uniform(-8, 3))
    if kind == "decaying_sine":   # exactly AR(2): cond(H) of order 3 is huge, the guard lowers n
        r, w = rng.uniform(0.9, 0.999), rng.uniform(0.02, 1.0)
        return r ** k * np.cos(w * k + rng.uniform(0, 6)) * 10 ** rng.uniform(-3, 3)
    if kind == "growing_sine":    # unstable fits: the ρ(G) guard lowers n
        r, w = rng.uniform(1.001, 1.05), rng.uniform(0.02, 1.0)
        return r ** k * np.cos(w * k + rng.uniform(0, 6)) + 1e-3 * rng.normal(size=N)
    if kind == "white":
        return rng.normal(size=N) * 10 ** rng.uniform(-3, 3)
    raise KeyError(kind)


KINDS = ("ar3", "decaying_sine", "growing_sine", "white")


def theta_tol(cond: float) -> float:
    """Two backward-stable least-squares solvers agree to about eps·cond(H) (relative)."""
    return 1e-10 + 4e-16 * cond


def _law(rng) -> FrictionLaw:
    """A law of the atlas's ranges, with a sticking band up to 1000 times Table 2's."""
    T_C = rng.uniform(20.0, 120.0)
    return FrictionLaw(T_C, T_C + rng.uniform(0.0, 300.0), rng.uniform(0.01, 0.25), rng.uniform(2e-4, 5e-3),
                       10 ** rng.uniform(-3.0, -1.0))


def jitter_case(seed: int, n: int, bodies=(3,), stages: int = 1):
    """Voltages of ±40 V and friction noise of 150 N m rms: the frictions stay near zero speed and
    change mode tens of times in 0.5 s. ``stages`` laws a friction, switching inside samples."""
    rng = np.random.default_rng(seed)
    frictions = []
    for body in bodies:
        starts = (0.0,) + tuple(sorted(rng.uniform(0.05, n * TS * 0.9, stages - 1)))
        frictions.append(FrictionSchedule(body, starts, tuple(_law(rng) for _ in range(stages))))
    return tuple(frictions), rng.uniform(-40.0, 40.0, n), rng.normal(0.0, 150.0, (n, len(bodies)))


def integrate(frictions, u_seq, noise, fast: bool):
    """Sample by sample through HybridIntegrator.advance_sample: states, modes, ∫εᵀQε, events."""
    plant = Plant()
    integ = HybridIntegrator(plant, tuple(fr.body for fr in frictions), TS, 5, Q_DEFAULT, fast=fast)
    stages = StageTable(plant, OMEGA_D, frictions)
    st = integ.initial_state(np.zeros(plant.n_states), stages.at(0.0).laws)
    X, modes, J = [st.x], [st.modes], [0.0]
    for k, u in enumerate(u_seq):
        st, dJ = integ.advance_sample(st, k * TS, (k + 1) * TS, u, noise[k], stages)
        X.append(st.x)
        modes.append(st.modes)
        J.append(J[-1] + dJ)
    return np.array(X), modes, np.array(J), st.events


def assert_same_run(fast, ref, min_events: int) -> None:
    X_f, modes_f, J_f, ev_f = fast
    X_r, modes_r, J_r, ev_r = ref
    assert ev_f == ev_r >= min_events
    assert modes_f == modes_r                                   # the same mode at every sample
    assert rel_err(X_f, X_r) < 1e-12
    np.testing.assert_allclose(J_f, J_r, rtol=1e-12, atol=1e-12 * J_r[-1])
