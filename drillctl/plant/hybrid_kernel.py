"""One sampling interval of :meth:`drillctl.plant.integrator.HybridIntegrator.advance_sample`,
events included, compiled (numba), for :mod:`drillctl.sim.loop_kernel` (issue #38).

:func:`drillctl.plant.kernels.advance_smooth` takes the sub-steps that stay in one friction mode;
where a node leaves its mode it stops, and the Python path (``HybridIntegrator.advance``) takes
the sub-step, locates the crossing by regula falsi on the exact solution (``_locate``, a matrix
exponential per trial) and goes on in the new mode. Here the same steps are compiled, line by
line in the order of the Python path:

- :func:`interval` is ``advance_sample``: the interval split where a stage starts
  (``StageTable.segments``), each segment integrated by :func:`segment` (``advance``);
- :func:`drillctl.plant.kernels._substep` is ``_substep`` (the collocation sub-step and ``_check``;
  one definition, which :func:`~drillctl.plant.kernels.advance_smooth` takes too), :func:`_locate`
  is ``_locate`` with :func:`_illinois` (``_illinois``), :func:`_simpson` is ``_simpson``;
- :func:`expm` replaces ``scipy.linalg.expm`` where the Python path computes an exponential
  on the way (the crossing's τ, a short sub-step, a sub-step other than h): Padé 13 with
  scaling and squaring (Higham, SIAM J. Matrix Anal. Appl. 26, 2005), the lower degrees for
  small norms. It differs from scipy's by rounding (~1e-16 of the norm), so the compiled path
  equals the Python path to rounding, not bit for bit; the exponentials of the nominal
  sub-step h, which every smooth sub-step uses, are scipy's, computed once per friction mode
  and handed in (``E_half``, ``E_full``). :func:`expm_into` computes it on a workspace;
- nothing is allocated per interval (but ``np.linalg.solve``'s copies in an exponential): the
  buffers are one :data:`Work`, made once per run by :func:`scratch` and passed down.

A friction mode set is coded as Σ_j (mode_j + 1)·3^j (:func:`mode_code`; a driven body, mode 2,
counts as 0); the tables are indexed [stage, code].
"""
from __future__ import annotations

import math
from collections import namedtuple

import numpy as np

from .jit import njit
from .kernel_codes import DONE
from .kernels import _eps_q, _outside, _rows_dot, _substep, advance_smooth

__all__ = ["expm", "expm_into", "mode_code", "scratch", "Work", "segment", "interval", "INTERVAL_OK",
           "INTERVAL_FAILED"]

#: :func:`interval` integrated the interval; or it met more than ``max_events`` mode changes
#: (the state is left as it was: the Python path raises IntegrationError there)
INTERVAL_OK, INTERVAL_FAILED = 0, 1

_B3 = (120.0, 60.0, 12.0, 1.0)
_B5 = (30240.0, 15120.0, 3360.0, 420.0, 30.0, 1.0)
_B7 = (17297280.0, 8648640.0, 1995840.0, 277200.0, 25200.0, 1512.0, 56.0, 1.0)
_B9 = (17643225600.0, 8821612800.0, 2075673600.0, 302702400.0, 30270240.0, 2162160.0, 110880.0,
       3960.0, 90.0, 1.0)
_B13 = (64764752532480000.0, 32382376266240000.0, 7771770303897600.0, 1187353796428800.0,
        129060195264000.0, 10559470521600.0, 670442572800.0, 33522128640.0, 1323241920.0,
        40840800.0, 960960.0, 16380.0, 182.0, 1.0)
_THETA = (1.495585217958292e-2, 2.539398330063230e-1, 9.504178996162932e-1, 2.097847961257068e0,
          5.371920351148152e0)


@njit
def _norm1(A):
    """The 1-norm (largest column sum) of A."""
    nrm = 0.0
    for j in range(A.shape[1]):
        s = 0.0
        for i in range(A.shape[0]):
            s += abs(A[i, j])
        if s > nrm:
            nrm = s
    return nrm


@njit
def _comb(out, base, coefs, mats, c_eye):
    """out = base + Σ_k coefs[k]·mats[k] + c_eye·I, element by element and left to right, as
    numpy evaluates the expression written out; ``base`` or ``c_eye`` None: no such term."""
    n = out.shape[0]
    for i in range(n):
        for j in range(n):
            if base is None:
                acc = coefs[0] * mats[0][i, j]
                k0 = 1
            else:
                acc = base[i, j]
                k0 = 0
            for k in range(k0, len(mats)):
                acc = acc + coefs[k] * mats[k][i, j]
            if c_eye is not None:
                acc = acc + c_eye * (1.0 if i == j else 0.0)
            out[i, j] = acc


@njit
def _pade_solve(V, U, out, P, S):
    """out = (V − U)⁻¹ (V + U), by LAPACK's gesv as ``np.linalg.solve``; P, S are scratch."""
    n = V.shape[0]
    for i in range(n):
        for j in range(n):
            P[i, j] = V[i, j] - U[i, j]
            S[i, j] = V[i, j] + U[i, j]
    out[:, :] = np.linalg.solve(P, S)


@njit
def expm(A):
    """e^A of the square ``A`` (:func:`expm_into` on a workspace of its own).

    Parameters
    ----------
    A : numpy.ndarray
        Square matrix, shape (n, n).

    Returns
    -------
    numpy.ndarray
        e^A, shape (n, n).

    See Also
    --------
    drillctl.plant.chain.expm : the Python path's exponential (scipy.linalg.expm), equal to rounding.
    """
    n = A.shape[0]
    out = np.empty((n, n))
    expm_into(np.ascontiguousarray(A), out, np.empty((_WS, n, n)))
    return out


#: the n×n matrices :func:`expm_into` works in
_WS = 9


@njit
def expm_into(A, out, ws):
    """e^A of the square ``A`` into ``out``: a Padé approximant of degree 3, 5, 7, 9 or 13 with
    scaling and squaring, the degree and the scaling chosen from d_k = ‖A^k‖₁^(1/k) rather than
    ‖A‖₁ (Al-Mohy & Higham, SIAM J. Matrix Anal. Appl. 31, 2009, Algorithm 5.1, without the ℓ
    correction; the powers' norms computed, not estimated): a stiff mode matrix is not
    over-scaled. ``ws`` (_WS, n, n) is scratch, so that nothing is allocated but the solve's own
    copies; every product and sum is the one numpy's expression of it computes, in its order.

    Parameters
    ----------
    A : numpy.ndarray
        Square matrix, C-contiguous, shape (n, n).
    out : numpy.ndarray
        Where e^A goes, shape (n, n).
    ws : numpy.ndarray
        Scratch, shape (_WS, n, n).
    """
    A2, A4, A6, A8, As, T, U, V, R = ws[0], ws[1], ws[2], ws[3], ws[4], ws[5], ws[6], ws[7], ws[8]
    np.dot(A, A, A2)
    np.dot(A2, A2, A4)
    np.dot(A4, A2, A6)
    d4 = _norm1(A4) ** 0.25
    d6 = _norm1(A6) ** (1.0 / 6.0)
    eta1 = max(d4, d6)
    if eta1 <= _THETA[0]:
        _comb(T, None, (_B3[3],), (A2,), _B3[1])
        np.dot(A, T, U)
        _comb(V, None, (_B3[2],), (A2,), _B3[0])
        _pade_solve(V, U, out, T, R)
        return
    if eta1 <= _THETA[1]:
        _comb(T, None, (_B5[5], _B5[3]), (A4, A2), _B5[1])
        np.dot(A, T, U)
        _comb(V, None, (_B5[4], _B5[2]), (A4, A2), _B5[0])
        _pade_solve(V, U, out, T, R)
        return
    np.dot(A4, A4, A8)
    d8 = _norm1(A8) ** 0.125
    eta3 = max(d6, d8)
    if eta3 <= _THETA[2]:
        _comb(T, None, (_B7[7], _B7[5], _B7[3]), (A6, A4, A2), _B7[1])
        np.dot(A, T, U)
        _comb(V, None, (_B7[6], _B7[4], _B7[2]), (A6, A4, A2), _B7[0])
        _pade_solve(V, U, out, T, R)
        return
    if eta3 <= _THETA[3]:
        _comb(T, None, (_B9[9], _B9[7], _B9[5], _B9[3]), (A8, A6, A4, A2), _B9[1])
        np.dot(A, T, U)
        _comb(V, None, (_B9[8], _B9[6], _B9[4], _B9[2]), (A8, A6, A4, A2), _B9[0])
        _pade_solve(V, U, out, T, R)
        return
    np.dot(A4, A6, T)
    d10 = _norm1(T) ** 0.1
    eta5 = min(eta3, max(d8, d10))
    s = 0
    if eta5 > _THETA[4]:
        s = max(0, int(math.ceil(math.log2(eta5 / _THETA[4]))))
    As[:, :] = A
    if s > 0:                                                   # exact: powers of 2
        As *= math.ldexp(1.0, -s)
        A2 *= math.ldexp(1.0, -2 * s)
        A4 *= math.ldexp(1.0, -4 * s)
        A6 *= math.ldexp(1.0, -6 * s)
    # U = As (A6 (b13 A6 + b11 A4 + b9 A2) + b7 A6 + b5 A4 + b3 A2 + b1 I)
    _comb(T, None, (_B13[13], _B13[11], _B13[9]), (A6, A4, A2), None)
    np.dot(A6, T, A8)
    _comb(T, A8, (_B13[7], _B13[5], _B13[3]), (A6, A4, A2), _B13[1])
    np.dot(As, T, U)
    # V = A6 (b12 A6 + b10 A4 + b8 A2) + b6 A6 + b4 A4 + b2 A2 + b0 I
    _comb(T, None, (_B13[12], _B13[10], _B13[8]), (A6, A4, A2), None)
    np.dot(A6, T, A8)
    _comb(V, A8, (_B13[6], _B13[4], _B13[2]), (A6, A4, A2), _B13[0])
    _pade_solve(V, U, out, T, R)
    for _ in range(s):
        np.dot(out, out, R)
        out[:, :] = R


@njit
def mode_code(modes):
    """Σ_j (mode_j + 1)·3^j; a driven body (mode 2) counts as 0 (its mode never changes).

    Parameters
    ----------
    modes : numpy.ndarray
        Mode of each friction body (0 stick, ±1 slip, 2 driven), int64, shape (m,).

    Returns
    -------
    int
        The mode set's code, the column of the mode tables.
    """
    c = 0
    p = 1
    for j in range(modes.size):
        if modes[j] != 2:
            c += (modes[j] + 1) * p
        p *= 3
    return c


@njit
def _stage_at(passed_at, t):
    """StageTable.at's index: how many stage starts t has passed (bisect_right).

    See Also
    --------
    drillctl.plant.stages.StageTable.at : the Python lookup (``bisect_right``).
    """
    i = 0
    while i < passed_at.size and passed_at[i] <= t:
        i += 1
    return i


@njit
def _simpson(xa, xm, xb, t, h, xd0, vd, Q, e):
    """HybridIntegrator._simpson: ∫ εᵀQε over [t, t + h] by Simpson's rule.

    Parameters
    ----------
    xa, xm, xb : numpy.ndarray
        States at t, t + h/2 and t + h, shape (nx,).
    t : float
        Start time [s].
    h : float
        Step length [s].
    xd0, vd : numpy.ndarray
        Reference x_d(0) and its rate v_d of the stage (13), shape (nx,).
    Q : numpy.ndarray
        Weight of the cost Jx (44), shape (nx, nx).
    e : numpy.ndarray
        Scratch, shape (nx,).

    Returns
    -------
    float
        The integral.

    See Also
    --------
    drillctl.plant.integrator.HybridIntegrator._simpson : the Python reference.
    """
    return h / 6.0 * (_eps_q(xa, xd0, vd, t, Q, e) + 4.0 * _eps_q(xm, xd0, vd, t + h / 2, Q, e)
                      + _eps_q(xb, xd0, vd, t + h, Q, e))


Work = namedtuple("Work", ["x", "modes", "z", "x_half", "x_full", "e", "w", "xs", "x_hi", "x_b", "E_half_h",
                           "E_full_h", "E_half_s", "E_full_s", "A", "E", "ws"])
Work.__doc__ = """The scratch of :func:`interval` and :func:`segment`, allocated once per run by
:func:`scratch` (issue #38: nothing is allocated per sampling interval). nx states, m frictions,
nz = nx + 3(1 + m).

Attributes
----------
x, modes : numpy.ndarray
    The interval's copies of the state (nx,) and of the modes (m,), int64.
z : numpy.ndarray
    The sub-step's z = [x, coefficients], shape (nz,).
x_half, x_full, e : numpy.ndarray
    Its states at the nodes h/2, h and ε, shape (nx,) each.
w : numpy.ndarray
    Torques [N m] and speeds [rad/s] at the nodes, shape (5, m).
xs, x_hi, x_b : numpy.ndarray
    The crossing's trial state and the states at its bracket, shape (nx,) each.
E_half_h, E_full_h, E_half_s, E_full_s : numpy.ndarray
    The first nx rows of the propagators of a non-nominal h and of a short sub-step, (nx, nz).
A, E : numpy.ndarray
    M_z τ and its exponential, shape (nz, nz).
ws : numpy.ndarray
    :func:`expm_into`'s workspace, shape (_WS, nz, nz).
"""


@njit
def scratch(nx, m):
    """The :data:`Work` of a plant with nx states and m frictions (z has nx + 3(1 + m) entries).

    Parameters
    ----------
    nx : int
        Number of plant states.
    m : int
        Number of friction torques.

    Returns
    -------
    Work
        Fresh (uninitialised) buffers.
    """
    nz = nx + 3 * (1 + m)
    return Work(np.empty(nx), np.empty(m, dtype=np.int64), np.empty(nz), np.empty(nx), np.empty(nx),
                np.empty(nx), np.empty((5, m)), np.empty(nx), np.empty(nx), np.empty(nx), np.empty((nx, nz)),
                np.empty((nx, nz)), np.empty((nx, nz)), np.empty((nx, nz)), np.empty((nz, nz)), np.empty((nz, nz)),
                np.empty((_WS, nz, nz)))


@njit
def _expm_of(Mz, tau, wk):
    """expm(Mz τ) into ``wk.E``."""
    A = wk.A
    for i in range(A.shape[0]):
        for j in range(A.shape[1]):
            A[i, j] = Mz[i, j] * tau
    expm_into(A, wk.E, wk.ws)
    return wk.E


@njit
def _state_at(Mz, z0, tau, nx, out, wk):
    """(expm(Mz τ) z0)[:nx] into ``out``: the state τ into the sub-step."""
    _rows_dot(_expm_of(Mz, tau, wk), z0, out[:nx])


@njit
def _crossing(Mz, z0, s, vi, mode, sgn, phi_c, wk):
    """The function _locate hands _illinois: > 0 on the new side of the boundary (the state at
    s is left in ``wk.xs``)."""
    xs = wk.xs
    _state_at(Mz, z0, s, xs.size, xs, wk)
    if mode == 0:
        return sgn * xs[vi] - phi_c
    return phi_c - mode * xs[vi]


@njit
def _side(w, mode, sgn, phi_c):
    """_crossing's value at a state whose friction speed is w."""
    if mode == 0:
        return sgn * w - phi_c
    return phi_c - mode * w


@njit
def _illinois(Mz, z0, vi, mode, sgn, phi_c, hi, wk):
    """integrator._illinois on :func:`_crossing` over [0, hi] (tol 1e-14, at most 100
    iterations); the state at the returned τ goes into ``wk.x_b``. The ends' states are not
    computed again: at 0 it is z0's (e^0 = I exactly), at hi ``wk.x_hi``.

    Parameters
    ----------
    Mz : numpy.ndarray
        The mode's augmented matrix M_z, shape (nz, nz).
    z0 : numpy.ndarray
        z = [x, coefficients] at the sub-step's start, shape (nz,).
    vi : int
        State index of the crossing body's speed.
    mode : int
        Its mode (0 stick, ±1 slip).
    sgn : float
        Side it leaves the band to (±1; used when sticking).
    phi_c : float
        Half-width of the sticking band [rad/s].
    hi : float
        Right end of the bracket [s].
    wk : Work
        The run's scratch.

    Returns
    -------
    float
        τ [s], on the new side of the boundary.

    See Also
    --------
    drillctl.plant.integrator._illinois : the Python reference.
    """
    x_b = wk.x_b
    nx = x_b.size
    tol = 1e-14
    a, b = 0.0, hi
    fa = _side(z0[vi], mode, sgn, phi_c)
    fb = _side(wk.x_hi[vi], mode, sgn, phi_c)
    x_b[:] = wk.x_hi
    if fb <= 0:
        return b
    if fa > 0:
        x_b[:] = z0[:nx]
        return a
    side = 0
    for _ in range(100):
        if b - a <= tol * max(abs(b), 1e-12) + 1e-18:
            break
        c = b - fb * (b - a) / (fb - fa)
        if not a < c < b:
            c = 0.5 * (a + b)
        fc = _crossing(Mz, z0, c, vi, mode, sgn, phi_c, wk)
        if fc > 0:
            b, fb = c, fc
            x_b[:] = wk.xs
            if side == 1:
                fa *= 0.5
            side = 1
        else:
            a, fa = c, fc
            if side == -1:
                fb *= 0.5
            side = -1
    return b


@njit
def _locate(x, h, modes, law, vel, Mz, z0, node_frac, x_tau, wk):
    """HybridIntegrator._locate: the earliest crossing in (0, node·h]: (τ, friction, new mode),
    and the state at τ in ``x_tau``.

    Parameters
    ----------
    x : numpy.ndarray
        State at the sub-step's start, shape (nx,).
    h : float
        Sub-step length [s].
    modes : numpy.ndarray
        Mode of each friction body, int64, shape (m,).
    law : numpy.ndarray
        Law row of each friction body, shape (m, 5) (see :func:`~drillctl.plant.kernels.advance_smooth`).
    vel : numpy.ndarray
        State index of each friction body's speed, int64, shape (m,).
    Mz : numpy.ndarray
        The mode's augmented matrix M_z, shape (nz, nz).
    z0 : numpy.ndarray
        z = [x, coefficients] of the sub-step, shape (nz,).
    node_frac : float
        The node (fraction of h: 0.5 or 1.0) where a body was found outside its mode.
    x_tau : numpy.ndarray
        Output: the state at τ, shape (nx,).
    wk : Work
        The run's scratch.

    Returns
    -------
    tau : float
        Time of the crossing into the sub-step [s].
    j : int
        The friction that changes mode.
    new_mode : int
        Its new mode.

    See Also
    --------
    drillctl.plant.integrator.HybridIntegrator._locate : the Python reference.
    """
    nx = x.size
    m = modes.size
    hi = node_frac * h
    x_hi = wk.x_hi
    _state_at(Mz, z0, hi, nx, x_hi, wk)
    found = False
    best_tau, best_j, best_mode = hi, 0, 0
    for j in range(m):
        vi = vel[j]
        mode = modes[j]
        phi_c = law[j, 4]
        if not _outside(x_hi[vi], mode, phi_c):
            continue
        sgn = 1.0 if x_hi[vi] > 0 else -1.0
        tau = _illinois(Mz, z0, vi, mode, sgn, phi_c, hi, wk)
        if not found or tau < best_tau:
            new_mode = (1 if sgn > 0 else -1) if mode == 0 else 0
            best_tau, best_j, best_mode = tau, j, new_mode
            x_tau[:] = wk.x_b
            found = True
    if not found:
        # a grazing contact: the node was outside only by rounding; the friction closest to
        # its boundary changes mode at the node itself
        best_margin = np.inf
        for j in range(m):
            if modes[j] == 2:
                continue
            om = x_hi[vel[j]]
            margin = law[j, 4] - abs(om) if modes[j] == 0 else modes[j] * om - law[j, 4]
            if margin < best_margin:
                best_margin = margin
                best_j = j
        om = x_hi[vel[best_j]]
        best_mode = (1 if om > 0 else -1) if modes[best_j] == 0 else 0
        best_tau = hi
        x_tau[:] = x_hi
    return best_tau, best_j, best_mode


@njit
def _propagators_of(Mz, h, nx, E_half, E_full, wk):
    """The first nx rows of expm(Mz h/2) and expm(Mz h) (HybridIntegrator._propagators).

    See Also
    --------
    drillctl.plant.integrator.HybridIntegrator._propagators : the Python reference (cached per mode).
    """
    E = _expm_of(Mz, h / 2, wk)
    for i in range(nx):
        for q in range(Mz.shape[0]):
            E_half[i, q] = E[i, q]
    E = _expm_of(Mz, h, wk)
    for i in range(nx):
        for q in range(Mz.shape[0]):
            E_full[i, q] = E[i, q]


@njit
def _leftover_step(x, t, end, h, Eh, Ef, Mz, modes, law, noise, u, xd0, vd, Q, vel, iters, same_step, wk):
    """The sub-step advance_smooth leaves (EVENT or PARTIAL), as the loop of
    HybridIntegrator.advance takes it: a whole one, or the crossing located and the state taken
    there in the new mode. ``x`` and ``modes`` advance in place; returns (ΔJ, t, an event)."""
    nx = x.size
    z, x_half, x_full = wk.z, wk.x_half, wk.x_full
    rest = end - t
    if abs(rest - h) <= same_step * h:                      # the last sub-step: rest ≈ h
        step, t_next = h, end
    else:
        step = min(h, rest)
        t_next = t + step
    if step == h:
        Eh_s, Ef_s = Eh, Ef
    else:
        _propagators_of(Mz, step, nx, wk.E_half_s, wk.E_full_s, wk)
        Eh_s, Ef_s = wk.E_half_s, wk.E_full_s
    node = _substep(x, t, step, Eh_s, Ef_s, vel, modes, law, noise, u, iters, z, x_half, x_full, wk.w)
    if node == 0.0:
        dJ = _simpson(x, x_half, x_full, t, step, xd0, vd, Q, wk.e)
        x[:] = x_full
        return dJ, t_next, False
    tau, j, new_mode = _locate(x, step, modes, law, vel, Mz, z, node, x_full, wk)
    _state_at(Mz, z, tau / 2, nx, x_half, wk)
    dJ = _simpson(x, x_half, x_full, t, tau, xd0, vd, Q, wk.e)
    x[:] = x_full
    modes[j] = new_mode
    return dJ, t + tau, True


@njit
def segment(x, t0, t1, h_nom, u, noise, modes, stage, tab_half, tab_full, tab_Mz, law, xd0, vd, Q, vel,
             iters, same_step, max_events, wk):
    """HybridIntegrator.advance over [t0, t1] in one stage; ``x`` and ``modes`` are advanced in
    place; ``wk`` is the run's :data:`Work`. Returns (∫ εᵀQε, mode changes, failed, t where it
    stopped).

    Parameters
    ----------
    x : numpy.ndarray
        Plant state [φ (rad), φ̇ (rad/s), T_D (N m)], shape (nx,); advances in place.
    t0, t1 : float
        Start and end [s].
    h_nom : float
        Nominal sub-step Ts/substeps [s].
    u : float
        Held input [V] (a torque drive's [N m]).
    noise : numpy.ndarray
        Held friction noise [N m], shape (m,).
    modes : numpy.ndarray
        Mode of each friction body, int64, shape (m,); advances in place.
    stage : int
        Row of the stage in the mode tables.
    tab_half, tab_full : numpy.ndarray
        First nx rows of e^(M h/2), e^(M h) of each mode set, shape (stages, 3^m, nx, nz).
    tab_Mz : numpy.ndarray
        M_z of each mode set, shape (stages, 3^m, nz, nz).
    law : numpy.ndarray
        Law row of each friction body, shape (m, 5) (see :func:`~drillctl.plant.kernels.advance_smooth`).
    xd0, vd : numpy.ndarray
        Reference x_d(0) and its rate v_d of the stage (13), shape (nx,).
    Q : numpy.ndarray
        Weight of the cost Jx (44), shape (nx, nx).
    vel : numpy.ndarray
        State index of each friction body's speed, int64, shape (m,).
    iters : int
        Fixed-point passes of a slipping sub-step.
    same_step : float
        Relative distance to h within which a rest is taken as h.
    max_events : int
        Most mode changes allowed.
    wk : Work
        The run's scratch.

    Returns
    -------
    J : float
        ∫ εᵀQε dt over what was integrated.
    events : int
        Mode changes.
    failed : bool
        True when more than ``max_events`` mode changes were met.
    t : float
        Where it stopped [s].

    See Also
    --------
    drillctl.plant.integrator.HybridIntegrator.advance : the Python reference (``fast=False``).
    """
    nx = x.size
    span = t1 - t0
    if span <= 0:
        return 0.0, 0, False, t0
    nsub = max(1, int(np.ceil(span / h_nom - 1e-9)))
    h = span / nsub
    nominal = abs(h - h_nom) <= same_step * h_nom
    if nominal:
        h = h_nom
    code_h = -1                 # the mode whose propagators of a non-nominal h are in wk.E_*_h
    J = 0.0
    t = t0
    events = 0
    end = t1
    tol = 1e-15 * max(1.0, abs(end))
    while end - t > tol:
        code = mode_code(modes)
        if nominal:
            Eh = tab_half[stage, code]
            Ef = tab_full[stage, code]
        else:
            if code != code_h:
                _propagators_of(tab_Mz[stage, code], h, nx, wk.E_half_h, wk.E_full_h, wk)
                code_h = code
            Eh = wk.E_half_h
            Ef = wk.E_full_h
        t, dJ, status = advance_smooth(x, t, end, h, Eh, Ef, vel, modes, law, u, noise, xd0, vd, Q, iters,
                                       same_step, wk.z, wk.x_half, wk.x_full, wk.e, wk.w)
        J += dJ
        if status == DONE:
            break
        t_start = t
        dJ, t, event = _leftover_step(x, t, end, h, Eh, Ef, tab_Mz[stage, code], modes, law, noise, u, xd0, vd,
                                      Q, vel, iters, same_step, wk)
        J += dJ
        if event:
            events += 1
            if events > max_events:
                return J, events, True, t_start
    return J, events, False, t


@njit
def interval(x, modes, t0, t1, u, noise, breaks, passed_at, stage_tol, h_nom, tab_half, tab_full, tab_Mz,
             tab_law, tab_xd0, tab_vd, Q, vel, iters, same_step, max_events, wk):
    """HybridIntegrator.advance_sample over [t0, t1] with the held u [V] and noise [N m]: split
    where a stage starts strictly inside (StageTable.segments), each segment in its stage.
    ``x`` and ``modes`` are advanced in place unless the interval fails; ``wk`` is the run's
    :data:`Work`. Returns (∫ εᵀQε, mode changes, status).

    Parameters
    ----------
    x : numpy.ndarray
        Plant state, shape (nx,); advances in place unless the interval fails.
    modes : numpy.ndarray
        Mode of each friction body, int64, shape (m,); as ``x``.
    t0, t1 : float
        The sampling interval [s].
    u : float
        Held input [V] (a torque drive's [N m]).
    noise : numpy.ndarray
        Held friction noise [N m], shape (m,).
    breaks : numpy.ndarray
        Every stage start after t = 0, sorted [s].
    passed_at : numpy.ndarray
        ``breaks`` less ``stage_tol`` [s] (StageTable's lookup).
    stage_tol : float
        Tolerance of a stage start [s].
    h_nom : float
        Nominal sub-step [s].
    tab_half, tab_full, tab_Mz : numpy.ndarray
        The mode tables of every stage (see :func:`segment`).
    tab_law : numpy.ndarray
        Law rows of each stage, shape (stages, m, 5).
    tab_xd0, tab_vd : numpy.ndarray
        Reference x_d(0) and v_d of each stage, shape (stages, nx).
    Q : numpy.ndarray
        Weight of the cost Jx (44), shape (nx, nx).
    vel : numpy.ndarray
        State index of each friction body's speed, int64, shape (m,).
    iters : int
        Fixed-point passes of a slipping sub-step.
    same_step : float
        Relative distance to h within which a rest is taken as h.
    max_events : int
        Most mode changes allowed in the interval (per segment).
    wk : Work
        The run's scratch.

    Returns
    -------
    J : float
        ∫ εᵀQε dt over the interval.
    events : int
        Mode changes.
    status : int
        INTERVAL_OK, or INTERVAL_FAILED (x and modes left as they were).

    See Also
    --------
    drillctl.plant.integrator.HybridIntegrator.advance_sample : the Python reference.
    """
    x_w = wk.x
    modes_w = wk.modes
    x_w[:] = x
    modes_w[:] = modes
    J = 0.0
    events = 0
    a = t0
    nb = breaks.size
    i = 0
    while True:
        while i < nb and not (t0 + stage_tol < breaks[i] < t1 - stage_tol):
            i += 1
        b = breaks[i] if i < nb else t1
        s = _stage_at(passed_at, a)
        dJ, n_ev, failed, _ = segment(x_w, a, b, h_nom, u, noise, modes_w, s, tab_half, tab_full, tab_Mz,
                                    tab_law[s], tab_xd0[s], tab_vd[s], Q, vel, iters, same_step,
                                    max_events, wk)
        J += dJ
        events += n_ev
        if failed:
            return J, events, INTERVAL_FAILED
        if i >= nb:
            break
        a = b
        i += 1
    x[:] = x_w
    modes[:] = modes_w
    return J, events, INTERVAL_OK
