"""Baselines: open loop (u = u_d) and the finite-horizon LQR that ignores the disturbance."""
from __future__ import annotations

import numpy as np

from ..core.lqr import finite_horizon_lqr
from .base import Controller, Design


class OpenLoop(Controller):
    """Applies the operating-point voltage u_d of (14) and nothing else."""

    def reset(self, design: Design) -> None:
        self.design = design

    def step(self, eps, f, u_d):
        return self.saturate(u_d)


class FiniteHorizonLQR(Controller):
    """Receding finite-horizon LQR (28)-(30) on (A_d, B_d, Q, R): u^ε = −K_0 ε.

    Parameters
    ----------
    horizon : T_horizon = S·Ts [s].
    """

    def __init__(self, name: str, horizon: float = 1.5):
        super().__init__(name)
        self.horizon = horizon

    def reset(self, design: Design) -> None:
        self.design = design
        S = max(1, int(round(self.horizon / design.Ts)))
        K, _ = finite_horizon_lqr(design.disc.A_d, design.disc.B_d, design.Q, design.R, S)
        self.K = K[0].ravel()

    def step(self, eps, f, u_d):
        return self.saturate(u_d - float(self.K @ eps))        # (28)
