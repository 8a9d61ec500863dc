"""Linear-quadratic regulators: finite horizon (28)-(30), infinite horizon, and the
structured gain of the adaptive controller's augmented system (32)-(34).

Notation follows the paper: A_d, B_d, D_d of (21); Q, R of (23); horizon S steps with
P_S = 0. For the augmented system z = [ε; F] with
A_aut = [[A_d, D_d e_1ᵀ], [0, G]], B_aut = [B_d; 0], Q_aut = diag(Q, 0),
write P = [[X, Y], [Yᵀ, Z]]. Because the disturbance block is autonomous:

- X_i follows the ordinary recursion (30) for (A_d, B_d, Q, R), independent of G;
- Y_i = Φ_iᵀ (X_{i+1} D_d e_1ᵀ + Y_{i+1} G) with Φ_i = A_d − B_d K_{x,i};
- K_0 = [K_x,0, K_f] with K_f = Σ_j β_j e_1ᵀ G^j and scalars
  β_j = (R + B_dᵀ X_1 B_d)⁻¹ r_jᵀ X_{j+1} D_d, r_0 = B_d, r_j = Φ_j r_{j−1}.

So K_f F = Σ_j β_j f̂_{i+j}: the β-weighted AR forecast of the disturbance. The plain
augmented recursion is kept in :func:`augmented_gain` as the reference it is tested against.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .memo import same_inputs_once

__all__ = ["finite_horizon_lqr", "dlqr", "augmented_gain", "StructuredGain", "companion", "forecast",
           "horizon_steps", "T_HORIZON", "MAX_HORIZON_STEPS"]

#: the paper's prediction horizon T_horizon [s] (Section 4.1)
T_HORIZON = 1.5
#: the longest horizon a controller is designed for [samples]: the design and, for the adaptive
#: controller, every step's forecast cost O(S); 10 000 is 50 s at Ts = 5 ms (the paper: 1.5 s)
MAX_HORIZON_STEPS = 10_000


def horizon_steps(horizon: float, Ts: float) -> int:
    """Horizon in samples, S = max(1, round(T_horizon / Ts)); ValueError above
    :data:`MAX_HORIZON_STEPS`.

    Parameters
    ----------
    horizon : float
        T_horizon [s].
    Ts : float
        Sampling period [s].

    Returns
    -------
    int
        S [steps].

    Raises
    ------
    ValueError
        When S exceeds :data:`MAX_HORIZON_STEPS`.

    Examples
    --------
    The paper's 1.5 s at Ts = 5 ms, and a horizon shorter than one sample:

    >>> horizon_steps(T_HORIZON, 0.005), horizon_steps(0.001, 0.005)
    (300, 1)
    """
    S = max(1, int(round(horizon / Ts)))
    if S > MAX_HORIZON_STEPS:
        raise ValueError(f"horizon {horizon:g} s is {S} steps of Ts = {Ts:g} s; at most {MAX_HORIZON_STEPS} "
                         "steps")
    return S


@same_inputs_once()
def finite_horizon_lqr(A: np.ndarray, B: np.ndarray, Q: np.ndarray, R: np.ndarray, S: int):
    """Backward Riccati recursion (30) with P_S = 0.

    Returns ``(K, P)``: K[i] = (R + Bᵀ P_{i+1} B)⁻¹ Bᵀ P_{i+1} A  (29) for i = 0..S−1 and
    P[i] for i = 0..S.

    Parameters
    ----------
    A : numpy.ndarray
        State matrix A_d, shape (nx, nx).
    B : numpy.ndarray
        Input matrix B_d, shape (nx, nu).
    Q : numpy.ndarray
        State weight of (23), shape (nx, nx).
    R : float or numpy.ndarray
        Input weight of (23) [1/V²], scalar or (nu, nu).
    S : int
        Horizon [steps], ≥ 1.

    Returns
    -------
    K : numpy.ndarray
        Gains (29), shape (S, nu, nx).
    P : numpy.ndarray
        Riccati matrices (30), shape (S + 1, nx, nx).

    Examples
    --------
    The scalar x⁺ = x + u with Q = R = 1 over S = 2 steps: P_2 = 0, P_1 = Q = 1, so
    K_0 = P_1 / (R + P_1) = 1/2 (and K_1 = 0, nothing is left to weigh).

    >>> K, P = finite_horizon_lqr(np.eye(1), np.eye(1), np.eye(1), 1.0, 2)
    >>> K.shape, float(K[0, 0, 0]), float(K[1, 0, 0])
    ((2, 1, 1), 0.5, 0.0)
    """
    if S < 1:
        raise ValueError("the horizon S must be ≥ 1 step")
    nx, nu = A.shape[0], B.shape[1]
    R = np.atleast_2d(R)
    P = np.zeros((S + 1, nx, nx))
    K = np.zeros((S, nu, nx))
    for i in range(S - 1, -1, -1):
        Pn = P[i + 1]
        BtP = B.T @ Pn
        G, BtPA = R + BtP @ B, BtP @ A
        # (29); one input: the reciprocal, what OpenBLAS's solve of the 1 × 1 system computes
        Ki = BtPA * (1.0 / G[0, 0]) if nu == 1 else np.linalg.solve(G, BtPA)
        K[i] = Ki
        AtP = A.T @ Pn                                         # Aᵀ P_{i+1}, once for both terms
        Pi = Q + AtP @ A - AtP @ B @ Ki                        # (30)
        P[i] = 0.5 * (Pi + Pi.T)
    return K, P


@same_inputs_once()
def dlqr(A: np.ndarray, B: np.ndarray, Q: np.ndarray, R: np.ndarray):
    """Infinite-horizon discrete LQR, u = −K x: returns ``(K, P)`` with P the stabilising
    solution of the DARE and K = (R + Bᵀ P B)⁻¹ Bᵀ P A of shape (nu, nx), as
    ``control.dlqr`` (whose third output, the closed-loop poles, is left out).

    Parameters
    ----------
    A : numpy.ndarray
        State matrix A_d, shape (nx, nx).
    B : numpy.ndarray
        Input matrix B_d, shape (nx, nu).
    Q : numpy.ndarray
        State weight of (23), shape (nx, nx).
    R : float or numpy.ndarray
        Input weight of (23) [1/V²], scalar or (nu, nu).

    Returns
    -------
    K : numpy.ndarray
        Gain, shape (nu, nx).
    P : numpy.ndarray
        Stabilising solution of the DARE, shape (nx, nx).

    Examples
    --------
    The scalar x⁺ = x + u with Q = R = 1: the DARE reads P² = P + 1, so P is the golden
    ratio 1.618… and K = P / (1 + P) = 0.618….

    >>> K, P = dlqr(np.eye(1), np.eye(1), np.eye(1), 1.0)
    >>> round(float(P[0, 0]), 6), round(float(K[0, 0]), 6)
    (1.618034, 0.618034)
    """
    R = np.atleast_2d(R)
    from scipy.linalg import solve_discrete_are  # on first use: ~0.2 s to import

    P = solve_discrete_are(A, B, Q, R)
    K = np.linalg.solve(R + B.T @ P @ B, B.T @ P @ A)
    return K, P


def companion(theta: np.ndarray) -> np.ndarray:
    """Companion matrix G of the AR model (40): first row θ, ones on the sub-diagonal.

    Parameters
    ----------
    theta : numpy.ndarray
        AR weights θ_1..θ_n.

    Returns
    -------
    numpy.ndarray
        G, shape (n, n).

    Examples
    --------
    >>> companion(np.array([0.5, 0.25, 0.125])).tolist()
    [[0.5, 0.25, 0.125], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]]
    """
    theta = np.asarray(theta, dtype=float)
    n = theta.size
    G = np.zeros((n, n))
    G[0] = theta
    if n > 1:
        G[1:, :-1] = np.eye(n - 1)
    return G


def augmented_gain(A_d, B_d, D_d, Q, R, Gs: list[np.ndarray], S: int) -> np.ndarray:
    """Reference path: K_0 of the plain finite-horizon recursion on the augmented system (32)-(33).

    ``Gs`` holds one companion matrix per disturbance (column of D_d). Cost O(S (9+n)³).

    Parameters
    ----------
    A_d, B_d, D_d : numpy.ndarray
        The model (21).
    Q : numpy.ndarray
        State weight of (23).
    R : float or numpy.ndarray
        Input weight of (23) [1/V²].
    Gs : list of numpy.ndarray
        One companion matrix per disturbance (column of D_d).
    S : int
        Horizon [steps].

    Returns
    -------
    numpy.ndarray
        K_0 = [K_x,0, K_f], shape (nu, nx + Σ n_k).

    See Also
    --------
    StructuredGain.design : the structured recursion this reference checks.

    Examples
    --------
    The scalar x⁺ = x + u + f with Q = R = 1 over S = 2 steps: minimising x_0² + u_0² + x_1²
    with x_1 = x_0 + u_0 + f_0 gives u_0 = −(x_0 + f_0)/2, so K_0 = [1/2, 1/2]:

    >>> K0 = augmented_gain(np.eye(1), np.eye(1), np.eye(1), np.eye(1), 1.0, [companion(np.array([0.5]))], 2)
    >>> K0.tolist()
    [[0.5, 0.5]]
    """
    nx = A_d.shape[0]
    sizes = [G.shape[0] for G in Gs]
    nz = nx + sum(sizes)
    A_aut = np.zeros((nz, nz))
    A_aut[:nx, :nx] = A_d
    off = nx
    for k, G in enumerate(Gs):
        A_aut[:nx, off] = D_d[:, k]                            # D_d e_1ᵀ
        A_aut[off:off + G.shape[0], off:off + G.shape[0]] = G
        off += G.shape[0]
    B_aut = np.zeros((nz, B_d.shape[1]))
    B_aut[:nx] = B_d
    Q_aut = np.zeros((nz, nz))
    Q_aut[:nx, :nx] = Q                                        # (33)
    K, _ = finite_horizon_lqr(A_aut, B_aut, Q_aut, R, S)
    return K[0]


@dataclass(frozen=True)
class StructuredGain:
    """The G-independent part of the adaptive gain: K_x,0 and the β_j of each disturbance.

    Attributes
    ----------
    K_x : numpy.ndarray
        State gain K_x,0, shape (1, nx).
    beta : numpy.ndarray
        β_{k,j}, shape (m, S): weight of the forecast f̂_k(i+j) in u^ε.
    S : int
        Horizon [steps].
    """

    K_x: np.ndarray
    beta: np.ndarray
    S: int

    @classmethod
    def design(cls, A_d, B_d, D_d, Q, R, S: int) -> "StructuredGain":
        """K_x,0 and the β_j of each disturbance (column of D_d) for the model (21), the weights
        Q, R [1/V²] of (23) and a horizon of S steps (the recursion of the module docstring).

        Parameters
        ----------
        A_d, B_d, D_d : numpy.ndarray
            The model (21).
        Q : numpy.ndarray
            State weight of (23).
        R : float or numpy.ndarray
            Input weight of (23) [1/V²].
        S : int
            Horizon [steps].

        Returns
        -------
        StructuredGain
            K_x,0, β and S.

        See Also
        --------
        augmented_gain : the plain augmented recursion, the reference.

        Examples
        --------
        The scalar x⁺ = x + u + f with Q = R = 1 over S = 2 steps (see :func:`augmented_gain`):
        K_x,0 = 1/2, β = [1/2, 0], and K_f agrees with the plain augmented recursion:

        >>> g = StructuredGain.design(np.eye(1), np.eye(1), np.eye(1), np.eye(1), 1.0, 2)
        >>> g.K_x.tolist(), g.beta.tolist()
        ([[0.5]], [[0.5, 0.0]])
        >>> theta = np.array([0.5])
        >>> K0 = augmented_gain(np.eye(1), np.eye(1), np.eye(1), np.eye(1), 1.0, [companion(theta)], 2)
        >>> np.allclose(g.K_f(0, theta), K0[0, 1:])
        True
        """
        K_x, beta = _structured(A_d, B_d, D_d, Q, R, S)
        return cls(K_x=K_x, beta=beta, S=S)

    def K_f(self, k: int, theta: np.ndarray) -> np.ndarray:
        """K_f of disturbance k for AR weights θ: Σ_j β_j e_1ᵀ G^j, shape (n,).

        Parameters
        ----------
        k : int
            The disturbance (column of D_d).
        theta : numpy.ndarray
            AR weights θ_1..θ_n.

        Returns
        -------
        numpy.ndarray
            K_f, shape (n,).
        """
        theta = np.asarray(theta, dtype=float)
        n = theta.size
        out = np.zeros(n)
        for l in range(n):
            F = np.zeros(n)
            F[l] = 1.0
            out[l] = self.beta[k] @ forecast(theta, F, self.S)
        return out



@same_inputs_once()
def _structured(A_d, B_d, D_d, Q, R, S: int) -> tuple[np.ndarray, np.ndarray]:
    """(K_x,0, β) of :meth:`StructuredGain.design`."""
    K, X = finite_horizon_lqr(A_d, B_d, Q, R, S)
    R = np.atleast_2d(R)
    c = np.linalg.inv(R + B_d.T @ X[1] @ B_d)              # (R + Bᵀ X_1 B)⁻¹
    Phi = A_d - B_d @ K[1:]                                # Φ_j = A_d − B_d K_j, j = 1..S−1
    r = B_d.copy()                                         # r_0 = B_d
    r_t = np.empty((S, 1, B_d.shape[0]))                   # r_jᵀ, stacked
    r_t[0] = r.T
    for j in range(1, S):
        r = Phi[j - 1] @ r                                 # r_j = Φ_j r_{j−1}
        r_t[j] = r.T
    beta = (c @ r_t @ X[1:S + 1] @ D_d)[:, 0, :].T          # β_j = c r_jᵀ X_{j+1} D_d, all j at once
    return K[0], np.ascontiguousarray(beta)


def forecast(theta: np.ndarray, F: np.ndarray, S: int) -> np.ndarray:
    """AR forecast f̂(i+j), j = 0..S−1, from F = [f_i, f_{i−1}, …, f_{i−n+1}] (36), (40).

    Parameters
    ----------
    theta : numpy.ndarray
        AR weights θ_1..θ_n.
    F : numpy.ndarray
        The last n disturbances, newest first [N m].
    S : int
        Horizon [steps].

    Returns
    -------
    numpy.ndarray
        f̂(i+j), j = 0..S−1 [N m].

    See Also
    --------
    drillctl.control.ar_kernel.ar_forecast_term : the compiled β-weighted forecast this is the reference of.

    Examples
    --------
    AR(1) with θ = 1/2 halves the disturbance at every step; the forecast is the first entry of
    G^j F:

    >>> forecast(np.array([0.5]), np.array([8.0]), 4).tolist()
    [8.0, 4.0, 2.0, 1.0]
    >>> theta, F = np.array([0.5, 0.25]), np.array([1.0, 2.0])
    >>> G = companion(theta)
    >>> np.allclose(forecast(theta, F, 5), [(np.linalg.matrix_power(G, j) @ F)[0] for j in range(5)])
    True
    """
    theta = np.asarray(theta, dtype=float)
    F = np.asarray(F, dtype=float)
    out = np.empty(S)
    out[0] = F[0]
    if S == 1:
        return out
    if theta.size == 0 or not np.any(theta):
        out[1:] = 0.0
        return out
    # scipy.signal is imported here, not with the module: it takes ~1 s to import (scipy.stats),
    # and only this reference path needs it
    from scipy.signal import lfilter, lfiltic

    a = np.concatenate([[1.0], -theta])                        # f_t − Σ θ_l f_{t−l} = 0
    zi = lfiltic([1.0], a, F[: theta.size])
    out[1:], _ = lfilter([1.0], a, np.zeros(S - 1), zi=zi)
    return out
