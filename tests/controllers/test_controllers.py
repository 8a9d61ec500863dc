"""Controllers (Algorithms 1-3), the closed loop, and the paper's qualitative claims (SPEC §7)."""
from __future__ import annotations

import numpy as np
import pytest
from conftest import Q_DEFAULT, R_DEFAULT, make_problem, rel_err

from drillctl.control.contract import NotDesignedError
from drillctl.control.lqr import augmented_gain, dlqr, finite_horizon_lqr
from drillctl.controllers import LQG, AdaptiveLQR, FiniteHorizonLQR, OpenLoop
from drillctl.sim.simulate import NoiseSpec, design_for, simulate


@pytest.fixture(scope="module")
def design_single():
    return design_for(make_problem("single_friction", 1.0))


@pytest.fixture(scope="module")
def design_two():
    return design_for(make_problem("two_frictions", 1.0))


def spectral_radius(M) -> float:
    return float(np.max(np.abs(np.linalg.eigvals(M))))


def companion_by_hand(theta) -> np.ndarray:
    n = len(theta)
    G = np.zeros((n, n))
    G[0] = theta
    for j in range(1, n):
        G[j, j - 1] = 1.0
    return G


# ---- LQG -----------------------------------------------------------------------------------

@pytest.mark.parametrize("reading", ["printed", "textbook"])
def test_lqg_builds_stable_loops(design_single, reading):
    c = LQG("lqg", reading=reading)
    c.reset(design_single)
    A, B = design_single.disc.A_d, design_single.disc.B_d
    assert np.all(np.isfinite(c.L)) and c.L.shape == (9, 9)
    assert c.K.shape == (1, 9) and c.B.shape == (9, 1)
    np.testing.assert_array_equal(c.C, np.eye(9))
    assert spectral_radius(A - B @ c.K) < 1.0                           # LQR loop
    assert spectral_radius((np.eye(9) - c.L @ c.C) @ A) < 1.0           # Kalman error dynamics
    K_ref, _ = dlqr(A, B, Q_DEFAULT, R_DEFAULT)
    np.testing.assert_allclose(c.K, K_ref, rtol=1e-12)


@pytest.mark.parametrize("reading", ["printed", "textbook"])
def test_lqg_gain_solves_the_filter_riccati_equation(design_single, reading):
    """(43) with L = I: Σ = AΣAᵀ − AΣ(R_n + Σ)⁻¹ΣAᵀ + Q_n and S = Σ(R_n + Σ)⁻¹ (42), where
    printed: Q_n = W·I, R_n = V·I; textbook: Q_n = V D_d D_dᵀ, R_n = W·I (SPEC §4).
    Σ is recovered from S (Σ = (I − S)⁻¹ S R_n) and must satisfy (43), be symmetric positive
    semi-definite and stabilising — which makes it the unique stabilising solution."""
    V, W = 1.0, 5.5
    c = LQG("lqg", V=V, W=W, reading=reading)
    c.reset(design_single)
    A, D = design_single.disc.A_d, design_single.disc.D_d
    if reading == "printed":
        Qn, Rn = W * np.eye(9), V * np.eye(9)
    else:
        Qn, Rn = V * D @ D.T, W * np.eye(9)
    S = c.L
    Sig = np.linalg.solve(np.eye(9) - S, S @ Rn)
    assert np.abs(Sig - Sig.T).max() < 1e-8 * np.abs(Sig).max()
    assert np.linalg.eigvalsh(0.5 * (Sig + Sig.T)).min() > -1e-8 * np.abs(Sig).max()
    res = A @ Sig @ A.T - A @ Sig @ np.linalg.solve(Rn + Sig, Sig @ A.T) + Qn - Sig
    assert np.abs(res).max() < 1e-8 * max(np.abs(Sig).max(), np.abs(Qn).max())
    assert spectral_radius((np.eye(9) - S) @ A) < 1.0
    if reading == "printed":
        # well-conditioned here: plain fixed-point iteration of the map reaches the same gain
        it = Qn.copy()
        for _ in range(3000):
            it = A @ it @ A.T - A @ it @ np.linalg.solve(Rn + it, it @ A.T) + Qn
        assert rel_err(S, it @ np.linalg.inv(Rn + it)) < 1e-8


def test_lqg_readings_differ_and_validate(design_single):
    a, b = LQG("a", reading="printed"), LQG("b", reading="textbook")
    a.reset(design_single)
    b.reset(design_single)
    assert rel_err(a.L, b.L) > 1e-2
    with pytest.raises(ValueError):
        LQG("x", reading="other")
    with pytest.raises(ValueError):
        LQG("x", V=0.0)
    with pytest.raises(ValueError):
        LQG("x", W=-1.0)


@pytest.mark.parametrize("scale, saturated", [(0.01, 0), (1.0, 8)])
def test_lqg_filter_step_by_hand(design_single, scale, saturated):
    """Algorithm 3 written out: x̂_k = p + S(y_k − p), p = A x̂_{k−1} + B u^ε_{k−1}; u = u_d − K x̂,
    and u^ε the applied (saturated) one: at y of scale 1, 8 of the 20 samples saturate."""
    c = LQG("lqg")
    c.reset(design_single)
    A, B, K, S = design_single.disc.A_d, design_single.disc.B_d[:, 0], c.K[0].copy(), c.L.copy()
    rng = np.random.default_rng(8)
    x_hat, u_prev, u_d, clipped = np.zeros(9), 0.0, 66.0, 0
    for _ in range(20):
        y = rng.normal(scale=scale, size=9)
        p = A @ x_hat + B * u_prev
        x_hat = p + S @ (y - p)
        u = float(np.clip(u_d - K @ x_hat, -200.0, 200.0))
        clipped += u != u_d - K @ x_hat
        assert c.step(y, np.zeros(1), u_d) == pytest.approx(u, rel=1e-12, abs=1e-12)
        u_prev = u - u_d
    assert clipped == saturated


def test_lqg_estimate_is_none_before_a_step_then_a_copy_of_the_step_s_x_hat(design_single):
    """estimate(): None until the first step; then x̂_k of Algorithm 3 by hand (x̂_{−1} = 0, so
    x̂_0 = S y_0), as a copy a later step leaves alone."""
    c = LQG("lqg")
    c.reset(design_single)
    assert c.estimate() is None
    y = np.linspace(-0.01, 0.01, 9)
    c.step(y, np.zeros(1), 66.0)
    first = c.estimate()
    np.testing.assert_allclose(first, c.L @ y, rtol=1e-12, atol=1e-15)
    c.step(2.0 * y, np.zeros(1), 66.0)
    np.testing.assert_allclose(first, c.L @ y, rtol=1e-12, atol=1e-15)
    c.reset(design_single)
    assert c.estimate() is None


@pytest.mark.parametrize("make, gains", [
    (lambda: LQG("lqg"), {"K": (1, 9), "L": (9, 9), "C": (9, 9), "A": (9, 9), "B": (9, 1)}),
    (lambda: FiniteHorizonLQR("lqr"), {"K": (1, 9)}),
    (lambda: AdaptiveLQR("ad"), {"K_x": (1, 9), "beta": (1, 300)}),
])
def test_gains_are_2d_and_exist_after_design(design_single, make, gains):
    """python-control's shapes (K: (nu, nx)); before the first reset a clear error, not a bare
    AttributeError (hasattr stays False); the 2-D K is the finite-horizon recursion's K_0."""
    c = make()
    for key in gains:
        with pytest.raises(NotDesignedError, match=rf"{key} is computed by reset\(design\)"):
            getattr(c, key)
        assert not hasattr(c, key)
    c.reset(design_single)
    assert {key: np.shape(getattr(c, key)) for key in gains} == gains
    d = design_single.disc
    K_fh, _ = finite_horizon_lqr(d.A_d, d.B_d, design_single.Q, design_single.R, 300)
    if "K_x" in gains:
        np.testing.assert_array_equal(c.K_x, K_fh[0])
    elif isinstance(c, FiniteHorizonLQR):
        np.testing.assert_array_equal(c.K, K_fh[0])


# ---- saturation / validation --------------------------------------------------------------

@pytest.mark.parametrize("make", [lambda: LQG("lqg"), lambda: AdaptiveLQR("ad"), lambda: FiniteHorizonLQR("lqr"),
                                  lambda: OpenLoop("ol")])
def test_saturation(design_single, make):
    c = make()
    c.reset(design_single)
    rng = np.random.default_rng(1)
    for _ in range(60):
        eps = rng.normal(scale=50.0, size=9)
        u = c.step(eps, rng.normal(scale=500.0, size=1), rng.choice([-500.0, 66.0, 500.0]))
        assert abs(u) <= design_single.u_max
    # a huge error saturates exactly at the limit, on the side the gain asks for
    c.reset(design_single)
    assert abs(c.step(np.full(9, 1e6), np.zeros(1), 1e6)) == design_single.u_max


def test_closed_loop_respects_u_max(single_friction_traces):
    for tr in single_friction_traces.values():
        assert np.max(np.abs(tr.u)) <= 200.0
    assert np.max(np.abs(single_friction_traces["adaptive"].u)) == 200.0     # the limit is active


@pytest.mark.parametrize("kw", [dict(n=3, N=3), dict(n=3, N_min=3), dict(N=100, N_min=101),
                                dict(warmup="nothing")])
def test_adaptive_validation(kw):
    with pytest.raises(ValueError):
        AdaptiveLQR("ad", **kw)


def test_adaptive_edge_of_validation(design_single):
    """N = n + 1 and N_min = N are allowed, and such a controller runs: from the 4th sample on
    it fits, and order 3 (one equation for three weights) is never accepted."""
    ad = AdaptiveLQR("ad", n=3, N=4, N_min=4)
    ad.reset(design_single)
    rng = np.random.default_rng(5)
    for _ in range(6):
        u = ad.step(rng.normal(size=9), rng.normal(size=1), 60.0)
        assert abs(u) <= design_single.u_max
    assert ad.info()["ar_order"][0] <= 2


# ---- AdaptiveLQR against independent references --------------------------------------------

@pytest.mark.parametrize("horizon", [1.5, 0.2])
def test_warmup_lqr_equals_finite_horizon_lqr(design_single, horizon):
    ad = AdaptiveLQR("ad", N_min=40, horizon=horizon, warmup="lqr")
    fh = FiniteHorizonLQR("lqr", horizon=horizon)
    ad.reset(design_single)
    fh.reset(design_single)
    rng = np.random.default_rng(2)
    for _ in range(39):                          # samples 1..39 < N_min
        eps = rng.normal(scale=0.05, size=9)
        f = rng.normal(scale=30.0, size=1)
        assert ad.step(eps, f, 66.0) == pytest.approx(fh.step(eps, f, 66.0), rel=1e-13, abs=1e-12)
        assert ad.info()["ar_order"][0] == 0


def test_warmup_open_loop_and_hold(design_single):
    A_d, B_d, D_d = design_single.disc.A_d, design_single.disc.B_d, design_single.disc.D_d
    S = int(round(1.5 / design_single.Ts))
    K_hold = augmented_gain(A_d, B_d, D_d, Q_DEFAULT, R_DEFAULT, [np.eye(1)], S).ravel()  # G = [[1]]
    ol = AdaptiveLQR("ol", warmup="open_loop")
    ol.reset(design_single)
    hold = AdaptiveLQR("hold", warmup="hold")
    hold.reset(design_single)
    rng = np.random.default_rng(3)
    for _ in range(10):
        eps, f = rng.normal(scale=0.05, size=9), rng.normal(scale=30.0, size=1)
        assert ol.step(eps, f, 66.0) == 66.0
        expect = np.clip(66.0 - K_hold @ np.concatenate([eps, f]), -200, 200)
        assert hold.step(eps, f, 66.0) == pytest.approx(expect, rel=1e-9)


@pytest.mark.parametrize("which", ["single", "two"])
def test_adaptive_step_equals_augmented_lqr(design_single, design_two, which):
    """After N_min samples: u = u_d − K_0 z with K_0 of the plain augmented Riccati recursion on
    the AR model fitted here by numpy lstsq, z = [ε; f_i, f_{i−1}, f_{i−2} of each disturbance]."""
    design = design_single if which == "single" else design_two
    m = design.disc.D_d.shape[1]
    n, N, N_min = 3, 60, 40
    ad = AdaptiveLQR("ad", n=n, N=N, N_min=N_min, horizon=0.5, cond_max=np.inf, rho_max=np.inf)
    ad.reset(design)
    S = int(round(0.5 / design.Ts))
    rng = np.random.default_rng(4)
    hist = []
    checked = 0
    for k in range(1, 80):
        eps = rng.normal(scale=0.01, size=9)
        f = rng.normal(scale=5.0, size=m)
        hist.append(f)
        u = ad.step(eps, f, 66.0)
        if k < N_min:
            continue
        W = np.array(hist[-N:])                     # window, oldest first, l = min(k, N) values
        Gs, Fs = [], []
        for j in range(m):
            w = W[:, j]
            H = np.array([[w[t - 1 - l] for l in range(n)] for t in range(n, len(w))])
            theta = np.linalg.lstsq(H, w[n:], rcond=None)[0]
            Gs.append(companion_by_hand(theta))
            Fs.append(w[::-1][:n])
            np.testing.assert_allclose(ad.info()["ar_theta"][j], theta, rtol=1e-8, atol=1e-12)
        K0 = augmented_gain(design.disc.A_d, design.disc.B_d, design.disc.D_d, Q_DEFAULT, R_DEFAULT, Gs, S).ravel()
        expect = np.clip(66.0 - K0 @ np.concatenate([eps] + Fs), -200.0, 200.0)
        assert u == pytest.approx(expect, rel=1e-8)
        assert np.all(ad.info()["ar_order"] == n)
        checked += 1
    assert checked == 80 - N_min


def test_adaptive_info_is_a_copy_of_the_last_fit(design_single):
    """info() of a sample keeps that sample's fit: the next sample's fit (new data, another θ)
    does not change what was handed out."""
    ad = AdaptiveLQR("ad", n=2, N=10, N_min=5, cond_max=np.inf, rho_max=np.inf)
    ad.reset(design_single)
    rng = np.random.default_rng(9)
    for _ in range(6):
        ad.step(rng.normal(scale=0.01, size=9), rng.normal(scale=5.0, size=1), 66.0)
    kept = ad.info()
    saved = {k: v.copy() for k, v in kept.items()}
    assert saved["ar_order"][0] == 2
    ad.step(np.zeros(9), np.array([40.0]), 66.0)
    assert not np.array_equal(ad.info()["ar_theta"], saved["ar_theta"])      # a new fit was made
    for key, val in saved.items():
        np.testing.assert_array_equal(kept[key], val)


def test_reset_forgets(design_single):
    c = AdaptiveLQR("ad", N_min=5, N=10, n=2)
    rng = np.random.default_rng(6)
    seq = [(rng.normal(size=9) * 0.01, rng.normal(size=1) * 10) for _ in range(15)]
    c.reset(design_single)
    first = [c.step(e, f, 66.0) for e, f in seq]
    c.reset(design_single)
    second = [c.step(e, f, 66.0) for e, f in seq]
    assert first == second


# ---- the closed loop -----------------------------------------------------------------------

def _trace_arrays(tr):
    return [tr.t, tr.x, tr.eps, tr.u, tr.f, tr.Jx, tr.Eu] + [tr.info[k] for k in sorted(tr.info)]


def test_determinism_with_friction_noise():
    p3 = make_problem("single_friction", 1.0, noise=NoiseSpec(variance=200.0, seed=3))
    p4 = make_problem("single_friction", 1.0, noise=NoiseSpec(variance=200.0, seed=4))
    a = simulate(p3, AdaptiveLQR("ad"))
    b = simulate(p3, AdaptiveLQR("ad"))
    c = simulate(p4, AdaptiveLQR("ad"))
    for x, y in zip(_trace_arrays(a), _trace_arrays(b)):
        assert x.dtype == y.dtype and x.shape == y.shape
        assert x.tobytes() == y.tobytes()                      # bitwise identical
    assert a.events == b.events
    assert not np.array_equal(a.eps, c.eps)
    assert not np.array_equal(a.f, c.f)


def test_noise_statistics():
    """Uniform noise of variance g on ±√(3g): the measured disturbance carries it exactly."""
    g = 200.0
    rng = np.random.default_rng(3)
    draws = np.array([NoiseSpec(g, "uniform", 3).draw(rng, 1)[0] for _ in range(20000)])
    assert np.max(np.abs(draws)) <= np.sqrt(3 * g)
    assert draws.var() == pytest.approx(g, rel=0.03)          # 20 000 draws: σ(var)/var ≈ 0.9 %
    assert abs(draws.mean()) < 4 * np.sqrt(g / 20000)
    assert np.array_equal(NoiseSpec(0.0).draw(rng, 2), np.zeros(2))
    with pytest.raises(ValueError):
        NoiseSpec(1.0, "cauchy").draw(rng, 1)


def test_trace_bookkeeping(single_friction_traces):
    """ε = x − x_d(t); f = T_F(φ̇_3) − T_F(ω_d); Eu = Σ u² Ts / R_DC; ε(0) = −x_d(0)."""
    from conftest import TABLE2

    from drillctl.plant.chain import Plant, reference

    tr = single_friction_traces["lqg"]
    ref = reference(Plant(), 10.0, (TABLE2,), (3,))
    np.testing.assert_allclose(tr.eps, tr.x - (ref.x0[None, :] + tr.t[:, None] * ref.v[None, :]), atol=1e-12)
    np.testing.assert_allclose(tr.eps[0], -ref.x0, atol=0)
    f = TABLE2.torque_array(tr.x[:, 7]) - TABLE2.torque(10.0)
    np.testing.assert_allclose(tr.f[:, 0], f, rtol=1e-12, atol=1e-9)
    np.testing.assert_allclose(tr.Eu[1:], np.cumsum(tr.u[:-1] ** 2) * 0.005 / 0.472, rtol=1e-12)
    assert tr.Jx[0] == 0.0 and np.all(np.diff(tr.Jx) >= 0)


# ---- the paper's qualitative claims (SPEC §7) -----------------------------------------------

def test_claim_single_friction(single_friction_traces):
    """4.1: adaptive Jx(8 s) below LQG; adaptive reaches the reference in about 2 s."""
    ad, lqg = single_friction_traces["adaptive"], single_friction_traces["lqg"]
    assert ad.status == lqg.status == "ok"
    assert ad.Jx[-1] < lqg.Jx[-1]
    err = lambda tr: np.max(np.abs(tr.eps[:, :8]), axis=1)
    i3 = int(round(3.0 / 0.005))
    assert err(ad)[i3:].max() < 0.01 * err(ad).max()            # within 1 % of the initial error after 3 s
    assert err(ad)[i3:].max() < err(lqg)[i3:].max()             # and closer than LQG


@pytest.fixture(scope="module")
def step_friction_traces():
    p = make_problem("step_friction", 9.0)
    return {"adaptive": simulate(p, AdaptiveLQR("adaptive")), "lqg": simulate(p, LQG("lqg"))}


def test_claim_step_friction(step_friction_traces):
    """4.3: adaptive Jx(9 s) below LQG; LQG is left in undamped oscillation while the adaptive
    errors go to zero a few seconds after the switch at 1 s."""
    ad, lqg = step_friction_traces["adaptive"], step_friction_traces["lqg"]
    assert ad.status == lqg.status == "ok"
    assert ad.Jx[-1] < lqg.Jx[-1]
    last2 = slice(-int(round(2.0 / 0.005)), None)
    # undamped: the LQG error keeps a large swing in the last 2 s, on body 0 and body 3
    assert np.ptp(lqg.eps[last2, 0]) > 0.1 and np.ptp(lqg.eps[last2, 3]) > 0.1
    # … and its Jx keeps growing at the end, the adaptive one does not
    assert lqg.Jx[-1] - lqg.Jx[-401] > 1.0
    assert ad.Jx[-1] - ad.Jx[-401] < 1e-3
    i4 = int(round(4.0 / 0.005))
    assert np.max(np.abs(ad.eps[i4:, :8])) < 0.1
    assert np.ptp(ad.eps[last2, 0]) < 1e-2


def test_claim_two_frictions():
    """4.4: with two frictions the adaptive controller models both disturbances, settles, and
    its Jx is essentially constant after the first seconds; it also beats LQG here."""
    p = make_problem("two_frictions", 5.0)
    ad, lqg = simulate(p, AdaptiveLQR("adaptive")), simulate(p, LQG("lqg"))
    assert ad.status == lqg.status == "ok"
    assert np.all(ad.info["ar_order"][-1] >= 1)                # both disturbances modelled
    assert ad.Jx[-1] < lqg.Jx[-1]
    i2, i4 = int(round(2.0 / 0.005)), int(round(4.0 / 0.005))
    assert ad.Jx[-1] - ad.Jx[i2] < 0.005 * ad.Jx[-1]
    err = lambda tr, i: np.max(np.abs(tr.eps[i:, :8]))
    assert err(ad, i4) < 0.05 and err(ad, i4) < err(lqg, i4)
    assert err(ad, i4) < err(ad, i2)                            # still decaying


@pytest.mark.slow
def test_claim_friction_noise():
    """4.2: with uniform friction noise of variance g the errors stay bounded, and Jx(8 s)
    grows with g (paper: 91.3 for g = 1, 101.3 for g = 200)."""
    Jx = {}
    for g in (1.0, 200.0):
        tr = simulate(make_problem("single_friction", 8.0, noise=NoiseSpec(g, "uniform", 1)), AdaptiveLQR("ad"))
        assert tr.status == "ok"
        Jx[g] = tr.Jx[-1]
        tail = slice(int(round(4.0 / 0.005)), None)
        # bounded: the angle errors after 4 s stay below their 1-4 s level (the
        # noise keeps them from going to zero)
        assert np.max(np.abs(tr.eps[tail, :4])) < np.max(np.abs(tr.eps[200:800, :4]))
        assert np.max(np.abs(tr.eps[tail, :4])) < 0.5
    assert Jx[200.0] > Jx[1.0]


def test_a_diverging_run_is_stopped_and_marked():
    """A destabilising gain (positive feedback) drives the error past DIVERGED_ERROR: the run
    stops there with status 'diverged' and the trace ends at that sample."""
    import numpy as np

    from drillctl.control.contract import Controller
    from drillctl.plant.chain import Plant
    from drillctl.plant.friction import FrictionLaw, FrictionSchedule
    from drillctl.sim.simulate import DIVERGED_ERROR, Problem, simulate

    class Runaway(Controller):
        def _reset_impl(self, design):
            pass

        def _step_impl(self, eps, f, u_d):
            return 1e9            # u_max is 1e9 V here: the motor torque runs away

    plant = Plant(u_max=1e9)
    law = FrictionLaw(0.0, 0.0, 0.05, 0.0, 1e-4)        # no friction: the motor just accelerates
    p = Problem(plant=plant, frictions=(FrictionSchedule.constant(3, law),), omega_d=10.0, Ts=0.005,
                duration=5.0, Q=np.diag([1.0] * 8 + [0.0]), R=1e-4)
    tr = simulate(p, Runaway("runaway"))
    assert tr.status == "diverged"
    assert tr.t[-1] < 5.0 and np.abs(tr.eps[-1]).max() > DIVERGED_ERROR
    assert np.abs(tr.eps[:-1]).max() <= np.abs(tr.eps[-1]).max()
