"""The adaptive LQR of Algorithms 1-2 (Section 3.2)."""
from __future__ import annotations

import numpy as np

from ..core.ar import fit_ar
from ..core.lqr import StructuredGain, forecast
from .base import Controller, Design

WARMUPS = ("lqr", "open_loop", "hold")


class AdaptiveLQR(Controller):
    """Adaptive suboptimal LQR with an AR model of each measured disturbance.

    Each sample: keep the last N values of every disturbance f_k; once l ≥ N_min values
    exist, fit AR(n) by least squares (37), lowering the order while cond(H) > cond_max or
    ρ(G) > rho_max; build the augmented model (32) and apply u^ε = −K_0 z (34), with K_0
    from the structured finite-horizon recursion (see :mod:`drillctl.core.lqr`), then
    saturate u = clip(u_d + u^ε, ±u_max).

    Parameters
    ----------
    n : requested AR order.
    N : window length [samples]; N ≥ n + 1 (39).
    N_min : samples needed before the AR model is used; N_min > n.
    horizon : T_horizon = S·Ts [s].
    cond_max : λ of Section 3.2: the order is lowered while cond(H) > λ.
    rho_max : the order is lowered while the spectral radius of G exceeds this.
    warmup : what is applied while l < N_min:
        ``lqr`` — u^ε = −K_x,0 ε (the same law with no disturbance model);
        ``open_loop`` — u = u_d;
        ``hold`` — the disturbance is forecast as constant (AR(1), θ = 1).
    """

    info_fields = {}

    def __init__(self, name: str, n: int = 3, N: int = 220, N_min: int = 40, horizon: float = 1.5,
                 cond_max: float = 1e8, rho_max: float = 1.0, warmup: str = "lqr"):
        super().__init__(name)
        if N < n + 1:
            raise ValueError(f"window N = {N} must be ≥ n + 1 = {n + 1} (39)")
        if N_min <= n or N_min > N:
            raise ValueError(f"N_min = {N_min} must satisfy n < N_min ≤ N")
        if warmup not in WARMUPS:
            raise ValueError(f"warmup must be one of {WARMUPS}")
        self.n, self.N, self.N_min = n, N, N_min
        self.horizon, self.cond_max, self.rho_max, self.warmup = horizon, cond_max, rho_max, warmup

    def reset(self, design: Design) -> None:
        self.design = design
        self.S = max(1, int(round(self.horizon / design.Ts)))
        self.gain = StructuredGain.design(design.disc.A_d, design.disc.B_d, design.disc.D_d,
                                          design.Q, design.R, self.S)
        self.K_x = self.gain.K_x.ravel()
        m = design.disc.D_d.shape[1]
        self.m = m
        self._buf = np.zeros((m, self.N))      # ring buffer, newest at the end after roll
        self._count = 0
        self.info_fields = {"ar_order": (m,), "ar_theta": (m, self.n), "ar_cond": (m,)}
        self._info = self._empty_info()

    def _empty_info(self):
        return {"ar_order": np.zeros(self.m, dtype=np.int64),
                "ar_theta": np.zeros((self.m, self.n)),
                "ar_cond": np.full(self.m, np.nan)}

    def step(self, eps, f, u_d):
        f = np.atleast_1d(np.asarray(f, dtype=float))
        self._buf[:, :-1] = self._buf[:, 1:]
        self._buf[:, -1] = f
        self._count += 1
        l = min(self._count, self.N)
        info = self._empty_info()
        u_eps = -float(self.K_x @ eps)
        if self._count < self.N_min:
            if self.warmup == "open_loop":
                self._info = info
                return self.saturate(u_d)
            if self.warmup == "hold":
                u_eps -= float(self.gain.beta.sum(axis=1) @ f)   # f̂(i+j) = f_i for all j
        else:
            for k in range(self.m):
                window = self._buf[k, self.N - l:]
                fit = fit_ar(window, self.n, self.cond_max, self.rho_max)
                n_k = fit.order
                F = window[::-1][:max(n_k, 1)]                   # [f_i, f_{i−1}, …]
                f_hat = forecast(fit.theta, F, self.S)            # e_1ᵀ G^j F, j = 0..S−1
                u_eps -= float(self.gain.beta[k] @ f_hat)         # (34): −K_f F = −Σ β_j f̂(i+j)
                info["ar_order"][k] = n_k
                info["ar_theta"][k, :n_k] = fit.theta
                info["ar_cond"][k] = fit.cond
        self._info = info
        return self.saturate(u_d + u_eps)

    def info(self):
        return self._info
