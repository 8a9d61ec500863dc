"""The evidence of Sections 4.2 (Fig 6) and 4.6 (Figs 18a, 18b, 19a, 19b): named numbers
measured in the sweeps' tidy summaries (one row per point x controller; study id -> DataFrame).
"Fails" is read as unsettled (status not ok, or ran but not converged)."""
from __future__ import annotations

import math

import numpy as np

__all__ = ["noise_sweep", "window_sweep", "ts_sweep", "horizon_sweep", "ar_orders"]


def _spearman(x, y) -> float:
    """Spearman's rank correlation (Pearson's on average ranks)."""
    import pandas as pd

    rx, ry = pd.Series(x).rank().to_numpy(), pd.Series(y).rank().to_numpy()
    if rx.size < 2 or np.ptp(rx) == 0 or np.ptp(ry) == 0:
        return float("nan")
    return float(np.corrcoef(rx, ry)[0, 1])


def _ok(df) -> np.ndarray:
    """Rows whose run finished: status ok and a finite Jx."""
    return ((df["status"] == "ok") & np.isfinite(df["Jx"].astype(float))).to_numpy()


def _failed(df) -> np.ndarray:
    """Rows that "fail" in the paper's sense of Section 4.6 — here *unsettled*: status not ok
    (what a sweep counts as failed), or ran but not converged
    (an angle or velocity error still moves by ≥ 0.01 over the last 2 s)."""
    conv = df["converged"].astype(str).str.lower() == "true" if "converged" in df else False
    return ~(_ok(df) & np.asarray(conv))


def noise_sweep(res: dict, params: dict) -> dict[str, float]:
    """Fig 6, one controller (``params.controller``): mean Jx over the seeds of each g."""
    df = res["fig06_noise"]
    ok = df[_ok(df)]
    d = ok[ok["controller"] == params["controller"]].groupby("g")["Jx"].agg(["mean", "std", "count"])
    g = d.index.to_numpy(dtype=float)
    lo, hi = d.iloc[0], d.iloc[-1]
    se = (hi["std"] if np.isfinite(hi["std"]) else 0.0) / np.sqrt(hi["count"])
    return {"lo": float(lo["mean"]), "hi": float(hi["mean"]), "g_max": float(g[-1]),
            "gap": float(hi["mean"] - lo["mean"]), "se2": float(2 * se), "rho": _spearman(g, d["mean"]),
            "bad": float((~_ok(df)).sum()), "n": float(len(df))}


def window_sweep(res: dict, params: dict) -> dict[str, float]:
    """Fig 18a: Jx against T_N, one curve per Ts."""
    df = res["fig18a_window"]
    piv = df[_ok(df)].pivot_table(index="T_N", columns="Ts", values="Jx", aggfunc="mean").sort_index()
    rises = falls = 0
    for c in piv.columns:
        s = piv[c].dropna().to_numpy()
        rises += int(s.size >= 2 and s[-1] > s[0])
        falls += int((np.diff(s) < 0).sum())
    fail, short = _failed(df), (df["T_N"] < 1.0 - 1e-9).to_numpy()
    out = {"rises": float(rises), "n_ts": float(piv.shape[1]), "falls": float(falls),
           "k_short": float((fail & short).sum()), "n_short": float(short.sum()),
           "k_long": float((fail & ~short).sum()), "n_long": float((~short).sum()),
           "dts_min": math.nan, "dts_max": math.nan, "k_pos": 0.0, "n_tn": 0.0, "mono": 0.0}
    if piv.shape[1] >= 2:
        both = piv.iloc[:, 0].notna() & piv.iloc[:, -1].notna()
        diff = (piv.iloc[:, -1] - piv.iloc[:, 0])[both]
        out.update(dts_min=float(diff.min()), dts_max=float(diff.max()), k_pos=float((diff > 0).sum()),
                   n_tn=float(both.sum()),
                   mono=float((np.diff(piv[both].to_numpy(), axis=1) > 0).all(axis=1).sum()))
    return out


def ts_sweep(res: dict, params: dict) -> dict[str, float]:
    """Fig 18b: Jx against Ts at T_N = 1.5 s."""
    df = res["fig18b_ts"]
    ok = df[_ok(df)].sort_values("Ts")
    Ts, Jx = ok["Ts"].to_numpy(float), ok["Jx"].to_numpy(float)
    return {"jx_first": float(Jx[0]), "jx_last": float(Jx[-1]), "rho": _spearman(Ts, Jx),
            "falls": float((np.diff(Jx) < 0).sum()), "steps": float(len(Jx) - 1),
            "bad": float(_failed(df).sum())}


def horizon_sweep(res: dict, params: dict) -> dict[str, float]:
    """Fig 19a: Jx against T_horizon; T* is the shortest settled horizon above every
    unsettled one (NaN when none is unsettled)."""
    d = res["fig19a_horizon"].sort_values("T_horizon")
    h, jx = d["T_horizon"].to_numpy(float), d["Jx"].to_numpy(float)
    fail, ok = _failed(d), _ok(d)
    t_star, clean = math.nan, 0.0
    if fail.any():
        above = ~fail & (h > h[fail].max())
        t_star = float(h[above].min()) if above.any() else math.inf
        clean = float(fail[h < t_star].all())
    flat = ok & (h >= 1.0 - 1e-9)
    j = jx[flat] if flat.any() else np.array([math.nan])
    return {"t_star": t_star, "clean": clean, "k_fail": float(fail.sum()), "n": float(len(d)),
            "flat_min": float(j.min()), "flat_max": float(j.max()),
            "flat_pct": float(100 * (j.max() - j.min()) / j.min())}


def ar_orders(res: dict, params: dict) -> dict[str, float]:
    """Fig 19b: relative RMS error of the AR(n) forecasts per window (``rel<n>_<window>``) and
    the counts the criteria read, with the claim's thresholds ``no_better``, ``close``, ``gain``."""
    df = res["fig19b_ar_order"]
    wins = list(df["window"].drop_duplicates())
    rel = {w: df[df["window"] == w].set_index("n")["rel_rms"].astype(float) for w in wins}
    theta1 = {w: float(str(df[(df["window"] == w) & (df["n"] == 1)]["theta"].iloc[0]).split()[0]) for w in wins}
    out: dict[str, float] = {f"rel{n}_{w}": float(rel[w][n]) for w in wins for n in rel[w].index}
    out["n_win"] = float(len(wins))
    out["k_ar1"] = float(sum(theta1[w] >= 0 and rel[w][1] >= params["no_better"] for w in wins))
    out["k_ar2"] = float(sum(rel[w][2] <= params["close"] for w in wins))
    out["k_best"] = float(sum(int(rel[w].idxmin()) == 3 for w in wins))
    out["k_best13"] = float(sum(int(rel[w][rel[w].index <= 3].idxmin()) == 3 for w in wins))
    out["k_gain"] = float(sum(rel[w][rel[w].index > 3].min() < params["gain"] * rel[w][3] for w in wins))
    return out
