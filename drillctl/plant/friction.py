"""Friction law (1) of the paper and its time-switched stages.

The law is continuous at |ω| = φ_c but its slope inside the sticking band is
``T_B/φ_c`` (≈ 2·10⁶ N m s for Table 2): the integrator treats the band as its own
linear mode, see :mod:`drillctl.plant.integrator`.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from .laws import MAX_EXP_ARG, sinusoid, slip_branch

__all__ = ["FrictionLaw", "Sinusoid", "FrictionSchedule", "STICK", "SLIP_POS", "SLIP_NEG", "DRIVEN",
           "STAGE_TOL", "check_stage_starts", "bad_stage_start", "MAX_EXP_ARG"]

# Friction modes of one body: inside the sticking band, or slipping in either direction.
STICK, SLIP_POS, SLIP_NEG = 0, 1, -1
#: the "mode" of a torque that is a function of time only (:class:`Sinusoid`): it never changes
DRIVEN = 2

#: a time within this of a stage's start counts as inside that stage [s], so that a start
#: time computed as k·Ts switches at sample k whatever the rounding of k·Ts
STAGE_TOL = 1e-12


def bad_stage_start(t_starts) -> tuple[int, str] | None:
    """(index, problem) of the first stage start time [s] that is wrong — the first is not 0,
    or one does not exceed the one before — or None.

    Parameters
    ----------
    t_starts : sequence of float
        Start time of each stage [s].

    Returns
    -------
    tuple of (int, str) or None
        The index of the first wrong start and the problem, or None.

    Examples
    --------
    >>> bad_stage_start((0.0, 2.0, 1.0))
    (2, 'stage t_start values must increase strictly (1 <= 2)')
    >>> bad_stage_start((0.0, 1.0)) is None
    True
    """
    if not len(t_starts) or t_starts[0] != 0.0:
        return 0, "the first stage must start at t_start = 0"
    for j in range(1, len(t_starts)):
        if t_starts[j] <= t_starts[j - 1]:
            return j, f"stage t_start values must increase strictly ({t_starts[j]:g} <= {t_starts[j - 1]:g})"
    return None


def check_stage_starts(t_starts) -> None:
    """Raise ValueError unless the stage start times begin at 0 and increase strictly [s].

    Parameters
    ----------
    t_starts : sequence of float
        Start time of each stage [s].

    Raises
    ------
    ValueError
        With the problem :func:`bad_stage_start` finds.

    Examples
    --------
    >>> check_stage_starts((1.0, 2.0))
    Traceback (most recent call last):
        ...
    ValueError: the first stage must start at t_start = 0
    """
    bad = bad_stage_start(t_starts)
    if bad is not None:
        raise ValueError(bad[1])


@dataclass(frozen=True)
class FrictionLaw:
    """Parameters of the friction law (1).

    Attributes
    ----------
    T_C : float
        Coulomb friction torque [N m].
    T_B : float
        Static (breakaway) friction torque [N m].
    c_v : float
        Stribeck steepness [s/rad].
    f_T : float
        Viscous friction coefficient [N m s/rad].
    phi_c : float
        Half-width of the sticking band [rad/s].

    Examples
    --------
    >>> law = FrictionLaw(T_C=60.0, T_B=190.0, c_v=0.05, f_T=0.001, phi_c=1e-4)   # Table 2
    >>> law.T_B - law.T_C                             # breakaway excess [N m]
    130.0
    """

    T_C: float
    T_B: float
    c_v: float
    f_T: float
    phi_c: float

    def __post_init__(self) -> None:
        if not self.phi_c > 0:
            raise ValueError(f"phi_c must be > 0 rad/s, got {self.phi_c}")
        for name in ("T_C", "T_B", "c_v", "f_T"):
            if not math.isfinite(getattr(self, name)):
                raise ValueError(f"{name} must be finite")

    @property
    def stick_slope(self) -> float:
        """Slope of the law inside the sticking band, c_s [N m s/rad].

        Examples
        --------
        The law is continuous at the band's edge, so c_s φ_c is the slipping torque there:

        >>> law = FrictionLaw(T_C=60.0, T_B=190.0, c_v=0.05, f_T=0.001, phi_c=1e-4)   # Table 2
        >>> math.isclose(law.stick_slope * law.phi_c, law.slip_branch(law.phi_c, 1))
        True
        """
        # (1), |ω| < φ_c: T_F = (ω/φ_c)(T_C + (T_B − T_C) e^(−c_v φ_c) + f_T φ_c)
        return self.slip_branch(self.phi_c, 1) / self.phi_c

    def slip_branch(self, omega: float, sign: int) -> float:
        """The slipping branch of (1) for direction ``sign`` (±1) at angular velocity ``omega``
        [rad/s], extended analytically to every ω so that it is smooth inside one mode [N m].

        Parameters
        ----------
        omega : float
            Angular velocity [rad/s].
        sign : int
            Direction of slip, +1 or −1.

        Returns
        -------
        float
            The branch's torque [N m] (:func:`drillctl.plant.laws.slip_branch`).

        Examples
        --------
        >>> law = FrictionLaw(T_C=60.0, T_B=190.0, c_v=0.05, f_T=0.001, phi_c=1e-4)   # Table 2
        >>> law.slip_branch(10.0, 1) == law.torque(10.0), law.slip_branch(-10.0, -1) == law.torque(-10.0)
        (True, True)
        """
        return slip_branch(self.T_C, self.T_B, self.c_v, self.f_T, omega, sign)

    def torque(self, omega: float) -> float:
        """Friction torque T_F(ω) of (1) [N m] for angular velocity ``omega`` [rad/s].

        Parameters
        ----------
        omega : float
            Angular velocity [rad/s].

        Returns
        -------
        float
            T_F(ω) [N m].

        Examples
        --------
        Outside the band (|ω| ≥ φ_c) T_F = T_C + (T_B − T_C) e^(−c_v ω) + f_T ω, and the law is odd:

        >>> law = FrictionLaw(T_C=60.0, T_B=190.0, c_v=0.05, f_T=0.001, phi_c=1e-4)   # Table 2
        >>> math.isclose(law.torque(10.0), 60.0 + 130.0 * math.exp(-0.05 * 10.0) + 0.001 * 10.0)
        True
        >>> law.torque(-10.0) == -law.torque(10.0), law.torque(0.0)
        (True, 0.0)
        """
        if abs(omega) >= self.phi_c:
            return self.slip_branch(omega, 1 if omega > 0 else -1)
        return omega * self.stick_slope

    def torque_array(self, omega: np.ndarray) -> np.ndarray:
        """Vectorised :meth:`torque`: T_F [N m] of every angular velocity in ``omega`` [rad/s].

        Parameters
        ----------
        omega : array_like
            Angular velocities [rad/s].

        Returns
        -------
        numpy.ndarray
            T_F of each [N m], of ``omega``'s shape.

        Examples
        --------
        >>> law = FrictionLaw(T_C=60.0, T_B=190.0, c_v=0.05, f_T=0.001, phi_c=1e-4)   # Table 2
        >>> omega = [-10.0, -1e-4, 0.0, 5e-5, 1e-4, 10.0]
        >>> np.allclose(law.torque_array(omega), [law.torque(w) for w in omega])
        True
        """
        omega = np.asarray(omega, dtype=float)
        return np.array([self.torque(float(w)) for w in omega.ravel()]).reshape(omega.shape)

    def torque_at(self, omega: float, t: float) -> float:
        """T_F [N m] at angular velocity ``omega`` [rad/s]; the law does not depend on the time
        ``t`` [s] (the common interface with :class:`Sinusoid`).

        Parameters
        ----------
        omega : float
            Angular velocity [rad/s].
        t : float
            Time [s] (unused).

        Returns
        -------
        float
            T_F(ω) [N m].

        Examples
        --------
        >>> law = FrictionLaw(T_C=60.0, T_B=190.0, c_v=0.05, f_T=0.001, phi_c=1e-4)   # Table 2
        >>> law.torque_at(10.0, t=3.0) == law.torque(10.0)
        True
        """
        return self.torque(omega)

    def operating_torque(self, omega_d: float) -> float:
        """The torque the operating point of (13) carries at set-point speed ``omega_d``:
        T_F(ω_d) [N m].

        Parameters
        ----------
        omega_d : float
            Set-point speed ω_d [rad/s].

        Returns
        -------
        float
            T_F(ω_d) [N m].

        Examples
        --------
        >>> law = FrictionLaw(T_C=60.0, T_B=190.0, c_v=0.05, f_T=0.001, phi_c=1e-4)   # Table 2
        >>> law.operating_torque(10.0) == law.torque(10.0)
        True
        """
        return self.torque(omega_d)

    def mode(self, omega: float) -> int:
        """Mode of a body moving at ``omega``: STICK inside the band, else the slip direction.

        Parameters
        ----------
        omega : float
            Angular velocity [rad/s].

        Returns
        -------
        int
            STICK, SLIP_POS or SLIP_NEG.

        Examples
        --------
        >>> law = FrictionLaw(T_C=60.0, T_B=190.0, c_v=0.05, f_T=0.001, phi_c=1e-4)   # Table 2
        >>> law.mode(0.5e-4), law.mode(1.0), law.mode(-1.0)   # STICK, SLIP_POS, SLIP_NEG
        (0, 1, -1)
        """
        if abs(omega) < self.phi_c:
            return STICK
        return SLIP_POS if omega > 0 else SLIP_NEG


@dataclass(frozen=True)
class Sinusoid:
    """A disturbance torque that is a function of time only: a sin(2π f t + phase) [N m]
    (Section 4.5 drives model (4), without a friction law, with it on body 3).

    It takes the place of a friction law in a stage and is measured like one; the operating
    point carries its mean, 0, so the controllers see the whole sinusoid as disturbance.

    Attributes
    ----------
    amplitude : float
        a [N m].
    frequency : float
        f [Hz].
    phase : float
        Phase at t = 0 [rad].

    Examples
    --------
    A quarter period after t = 0 the torque is at its amplitude; it has no friction modes and
    a zero mean:

    >>> s = Sinusoid(amplitude=2.0, frequency=5.0)
    >>> round(s.torque_at(0.0, t=0.05), 6), s.mode(10.0) == DRIVEN, s.operating_torque(10.0)
    (2.0, True, 0.0)
    """

    amplitude: float
    frequency: float
    phase: float = 0.0

    def __post_init__(self) -> None:
        for name in ("amplitude", "frequency", "phase"):
            if not math.isfinite(getattr(self, name)):
                raise ValueError(f"{name} must be finite")
        if not self.frequency > 0:
            raise ValueError(f"frequency must be > 0 Hz, got {self.frequency}")

    @property
    def omega(self) -> float:
        """Angular frequency 2π f [rad/s]."""
        return 2.0 * math.pi * self.frequency

    def torque_at(self, omega: float, t: float) -> float:
        """a sin(2π f t + phase) [N m] at time ``t`` [s], whatever the speed ``omega``.

        Parameters
        ----------
        omega : float
            Angular velocity [rad/s] (unused).
        t : float
            Time [s].

        Returns
        -------
        float
            The torque [N m].
        """
        return sinusoid(self.amplitude, self.omega, self.phase, t)

    def operating_torque(self, omega_d: float) -> float:
        """The mean of the sinusoid, 0 [N m]: the operating point does not follow it.

        Parameters
        ----------
        omega_d : float
            Set-point speed [rad/s] (unused).

        Returns
        -------
        float
            0.0 [N m].
        """
        return 0.0

    def mode(self, omega: float) -> int:
        """Always :data:`DRIVEN`: the torque has no friction modes.

        Parameters
        ----------
        omega : float
            Angular velocity [rad/s] (unused).

        Returns
        -------
        int
            DRIVEN.
        """
        return DRIVEN


@dataclass(frozen=True)
class FrictionSchedule:
    """Friction acting on one body, switched in time between stages.

    Attributes
    ----------
    body : int
        Index of the body the torque acts on (0 = motor side).
    t_starts : tuple of float
        Start time of each stage [s]; the first is 0, strictly increasing.
    laws : tuple of FrictionLaw or Sinusoid
        The friction law of each stage (or a :class:`Sinusoid` torque).

    Examples
    --------
    Table 3: one law until t = 1 s, another from then on (stages are half-open):

    >>> law1 = FrictionLaw(200.0, 210.0, 0.05, 0.001, 1e-4)
    >>> law2 = FrictionLaw(45.0, 310.5518, 0.05, 0.001, 1e-4)
    >>> fr = FrictionSchedule(body=3, t_starts=(0.0, 1.0), laws=(law1, law2))
    >>> fr.stage_at(0.5), fr.stage_at(1.0), fr.law_at(2.0) is law2
    (0, 1, True)
    """

    body: int
    t_starts: tuple[float, ...]
    laws: tuple[FrictionLaw | Sinusoid, ...]

    def __post_init__(self) -> None:
        if len(self.t_starts) != len(self.laws) or not self.laws:
            raise ValueError("a friction schedule needs one start time per stage and at least one stage")
        check_stage_starts(self.t_starts)

    @classmethod
    def constant(cls, body: int, law: FrictionLaw) -> "FrictionSchedule":
        """One ``law`` acting on ``body`` for the whole run (a single stage from t = 0).

        Parameters
        ----------
        body : int
            Index of the body the torque acts on (0 = motor side).
        law : FrictionLaw
            The law.

        Returns
        -------
        FrictionSchedule
            One stage from t = 0.

        Examples
        --------
        >>> law = FrictionLaw(T_C=60.0, T_B=190.0, c_v=0.05, f_T=0.001, phi_c=1e-4)   # Table 2
        >>> fr = FrictionSchedule.constant(3, law)
        >>> fr.body, fr.t_starts, fr.law_at(100.0) is law
        (3, (0.0,), True)
        """
        return cls(body=body, t_starts=(0.0,), laws=(law,))

    def stage_at(self, t: float) -> int:
        """Index of the stage active at time ``t`` [s] (stages are half-open [t_s, t_next)).

        Parameters
        ----------
        t : float
            Time [s].

        Returns
        -------
        int
            Index of the stage active at ``t``.

        Examples
        --------
        >>> law = FrictionLaw(60.0, 190.0, 0.05, 0.001, 1e-4)
        >>> fr = FrictionSchedule(body=3, t_starts=(0.0, 1.0, 2.0), laws=(law, law, law))
        >>> [fr.stage_at(t) for t in (0.0, 0.999, 1.0, 1.5, 2.0, 9.0)]
        [0, 0, 1, 1, 2, 2]
        """
        idx = 0
        for j, ts in enumerate(self.t_starts):
            if t >= ts - STAGE_TOL:
                idx = j
        return idx

    def law_at(self, t: float) -> FrictionLaw:
        """The law of the stage active at time ``t`` [s].

        Parameters
        ----------
        t : float
            Time [s].

        Returns
        -------
        FrictionLaw or Sinusoid
            The law of the stage active at ``t``.

        Examples
        --------
        >>> law1, law2 = FrictionLaw(60.0, 190.0, 0.05, 0.001, 1e-4), FrictionLaw(100.0, 160.0, 0.05, 0.001, 1e-4)
        >>> fr = FrictionSchedule(body=3, t_starts=(0.0, 1.0), laws=(law1, law2))
        >>> fr.law_at(0.5) is law1, fr.law_at(1.0) is law2
        (True, True)
        """
        return self.laws[self.stage_at(t)]
