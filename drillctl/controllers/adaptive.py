"""The adaptive LQR of Algorithms 1-2 (Section 3.2)."""
from __future__ import annotations

import numpy as np

from ..control.ar import fit_ar
from ..control.contract import Controller, Design, designed
from ..control.lqr import T_HORIZON, StructuredGain, augmented_gain, companion, forecast, horizon_steps
from ..control.record import LAW_ADAPTIVE, WARMUP_CODES, LawRecord

__all__ = ["AdaptiveLQR", "check_window", "WARMUPS", "PATHS"]

WARMUPS = ("lqr", "open_loop", "hold")
PATHS = ("fast", "structured", "augmented")


def check_window(n: int, N: int, N_min: int) -> None:
    """Raise ValueError unless the AR window fits the order: N ≥ n + 1 (39) and n < N_min ≤ N.

    Parameters
    ----------
    n : int
        AR order.
    N : int
        Window length [samples].
    N_min : int
        Samples needed before the AR model is used [samples].

    Raises
    ------
    ValueError
        When N < n + 1 or not n < N_min ≤ N.
    """
    if N < n + 1:
        raise ValueError(f"N = {N} must be >= n + 1 = {n + 1} (39)")
    if not n < N_min <= N:
        raise ValueError(f"N_min = {N_min} must satisfy n < N_min <= N (n = {n}, N = {N})")


class AdaptiveLQR(Controller):
    """Adaptive suboptimal LQR with an AR model of each measured disturbance.

    Each sample: keep the last N values of every disturbance f_k; once l ≥ N_min values
    exist, fit AR(n) by least squares (37), lowering the order while cond(H) > cond_max or
    ρ(G) > rho_max; build the augmented model (32) and apply u^ε = −K_0 z (34), with K_0
    from the structured finite-horizon recursion (see :mod:`drillctl.control.lqr`), then
    saturate u = clip(u_d + u^ε, ±u_max).

    Parameters
    ----------
    name : str
        The run's name (its HDF5 group and summary row).
    n : int, optional
        Requested AR order.
    N : int, optional
        Window length [samples]; N ≥ n + 1 (39).
    N_min : int, optional
        Samples needed before the AR model is used [samples]; N_min > n.
    horizon : float, optional
        T_horizon = S·Ts [s].
    cond_max : float, optional
        λ of Section 3.2: the order is lowered while cond(H) > λ.
    rho_max : float, optional
        The order is lowered while the spectral radius of G exceeds this [-].
    warmup : str, optional
        What is applied while l < N_min:
        ``lqr`` — u^ε = −K_x,0 ε (the same law with no disturbance model);
        ``open_loop`` — u = u_d;
        ``hold`` — the disturbance is forecast as constant (AR(1), θ = 1).
    path : str, optional
        How K_0 z is computed each sample (the same control law, three implementations):
        ``fast`` — the compiled kernel :func:`drillctl.control.ar_kernel.ar_forecast_term`: QR of
        [H y] and SVD of the small R for the fit, a Schur–Cohn test for ρ(G), and the
        β-weighted AR forecast (the default);
        ``structured`` — the numpy reference: ``fit_ar`` (SVD of H, ``np.roots``) and the
        ``lfilter`` forecast weighted by β;
        ``augmented`` — the plain reference: ``fit_ar`` and K_0 of the finite-horizon Riccati
        recursion on the augmented system (32)-(33) every sample (``augmented_gain``), O(S (9+n)³).

    Attributes
    ----------
    K_x : ndarray, shape (1, nx)
        State gain K_x,0 of K_0 = [K_x,0, K_f] (34), fixed for the run: u^ε = −K_x ε − K_f F
        [V per rad, rad/s, N m of ε].
    beta : ndarray, shape (m, S)
        β_{k,j}: the weight of the forecast f̂_k(i+j) [N m] in u^ε, so K_f F = Σ_j β_j f̂(i+j).
    S : int
        Horizon S = T_horizon/Ts [samples].
    gain : StructuredGain
        The three above as designed (:class:`drillctl.control.lqr.StructuredGain`).

    These exist after the first ``reset(design)`` (each run resets); reading one before raises
    :class:`~drillctl.control.contract.NotDesignedError`. K_f changes every sample with the AR fit.
    """

    info_fields = {}
    K_x = designed("state gain K_x,0 (34), shape (1, nx)")
    beta = designed("forecast weights β_{k,j}, shape (m, S)")
    S = designed("horizon S = T_horizon/Ts [samples]")
    gain = designed("the structured gain (K_x,0 and β) of the design")

    def __init__(self, name: str, n: int = 3, N: int = 220, N_min: int = 40, horizon: float = T_HORIZON,
                 cond_max: float = 1e8, rho_max: float = 1.0, warmup: str = "lqr", path: str = "fast"):
        super().__init__(name)
        check_window(n, N, N_min)
        if warmup not in WARMUPS:
            raise ValueError(f"warmup must be one of {WARMUPS}")
        if path not in PATHS:
            raise ValueError(f"path must be one of {PATHS}")
        self.path = path
        self.n, self.N, self.N_min = int(n), int(N), int(N_min)
        self.horizon, self.warmup = horizon, warmup
        # plain floats: one compiled specialisation of the kernel serves every scenario
        self.cond_max, self.rho_max = float(cond_max), float(rho_max)

    def _reset_impl(self, design: Design) -> None:
        self.S = horizon_steps(self.horizon, design.Ts)
        self.gain = StructuredGain.design(design.disc.A_d, design.disc.B_d, design.disc.D_d,
                                          design.Q, design.R, self.S)
        self.K_x = np.ascontiguousarray(self.gain.K_x)                 # (1, nx)
        self.beta = np.ascontiguousarray(self.gain.beta)
        m = self.m = design.n_disturbances
        # the law's settings and state, stepped in place here and by the compiled loop
        self._law = LawRecord.of(LAW_ADAPTIVE, design.u_max, n=self.n, N=self.N, N_min=self.N_min,
                                 warmup=WARMUP_CODES[self.warmup], cond_max=self.cond_max, rho_max=self.rho_max,
                                 k_x=self.K_x[0], beta=self.beta, beta_sum=self.beta.sum(axis=1),
                                 buf=np.zeros((m, self.N)), order=np.zeros(m, dtype=np.int64),
                                 theta=np.zeros((m, self.n)), cond=np.full(m, np.nan))
        self.info_fields = {"ar_order": (m,), "ar_theta": (m, self.n), "ar_cond": (m,)}

    def _step_impl(self, eps: np.ndarray, f: np.ndarray, u_d: float) -> float:
        from ..control.steps import adaptive_step, adaptive_window, lqr_step  # numba, on first use

        law = self._law
        eps = np.ascontiguousarray(eps, dtype=float)
        f = np.ascontiguousarray(f, dtype=float).reshape(-1)
        if self.path == "fast":
            return adaptive_step(eps, f, float(u_d), law.ints, law.floats, law.k_x, law.beta, law.beta_sum, law.buf,
                                 law.order, law.theta, law.cond)
        u_eps, due = adaptive_window(eps, f, law.ints, law.k_x, law.beta_sum, law.buf, law.order, law.theta,
                                     law.cond)
        if not due:
            return u_d + u_eps
        buf, l = law.buf, min(law.count, self.N)
        fits = [fit_ar(buf[k, self.N - l:], self.n, self.cond_max, self.rho_max) for k in range(self.m)]
        for k, fit in enumerate(fits):
            law.order[k], law.theta[k, :fit.order], law.cond[k] = fit.order, fit.theta, fit.cond
        if self.path == "structured":
            for k, fit in enumerate(fits):
                F = buf[k, ::-1][:max(fit.order, 1)]                 # [f_i, f_{i−1}, …]
                f_hat = forecast(fit.theta, F, self.S)               # e_1ᵀ G^j F, j = 0..S−1
                u_eps -= float(self.beta[k] @ f_hat)                 # (34): −K_f F = −Σ β_j f̂(i+j)
            return u_d + u_eps
        # order 0 is no forecast beyond f_i: G = [[0]], F = [f_i]
        Gs = [companion(fit.theta if fit.order else np.zeros(1)) for fit in fits]
        z = np.concatenate([eps] + [buf[k, ::-1][:G.shape[0]] for k, G in enumerate(Gs)])
        d = self.design.disc
        K0 = augmented_gain(d.A_d, d.B_d, d.D_d, self.design.Q, self.design.R, Gs, self.S)
        return lqr_step(z, float(u_d), np.ascontiguousarray(K0.ravel()))   # (34): u^ε = −K_0 z

    def info(self) -> dict[str, np.ndarray]:
        """The last sample's AR fit of each disturbance (copies of the record's).

        Returns
        -------
        dict of str to numpy.ndarray
            ``ar_order`` (m,), ``ar_theta`` (m, n) and ``ar_cond``, cond(H) (m,); order 0, θ 0 and
            cond NaN where no fit was made.
        """
        law = self._law
        return {"ar_order": law.order.copy(), "ar_theta": law.theta.copy(), "ar_cond": law.cond.copy()}

    def _compiled_law(self) -> LawRecord | None:
        """This law's record for the compiled loop (path ``fast`` only)."""
        return self._law if self.path == "fast" else None
