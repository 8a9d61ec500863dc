"""The model's laws, each written once: plain functions of floats (numpy arrays where noted)
that the Python classes call and that the compiled kernels compile as they are
(:mod:`drillctl.plant.kernels` wraps each in :func:`drillctl.plant.jit.njit`). This module
imports no numba: the Python reference path and the schema use it without compiling anything.
``tests/test_one_definition.py`` fails if a second copy of one of these appears elsewhere.

- :func:`slip_branch` — the slipping branch of the friction law (1)
- :func:`sinusoid` — the torque a sin(ω t + phase) of Section 4.5
- :func:`reference_at` — the reference x_d(t) = x_d(0) + v_d t (13) of a stage
- :func:`saturate` — the voltage (or torque) limit, clip(u, ±u_max)
- :func:`drive_work` — the electrical energy (45) of one held sample
"""
from __future__ import annotations

import math

__all__ = ["slip_branch", "sinusoid", "reference_at", "saturate", "drive_work", "MAX_EXP_ARG"]

#: the slipping branch is extended analytically past its own direction, where its exponential
#: grows; the integrator's trial nodes can land far out there before the mode change is found.
#: The exponent is capped here, so a trial never overflows a float (e^700 ≈ 1e304). Inside the
#: branch's own region the exponent is ≤ 0 and the cap never acts.
MAX_EXP_ARG = 700.0


def slip_branch(T_C: float, T_B: float, c_v: float, f_T: float, omega: float, sign: float) -> float:
    """The slipping branch of (1) for direction ``sign`` (±1) at angular velocity ``omega``
    [rad/s]: sign (T_C + (T_B − T_C) e^(−c_v sign ω)) + f_T ω [N m], extended analytically to
    every ω so that it is smooth inside one mode (the exponent capped at :data:`MAX_EXP_ARG`).

    Parameters
    ----------
    T_C, T_B : float
        Coulomb and breakaway torques [N m].
    c_v : float
        Stribeck decay [s/rad].
    f_T : float
        Viscous coefficient [N m s/rad].
    omega : float
        Angular velocity [rad/s].
    sign : float
        Direction of slip, +1 or −1.

    Returns
    -------
    float
        The friction torque of the branch [N m].

    See Also
    --------
    drillctl.plant.kernels.slip_branch : this function compiled, as the kernels call it.

    Examples
    --------
    >>> math.isclose(slip_branch(60.0, 190.0, 0.05, 0.001, 10.0, 1), 60.0 + 130.0 * math.exp(-0.5) + 0.01)
    True
    >>> slip_branch(60.0, 190.0, 0.05, 0.001, -10.0, -1) == -slip_branch(60.0, 190.0, 0.05, 0.001, 10.0, 1)
    True
    """
    e = -c_v * (sign * omega)
    if MAX_EXP_ARG < e:                 # min(e, MAX_EXP_ARG) as Python evaluates it, compiled alike
        e = MAX_EXP_ARG
    return sign * (T_C + (T_B - T_C) * math.exp(e)) + f_T * omega


def sinusoid(amplitude: float, omega: float, phase: float, t: float) -> float:
    """a sin(ω t + phase) [N m] at time ``t`` [s]: the torque of Section 4.5, of amplitude
    ``amplitude`` [N m], angular frequency ``omega`` [rad/s] and ``phase`` [rad].

    Parameters
    ----------
    amplitude : float
        Amplitude a [N m].
    omega : float
        Angular frequency ω [rad/s].
    phase : float
        Phase at t = 0 [rad].
    t : float
        Time [s].

    Returns
    -------
    float
        The torque [N m].

    Examples
    --------
    >>> sinusoid(2.0, math.pi, 0.0, 0.5)
    2.0
    """
    return amplitude * math.sin(omega * t + phase)


def reference_at(x0, v, t: float):
    """x_d(t) = x0 + v t: the reference (13) at time ``t`` [s] of a stage whose reference is
    ``x0`` at t = 0 and moves at ``v`` per second (floats or numpy arrays of one shape).

    Parameters
    ----------
    x0 : float or numpy.ndarray
        The reference at t = 0 [rad, rad/s, N m: the state's units].
    v : float or numpy.ndarray
        Its rate of change, of x0's shape [the state's units per s].
    t : float
        Time [s].

    Returns
    -------
    float or numpy.ndarray
        x_d(t), of x0's shape [the state's units].

    Examples
    --------
    >>> reference_at(1.0, 2.0, 3.0)
    7.0
    """
    return x0 + v * t


def saturate(u: float, u_max: float) -> float:
    """clip(u, ±u_max): the drive's limit [V, or N m on a torque drive]; NaN stays NaN (as
    Python's ``min(max(u, -u_max), u_max)``).

    Parameters
    ----------
    u : float
        The commanded input [V, or N m on a torque drive].
    u_max : float
        The limit |u| ≤ u_max, in u's unit.

    Returns
    -------
    float
        u clipped to [−u_max, u_max].

    Examples
    --------
    >>> saturate(250.0, 200.0), saturate(-250.0, 200.0), saturate(12.5, 200.0)
    (200.0, -200.0, 12.5)
    >>> math.isnan(saturate(float("nan"), 200.0))
    True
    """
    if -u_max > u:
        u = -u_max
    if u_max < u:
        u = u_max
    return u


def drive_work(u: float, R_DC: float, Ts: float) -> float:
    """u² / R_DC · Ts [J]: the energy (45) the voltage ``u`` [V] held over one sample of ``Ts``
    [s] spends in the armature resistance ``R_DC`` [Ω].

    Parameters
    ----------
    u : float
        The held voltage [V].
    R_DC : float
        Armature resistance [Ω].
    Ts : float
        Sampling period [s].

    Returns
    -------
    float
        The energy of the sample [J].

    Examples
    --------
    >>> drive_work(10.0, 2.0, 0.01)
    0.5
    """
    return u * u / R_DC * Ts
