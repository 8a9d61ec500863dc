"""Baselines: open loop (u = u_d) and the finite-horizon LQR that ignores the disturbance."""
from __future__ import annotations

import numpy as np

from ..control.contract import Controller, Design, designed
from ..control.lqr import T_HORIZON, finite_horizon_lqr, horizon_steps
from ..control.record import LAW_LQR, LAW_OPEN_LOOP, LawRecord

__all__ = ["OpenLoop", "FiniteHorizonLQR"]


class OpenLoop(Controller):
    """Applies the operating-point voltage u_d of (14) and nothing else.

    Parameters
    ----------
    name : str
        The run's name (its HDF5 group and summary row).
    """

    def _reset_impl(self, design: Design) -> None:
        self._law = LawRecord.of(LAW_OPEN_LOOP, design.u_max)

    def _step_impl(self, eps: np.ndarray, f: np.ndarray, u_d: float) -> float:
        return u_d

    def _compiled_law(self) -> LawRecord:
        """This law's record for the compiled loop."""
        return self._law


class FiniteHorizonLQR(Controller):
    """Receding finite-horizon LQR (28)-(30) on (A_d, B_d, Q, R): u^ε = −K_0 ε.

    Parameters
    ----------
    name : str
        The run's name (its HDF5 group and summary row).
    horizon : float, optional
        T_horizon = S·Ts [s].

    Attributes
    ----------
    K : ndarray, shape (1, nx)
        K_0 of (29), the first gain of the recursion over S = T_horizon/Ts steps: u^ε = −K ε
        [V per rad, rad/s, N m of ε]. Exists after the first ``reset(design)``; reading it
        before raises :class:`~drillctl.control.contract.NotDesignedError`.
    """

    K = designed("K_0 of the finite-horizon recursion (29), shape (1, nx)")

    def __init__(self, name: str, horizon: float = T_HORIZON):
        super().__init__(name)
        self.horizon = horizon

    def _reset_impl(self, design: Design) -> None:
        S = horizon_steps(self.horizon, design.Ts)
        K, _ = finite_horizon_lqr(design.disc.A_d, design.disc.B_d, design.Q, design.R, S)
        self.K = K[0]
        self._law = LawRecord.of(LAW_LQR, design.u_max, k_x=self.K[0])

    def _step_impl(self, eps: np.ndarray, f: np.ndarray, u_d: float) -> float:
        from ..control.steps import lqr_step  # numba, on first use (not with the controllers)

        return lqr_step(np.ascontiguousarray(eps, dtype=float), float(u_d), self._law.k_x)      # (28)

    def _compiled_law(self) -> LawRecord:
        """This law's record for the compiled loop."""
        return self._law
