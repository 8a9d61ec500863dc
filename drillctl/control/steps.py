"""The step of each built-in control law, written once and compiled (numba): the controllers of
:mod:`drillctl.controllers` call these on their :class:`~drillctl.control.record.LawRecord` in
the Python loop, and the compiled loop (:func:`drillctl.sim.loop_kernel.run_samples`) calls
:func:`law_step` on the same record, so both paths run the same machine code on the same state.

- :func:`lqr_step` — u = u_d − K ε (28);
- :func:`lqg_step` — Algorithm 3 with the whole state measured (the estimate x̂ and u_prev kept
  in the record);
- :func:`adaptive_window` and :func:`adaptive_step` — Algorithms 1-2: the disturbance window, the
  warm-up, and (37)-(40), (34) through :func:`drillctl.control.ar_kernel.ar_forecast_term`;
- :func:`law_step` — the law the record names, then the saturation to ±u_max (``Controller.step``).

The PI speed loop and torque feedback are :func:`drillctl.control.pi_law.pi_step`, compiled here
as it is (its plain form runs in the Python loop).

See Also
--------
drillctl.control.ar.fit_ar, drillctl.control.lqr.forecast : the numpy references of the AR term,
    which ``AdaptiveLQR(path="structured")`` runs on :func:`adaptive_window`.
"""
from __future__ import annotations

import numpy as np

from ..plant.jit import njit
from ..plant.kernels import saturate
from . import pi_law
from . import record as rec
from .ar_kernel import ar_forecast_term

__all__ = ["lqr_step", "lqg_step", "adaptive_window", "adaptive_step", "law_step"]

AR_ORDER, WINDOW, N_MIN, WARMUP, COUNT = rec.AR_ORDER, rec.WINDOW, rec.N_MIN, rec.WARMUP, rec.COUNT
U_MAX, COND_MAX, RHO_MAX, U_PREV, HAS_X_HAT = rec.U_MAX, rec.COND_MAX, rec.RHO_MAX, rec.U_PREV, rec.HAS_X_HAT
LAW_LQR, LAW_ADAPTIVE, LAW_LQG = rec.LAW_LQR, rec.LAW_ADAPTIVE, rec.LAW_LQG
LAW_PI, LAW_TF = rec.LAW_PI, rec.LAW_TORQUE_FEEDBACK
WARMUP_OPEN_LOOP, WARMUP_HOLD = rec.WARMUP_CODES["open_loop"], rec.WARMUP_CODES["hold"]
_pi_step = njit(pi_law.pi_step)


@njit
def lqr_step(eps, u_d, k_x):
    """The LQR's input before saturation, u = u_d − K ε (28).

    Parameters
    ----------
    eps : numpy.ndarray
        The error ε = x − x_d(t_k) [rad, rad/s, N m], shape (nx,).
    u_d : float
        The operating-point input [V].
    k_x : numpy.ndarray
        The gain K [V per rad, rad/s, N m], shape (nx,).

    Returns
    -------
    float
        u [V].
    """
    return u_d - np.dot(k_x, eps)


@njit
def lqg_step(eps, u_d, floats, k_x, A, b, L, C, pred0, x_hat):
    """One sample of Algorithm 3: predict p = A x̂_{k−1} + B u_{k−1} (``pred0`` at the first),
    correct x̂_k = p + L (ε − C p), apply u = clip(u_d − K x̂_k, ±u_max) and keep the u^ε applied.

    Parameters
    ----------
    eps : numpy.ndarray
        The measured error ε [rad, rad/s, N m], shape (nx,).
    u_d : float
        The operating-point input [V].
    floats : numpy.ndarray
        The record's floats (:mod:`drillctl.control.record`): u_max, u_prev, whether x̂ exists;
        u_prev and the flag are written.
    k_x, A, b, L, C, pred0 : numpy.ndarray
        K_LQG (nx,), A_d (nx, nx), B_d[:, 0] (nx,), the Kalman gain (nx, p), the output matrix
        (p, nx) and the first prediction (nx,).
    x_hat : numpy.ndarray
        The estimate x̂ [rad, rad/s, N m], shape (nx,), written.

    Returns
    -------
    float
        u [V], saturated.
    """
    if floats[HAS_X_HAT] == 0.0:
        pred = pred0
    else:
        pred = np.dot(A, x_hat) + b * floats[U_PREV]           # A x̂_{k−1} + B u_{k−1}
    x_hat[:] = pred + np.dot(L, eps - np.dot(C, pred))          # line 2
    u = saturate(lqr_step(x_hat, u_d, k_x), floats[U_MAX])     # line 3: u_d − K x̂
    floats[U_PREV] = u - u_d                                    # the u^ε applied (saturated)
    floats[HAS_X_HAT] = 1.0
    return u


@njit
def adaptive_window(eps, f, ints, k_x, beta_sum, buf, order, theta, cond):
    """The adaptive LQR's sample up to its AR term: shift ``f`` into the window, count it, clear the
    fit's diagnostics and give the part of u^ε that needs no fit.

    Parameters
    ----------
    eps : numpy.ndarray
        The error ε [rad, rad/s, N m], shape (nx,).
    f : numpy.ndarray
        The measured disturbances [N m], shape (m,).
    ints : numpy.ndarray
        The record's ints (:mod:`drillctl.control.record`); the count is written.
    k_x : numpy.ndarray
        K_x,0 [V per rad, rad/s, N m], shape (nx,).
    beta_sum : numpy.ndarray
        Σ_j β_j of each disturbance, shape (m,).
    buf : numpy.ndarray
        The window, newest last [N m], shape (m, N), written.
    order, theta, cond : numpy.ndarray
        The fit's diagnostics, written: order 0, θ 0, cond NaN.

    Returns
    -------
    u_eps : float
        −K_x,0 ε, less Σ_j β_j f for the ``hold`` warm-up, 0 for the ``open_loop`` one [V].
    due : bool
        Whether the AR term is to be subtracted (l ≥ N_min).
    """
    m, N = buf.shape
    for r in range(m):                                          # buf[:, :-1] = buf[:, 1:]
        for i in range(N - 1):
            buf[r, i] = buf[r, i + 1]
        buf[r, N - 1] = f[r]
        order[r] = 0
        cond[r] = np.nan
        for q in range(theta.shape[1]):
            theta[r, q] = 0.0
    ints[COUNT] += 1
    if ints[COUNT] >= ints[N_MIN]:
        return -np.dot(k_x, eps), True
    if ints[WARMUP] == WARMUP_OPEN_LOOP:
        return 0.0, False
    u_eps = -np.dot(k_x, eps)
    if ints[WARMUP] == WARMUP_HOLD:
        u_eps -= np.dot(beta_sum, f)                            # f̂(i+j) = f_i for all j
    return u_eps, False


@njit
def adaptive_step(eps, f, u_d, ints, floats, k_x, beta, beta_sum, buf, order, theta, cond):
    """One sample of the adaptive LQR (path ``fast``): :func:`adaptive_window`, then, once l ≥
    N_min, the β-weighted AR forecast (37)-(40), (34) of the window's last min(l, N) values.

    Parameters
    ----------
    eps, f : numpy.ndarray
        As :func:`adaptive_window`: the error ε [rad, rad/s, N m], shape (nx,), and the measured
        disturbances [N m], shape (m,).
    u_d : float
        The operating-point input [V].
    ints : numpy.ndarray
        The record's ints, as :func:`adaptive_window`: AR order n, window N, N_min, warm-up, count
        (written).
    floats : numpy.ndarray
        The record's floats: cond_max (λ) and rho_max.
    k_x, beta_sum, buf : numpy.ndarray
        As :func:`adaptive_window`: K_x,0 [V per rad, rad/s, N m], Σ_j β_j, and the window [N m]
        (written).
    beta : numpy.ndarray
        β_{k,j}, shape (m, S).
    order, theta, cond : numpy.ndarray
        As :func:`adaptive_window`, then the fit: order (int64, shape (m,)), θ (m, n), cond(H) (m,).

    Returns
    -------
    float
        u = u_d + u^ε [V] before saturation.
    """
    u_eps, due = adaptive_window(eps, f, ints, k_x, beta_sum, buf, order, theta, cond)
    if due:
        l = min(ints[COUNT], ints[WINDOW])
        u_eps -= ar_forecast_term(buf, l, ints[AR_ORDER], floats[COND_MAX], floats[RHO_MAX], beta, order, theta,
                                  cond)
    return u_d + u_eps


@njit
def law_step(eps, f, u_d, ints, floats, k_x, beta, beta_sum, buf, order, theta, cond, A, b, L, C, pred0, x_hat,
             pi, pi_out):
    """``Controller.step`` of the law ``ints[0]`` on its record: its step, then saturate to ±u_max.

    Parameters
    ----------
    eps, f : numpy.ndarray
        The measured error [rad, rad/s, N m] and disturbances [N m].
    u_d : float
        The operating-point input [V].
    ints, floats : numpy.ndarray
        The record's settings and count (:class:`~drillctl.control.record.LawRecord`); for the PI
        and torque feedback ``ints[1]`` holds the bodies of the chain n (ε̇_0 is ``eps[n]``).
    k_x, beta, beta_sum, buf, order, theta, cond : numpy.ndarray
        The record's gain [V per rad, rad/s, N m] and the adaptive LQR's fields, as
        :func:`adaptive_step`.
    A, b, L, C, pred0, x_hat : numpy.ndarray
        The record's LQG fields, as :func:`lqg_step`.
    pi, pi_out : numpy.ndarray
        The record's PI and torque-feedback fields, as :func:`drillctl.control.pi_law.pi_step`.

    Returns
    -------
    float
        u [V], saturated.
    """
    kind = ints[0]
    if kind == LAW_LQR:
        u = lqr_step(eps, u_d, k_x)
    elif kind == LAW_ADAPTIVE:
        u = adaptive_step(eps, f, u_d, ints, floats, k_x, beta, beta_sum, buf, order, theta, cond)
    elif kind == LAW_LQG:
        u = lqg_step(eps, u_d, floats, k_x, A, b, L, C, pred0, x_hat)
    elif kind == LAW_PI or kind == LAW_TF:
        u = _pi_step(eps, ints[AR_ORDER], kind == LAW_TF, u_d, floats[U_MAX], pi, pi_out)
    else:
        u = u_d
    return saturate(u, floats[U_MAX])
