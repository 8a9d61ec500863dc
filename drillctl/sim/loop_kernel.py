"""The closed loop of :class:`drillctl.sim.simulate.ClosedLoop` with a built-in control law,
compiled (numba): consecutive samples of measurement, control law, recording and integration
without returning to Python. Each line mirrors its Python definition, named in its comment; the
Python loop stays the reference (:mod:`drillctl.sim.fastloop` drives this kernel and hands the
samples it cannot take back to ``ClosedLoop.advance``).

A call runs samples k0, k0 + 1, … through every friction stage and mode change
(:func:`hybrid_kernel.interval` integrates each interval, events and stage starts included)
and returns (k, u, exit):

- ``END``: sample K is measured, controlled and recorded; the run is over;
- ``HAND_BACK``: sample k is measured, controlled and recorded, and u is its voltage, but the
  integration of [t_k, t_k+1) is for ``ClosedLoop.advance(u)``: the run is to stop as diverged
  there (the message is Python's), or the interval has more mode changes than the Python path
  allows (it raises IntegrationError);
- ``PAUSE``: samples up to k − 1 are done and the state is at t_k (a progress report is due).
"""
from __future__ import annotations

import math

import numpy as np

from ..control.steps import law_step
from ..plant.hybrid_kernel import INTERVAL_OK, _stage_at, interval, scratch
from ..plant.jit import njit
from ..plant.kernels import drive_work, reference_at, saturate, sinusoid, slip_branch
from .codes import LOOP_END as END
from .codes import LOOP_HAND_BACK as HAND_BACK
from .codes import LOOP_PAUSE as PAUSE

__all__ = ["run_samples"]

@njit
def _measure(x, tk, vel, kind, par, friction_d, noise, xd0, vd, measure, eps_full, f, x_obs, eps_obs):
    """ClosedLoop._observe: ε = x − x_d(t_k) (16) and f = T_F(φ̇_b(t_k)) − T_F(ω_d) + n_k."""
    for i in range(x.size):
        eps_full[i] = x[i] - reference_at(xd0[i], vd[i], tk)
    for j in range(vel.size):
        w = x[vel[j]]
        if kind[j] == 1:                                        # Sinusoid.torque_at
            torque = sinusoid(par[j, 0], par[j, 1], par[j, 2], tk)
        elif abs(w) >= par[j, 4]:                               # FrictionLaw.torque: slip_branch
            torque = slip_branch(par[j, 0], par[j, 1], par[j, 2], par[j, 3], w, 1.0 if w > 0 else -1.0)
        else:
            torque = w * par[j, 5]                              # ω c_s in the band
        f[j] = torque - friction_d[j] + noise[j]
    for i in range(measure.size):
        x_obs[i] = x[measure[i]]
        eps_obs[i] = eps_full[measure[i]]


@njit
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


@njit
def _record_info(k, order, theta, cond, pi_out, info_order, info_theta, info_cond, info_pi):
    """Row k of the recorder's diagnostics from the law's record (stand-in rows for a law
    without them are as wide as the stand-in record)."""
    for r in range(order.size):
        info_order[k, r] = order[r]
        info_cond[k, r] = cond[r]
        for q in range(theta.shape[1]):
            info_theta[k, r, q] = theta[r, q]
    info_pi[k, 0], info_pi[k, 1] = pi_out[0], pi_out[1]


@njit
def run_samples(k0, k_stop, K, Ts, x, modes, plant_f, integ_i, breaks, passed_at, tab_half, tab_full, tab_Mz,
                tab_law, vel, Q, kind, tab_par, tab_ud, tab_fd, tab_xd0, tab_vd, measure, noise, ci, cf, k_x, beta,
                beta_sum, buf, order, theta, cond, A, b, L, C, pred0, x_hat, pi, pi_out, rec_x, rec_eps, rec_u, rec_f,
                rec_Jx, rec_Eu, rec_modes, info_order, info_theta, info_cond, info_pi, out, out_i):
    """Samples k0, k0 + 1, … of ClosedLoop + simulate (see the module); ``x`` (the state at
    t_k0) and ``modes`` (its friction modes) are advanced in place; ``out`` returns (Jx, Eu, u
    applied, ΔJ of the last interval), ``out_i[0]`` counts the mode changes.

    ``ci`` … ``pi_out`` are the controller's :class:`~drillctl.control.record.LawRecord`, stepped
    in place by :func:`drillctl.control.steps.law_step`; its diagnostics of sample k are copied
    into the ``info_*`` rows k, as ``_Recorder.sample`` records ``Controller.info()``.

    Parameters
    ----------
    k0, k_stop, K : int
        The first sample, the sample to pause at (``PAUSE``; −1: none) and the run's sampling
        intervals.
    Ts : float
        Sampling period [s].
    x : numpy.ndarray
        Plant state at t_k0 [rad, rad/s, N m], shape (nx,); advanced in place.
    modes : numpy.ndarray
        Mode of each friction body, int64, shape (m,); as ``x``.
    plant_f : numpy.ndarray
        (u_max of the plant [V], R_DC [Ω], h [s], same-step tolerance, Jx, Eu, stage tolerance
        [s], divergence limit [rad, rad/s, N m]).
    integ_i : numpy.ndarray
        int64: (fixed-point iterations, index of the drive's state, whether the drive has a lag,
        mode changes allowed per segment).
    breaks, passed_at : numpy.ndarray
        Every stage start after t = 0, and the same less the stage tolerance [s] (StageTable's).
    tab_half, tab_full, tab_Mz, tab_law : numpy.ndarray
        The ``tab_*`` tables are indexed by stage (and friction mode code,
        :func:`hybrid_kernel.mode_code`): propagators of h, mode matrices, law rows.
    vel : numpy.ndarray
        State index of each friction body's speed, int64, shape (m,).
    Q : numpy.ndarray
        Weight of the cost Jx (44), shape (nx, nx).
    kind, tab_par : numpy.ndarray
        The measurement's law rows: kind of each law (int64, shape (m,): 0 a FrictionLaw, 1 a
        Sinusoid) and its parameters per stage, shape (stages, m, 6).
    tab_ud, tab_fd : numpy.ndarray
        u_d [V] and T_F(ω_d) [N m] of each stage, shapes (stages,) and (stages, m).
    tab_xd0, tab_vd : numpy.ndarray
        x_d(0) [rad, rad/s, N m] and v_d [the state's units per s] of each stage, shape (stages, nx).
    measure : numpy.ndarray
        int64: index of each recorded (and controlled) state in ``x``, shape (p,).
    noise : numpy.ndarray
        Friction noise of each sample [N m], shape (K + 1, m) (:meth:`ClosedLoop.predraw_noise`).
    ci, cf : numpy.ndarray
        The record's ``ints`` and ``floats``.
    k_x, beta, beta_sum, buf, order, theta, cond : numpy.ndarray
        The record's gain and the adaptive LQR's fields, as :func:`drillctl.control.steps.law_step`.
    A, b, L, C, pred0, x_hat, pi, pi_out : numpy.ndarray
        The record's LQG, PI and torque-feedback fields, as :func:`drillctl.control.steps.law_step`.
    rec_x, rec_eps, rec_u, rec_f : numpy.ndarray
        The recorder's rows, written: x, ε [rad, rad/s, N m] (K + 1, p), u [V] (K + 1,), f [N m]
        (K + 1, m).
    rec_Jx, rec_Eu, rec_modes : numpy.ndarray
        The recorder's Jx (44), Eu (45) [J] (K + 1,) and friction modes (int8, (K + 1, m)), written.
    info_order, info_theta, info_cond, info_pi : numpy.ndarray
        The recorder's diagnostics, written: the adaptive LQR's order, θ and cond(H) and the PI's
        (Δω_ref [rad/s], filtered torque [N m]), or stand-ins as wide as the stand-in record.
    out, out_i : numpy.ndarray
        Written: (Jx, Eu [J], u applied [V], ΔJ of the last interval), shape (4,), and the mode
        changes (int64, shape (1,)).

    Returns
    -------
    k : int
        The last sample measured (``END``, ``HAND_BACK``) or the next one (``PAUSE``).
    u : float
        The voltage of sample k [V]; 0 on ``PAUSE``.
    exit : int
        ``END``, ``HAND_BACK`` or ``PAUSE`` (:mod:`drillctl.sim.codes`).

    See Also
    --------
    drillctl.sim.fastloop.run_compiled : the driver that calls this kernel.
    drillctl.sim.simulate.ClosedLoop.advance : the Python loop, the reference.
    """
    nx = x.size
    m = vel.size
    eps_full = np.empty(nx)
    f = np.empty(m)
    x_obs = np.empty(measure.size)
    eps_obs = np.empty(measure.size)
    wk = scratch(nx, m)                                         # the intervals' work buffers
    Jx, Eu = plant_f[4], plant_f[5]
    k = k0
    while True:
        if k == k_stop and k > k0:
            break
        tk = k * Ts
        s = _stage_at(passed_at, tk)
        _measure(x, tk, vel, kind, tab_par[s], tab_fd[s], noise[k], tab_xd0[s], tab_vd[s], measure, eps_full, f,
                 x_obs, eps_obs)
        u = law_step(eps_obs, f, tab_ud[s], ci, cf, k_x, beta, beta_sum, buf, order, theta, cond, A, b, L, C, pred0,
                     x_hat, pi, pi_out)
        _record_info(k, order, theta, cond, pi_out, info_order, info_theta, info_cond, info_pi)
        rec_x[k, :] = x_obs                                     # _Recorder.sample
        rec_eps[k, :] = eps_obs
        rec_u[k] = u
        rec_f[k, :] = f
        for j in range(m):
            rec_modes[k, j] = modes[j]
        if k == K:
            out[0], out[1] = Jx, Eu
            return k, u, END
        u = saturate(u, plant_f[0])                                # ClosedLoop.advance
        if _diverged(u, x, eps_full, plant_f[7]):
            out[0], out[1] = Jx, Eu
            return k, u, HAND_BACK
        w_drive = x[integ_i[1]]                                 # φ̇_0(t_k), before the interval
        dJ, n_ev, status = interval(x, modes, tk, (k + 1) * Ts, u, noise[k], breaks, passed_at, plant_f[6],
                                    plant_f[2], tab_half, tab_full, tab_Mz, tab_law, tab_xd0, tab_vd, Q, vel,
                                    integ_i[0], plant_f[3], integ_i[3], wk)
        if status != INTERVAL_OK:                               # HybridIntegrator.advance raises there
            out[0], out[1] = Jx, Eu
            return k, u, HAND_BACK
        out_i[0] += n_ev
        Jx += dJ
        if integ_i[2] > 0:                                      # a torque drive: its work
            Eu += abs(u * w_drive) * Ts
        else:
            Eu += drive_work(u, plant_f[1], Ts)                 # (45), u held
        out[2], out[3] = u, dJ
        k += 1
        rec_Jx[k], rec_Eu[k] = Jx, Eu
    out[0], out[1] = Jx, Eu
    return k, 0.0, PAUSE
