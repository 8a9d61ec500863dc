"""What a run integrates, one class per plant kind: the lumped chain the controllers are designed
on, the refined chain of Section 4.7, the distributed field string (Aarsnes & Shor) or the lumped
chain drilling under the bit–rock law (Richard, Germay & Detournay). :attr:`Problem.truth
<drillctl.sim.simulate.Problem.truth>` picks the one of a problem, once; the closed loop asks it
for the plant, the frictions on its bodies, the weight of Jx, the model's state in its state, the
integrator and the operating point, and never asks which kind it is.
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING, Callable

import numpy as np

from ..plant.chain import Plant, reference
from ..plant.friction import FrictionSchedule
from ..plant.integrator import HybridIntegrator, check_substeps

if TYPE_CHECKING:
    from ..plant.bitrock import BitRock
    from ..plant.distributed import FieldString
    from .simulate import Problem

__all__ = ["Truth", "Lumped", "Refined", "Field", "BitRockDrilling", "truth_of"]


@dataclass(frozen=True)
class Truth:
    """The plant a run integrates and how; this base is the lumped chain itself.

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
    measure: np.ndarray | None = None

    #: whether the compiled loop (:mod:`drillctl.sim.fastloop`) can integrate this plant
    compiled = True
    #: whether a sample records the bit's ROP, WOB, TOB, depth of cut and delay
    records_bit = False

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
        check_substeps(self.plant, self.frictions, problem.Ts, problem.substeps)
        return HybridIntegrator(self.plant, tuple(fr.body for fr in self.frictions), problem.Ts, problem.substeps,
                                self.Q, fast=fast)

    @property
    def reference_of(self) -> Callable:
        """The operating point (13) of a stage: ``(plant, omega_d, laws, bodies) -> Reference``."""
        return reference


class Lumped(Truth):
    """The design model itself (the paper's runs).

    Attributes
    ----------
    plant : Plant
        The problem's chain, the one the controllers are designed on.
    frictions : tuple of FrictionSchedule
        The problem's frictions.
    Q : numpy.ndarray
        The problem's Q, the weight of Jx (44).
    measure : None
        The model's state is the integrated state.
    """


class Refined(Truth):
    """The refined chain of Section 4.7 in place of the model (``Problem.refined``).

    Attributes
    ----------
    plant : Plant
        The refined chain ``refined.plant``.
    frictions : tuple of FrictionSchedule
        The problem's frictions, moved to the refined chain's nodes of the model's bodies.
    Q : numpy.ndarray
        ``refined.Q``, the weight of Jx (44) on the refined state.
    measure : numpy.ndarray
        ``refined.measure``: the index of the model's state in the refined state.
    """


@dataclass(frozen=True)
class Field(Truth):
    """The distributed field string (:class:`~drillctl.plant.distributed.FieldString`), measured at its
    nodes nearest the model's bodies.

    Attributes
    ----------
    plant : Plant
        The string's chain (``chain_plant()``).
    frictions : tuple of FrictionSchedule
        The problem's frictions, moved to the string's bit cell.
    Q : numpy.ndarray
        The problem's Q, the weight of Jx (44).
    measure : numpy.ndarray
        The string's nodes nearest the model's bodies (``measure_index()``).
    string : FieldString
        The string, its drive and its side friction.
    """

    string: "FieldString | None" = None
    compiled = False

    def integrator(self, problem: "Problem", fast: bool):
        """The field string's integrator (:class:`~drillctl.plant.distributed.FieldIntegrator`).

        Parameters
        ----------
        problem : Problem
            The run's problem (unused: the string carries its own step).
        fast : bool
            Unused: the string's solver is always compiled.

        Returns
        -------
        FieldIntegrator
            Its integrator.
        """
        from ..plant.distributed import FieldIntegrator

        return FieldIntegrator(self.string, self.Q)

    @property
    def reference_of(self) -> Callable:
        """The string's operating point (:func:`~drillctl.plant.distributed.field_reference`)."""
        from ..plant.distributed import field_reference

        fs = self.string
        return lambda plant, omega_d, laws, bodies: field_reference(fs, omega_d, laws, bodies)


@dataclass(frozen=True)
class BitRockDrilling(Truth):
    """The lumped chain drilling under the bit–rock law with its axial motion
    (:class:`~drillctl.plant.bitrock.BitRock`).

    Attributes
    ----------
    plant : Plant
        The chain that drills: the problem's, or its refined chain.
    frictions : tuple of FrictionSchedule
        The problem's one schedule, the BitRock as its law (moved to the refined chain's node of its
        body when refined).
    Q : numpy.ndarray
        The weight of Jx (44) on the integrated state (the problem's, or ``refined.Q``).
    measure : numpy.ndarray or None
        The index of the model's state in the integrated state; None on the lumped chain.
    bit : BitRock
        The law, the bit and the hook.
    """

    bit: "BitRock | None" = None
    compiled = False
    records_bit = True

    def integrator(self, problem: "Problem", fast: bool):
        """The fixed-step integration of the coupled axial–torsional motion
        (:class:`~drillctl.plant.bitrock_step.BitRockIntegrator`).

        Parameters
        ----------
        problem : Problem
            The run's problem (set point, Ts).
        fast : bool
            Unused.

        Returns
        -------
        BitRockIntegrator
            Its integrator.
        """
        from ..plant.bitrock_step import BitRockIntegrator

        return BitRockIntegrator(self.plant, self.bit, problem.omega_d, problem.Ts, self.Q)


def truth_of(problem: "Problem") -> Truth:
    """The truth of ``problem``: its distributed string; else its refined chain or its own, drilling
    under its bit–rock law when it has one.

    Parameters
    ----------
    problem : Problem
        The problem.

    Returns
    -------
    Truth
        What its runs integrate.
    """
    if problem.distributed is not None:
        fs = problem.distributed
        bit = fs.string.cells
        frictions = tuple(FrictionSchedule(body=bit, t_starts=fr.t_starts, laws=fr.laws) for fr in problem.frictions)
        return Field(fs.chain_plant(), frictions, problem.Q, fs.measure_index(), string=fs)
    r = problem.refined
    if r is None:
        parts = (problem.plant, problem.frictions, problem.Q, None)
    else:
        parts = (r.plant, tuple(FrictionSchedule(body=r.node_of_body[fr.body], t_starts=fr.t_starts, laws=fr.laws)
                                for fr in problem.frictions), r.Q, r.measure)
    if problem.bit_rock is not None:
        return BitRockDrilling(*parts, bit=problem.bit_rock)
    return Lumped(*parts) if r is None else Refined(*parts)
