"""The closed loop of :class:`drillctl.core.simulate.ClosedLoop` with a built-in control law,
compiled (numba): consecutive samples of measurement, control law, recording and integration
without returning to Python. Each line mirrors its Python definition, named in its comment; the
Python loop stays the reference (:mod:`drillctl.core.fastloop` drives this kernel and hands the
samples it cannot take back to ``ClosedLoop.advance``).

A call runs samples k0, k0 + 1, … of one friction stage in one set of friction modes and returns
(k, u, exit):

- ``END``: sample K is measured, controlled and recorded; the run is over;
- ``HAND_BACK``: sample k is measured, controlled and recorded, and u is its voltage, but the
  integration of [t_k, t_k+1) is for ``ClosedLoop.advance(u)``: a friction mode changes in it
  (:func:`kernels.advance_smooth` did not reach DONE), a stage starts in it or at t_k+1, or the
  run is to stop as diverged there (the message is Python's);
- ``PAUSE``: samples up to k − 1 are done and the state is at t_k (a progress report is due).
"""
from __future__ import annotations

import math

import numpy as np
from numba import njit

from .kernel_codes import DONE, LAW_ADAPTIVE, LAW_LQG, LAW_LQR, WARMUP_CODES
from .kernel_codes import LOOP_END as END
from .kernel_codes import LOOP_HAND_BACK as HAND_BACK
from .kernel_codes import LOOP_PAUSE as PAUSE
from .kernels import advance_smooth, ar_forecast_term

__all__ = ["run_samples"]

WARMUP_OPEN_LOOP, WARMUP_HOLD = WARMUP_CODES["open_loop"], WARMUP_CODES["hold"]


@njit(cache=True)
def _clip(u, u_max):
    """min(max(u, −u_max), u_max) as Python evaluates it (NaN stays NaN): Controller.saturate."""
    if -u_max > u:
        u = -u_max
    if u_max < u:
        u = u_max
    return u


@njit(cache=True)
def _measure(x, tk, vel, kind, par, friction_d, noise, xd0, vd, measure, eps_full, f, x_obs, eps_obs):
    """ClosedLoop._observe: ε = x − x_d(t_k) (16) and f = T_F(φ̇_b(t_k)) − T_F(ω_d) + n_k."""
    for i in range(x.size):
        eps_full[i] = x[i] - (xd0[i] + vd[i] * tk)              # Reference.at: x0 + v t
    for j in range(vel.size):
        w = x[vel[j]]
        if kind[j] == 1:                                        # Sinusoid.torque_at
            torque = par[j, 0] * math.sin(par[j, 1] * tk + par[j, 2])
        elif abs(w) >= par[j, 4]:                               # FrictionLaw.torque: slip_branch
            sgn = 1.0 if w > 0 else -1.0
            e = -par[j, 2] * (sgn * w)
            if 700.0 < e:                                       # min(·, MAX_EXP_ARG)
                e = 700.0
            torque = sgn * (par[j, 0] + (par[j, 1] - par[j, 0]) * math.exp(e)) + par[j, 3] * w
        else:
            torque = w * par[j, 5]                              # ω c_s in the band
        f[j] = torque - friction_d[j] + noise[j]
    for i in range(measure.size):
        x_obs[i] = x[measure[i]]
        eps_obs[i] = eps_full[measure[i]]


@njit(cache=True)
def _diverged(u, x, eps, limit):
    """simulate._divergence as a yes/no (the message is written by the Python path)."""
    if not math.isfinite(u):
        return True
    for i in range(x.size):
        if not math.isfinite(x[i]):
            return True
    for i in range(eps.size):
        if abs(eps[i]) > limit:
            return True
    return False


@njit(cache=True)
def _adaptive(eps, f, u_d, ci, cf, k_x, beta, beta_sum, buf, order, theta, cond):
    """AdaptiveLQR._step_impl with path ``fast``: shift the window, fit and forecast (37)-(40),
    (34); ``ci[5]`` is the sample count, the other entries of ``ci``/``cf`` its settings."""
    m, N = buf.shape
    for r in range(m):                                          # buf[:, :-1] = buf[:, 1:]
        for i in range(N - 1):
            buf[r, i] = buf[r, i + 1]
        buf[r, N - 1] = f[r]
        order[r] = 0                                            # AdaptiveLQR._empty_info
        cond[r] = np.nan
        for q in range(theta.shape[1]):
            theta[r, q] = 0.0
    ci[5] += 1
    count = ci[5]
    u_eps = -np.dot(k_x, eps)
    if count < ci[3]:                                           # l < N_min: the warm-up
        if ci[4] == WARMUP_OPEN_LOOP:
            return u_d
        if ci[4] == WARMUP_HOLD:
            u_eps -= np.dot(beta_sum, f)                        # f̂(i+j) = f_i for all j
    else:
        u_eps -= ar_forecast_term(buf, min(count, N), ci[1], cf[1], cf[2], beta, order, theta, cond)
    return u_d + u_eps


@njit(cache=True)
def _lqg(eps, u_d, cf, k_x, A, b, L, C, pred0, x_hat):
    """LQG._step_impl (Algorithm 3); ``cf[3]`` is u_prev, ``cf[4]`` 1 once x̂ exists."""
    if cf[4] == 0.0:
        pred = pred0.copy()
    else:
        pred = np.dot(A, x_hat) + b * cf[3]                    # A x̂_{k−1} + B u_{k−1}
    x_hat[:] = pred + np.dot(L, eps - np.dot(C, pred))          # line 2
    u = _clip(u_d - np.dot(k_x, x_hat), cf[0])                  # line 3
    cf[3] = u - u_d
    cf[4] = 1.0
    return u


@njit(cache=True)
def _control(eps, f, u_d, ci, cf, k_x, beta, beta_sum, buf, A, b, L, C, pred0, x_hat, order, theta, cond):
    """Controller.step of the law ``ci[0]``: its _step_impl, then saturate to ±u_max (``cf[0]``)."""
    kind = ci[0]
    if kind == LAW_LQR:
        u = u_d - np.dot(k_x, eps)                              # (28)
    elif kind == LAW_ADAPTIVE:
        u = _adaptive(eps, f, u_d, ci, cf, k_x, beta, beta_sum, buf, order, theta, cond)
    elif kind == LAW_LQG:
        u = _lqg(eps, u_d, cf, k_x, A, b, L, C, pred0, x_hat)
    else:
        u = u_d
    return _clip(u, cf[0])


@njit(cache=True)
def _substep_h(k, Ts, h, same_step):
    """(t_k, t_k+1, the sub-step HybridIntegrator.advance takes, whether it is the nominal h)."""
    t0 = k * Ts
    t1 = (k + 1) * Ts
    span = t1 - t0
    nsub = max(1, int(np.ceil(span / h - 1e-9)))
    hs = span / nsub
    return t0, t1, abs(hs - h) <= same_step * h


@njit(cache=True)
def run_samples(k0, k_hand, k_stop, K, Ts, x, plant_f, integ_i, E_half, E_full, vel, modes, law_par, Q,
                kind, par, meas_f, xd0, vd, measure, noise, ci, cf, k_x, beta, beta_sum, buf, A, b, L, C,
                pred0, x_hat, rec_x, rec_eps, rec_u, rec_f, rec_Jx, rec_Eu, info_order, info_theta, info_cond,
                out):
    """Samples k0, k0 + 1, … of ClosedLoop + simulate (see the module); ``x`` (the state at
    t_k0) is advanced in place; ``out`` returns (Jx, Eu, u applied, ΔJ of the last interval).

    ``plant_f`` = (u_max of the plant [V], R_DC [Ω], h [s], same-step tolerance, Jx, Eu);
    ``integ_i`` = (fixed-point iterations, index of the drive's state, whether the drive has a lag);
    ``meas_f`` = (divergence limit, u_d [V], T_F(ω_d) of each friction [N m] …)."""
    nx = x.size
    m = vel.size
    eps_full = np.empty(nx)
    f = np.empty(m)
    x_obs = np.empty(measure.size)
    eps_obs = np.empty(measure.size)
    friction_d = meas_f[2:]
    Jx, Eu = plant_f[4], plant_f[5]
    k = k0
    while True:
        if k == k_stop and k > k0:
            break
        tk = k * Ts
        _measure(x, tk, vel, kind, par, friction_d, noise[k], xd0, vd, measure, eps_full, f, x_obs, eps_obs)
        u = _control(eps_obs, f, meas_f[1], ci, cf, k_x, beta, beta_sum, buf, A, b, L, C, pred0, x_hat,
                     info_order[k], info_theta[k], info_cond[k])
        rec_x[k, :] = x_obs                                     # _Recorder.sample
        rec_eps[k, :] = eps_obs
        rec_u[k] = u
        rec_f[k, :] = f
        if k == K:
            out[0], out[1] = Jx, Eu
            return k, u, END
        u = _clip(u, plant_f[0])                                # ClosedLoop.advance
        if k == k_hand or _diverged(u, x, eps_full, meas_f[0]):
            out[0], out[1] = Jx, Eu
            return k, u, HAND_BACK
        t0, t1, nominal = _substep_h(k, Ts, plant_f[2], plant_f[3])
        if not nominal:
            out[0], out[1] = Jx, Eu
            return k, u, HAND_BACK
        x_new, _, dJ, status = advance_smooth(x, t0, t1, plant_f[2], E_half, E_full, vel, modes, law_par, u,
                                              noise[k], xd0, vd, Q, integ_i[0], plant_f[3])
        if status != DONE:                                      # an event: HybridIntegrator.advance
            out[0], out[1] = Jx, Eu
            return k, u, HAND_BACK
        Jx += dJ
        if integ_i[2] > 0:                                      # a torque drive: its work
            Eu += abs(u * x[integ_i[1]]) * Ts
        else:
            Eu += u * u / plant_f[1] * Ts                       # (45), u held
        x[:] = x_new
        out[2], out[3] = u, dJ
        k += 1
        rec_Jx[k], rec_Eu[k] = Jx, Eu
    out[0], out[1] = Jx, Eu
    return k, 0.0, PAUSE
