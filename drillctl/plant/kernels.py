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

from . import laws
from .jit import njit
from .kernel_codes import DONE, EVENT, PARTIAL

__all__ = ["advance_smooth", "EVENT", "DONE", "PARTIAL", "slip_branch", "sinusoid", "reference_at", "saturate",
           "drive_work"]

#: the model's laws (:mod:`drillctl.plant.laws`), compiled as they are written there: every
#: kernel calls these, the Python classes the originals
slip_branch = njit(laws.slip_branch)
sinusoid = njit(laws.sinusoid)
reference_at = njit(laws.reference_at)
saturate = njit(laws.saturate)
drive_work = njit(laws.drive_work)


@njit
def _slip_torques(om, modes, law, noise, t, out):
    """Noise plus the slipping branch of (1) for every slipping body (as FrictionLaw.slip_branch)
    and the sinusoid a sin(ω t + phase) at time ``t`` of every driven body (mode 2, law row
    (a, ω, phase, 0, 0), as Sinusoid.torque_at); a sticking body's c_s ω already sits in the
    mode's system matrix.

    Parameters
    ----------
    om : numpy.ndarray
        Speed of each friction body [rad/s], shape (m,).
    modes : numpy.ndarray
        Mode of each friction body (0 stick, ±1 slip, 2 driven), int64, shape (m,).
    law : numpy.ndarray
        Law row of each friction body, shape (m, 5) (see :func:`advance_smooth`).
    noise : numpy.ndarray
        Friction noise of each body [N m], shape (m,).
    t : float
        Time [s].
    out : numpy.ndarray
        Where the torques go [N m], shape (m,).

    See Also
    --------
    drillctl.plant.integrator.HybridIntegrator._torques : the Python reference.
    """
    for j in range(modes.size):
        out[j] = noise[j]
        sgn = modes[j]
        if sgn == 2:
            out[j] += sinusoid(law[j, 0], law[j, 1], law[j, 2], t)
        elif sgn != 0:
            out[j] += slip_branch(law[j, 0], law[j, 1], law[j, 2], law[j, 3], om[j], sgn)


@njit
def _eps_q(x, xd0, vd, t, Q, e):
    """εᵀQε with ε = x − (xd0 + vd t); ``e`` is scratch of x's size (ε is written there).

    The zero entries of Q are skipped while ε is finite: their terms are ±0, and a sum that
    starts at +0 is never −0 (round to nearest), so adding ±0 leaves it as it is; the value is
    the full double sum's, bit for bit (Q = diag(I_8, 0) has 8 of 81 nonzero)."""
    nx = x.size
    finite = True
    for i in range(nx):
        e[i] = x[i] - reference_at(xd0[i], vd[i], t)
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


@njit
def advance_smooth(x, t, end, h, E_half, E_full, vel, modes, law, u, noise, xd0, vd, Q, iters,
                   same_step, z, xh, xf, e, w):
    """Full sub-steps of length h [s] from t [s] towards ``end`` [s] while every node stays in its mode.

    Each sub-step is :func:`_substep` (``HybridIntegrator._substep``; its one compiled copy,
    which :mod:`drillctl.plant.hybrid_kernel` takes for an event's sub-step too): input
    w(s) = [u, T(s)] with T the quadratic through the torques at s = 0, h/2, h, found by ``iters`` fixed-point passes;
    z = [x, w, w', w''] propagated by the exact exponentials E_half = e^(M h/2), E_full = e^(M h);
    Jx by Simpson's rule. ``law[j]`` = (T_C, T_B, c_v, f_T, φ_c), or (a, ω, phase, 0, 0) for a
    driven body (mode 2: a torque of time only, whose node values need no iteration).

    ``x`` advances in place; ``z`` (nx + 3(1 + m)), ``xh``, ``xf``, ``e`` (nx) and ``w`` (5, m)
    are the caller's scratch, allocated once per run (issue #38: nothing allocated per interval).
    Returns (t, ΔJ, status): DONE when ``end`` is reached; EVENT when the next sub-step has a
    node outside its mode (x, t are its start: the caller integrates and locates it); PARTIAL
    when less than h is left (the caller takes the short step). A rest within ``same_step``
    (relative) of h is the last sub-step, taken with h, ending exactly at ``end``.

    Parameters
    ----------
    x : numpy.ndarray
        Plant state [φ (rad), φ̇ (rad/s), T_D (N m)], shape (nx,); advances in place.
    t : float
        Start time [s].
    end : float
        End of the interval [s].
    h : float
        Sub-step length [s].
    E_half, E_full : numpy.ndarray
        The first nx rows of e^(M h/2) and e^(M h) of the current mode, shape (nx, nz).
    vel : numpy.ndarray
        State index of each friction body's speed, int64, shape (m,).
    modes : numpy.ndarray
        Mode of each friction body (0 stick, ±1 slip, 2 driven), int64, shape (m,).
    law : numpy.ndarray
        Law row of each friction body, shape (m, 5): (T_C [N m], T_B [N m], c_v [s/rad],
        f_T [N m s/rad], φ_c [rad/s]), or (a [N m], ω [rad/s], phase [rad], 0, 0) when driven.
    u : float
        Held input [V] (a torque drive's [N m]).
    noise : numpy.ndarray
        Held friction noise of each body [N m], shape (m,).
    xd0, vd : numpy.ndarray
        Reference x_d(0) and its rate v_d of the stage (13), shape (nx,) [state's units, per s].
    Q : numpy.ndarray
        Weight of the cost Jx (44), shape (nx, nx).
    iters : int
        Fixed-point passes of a slipping sub-step.
    same_step : float
        Relative distance to h within which a rest is taken as h.
    z, xh, xf, e : numpy.ndarray
        Scratch: z (nx + 3(1 + m)), the states at h/2 and h and ε (nx each).
    w : numpy.ndarray
        Scratch for torques and speeds at the nodes, shape (5, m).

    Returns
    -------
    t : float
        Where it stopped [s].
    dJ : float
        ∫ εᵀQε dt over the sub-steps taken.
    status : int
        DONE, EVENT or PARTIAL (:mod:`drillctl.plant.kernel_codes`).

    See Also
    --------
    drillctl.plant.integrator.HybridIntegrator.advance : the Python reference (its smooth sub-steps).
    drillctl.plant.hybrid_kernel.segment : the caller that also takes the events.
    """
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


@njit
def _outside(w, mode, phi_c):
    """Whether the speed ``w`` has left the region of ``mode`` (a driven body never does).

    Parameters
    ----------
    w : float
        The friction body's speed [rad/s].
    mode : int
        Its mode (0 stick, ±1 slip, 2 driven).
    phi_c : float
        Half-width of the sticking band [rad/s].

    Returns
    -------
    bool
        True when ``w`` is outside the mode's region.

    See Also
    --------
    drillctl.plant.integrator.HybridIntegrator._outside : the Python reference.
    """
    if mode == 2:
        return False
    if mode == 0:
        return abs(w) > phi_c
    return mode * w < phi_c


@njit
def _rows_dot(E, z, out):
    """out[i] = Σ_q E[i, q] z[q] (q in order) for the first out.size rows of E."""
    for i in range(out.size):
        acc = 0.0
        for q in range(z.size):
            acc += E[i, q] * z[q]
        out[i] = acc


@njit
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


@njit
def _substep(x, t, h, E_half, E_full, vel, modes, law, noise, u, iters, z, x_half, x_full, w):
    """HybridIntegrator._substep: one collocation sub-step of length h from t with the
    propagators of h (their first nx rows); fills z = [x, coefficients], x_half, x_full and
    returns the node that left its mode (0.5, 1.0), or 0.0 when none did. ``w`` is scratch
    (5, m).

    Parameters
    ----------
    x : numpy.ndarray
        Plant state at t, shape (nx,) (not changed).
    t : float
        Start time [s].
    h : float
        Sub-step length [s].
    E_half, E_full : numpy.ndarray
        The first nx rows of e^(M h/2) and e^(M h), shape (nx, nz).
    vel : numpy.ndarray
        State index of each friction body's speed, int64, shape (m,).
    modes : numpy.ndarray
        Mode of each friction body, int64, shape (m,).
    law : numpy.ndarray
        Law row of each friction body, shape (m, 5) (see :func:`advance_smooth`).
    noise : numpy.ndarray
        Held friction noise [N m], shape (m,).
    u : float
        Held input [V] (a torque drive's [N m]).
    iters : int
        Fixed-point passes of a slipping sub-step.
    z : numpy.ndarray
        Output: z = [x, input coefficients], shape (nx + 3(1 + m),).
    x_half, x_full : numpy.ndarray
        Output: the states at h/2 and h, shape (nx,).
    w : numpy.ndarray
        Scratch, shape (5, m).

    Returns
    -------
    float
        The node (as a fraction of h: 0.5 or 1.0) where a body left its mode; 0.0 when none did.

    See Also
    --------
    drillctl.plant.integrator.HybridIntegrator._substep : the Python reference (with ``_check``).
    """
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
