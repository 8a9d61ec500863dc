"""The state estimator state-feedback controllers get when not every state is measured.

Section 2 of the paper: "If some of the aforementioned parameters cannot be directly measured,
it is proposed to use a state observer, e.g., the Kalman filter". This is that filter, on the
error model (21) ε_{k+1} = A_d ε_k + B_d u^ε_k + D_d f_k with outputs y_k = C ε_k + w_k,
steady state, in the filter form of the paper's Algorithm 3:

    p_k   = A_d ε̂_{k−1} + B_d u^ε_{k−1} + D_d f_{k−1}
    ε̂_k  = p_k + L (y_k − C p_k),      L = Σ Cᵀ (C Σ Cᵀ + R_w)⁻¹

with Σ the a-priori covariance of the discrete Riccati equation (43).

The disturbance f is *measured* (directly or by (24)-(25)), so it enters as a known input and
the filter is not augmented with the disturbance's AR states: the AR model changes every sample
(it is refitted), so an augmented filter would be time-varying and the measured f would be
estimated a second time. When the disturbance arrives late (a telemetry delay), the latest
value that has arrived stands in for f_{k−1}; the error that costs is what the sensing study
measures.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .memo import same_inputs_once

__all__ = ["Outputs", "kalman_gain", "StateEstimator"]


@same_inputs_once()
def kalman_gain(A: np.ndarray, C: np.ndarray, Qw: np.ndarray, Rw: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(L, Σ): the steady-state Kalman gain in filter form and the a-priori covariance Σ that
    solves Σ = A Σ Aᵀ − A Σ Cᵀ (C Σ Cᵀ + R_w)⁻¹ C Σ Aᵀ + Q_w (43). python-control's ``dlqe``
    returns the predictor-form gain of the same filter, ``A @ L``.

    Examples
    --------
    A scalar random walk x_{k+1} = x_k + w measured as y = x + v, Q_w = R_w = 1: Σ solves
    Σ = Σ − Σ²/(Σ + 1) + 1, i.e. Σ = (1 + √5)/2, and L = Σ/(Σ + 1):

    >>> L, S = kalman_gain(np.eye(1), np.eye(1), np.eye(1), np.eye(1))
    >>> round(float(S[0, 0]), 12) == round((1 + 5 ** 0.5) / 2, 12), round(float(L[0, 0]), 6)
    (True, 0.618034)
    """
    from scipy.linalg import solve_discrete_are  # on first use: ~0.2 s to import

    Sigma = solve_discrete_are(A.T, C.T, Qw, Rw)                        # (43)
    return Sigma @ C.T @ np.linalg.inv(Rw + C @ Sigma @ C.T), Sigma     # (42) S_LQG


@dataclass(frozen=True)
class Outputs:
    """What the controllers measure when it is not the whole state (a :class:`Design` field).

    Attributes
    ----------
    C : output matrix (p, nx) of y = C ε + w (rows of the identity: the measured states).
    names : the p measured signals.
    noise_cov : covariance R_w (p, p) of w [state units²].
    process_cov : the estimator's process covariance Q_w (nx, nx).
    prior : the error at t_0 of a rig at rest, −x_d(0) (the estimators' prior ε̂⁻_0).
    """

    C: np.ndarray
    names: tuple[str, ...]
    noise_cov: np.ndarray
    process_cov: np.ndarray
    prior: np.ndarray


class StateEstimator:
    """The steady-state Kalman filter of the module for ``design`` (its ``outputs`` set).

    Examples
    --------
    With every state measured and vanishing measurement noise the estimate is the measurement:

    >>> from drillctl.core import Plant, discretise
    >>> from drillctl.core.contract import Design
    >>> A, B, D = Plant().matrices((3,))
    >>> disc = discretise(A, B, D, 0.005)
    >>> out = Outputs(np.eye(9), tuple("abcdefghi"), 1e-14 * np.eye(9), 1e-6 * np.eye(9), np.zeros(9))
    >>> est = StateEstimator(Design(disc, np.eye(9), 1.0, 200.0, outputs=out))
    >>> y = np.linspace(-1.0, 1.0, 9)
    >>> bool(np.allclose(est.update(y, np.zeros(1)), y, atol=1e-7))
    True
    """

    def __init__(self, design):
        d, out = design.disc, design.outputs
        self.A, self.B, self.D, self.C = d.A_d, d.B_d[:, 0], d.D_d, out.C
        self.L, self.Sigma = kalman_gain(self.A, self.C, out.process_cov, out.noise_cov)
        self.prior = np.asarray(out.prior, dtype=float)
        self.eps_hat = np.zeros(self.A.shape[0])
        self.u_prev = 0.0
        self.f_prev = np.zeros(self.D.shape[1])
        self.started = False

    def update(self, y: np.ndarray, f: np.ndarray) -> np.ndarray:
        """ε̂_k from the outputs y_k and the disturbance f_k measured now (used from the next
        prediction on); the prior at t_0 is that of a rig at rest, ε̂⁻_0 = −x_d(0)."""
        if self.started:
            pred = self.A @ self.eps_hat + self.B * self.u_prev + self.D @ self.f_prev
        else:
            pred, self.started = self.prior, True
        self.eps_hat = pred + self.L @ (y - self.C @ pred)
        self.f_prev = np.asarray(f, dtype=float).reshape(-1)
        return self.eps_hat

    def applied(self, u_eps: float) -> None:
        """The u^ε [V] applied this sample (after saturation), for the next prediction."""
        self.u_prev = float(u_eps)
