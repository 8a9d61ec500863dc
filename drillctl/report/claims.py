"""The claims of Sections 4.2, 4.5, 4.6 and 4.7 (Figs 6, 16-17, 18a, 18b, 19a, 19b, 21) beside the evidence of the
sweeps' ``summary.csv`` (``make sweeps``); every row states the criterion that decides whether
the claim holds."""
from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from .markdown import Row, fmt, grade, yes
from .study_claims import elements_rows, spectrum_rows

__all__ = ["SWEEPS", "SWEEP_BEGIN", "SWEEP_END", "sweep_rows", "missing_sweeps", "load_sweeps"]

#: the sweeps (``drillctl sweep scenarios/sweeps/<name>.yaml``) whose results the claims read
SWEEPS = ("fig06_noise", "fig16_17_spectrum", "fig18a_window", "fig18b_ts", "fig19a_horizon",
          "fig19b_ar_order", "fig21_elements")
SWEEP_BEGIN, SWEEP_END = "<!-- sweep-table:begin -->", "<!-- sweep-table:end -->"

#: Spearman rank correlation a trend needs to count as "rising" (Figs 6 and 18b)
RHO_RISING = {"fig06_noise": 0.8, "fig18b_ts": 0.5}
#: Jx over T_horizon ≥ 1 s is "flat" when (max − min)/min stays below this (Fig 19a)
FLAT_REL = 0.01
#: how far the failure threshold of Fig 19a may sit from the paper's 0.5 s [s]
HORIZON_TOL = 0.1
#: Fig 19b: "close" = relative RMS error at most this; "cannot oscillate" = at least this
AR_CLOSE, AR_NO_BETTER = 0.5, 0.9
#: Fig 19b: an order above 3 "gains" when its relative RMS error is below this × AR(3)'s
AR_GAIN = 0.9


def load_sweeps(sweeps_dir: Path) -> dict[str, "pd.DataFrame"]:
    """summary.csv of each sweep of :data:`SWEEPS` found under ``sweeps_dir``, by name."""
    import pandas as pd

    out = {}
    for name in SWEEPS:
        path = Path(sweeps_dir) / name / "summary.csv"
        if path.is_file():
            out[name] = pd.read_csv(path, converters={"status": str, "message": str})
    return out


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


def _ms(Ts: float) -> str:
    return f"{fmt(1e3 * Ts, 3)} ms"


def _noise_rows(df) -> list[Row]:
    """Fig 6: mean Jx over the seeds of each g, per controller."""
    rows = []
    ok = df[_ok(df)]
    n_bad = int((~_ok(df)).sum())
    for ctrl in df["controller"].drop_duplicates():
        d = ok[ok["controller"] == ctrl].groupby("g")["Jx"].agg(["mean", "std", "count"])
        if len(d) < 2:
            continue
        g = d.index.to_numpy(dtype=float)
        lo, hi = d.iloc[0], d.iloc[-1]
        se = (hi["std"] if np.isfinite(hi["std"]) else 0.0) / np.sqrt(hi["count"])
        rho = _spearman(g, d["mean"])
        gap = hi["mean"] - lo["mean"]
        picks = sorted({float(g[np.argmin(np.abs(g - v))]) for v in (g[0], 50.0, 100.0, g[-1])})
        cells = ", ".join(f"{fmt(d.loc[v, 'mean'])} ± {fmt(d.loc[v, 'std'] if d.loc[v, 'count'] > 1 else 0.0, 3)}"
                          f" (g = {fmt(v)})" for v in picks)
        seeds = int(d["count"].max())
        rows.append(Row(
            "4.2 (Fig 6)",
            f"Jx(8 s) vs noise variance g [N²m²], {ctrl} (grows: mean at the largest g − mean at "
            f"g = {fmt(g[0])} > 2 SE, and Spearman ρ(g, mean Jx) ≥ {RHO_RISING['fig06_noise']}; "
            "partly: one of the two)",
            "Jx grows with g",
            f"mean ± SD over {seeds} seeds: {cells}; gap {fmt(gap, 3)} vs 2 SE = {fmt(2 * se, 3)}; "
            f"ρ = {fmt(rho, 2)}; runs not ok: {n_bad}/{len(df)}",
            grade(int(gap > 2 * se) + int(rho >= RHO_RISING["fig06_noise"]), 2)))
    return rows


def _window_rows(df) -> list[Row]:
    """Fig 18a: Jx against T_N, one curve per Ts."""
    ok = df[_ok(df)]
    piv = ok.pivot_table(index="T_N", columns="Ts", values="Jx", aggfunc="mean").sort_index()
    ts = list(piv.columns)
    rows = []
    if ts and len(piv) >= 2:
        rises, falls, steady_from = 0, [], float(piv.index[0])
        for c in ts:
            s = piv[c].dropna()
            rises += int(s.iloc[-1] > s.iloc[0])
            drop = np.nonzero(np.diff(s.to_numpy()) < 0)[0]
            falls += [(float(s.index[i]), float(s.index[i + 1])) for i in drop]
            if drop.size:
                steady_from = max(steady_from, float(s.index[drop[-1] + 1]))
        ref = min(ts, key=lambda v: abs(v - 0.005))
        s = piv[ref].dropna()
        where = sorted(set(falls))
        fall_txt = ("none" if not where else f"{len(falls)} (" + ", ".join(
            f"{fmt(a)}→{fmt(b)} s" for a, b in where[:3]) + (", …" if len(where) > 3 else "") + ")")
        holds = "no" if rises < len(ts) else ("yes" if not falls else "partly")
        rows.append(Row(
            "4.6 (Fig 18a)",
            "Jx(8 s) vs T_N = N·Ts, one curve per Ts (rises: Jx(longest T_N) > Jx(shortest) at every "
            "Ts; yes if no step between neighbouring T_N falls, partly if some do)",
            "rises with N for every Ts",
            f"at Ts = {_ms(ref)}: {fmt(s.iloc[0])} ({fmt(s.index[0])} s) → {fmt(s.iloc[-1])} ({fmt(s.index[-1])} s); "
            f"rises at {rises}/{len(ts)} Ts; falling steps: {fall_txt}; non-decreasing from "
            f"T_N = {fmt(steady_from)} s at every Ts",
            holds))
    fail = _failed(df)
    short = (df["T_N"] < 1.0 - 1e-9).to_numpy()
    k_s, n_s = int((fail & short).sum()), int(short.sum())
    k_l, n_l = int((fail & ~short).sum()), int((~short).sum())
    j0 = ok[ok["T_N"] == ok["T_N"].min()]["Jx"] if len(ok) else ok["Jx"]
    rows.append(Row(
        "4.6 (Fig 18a)",
        "failures at T_N < 1 s (the paper's \"fails\", read as unsettled: status not ok, or ran but not "
        "converged; yes if every point with T_N < 1 s is unsettled, partly if some)",
        "fails for T_N < 1 s",
        f"unsettled: {k_s}/{n_s} points with T_N < 1 s, {k_l}/{n_l} with T_N ≥ 1 s"
        + (f"; Jx at T_N = {fmt(ok['T_N'].min())} s: {fmt(j0.min())}…{fmt(j0.max())} over Ts" if len(j0) else ""),
        grade(k_s, n_s)))
    if len(ts) >= 2:
        lo, hi = piv[ts[0]], piv[ts[-1]]
        both = lo.notna() & hi.notna()
        diff = (hi - lo)[both]
        sub = piv[both]
        mono = int((np.diff(sub.to_numpy(), axis=1) > 0).all(axis=1).sum())
        n = int(both.sum())
        k = int((diff > 0).sum())
        holds = "no" if k < n or n == 0 else ("yes" if mono < n else "partly")
        rows.append(Row(
            "4.6 (Fig 18a)",
            f"Jx vs Ts across the Fig 18a curves (rises: Jx({_ms(ts[-1])}) > Jx({_ms(ts[0])}) at every "
            "T_N; not monotonically: Jx not increasing in Ts at some T_N, else partly)",
            "overall rises with Ts, not monotonically",
            f"Jx({_ms(ts[-1])}) − Jx({_ms(ts[0])}) = {fmt(diff.min(), 3)}…{fmt(diff.max(), 3)}, > 0 at {k}/{n} T_N; "
            f"increasing in Ts at {mono}/{n} T_N",
            holds))
    return rows


def _ts_rows(df) -> list[Row]:
    """Fig 18b: Jx against Ts at T_N = 1.5 s."""
    ok = df[_ok(df)].sort_values("Ts")
    if len(ok) < 2:
        return []
    Ts, Jx = ok["Ts"].to_numpy(float), ok["Jx"].to_numpy(float)
    rho = _spearman(Ts, Jx)
    falls = int((np.diff(Jx) < 0).sum())
    rises = bool(Jx[-1] > Jx[0] and rho >= RHO_RISING["fig18b_ts"])
    n_fail = int(_failed(df).sum())
    return [Row(
        "4.6 (Fig 18b)",
        f"Jx(8 s) vs Ts at T_N = 1.5 s (overall rises: Jx(largest Ts) > Jx(smallest) and Spearman "
        f"ρ ≥ {RHO_RISING['fig18b_ts']}; not monotonically: some step between neighbouring Ts falls)",
        "overall rises with Ts, not monotonically",
        f"{fmt(Jx[0])} ({_ms(Ts[0])}) → {fmt(Jx[-1])} ({_ms(Ts[-1])}); ρ = {fmt(rho, 2)}; "
        f"{falls}/{len(Jx) - 1} steps fall; unsettled {n_fail}/{len(df)}",
        grade(int(rises) + int(falls > 0), 2))]


def _horizon_rows(df) -> list[Row]:
    """Fig 19a: Jx against T_horizon."""
    d = df.sort_values("T_horizon")
    h = d["T_horizon"].to_numpy(float)
    fail = _failed(d)
    ok = _ok(d)
    picks = sorted({float(h[np.argmin(np.abs(h - v))]) for v in (0.2, 0.5, 1.0, 3.0)})
    jx = {v: d["Jx"].to_numpy(float)[np.argmin(np.abs(h - v))] for v in picks}
    at = " / ".join(fmt(v) for v in picks) + " s: " + " / ".join(fmt(jx[v]) for v in picks)
    if not fail.any():
        t_star, clean, holds, txt = math.nan, False, "no", "none unsettled"
    else:
        t_star = float(h[~fail & (h > h[fail].max())].min()) if (~fail & (h > h[fail].max())).any() else math.inf
        clean = bool(fail[h < t_star].all())
        holds = "yes" if clean and abs(t_star - 0.5) <= HORIZON_TOL else "partly"
        below = h < 0.5 - 1e-9
        txt = (f"unsettled at T_h ≤ {fmt(h[fail].max())} s ({int((fail & below).sum())}/{int(below.sum())} points "
               f"below 0.5 s, {int((fail & ~below).sum())}/{int((~below).sum())} from 0.5 s)"
               + ("" if clean else "; not a clean threshold"))
    rows = [Row(
        "4.6 (Fig 19a)",
        "Jx(8 s) vs T_horizon (the paper's \"fails\", read as unsettled: status not ok, or ran but not "
        f"converged; yes if exactly the points below some T* are unsettled, |T* − 0.5 s| ≤ {HORIZON_TOL} s)",
        "fails below 0.5 s", f"{txt}; Jx at T_h = {at}", holds)]
    flat = ok & (h >= 1.0 - 1e-9)
    if flat.sum() >= 2:
        j = d["Jx"].to_numpy(float)[flat]
        rel = (j.max() - j.min()) / j.min()
        rows.append(Row(
            "4.6 (Fig 19a)",
            f"Jx(8 s) over T_horizon ≥ 1 s (flat: (max − min)/min < {fmt(100 * FLAT_REL)} %)",
            "flat above 1 s",
            f"{fmt(j.min())}…{fmt(j.max())} over {fmt(h[flat].min())}–{fmt(h[flat].max())} s: "
            f"{fmt(100 * rel, 2)} %; unsettled {int((fail & (h >= 1.0 - 1e-9)).sum())}/{int(flat.sum())}",
            yes(rel < FLAT_REL)))
    return rows


def _ar_rows(df) -> list[Row]:
    """Fig 19b: relative RMS error of the AR(n) forecasts, per window."""
    if "rel_rms" not in df or not (df["status"] == "ok").all():
        return [Row("4.6 (Fig 19b)", "AR(n) forecasts of the 4.1 friction signal", "n = 3 best",
                    f"the run failed: {', '.join(sorted(set(df['status'])))}", "")]
    wins = list(df["window"].drop_duplicates())
    rel = {w: df[df["window"] == w].set_index("n")["rel_rms"].astype(float) for w in wins}
    theta1 = {w: float(str(df[(df["window"] == w) & (df["n"] == 1)]["theta"].iloc[0]).split()[0])
              for w in wins if 1 in rel[w].index}
    names = " / ".join(wins)
    rows = []

    def per(values) -> str:
        return " / ".join(fmt(v, 3) for v in values)

    if theta1:
        k = sum(theta1[w] >= 0 and rel[w][1] >= AR_NO_BETTER for w in theta1)
        rows.append(Row(
            "4.6 (Fig 19b)",
            f"AR(1) forecast f̂ = θ₁ʲ f_i, windows {names} (yes: θ₁ ≥ 0, a monotone forecast, and "
            f"relative RMS error RMS(f̂ − f)/RMS(f) ≥ {AR_NO_BETTER} on every window)",
            "n = 1 cannot oscillate",
            f"θ₁ = {per(theta1[w] for w in theta1)}; rel. RMS {per(rel[w][1] for w in theta1)}",
            grade(k, len(theta1))))
    has = [w for w in wins if 2 in rel[w].index]
    if has:
        rows.append(Row(
            "4.6 (Fig 19b)",
            f"AR(2) (close: relative RMS error ≤ {AR_CLOSE} on every window; partly: on some)",
            "n = 2 close",
            f"rel. RMS {per(rel[w][2] for w in has)} ({' / '.join(has)})",
            grade(sum(rel[w][2] <= AR_CLOSE for w in has), len(has))))
    has = [w for w in wins if 3 in rel[w].index]
    if has:
        best = {w: int(rel[w].idxmin()) for w in has}
        best13 = {w: int(rel[w][rel[w].index <= 3].idxmin()) for w in has}
        k_all, k_13 = sum(best[w] == 3 for w in has), sum(best13[w] == 3 for w in has)
        orders = sorted(rel[has[0]].index)
        rows.append(Row(
            "4.6 (Fig 19b)",
            "AR(3) (yes: lowest relative RMS error of all orders on every window; partly: lowest of "
            "n = 1–3, the paper's orders, or of all, on some window)",
            "n = 3 best",
            f"rel. RMS n = {orders[0]}…{orders[-1]}: "
            + "; ".join(f"{w} {per(rel[w][n] for n in orders)}" for w in has)
            + f"; best n: {' / '.join(str(best[w]) for w in has)}, of n ≤ 3: {' / '.join(str(best13[w]) for w in has)}",
            "yes" if k_all == len(has) else "partly" if k_all or k_13 else "no"))
        hi = [w for w in has if (rel[w].index > 3).any()]
        if hi:
            gain = {w: float(rel[w][rel[w].index > 3].min()) for w in hi}
            k = sum(gain[w] < AR_GAIN * rel[w][3] for w in hi)
            rows.append(Row(
                "4.6 (Fig 19b)",
                f"orders above 3 (gain: some n > 3 has a relative RMS error < {AR_GAIN} × AR(3)'s; "
                "yes if on no window, partly if on some)",
                "n > 3 no gain",
                "best n > 3 vs AR(3): " + "; ".join(f"{w} {fmt(gain[w], 3)} vs {fmt(rel[w][3], 3)}" for w in hi),
                "yes" if k == 0 else "no" if k == len(hi) else "partly"))
    return rows


_SWEEP_ROWS = {"fig06_noise": _noise_rows, "fig16_17_spectrum": spectrum_rows, "fig18a_window": _window_rows,
               "fig18b_ts": _ts_rows, "fig19a_horizon": _horizon_rows, "fig19b_ar_order": _ar_rows,
               "fig21_elements": elements_rows}


def sweep_rows(sweeps_dir: Path) -> list[Row]:
    """The claims of Sections 4.2 and 4.6 (docs/studies.md) with the measured evidence, one row per
    claim, from ``<sweeps_dir>/<name>/summary.csv`` of each of :data:`SWEEPS` (a sweep without
    results gives no rows). Every row states the criterion that decides "claim holds"."""
    tables = load_sweeps(sweeps_dir)
    return [row for name in SWEEPS if name in tables for row in _SWEEP_ROWS[name](tables[name])]


def missing_sweeps(sweeps_dir: Path) -> list[str]:
    """The sweeps of :data:`SWEEPS` with no summary.csv under ``sweeps_dir``."""
    return [n for n in SWEEPS if not (Path(sweeps_dir) / n / "summary.csv").is_file()]
