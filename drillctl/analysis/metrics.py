"""Scalar figures of merit of one run (Section 4 of the paper); numpy only.

The state is laid out as x = [φ_0..φ_{n-1}, φ̇_0..φ̇_{n-1}, T_D] (see :mod:`drillctl.plant.chain`),
so the angle error of body b is ε[:, b] and its velocity error ε[:, n + b].
"""
from __future__ import annotations

from typing import Any

import numpy as np

from ..plant.chain import Plant
from ..sim.simulate import Trace

__all__ = ["window_slice", "peak_to_peak", "converged", "settling_time", "summary_metrics", "bit_metrics",
           "BIT_METRICS", "EDGE",
           "CONVERGED_TOL", "SETTLE_TOL", "numeric_metric_names", "stick_slip_severity", "time_stuck",
           "STUCK_SPEED", "peak_current", "first_mode_period", "cycles_window", "CYCLES", "speed_error_cost",
           "surface_torque_p2p", "drive_energy", "steady", "STEADY_BAND"]

#: relative tolerance of a window's edges: a sample within EDGE·max(|t|, 1) of a window's start
#: counts as inside it, so that a window of exactly N·Ts holds N + 1 samples despite rounding
EDGE = 1e-9


def _edge_tol(t: float) -> float:
    return EDGE * max(abs(t), 1.0)


def window_slice(t: np.ndarray, window: float) -> slice:
    """The samples with t_k ≥ t_end − ``window``.

    Parameters
    ----------
    t : numpy.ndarray
        Sample times, increasing [s].
    window : float
        Length of the trailing window [s]; longer than the run means the whole run.

    Returns
    -------
    slice
        The samples of the window.

    Raises
    ------
    ValueError
        When ``window`` ≤ 0.

    Examples
    --------
    A window of 2 s at 0.5 s per sample holds its N + 1 = 5 samples, the edges included:

    >>> sl = window_slice(np.arange(11) * 0.5, 2.0)
    >>> sl.start, sl.stop, sl.stop - sl.start
    (6, 11, 5)
    """
    if window <= 0:
        raise ValueError(f"window must be > 0 s, got {window}")
    if len(t) == 0:
        return slice(0, 0)
    start = t[-1] - window
    return slice(int(np.searchsorted(t, start - _edge_tol(t[-1]), side="left")), len(t))


def _p2p(a: np.ndarray) -> float:
    return float(np.max(a) - np.min(a)) if a.size else float("nan")


def peak_to_peak(trace: Trace, body: int, window: float = 2.0) -> float:
    """Peak-to-peak of the angle error ε_φ of ``body`` over the last ``window`` seconds [rad].

    Parameters
    ----------
    trace : Trace
        The run.
    body : int
        Body index (0 = motor side).
    window : float, optional
        Length of the trailing window [s]; the whole run if it is shorter.

    Returns
    -------
    float
        max ε_φb − min ε_φb over the window [rad]; NaN for an empty trace.

    Examples
    --------
    >>> t, z = np.linspace(0.0, 2.0, 5), np.zeros((5, 5))             # [s]; x = [φ0, φ1, φ̇0, φ̇1, T_D]
    >>> x = z.copy(); x[:, 1] = [0.0, 0.3, -0.1, 0.2, 0.0]            # ε_φ1 [rad]
    >>> trace = Trace(t=t, x=x, eps=x, u=z[:, 0], f=z[:, :1], Jx=z[:, 0], Eu=z[:, 0],
    ...               ctrl_ns=np.zeros(5, dtype=np.int64), info={}, events=0)
    >>> round(peak_to_peak(trace, 1), 6), round(peak_to_peak(trace, 1, window=0.5), 6)
    (0.4, 0.2)
    """
    sl = window_slice(trace.t, window)
    return _p2p(trace.eps[sl, body])


#: a run has converged when every angle and velocity error moves by less than this over the
#: last 2 s [rad], [rad/s]: 0.3 % of the initial angle errors of the paper's scenarios (≈ 3 rad).
CONVERGED_TOL = 1e-2


def converged(trace: Trace, n_bodies: int, tol: float = CONVERGED_TOL, window: float = 2.0) -> bool:
    """Whether the run has settled on the reference.

    True when the status is ``ok``, the run is at least ``window`` long, and over the last
    ``window`` seconds the peak-to-peak of every angle error (≤ ``tol`` [rad]) and of every
    velocity error (≤ ``tol`` [rad/s]) is below ``tol``. A constant offset of the angle error
    counts as settled: the criterion is on the oscillation, not on the offset.

    Parameters
    ----------
    trace : Trace
        The run.
    n_bodies : int
        Number of bodies n of the chain (state size 2n + 1).
    tol : float, optional
        Threshold on each peak-to-peak [rad] and [rad/s].
    window : float, optional
        Length of the trailing window [s].

    Returns
    -------
    bool
        True when the run has settled.

    Examples
    --------
    A constant angle offset has settled; an oscillation of 0.02 rad peak-to-peak has not:

    >>> t, z = np.linspace(0.0, 2.0, 5), np.zeros((5, 5))             # [s]; x = [φ0, φ1, φ̇0, φ̇1, T_D]
    >>> x = z.copy(); x[:, 1] = 0.5                                   # ε_φ1 [rad]
    >>> trace = Trace(t=t, x=x, eps=x, u=z[:, 0], f=z[:, :1], Jx=z[:, 0], Eu=z[:, 0],
    ...               ctrl_ns=np.zeros(5, dtype=np.int64), info={}, events=0)
    >>> converged(trace, 2)
    True
    >>> x[:, 1] = [0.5, 0.51, 0.49, 0.5, 0.5]                       # the trace's ε_φ1 [rad]
    >>> converged(trace, 2)
    False
    """
    if trace.status != "ok" or len(trace.t) == 0:
        return False
    if trace.t[-1] - trace.t[0] < window * (1.0 - EDGE):
        return False
    sl = window_slice(trace.t, window)
    block = trace.eps[sl, : 2 * n_bodies]                      # φ and φ̇ errors, not T_D
    if not np.all(np.isfinite(block)):
        return False
    p2p = block.max(axis=0) - block.min(axis=0)
    return bool(np.all(p2p < tol))


#: angle errors below this count as "on the reference" for :func:`settling_time` [rad]
SETTLE_TOL = 0.01


def settling_time(trace: Trace, n_bodies: int, tol: float = SETTLE_TOL, after: float = 0.0) -> float:
    """First time t ≥ ``after`` [s] from which every angle error stays below ``tol`` [rad]
    until the end of the run [s]; NaN if it never settles.

    Parameters
    ----------
    trace : Trace
        The run.
    n_bodies : int
        Number of bodies n of the chain (the angle errors are ε[:, :n]).
    tol : float, optional
        Threshold on every |ε_φ| [rad].
    after : float, optional
        Earliest time considered [s].

    Returns
    -------
    float
        The settling time [s]; NaN if it never settles.

    Examples
    --------
    The last sample with |ε_φ| ≥ 0.01 rad is at t = 1 s, so the run has settled from the next,
    t = 1.5 s:

    >>> t, z = np.linspace(0.0, 2.0, 5), np.zeros((5, 5))             # [s]; x = [φ0, φ1, φ̇0, φ̇1, T_D]
    >>> x = z.copy(); x[:, 0] = [1.0, 0.2, 0.05, 0.001, 0.0]          # ε_φ0 [rad]
    >>> trace = Trace(t=t, x=x, eps=x, u=z[:, 0], f=z[:, :1], Jx=z[:, 0], Eu=z[:, 0],
    ...               ctrl_ns=np.zeros(5, dtype=np.int64), info={}, events=0)
    >>> settling_time(trace, 2)
    1.5
    """
    err = np.max(np.abs(trace.eps[:, :n_bodies]), axis=1)
    bad = np.nonzero((err >= tol) & (trace.t >= after - _edge_tol(after)))[0]
    if bad.size == 0:
        return after
    k = bad[-1] + 1
    return float(trace.t[k]) if k < trace.t.size else float("nan")


def _bit_speed(trace: Trace, n_bodies: int) -> np.ndarray:
    """Absolute speed of the last body (the bit) φ̇_{n-1} [rad/s]."""
    return trace.x[:, 2 * n_bodies - 1]


def stick_slip_severity(trace: Trace, n_bodies: int, window: float = 2.0) -> float:
    """Stick-slip severity (ω_max − ω_min) / (2 ω̄) of the bit speed over the last ``window``
    seconds [-], with the factor 2: 0 for a steady speed, 1 when the speed swings between 0 and
    twice its mean (a symmetric full stick-slip), above 1 when the swing exceeds twice the mean
    (the bit stuck for most of each cycle and slipping in short bursts faster than twice the
    mean, or turning backwards: minimum < 0); no upper bound. NaN for an empty trace or a mean
    speed ≤ 0 over the window.

    Parameters
    ----------
    trace : Trace
        The run.
    n_bodies : int
        Number of bodies n (the bit is body n − 1).
    window : float, optional
        Length of the trailing window [s]; the whole run if it is shorter.

    Returns
    -------
    float
        The severity [-]; NaN for an empty trace or a mean speed ≤ 0.

    Examples
    --------
    A bit speed between 0 and 20 rad/s around a mean of 10 rad/s is full stick-slip, severity 1:

    >>> t, z = np.linspace(0.0, 2.0, 5), np.zeros((5, 5))             # [s]; x = [φ0, φ1, φ̇0, φ̇1, T_D]
    >>> x = z.copy(); x[:, 3] = [10.0, 20.0, 10.0, 0.0, 10.0]         # φ̇1, the bit [rad/s]
    >>> trace = Trace(t=t, x=x, eps=x, u=z[:, 0], f=z[:, :1], Jx=z[:, 0], Eu=z[:, 0],
    ...               ctrl_ns=np.zeros(5, dtype=np.int64), info={}, events=0)
    >>> round(stick_slip_severity(trace, 2), 6)
    1.0
    """
    w = _bit_speed(trace, n_bodies)[window_slice(trace.t, window)]
    if w.size == 0 or not np.mean(w) > 0:
        return float("nan")
    return float((w.max() - w.min()) / (2.0 * w.mean()))


#: the bit counts as stuck below this speed [rad/s] (Simulator4nDOF's Detournay.cs threshold)
STUCK_SPEED = 0.1


def time_stuck(trace: Trace, n_bodies: int, threshold: float = STUCK_SPEED) -> float:
    """Time the bit spends stuck, |φ̇_{n-1}(t_k)| < ``threshold`` [rad/s], counted per sampling
    interval [t_k, t_{k+1}) [s] (so the start from rest counts); NaN for an empty trace.

    Parameters
    ----------
    trace : Trace
        The run.
    n_bodies : int
        Number of bodies n of the chain.
    threshold : float, optional
        Speed below which the bit is stuck [rad/s].

    Returns
    -------
    float
        Time stuck [s]; NaN for an empty trace.

    Examples
    --------
    The bit is below 0.1 rad/s at t = 0 and t = 1 s, each for one interval of 0.5 s:

    >>> t, z = np.linspace(0.0, 2.0, 5), np.zeros((5, 5))             # [s]; x = [φ0, φ1, φ̇0, φ̇1, T_D]
    >>> x = z.copy(); x[:, 3] = [0.0, 5.0, 0.05, 5.0, 5.0]            # φ̇1, the bit [rad/s]
    >>> trace = Trace(t=t, x=x, eps=x, u=z[:, 0], f=z[:, :1], Jx=z[:, 0], Eu=z[:, 0],
    ...               ctrl_ns=np.zeros(5, dtype=np.int64), info={}, events=0)
    >>> time_stuck(trace, 2)
    1.0
    """
    if trace.t.size == 0:
        return float("nan")
    stuck = np.abs(_bit_speed(trace, n_bodies)[:-1]) < threshold
    return float(np.sum(np.diff(trace.t)[stuck]))


def peak_current(trace: Trace, K_e: float) -> float:
    """Peak motor current max |T_D| / K_e [A] (T_D = K_e i, the last state); NaN when empty.

    Parameters
    ----------
    trace : Trace
        The run.
    K_e : float
        Motor constant [N m/A].

    Returns
    -------
    float
        The peak current [A]; NaN for an empty trace.

    Examples
    --------
    >>> t, z = np.linspace(0.0, 2.0, 5), np.zeros((5, 5))             # [s]; x = [φ0, φ1, φ̇0, φ̇1, T_D]
    >>> x = z.copy(); x[:, 4] = [0.0, 49.0, -98.0, 10.0, 0.0]         # T_D [N m]
    >>> trace = Trace(t=t, x=x, eps=x, u=z[:, 0], f=z[:, :1], Jx=z[:, 0], Eu=z[:, 0],
    ...               ctrl_ns=np.zeros(5, dtype=np.int64), info={}, events=0)
    >>> round(peak_current(trace, K_e=4.9), 6)                        # 98 N m / 4.9 N m/A [A]
    20.0
    """
    return float(np.max(np.abs(trace.x[:, -1])) / K_e) if trace.t.size else float("nan")


#: whole periods of the string's first mode in the window of the field metrics
#: (:func:`cycles_window`): at least two, so that a stick-slip cycle is seen whole
CYCLES = 2


def first_mode_period(plant: Plant) -> float:
    """2π / ω_1 [s], ω_1 the lowest natural frequency of the chain with body 0 clamped (the top
    drive as the velocity source a stiff speed loop makes it; the mode stick-slip rings in),
    undamped: √(λ_min(M⁻¹K)) over bodies 1..n−1.

    Parameters
    ----------
    plant : Plant
        The chain.

    Returns
    -------
    float
        The period [s].

    Examples
    --------
    Two bodies, the second of 1 kg m² on a 4 N m/rad spring: ω_1 = 2 rad/s, a period of π s.

    >>> round(first_mode_period(Plant(inertias=(1.0, 1.0), stiffness=(4.0,), damping=(0.0,))), 6)
    3.141593
    """
    _, _, K = plant.chain_matrices()
    I = np.asarray(plant.inertias[1:], dtype=float)
    s = 1.0 / np.sqrt(I)
    lam = np.linalg.eigvalsh(K[1:, 1:] * s[:, None] * s[None, :])      # M^-1/2 K M^-1/2, symmetric
    return float(2.0 * np.pi / np.sqrt(lam.min()))


def cycles_window(plant: Plant) -> float:
    """The window of the field metrics: :data:`CYCLES` whole periods of the first mode
    (:func:`first_mode_period`) [s] — 1.73 s on the paper's chain, 11 s on Well B: it follows
    the string, where a fixed 2 s window sees a fifth of a Well B cycle.

    Parameters
    ----------
    plant : Plant
        The chain.

    Returns
    -------
    float
        The window [s].
    """
    return CYCLES * first_mode_period(plant)


def speed_error_cost(trace: Trace, n_bodies: int) -> float:
    """∫ (ω_bit − ω_d)² dt over the run [rad²/s] (trapezoid on the samples; ε of the bit's
    speed); NaN for an empty trace.

    Parameters
    ----------
    trace : Trace
        The run.
    n_bodies : int
        Number of bodies n of the chain.

    Returns
    -------
    float
        The cost [rad²/s]; NaN for an empty trace.

    Examples
    --------
    A bit 2 rad/s behind its set-point for 2 s: 4 rad²/s² × 2 s = 8 rad²/s.

    >>> t, z = np.linspace(0.0, 2.0, 5), np.zeros((5, 5))             # [s]; x = [φ0, φ1, φ̇0, φ̇1, T_D]
    >>> x = z.copy(); x[:, 3] = -2.0                                  # ε of φ̇1, the bit [rad/s]
    >>> trace = Trace(t=t, x=x, eps=x, u=z[:, 0], f=z[:, :1], Jx=z[:, 0], Eu=z[:, 0],
    ...               ctrl_ns=np.zeros(5, dtype=np.int64), info={}, events=0)
    >>> speed_error_cost(trace, 2)
    8.0
    """
    if trace.t.size == 0:
        return float("nan")
    e2 = trace.eps[:, 2 * n_bodies - 1] ** 2
    return float(np.sum(0.5 * (e2[1:] + e2[:-1]) * np.diff(trace.t)))


def surface_torque_p2p(trace: Trace, window: float) -> float:
    """Peak-to-peak of the drive torque T_D (the surface torque) over the last ``window`` [N m].

    Parameters
    ----------
    trace : Trace
        The run.
    window : float
        Length of the trailing window [s].

    Returns
    -------
    float
        max T_D − min T_D over the window [N m]; NaN for an empty trace.
    """
    return _p2p(trace.x[window_slice(trace.t, window), -1])


def drive_energy(trace: Trace, n_bodies: int) -> float:
    """∫ T_D ω_0 dt [J]: the work the drive's torque does on the top of the string (trapezoid);
    NaN for an empty trace.

    Parameters
    ----------
    trace : Trace
        The run.
    n_bodies : int
        Number of bodies n of the chain.

    Returns
    -------
    float
        The work [J]; NaN for an empty trace.

    Examples
    --------
    100 N m at 3 rad/s for 2 s: 600 J.

    >>> t, z = np.linspace(0.0, 2.0, 5), np.zeros((5, 5))             # [s]; x = [φ0, φ1, φ̇0, φ̇1, T_D]
    >>> x = z.copy(); x[:, 2] = 3.0; x[:, 4] = 100.0
    >>> trace = Trace(t=t, x=x, eps=x, u=z[:, 0], f=z[:, :1], Jx=z[:, 0], Eu=z[:, 0],
    ...               ctrl_ns=np.zeros(5, dtype=np.int64), info={}, events=0)
    >>> drive_energy(trace, 2)
    600.0
    """
    if trace.t.size == 0:
        return float("nan")
    p = trace.x[:, -1] * trace.x[:, n_bodies]
    return float(np.sum(0.5 * (p[1:] + p[:-1]) * np.diff(trace.t)))


#: :func:`steady`'s band on the bit speed, a fraction of ω_d
STEADY_BAND = 0.1


def steady(trace: Trace, n_bodies: int, window: float, band: float = STEADY_BAND) -> bool:
    """Whether the bit turns steadily at the end: the run ended ``ok``, is at least ``window``
    long, and over its last ``window`` [s] the bit speed stays within ``band`` ω_d of ω_d (so
    it neither sticks nor slips). What "converged" means to a driller: :func:`converged` asks
    every angle and speed of the chain to stop moving by 0.01, which the field string's own
    higher modes (absent from the design model) never do.

    Parameters
    ----------
    trace : Trace
        The run.
    n_bodies : int
        Number of bodies n of the chain.
    window : float
        Length of the trailing window [s].
    band : float, optional
        Half-width of the band, a fraction of ω_d [-].

    Returns
    -------
    bool
        True when the bit turns steadily at the end.

    Examples
    --------
    >>> t, z = np.linspace(0.0, 2.0, 5), np.zeros((5, 5))             # [s]; x = [φ0, φ1, φ̇0, φ̇1, T_D]
    >>> x = z.copy(); x[:, 3] = 10.0; e = z.copy(); e[:, 3] = [0.0, 0.5, -0.9, 0.2, 0.0]
    >>> trace = Trace(t=t, x=x, eps=e, u=z[:, 0], f=z[:, :1], Jx=z[:, 0], Eu=z[:, 0],
    ...               ctrl_ns=np.zeros(5, dtype=np.int64), info={}, events=0)
    >>> steady(trace, 2, 2.0), steady(trace, 2, 2.0, band=0.05)       # ω_d = 10 rad/s
    (True, False)
    """
    if trace.status != "ok" or trace.t.size == 0 or trace.t[-1] - trace.t[0] < window * (1.0 - EDGE):
        return False
    j = 2 * n_bodies - 1
    sl = window_slice(trace.t, window)
    omega_d = abs(float(trace.x[-1, j] - trace.eps[-1, j]))
    err = trace.eps[sl, j]
    return bool(np.all(np.isfinite(err)) and np.abs(err).max() <= band * omega_d)


def numeric_metric_names(n_bodies: int) -> tuple[str, ...]:
    """The numeric keys of :func:`summary_metrics` for a chain of ``n_bodies`` bodies (what a
    scenario's ``paper:`` values may name).

    Parameters
    ----------
    n_bodies : int
        Number of bodies of the chain.

    Returns
    -------
    tuple of str
        The keys, in a fixed order.

    Examples
    --------
    >>> len(numeric_metric_names(4)), numeric_metric_names(4)[3:5]
    (16, ('p2p_body0', 'p2p_body3'))
    """
    return ("Jx", "Eu", "t_end", "p2p_body0", f"p2p_body{n_bodies - 1}", "ctrl_us", "events",
            "ssi", "t_stuck", "i_peak", "u_peak", "t_settle", "ssi_cycles", "Jw", "tq_p2p", "E_drive")


#: the summary's columns of a bit–rock run (:func:`bit_metrics`): mean ROP [m/s], WOB [N], TOB [N m]
BIT_METRICS = ("rop", "wob", "tob")


def bit_metrics(trace: Trace) -> dict[str, float]:
    """A bit-rock run's means over the run (:mod:`drillctl.plant.bitrock_step`); {} for any other.

    Parameters
    ----------
    trace : Trace
        The run.

    Returns
    -------
    dict of str to float
        The keys under Notes; empty for a run without a bit-rock interaction.

    Notes
    -----
    The keys:

    rop : mean rate of penetration U(T)/T [m/s] (U(0) = 0).
    wob : mean weight on bit over the run [N].
    tob : mean torque on bit over the run [N m].

    Examples
    --------
    >>> t, z = np.linspace(0.0, 2.0, 3), np.zeros((3, 5))
    >>> info = {"bit_position": np.array([0.0, 1e-3, 3e-3]), "bit_wob": np.array([0.0, 900.0, 1100.0]),
    ...         "bit_tob": np.array([0.0, 40.0, 60.0])}
    >>> trace = Trace(t=t, x=z, eps=z, u=z[:, 0], f=z[:, :1], Jx=z[:, 0], Eu=z[:, 0],
    ...               ctrl_ns=np.zeros(3, dtype=np.int64), info=info, events=0)
    >>> bit_metrics(trace)
    {'rop': 0.0015, 'wob': 1000.0, 'tob': 50.0}
    """
    U = trace.info.get("bit_position")
    if U is None or len(trace.t) < 2:
        return {}
    # samples 1..K hold the means over the intervals that end there: the run's mean is theirs
    means = (float(U[-1] - U[0]) / float(trace.t[-1] - trace.t[0]), float(np.mean(trace.info["bit_wob"][1:])),
             float(np.mean(trace.info["bit_tob"][1:])))
    return dict(zip(BIT_METRICS, means))


def summary_metrics(trace: Trace, plant: Plant, tol: float = CONVERGED_TOL, window: float = 2.0) -> dict[str, Any]:
    """The per-run numbers the paper reports for ``trace`` (a run on ``plant``), as a flat dict;
    ``tol`` [rad, rad/s] and ``window`` [s] are those of :func:`converged`.

    Parameters
    ----------
    trace : Trace
        The run.
    plant : Plant
        The chain it ran on.
    tol : float, optional
        Threshold of :func:`converged` [rad], [rad/s].
    window : float, optional
        Trailing window of :func:`converged` and the peak-to-peaks [s].

    Returns
    -------
    dict of str to Any
        The keys under Notes.

    Notes
    -----
    The keys:

    Jx : cost (44) at the end of the run [Q-weighted; rad² s + rad²/s for Q = diag(I, 0)].
    Eu : energy (45) at the end of the run [J].
    t_end : time of the last sample [s] (< T when the run diverged).
    p2p_body0 : peak-to-peak of the angle error of body 0 over the last ``window`` [rad].
    p2p_body{n-1} : the same for the last body [rad].
    converged : :func:`converged` with ``tol`` and ``window``.
    ctrl_us : mean wall time of one controller call [µs]; NaN when the calls were not timed
        (the compiled path of :func:`~drillctl.sim.simulate.simulate`, ``ctrl_ns`` −1).
    events : number of friction mode changes.
    ssi : :func:`stick_slip_severity` of the bit over the last ``window`` [-].
    t_stuck : :func:`time_stuck`, bit below :data:`STUCK_SPEED` [s].
    i_peak : :func:`peak_current` [A].
    u_peak : peak |u| [V].
    t_settle : :func:`settling_time` (every |ε_φ| < :data:`SETTLE_TOL` from then on) [s]; NaN if never.
    ssi_cycles : :func:`stick_slip_severity` over :func:`cycles_window`, whole periods of the
        string's first mode [-].
    Jw : :func:`speed_error_cost`, ∫ (ω_bit − ω_d)² dt [rad²/s].
    tq_p2p : :func:`surface_torque_p2p` over :func:`cycles_window` [N m].
    E_drive : :func:`drive_energy`, ∫ T_D ω_0 dt [J].
    steady : :func:`steady` over :func:`cycles_window`.

    Examples
    --------
    >>> t, z = np.linspace(0.0, 2.0, 5), np.zeros((5, 5))             # [s]; x = [φ0, φ1, φ̇0, φ̇1, T_D]
    >>> x = z.copy(); x[:, 1] = [0.0, 0.3, -0.1, 0.2, 0.0]            # ε_φ1 [rad]
    >>> trace = Trace(t=t, x=x, eps=x, u=z[:, 0], f=z[:, :1], Jx=z[:, 0], Eu=z[:, 0],
    ...               ctrl_ns=np.zeros(5, dtype=np.int64), info={}, events=0)
    >>> m = summary_metrics(trace, Plant(inertias=(1.0, 1.0), stiffness=(1.0,), damping=(0.0,)))
    >>> sorted(m) == sorted(numeric_metric_names(2) + ("converged", "steady"))
    True
    >>> round(m["p2p_body1"], 6), m["t_end"], m["events"], m["converged"]
    (0.4, 2.0, 0, False)
    """
    last, n = plant.n_bodies - 1, plant.n_bodies
    cycles = cycles_window(plant)
    return {
        "Jx": float(trace.Jx[-1]) if len(trace.Jx) else float("nan"),
        "Eu": float(trace.Eu[-1]) if len(trace.Eu) else float("nan"),
        "t_end": float(trace.t[-1]) if len(trace.t) else float("nan"),
        "p2p_body0": peak_to_peak(trace, 0, window),
        f"p2p_body{last}": peak_to_peak(trace, last, window),
        "converged": converged(trace, plant.n_bodies, tol, window),
        "ctrl_us": (float(np.mean(trace.ctrl_ns)) / 1e3 if len(trace.ctrl_ns) and trace.ctrl_ns.min() >= 0
                    else float("nan")),
        "events": int(trace.events),
        "ssi": stick_slip_severity(trace, plant.n_bodies, window),
        "t_stuck": time_stuck(trace, plant.n_bodies),
        # a torque drive has no motor current to speak of
        "i_peak": peak_current(trace, plant.K_e) if plant.drive_lag == 0 else float("nan"),
        "u_peak": float(np.max(np.abs(trace.u))) if len(trace.u) else float("nan"),
        "t_settle": settling_time(trace, plant.n_bodies) if len(trace.t) else float("nan"),
        "ssi_cycles": stick_slip_severity(trace, n, cycles),
        "Jw": speed_error_cost(trace, n),
        "tq_p2p": surface_torque_p2p(trace, cycles),
        "E_drive": drive_energy(trace, n),
        "steady": steady(trace, n, cycles),
    }
