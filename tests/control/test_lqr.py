"""Finite/infinite-horizon LQR (28)-(30) and the structured adaptive gain (32)-(34)."""
from __future__ import annotations

import numpy as np
import pytest
from conftest import Q_DEFAULT, R_DEFAULT, random_roots, rel_err, theta_from_roots
from scipy.linalg import solve_discrete_are

from drillctl.control.lqr import (
    MAX_HORIZON_STEPS,
    StructuredGain,
    augmented_gain,
    companion,
    dlqr,
    finite_horizon_lqr,
    forecast,
    horizon_steps,
)


def companion_by_hand(theta) -> np.ndarray:
    n = len(theta)
    G = np.zeros((n, n))
    for j in range(n):
        G[0, j] = theta[j]
        if j >= 1:
            G[j, j - 1] = 1.0
    return G


# ---- finite_horizon_lqr / dlqr ------------------------------------------------------------

def test_long_horizon_converges_to_dare(disc_single):
    A, B = disc_single.A_d, disc_single.B_d
    K, P = finite_horizon_lqr(A, B, Q_DEFAULT, R_DEFAULT, 4000)
    P_inf = solve_discrete_are(A, B, Q_DEFAULT, np.atleast_2d(R_DEFAULT))
    K_inf = np.linalg.solve(R_DEFAULT + B.T @ P_inf @ B, B.T @ P_inf @ A)
    assert rel_err(P[0], P_inf) < 1e-9
    assert rel_err(K[0], K_inf) < 1e-9
    K_d, P_d = dlqr(A, B, Q_DEFAULT, R_DEFAULT)
    assert rel_err(K_d, K_inf) < 1e-12 and rel_err(P_d, P_inf) < 1e-12
    # the receding horizon is time-varying: near the end of the horizon the gain is smaller
    assert np.linalg.norm(K[-1]) < np.linalg.norm(K[0])
    np.testing.assert_array_equal(P[-1], 0.0)                   # P_S = 0


def test_dlqr_stabilises(disc_single):
    A, B = disc_single.A_d, disc_single.B_d
    K, P = dlqr(A, B, Q_DEFAULT, R_DEFAULT)
    assert np.max(np.abs(np.linalg.eigvals(A - B @ K))) < 1.0
    # P solves the DARE
    res = A.T @ P @ A - P - A.T @ P @ B @ np.linalg.solve(R_DEFAULT + B.T @ P @ B, B.T @ P @ A) + Q_DEFAULT
    assert np.abs(res).max() < 1e-8 * np.abs(P).max()


def test_scalar_fibonacci():
    """a = b = q = r = 1: P after k steps is F_{2k}/F_{2k−1}, K = F_{2k}/F_{2k+1} (Fibonacci)."""
    S = 20
    K, P = finite_horizon_lqr(np.eye(1), np.eye(1), np.eye(1), 1.0, S)
    F = [0, 1]
    for _ in range(2 * S + 2):
        F.append(F[-1] + F[-2])
    for i in range(S + 1):
        k = S - i                                              # steps to go from P_S = 0
        expect = 0.0 if k == 0 else F[2 * k] / F[2 * k - 1]
        assert P[i, 0, 0] == pytest.approx(expect, rel=1e-14)
    for i in range(S):
        k = S - i - 1
        assert K[i, 0, 0] == pytest.approx(F[2 * k] / F[2 * k + 1], rel=1e-14)
    assert P[0, 0, 0] == pytest.approx((1 + 5 ** 0.5) / 2, rel=1e-14)   # golden ratio = DARE root


@pytest.mark.parametrize("a,b,q,r", [(0.9, 0.5, 2.0, 0.3), (1.3, 0.2, 1.0, 5.0), (-1.1, 2.0, 0.5, 0.1)])
def test_scalar_closed_form_mobius(a, b, q, r):
    """P_i = q + a² r P_{i+1}/(r + b² P_{i+1}) is a Möbius map: [N; D] ← M [N; D],
    M = [[q b² + a² r, q r], [b², r]], so P after k steps = (M^k [0, 1]ᵀ)_0 / (M^k [0, 1]ᵀ)_1,
    with M^k from the eigen-decomposition of M."""
    S = 80
    K, P = finite_horizon_lqr(np.array([[a]]), np.array([[b]]), np.array([[q]]), r, S)
    M = np.array([[q * b * b + a * a * r, q * r], [b * b, r]])
    lam, V = np.linalg.eig(M)
    Vinv = np.linalg.inv(V)
    for i in range(S + 1):
        k = S - i
        v = (V @ np.diag(lam ** k) @ Vinv @ np.array([0.0, 1.0])).real
        assert P[i, 0, 0] == pytest.approx(v[0] / v[1], rel=1e-10, abs=1e-14)
        if i < S:
            Pn = P[i + 1, 0, 0]
            assert K[i, 0, 0] == pytest.approx(b * Pn * a / (r + b * b * Pn), rel=1e-12, abs=1e-300)
    # fixed point of the map = the positive DARE root
    p_inf = solve_discrete_are(np.array([[a]]), np.array([[b]]), np.array([[q]]), np.array([[r]]))[0, 0]
    assert P[0, 0, 0] == pytest.approx(p_inf, rel=1e-6)


def test_horizon_validation():
    with pytest.raises(ValueError):
        finite_horizon_lqr(np.eye(1), np.eye(1), np.eye(1), 1.0, 0)


@pytest.mark.parametrize("horizon, Ts, steps", [
    # 1.15 / 0.005 is 229.99999999999997 in floating point: the nearest whole number of samples
    # is 230 (truncating gives 229)
    (1.15, 0.005, 230),
    (1.5, 0.005, 300),             # the paper's horizon
    (1.152, 0.005, 230),           # 230.4 samples: rounded down (ceil gives 231)
    (1.148, 0.005, 230),           # 229.6 samples: rounded up
    (0.001, 0.005, 1),             # shorter than a sample: one step, never zero
    (0.003, 0.005, 1),             # 0.6 samples
])
def test_horizon_steps_is_the_nearest_whole_number_of_samples(horizon, Ts, steps):
    assert horizon_steps(horizon, Ts) == steps


def test_horizon_steps_limit():
    Ts = 0.005
    assert horizon_steps(MAX_HORIZON_STEPS * Ts, Ts) == MAX_HORIZON_STEPS
    with pytest.raises(ValueError, match="at most"):
        horizon_steps((MAX_HORIZON_STEPS + 1) * Ts, Ts)


# ---- companion / forecast ------------------------------------------------------------------

@pytest.mark.parametrize("n", [1, 2, 3, 5])
def test_companion_layout(n):
    theta = np.random.default_rng(n).normal(size=n)
    np.testing.assert_array_equal(companion(theta), companion_by_hand(theta))
    # eigenvalues of G are the roots of z^n − θ_1 z^(n−1) − … − θ_n
    roots = np.roots(np.concatenate([[1.0], -theta]))
    np.testing.assert_allclose(np.sort_complex(np.linalg.eigvals(companion(theta))), np.sort_complex(roots),
                               rtol=1e-9, atol=1e-12)


@pytest.mark.parametrize("n", [1, 2, 3, 4, 5])
@pytest.mark.parametrize("r_lo,r_hi", [(0.5, 0.99), (1.0, 1.03)])
def test_forecast_vs_companion_powers(n, r_lo, r_hi):
    rng = np.random.default_rng(100 * n + int(10 * r_lo))
    theta = theta_from_roots(random_roots(rng, n, r_lo, r_hi))
    F = rng.normal(size=n)
    S = 150
    G = companion_by_hand(theta)
    expect = np.empty(S)
    Gj = np.eye(n)
    for j in range(S):
        expect[j] = (Gj @ F)[0]                                # e_1ᵀ G^j F
        Gj = G @ Gj
    got = forecast(theta, F, S)
    np.testing.assert_allclose(got, expect, rtol=1e-9, atol=1e-10 * np.abs(expect).max())


def test_forecast_degenerate():
    np.testing.assert_array_equal(forecast(np.zeros(0), np.array([2.5]), 4), [2.5, 0, 0, 0])
    np.testing.assert_array_equal(forecast(np.array([0.0, 0.0]), np.array([1.0, 3.0]), 3), [1.0, 0, 0])
    np.testing.assert_array_equal(forecast(np.array([0.7]), np.array([2.0]), 1), [2.0])
    np.testing.assert_allclose(forecast(np.array([0.5]), np.array([2.0]), 4), [2.0, 1.0, 0.5, 0.25], rtol=1e-15)


# ---- StructuredGain vs the plain augmented recursion -----------------------------------------

def _compare(disc, Gs_theta, S):
    A_d, B_d, D_d = disc.A_d, disc.B_d, disc.D_d
    sg = StructuredGain.design(A_d, B_d, D_d, Q_DEFAULT, R_DEFAULT, S)
    K_ref = augmented_gain(A_d, B_d, D_d, Q_DEFAULT, R_DEFAULT, [companion_by_hand(t) for t in Gs_theta], S)
    K_fast = np.concatenate([sg.K_x.ravel()] + [sg.K_f(k, t) for k, t in enumerate(Gs_theta)])
    assert K_fast.shape == K_ref.ravel().shape
    assert rel_err(K_fast, K_ref.ravel()) < 1e-9
    # the plant block alone: the ordinary recursion, whatever G is
    K_plain, _ = finite_horizon_lqr(A_d, B_d, Q_DEFAULT, R_DEFAULT, S)
    np.testing.assert_array_equal(sg.K_x, K_plain[0])
    assert rel_err(K_ref.ravel()[:A_d.shape[0]], K_plain[0].ravel()) < 1e-9
    # each disturbance block on its own, too
    off = A_d.shape[0]
    for k, t in enumerate(Gs_theta):
        n = len(t)
        assert rel_err(sg.K_f(k, t), K_ref.ravel()[off:off + n]) < 1e-9
        off += n
    return sg


@pytest.mark.parametrize("S", [300, 7])
@pytest.mark.parametrize("n", [1, 2, 3, 4, 5])
@pytest.mark.parametrize("stable", [True, False], ids=["stable", "unstable"])
def test_structured_gain_single(disc_single, S, n, stable):
    rng = np.random.default_rng(1000 * n + S + stable)
    lo, hi = (0.3, 0.995) if stable else (1.001, 1.04)
    roots = random_roots(rng, n, lo, hi)
    theta = theta_from_roots(roots)
    rho = np.max(np.abs(roots))
    assert (rho < 1) == stable
    _compare(disc_single, [theta], S)


@pytest.mark.parametrize("S", [300, 7])
@pytest.mark.parametrize("n1,n2", [(3, 3), (2, 4), (1, 5)])
def test_structured_gain_two_disturbances(disc_two, S, n1, n2):
    rng = np.random.default_rng(7 * n1 + n2 + S)
    t1 = theta_from_roots(random_roots(rng, n1, 0.5, 0.99))
    t2 = theta_from_roots(random_roots(rng, n2, 1.0, 1.03))
    sg = _compare(disc_two, [t1, t2], S)
    assert sg.beta.shape == (2, S)


def test_beta_is_forecast_weighting(disc_single):
    """K_f F = Σ_j β_j f̂(i+j): the β-weighted forecast, and the last weight vanishes (P_S = 0)."""
    S = 300
    sg = StructuredGain.design(disc_single.A_d, disc_single.B_d, disc_single.D_d, Q_DEFAULT, R_DEFAULT, S)
    rng = np.random.default_rng(5)
    theta = theta_from_roots(random_roots(rng, 3, 0.5, 0.99))
    F = rng.normal(size=3)
    assert sg.K_f(0, theta) @ F == pytest.approx(sg.beta[0] @ forecast(theta, F, S), rel=1e-10)
    assert sg.beta[0, -1] == 0.0
    # hold forecast (AR(1), θ = 1): K_f = Σ β_j, equal to the augmented gain on G = [[1]]
    K_ref = augmented_gain(disc_single.A_d, disc_single.B_d, disc_single.D_d, Q_DEFAULT, R_DEFAULT,
                           [np.eye(1)], S)
    assert sg.beta[0].sum() == pytest.approx(K_ref[0, -1], rel=1e-9)
