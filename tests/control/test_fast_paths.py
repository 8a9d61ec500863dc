"""The compiled fast paths (drillctl.plant.kernels) against the slow reference paths kept in the
code: the adaptive controller's AR fit and gain (fit_ar by SVD + np.roots, the lfilter forecast,
the plain augmented Riccati recursion) and the hybrid integrator's Python sub-steps; plus the
integrator against itself at 16× more sub-steps. No timing here: speed is measured in benchmarks/."""
from __future__ import annotations

import numpy as np
import pytest
from conftest import OMEGA_D, Q_DEFAULT, TABLE2, TABLE4_T1, TABLE4_T2, TS, make_problem, rel_err
from generators import KINDS, random_window, theta_tol

from drillctl.control import ar_kernel
from drillctl.control.ar import fit_ar, spectral_radius
from drillctl.controllers import AdaptiveLQR
from drillctl.plant.chain import reference
from drillctl.plant.integrator import HybridIntegrator
from drillctl.sim.simulate import design_for, simulate


@pytest.mark.parametrize("kind", KINDS)
def test_ar_fit_kernel_equals_fit_ar(kind):
    """QR + Jacobi SVD + Schur–Cohn (kernel) vs SVD of H + np.roots (fit_ar): same order on
    every window, θ and cond(H) to ~1e-10 relative; the guards are exercised."""
    rng = np.random.default_rng(sum(map(ord, kind)))
    orders = []
    for _ in range(300):
        f = random_window(rng, kind, int(rng.integers(41, 221)))
        ref = fit_ar(f, 3, cond_max=1e8, rho_max=1.0)
        theta = np.zeros(3)
        order, cond = ar_kernel.ar_fit(f, 3, 1e8, 1.0, theta)
        assert order == ref.order
        orders.append(order)
        if order:
            assert rel_err(theta[:order], ref.theta) < theta_tol(ref.cond)
            assert cond == pytest.approx(ref.cond, rel=1e-9)
        else:
            assert cond == np.inf
    if kind == "decaying_sine":
        assert orders.count(2) > 250                      # order 3 rejected by cond(H) > λ
    if kind == "growing_sine":
        assert max(orders) < 3 and min(orders) < 2          # rejected by ρ(G) > 1
    if kind == "ar3":
        assert orders.count(3) > 250


def test_ar_fit_kernel_on_closed_loop_windows():
    """Every third window the adaptive controller sees in 11 s of the two-friction case, where
    cond(H) comes within a factor 10 of λ = 1e8 (after ≈ 10 s) and the order drops to 2."""
    tr = simulate(make_problem("two_frictions", 11.0), AdaptiveLQR("adaptive", path="structured"))
    conds = []
    for j in range(tr.f.shape[1]):
        for k in range(40, tr.f.shape[0], 3):
            w = tr.f[max(0, k - 219):k + 1, j]
            ref = fit_ar(w, 3, cond_max=1e8, rho_max=1.0)
            theta = np.zeros(3)
            order, cond = ar_kernel.ar_fit(w, 3, 1e8, 1.0, theta)
            assert order == ref.order
            assert rel_err(theta[:order], ref.theta) < theta_tol(ref.cond)
            assert cond == pytest.approx(ref.cond, rel=1e-15 * ref.cond + 1e-10)
            conds.append(ref.cond)
    assert max(conds) > 1e7


def test_ar_fit_kernel_edge_cases():
    theta = np.zeros(3)
    assert ar_kernel.ar_fit(np.zeros(50), 3, 1e8, 1.0, theta) == (0, np.inf)
    f = np.zeros(50)
    f[-1] = 2.0                                             # H = 0 at every order
    assert ar_kernel.ar_fit(f, 3, 1e8, 1.0, theta)[0] == fit_ar(f, 3, 1e8, 1.0).order == 0
    f = np.full(50, 3.0)                                    # rank 1: orders 3, 2 have cond = ∞
    assert ar_kernel.ar_fit(f, 3, 1e8, 2.0, theta)[0] == fit_ar(f, 3, 1e8, 2.0).order == 1
    assert theta[0] == pytest.approx(1.0, rel=1e-13)
    f = np.full(50, 1.0)
    f[10] = np.nan                                          # a diverged loop: no model, NaN cond
    order, cond = ar_kernel.ar_fit(f, 3, 1e8, 1.0, theta)
    assert order == 0 and np.isnan(cond)
    f = np.sin(0.3 * np.arange(5.0))                        # N = 5: order 3 has N − n = 2 < 3 equations
    ref = fit_ar(f, 3, np.inf, np.inf)
    assert ar_kernel.ar_fit(f, 3, np.inf, np.inf, theta)[0] == ref.order == 2   # lowered, even with λ = ∞



@pytest.mark.parametrize("n", [1, 2, 3, 4])
def test_ar_fit_on_a_square_H_kernel_and_fit_ar_agree(n):
    """N = 2n: H of order n is n×n, as many equations as weights (N − n = n), determined when
    H is regular. Both paths keep order n and give θ = H⁻¹ y (np.linalg.solve), cond(H) as
    np.linalg.cond computes it."""
    f = np.random.default_rng(40 + n).normal(size=2 * n)
    H = np.array([[f[t - 1 - l] for l in range(n)] for t in range(n, 2 * n)])
    want, want_cond = np.linalg.solve(H, f[n:]), np.linalg.cond(H)
    assert want_cond < 1e3                                  # a well-posed system: tight tolerances
    ref = fit_ar(f, n, 1e8, np.inf)
    theta = np.zeros(n)
    order, cond = ar_kernel.ar_fit(f, n, 1e8, np.inf, theta)
    assert (ref.order, order) == (n, n)
    np.testing.assert_allclose(ref.theta, want, rtol=1e-10, atol=1e-12)
    np.testing.assert_allclose(theta, want, rtol=1e-10, atol=1e-12)
    assert (ref.cond, cond) == (pytest.approx(want_cond, rel=1e-10), pytest.approx(want_cond, rel=1e-10))


def test_schur_cohn_equals_spectral_radius():
    """ρ(G) < r by the Schur–Cohn step-down vs |np.roots| (away from the circle itself)."""
    rng = np.random.default_rng(12)
    checked = 0
    for _ in range(2000):
        n = int(rng.integers(2, 7))
        theta = rng.normal(scale=rng.uniform(0.1, 2.0), size=n)
        r = rng.choice([1.0, rng.uniform(0.3, 3.0)])
        rho = spectral_radius(theta)
        if abs(rho - r) < 1e-9 * r:
            continue
        assert ar_kernel.schur_cohn_within(theta, n, r) == (rho < r)
        checked += 1
    assert checked > 1900
    assert ar_kernel.schur_cohn_within(np.array([5.0, 3.0]), 2, np.inf)


# ---- controller step -------------------------------------------------------------------------

def drive(ctrl, design, seq):
    ctrl.reset(design)
    out, infos = [], []
    for eps, f in seq:
        out.append(ctrl.step(eps, f, 66.0))
        infos.append({k: v.copy() for k, v in ctrl.info().items()})
    return np.array(out), infos


def measurement_sequence(rng, m: int, K: int, kind: str):
    seq = []
    f = np.stack([random_window(rng, kind, K) for _ in range(m)], axis=1)
    for k in range(K):
        seq.append((rng.normal(scale=0.01, size=9), f[k]))
    return seq


@pytest.mark.parametrize("which", ["single", "two"])
@pytest.mark.parametrize("kind", KINDS)
def test_fast_step_equals_structured_step(which, kind):
    """The whole controller step, fast vs structured reference, over 260 samples (warm-up,
    a growing window, then a full one), on signals where the guards do and do not act."""
    design = design_for(make_problem("single_friction" if which == "single" else "two_frictions", 1.0))
    m = design.disc.D_d.shape[1]
    rng = np.random.default_rng(7 + KINDS.index(kind))
    seq = measurement_sequence(rng, m, 260, kind)
    u_fast, info_fast = drive(AdaptiveLQR("a", path="fast"), design, seq)
    u_ref, info_ref = drive(AdaptiveLQR("a", path="structured"), design, seq)
    assert np.max(np.abs(u_fast - u_ref) / np.maximum(1.0, np.abs(u_ref))) < 1e-9
    for a, b in zip(info_fast, info_ref):
        np.testing.assert_array_equal(a["ar_order"], b["ar_order"])
        np.testing.assert_allclose(a["ar_theta"], b["ar_theta"], rtol=1e-9, atol=1e-12)
        np.testing.assert_allclose(a["ar_cond"], b["ar_cond"], rtol=1e-9)


@pytest.mark.parametrize("warmup", ["lqr", "hold", "open_loop"])
def test_fast_step_equals_plain_augmented_riccati(warmup):
    """Fast path vs the plain finite-horizon recursion on the augmented system (32)-(33),
    rebuilt every sample, for the warm-up and AR phases (a short horizon keeps it quick)."""
    design = design_for(make_problem("two_frictions", 1.0))
    rng = np.random.default_rng(21)
    seq = measurement_sequence(rng, 2, 60, "ar3")
    kw = dict(n=3, N=50, N_min=40, horizon=0.3, warmup=warmup)
    u_fast, _ = drive(AdaptiveLQR("a", path="fast", **kw), design, seq)
    u_aug, _ = drive(AdaptiveLQR("a", path="augmented", **kw), design, seq)
    assert np.max(np.abs(u_fast - u_aug) / np.maximum(1.0, np.abs(u_aug))) < 1e-9


def test_adaptive_path_validation():
    with pytest.raises(ValueError):
        AdaptiveLQR("a", path="quick")


# ---- integrator --------------------------------------------------------------------------------

def run_samples(bodies, laws, u_seq, noise_seq, substeps, fast, x0=None):
    from drillctl.plant.chain import Plant
    plant = Plant()
    integ = HybridIntegrator(plant, bodies, TS, substeps, Q_DEFAULT, fast=fast)
    ref = reference(plant, OMEGA_D, laws, bodies)
    st = integ.initial_state(np.zeros(9) if x0 is None else x0, laws)
    X, J = [st.x], [0.0]
    t = np.arange(len(u_seq) + 1) * TS
    for k, (u, n) in enumerate(zip(u_seq, noise_seq)):
        st, dJ = integ.advance(st, t[k], t[k + 1], u, n, laws, ref.x0, ref.v)
        X.append(st.x)
        J.append(J[-1] + dJ)
    return np.array(X), np.array(J), st


CASES = {
    # stick → slip → stick → slip, as in test_integrator
    "single": ((3,), (TABLE2,), lambda k: 150.0 if k < 20 else (-100.0 if k < 40 else 120.0),
               lambda rng: np.zeros(1)),
    "two_noisy": ((3, 2), (TABLE4_T1, TABLE4_T2), lambda k: 180.0 if k < 20 else (-120.0 if k < 40 else 150.0),
                  lambda rng: rng.uniform(-20, 20, 2)),
}


@pytest.mark.parametrize("case", sorted(CASES))
def test_compiled_integrator_equals_python_substeps(case):
    bodies, laws, u_of, noise_of = CASES[case]
    rng = np.random.default_rng(5)
    u_seq = [u_of(k) for k in range(80)]
    noise_seq = [noise_of(rng) for _ in range(80)]
    X_f, J_f, st_f = run_samples(bodies, laws, u_seq, noise_seq, 5, fast=True)
    X_r, J_r, st_r = run_samples(bodies, laws, u_seq, noise_seq, 5, fast=False)
    assert st_f.events == st_r.events >= 3 and st_f.modes == st_r.modes
    assert rel_err(X_f, X_r) < 1e-12
    assert J_f[-1] == pytest.approx(J_r[-1], rel=1e-12)


@pytest.mark.parametrize("case", sorted(CASES))
def test_compiled_integrator_vs_16x_substeps(case):
    """The shipped 5 sub-steps vs 80 on the same stick-slip sequence."""
    bodies, laws, u_of, noise_of = CASES[case]
    rng = np.random.default_rng(6)
    u_seq = [u_of(k) for k in range(80)]
    noise_seq = [noise_of(rng) for _ in range(80)]
    X5, J5, st5 = run_samples(bodies, laws, u_seq, noise_seq, 5, fast=True)
    X80, J80, st80 = run_samples(bodies, laws, u_seq, noise_seq, 80, fast=True)
    assert st5.events == st80.events
    assert rel_err(X5, X80) < 1e-8
    assert J5[-1] == pytest.approx(J80[-1], rel=1e-7)


def test_compiled_integrator_without_friction():
    """No friction body at all (m = 0): the kernel's arrays are empty, the result the same."""
    out = []
    for fast in (True, False):
        X, J, st = run_samples((), (), [50.0] * 40, [np.zeros(0)] * 40, 5, fast)
        out.append((X, J))
    assert rel_err(out[0][0], out[1][0]) < 1e-13
    assert out[0][1][-1] == pytest.approx(out[1][1][-1], rel=1e-13)


# ---- whole runs ----------------------------------------------------------------------------------

def test_single_friction_fast_paths_equal_references(single_friction_traces):
    """8 s of Section 4.1: the fast controller and the compiled integrator (the shipped default,
    conftest's trace) vs the structured controller, and vs the Python integrator, to 1e-9."""
    problem = make_problem("single_friction", 8.0)
    fast = single_friction_traces["adaptive"]
    slow_ctrl = simulate(problem, AdaptiveLQR("adaptive", path="structured"))
    slow_integ = simulate(problem, AdaptiveLQR("adaptive"), fast_integrator=False)
    for ref in (slow_ctrl, slow_integ):
        assert ref.status == fast.status == "ok"
        assert abs(fast.Jx[-1] - ref.Jx[-1]) / ref.Jx[-1] < 1e-9
        assert abs(fast.Eu[-1] - ref.Eu[-1]) / ref.Eu[-1] < 1e-9
        np.testing.assert_array_equal(fast.info["ar_order"], ref.info["ar_order"])
        assert fast.events == ref.events


@pytest.mark.parametrize("n", [2, 3])
def test_pure_sinusoids_at_the_default_guard(n):
    """A noise-free sinusoid is exactly AR(2) with |roots| = 1 (SPEC §3): at the default
    rho_max = 1 both paths accept AR(2) with θ = [2 cos ωTs, −1] at every frequency, instead of
    letting rounding at the unit circle pick the order."""
    Ts = 0.005
    t = np.arange(220) * Ts
    for freq in np.linspace(0.1, 20.0, 200):
        w = 2 * np.pi * freq
        f = 40.0 * np.sin(w * t + 0.3)
        ref = fit_ar(f, n, cond_max=1e8, rho_max=1.0)
        theta = np.zeros(n)
        order, _ = ar_kernel.ar_fit(f, n, 1e8, 1.0, theta)
        assert ref.order == order == 2, freq
        np.testing.assert_allclose(ref.theta, [2 * np.cos(w * Ts), -1.0], rtol=1e-6, atol=1e-7)
        np.testing.assert_allclose(theta[:2], ref.theta, rtol=1e-6, atol=1e-9)


def test_a_rank_deficient_window_lowers_the_order_even_without_the_cond_guard():
    """Pure Coulomb friction (scenarios/guard_cond.yaml): once the body slips the measured
    disturbance is exactly constant and H loses rank exactly. With λ = ∞ both AR paths used to
    raise (ZeroDivisionError in the kernel, LinAlgError in fit_ar); a rank-deficient H now
    always lowers the order, and the two paths still agree."""
    from drillctl.controllers import AdaptiveLQR
    from drillctl.scenario import load_scenario
    from drillctl.sim.simulate import simulate

    scn = load_scenario("scenarios/guard_cond.yaml", ["duration=2.0", "controllers.adaptive.cond_max=.inf"])
    problem = scn.to_problem()
    spec = scn.controllers[0]
    runs = [simulate(problem, AdaptiveLQR("a", n=spec.n, N=spec.N, N_min=spec.N_min, cond_max=np.inf,
                                          path=path)) for path in ("fast", "structured")]
    assert [tr.status for tr in runs] == ["ok", "ok"]
    assert abs(runs[0].Jx[-1] - runs[1].Jx[-1]) <= 1e-9 * runs[1].Jx[-1]
