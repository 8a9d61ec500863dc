"""What a run integrates, one class per plant kind: the lumped chain the controllers are designed
on, the refined chain of Section 4.7, the distributed field string (Aarsnes & Shor) or the lumped
chain drilling under the bit–rock law (Richard, Germay & Detournay). A :class:`~drillctl.sim.simulate.Problem`
is given its truth (the lumped chain by default); the closed loop asks it for the plant, the frictions
on its bodies, the weight of Jx, the model's state in its state (:meth:`Truth.integrated`), the
integrator and the operating point, and never asks which kind it is.

Each truth holds only what its kind adds to the problem (the refinement, the string, the bit), so a
problem changed by :func:`dataclasses.replace` keeps a truth that agrees with it.
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING, Callable, NamedTuple

import numpy as np

from ..plant.chain import Plant, reference
from ..plant.friction import FrictionSchedule
from ..plant.integrator import HybridIntegrator, check_substeps

if TYPE_CHECKING:
    from ..plant.bitrock import BitRock
    from ..plant.distributed import FieldString
    from ..plant.refined import Refinement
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
        """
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
    """The refined chain of Section 4.7 in place of the model: its frictions on the refined chain's
    nodes of the model's bodies, Jx weighed by ``refinement.Q``, the model read at ``refinement.measure``.

    Attributes
    ----------
    refinement : Refinement
        The refined chain (:func:`~drillctl.plant.refined.refine`).
    """

    refinement: "Refinement"

    def integrated(self, problem: "Problem") -> Integrated:
        """The refined chain for ``problem`` (see :meth:`Truth.integrated`).

        Parameters
        ----------
        problem : Problem
            The run's problem, on the model the chain refines.

        Returns
        -------
        Integrated
            ``refinement.plant``, the frictions on its nodes, ``refinement.Q`` and ``refinement.measure``.
        """
        r = self.refinement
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
    """The lumped chain drilling under the bit–rock law with its axial motion; the problem's
    frictions are then its one schedule, the BitRock as its law.

    Attributes
    ----------
    bit : BitRock
        The law, the bit and the hook (:class:`~drillctl.plant.bitrock.BitRock`).
    """

    bit: "BitRock"
    compiled = False
    records_bit = True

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

        return BitRockIntegrator(problem.plant, self.bit, problem.omega_d, problem.Ts, problem.Q)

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
