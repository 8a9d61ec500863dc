"""The adaptive controller's compiled redesign (numba): one call per sample fits AR(n) to each
disturbance's window and returns the β-weighted forecast term.

- :func:`ar_forecast_term` — the AR(n) fit (37) with the order guards of
  :func:`drillctl.control.ar.fit_ar` and the β-weighted forecast K_f F = Σ_j β_j f̂(i+j) of
  :class:`drillctl.control.lqr.StructuredGain`.

See Also
--------
drillctl.control.ar.fit_ar : the numpy reference of the fit (SVD of H, ``np.roots``).
drillctl.control.lqr.forecast : the reference of the forecast (``lfilter``); one level further,
    ``augmented_gain`` (the plain Riccati recursion on the augmented system).

``cache=True``: see :mod:`drillctl.plant.jit` for where the machine code is stored.
"""
from __future__ import annotations

import math

import numpy as np

from ..plant.jit import njit
from .ar import RHO_TOL

__all__ = ["ar_fit", "ar_forecast_term", "schur_cohn_within"]

@njit(fastmath={"reassoc"})    # lets the dot products vectorise
def _householder_r(At):
    """Householder QR of the k×m matrix Aᵀ (rows of ``At`` are the columns of A), in place.

    On return the upper triangle of ``At[:, :k]`` read as R[j, c] = At[c, j] (c ≥ j)
    holds R of A = Q R; only that triangle is meaningful."""
    k, m = At.shape
    for j in range(k):
        s = 0.0
        for i in range(j, m):
            s += At[j, i] * At[j, i]
        nrm = math.sqrt(s)
        if nrm == 0.0:
            continue
        a0 = At[j, j]
        alpha = -nrm if a0 >= 0.0 else nrm                  # reflect away from a0 (no cancellation)
        v0 = a0 - alpha
        vtv = 2.0 * nrm * (nrm + abs(a0))                   # vᵀv, v = [v0, A[j+1:, j]]
        for c in range(j + 1, k):
            d = v0 * At[c, j]
            for i in range(j + 1, m):
                d += At[j, i] * At[c, i]
            g = 2.0 * d / vtv                               # (I − 2 v vᵀ / vᵀv) a_c
            At[c, j] -= g * v0
            for i in range(j + 1, m):
                At[c, i] -= g * At[j, i]
        At[j, j] = alpha


@njit
def schur_cohn_within(theta, order, r):
    """Whether every root of z^n − θ_1 z^(n−1) − … − θ_n lies inside |z| < r (ρ(G) < r).

    Schur–Cohn step-down on the polynomial scaled to the unit circle, a(w) = p(r w)/rⁿ:
    reflection coefficient k = a_n, then a_j ← (a_j − k a_{n−j}) / (1 − k²); stable iff every
    |k| < 1. O(n²) and no eigenvalues; the reference, ``spectral_radius``, calls ``np.roots``.

    Parameters
    ----------
    theta : numpy.ndarray
        AR weights θ_1..θ_n (at least ``order`` of them).
    order : int
        n, the weights of ``theta`` used; 0: no polynomial (within).
    r : float
        The radius [-]; ∞: always within.

    Returns
    -------
    bool
        Whether ρ(G) < r.

    See Also
    --------
    drillctl.control.ar.spectral_radius : the numpy reference (``np.roots``) of ρ(G).
    """
    if order == 0 or math.isinf(r):
        return True
    a = np.empty(order + 1)
    a[0] = 1.0
    scale = 1.0
    for l in range(1, order + 1):
        scale *= r
        a[l] = -theta[l - 1] / scale
    for deg in range(order, 0, -1):
        k = a[deg]
        if not abs(k) < 1.0:
            return False
        den = 1.0 - k * k
        b = np.empty(deg)
        for j in range(deg):
            b[j] = (a[j] - k * a[deg - j]) / den
        for j in range(deg):
            a[j] = b[j]
    return True


@njit
def _jacobi_svd(R, V):
    """One-sided (Hestenes) Jacobi SVD of the small square R, in place: on return the columns
    of R are σ_i u_i and V holds the right singular vectors (R_in = R_out Vᵀ). Plane rotations
    orthogonalise each pair of columns until all are orthogonal; the singular values come out
    to high relative accuracy, and no LAPACK call (or BLAS thread) is involved."""
    n = R.shape[0]
    for i in range(n):
        for j in range(n):
            V[i, j] = 1.0 if i == j else 0.0
    for _ in range(60):
        rotated = False
        for p in range(n - 1):
            for q in range(p + 1, n):
                a = 0.0
                b = 0.0
                g = 0.0
                for i in range(n):
                    a += R[i, p] * R[i, p]
                    b += R[i, q] * R[i, q]
                    g += R[i, p] * R[i, q]
                if abs(g) <= 1e-15 * math.sqrt(a * b) or g == 0.0:
                    continue
                rotated = True
                zeta = (b - a) / (2.0 * g)
                t = (1.0 if zeta >= 0.0 else -1.0) / (abs(zeta) + math.sqrt(1.0 + zeta * zeta))
                c = 1.0 / math.sqrt(1.0 + t * t)
                s = c * t
                for i in range(n):
                    rp, rq = R[i, p], R[i, q]
                    R[i, p] = c * rp - s * rq
                    R[i, q] = s * rp + c * rq
                    vp, vq = V[i, p], V[i, q]
                    V[i, p] = c * vp - s * vq
                    V[i, q] = s * vp + c * vq
        if not rotated:
            break


@njit
def ar_fit(f, n, cond_max, rho_max, theta_out):
    """AR(n) least squares (37) on the window ``f`` (oldest first) with the guards of ``fit_ar``:
    the order is lowered while H is zero, cond(H) > cond_max, θ is not finite, or
    ρ(G) > rho_max. Writes θ into ``theta_out[:order]``; returns (order, cond(H)).

    Per order: Householder QR of [H y] (38) gives R and Qᵀy; the Jacobi SVD of the small n×n R
    gives cond(H) = σ_1/σ_n (the singular values of H, without forming HᵀH and squaring cond)
    and Θ = H⁺ y = V Σ⁻¹ Uᵀ (Qᵀy).

    Parameters
    ----------
    f : numpy.ndarray
        The window of the disturbance, oldest first [N m].
    n : int
        Requested AR order.
    cond_max : float
        Largest condition number of H accepted (λ).
    rho_max : float
        Largest spectral radius of G accepted (with ``RHO_TOL`` of slack, as ``fit_ar``).
    theta_out : numpy.ndarray
        θ_1..θ_order, written into its first ``order`` entries, shape (≥ n,).

    Returns
    -------
    order : int
        The order used; 0: no forecast (a zero or non-finite window, or no order passed).
    cond : float
        cond(H) of that order; ∞ when none passed or the window is zero, NaN when it is not finite.

    See Also
    --------
    drillctl.control.ar.fit_ar : the numpy reference of the fit (SVD of H).
    """
    N = f.size
    fmax = 0.0
    for i in range(N):
        a = abs(f[i])
        if not math.isfinite(a):
            return 0, np.nan                                # (fit_ar raises: the SVD fails)
        if a > fmax:
            fmax = a
    if fmax == 0.0:
        return 0, np.inf
    scale = math.ldexp(1.0, -math.frexp(fmax)[1])          # a power of 2 near 1/max|f|: exact
    for order in range(n, 0, -1):
        if N < order + 1:
            continue
        m = N - order
        if m < order:           # fewer equations than weights: H is rank-deficient, Θ not determined
            continue            # (and R below would need rows that At does not have)
        # rows of [H y]ᵀ, H[t, l] = f[order−1−l+t], y[t] = f[order+t]  (38); the scaling changes
        # neither θ nor cond(H) and keeps the sums of squares away from over/underflow
        At = np.empty((order + 1, m))
        for l in range(order + 1):
            off = order - 1 - l if l < order else order
            for t in range(m):
                At[l, t] = f[off + t] * scale
        _householder_r(At)
        R = np.zeros((order, order))
        qty = np.empty(order)
        for j in range(order):
            for c in range(j, order):
                R[j, c] = At[c, j]
            qty[j] = At[order, j]
        # R = W Vᵀ with orthogonal columns w_i = σ_i u_i: cond(H) = σ_max/σ_min and
        # Θ = H⁺ y = V Σ⁻¹ Uᵀ (Qᵀy) = V (Wᵀ Qᵀy / σ²)   (37)
        V = np.empty((order, order))
        _jacobi_svd(R, V)
        sig2 = np.empty(order)
        for q in range(order):
            acc = 0.0
            for i in range(order):
                acc += R[i, q] * R[i, q]
            sig2[q] = acc
        s_max = math.sqrt(sig2.max())
        s_min = math.sqrt(sig2.min())
        if s_max == 0.0:
            continue
        if s_min == 0.0:                                    # rank-deficient: Θ not determined
            continue                                        # (whatever cond_max, as fit_ar)
        cond = s_max / s_min
        if cond > cond_max:
            continue
        for l in range(order):
            theta_out[l] = 0.0
        for q in range(order):
            wq = 0.0
            for i in range(order):
                wq += R[i, q] * qty[i]
            coef = wq / sig2[q]
            for l in range(order):
                theta_out[l] += V[l, q] * coef
        finite = True
        for l in range(order):
            if not math.isfinite(theta_out[l]):
                finite = False
        if not finite:
            continue
        r_accept = rho_max * (1.0 + RHO_TOL)                # the same slack as fit_ar
        if order == 1:
            if abs(theta_out[0]) > r_accept:                # ρ(G) = |θ_1|
                continue
        elif not schur_cohn_within(theta_out, order, r_accept):
            continue
        return order, cond
    return 0, np.inf


@njit
def _forecast_dot(f, order, theta, beta):
    """Σ_{j<S} β_j f̂(i+j): the AR forecast f̂(i+j) = Σ_l θ_l f̂(i+j−l) from the last ``order``
    values of ``f`` (36), weighted by β (the K_f F of (34) without forming G^j)."""
    S = beta.size
    if order == 0:
        return beta[0] * f[f.size - 1]                      # f̂ = [f_i, 0, 0, …]
    g = np.empty(order + S - 1)
    N = f.size
    for l in range(order):
        g[l] = f[N - order + l]                             # oldest … f_i
    acc = beta[0] * g[order - 1]
    for j in range(1, S):
        v = 0.0
        for l in range(1, order + 1):
            v += theta[l - 1] * g[order - 1 + j - l]
        g[order - 1 + j] = v
        acc += beta[j] * v
    return acc


@njit
def ar_forecast_term(buf, l, n, cond_max, rho_max, beta, order_out, theta_out, cond_out):
    """K_f F summed over the disturbances: for each row k of ``buf`` (window of N values, newest
    last; the last ``l`` are valid) fit AR and return Σ_k Σ_j β_{k,j} f̂_k(i+j). Fills
    ``order_out[k]``, ``theta_out[k, :order]`` and ``cond_out[k]``.

    Parameters
    ----------
    buf : numpy.ndarray
        The windows of the m disturbances, newest last [N m], shape (m, N).
    l : int
        The valid values at the end of each row [samples], 1 ≤ l ≤ N.
    n : int
        Requested AR order.
    cond_max, rho_max : float
        The bounds of :func:`ar_fit` on cond(H) and ρ(G).
    beta : numpy.ndarray
        β_{k,j} of (34), shape (m, S).
    order_out, theta_out, cond_out : numpy.ndarray
        Each disturbance's fit, written: order (int64, shape (m,)), θ (m, n) with zeros past the
        order, cond(H) (m,).

    Returns
    -------
    float
        Σ_k Σ_j β_{k,j} f̂_k(i+j), the K_f F of (34) [V, or N m on a torque drive].

    See Also
    --------
    drillctl.control.lqr.forecast : the reference of the forecast (``lfilter``); one level further,
        ``augmented_gain`` (the plain Riccati recursion on the augmented system).
    ar_fit : the fit of each row.
    """
    m, N = buf.shape
    total = 0.0
    for k in range(m):
        window = buf[k, N - l:]
        order, cond = ar_fit(window, n, cond_max, rho_max, theta_out[k])
        for q in range(order, theta_out.shape[1]):
            theta_out[k, q] = 0.0
        order_out[k] = order
        cond_out[k] = cond
        total += _forecast_dot(window, order, theta_out[k], beta[k])
    return total
