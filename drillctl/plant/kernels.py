"""The compiled sub-steps of the hybrid integrator (numba).

- :func:`advance_smooth` — the sub-steps of :class:`drillctl.plant.integrator.HybridIntegrator`
  that stay in one friction mode: the same exponential collocation and Simpson rule as
  ``HybridIntegrator._substep``/``_simpson``, without the Python overhead. A sub-step in which
  a node leaves its mode (an event) is handed back to the caller, which locates it
  (:mod:`drillctl.plant.hybrid_kernel`).

See Also
--------
drillctl.plant.integrator.HybridIntegrator : the numpy/scipy reference (``fast=False``).

``cache=True``: see :mod:`drillctl.plant.jit` for where the machine code is stored.
"""
from __future__ import annotations

import math

import numpy as np

from .jit import njit
from .kernel_codes import DONE, EVENT, PARTIAL

__all__ = ["advance_smooth", "EVENT", "DONE", "PARTIAL"]

@njit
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


@njit
def _eps_q(x, xd0, vd, t, Q, e):
    """εᵀQε with ε = x − (xd0 + vd t); ``e`` is scratch of x's size (ε is written there)."""
    nx = x.size
    for i in range(nx):
        e[i] = x[i] - (xd0[i] + vd[i] * t)
    acc = 0.0
    for i in range(nx):
        row = 0.0
        for j in range(nx):
            row += Q[i, j] * e[j]
        acc += e[i] * row
    return acc


@njit
def advance_smooth(x, t, end, h, E_half, E_full, vel, modes, law, u, noise, xd0, vd, Q, iters,
                   same_step):
    """Full sub-steps of length h from t towards ``end`` while every node stays in its mode.

    Each sub-step is :func:`_substep` (``HybridIntegrator._substep``; its one compiled copy,
    which :mod:`drillctl.plant.hybrid_kernel` takes for an event's sub-step too): input
    w(s) = [u, T(s)] with T the quadratic through the torques at s = 0, h/2, h, found by ``iters`` fixed-point passes;
    z = [x, w, w', w''] propagated by the exact exponentials E_half = e^(M h/2), E_full = e^(M h);
    Jx by Simpson's rule. ``law[j]`` = (T_C, T_B, c_v, f_T, φ_c), or (a, ω, phase, 0, 0) for a
    driven body (mode 2: a torque of time only, whose node values need no iteration).

    Returns (x, t, ΔJ, status): DONE when ``end`` is reached; EVENT when the next sub-step has a
    node outside its mode (x, t are its start: the caller integrates and locates it); PARTIAL
    when less than h is left (the caller takes the short step). A rest within ``same_step``
    (relative) of h is the last sub-step, taken with h, ending exactly at ``end``."""
    nx = x.size
    tol = 1e-15 * max(1.0, abs(end))
    x = x.copy()
    z = np.zeros(nx + 3 * (1 + modes.size))
    xh = np.empty(nx)
    xf = np.empty(nx)
    e = np.empty(nx)
    w = np.empty((5, modes.size))
    J = 0.0
    while end - t > tol:
        rest = end - t
        if abs(rest - h) <= same_step * h:                  # the last sub-step (rest ≈ h)
            t_next = end
        elif rest > h:
            t_next = t + h
        else:
            return x, t, J, PARTIAL
        if _substep(x, t, h, E_half, E_full, vel, modes, law, noise, u, iters, z, xh, xf, w) != 0.0:
            return x, t, J, EVENT
        J += h / 6.0 * (_eps_q(x, xd0, vd, t, Q, e) + 4.0 * _eps_q(xh, xd0, vd, t + h / 2, Q, e)
                        + _eps_q(xf, xd0, vd, t + h, Q, e))
        for i in range(nx):
            x[i] = xf[i]
        t = t_next
    return x, t, J, DONE


@njit
def _outside(w, mode, phi_c):
    """HybridIntegrator._outside."""
    if mode == 2:
        return False
    if mode == 0:
        return abs(w) > phi_c
    return mode * w < phi_c


@njit
def _rows_dot(E, z, out):
    for i in range(out.size):
        acc = 0.0
        for q in range(z.size):
            acc += E[i, q] * z[q]
        out[i] = acc


@njit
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
    for _ in range(n_it):
        for j in range(m):                                      # HybridIntegrator._quadratic
            a, b, c = T0[j], Ta[j], Tb[j]
            z[nx + 1 + j] = a
            z[nx + p + 1 + j] = (4 * b - 3 * a - c) / h
            z[nx + 2 * p + 1 + j] = 2 * (2 * (a - 2 * b + c) / (h * h))
        if not slipping:
            break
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
    _rows_dot(E_half, z, x_half)
    _rows_dot(E_full, z, x_full)
    for node in range(2):                                       # HybridIntegrator._check
        xs = x_half if node == 0 else x_full
        for j in range(m):
            if _outside(xs[vel[j]], modes[j], law[j, 4]):
                return 0.5 if node == 0 else 1.0
    return 0.0
