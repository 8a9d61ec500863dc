"""Which friction laws and which operating point are in force at a time t.

The friction schedules switch their laws at stage starts; the operating point x_d(t), u_d of
(13)-(14) follows the laws in force (it depends on T_F(ω_d)). Both are looked up once per
stage, not once per sample, and the integration of a sampling interval is split where a stage
starts (:meth:`StageTable.segments`).
"""
from __future__ import annotations

from bisect import bisect_right
from dataclasses import dataclass

from .chain import Plant, Reference, reference
from .friction import STAGE_TOL, FrictionLaw, FrictionSchedule

__all__ = ["Stage", "StageTable"]


@dataclass(frozen=True)
class Stage:
    """What is in force between two stage starts.

    Attributes
    ----------
    laws : tuple of FrictionLaw
        The friction law of each friction torque.
    ref : Reference
        The operating point for these laws.

    Examples
    --------
    >>> law = FrictionLaw(60.0, 190.0, 0.05, 0.001, 1e-4)           # Table 2
    >>> stage = Stage(laws=(law,), ref=reference(Plant(), 10.0, (law,), (3,)))
    >>> float(stage.ref.friction_d[0]) == law.torque(10.0)          # T_F(ω_d) [N m]
    True
    """

    laws: tuple[FrictionLaw, ...]
    ref: Reference


class StageTable:
    """The stages of a set of friction schedules ``frictions`` on ``plant`` at set-point speed
    ``omega_d`` [rad/s]; stage starts are half-open, [t_s, t_next), within :data:`STAGE_TOL`.

    Parameters
    ----------
    plant : Plant
        The lumped chain the operating points are computed on.
    omega_d : float
        Set-point speed ω_d [rad/s].
    frictions : tuple of FrictionSchedule
        The friction schedules; their stage starts split the time axis.
    reference_of : callable, optional
        ``reference_of(plant, omega_d, laws, bodies)`` computes a stage's operating point
        (default :func:`~drillctl.plant.chain.reference`; a distributed string has its own).

    Attributes
    ----------
    bodies : tuple of int
        The friction body of each schedule.
    breaks : list of float
        Every stage start after t = 0, sorted [s].

    Examples
    --------
    Table 3 switches the law on body 3 at t = 1 s; both laws give the same T_F(ω_d), so the two
    stages share the operating point:

    >>> law1 = FrictionLaw(200.0, 210.0, 0.05, 0.001, 1e-4)
    >>> law2 = FrictionLaw(45.0, 310.5518, 0.05, 0.001, 1e-4)
    >>> table = StageTable(Plant(), 10.0, (FrictionSchedule(3, (0.0, 1.0), (law1, law2)),))
    >>> table.at(0.5).laws[0] is law1, table.at(1.0).laws[0] is law2
    (True, True)
    >>> abs(table.at(0.5).ref.u_d - table.at(1.0).ref.u_d) < 1e-3       # u_d [V]
    True
    """

    def __init__(self, plant: Plant, omega_d: float, frictions: tuple[FrictionSchedule, ...],
                 reference_of=reference):
        """Tabulate the stages of ``frictions`` (see the class's Parameters)."""
        self.plant, self.omega_d, self.frictions = plant, omega_d, tuple(frictions)
        self._reference = reference_of
        self.bodies = tuple(fr.body for fr in self.frictions)
        #: every stage start after t = 0, sorted [s]
        self.breaks = sorted({t for fr in self.frictions for t in fr.t_starts if t > 0})
        # the laws in force at t depend only on how many stage starts t has passed
        self._passed_at = [b - STAGE_TOL for b in self.breaks]
        self._stages: dict[int, Stage] = {}

    def at(self, t: float) -> Stage:
        """The stage in force at time ``t`` [s].

        Parameters
        ----------
        t : float
            Time [s].

        Returns
        -------
        Stage
            The laws and operating point in force at ``t`` (built once per stage).

        See Also
        --------
        drillctl.plant.hybrid_kernel._stage_at : the compiled loop's lookup of the stage index.

        Examples
        --------
        >>> law1 = FrictionLaw(60.0, 190.0, 0.05, 0.001, 1e-4)
        >>> law2 = FrictionLaw(100.0, 160.0, 0.05, 0.001, 1e-4)
        >>> table = StageTable(Plant(), 10.0, (FrictionSchedule(3, (0.0, 2.0), (law1, law2)),))
        >>> table.at(1.0).laws[0] is law1, table.at(2.0).laws[0] is law2, table.at(0.0) is table.at(1.9)
        (True, True, True)
        """
        i = bisect_right(self._passed_at, t)
        stage = self._stages.get(i)
        if stage is None:
            laws = tuple(fr.law_at(t) for fr in self.frictions)
            stage = self._stages[i] = Stage(laws, self._reference(self.plant, self.omega_d, laws, self.bodies))
        return stage

    def segments(self, t0: float, t1: float) -> list[tuple[float, float, Stage]]:
        """[t0, t1] split where a stage starts strictly inside it.

        Parameters
        ----------
        t0, t1 : float
            Start and end of the interval [s].

        Returns
        -------
        list of (float, float, Stage)
            (start [s], end [s], stage in force) of each piece, in order.

        Examples
        --------
        >>> law1 = FrictionLaw(60.0, 190.0, 0.05, 0.001, 1e-4)
        >>> law2 = FrictionLaw(100.0, 160.0, 0.05, 0.001, 1e-4)
        >>> table = StageTable(Plant(), 10.0, (FrictionSchedule(3, (0.0, 1.0), (law1, law2)),))
        >>> [(a, b, stage.laws[0] is law2) for a, b, stage in table.segments(0.995, 1.005)]
        [(0.995, 1.0, False), (1.0, 1.005, True)]
        >>> len(table.segments(0.5, 0.505))
        1
        """
        ends = [b for b in self.breaks if t0 + STAGE_TOL < b < t1 - STAGE_TOL] + [t1]
        out, a = [], t0
        for b in ends:
            out.append((a, b, self.at(a)))
            a = b
        return out
