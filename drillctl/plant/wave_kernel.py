"""The compiled time stepping of :class:`drillctl.plant.distributed.WaveIntegrator` (numba,
imported on first use). One call advances the node chain by ``nsteps`` steps of ``dt`` with the
drive's input held; the formulas are those of the module docstring of
:mod:`drillctl.plant.distributed`, written once here (the tests hold them to closed forms)."""
from __future__ import annotations

import math

import numpy as np

from .jit import njit
from .kernels import reference_at, slip_branch

__all__ = ["wave_advance"]


@njit
def wave_advance(phi, om, TD, nsteps, dt, inv_I, k, c, thr, ratio, om_s, law, noise, u, drive,
                 t0, xd0, omega_d, TD_d, meas, q_phi, q_om, q_TD):
    """Advance ``phi``, ``om`` (node angles [rad] and speeds [rad/s], in place) and the drive
    torque ``TD`` [N m] by ``nsteps`` steps of ``dt`` [s]; returns (TD, ∫ εᵀQε dt, mode changes
    of the bit, the bit's mode).

    ``law`` = (T_C, T_B, c_v, f_T, phi_c, on) of the bit's friction law (on = 0: none);
    ``noise`` its noise [N m]; ``drive`` = (a, b, c) of dT_D/dt = a T_D + b u + c ω_0 (a < 0),
    integrated exactly over each step with ω_0 held; ``meas`` the nodes Jx weighs, ``q_phi``,
    ``q_om`` their weights and ``q_TD`` T_D's; ``xd0`` the reference angles at t = 0 of those
    nodes, turning at ``omega_d``; ``TD_d`` the reference drive torque.

    Parameters
    ----------
    phi, om : numpy.ndarray
        Node angles [rad] and speeds [rad/s], shape (n,); advance in place.
    TD : float
        Drive torque T_D [N m].
    nsteps : int
        Number of steps.
    dt : float
        Time step [s].
    inv_I : numpy.ndarray
        1 / inertia of each node [1/(kg m^2)], shape (n,).
    k : numpy.ndarray
        Stiffness of each element [N m/rad], shape (n − 1,).
    c : numpy.ndarray
        Damping of each node [N m s/rad], shape (n,).
    thr : numpy.ndarray
        Side-friction threshold T_s of each node [N m], shape (n,).
    ratio : float
        Ratio r of kinetic to static side friction.
    om_s : float
        Speed ω_s below which the side friction is static [rad/s].
    law : numpy.ndarray
        (T_C [N m], T_B [N m], c_v [s/rad], f_T [N m s/rad], φ_c [rad/s], on) of the bit's law.
    noise : float
        Bit friction noise [N m].
    u : float
        Held input [V] (a torque drive's [N m]).
    drive : numpy.ndarray
        (a [1/s], b, c) of dT_D/dt = a T_D + b u + c ω_0.
    t0 : float
        Start time [s].
    xd0 : numpy.ndarray
        Reference angles at t = 0 of the measured nodes [rad].
    omega_d : float
        Set-point speed [rad/s].
    TD_d : float
        Reference drive torque [N m].
    meas : numpy.ndarray
        Indices of the nodes Jx weighs, int64.
    q_phi, q_om : numpy.ndarray
        Their angle and speed weights.
    q_TD : float
        T_D's weight.

    Returns
    -------
    TD : float
        The drive torque at the end [N m].
    J : float
        ∫ εᵀQε dt by the trapezoidal rule.
    events : int
        Mode changes of the bit.
    mode : int
        The bit's mode at the end (0 in the band, ±1 slipping).

    See Also
    --------
    drillctl.plant.distributed.WaveIntegrator.advance : the Python entry that calls it (no Python
        twin: the tests hold the formulas to closed forms).
    """
    n = phi.shape[0]
    T_C, T_B, c_v, f_T, phi_c, on = law[0], law[1], law[2], law[3], law[4], law[5]
    c_s = slip_branch(T_C, T_B, c_v, f_T, phi_c, 1.0) / phi_c          # the band's slope (stick_slope)
    a, b, cw = drive[0], drive[1], drive[2]
    ea = math.exp(a * dt)
    net = np.empty(n)
    bit = n - 1
    mode = 0 if abs(om[bit]) < phi_c else (1 if om[bit] > 0 else -1)
    events = 0
    J = 0.0
    e_prev = _cost(phi, om, TD, t0, xd0, omega_d, TD_d, meas, q_phi, q_om, q_TD)
    for s in range(nsteps):
        for i in range(n):
            net[i] = -c[i] * om[i]
        for e in range(n - 1):                       # element e joins node e and node e + 1
            tq = k[e] * (phi[e] - phi[e + 1])
            net[e] -= tq
            net[e + 1] += tq
        net[0] += TD
        for i in range(n - 1):
            f = _side(thr[i], om[i], net[i] + om[i] / (dt * inv_I[i]), om_s, ratio)
            om[i] += dt * inv_I[i] * (net[i] - f)
        w = om[bit]
        nb = net[bit] - noise                        # the bit: its law's explicit part first
        if on != 0.0 and mode != 0:
            sg = 1.0 if w > 0 else -1.0
            nb -= slip_branch(T_C, T_B, c_v, f_T, w, sg)
        f = _side(thr[bit], w, nb + w / (dt * inv_I[bit]), om_s, ratio)
        w += dt * inv_I[bit] * (nb - f)
        if on != 0.0 and mode == 0:                  # inside the law's band T_F = c_s ω: implicit
            w /= 1.0 + dt * inv_I[bit] * c_s
        om[bit] = w
        new_mode = 0 if abs(w) < phi_c else (1 if w > 0 else -1)
        if on != 0.0 and new_mode != mode:
            events += 1
        mode = new_mode
        for i in range(n):
            phi[i] += dt * om[i]
        T_inf = -(b * u + cw * om[0]) / a
        TD = T_inf + (TD - T_inf) * ea
        e_new = _cost(phi, om, TD, t0 + (s + 1) * dt, xd0, omega_d, TD_d, meas, q_phi, q_om, q_TD)
        J += 0.5 * dt * (e_prev + e_new)
        e_prev = e_new
    return TD, J, events, mode


@njit
def _side(T_s, w, F, om_s, ratio):
    """The side friction [N m] on a node of threshold ``T_s`` turning at ``w`` [rad/s], Aarsnes &
    Shor's (2018) eqs. (20)–(22): ``F`` = F̃, the torque that brings the node to rest within the
    step (its net torque plus I ω / dt, eqs. 20–21), limited by (22) to ±T_s while |ω| ≤ ω_s
    and to ±r T_s above. So the friction stops a node it can stop and is never larger than that:
    the node's new speed has the sign of F̃ − f, and the friction never does positive work."""
    if T_s <= 0.0:
        return 0.0
    lim = T_s if abs(w) <= om_s else ratio * T_s
    return min(max(F, -lim), lim)


@njit
def _cost(phi, om, TD, t, xd0, omega_d, TD_d, meas, q_phi, q_om, q_TD):
    """εᵀQε at the measured nodes (Q diagonal)."""
    s = q_TD * (TD - TD_d) ** 2
    for j in range(meas.shape[0]):
        i = meas[j]
        ep = phi[i] - reference_at(xd0[j], omega_d, t)
        ew = om[i] - omega_d
        s += q_phi[j] * ep * ep + q_om[j] * ew * ew
    return s
