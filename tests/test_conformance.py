"""The conformance registry (issue #34): every compiled function that keeps a Python reference on
purpose, the twin it must equal, and a check that runs the pair on inputs drawn here from a seeded
Generator of its own (other inputs than the detailed tests in test_fast_paths.py and
test_hybrid_kernel.py draw). Inner twins (the event location, Simpson's rule, the stage lookup,
...) have no entry point of their own: they are checked through the function that calls them,
named in ``through``.

The registry is complete by test: every kernel/reference pair the docstrings name under See Also
(``test_numpydoc.KERNEL_PAIRS`` and ``REFERENCES_OF_KERNELS``) that is a twin is registered, and
each registered name resolves to a function.
"""
from __future__ import annotations

import importlib
from dataclasses import dataclass
from typing import Callable

import numpy as np
import pytest
from conftest import OMEGA_D, Q_DEFAULT, TS, rel_err
from generators import KINDS, assert_same_run, integrate, jitter_case, random_window, theta_tol

from drillctl.control import ar_kernel
from drillctl.control.ar import fit_ar, spectral_radius
from drillctl.control.lqr import forecast
from drillctl.plant.chain import Plant, reference
from drillctl.plant.friction import FrictionLaw
from drillctl.plant.hybrid_kernel import expm
from drillctl.plant.integrator import HybridIntegrator


def check_ar_fit(rng) -> None:
    """The QR + Jacobi SVD fit against the SVD of H, on every kind of window, orders 1-4."""
    for _ in range(60):
        f = random_window(rng, KINDS[int(rng.integers(len(KINDS)))], int(rng.integers(30, 221)))
        n = int(rng.integers(1, 5))
        ref = fit_ar(f, n, cond_max=1e8, rho_max=1.0)
        theta = np.zeros(n)
        order, cond = ar_kernel.ar_fit(f, n, 1e8, 1.0, theta)
        assert order == ref.order
        if order:
            assert rel_err(theta[:order], ref.theta) < theta_tol(ref.cond)
            assert cond == pytest.approx(ref.cond, rel=1e-9)


def check_schur_cohn(rng) -> None:
    """ρ(G) < r by the step-down against |np.roots| (away from the circle)."""
    for _ in range(300):
        n = int(rng.integers(1, 7))
        theta = rng.normal(scale=rng.uniform(0.1, 2.0), size=n)
        r = float(rng.uniform(0.3, 3.0))
        rho = spectral_radius(theta)
        if abs(rho - r) > 1e-9 * r:
            assert ar_kernel.schur_cohn_within(theta, n, r) == (rho < r)


def check_forecast_term(rng) -> None:
    """The β-weighted forecast Σ_j β_j f̂(i+j) of the kernel against fit_ar + lfilter's forecast."""
    for _ in range(40):
        m, N, n, S = int(rng.integers(1, 3)), int(rng.integers(40, 121)), 3, int(rng.integers(5, 80))
        buf = np.stack([random_window(rng, "ar3", N) for _ in range(m)])
        beta = rng.normal(size=(m, S))
        order, theta, cond = np.zeros(m, dtype=np.int64), np.zeros((m, n)), np.zeros(m)
        got = ar_kernel.ar_forecast_term(buf, N, n, 1e8, 1.0, beta, order, theta, cond)
        want = 0.0
        for k in range(m):
            fit = fit_ar(buf[k], n, 1e8, 1.0)
            assert order[k] == fit.order
            want += float(beta[k] @ forecast(fit.theta, buf[k, ::-1][:max(fit.order, 1)], S))
        assert got == pytest.approx(want, rel=1e-8, abs=1e-10 * np.abs(beta).sum() * np.abs(buf).max())


def check_interval(rng) -> None:
    """A stick-slip interval sequence, events and stage starts included, compiled against numpy
    sub-steps, scipy's expm and regula falsi in Python: the same modes, states to 1e-12."""
    seed = int(rng.integers(1_000, 1_000_000))
    bodies = ((3,), (3, 2))[seed % 2]
    frictions, u_seq, noise = jitter_case(seed, 50, bodies=bodies, stages=1 + seed % 3)
    assert_same_run(integrate(frictions, u_seq, noise, True), integrate(frictions, u_seq, noise, False), 1)


def check_substeps(rng) -> None:
    """Slipping sub-steps of the collocation (no event): compiled against Python, from a drawn
    state near the operating point, with drawn voltages and noise."""
    law = FrictionLaw(60.0, 190.0, 0.05, 0.001, 1e-4)
    plant = Plant()
    ref = reference(plant, OMEGA_D, (law,), (3,))
    x0 = np.asarray(ref.x0, dtype=float) + rng.normal(scale=1e-3, size=plant.n_states)
    u_seq, noise = rng.uniform(60.0, 90.0, 30), rng.normal(0.0, 5.0, (30, 1))
    runs = []
    for fast in (True, False):
        integ = HybridIntegrator(plant, (3,), TS, 5, Q_DEFAULT, fast=fast)
        st = integ.initial_state(x0, (law,))
        X, J = [st.x], 0.0
        for k in range(30):
            st, dJ = integ.advance(st, k * TS, (k + 1) * TS, u_seq[k], noise[k], (law,), ref.x0, ref.v)
            X.append(st.x)
            J += dJ
        runs.append((np.array(X), J, st.events))
    (X_f, J_f, ev_f), (X_r, J_r, ev_r) = runs
    assert ev_f == ev_r == 0
    assert rel_err(X_f, X_r) < 1e-12 and J_f == pytest.approx(J_r, rel=1e-12)


def check_expm(rng) -> None:
    """The kernel's Padé exponential against scipy.linalg.expm on drawn matrices of every scale."""
    from scipy.linalg import expm as scipy_expm

    for _ in range(40):
        n = int(rng.integers(1, 16))
        A = rng.normal(size=(n, n)) * 10 ** rng.uniform(-6, 1.5)
        want = scipy_expm(A)
        assert np.abs(expm(A) - want).max() <= 1e-12 * max(np.abs(want).max(), 1.0)


@dataclass(frozen=True)
class Twin:
    compiled: str
    reference: str
    check: Callable
    through: str = ""            # the pair whose run checks it, for an inner twin


_INTERVAL = "hybrid_kernel.interval against HybridIntegrator.advance_sample"
_SUBSTEP = "kernels.advance_smooth against HybridIntegrator.advance"
P, C = "drillctl.plant.", "drillctl.control."
REGISTRY = (
    Twin(C + "ar_kernel.ar_fit", C + "ar.fit_ar", check_ar_fit),
    Twin(C + "ar_kernel.schur_cohn_within", C + "ar.spectral_radius", check_schur_cohn),
    Twin(C + "ar_kernel.ar_forecast_term", C + "lqr.forecast", check_forecast_term),
    Twin(P + "hybrid_kernel.interval", P + "integrator.HybridIntegrator.advance_sample", check_interval),
    Twin(P + "hybrid_kernel.segment", P + "integrator.HybridIntegrator.advance", check_interval, _INTERVAL),
    Twin(P + "hybrid_kernel._locate", P + "integrator.HybridIntegrator._locate", check_interval, _INTERVAL),
    Twin(P + "hybrid_kernel._illinois", P + "integrator._illinois", check_interval, _INTERVAL),
    Twin(P + "hybrid_kernel._simpson", P + "integrator.HybridIntegrator._simpson", check_interval, _INTERVAL),
    Twin(P + "hybrid_kernel._propagators_of", P + "integrator.HybridIntegrator._propagators", check_interval,
         _INTERVAL),
    Twin(P + "hybrid_kernel._stage_at", P + "stages.StageTable.at", check_interval, _INTERVAL),
    Twin(P + "hybrid_kernel.expm", P + "chain.expm", check_expm),
    Twin(P + "kernels.advance_smooth", P + "integrator.HybridIntegrator.advance", check_substeps),
    Twin(P + "kernels._substep", P + "integrator.HybridIntegrator._substep", check_substeps, _SUBSTEP),
    Twin(P + "kernels._outside", P + "integrator.HybridIntegrator._outside", check_substeps, _SUBSTEP),
    Twin(P + "kernels._slip_torques", P + "integrator.HybridIntegrator._torques", check_substeps, _SUBSTEP),
)


def _resolve(dotted: str):
    parts = dotted.split(".")
    for i in range(len(parts) - 1, 0, -1):
        try:
            obj = importlib.import_module(".".join(parts[:i]))
        except ModuleNotFoundError:
            continue
        for name in parts[i:]:
            obj = getattr(obj, name)
        return obj
    raise ImportError(dotted)


@pytest.mark.parametrize("twin", REGISTRY, ids=lambda t: t.compiled.rsplit(".", 2)[-1])
def test_each_twin_equals_its_reference_on_generated_inputs(twin):
    assert callable(_resolve(twin.compiled)) and callable(_resolve(twin.reference))
    if twin.through:                       # checked by the entry of its caller, once
        assert any(not t.through and f"{t.compiled.split('.')[-2]}.{t.compiled.split('.')[-1]}"
                   == twin.through.split(" against ")[0] and t.check is twin.check for t in REGISTRY)
        return
    twin.check(np.random.default_rng(sum(map(ord, twin.compiled))))


def test_the_registry_holds_every_twin_the_docstrings_name():
    """A kernel whose docstring names a Python twin under See Also must be registered here."""
    from test_numpydoc import KERNEL_PAIRS, REFERENCES_OF_KERNELS

    named = {(k, r) for k, r in KERNEL_PAIRS if not k.endswith("wave_kernel.wave_advance")}   # a wrapper, no twin
    named |= {(k, r) for r, k in REFERENCES_OF_KERNELS}
    registered = {(t.compiled, t.reference) for t in REGISTRY}
    assert named - registered == set(), "twins named in docstrings but not registered"
    assert registered - named == set(), "registered twins whose docstrings do not name each other"
