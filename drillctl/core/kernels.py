"""Compiled kernels (numba) of the two hot paths; each mirrors a slower reference kept in Python.

- :func:`ar_forecast_term` — one redesign of the adaptive controller per sample: the AR(n) fit
  (37) with the order guards of :func:`drillctl.core.ar.fit_ar` and the β-weighted forecast
  K_f F = Σ_j β_j f̂(i+j) of :class:`drillctl.core.lqr.StructuredGain`. Reference:
  ``fit_ar`` (SVD of H, ``np.roots``) + ``forecast`` (``lfilter``); and, one level further,
  ``augmented_gain`` (the plain Riccati recursion on the augmented system).
- :func:`advance_smooth` — the sub-steps of :class:`drillctl.core.integrator.HybridIntegrator`
  that stay in one friction mode: the same exponential collocation and Simpson rule as
  ``HybridIntegrator._substep``/``_simpson``, without the Python overhead. A sub-step in which
  a node leaves its mode (an event) is handed back to the Python path, which locates it.

``cache=True`` stores the machine code next to this file, so only the first start of a fresh
install pays the compilation (about 10 s on 2 CPUs); later processes load the cache.
"""
from __future__ import annotations

import math

import numpy as np
from numba import njit

from .ar import RHO_TOL
from .kernel_codes import DONE, EVENT, PARTIAL

__all__ = ["ar_fit", "ar_forecast_term", "schur_cohn_within", "advance_smooth",
           "EVENT", "DONE", "PARTIAL"]


# ---- adaptive controller --------------------------------------------------------------------

@njit(cache=True, fastmath={"reassoc"})    # lets the dot products vectorise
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


@njit(cache=True)
def schur_cohn_within(theta, order, r):
    """Whether every root of z^n − θ_1 z^(n−1) − … − θ_n lies inside |z| < r (ρ(G) < r).

    Schur–Cohn step-down on the polynomial scaled to the unit circle, a(w) = p(r w)/rⁿ:
    reflection coefficient k = a_n, then a_j ← (a_j − k a_{n−j}) / (1 − k²); stable iff every
    |k| < 1. O(n²) and no eigenvalues; the reference, ``spectral_radius``, calls ``np.roots``."""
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


@njit(cache=True)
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


@njit(cache=True)
def ar_fit(f, n, cond_max, rho_max, theta_out):
    """AR(n) least squares (37) on the window ``f`` (oldest first) with the guards of ``fit_ar``:
    the order is lowered while H is zero, cond(H) > cond_max, θ is not finite, or
    ρ(G) > rho_max. Writes θ into ``theta_out[:order]``; returns (order, cond(H)).

    Per order: Householder QR of [H y] (38) gives R and Qᵀy; the Jacobi SVD of the small n×n R
    gives cond(H) = σ_1/σ_n (the singular values of H, without forming HᵀH and squaring cond)
    and Θ = H⁺ y = V Σ⁻¹ Uᵀ (Qᵀy)."""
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


@njit(cache=True)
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


@njit(cache=True)
def ar_forecast_term(buf, l, n, cond_max, rho_max, beta, order_out, theta_out, cond_out):
    """K_f F summed over the disturbances: for each row k of ``buf`` (window of N values, newest
    last; the last ``l`` are valid) fit AR and return Σ_k Σ_j β_{k,j} f̂_k(i+j). Fills
    ``order_out[k]``, ``theta_out[k, :order]`` and ``cond_out[k]``."""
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


# ---- plant integrator -----------------------------------------------------------------------

@njit(cache=True)
def _slip_torques(om, modes, law, noise, t, out):
    """Noise plus the slipping branch of (1) for every slipping body (as FrictionLaw.slip_branch)
    and the sinusoid a sin(ω t + phase) at time ``t`` of every driven body (mode 2, law row
    (a, ω, phase, 0, 0), as Sinusoid.torque_at); a sticking body's c_s ω already sits in the
    mode's system matrix."""
    for j in range(modes.size):
        out[j] = noise[j]
        sgn = modes[j]
        if sgn == 2:
            out[j] += law[j, 0] * math.sin(law[j, 1] * t + law[j, 2])
        elif sgn != 0:
            T_C, T_B, c_v, f_T = law[j, 0], law[j, 1], law[j, 2], law[j, 3]
            w = om[j]
            out[j] += sgn * (T_C + (T_B - T_C) * math.exp(min(-c_v * (sgn * w), 700.0))) + f_T * w   # MAX_EXP_ARG


@njit(cache=True)
def _eps_q(x, xd0, vd, t, Q, e):
    """εᵀQε with ε = x − (xd0 + vd t); ``e`` is scratch of x's size (ε is written there).

    The zero entries of Q are skipped while ε is finite: their terms are ±0, and a sum that
    starts at +0 is never −0 (round to nearest), so adding ±0 leaves it as it is; the value is
    the full double sum's, bit for bit (Q = diag(I_8, 0) has 8 of 81 nonzero)."""
    nx = x.size
    finite = True
    for i in range(nx):
        e[i] = x[i] - (xd0[i] + vd[i] * t)
        if not math.isfinite(e[i]):
            finite = False
    acc = 0.0
    for i in range(nx):
        row = 0.0
        for j in range(nx):
            if finite and Q[i, j] == 0.0:
                continue
            row += Q[i, j] * e[j]
        acc += e[i] * row
    return acc


@njit(cache=True)
def advance_smooth(x, t, end, h, E_half, E_full, vel, modes, law, u, noise, xd0, vd, Q, iters,
                   same_step, z, xh, xf, e, w):
    """Full sub-steps of length h from t towards ``end`` while every node stays in its mode.

    Each sub-step is :func:`_substep` (``HybridIntegrator._substep``; its one compiled copy,
    which :mod:`drillctl.core.hybrid_kernel` takes for an event's sub-step too): input
    w(s) = [u, T(s)] with T the quadratic through the torques at s = 0, h/2, h, found by ``iters`` fixed-point passes;
    z = [x, w, w', w''] propagated by the exact exponentials E_half = e^(M h/2), E_full = e^(M h);
    Jx by Simpson's rule. ``law[j]`` = (T_C, T_B, c_v, f_T, φ_c), or (a, ω, phase, 0, 0) for a
    driven body (mode 2: a torque of time only, whose node values need no iteration).

    ``x`` advances in place; ``z`` (nx + 3(1 + m)), ``xh``, ``xf``, ``e`` (nx) and ``w`` (5, m)
    are the caller's scratch, allocated once per run (issue #38: nothing allocated per interval).
    Returns (t, ΔJ, status): DONE when ``end`` is reached; EVENT when the next sub-step has a
    node outside its mode (x, t are its start: the caller integrates and locates it); PARTIAL
    when less than h is left (the caller takes the short step). A rest within ``same_step``
    (relative) of h is the last sub-step, taken with h, ending exactly at ``end``."""
    nx = x.size
    tol = 1e-15 * max(1.0, abs(end))
    J = 0.0
    carried, q_end = False, 0.0
    while end - t > tol:
        rest = end - t
        if abs(rest - h) <= same_step * h:                  # the last sub-step (rest ≈ h)
            t_next = end
        elif rest > h:
            t_next = t + h
        else:
            return t, J, PARTIAL
        if _substep(x, t, h, E_half, E_full, vel, modes, law, noise, u, iters, z, xh, xf, w) != 0.0:
            return t, J, EVENT
        # εᵀQε at t is the last sub-step's at its end when that end is this t to the bit
        q0 = q_end if carried else _eps_q(x, xd0, vd, t, Q, e)
        q_end = _eps_q(xf, xd0, vd, t + h, Q, e)
        J += h / 6.0 * (q0 + 4.0 * _eps_q(xh, xd0, vd, t + h / 2, Q, e) + q_end)
        for i in range(nx):
            x[i] = xf[i]
        carried = t_next == t + h
        t = t_next
    return t, J, DONE


@njit(cache=True)
def _outside(w, mode, phi_c):
    """HybridIntegrator._outside."""
    if mode == 2:
        return False
    if mode == 0:
        return abs(w) > phi_c
    return mode * w < phi_c


@njit(cache=True)
def _rows_dot(E, z, out):
    """out[i] = Σ_q E[i, q] z[q] (q in order) for the first out.size rows of E."""
    for i in range(out.size):
        acc = 0.0
        for q in range(z.size):
            acc += E[i, q] * z[q]
        out[i] = acc


@njit(cache=True)
def _rows_dot2(E1, E2, z, out1, out2):
    """:func:`_rows_dot` of E1 into out1 and of E2 into out2, two rows of each at a time: four
    independent sums in flight instead of one dependent chain, each still summed in q's order
    (the same bits)."""
    n = out1.size
    nz = z.size
    for i in range(0, n - 1, 2):
        a1 = 0.0
        b1 = 0.0
        a2 = 0.0
        b2 = 0.0
        for q in range(nz):
            zq = z[q]
            a1 += E1[i, q] * zq
            b1 += E1[i + 1, q] * zq
            a2 += E2[i, q] * zq
            b2 += E2[i + 1, q] * zq
        out1[i], out1[i + 1], out2[i], out2[i + 1] = a1, b1, a2, b2
    if n % 2 == 1:
        a1 = 0.0
        a2 = 0.0
        for q in range(nz):
            a1 += E1[n - 1, q] * z[q]
            a2 += E2[n - 1, q] * z[q]
        out1[n - 1], out2[n - 1] = a1, a2


@njit(cache=True)
def _substep(x, t, h, E_half, E_full, vel, modes, law, noise, u, iters, z, x_half, x_full, w):
    """HybridIntegrator._substep: one collocation sub-step of length h from t with the
    propagators of h (their first nx rows); fills z = [x, coefficients], x_half, x_full and
    returns the node that left its mode (0.5, 1.0), or 0.0 when none did. ``w`` is scratch
    (5, m)."""
    nx = x.size
    m = modes.size
    p = 1 + m
    T0, Ta, Tb, om_h, om_f = w[0], w[1], w[2], w[3], w[4]
    for j in range(m):
        om_h[j] = x[vel[j]]
    _slip_torques(om_h, modes, law, noise, t, T0)
    driven = False
    slipping = False
    for j in range(m):
        if modes[j] == 2:
            driven = True
        elif modes[j] != 0:
            slipping = True
    if driven:
        _slip_torques(om_h, modes, law, noise, t + h / 2, Ta)
        _slip_torques(om_h, modes, law, noise, t + h, Tb)
    else:
        for j in range(m):
            Ta[j] = T0[j]
            Tb[j] = T0[j]
    for i in range(nx):
        z[i] = x[i]
    z[nx] = u
    z[nx + p] = 0.0
    z[nx + 2 * p] = 0.0
    n_it = iters if slipping else 1
    for it in range(n_it):
        for j in range(m):                                      # HybridIntegrator._quadratic
            a, b, c = T0[j], Ta[j], Tb[j]
            z[nx + 1 + j] = a
            z[nx + p + 1 + j] = (4 * b - 3 * a - c) / h
            z[nx + 2 * p + 1 + j] = 2 * (2 * (a - 2 * b + c) / (h * h))
        if not slipping or it == n_it - 1:
            break               # (the Python path computes the last pass's node torques and drops them)
        for j in range(m):                                      # ω at the nodes s = h/2, h
            r = vel[j]
            sh = 0.0
            sf = 0.0
            for q in range(z.size):
                sh += E_half[r, q] * z[q]
                sf += E_full[r, q] * z[q]
            om_h[j] = sh
            om_f[j] = sf
        _slip_torques(om_h, modes, law, noise, t + h / 2, Ta)
        _slip_torques(om_f, modes, law, noise, t + h, Tb)
    _rows_dot2(E_half, E_full, z, x_half, x_full)
    for node in range(2):                                       # HybridIntegrator._check
        xs = x_half if node == 0 else x_full
        for j in range(m):
            if _outside(xs[vel[j]], modes[j], law[j, 4]):
                return 0.5 if node == 0 else 1.0
    return 0.0
