"""Section 4.5 (Figs 16-17): steady-state amplitudes of the state under a sinusoidal torque.

Each point of the study is one forcing frequency f; its runs end with a measurement window of
whole periods of the forcing, after a settling time. On that window every quantity q (φ_b and
φ̇_b of every body b, and u) is fitted by least squares with

    q(t_k) ≈ a cos(2π f t_k) + b sin(2π f t_k) + c,

its steady-state amplitude is √(a² + b²), and the fit's relative residual
‖q − q̂‖ / ‖q̂ − c‖ says how far the response is from a sinusoid at f (a response that has
not settled, or is not periodic at the forcing frequency, has a large one).

:func:`fit_sinusoid` is the estimator; :func:`amplitude_columns` gives a run's columns of the
sweep's summary.csv; :func:`spectrum_table` and :func:`ratio_table` turn the summary into the
tidy table (one row per frequency, controller, body and quantity) and the LQG/adaptive ratios.
The study file's schema is :class:`drillctl.sweep.spectrum.SpectrumSpec`.
"""
from __future__ import annotations

import math
import re

import numpy as np
import pandas as pd

from ..analysis.metrics import EDGE
from ..plant.chain import Plant
from ..sim.simulate import Trace

__all__ = ["SineFit", "fit_sinusoid", "amplitude_columns", "spectrum_table", "ratio_table",
           "QUANTITIES"]

#: the fitted quantities of a body: its angle and its angular velocity (and u, body-less)
QUANTITIES = ("phi", "dphi")


class SineFit:
    """The least-squares fit of one signal at one frequency.

    Attributes
    ----------
    amplitude : √(a² + b²), in the signal's unit.
    phase : of a sin(ωt + phase) form [rad].
    offset : c, in the signal's unit.
    rel_residual : ‖q − q̂‖ / ‖q̂ − c‖ (0 for an exact sinusoid; inf for a constant signal
        that is not fitted exactly).
    """

    __slots__ = ("amplitude", "phase", "offset", "rel_residual")

    def __init__(self, amplitude: float, phase: float, offset: float, rel_residual: float):
        self.amplitude, self.phase, self.offset, self.rel_residual = amplitude, phase, offset, rel_residual


def fit_sinusoid(t: np.ndarray, q: np.ndarray, frequency: float) -> SineFit:
    """Fit q(t) ≈ a cos(2π f t) + b sin(2π f t) + c by least squares on the samples ``t`` [s],
    ``q`` at ``frequency`` f [Hz] (take ``t`` over whole periods: then the three columns are
    near orthogonal and a transient or a harmonic shows in the residual, not in a, b)."""
    t = np.asarray(t, dtype=float)
    q = np.asarray(q, dtype=float)
    if t.size < 3 or not np.isfinite(q).all():
        return SineFit(math.nan, math.nan, math.nan, math.nan)
    w = 2.0 * math.pi * frequency
    X = np.column_stack([np.cos(w * t), np.sin(w * t), np.ones_like(t)])
    coef, *_ = np.linalg.lstsq(X, q, rcond=None)
    osc = X[:, :2] @ coef[:2]
    resid = float(np.linalg.norm(q - X @ coef))
    size = float(np.linalg.norm(osc))
    rel = resid / size if size > 0 else (0.0 if resid == 0 else math.inf)
    a, b = coef[0], coef[1]
    # a cos + b sin = A sin(wt + phase) with A = √(a² + b²), phase = atan2(a, b)
    return SineFit(float(math.hypot(a, b)), float(math.atan2(a, b)), float(coef[2]), rel)


def _window(trace: Trace, t_from: float) -> slice:
    start = int(np.searchsorted(trace.t, t_from - EDGE * max(abs(t_from), 1.0)))
    return slice(start, trace.t.size)


def amplitude_columns(trace: Trace, plant: Plant, frequency: float, t_from: float) -> dict[str, float]:
    """``amp_<q>`` and ``res_<q>`` (amplitude and relative residual, :func:`fit_sinusoid`) of
    every quantity of a run on its samples from ``t_from`` [s] to its end: q = phi<b> [rad],
    dphi<b> [rad/s] for each body b, and u [V]. NaN when the run stopped before the window."""
    n = plant.n_bodies
    names = [f"{q}{b}" for q in QUANTITIES for b in range(n)] + ["u"]
    if trace.status != "ok" or trace.t.size == 0 or trace.t[-1] < t_from:
        return {f"{k}_{q}": math.nan for q in names for k in ("amp", "res")}
    sl = _window(trace, t_from)
    t = trace.t[sl]
    signals = {f"phi{b}": trace.x[sl, plant.angle_index(b)] for b in range(n)}
    signals.update({f"dphi{b}": trace.x[sl, plant.velocity_index(b)] for b in range(n)})
    signals["u"] = trace.u[sl]
    out: dict[str, float] = {}
    for name in names:
        fit = fit_sinusoid(t, signals[name], frequency)
        out[f"amp_{name}"], out[f"res_{name}"] = fit.amplitude, fit.rel_residual
    return out


_AMP = re.compile(r"^amp_(phi|dphi)(\d+)$|^amp_(u)$")


def spectrum_table(summary: pd.DataFrame) -> pd.DataFrame:
    """The sweep's summary (one row per frequency x controller, ``amp_*``/``res_*`` columns)
    as the tidy table: frequency, controller, body (empty for u), quantity (phi, dphi, u),
    amplitude, rel_residual, status, sorted by frequency, controller, quantity, body."""
    rows = []
    for col in summary.columns:
        m = _AMP.match(col)
        if not m:
            continue
        quantity = m.group(1) or m.group(3)
        body = int(m.group(2)) if m.group(2) is not None else None
        res_col = "res_" + col[4:]
        for _, r in summary.iterrows():
            rows.append({"frequency": float(r["frequency"]), "controller": r["controller"],
                         "body": body, "quantity": quantity, "amplitude": float(r[col]),
                         "rel_residual": float(r[res_col]), "status": r.get("status", "ok")})
    out = pd.DataFrame(rows, columns=["frequency", "controller", "body", "quantity", "amplitude",
                                      "rel_residual", "status"])
    out["body"] = out["body"].astype("Int64")
    order = {"phi": 0, "dphi": 1, "u": 2}
    out = out.assign(_q=out["quantity"].map(order))
    out = out.sort_values(["frequency", "controller", "_q", "body"], kind="stable").drop(columns="_q")
    return out.reset_index(drop=True)


def ratio_table(tidy: pd.DataFrame, num: str = "lqg", den: str = "adaptive") -> pd.DataFrame:
    """amplitude(``num``) / amplitude(``den``) per frequency, body and quantity (> 1: ``den``
    damps better), from :func:`spectrum_table`; empty when either controller is missing."""
    cols = ["frequency", "body", "quantity", f"amp_{num}", f"amp_{den}", "ratio"]
    a = tidy[tidy["controller"] == num]
    b = tidy[tidy["controller"] == den]
    if a.empty or b.empty:
        return pd.DataFrame(columns=cols)
    key = ["frequency", "body", "quantity"]
    m = a[key + ["amplitude"]].merge(b[key + ["amplitude"]], on=key, suffixes=(f"_{num}", f"_{den}"))
    m = m.rename(columns={f"amplitude_{num}": f"amp_{num}", f"amplitude_{den}": f"amp_{den}"})
    m["ratio"] = m[f"amp_{num}"] / m[f"amp_{den}"]
    return m[cols]
