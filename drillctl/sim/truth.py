"""What a run integrates, one class per plant kind: the lumped chain the controllers are designed
on, the refined chain of Section 4.7, the distributed field string (Aarsnes & Shor) or the lumped
chain drilling under the bit–rock law (Richard, Germay & Detournay). A :class:`~drillctl.sim.simulate.Problem`
is given its truth (the lumped chain by default); the closed loop asks it for the plant, the frictions
on its bodies, the weight of Jx, the model's state in its state (:meth:`Truth.integrated`), the
integrator and the operating point, and never asks which kind it is.

A lumped, refined or bit–rock truth holds only what its kind adds to the problem (how to refine the
chain; that the bit drills), and builds the rest from the problem's plant, frictions and Q, so a
problem changed by :func:`dataclasses.replace` keeps a truth that agrees with it. A field truth
holds the string, which the problem's plant is the design model of (``string.model_plant()``).
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING, Callable, NamedTuple

import numpy as np

from ..plant.bitrock import BitRock
from ..plant.chain import Plant, reference
from ..plant.friction import FrictionSchedule
from ..plant.integrator import HybridIntegrator, check_substeps
from ..plant.refined import refine

if TYPE_CHECKING:
    from ..plant.distributed import FieldString
    from .simulate import Problem

__all__ = ["Truth", "Lumped", "Refined", "Field", "BitRockDrilling", "Integrated"]


class Integrated(NamedTuple):
    """The plant a run integrates, as the closed loop needs it.

    Attributes
    ----------
    plant : Plant
        The chain that is integrated.
    frictions : tuple of FrictionSchedule
        The problem's frictions, on the bodies (or nodes) of ``plant``.
    Q : numpy.ndarray
        The weight of Jx (44) on the integrated state.
    measure : numpy.ndarray or None
        The index of the model's state in the integrated state; None when they are the same.
    """

    plant: Plant
    frictions: tuple[FrictionSchedule, ...]
    Q: np.ndarray
    measure: np.ndarray | None


def _refuse_bit_rock(truth: "Truth", problem: "Problem") -> None:
    """Raise ValueError when a friction of ``problem`` is the bit–rock law, which only
    :class:`BitRockDrilling` integrates."""
    if any(isinstance(law, BitRock) for fr in problem.frictions for law in fr.laws):
        raise ValueError(f"a bit-rock friction law needs truth=BitRockDrilling(), not {type(truth).__name__}()")


def _moved(frictions: tuple[FrictionSchedule, ...], body_of: Callable[[int], int]) -> tuple[FrictionSchedule, ...]:
    """``frictions`` with each schedule on the body ``body_of`` gives for its own."""
    return tuple(FrictionSchedule(body=body_of(fr.body), t_starts=fr.t_starts, laws=fr.laws) for fr in frictions)


@dataclass(frozen=True)
class Truth:
    """The plant a run integrates and how; this base integrates the problem's own chain."""

    #: whether the compiled loop (:mod:`drillctl.sim.fastloop`) can integrate this plant
    compiled = True
    #: whether a sample records the bit's ROP, WOB, TOB, depth of cut and delay
    records_bit = False
    #: the distributed string the controllers may be designed for (:attr:`Design.field`); None here
    string = None

    def integrated(self, problem: "Problem") -> Integrated:
        """What is integrated for ``problem``.

        Parameters
        ----------
        problem : Problem
            The run's problem (its model plant, frictions and Q).

        Returns
        -------
        Integrated
            The plant, the frictions on it, the weight of Jx and the model's state index.

        Raises
        ------
        ValueError
            When a friction is the bit–rock law, which only :class:`BitRockDrilling` integrates.
        """
        _refuse_bit_rock(self, problem)
        return Integrated(problem.plant, problem.frictions, problem.Q, None)

    def integrator(self, problem: "Problem", fast: bool):
        """The integrator of this plant for ``problem``.

        Parameters
        ----------
        problem : Problem
            The run's problem (Ts, sub-steps, set point).
        fast : bool
            Whether the smooth sub-steps run in the compiled kernel.

        Returns
        -------
        HybridIntegrator
            The hybrid integrator of the chain (:mod:`drillctl.plant.integrator`).
        """
        plant, frictions, Q, _ = problem.integrated
        check_substeps(plant, frictions, problem.Ts, problem.substeps)
        return HybridIntegrator(plant, tuple(fr.body for fr in frictions), problem.Ts, problem.substeps, Q, fast=fast)

    @property
    def reference_of(self) -> Callable:
        """The operating point (13) of a stage: ``(plant, omega_d, laws, bodies) -> Reference``."""
        return reference

    def initial_state(self, integ, x0: np.ndarray, laws: tuple, at_rest: bool):
        """The integrator's state at t = 0.

        Parameters
        ----------
        integ : object
            The integrator :meth:`integrator` made.
        x0 : numpy.ndarray
            The integrated plant's state at t = 0 [rad, rad/s, N m]: zero, or the operating point.
        laws : tuple
            The friction laws at t = 0.
        at_rest : bool
            Whether ``x0`` is the state at rest (else the operating point).

        Returns
        -------
        object
            The integrator's state (``integ.initial_state(x0, laws)``).
        """
        return integ.initial_state(x0, laws)


class Lumped(Truth):
    """The design model itself (the paper's runs): what a problem integrates unless told otherwise."""


@dataclass(frozen=True)
class Refined(Truth):
    """The refined chain of Section 4.7 in place of the model (:func:`~drillctl.plant.refined.refine`
    of the problem's plant and Q): its frictions on the refined chain's nodes of the model's bodies,
    Jx weighed by the refinement's Q, the model read at its ``measure``.

    Attributes
    ----------
    elements : int
        m ≥ 1 elements per interior segment.
    reading : str
        One of :data:`~drillctl.plant.refined.READINGS`.
    interior_q : str
        One of :data:`~drillctl.plant.refined.INTERIOR_Q`.
    """

    elements: int
    reading: str
    interior_q: str = "per_element"

    def integrated(self, problem: "Problem") -> Integrated:
        """The refined chain of ``problem``'s plant (see :meth:`Truth.integrated`).

        Parameters
        ----------
        problem : Problem
            The run's problem, on the model the chain refines.

        Returns
        -------
        Integrated
            The refined plant, the frictions on its nodes, its Q and its ``measure``.
        """
        _refuse_bit_rock(self, problem)
        r = refine(problem.plant, self.elements, self.reading, problem.Q, self.interior_q)
        return Integrated(r.plant, _moved(problem.frictions, r.node_of_body.__getitem__), r.Q, r.measure)


@dataclass(frozen=True)
class Field(Truth):
    """The distributed field string (:class:`~drillctl.plant.distributed.FieldString`): its chain
    with the friction on its bit cell, measured at its nodes nearest the model's bodies; the
    problem's plant is then the string's design model (``string.model_plant()``).

    Attributes
    ----------
    string : FieldString
        The string, its drive and its side friction.
    """

    string: "FieldString"
    compiled = False

    def __post_init__(self) -> None:
        if self.string is None:                         # the base's class attribute is no default here
            raise TypeError("Field(string) needs the string: a drillctl.plant.distributed.FieldString")

    def integrated(self, problem: "Problem") -> Integrated:
        """The string's chain for ``problem`` (see :meth:`Truth.integrated`).

        Parameters
        ----------
        problem : Problem
            The run's problem (its frictions, on the model's bit, and Q).

        Returns
        -------
        Integrated
            ``string.chain_plant()``, the frictions on its bit cell, the problem's Q and ``string.measure_index()``.
        """
        _refuse_bit_rock(self, problem)
        fs = self.string
        bit = fs.string.cells
        return Integrated(fs.chain_plant(), _moved(problem.frictions, lambda body: bit), problem.Q, fs.measure_index())

    def integrator(self, problem: "Problem", fast: bool):
        """The field string's integrator (:class:`~drillctl.plant.distributed.FieldIntegrator`).

        Parameters
        ----------
        problem : Problem
            The run's problem (its Q).
        fast : bool
            Unused: the string's solver is always compiled.

        Returns
        -------
        FieldIntegrator
            Its integrator.
        """
        from ..plant.distributed import FieldIntegrator

        return FieldIntegrator(self.string, problem.Q)

    @property
    def reference_of(self) -> Callable:
        """The string's operating point (:func:`~drillctl.plant.distributed.field_reference`)."""
        from ..plant.distributed import field_reference

        fs = self.string
        return lambda plant, omega_d, laws, bodies: field_reference(fs, omega_d, laws, bodies)


@dataclass(frozen=True)
class BitRockDrilling(Truth):
    """The lumped chain drilling under the bit–rock law with its axial motion: the problem's
    frictions are one schedule whose one law is the :class:`~drillctl.plant.bitrock.BitRock` (the
    law, the bit and the hook)."""

    compiled = False
    records_bit = True

    @staticmethod
    def bit_of(problem: "Problem") -> BitRock:
        """The bit that drills in ``problem``.

        Parameters
        ----------
        problem : Problem
            The run's problem.

        Returns
        -------
        BitRock
            Its one friction's one law.

        Raises
        ------
        ValueError
            When the frictions are not one schedule of one BitRock.
        """
        laws = [law for fr in problem.frictions for law in fr.laws]
        if len(laws) != 1 or not isinstance(laws[0], BitRock):
            raise ValueError("truth=BitRockDrilling() needs one friction whose one law is a BitRock, got "
                             f"{', '.join(type(law).__name__ for law in laws)}")
        return laws[0]

    def integrated(self, problem: "Problem") -> Integrated:
        """The problem's own chain (see :meth:`Truth.integrated`), its friction the drilling bit.

        Parameters
        ----------
        problem : Problem
            The run's problem.

        Returns
        -------
        Integrated
            The problem's plant, frictions and Q.
        """
        self.bit_of(problem)
        return Integrated(problem.plant, problem.frictions, problem.Q, None)

    def integrator(self, problem: "Problem", fast: bool):
        """The fixed-step integration of the coupled axial–torsional motion
        (:class:`~drillctl.plant.bitrock_step.BitRockIntegrator`).

        Parameters
        ----------
        problem : Problem
            The run's problem (its chain, set point, Ts and Q).
        fast : bool
            Unused.

        Returns
        -------
        BitRockIntegrator
            Its integrator.
        """
        from ..plant.bitrock_step import BitRockIntegrator

        return BitRockIntegrator(problem.plant, self.bit_of(problem), problem.omega_d, problem.Ts, problem.Q)

    def initial_state(self, integ, x0: np.ndarray, laws: tuple, at_rest: bool):
        """The bit at t = 0 on the profile of steady drilling, its axial speed 0 at rest, else
        that of steady drilling (see :meth:`Truth.initial_state`).

        Parameters
        ----------
        integ : BitRockIntegrator
            The integrator.
        x0 : numpy.ndarray
            The chain's state at t = 0.
        laws : tuple
            Unused.
        at_rest : bool
            Whether the run starts at rest.

        Returns
        -------
        BitRockState
            The state at t = 0.
        """
        return integ.initial_state(x0, laws, V0=0.0 if at_rest else integ.steady.V)
