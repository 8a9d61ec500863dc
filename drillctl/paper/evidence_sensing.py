"""The evidence of the sensing study (beyond the paper, issue #25): how much noise and delay on
the (24)-(25) sensors, and how little measurement, the adaptive LQR's advantage survives. Named
numbers measured in the sweeps' tidy summaries (study id -> DataFrame), means over the sensor
seeds of each point."""
from __future__ import annotations

import math

import numpy as np

__all__ = ["sensing_noise", "sensing_delay", "sensing_surface", "first_above"]


def _means(df, x: str):
    """Mean Jx per value of ``x`` (rows) and controller (columns), of the runs that finished."""
    ok = df[(df["status"] == "ok") & np.isfinite(df["Jx"].astype(float))]
    return ok.pivot_table(index=x, columns="controller", values="Jx", aggfunc="mean").sort_index()


def first_above(x: np.ndarray, a: np.ndarray, b: np.ndarray) -> float:
    """The smallest x at which a > b (inf when a ≤ b everywhere): where the adaptive LQR's mean
    Jx first exceeds another controller's.

    Examples
    --------
    >>> first_above(np.array([0.0, 1.0, 2.0]), np.array([1.0, 2.0, 3.0]), np.array([2.0, 2.5, 2.9]))
    2.0
    >>> first_above(np.array([0.0, 1.0]), np.array([1.0, 1.0]), np.array([2.0, 2.0]))
    inf
    """
    above = np.flatnonzero(a > b)
    return float(x[above[0]]) if above.size else math.inf


def _crossings(piv, scale: float = 1.0) -> dict[str, float]:
    x = piv.index.to_numpy(dtype=float) * scale
    a = piv["adaptive"].to_numpy()
    return {"x_lqr": first_above(x, a, piv["lqr"].to_numpy()), "x_lqg": first_above(x, a, piv["lqg"].to_numpy()),
            "lo": float(a[0]), "hi": float(a[-1]), "x_max": float(x[-1]),
            "lqr": float(piv["lqr"].iloc[0]), "lqg": float(piv["lqg"].iloc[0])}


def sensing_noise(res: dict, params: dict) -> dict[str, float]:
    """Noise s [N m] on each (25) sensor from which the adaptive LQR's mean Jx exceeds the plain
    LQR's (``x_lqr``) and the LQG's (``x_lqg``); its mean at s = 0 and at the largest s."""
    return _crossings(_means(res["sensing_noise"], "s"))


def sensing_delay(res: dict, params: dict) -> dict[str, float]:
    """The same against the (25) disturbance's delay, in ms (d samples of 5 ms)."""
    return _crossings(_means(res["sensing_delay"], "delay_ms"))


def sensing_surface(res: dict, params: dict) -> dict[str, float]:
    """Mean Jx of each controller, surface-only (``*_s``) and full (``*_f``) measurement, at the
    telemetry delay ``params.delay_ms``."""
    df = res["sensing_surface"]
    df = df[np.isclose(df["delay_ms"].astype(float), float(params["delay_ms"]))]
    ok = df[(df["status"] == "ok") & np.isfinite(df["Jx"].astype(float))]
    m = ok.groupby(["controller", "measured"])["Jx"].mean()
    out = {}
    for c, tag in (("adaptive", "a"), ("lqg", "g"), ("lqr", "r")):
        for setup, s in (("surface", "s"), ("full", "f")):
            out[f"{tag}_{s}"] = float(m.get((c, setup), math.nan))
    out["bad"] = float(len(df) - len(ok))
    return out
