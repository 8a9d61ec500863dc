"""The step of the rig's speed loop and of its torque-feedback correction, written once: a plain
function of a state record (a float array) that :class:`drillctl.controllers.industry.PISpeed`
and :class:`~drillctl.controllers.industry.TorqueFeedback` call in Python and that the compiled
loop (:mod:`drillctl.sim.loop_kernel`) compiles as it is. The controller keeps its settings and
state in that record and hands the very array to the compiled loop, which updates it in place:
nothing is copied back after a run.

The record (:data:`ROW`, 16 floats): Kp [N m s/rad], Ki [N m/rad], g (torque -> drive input:
R_DC/K_e [V/(N m)], or 1 on a torque drive), k_ref (set-point change -> input: K_e [V s/rad] or
0), Ts [s], I (the integral of the speed error [rad]); then torque feedback's k_1 [N m/rad],
c_1 [N m s/rad], the high- and low-pass coefficients a_hp, a_lp [-], α [-], ζ [N m s/rad], the
filters' states hp, lp [N m], the last top torque τ_prev [N m] and 1.0 once it exists.
"""
from __future__ import annotations

__all__ = ["pi_step", "ROW", "I", "HP", "LP", "TAU_PREV", "HAS_PREV"]

ROW = 16
KP, KI, G, K_REF, TS, I, K1, C1, A_HP, A_LP, ALPHA, ZETA, HP, LP, TAU_PREV, HAS_PREV = range(ROW)


def pi_step(eps, n, torque_feedback, u_d, u_max, pi, info):
    """One sample of the PI speed loop on body 0 with conditional integration (the integral
    frozen while the unclipped input is beyond ±``u_max`` and the error pushes further), its
    set point shifted by torque feedback when ``torque_feedback``:

        Δω_ref = −α LP(HP(τ̃)) / ζ,   τ̃ = k_1 (ε_φ0 − ε_φ1) + c_1 (ε̇_0 − ε̇_1),

    first-order filters y_k = a (y_{k−1} + x_k − x_{k−1}) and y_k = a y_{k−1} + (1 − a) x_k.

    Parameters
    ----------
    eps : numpy.ndarray
        The error state ε of the chain of ``n`` bodies [rad, rad/s, N m].
    n : int
        Bodies of the chain (ε̇_0 is ``eps[n]``).
    torque_feedback : bool
        Whether the set point is shifted by the filtered top torque.
    u_d : float
        The operating-point input [V, or N m on a torque drive].
    u_max : float
        The drive's limit, for the conditional integration [V, or N m on a torque drive].
    pi : numpy.ndarray
        The state record (:data:`ROW` floats, the module's layout), updated in place.
    info : numpy.ndarray
        Two floats, written: Δω_ref [rad/s] and LP [N m].

    Returns
    -------
    float
        The drive input before saturation [V, or N m on a torque drive].
    """
    d_ref = 0.0
    if torque_feedback:
        tau = pi[K1] * (eps[0] - eps[1]) + pi[C1] * (eps[n] - eps[n + 1])
        prev = tau if pi[HAS_PREV] == 0.0 else pi[TAU_PREV]      # no kick at the first sample
        pi[HP] = pi[A_HP] * (pi[HP] + tau - prev)
        pi[LP] = pi[A_LP] * pi[LP] + (1 - pi[A_LP]) * pi[HP]
        pi[TAU_PREV] = tau
        pi[HAS_PREV] = 1.0
        d_ref = -pi[ALPHA] * pi[LP] / pi[ZETA]
    e = d_ref - eps[n]                                          # speed error of body 0 [rad/s]
    g = pi[G]                                                   # torque -> drive input
    base = u_d + pi[K_REF] * d_ref + g * pi[KP] * e
    trial = pi[I] + pi[TS] * e
    v = base + g * pi[KI] * trial
    if not ((v > u_max and e > 0) or (v < -u_max and e < 0)):  # conditional integration
        pi[I] = trial
    info[0] = d_ref
    info[1] = pi[LP]
    return base + g * pi[KI] * pi[I]
