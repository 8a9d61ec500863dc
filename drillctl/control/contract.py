"""The controller contract: what :func:`drillctl.sim.simulate.simulate` drives.

Like scipy's ``OdeSolver`` (``step()`` does the bookkeeping, ``_step_impl()`` the maths), the
base class does what every controller shares — it keeps the design and saturates the voltage —
and a controller implements only ``_reset_impl`` and ``_step_impl``.
"""
from __future__ import annotations

from abc import ABC, abstractmethod
from dataclasses import dataclass

import numpy as np

from ..plant.chain import Discretisation, Plant
from ..plant.laws import saturate
from .estimator import Outputs, make_estimator

__all__ = ["Controller", "Design", "designed", "NotDesignedError", "drive_kind", "U_UNITS"]


class NotDesignedError(AttributeError):
    """A designed value (a gain, a model matrix) was read before the controller's first
    ``reset(design)``."""


class designed:
    """A controller attribute that ``reset(design)`` computes: ``self.K = ...`` in
    ``_reset_impl`` sets it, and reading it before the first reset raises
    :class:`NotDesignedError` naming the controller, instead of a bare AttributeError.
    The value is kept in the instance ``__dict__`` under the same name (pickles unchanged).

    Parameters
    ----------
    doc : str
        What the value is, its shape and unit (the attribute's docstring).
    """

    def __init__(self, doc: str = ""):
        self.__doc__ = doc

    def __set_name__(self, owner: type, name: str) -> None:
        self.name = name

    def __get__(self, obj, owner=None):
        if obj is None:
            return self
        try:
            return obj.__dict__[self.name]
        except KeyError:
            raise NotDesignedError(f"{type(obj).__name__} {getattr(obj, 'name', '')!r}: {self.name} is computed "
                                   "by reset(design); call reset(design_for(problem)) or run the controller "
                                   "first") from None

    def __set__(self, obj, value) -> None:
        obj.__dict__[self.name] = value


#: the unit of u on each kind of drive
U_UNITS = {"torque": "N m", "dc_motor": "V"}


def drive_kind(plant: Plant | None) -> str:
    """What u drives on ``plant``: ``"torque"``, a drive that follows a torque command u [N m] with
    a lag (a rig's top drive: ``drive_lag`` > 0), or ``"dc_motor"``, the paper's DC motor driven by
    its voltage u [V] (also for no plant: the paper's).

    Parameters
    ----------
    plant : Plant or None
        The chain (its ``drive_lag`` [s]); None: the paper's DC motor.

    Returns
    -------
    str
        ``"torque"`` or ``"dc_motor"``.

    Examples
    --------
    >>> drive_kind(Plant()), drive_kind(Plant(drive_lag=0.005))
    ('dc_motor', 'torque')
    """
    return "torque" if plant is not None and plant.drive_lag > 0 else "dc_motor"


@dataclass(frozen=True)
class Design:
    """What a controller is designed on.

    Attributes
    ----------
    disc : Discretisation
        ZOH model (A_d, B_d, D_d, Ts) of the error dynamics (21).
    Q : numpy.ndarray
        State weight of (23), shape (nx, nx).
    R : float
        Control weight of (23) [1/V², or 1/(N m)² on a torque drive].
    u_max : float
        Limit of |u| [V, or N m on a torque drive: :attr:`u_unit`].
    plant : Plant or None
        The physical chain the model was built from (inertias, stiffness, motor constants),
        for controllers tuned by a rule on the plant data; None when only the model is known.
    outputs : Outputs or None
        What is measured when it is not the whole state (:class:`~drillctl.control.estimator.Outputs`:
        y = C ε + w); None: the controller gets ε itself.
    field : FieldString or None
        The distributed string (:class:`~drillctl.plant.distributed.FieldString`) when the plant
        is one, for controllers tuned by a rule on the string (its impedance, its first mode); None
        on a lumped chain.

    Examples
    --------
    >>> disc = Discretisation(A_d=np.eye(2), B_d=np.ones((2, 1)), D_d=np.zeros((2, 3)), Ts=0.005)
    >>> design = Design(disc, Q=np.eye(2), R=1.0, u_max=200.0)
    >>> design.Ts, design.n_disturbances
    (0.005, 3)
    """

    disc: Discretisation
    Q: np.ndarray
    R: float
    u_max: float
    plant: Plant | None = None
    outputs: Outputs | None = None
    field: object = None

    @property
    def Ts(self) -> float:
        """Sampling period [s]."""
        return self.disc.Ts

    @property
    def drive(self) -> str:
        """What u drives (:func:`drive_kind` of the plant): ``"torque"`` or ``"dc_motor"``."""
        return drive_kind(self.plant)

    @property
    def u_unit(self) -> str:
        """The unit of u, ``u_d`` and ``u_max``: ``"N m"`` on a torque drive, ``"V"`` on a DC motor."""
        return U_UNITS[self.drive]

    @property
    def n_disturbances(self) -> int:
        """Number of measured disturbances m (columns of D_d)."""
        return self.disc.D_d.shape[1]


class Controller(ABC):
    """One call per sample: measured error ε [rad, rad/s, N m] and disturbance f = T_F^ε
    [N m] (one per friction) in, saturated motor voltage u [V] out.

    ``reset(design)`` designs the controller and forgets every past measurement; then
    ``step(eps, f, u_d)`` is called once per sample. Subclasses implement
    :meth:`_reset_impl` and :meth:`_step_impl`; the base keeps ``design`` and saturates.

    When ``design.outputs`` is set (not every state is measured, ``sensors:`` of a scenario),
    ``step`` is given the measured outputs y instead of ε; unless the class sets
    :attr:`output_feedback`, the base then runs the Kalman estimator of
    :mod:`drillctl.control.estimator` and ``_step_impl`` receives its estimate ε̂.

    Parameters
    ----------
    name : str
        The run's name (its HDF5 group and summary row).

    Examples
    --------
    A proportional controller on the first error entry; ``step`` clips its voltage to ±u_max:

    >>> class Proportional(Controller):
    ...     def _reset_impl(self, design): self.k = 1000.0          # [V/rad]
    ...     def _step_impl(self, eps, f, u_d): return u_d - self.k * eps[0]
    >>> disc = Discretisation(A_d=np.eye(1), B_d=np.eye(1), D_d=np.eye(1), Ts=0.005)
    >>> c = Proportional("p")
    >>> c.reset(Design(disc, Q=np.eye(1), R=1.0, u_max=200.0))
    >>> c.step(np.array([0.01]), np.zeros(1), 5.0), c.step(np.array([1.0]), np.zeros(1), 5.0)
    (-5.0, -200.0)
    """

    #: names and per-step shapes of the diagnostics this controller records
    info_fields: dict[str, tuple[int, ...]] = {}
    #: whether ``_step_impl`` reads the measured outputs y itself (an output-feedback law such as
    #: the LQG); otherwise the base estimates ε from y when not every state is measured
    output_feedback: bool = False

    def __init__(self, name: str):
        """``name``: the run's name (its HDF5 group and summary row)."""
        self.name = name
        self.design: Design | None = None

    def reset(self, design: Design) -> None:
        """Design for ``design`` and forget every past measurement.

        Parameters
        ----------
        design : Design
            The model, weights and limit to design on.
        """
        self.design = design
        self._estimator = (make_estimator(design) if design.outputs is not None and not self.output_feedback
                           else None)
        self._reset_impl(design)

    def step(self, eps: np.ndarray, f: np.ndarray, u_d: float) -> float:
        """Voltage u = clip(u_d + u^ε, ±u_max) [V] for this sample.

        Parameters
        ----------
        eps : numpy.ndarray
            Error ε = x − x_d(t_k) [rad, rad/s, N m], shape (2n + 1,); with
            ``design.outputs``, the measured outputs y = C ε + w, shape (p,).
        f : numpy.ndarray
            Measured disturbance T_F^ε of each friction [N m], shape (m,).
        u_d : float
            Operating-point voltage [V].

        Returns
        -------
        float
            u [V, or N m on a torque drive], saturated.
        """
        est = self.__dict__.get("_estimator")
        if est is None:
            return self.saturate(self._step_impl(eps, f, u_d))
        eps_hat = est.update(eps, f)
        f_hat = est.f_hat                      # the filter's disturbance estimate (disturbance: observer)
        u = self.saturate(self._step_impl(eps_hat, f if f_hat is None else f_hat.copy(), u_d))
        est.applied(u - u_d)
        return u

    def estimate(self) -> np.ndarray | None:
        """The error estimate ε̂ [rad, rad/s, N m] the last :meth:`step` acted on: the base's
        Kalman estimate when the controller is given outputs; None when it was given ε itself,
        or when an output-feedback law keeps no estimate (such a law overrides this).

        Returns
        -------
        numpy.ndarray or None
            ε̂ [rad, rad/s, N m], shape (nx,).
        """
        est = self.__dict__.get("_estimator")
        return None if est is None else est.eps_hat

    @abstractmethod
    def _reset_impl(self, design: Design) -> None:
        """Design for ``design`` (``self.design`` is already set) and clear all state."""

    @abstractmethod
    def _step_impl(self, eps: np.ndarray, f: np.ndarray, u_d: float) -> float:
        """The voltage u_d + u^ε [V] before saturation."""

    def info(self) -> dict[str, np.ndarray]:
        """Diagnostics of the last step, matching ``info_fields``.

        Returns
        -------
        dict of str to numpy.ndarray
            Each field of ``info_fields``, of its per-step shape; empty here.
        """
        return {}

    def saturate(self, u: float) -> float:
        """clip(u, ±u_max) [V] (NaN stays NaN).

        Parameters
        ----------
        u : float
            The input before saturation [V, or N m on a torque drive].

        Returns
        -------
        float
            u clipped to ±``design.u_max``.
        """
        return saturate(float(u), self.design.u_max)
