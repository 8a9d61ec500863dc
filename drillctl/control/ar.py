"""Autoregressive model of the measured disturbance, (35)-(40), with the order guard of
Section 3.2 (condition number of H) and a stability guard on the companion matrix."""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

__all__ = ["ARFit", "fit_ar", "hankel_lags", "spectral_radius", "RHO_TOL"]

#: relative slack of the stability guard: ρ(G) ≤ rho_max·(1 + RHO_TOL) is accepted. A noise-free
#: sinusoid is exactly AR(2) with |roots| = 1 ± ~1e-15; without the slack, rounding (and which of
#: np.roots or the Schur–Cohn test computes ρ) would decide whether rho_max = 1 accepts it.
RHO_TOL = 1e-9


@dataclass(frozen=True)
class ARFit:
    """Result of one AR fit.

    Attributes
    ----------
    theta : numpy.ndarray
        Weights θ_1..θ_n of (36); empty when every order was rejected.
    order : int
        The order n actually used (≤ the requested one).
    cond : float
        Condition number of H at the accepted order (inf if none).
    rho : float
        Spectral radius of the companion matrix G (0 for order 0).
    """

    theta: np.ndarray
    order: int
    cond: float
    rho: float


def hankel_lags(f: np.ndarray, n: int) -> tuple[np.ndarray, np.ndarray]:
    """H of (38) and the target vector of (37) from the window f (oldest first).

    Row t of H is [f_{t−1}, f_{t−2}, …, f_{t−n}] and the target is f_t, t = n..len(f)−1.

    Parameters
    ----------
    f : numpy.ndarray
        The window of the disturbance, oldest first [N m].
    n : int
        AR order.

    Returns
    -------
    H : numpy.ndarray
        Shape (len(f) − n, n).
    y : numpy.ndarray
        Shape (len(f) − n,).

    Raises
    ------
    ValueError
        When the window holds fewer than n + 1 values (39).

    Examples
    --------
    >>> H, y = hankel_lags(np.arange(5.0), 2)
    >>> H.tolist(), y.tolist()
    ([[1.0, 0.0], [2.0, 1.0], [3.0, 2.0]], [2.0, 3.0, 4.0])
    """
    f = np.asarray(f, dtype=float)
    N = f.size
    if N < n + 1:
        raise ValueError(f"the window holds {N} values; order {n} needs at least {n + 1} (39)")
    H = np.column_stack([f[n - 1 - l: N - 1 - l] for l in range(n)])
    return H, f[n:]


def spectral_radius(theta: np.ndarray) -> float:
    """Largest |root| of z^n − θ_1 z^(n−1) − … − θ_n, i.e. ρ(G).

    Parameters
    ----------
    theta : numpy.ndarray
        Weights θ_1..θ_n.

    Returns
    -------
    float
        ρ(G) [-]; 0 for an empty ``theta``.

    See Also
    --------
    drillctl.control.ar_kernel.schur_cohn_within : the compiled test of ρ(G) ≤ r (no roots).

    Examples
    --------
    z² − 0.25 has the roots ±0.5; z − 0.9 the root 0.9:

    >>> round(spectral_radius(np.array([0.0, 0.25])), 6), spectral_radius(np.array([0.9]))
    (0.5, 0.9)
    """
    theta = np.asarray(theta, dtype=float)
    if theta.size == 0:
        return 0.0
    if theta.size == 1:
        return abs(float(theta[0]))
    return float(np.max(np.abs(np.roots(np.concatenate([[1.0], -theta])))))


def fit_ar(f: np.ndarray, n: int, cond_max: float = np.inf, rho_max: float = np.inf) -> ARFit:
    """Least-squares AR(n) fit (37), Θ = H⁺ [f_n … f_{N−1}]ᵀ, lowering n while
    cond(H) > cond_max (multicollinearity, Section 3.2) or ρ(G) > rho_max (an unstable
    forecast whose gain grows over the horizon). A rank-deficient H (cond(H) = ∞: Θ is not
    determined) always lowers the order, also with cond_max = ∞. Order 0 means no forecast.

    Parameters
    ----------
    f : numpy.ndarray
        The window of the disturbance, oldest first [N m].
    n : int
        Requested AR order.
    cond_max : float, optional
        Largest condition number of H accepted.
    rho_max : float, optional
        Largest spectral radius of G accepted (with :data:`RHO_TOL` of slack).

    Returns
    -------
    ARFit
        The weights, the order used, cond(H) and ρ(G).

    See Also
    --------
    drillctl.control.ar_kernel.ar_fit : the compiled fit this is the reference of.

    Examples
    --------
    A sampled sinusoid is exactly AR(2): f_t = 2 cos(w) f_{t−1} − f_{t−2}, with both roots on the
    unit circle:

    >>> fit = fit_ar(np.sin(0.3 * np.arange(50)), 2)
    >>> fit.order, np.allclose(fit.theta, [2 * np.cos(0.3), -1.0]), round(fit.rho, 6)
    (2, True, 1.0)
    >>> fit_ar(np.zeros(50), 2).order                 # nothing to fit: no forecast
    0
    """
    f = np.asarray(f, dtype=float)
    for order in range(n, 0, -1):
        if f.size < order + 1:
            continue
        H, y = hankel_lags(f, order)
        U, s, Vt = np.linalg.svd(H, full_matrices=False)
        if s[0] == 0.0:
            continue
        # fewer equations than weights (N − n < n): H has rank < n and Θ is not determined;
        # the thin SVD would hide that behind min(N − n, n) singular values, so cond(H) = ∞
        rank_deficient = H.shape[0] < order or s[-1] == 0.0
        cond = np.inf if rank_deficient else float(s[0] / s[-1])
        if cond > cond_max or rank_deficient:
            continue
        theta = Vt.T @ ((U.T @ y) / s)                       # Θ = H⁺ y  (37)
        rho = spectral_radius(theta)
        if rho > rho_max * (1.0 + RHO_TOL) or not np.all(np.isfinite(theta)):
            continue
        return ARFit(theta=theta, order=order, cond=cond, rho=rho)
    return ARFit(theta=np.zeros(0), order=0, cond=np.inf, rho=0.0)
