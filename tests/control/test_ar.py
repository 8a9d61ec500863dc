"""AR fit (35)-(40) with the condition-number and stability guards."""
from __future__ import annotations

import numpy as np
import pytest
from conftest import TS, random_roots, theta_from_roots

from drillctl.control.ar import fit_ar, hankel_lags, spectral_radius


def ar_sequence(theta, init, N) -> np.ndarray:
    """f_t = Σ_l θ_l f_{t−l}, no noise, oldest first."""
    n = len(theta)
    f = np.zeros(N)
    f[:n] = init
    for t in range(n, N):
        f[t] = sum(theta[l] * f[t - 1 - l] for l in range(n))
    return f


@pytest.mark.parametrize("theta", [[1.2, -0.5], [1.9, -0.95], [0.5, 0.3, -0.2], [2.2, -1.7, 0.45]])
def test_recovers_exact_weights(theta):
    theta = np.array(theta)
    assert spectral_radius(theta) < 1.0
    rng = np.random.default_rng(len(theta))
    f = ar_sequence(theta, rng.normal(size=len(theta)), 80)
    fit = fit_ar(f, len(theta))
    assert fit.order == len(theta)
    np.testing.assert_allclose(fit.theta, theta, rtol=1e-8, atol=1e-10)
    roots = np.roots(np.concatenate([[1.0], -theta]))
    assert fit.rho == pytest.approx(np.abs(roots).max(), rel=1e-7)
    assert np.isfinite(fit.cond) and fit.cond >= 1.0


def test_least_squares_with_noise_matches_lstsq():
    """With a noisy window, Θ is the least-squares solution of (37): compare with numpy lstsq
    on a Hankel matrix built here."""
    rng = np.random.default_rng(3)
    theta = np.array([1.5, -0.7, 0.1])
    f = ar_sequence(theta, rng.normal(size=3), 220) + 0.05 * rng.normal(size=220)
    H = np.array([[f[t - 1 - l] for l in range(3)] for t in range(3, 220)])
    y = f[3:]
    expect = np.linalg.lstsq(H, y, rcond=None)[0]
    fit = fit_ar(f, 3)
    np.testing.assert_allclose(fit.theta, expect, rtol=1e-10, atol=1e-12)
    assert fit.cond == pytest.approx(np.linalg.cond(H), rel=1e-10)


@pytest.mark.parametrize("freq_hz", [0.5, 3.0, 17.0])
def test_sinusoid_is_ar2(freq_hz):
    w = 2 * np.pi * freq_hz
    t = np.arange(220) * TS
    f = 40.0 * np.sin(w * t + 0.3)
    fit = fit_ar(f, 2)
    assert fit.order == 2
    # sin(a + b) + sin(a − b) = 2 cos b sin a
    np.testing.assert_allclose(fit.theta, [2 * np.cos(w * TS), -1.0], rtol=1e-8, atol=1e-9)
    assert fit.rho == pytest.approx(1.0, abs=1e-6)


def test_sinusoid_order_guard():
    """n = 3 on a pure sinusoid: H has rank 2, cond(H) is huge; λ = 1e8 lowers the order to 2."""
    w = 2 * np.pi * 3.0
    f = 40.0 * np.sin(w * np.arange(220) * TS + 0.3)
    H3, _ = hankel_lags(f, 3)
    assert np.linalg.cond(H3) > 1e10
    fit = fit_ar(f, 3, cond_max=1e8)
    assert fit.order == 2
    np.testing.assert_allclose(fit.theta, [2 * np.cos(w * TS), -1.0], rtol=1e-8, atol=1e-9)
    H2, _ = hankel_lags(f, 2)
    assert fit.cond == pytest.approx(np.linalg.cond(H2), rel=1e-8)
    assert fit.cond <= 1e8


def test_order_guard_threshold():
    """A sinusoid plus a little noise: cond(H) of order 3 is large but finite. The order is
    kept when λ is above it and lowered when λ is below it."""
    rng = np.random.default_rng(12)
    f = 40.0 * np.sin(2 * np.pi * 3.0 * np.arange(220) * TS) + 1e-3 * rng.normal(size=220)
    H3 = np.array([[f[t - 1 - l] for l in range(3)] for t in range(3, 220)])
    c3 = np.linalg.cond(H3)
    assert 1e3 < c3 < 1e12
    assert fit_ar(f, 3, cond_max=2.0 * c3).order == 3
    assert fit_ar(f, 3, cond_max=0.5 * c3).order == 2
    assert fit_ar(f, 3, cond_max=2.0 * c3).cond == pytest.approx(c3, rel=1e-8)


def test_rho_guard_rejects_explosive_fit():
    f = 3.0 * 1.1 ** np.arange(60)                 # exactly AR(1) with θ = 1.1
    free = fit_ar(f, 1)
    assert free.order == 1
    np.testing.assert_allclose(free.theta, [1.1], rtol=1e-12)
    assert free.rho == pytest.approx(1.1, rel=1e-12)
    guarded = fit_ar(f, 1, rho_max=1.0)
    assert guarded.order == 0
    assert guarded.theta.size == 0 and guarded.rho == 0.0 and guarded.cond == np.inf


def test_rho_guard_lowers_order():
    """An explosive AR(2) window (roots 1.05 e^{±0.4i}) with rho_max = 1: order 2 rejected;
    order 1 is then the least-squares AR(1) fit, accepted only if stable."""
    theta = theta_from_roots([1.05 * np.exp(0.4j), 1.05 * np.exp(-0.4j)])
    f = ar_sequence(theta, [1.0, 0.5], 100)
    assert fit_ar(f, 2).order == 2
    a = f[1:] @ f[:-1] / (f[:-1] @ f[:-1])          # least-squares AR(1) weight, by hand
    assert abs(a) < 1.0                              # (so order 1 passes the guard)
    fit = fit_ar(f, 2, rho_max=1.0)
    assert fit.order == 1
    np.testing.assert_allclose(fit.theta, [a], rtol=1e-10)
    assert fit.rho == pytest.approx(abs(a), rel=1e-12)


def test_zero_window_has_no_model():
    fit = fit_ar(np.zeros(50), 3)
    assert fit.order == 0 and fit.theta.size == 0


def test_hankel_layout():
    f = np.arange(10.0) + 1.0                      # f_t = t + 1, so every entry names its index
    for n in (1, 2, 3, 9):
        H, y = hankel_lags(f, n)
        assert H.shape == (10 - n, n) and y.shape == (10 - n,)
        for row, t in enumerate(range(n, 10)):      # (38): row t = [f_{t−1}, …, f_{t−n}], target f_t
            np.testing.assert_array_equal(H[row], [f[t - 1 - l] for l in range(n)])
            assert y[row] == f[t]
    H, y = hankel_lags(f, 3)
    np.testing.assert_array_equal(H[0], [3.0, 2.0, 1.0])
    np.testing.assert_array_equal(H[-1], [9.0, 8.0, 7.0])
    assert y[0] == 4.0 and y[-1] == 10.0


@pytest.mark.parametrize("N,n", [(3, 3), (1, 1), (0, 2)])
def test_short_window_raises(N, n):
    with pytest.raises(ValueError):
        hankel_lags(np.ones(N), n)


def test_spectral_radius_matches_roots():
    rng = np.random.default_rng(9)
    for n in range(1, 6):
        roots = random_roots(rng, n, 0.2, 1.5)
        assert spectral_radius(theta_from_roots(roots)) == pytest.approx(np.abs(roots).max(), rel=1e-8)
    assert spectral_radius(np.zeros(0)) == 0.0


def test_underdetermined_window_is_not_accepted():
    """N − n < n rows: H (2×3 here) has rank < n, so Θ is not determined (multicollinearity in
    the extreme): with a finite λ the order must drop until the system is determined."""
    f = np.random.default_rng(0).normal(size=5)
    H3, _ = hankel_lags(f, 3)
    assert np.linalg.matrix_rank(H3) < 3
    fit = fit_ar(f, 3, cond_max=1e8)
    assert fit.order == 2                          # H is 3×2: determined
    H2 = np.array([[f[t - 1 - l] for l in range(2)] for t in range(2, 5)])
    np.testing.assert_allclose(fit.theta, np.linalg.lstsq(H2, f[2:], rcond=None)[0], rtol=1e-10)
    assert fit.cond == pytest.approx(np.linalg.cond(H2), rel=1e-10)


def test_a_square_H_is_determined_and_accepted():
    """N − n = n rows: H (3×3 here) is square and regular, Θ = H⁻¹ y; the order is kept."""
    f = np.array([0.3, -1.2, 0.8, 2.0, -0.5, 1.1])
    H = np.array([[f[t - 1 - l] for l in range(3)] for t in range(3, 6)])
    fit = fit_ar(f, 3, cond_max=1e8)
    assert fit.order == 3
    np.testing.assert_allclose(fit.theta, np.linalg.solve(H, f[3:]), rtol=1e-10)
    assert fit.cond == pytest.approx(np.linalg.cond(H), rel=1e-10)
