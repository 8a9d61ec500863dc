"""The LQG regulator of Algorithm 3, eqs. (41)-(43), (47)."""
from __future__ import annotations

import numpy as np

from ..control.contract import Controller, Design, designed
from ..control.estimator import kalman_gain
from ..control.lqr import dlqr
from ..control.record import HAS_X_HAT, LAW_LQG, U_PREV, LawRecord

__all__ = ["LQG", "READINGS"]

READINGS = ("printed", "textbook")
#: the filter's noise covariances: the paper's V, W (47) or the sensors' (issue #36); ``auto``: the
#: sensors' when the filter works on a modal truncation or is delay-aware, else the paper's
NOISES = ("auto", "paper", "sensors")


class LQG(Controller):
    """Steady-state Kalman filter and infinite-horizon LQR; the filter measures the whole state
(C = I, the paper's) or, with a scenario's ``sensors:``, the measured set (C the rows of the
identity of the measured states, ``design.outputs``).

    The names are python-control's (C the output matrix, L the estimator gain): the paper's
    output matrix L of (41) is :attr:`C` here and its Kalman gain S_LQG of (42) is :attr:`L`.

    Parameters
    ----------
    name : str
        The run's name (its HDF5 group and summary row).
    V : float, optional
        Scalar of (47), > 0.
    W : float, optional
        Scalar of (47); W·I, > 0.
    reading : str, optional
        How (43) is read.
        ``printed`` — as printed (with C for its L): Σ = AΣAᵀ − AΣCᵀ(V + CΣCᵀ)⁻¹CΣAᵀ + W, i.e.
        process-noise
        covariance W·I on every state and measurement covariance V·I;
        ``textbook`` — as the text names the noises: system noise v of variance V enters
        through D_d (process covariance V D_d D_dᵀ) and measurement noise w has covariance W·I.
    noise : str, optional
        The filter's noise covariances: ``paper``, the paper's V, W (47), or ``sensors``, the
        sensors' (issue #36); ``auto``: the sensors' when the filter works on a modal truncation
        or is delay-aware (or observes the disturbance), else the paper's.

    Attributes
    ----------
    K : ndarray, shape (1, nx)
        LQR gain K_LQG of (42): u^ε = −K x̂ [V per rad, rad/s, N m of ε].
    L : ndarray, shape (nx, p)
        Steady-state Kalman (estimator) gain, the paper's S_LQG of (42), in the filter form of
        Algorithm 3: x̂_k = p + L (y_k − C p), p = A x̂_{k−1} + B u_{k−1}. python-control's
        ``dlqe`` returns the predictor-form gain of the same filter, ``A @ L``.
    C : ndarray, shape (p, nx)
        Output matrix of y = C ε + w, the paper's L of (41): the identity (full measurement), or
        the measured states' rows of it.
    A, B : ndarray, shapes (nx, nx) and (nx, 1)
        The design model A_d, B_d (21) the filter predicts with.

    These exist after the first ``reset(design)`` (each run resets); reading one before raises
    :class:`~drillctl.control.contract.NotDesignedError`.
    """

    output_feedback = True
    K = designed("LQR gain K_LQG of (42), shape (1, nx)")
    L = designed("Kalman (estimator) gain S_LQG of (42), shape (nx, p)")
    C = designed("output matrix of (41), the identity or its measured rows (and tob's), shape (p, nx)")
    A = designed("A_d of the design model (21), shape (nx, nx)")
    B = designed("B_d of the design model (21), shape (nx, 1)")

    def __init__(self, name: str, V: float = 1.0, W: float = 5.5, reading: str = "printed",
                 noise: str = "auto"):
        super().__init__(name)
        if reading not in READINGS:
            raise ValueError(f"reading must be one of {READINGS}")
        if noise not in NOISES:
            raise ValueError(f"noise must be one of {NOISES}")
        if V <= 0 or W <= 0:
            raise ValueError("V and W must be > 0")
        self.V, self.W, self.reading, self.noise = V, W, reading, noise

    def _reset_impl(self, design: Design) -> None:
        A, B, D = design.disc.A_d, design.disc.B_d, design.disc.D_d
        nx = A.shape[0]
        # the paper's L of (41): the measured states' rows; with every state measured the LQG is
        # the paper's (its own filter already weighs the measurement: C = I, x̂_{−1} = 0)
        outputs = design.outputs if design.outputs is not None and design.outputs.C.shape[0] < nx else None
        C = np.eye(nx) if outputs is None else outputs.C
        p = C.shape[0]
        if self.reading == "printed":
            Qn, Rn = self.W * np.eye(nx), self.V * np.eye(p)
        else:
            Qn, Rn = self.V * D @ D.T, self.W * np.eye(p)
        K, _ = dlqr(A, B, design.Q, design.R)                           # (42)
        self._est = None
        if outputs is not None and (outputs.modal is not None or outputs.delay_aware or outputs.observes_f
                                    or self.noise == "sensors"):
            # issue #36: the filter on the estimator's design model (a truncation, delay-aware), its
            # covariances the sensors' unless the scenario asks for the paper's V, W
            from ..control.estimator import make_estimator

            if self.noise == "paper":
                r = outputs.model(design.disc)
                nr = r[0].shape[0]
                Qr, Rr = ((self.W * np.eye(nr), self.V * np.eye(p)) if self.reading == "printed"
                          else (self.V * r[2] @ r[2].T, self.W * np.eye(p)))
                self._est = make_estimator(design, Qr, Rr)
            else:
                self._est = make_estimator(design)
        self.L, _ = kalman_gain(A, C, Qn, Rn)                           # (42) S_LQG, (43)
        self.K, self.A, self.B, self.C = K, A, B, C
        # the prediction at t_0: a rig at rest, −x_d(0), when it is measured through outputs
        # (the whole state measured: x̂_{−1} = 0, the paper's start)
        pred0 = np.zeros(nx) if outputs is None else np.asarray(outputs.prior, dtype=float)
        # the law's settings and state (x̂, u_prev), stepped in place here and by the compiled loop
        self._law = LawRecord.of(LAW_LQG, design.u_max, k_x=K[0], A=A, b=B[:, 0], L=self.L, C=C, pred0=pred0,
                                 x_hat=np.zeros(nx))
        self._x_hat_est = None                                          # issue #36's estimator's x̂

    def _step_impl(self, eps: np.ndarray, f: np.ndarray, u_d: float) -> float:
        from ..control.steps import lqg_step, lqr_step  # numba, on first use (not with the controllers)

        law = self._law
        if self._est is not None:                                       # issue #36's estimator
            self._x_hat_est = self._est.update(eps, f)
            u = self.saturate(lqr_step(np.ascontiguousarray(self._x_hat_est, dtype=float), float(u_d), law.k_x))
            self._est.applied(u - u_d)                                  # the u^ε applied (saturated)
            return u
        return lqg_step(np.ascontiguousarray(eps, dtype=float), float(u_d), law.floats, law.k_x, law.A, law.b, law.L,
                        law.C, law.pred0, law.x_hat)                    # Algorithm 3

    def estimate(self) -> np.ndarray | None:
        """x̂ of Algorithm 3, line 2 (an error estimate, ε̂) [rad, rad/s, N m] of the last step.

        Returns
        -------
        numpy.ndarray or None
            ε̂, shape (nx,) (issue #36's estimator's: its own); None before the first step.
        """
        if self._est is not None:
            return self._x_hat_est
        law = self._law
        return law.x_hat.copy() if law.floats[HAS_X_HAT] else None

    @property
    def x_hat(self) -> np.ndarray | None:
        """x̂ of the last step (:meth:`estimate`; an attribute before the law's record, kept so that a
        user's code reading it keeps working)."""
        return self.estimate()

    @property
    def u_prev(self) -> float:
        """The u^ε applied at the last step [V] (saturated), which the next prediction carries."""
        return float(self._est.u_prev if self._est is not None else self._law.floats[U_PREV])

    def _compiled_law(self) -> LawRecord | None:
        """This law's record for the compiled loop, when it measures every state (C = I)."""
        if self.C.shape[0] != self.C.shape[1] or self._est is not None:
            return None
        return self._law
