"""The state record of a built-in control law: the arrays its settings and state live in, owned by
the controller (:mod:`drillctl.controllers`) and handed as they are to the compiled loop
(:func:`drillctl.sim.loop_kernel.run_samples`), which updates them in place. The one step of each
law (:mod:`drillctl.control.steps`, :mod:`drillctl.control.pi_law`) works on them in both, so the
controller's state after a compiled run is where the loop left it: nothing is copied back.

No numba here: a controller names its law and builds its record without loading the compiler.

Layout of ``ints`` (int64): :data:`CODE` (the law, one of the ``LAW_*`` codes), :data:`AR_ORDER`
(n; the PI's and torque feedback's bodies of the chain), :data:`WINDOW` (N), :data:`N_MIN`,
:data:`WARMUP` (one of :data:`WARMUP_CODES`),
:data:`COUNT` (samples seen). Layout of ``floats``: :data:`U_MAX` [V, or N m on a torque drive],
:data:`COND_MAX` (λ), :data:`RHO_MAX`, :data:`U_PREV` (the LQG's u^ε applied last [V]),
:data:`HAS_X_HAT` (1.0 once the LQG's x̂ exists).
"""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

__all__ = ["LawRecord", "LAW_OPEN_LOOP", "LAW_LQR", "LAW_ADAPTIVE", "LAW_LQG", "LAW_PI", "LAW_TORQUE_FEEDBACK",
           "WARMUP_CODES"]

LAW_OPEN_LOOP, LAW_LQR, LAW_ADAPTIVE, LAW_LQG, LAW_PI, LAW_TORQUE_FEEDBACK = 0, 1, 2, 3, 4, 5
#: the adaptive LQR's warm-ups, as ``AdaptiveLQR.warmup``
WARMUP_CODES = {"lqr": 0, "open_loop": 1, "hold": 2}
CODE, AR_ORDER, WINDOW, N_MIN, WARMUP, COUNT = range(6)
U_MAX, COND_MAX, RHO_MAX, U_PREV, HAS_X_HAT = range(5)


def _empty(*shape: int) -> np.ndarray:
    return np.zeros(shape or (1,))


@dataclass
class LawRecord:
    """A built-in law's settings and state (the module's layouts); unused fields are stand-ins.

    Attributes
    ----------
    ints : numpy.ndarray
        Integer settings and the sample count, int64, shape (6,).
    floats : numpy.ndarray
        Float settings and the LQG's u_prev, shape (5,).
    k_x : numpy.ndarray
        The state gain [V per rad, rad/s, N m]: K_x,0, K_0 or K_LQG, shape (nx,).
    beta, beta_sum, buf : numpy.ndarray
        The adaptive LQR's β, shape (m, S), Σ_j β_j, shape (m,), and its window of each
        disturbance [N m], newest last, shape (m, N).
    order, theta, cond : numpy.ndarray
        The adaptive LQR's fit of the last sample: order (int64, shape (m,)), θ (m, n), cond(H) (m,).
    A, b, L, C, pred0, x_hat : numpy.ndarray
        The LQG's A_d, B_d[:, 0], Kalman gain, output matrix, first prediction and estimate
        x̂ [rad, rad/s, N m].
    pi : numpy.ndarray
        The PI speed loop's and torque feedback's record (:mod:`drillctl.control.pi_law`).
    pi_out : numpy.ndarray
        Their last step's Δω_ref [rad/s] and filtered torque [N m], shape (2,).
    """

    ints: np.ndarray
    floats: np.ndarray
    k_x: np.ndarray = field(default_factory=_empty)
    beta: np.ndarray = field(default_factory=lambda: _empty(1, 1))
    beta_sum: np.ndarray = field(default_factory=_empty)
    buf: np.ndarray = field(default_factory=lambda: _empty(1, 1))
    order: np.ndarray = field(default_factory=lambda: np.zeros(1, dtype=np.int64))
    theta: np.ndarray = field(default_factory=lambda: _empty(1, 1))
    cond: np.ndarray = field(default_factory=_empty)
    A: np.ndarray = field(default_factory=lambda: _empty(1, 1))
    b: np.ndarray = field(default_factory=_empty)
    L: np.ndarray = field(default_factory=lambda: _empty(1, 1))
    C: np.ndarray = field(default_factory=lambda: _empty(1, 1))
    pred0: np.ndarray = field(default_factory=_empty)
    x_hat: np.ndarray = field(default_factory=_empty)
    pi: np.ndarray = field(default_factory=lambda: _empty(16))
    pi_out: np.ndarray = field(default_factory=lambda: _empty(2))

    @classmethod
    def of(cls, code: int, u_max: float, *, n: int = 0, N: int = 1, N_min: int = 0, warmup: int = 0,
           cond_max: float = 0.0, rho_max: float = 0.0, **arrays) -> "LawRecord":
        """A fresh record of the law ``code`` with its settings (count 0, no x̂ yet).

        Parameters
        ----------
        code : int
            The law, one of the ``LAW_*`` codes.
        u_max : float
            The drive's limit [V, or N m on a torque drive].
        n, N, N_min, warmup : int
            The adaptive LQR's AR order, window [samples], samples before the AR model is used,
            and warm-up code.
        cond_max, rho_max : float
            Its bounds on cond(H) and on the spectral radius of G.
        **arrays : numpy.ndarray
            The array fields above; ``buf``, ``order``, ``pi`` and ``pi_out`` are kept as given
            (the record's state), the others made float64 and C-contiguous.

        Returns
        -------
        LawRecord
            The record: ``ints`` = [code, n, N, N_min, warmup, 0], ``floats`` = [u_max, cond_max,
            rho_max, 0, 0].
        """
        ints = np.array([code, n, N, N_min, warmup, 0], dtype=np.int64)
        floats = np.array([u_max, cond_max, rho_max, 0.0, 0.0])
        kept = ("buf", "order", "pi", "pi_out")
        conv = {k: v if k in kept else np.ascontiguousarray(v, dtype=float) for k, v in arrays.items()}
        return cls(ints=ints, floats=floats, **conv)

    @property
    def count(self) -> int:
        """The samples the law has seen."""
        return int(self.ints[COUNT])
