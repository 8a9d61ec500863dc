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

__all__ = ["Outputs", "kalman_gain", "StateEstimator", "DelayAwareEstimator", "make_estimator"]


@same_inputs_once()
def kalman_gain(A: np.ndarray, C: np.ndarray, Qw: np.ndarray, Rw: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(L, Σ): the steady-state Kalman gain in filter form and the a-priori covariance Σ that
    solves Σ = A Σ Aᵀ − A Σ Cᵀ (C Σ Cᵀ + R_w)⁻¹ C Σ Aᵀ + Q_w (43). python-control's ``dlqe``
    returns the predictor-form gain of the same filter, ``A @ L``.

    Parameters
    ----------
    A : numpy.ndarray
        State matrix, shape (nx, nx).
    C : numpy.ndarray
        Output matrix, shape (p, nx).
    Qw : numpy.ndarray
        Process covariance, shape (nx, nx).
    Rw : numpy.ndarray
        Measurement covariance, shape (p, p).

    Returns
    -------
    L : numpy.ndarray
        Filter-form gain, shape (nx, p).
    Sigma : numpy.ndarray
        A-priori covariance, shape (nx, nx).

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
    C : numpy.ndarray
        Output matrix (p, nx) of y = C ε + w (rows of the identity for the measured states, then the
        downhole torque's row, :func:`~drillctl.sensing.sensors.bit_torque_row`, when it is read).
    names : tuple of str
        The p measured signals.
    noise_cov : numpy.ndarray
        Covariance R_w (p, p) of w [state units²].
    process_cov : numpy.ndarray
        The estimator's process covariance Q_w (nx, nx).
    prior : numpy.ndarray
        The error at t_0 of a rig at rest, −x_d(0) (the estimators' prior ε̂⁻_0).
    modal : ModalDesign or None
        The estimator's design model when it is a modal truncation
        (:class:`~drillctl.control.reduced.ModalDesign`); None: the controllers' own model.
    every, delay : tuple of int
        Each output's update period and delay [samples] (its sensor's).
    f_delay : int
        The disturbance reading's delay [samples] (0 when read off the plant).
    delay_aware : bool
        Whether the estimator uses each reading for the instant it was taken
        (:class:`DelayAwareEstimator`).
    f_variance : float
        Variance of the disturbance state's random walk a sample [N² m²]; 0: the disturbance is a
        known input (see :attr:`observes_f`).
    """

    C: np.ndarray
    names: tuple[str, ...]
    noise_cov: np.ndarray
    process_cov: np.ndarray
    prior: np.ndarray
    modal: object = None
    every: tuple[int, ...] = ()
    delay: tuple[int, ...] = ()
    f_delay: int = 0
    delay_aware: bool = False
    f_variance: float = 0.0

    @property
    def observes_f(self) -> bool:
        """Whether the filter estimates the disturbance (a random-walk state of variance
        ``f_variance`` a sample [N² m²]) instead of taking it as a known input."""
        return self.f_variance > 0

    def model(self, disc):
        """(A, B, D, C, prior, lift) the estimator works on: the controllers' model ``disc`` and C,
        or the modal truncation's (ZOH at the same Ts) with C V and the prior projected; ``lift``
        the matrix that takes its state to the controllers' ε (None: the identity).

        Parameters
        ----------
        disc : Discretisation
            The controllers' model (21).

        Returns
        -------
        tuple
            A, B (a vector), D, C, prior (numpy.ndarray each) and lift (numpy.ndarray or None).
        """
        if self.modal is None:
            A, B, D, C, prior, lift = (disc.A_d, disc.B_d[:, 0], disc.D_d, self.C, np.asarray(self.prior, dtype=float),
                                       None)
        else:
            md = self.modal
            r = md.disc(disc.Ts)
            A, B, D, C, prior, lift = (r.A_d, r.B_d[:, 0], r.D_d, self.C @ md.V,
                                       md.W @ np.asarray(self.prior, dtype=float), md.V)
        if not self.observes_f:
            return A, B, D, C, prior, lift
        # the disturbance as a state: f_{k+1} = f_k + w_f, entering through D; no known input left
        nz, m = A.shape[0], D.shape[1]
        Aa = np.block([[A, D], [np.zeros((m, nz)), np.eye(m)]])
        lift_z = np.eye(nz) if lift is None else lift
        lift_a = np.hstack([lift_z, np.zeros((lift_z.shape[0], m))])
        return (Aa, np.concatenate([B, np.zeros(m)]), np.zeros((nz + m, m)), np.hstack([C, np.zeros((C.shape[0], m))]),
                np.concatenate([prior, np.zeros(m)]), lift_a)

    def reduced_process_cov(self, D_d: np.ndarray) -> np.ndarray:
        """Q_w in the estimator's coordinates: that of the controllers' model projected (W Q Wᵀ)
        when it is a truncation.

        Parameters
        ----------
        D_d : numpy.ndarray
            The disturbance matrix of (21) (its columns: the disturbances).

        Returns
        -------
        numpy.ndarray
            Q_w, square, of the estimator's state size.
        """
        Q = self.process_cov if self.modal is None else self.modal.W @ self.process_cov @ self.modal.W.T
        if not self.observes_f:
            return Q
        m = D_d.shape[1]
        return np.block([[Q, np.zeros((Q.shape[0], m))], [np.zeros((m, Q.shape[0])), self.f_variance * np.eye(m)]])


class StateEstimator:
    """The steady-state Kalman filter of the module for ``design`` (its ``outputs`` set).

    Parameters
    ----------
    design : Design
        The controllers' design (:class:`~drillctl.control.contract.Design`); its ``outputs`` set
        what is measured.
    process_cov : numpy.ndarray, optional
        Q_w in the estimator's coordinates (default: the sensors').
    noise_cov : numpy.ndarray, optional
        R_w [state units²] (default: the sensors').

    Examples
    --------
    With every state measured and vanishing measurement noise the estimate is the measurement:

    >>> from drillctl.plant import Plant, discretise
    >>> from drillctl.control.contract import Design
    >>> A, B, D = Plant().matrices((3,))
    >>> disc = discretise(A, B, D, 0.005)
    >>> out = Outputs(np.eye(9), tuple("abcdefghi"), 1e-14 * np.eye(9), 1e-6 * np.eye(9), np.zeros(9))
    >>> est = StateEstimator(Design(disc, np.eye(9), 1.0, 200.0, outputs=out))
    >>> y = np.linspace(-1.0, 1.0, 9)
    >>> bool(np.allclose(est.update(y, np.zeros(1)), y, atol=1e-7))
    True
    """

    def __init__(self, design, process_cov: np.ndarray | None = None, noise_cov: np.ndarray | None = None):
        d, out = design.disc, design.outputs
        self.A, self.B, self.D, self.C, self.prior, self.lift = out.model(d)
        Qw = out.reduced_process_cov(d.D_d) if process_cov is None else process_cov
        Rw = out.noise_cov if noise_cov is None else noise_cov
        self.L, self.Sigma = kalman_gain(self.A, self.C, Qw, Rw)
        self.z = np.zeros(self.A.shape[0])
        self.eps_hat = self._lifted(self.z)
        self.u_prev = 0.0
        self.f_prev = np.zeros(self.D.shape[1])
        self.started = False
        self._nf = self.D.shape[1] if out.observes_f else 0

    @property
    def f_hat(self) -> np.ndarray | None:
        """The disturbance estimate [N m] when the filter estimates it (``disturbance: observer``)."""
        return self.z[self.z.shape[0] - self._nf:] if self._nf else None

    def _lifted(self, z: np.ndarray) -> np.ndarray:
        return z if self.lift is None else self.lift @ z

    def update(self, y: np.ndarray, f: np.ndarray) -> np.ndarray:
        """ε̂_k from the outputs y_k and the disturbance f_k measured now (used from the next
        prediction on); the prior at t_0 is that of a rig at rest, ε̂⁻_0 = −x_d(0).

        Parameters
        ----------
        y : numpy.ndarray
            The measured outputs' errors y_k, in state units.
        f : numpy.ndarray
            The disturbance reading [N m].

        Returns
        -------
        numpy.ndarray
            ε̂_k, in the controllers' coordinates.
        """
        if self.started:
            pred = self.A @ self.z + self.B * self.u_prev + self.D @ self.f_prev
        else:
            pred, self.started = self.prior, True
        self.z = pred + self.L @ (y - self.C @ pred)
        self.eps_hat = self._lifted(self.z)
        self.f_prev = np.asarray(f, dtype=float).reshape(-1)
        return self.eps_hat

    def applied(self, u_eps: float) -> None:
        """The u^ε [V] applied this sample (after saturation), for the next prediction.

        Parameters
        ----------
        u_eps : float
            u^ε applied [V].
        """
        self.u_prev = float(u_eps)


class DelayAwareEstimator:
    """A Kalman filter that uses each reading for the instant it was taken (issue #36).

    Each output j has its sensor's update period N_j and delay d_j [samples]: its reading that
    arrives at t_k is the one taken at t_{k−d_j} (a fresh one when (k − d_j) is a multiple of N_j);
    the disturbance reading arrives d_f samples late. With H = max(d_j, d_f) the filter runs in
    two parts:

    * a *lagged* filter at s = k − H, where every reading taken at t_s has arrived: the exact
      disturbance f_{s−1} in its prediction, and an update with the outputs that were read at t_s
      (time-varying covariance: P⁻ = A P Aᵀ + Q_w, then the update of those rows; its first P⁻ the
      steady-state Σ of every output every sample);
    * a *forward pass* from t_s to t_k with the outputs that arrive every sample undelayed (the
      surface's), through their steady-state gain L_F, and the latest disturbance that has arrived
      standing in for the ones still on their way: with M = (I − L_F C_F) A and
      w_j = (I − L_F C_F)(B u_{j−1} + D f̃_{j−1}) + L_F y_{F,j},

          ε̂_k = M^H ε̂_s + Σ_{j=s+1}^{k} M^{k−j} w_j,

      the sum kept by S_k = M S_{k−1} + w_k − M^H w_{k−H} (one product a sample, not H).

    Before t_H the estimate is the forward pass alone from the prior. With no delay and every
    output every sample (H = 0) it is the time-varying Kalman filter itself. The same interface as
    :class:`StateEstimator` (``update``, ``applied``, ``eps_hat``).

    Parameters
    ----------
    design : Design
        The controllers' design (:class:`~drillctl.control.contract.Design`); its ``outputs`` set
        what is measured.
    process_cov : numpy.ndarray, optional
        Q_w in the estimator's coordinates (default: the sensors').
    noise_cov : numpy.ndarray, optional
        R_w [state units²] (default: the sensors').
    """

    def __init__(self, design, process_cov: np.ndarray | None = None, noise_cov: np.ndarray | None = None):
        d, out = design.disc, design.outputs
        self.A, self.B, self.D, self.C, self.prior, self.lift = out.model(d)
        self.Qw = out.reduced_process_cov(d.D_d) if process_cov is None else process_cov
        self.Rw = out.noise_cov if noise_cov is None else noise_cov
        p = self.C.shape[0]
        self.every = np.array(out.every if out.every else (1,) * p, dtype=np.int64)
        self.delay = np.array(out.delay if out.delay else (0,) * p, dtype=np.int64)
        self.H = int(max(self.delay.max(initial=0), out.f_delay))
        self.f_delay = int(out.f_delay)
        _, self.Sigma = kalman_gain(self.A, self.C, self.Qw, self.Rw)
        fast = np.flatnonzero((self.delay == 0) & (self.every == 1))
        nx = self.A.shape[0]
        self.LF, self.G = np.zeros((nx, 0)), np.eye(nx)
        if fast.size:
            CF = self.C[fast]
            try:
                self.LF, _ = kalman_gain(self.A, CF, self.Qw, self.Rw[np.ix_(fast, fast)])
                self.G = np.eye(nx) - self.LF @ CF
            except (np.linalg.LinAlgError, ValueError):
                # the undelayed outputs alone do not see the model (e.g. the angle is the late one): the
                # forward pass is then a prediction over the delay, the lagged filter doing all the seeing
                fast = fast[:0]
        self.fast = fast
        self.M = self.G @ self.A
        self.MH = np.linalg.matrix_power(self.M, self.H)
        self._nf = self.D.shape[1] if out.observes_f else 0
        self.reset()

    @property
    def f_hat(self) -> np.ndarray | None:
        """The disturbance estimate [N m] when the filter estimates it (``disturbance: observer``)."""
        return self.z[self.z.shape[0] - self._nf:] if self._nf else None

    def reset(self) -> None:
        """Forget every reading: back to the prior at t_0."""
        nx, m = self.A.shape[0], self.D.shape[1]
        ring = self.H + 2
        self.k = -1
        self.y_hist = np.zeros((ring, self.C.shape[0]))
        self.f_hist = np.zeros((ring, m))       # the disturbance reading received at each sample
        self.u_hist = np.zeros(ring)
        self.w_hist = np.zeros((ring, nx))
        self.S = np.zeros(nx)
        self.z_fast = np.zeros(nx)
        self.z_lag = np.zeros(nx)
        self.P = self.Sigma.copy()
        self.u_prev = 0.0
        self.z = np.zeros(nx)
        self.eps_hat = self._lifted(self.z)

    def _lifted(self, z: np.ndarray) -> np.ndarray:
        return z if self.lift is None else self.lift @ z

    def _fresh(self, s: int) -> np.ndarray:
        """The outputs read (a new value taken) at t_s."""
        return np.flatnonzero(s % self.every == 0)

    def _lagged(self, s: int) -> None:
        """Advance the lagged filter to t_s (its readings have all arrived)."""
        ring = self.H + 2
        if s == 0:
            pred = self.prior
            P = self.P
        else:
            f_true = self.f_hist[(s - 1 + self.f_delay) % ring]          # f_{s−1}, arrived d_f later
            pred = self.A @ self.z_lag + self.B * self.u_hist[(s - 1) % ring] + self.D @ f_true
            P = self.A @ self.P @ self.A.T + self.Qw
        rows = self._fresh(s)
        # output j's reading taken at t_s arrived at t_{s+d_j}
        y = np.array([self.y_hist[(s + self.delay[j]) % ring, j] for j in rows])
        if rows.size:
            C, R = self.C[rows], self.Rw[np.ix_(rows, rows)]
            Kg = P @ C.T @ np.linalg.inv(C @ P @ C.T + R)
            self.z_lag = pred + Kg @ (y - C @ pred)
            P = P - Kg @ C @ P
        else:
            self.z_lag = pred
        self.P = 0.5 * (P + P.T)

    def update(self, y: np.ndarray, f: np.ndarray) -> np.ndarray:
        """ε̂_k from the readings that arrive at t_k: the outputs y_k and the disturbance f.

        Parameters
        ----------
        y : numpy.ndarray
            The measured outputs' errors y_k, in state units.
        f : numpy.ndarray
            The disturbance reading [N m].

        Returns
        -------
        numpy.ndarray
            ε̂_k, in the controllers' coordinates.
        """
        self.k += 1
        k, ring = self.k, self.H + 2
        self.y_hist[k % ring] = y
        f = np.asarray(f, dtype=float).reshape(-1)
        yF = np.asarray(y, dtype=float)[self.fast]
        if k == 0:
            pred = self.prior
            w = np.zeros_like(self.S)
        else:
            u, f_prev = self.u_hist[(k - 1) % ring], self.f_hist[(k - 1) % ring]
            w = self.G @ (self.B * u + self.D @ f_prev) + self.LF @ yF
            pred = self.A @ self.z_fast + self.B * u + self.D @ f_prev
        self.f_hist[k % ring] = f
        self.z_fast = pred + self.LF @ (yF - self.C[self.fast] @ pred)
        if k >= 1:
            self.S = self.M @ self.S + w
            if k - self.H >= 1:
                self.S -= self.MH @ self.w_hist[(k - self.H) % ring]
            self.w_hist[k % ring] = w
        s = k - self.H
        if s >= 0:
            self._lagged(s)
            self.z = self.MH @ self.z_lag + (self.S if self.H > 0 else 0.0)
        else:
            self.z = self.z_fast
        self.eps_hat = self._lifted(self.z)
        return self.eps_hat

    def applied(self, u_eps: float) -> None:
        """The u^ε applied this sample, for the predictions.

        Parameters
        ----------
        u_eps : float
            u^ε applied [V].
        """
        self.u_prev = float(u_eps)
        self.u_hist[self.k % (self.H + 2)] = self.u_prev


def make_estimator(design, process_cov: np.ndarray | None = None, noise_cov: np.ndarray | None = None):
    """The estimator ``design.outputs`` asks for: :class:`DelayAwareEstimator` or
    :class:`StateEstimator`, on the controllers' model or its modal truncation; ``process_cov``
    and ``noise_cov`` override the sensors' covariances (in the estimator's coordinates).

    Parameters
    ----------
    design : Design
        The controllers' design (:class:`~drillctl.control.contract.Design`); its ``outputs`` set
        what is measured.
    process_cov : numpy.ndarray, optional
        Q_w in the estimator's coordinates (default: the sensors').
    noise_cov : numpy.ndarray, optional
        R_w [state units²] (default: the sensors').

    Returns
    -------
    StateEstimator or DelayAwareEstimator
        A new estimator.
    """
    cls = DelayAwareEstimator if design.outputs.delay_aware else StateEstimator
    return cls(design, process_cov, noise_cov)
