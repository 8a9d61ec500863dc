"""The LQG regulator of Algorithm 3, eqs. (41)-(43), (47)."""
from __future__ import annotations

import numpy as np

from ..core.contract import Controller, Design
from ..core.lqr import dlqr

__all__ = ["LQG", "READINGS"]

READINGS = ("printed", "textbook")


class LQG(Controller):
    """Steady-state Kalman filter with full measurement (L = I) and infinite-horizon LQR.

    Parameters
    ----------
    V : scalar of (47).
    W : scalar of (47); W·I.
    reading : how (43) is read.
        ``printed`` — as printed: Σ = AΣAᵀ − AΣLᵀ(V + LΣLᵀ)⁻¹LΣAᵀ + W, i.e. process-noise
        covariance W·I on every state and measurement covariance V·I;
        ``textbook`` — as the text names the noises: system noise v of variance V enters
        through D_d (process covariance V D_d D_dᵀ) and measurement noise w has covariance W·I.
    """

    def __init__(self, name: str, V: float = 1.0, W: float = 5.5, reading: str = "printed"):
        super().__init__(name)
        if reading not in READINGS:
            raise ValueError(f"reading must be one of {READINGS}")
        if V <= 0 or W <= 0:
            raise ValueError("V and W must be > 0")
        self.V, self.W, self.reading = V, W, reading

    def _reset_impl(self, design: Design) -> None:
        A, B, D = design.disc.A_d, design.disc.B_d, design.disc.D_d
        nx = A.shape[0]
        L = np.eye(nx)
        if self.reading == "printed":
            Qn, Rn = self.W * np.eye(nx), self.V * np.eye(nx)
        else:
            Qn, Rn = self.V * D @ D.T, self.W * np.eye(nx)
        K, _ = dlqr(A, B, design.Q, design.R)                           # (42)
        from scipy.linalg import solve_discrete_are   # on first use: ~0.2 s to import

        Sigma = solve_discrete_are(A.T, L.T, Qn, Rn)                     # (43)
        self.S_lqg = Sigma @ L.T @ np.linalg.inv(Rn + L @ Sigma @ L.T)   # (42)
        self.K = K.ravel()
        self.A, self.B, self.L = A, B.ravel(), L
        self.x_hat = np.zeros(nx)
        self.u_prev = 0.0

    def _step_impl(self, eps: np.ndarray, f: np.ndarray, u_d: float) -> float:
        pred = self.A @ self.x_hat + self.B * self.u_prev               # A x̂_{k−1} + B u_{k−1}
        self.x_hat = pred + self.S_lqg @ (eps - self.L @ pred)          # Algorithm 3, line 2
        u = self.saturate(u_d - float(self.K @ self.x_hat))             # line 3
        self.u_prev = u - u_d                                           # the u^ε actually applied (saturated)
        return u
