"""The paper-versus-measured tables: Sections 4.1-4.4 from the traces of a run, and the claims
of Sections 4.2 and 4.6 from the parameter sweeps.

``drillctl report`` reads ``results/<scenario>/traces.h5`` of the five shipped scenarios
(written by ``drillctl run``) and renders every number of SPEC §7 for 4.1-4.4 beside the
paper's value (:func:`paper_rows`). It also reads ``results/sweeps/<name>/summary.csv`` of the
five studies of :data:`SWEEPS` (written by ``drillctl sweep``) and states each claim of SPEC §7
for Figs 6, 18a, 18b, 19a and 19b beside the measured evidence, with the criterion that
decides whether it holds (:func:`sweep_rows`). ``--readme`` rewrites the blocks between the
markers in README.md, so the README's tables are always regenerated from the code, never
typed in.
"""
from __future__ import annotations

import math
import re
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from .core.simulate import Trace
from .io._atomic import write_text_atomic

__all__ = ["SCENARIOS", "SWEEPS", "Row", "paper_rows", "sweep_rows", "missing_sweeps", "render_markdown",
           "update_readme", "update_block", "settling_time"]

SCENARIOS = ("single_friction", "friction_noise_g1", "friction_noise_g200", "step_friction", "two_frictions")
BEGIN, END = "<!-- paper-table:begin -->", "<!-- paper-table:end -->"

#: angle errors below this count as "on the reference" for the settling times [rad]
SETTLE_TOL = 0.01


@dataclass(frozen=True)
class Row:
    study: str
    quantity: str
    paper: str
    measured: str
    holds: str   # "yes", "no" or "" when the paper gives a number, not a claim


def settling_time(tr: Trace, n_bodies: int, tol: float = SETTLE_TOL, after: float = 0.0) -> float:
    """First time t ≥ ``after`` from which every angle error stays below ``tol`` [rad]
    until the end of the run [s]; NaN if it never settles."""
    err = np.max(np.abs(tr.eps[:, :n_bodies]), axis=1)
    bad = np.nonzero((err >= tol) & (tr.t >= after - 1e-12))[0]
    if bad.size == 0:
        return after
    k = bad[-1] + 1
    return float(tr.t[k]) if k < tr.t.size else float("nan")


def _at(tr: Trace, t: float, arr: np.ndarray) -> float:
    return float(arr[int(np.argmin(np.abs(tr.t - t)))])


def _p2p(tr: Trace, body: int, window: float = 2.0) -> float:
    sel = tr.t >= tr.t[-1] - window - 1e-12
    return float(np.ptp(tr.eps[sel, body]))


def _f(v: float, digits: int = 4) -> str:
    if not np.isfinite(v):
        return "n/a"
    return f"{v:.{digits}g}" if abs(v) < 1e4 else f"{v:,.0f}".replace(",", " ")


def _yes(ok: bool) -> str:
    return "yes" if ok else "no"


def paper_rows(runs: dict[str, dict[str, Trace]], n_bodies: int = 4, u_max: float = 200.0) -> list[Row]:
    """Rows of the table; ``runs[scenario][controller]`` are the traces of each scenario."""
    rows: list[Row] = []
    sf = runs.get("single_friction")
    if sf:
        a, q = sf["adaptive"], sf["lqg"]
        rows += [
            Row("4.1", "Jx(8 s) adaptive / LQG", "91.73 / 105.5",
                f"{_f(a.Jx[-1])} / {_f(q.Jx[-1])}", ""),
            Row("4.1", "adaptive better than LQG by", "13 %",
                f"{_f(100 * (1 - a.Jx[-1] / q.Jx[-1]), 2)} %", _yes(a.Jx[-1] < q.Jx[-1])),
            Row("4.1", "Eu adaptive / LQG [J]", "≈ 88 000 / ≈ 83 000",
                f"{_f(a.Eu[-1])} / {_f(q.Eu[-1])}", ""),
            Row("4.1", f"adaptive on the reference (every \\|ε_φ\\| < {SETTLE_TOL} rad) from", "about 2 s",
                f"{_f(settling_time(a, n_bodies), 3)} s", ""),
        ]
    g1, g200 = runs.get("friction_noise_g1"), runs.get("friction_noise_g200")
    if g1 and g200:
        a1, a200 = g1["adaptive"], g200["adaptive"]
        bounded = max(np.max(np.abs(tr.eps[tr.t >= 3.0, :n_bodies])) for tr in (a1, a200))
        rows += [
            Row("4.2", "Jx(8 s) adaptive, g = 1 / g = 200 N²m²", "91.3 / 101.3",
                f"{_f(a1.Jx[-1])} / {_f(a200.Jx[-1])}", _yes(a1.Jx[-1] < a200.Jx[-1])),
            Row("4.2", "errors stay bounded (max \\|ε_φ\\| after 3 s, g = 200)", "bounded",
                f"{_f(bounded, 3)} rad", _yes(bool(np.isfinite(bounded) and bounded < 1.0))),
        ]
    st = runs.get("step_friction")
    if st:
        a, q = st["adaptive"], st["lqg"]
        ud = a.u[-1]          # the adaptive run has settled: u(T) = u_d
        late = (a.t >= 1.0) & (a.t < 1.5)
        later = (a.t >= 1.5) & (a.t < 3.0)
        du = np.abs(a.u - ud)
        t1 = float(a.t[late][np.argmax(du[late])])
        t2 = float(a.t[later][np.argmax(du[later])])
        settle = settling_time(a, n_bodies, after=1.0)
        osc0, osc3 = _p2p(q, 0), _p2p(q, n_bodies - 1)
        rows += [
            Row("4.3", "Jx(9 s) adaptive / LQG", "82.25 / 90.28",
                f"{_f(a.Jx[-1])} / {_f(q.Jx[-1])}", _yes(a.Jx[-1] < q.Jx[-1])),
            Row("4.3", "LQG after the switch: peak-to-peak error body 0 / body 3, last 2 s",
                "≈ 0.4 / 0.7 rad (undamped)", f"{_f(osc0, 3)} / {_f(osc3, 3)} rad", _yes(osc0 > 0.1)),
            Row("4.3", f"adaptive errors → 0 after the switch (\\|ε_φ\\| < {SETTLE_TOL} rad)",
                "≈ 3 s after", f"{_f(settle - 1.0, 3)} s after", _yes(np.isfinite(settle))),
            Row("4.3", "Eu adaptive / LQG [J]", "≈ 95 300 / ≈ 93 400",
                f"{_f(a.Eu[-1])} / {_f(q.Eu[-1])}", ""),
            Row("4.3", "adaptive control peaks (max \\|u − u(T)\\| in [1, 1.5) s and [1.5, 3) s)",
                "≈ 1.05 s and ≈ 2.1 s", f"{_f(t1, 3)} s and {_f(t2, 3)} s", ""),
        ]
    tf = runs.get("two_frictions")
    if tf:
        a = tf["adaptive"]
        flat = a.Jx[-1] - _at(a, 2.0, a.Jx)
        late = a.t >= 2.5
        du = float(np.max(np.abs(a.u[late] - a.u[-1])))
        k = int(np.argmax(np.abs(a.eps[:, 0])))
        rows += [
            Row("4.4", "Jx(15 s) adaptive", "96.04", _f(a.Jx[-1]), ""),
            Row("4.4", "Jx constant after the transient: Jx(15 s) − Jx(2 s)", "≈ 0",
                _f(flat, 3), _yes(flat < 1e-2 * a.Jx[-1])),
            Row("4.4", "control constant from 2.5 s: max \\|u(t) − u(15 s)\\|, t ≥ 2.5 s "
                "(constant on the figure's scale: < 1 % of u_max)", "constant",
                f"{_f(du, 3)} V", _yes(du < 0.01 * u_max)),
            Row("4.4", "body-0 error peak", "≈ 2.4 rad near 0.8 s",
                f"{_f(abs(a.eps[k, 0]), 3)} rad at {_f(a.t[k], 3)} s", ""),
        ]
    return rows


def _cell(text: str) -> str:
    """A markdown table cell: a ``|`` not already escaped becomes ``\\|``; no line breaks."""
    return re.sub(r"(?<!\\)\|", r"\\|", str(text)).replace("\n", " ")


def render_markdown(rows: list[Row]) -> str:
    out = ["| study | quantity | paper | measured | claim holds |", "|---|---|---|---|---|"]
    out += ["| " + " | ".join(_cell(c) for c in (r.study, r.quantity, r.paper, r.measured, r.holds)) + " |"
            for r in rows]
    return "\n".join(out) + "\n"


def load_runs(results: Path) -> dict[str, dict[str, Trace]]:
    from .io.traces import load_traces

    runs = {}
    for name in SCENARIOS:
        path = Path(results) / name / "traces.h5"
        if path.exists():
            runs[name] = load_traces(path)
    return runs


def update_readme(readme: Path, table: str) -> bool:
    """Replace the block between the paper-table markers; returns whether it changed."""
    return update_block(readme, table, BEGIN, END)


# ---- choices the paper leaves open -------------------------------------------------------
#: (label, scenario, overrides, what the paper says) — each is run beside the shipped default
CHOICES: tuple[tuple[str, str, tuple[str, ...], str], ...] = (
    ("shipped defaults", "single_friction", (), ""),
    ("before N_min: u = u_d (open loop)", "single_friction", ("controllers.adaptive.warmup=open_loop",),
     "Algorithm 2 applies nothing before N_min"),
    ("before N_min: forecast f as constant", "single_friction", ("controllers.adaptive.warmup=hold",), ""),
    ("no stability guard (rho_max = inf)", "single_friction", ("controllers.adaptive.rho_max=.inf",),
     "not in the paper"),
    ("no cond(H) guard (lambda = inf)", "single_friction", ("controllers.adaptive.cond_max=.inf",),
     "λ is the designer's choice"),
    ("LQG: (43) read as the text names the noises", "single_friction", ("controllers.lqg.reading=textbook",),
     "(43) as printed: W process, V measurement"),
    ("integrator: 4× finer sub-steps", "single_friction", ("integrator.substeps=20",), "integrator unstated"),
    ("shipped defaults", "step_friction", (), ""),
    ("before N_min: u = u_d (open loop)", "step_friction", ("controllers.adaptive.warmup=open_loop",), ""),
    ("no stability guard (rho_max = inf)", "step_friction", ("controllers.adaptive.rho_max=.inf",), ""),
    ("LQG: (43) read as the text names the noises", "step_friction", ("controllers.lqg.reading=textbook",), ""),
    ("shipped defaults", "two_frictions", (), ""),
    ("no stability guard (rho_max = inf)", "two_frictions", ("controllers.adaptive.rho_max=.inf",), ""),
    ("60 s, shipped defaults", "two_frictions", ("duration=60",), "run for 15 s"),
    ("60 s, no guard at all (rho_max = lambda = inf)", "two_frictions",
     ("duration=60", "controllers.adaptive.rho_max=.inf", "controllers.adaptive.cond_max=.inf"), ""),
    ("shipped defaults", "friction_noise_g200", (), ""),
    ("gaussian instead of uniform noise", "friction_noise_g200", ("noise.distribution=gaussian",),
     "uniform, variance g"),
    ("another noise seed", "friction_noise_g200", ("noise.seed=7",), "seed unstated"),
)


def choice_table(scenario_dir: Path, progress: bool = False) -> str:
    """Run every entry of CHOICES in-process and tabulate Jx of both controllers."""
    from .scenario import load_scenario
    from .core.simulate import simulate

    out = ["| scenario | variant | paper's text | adaptive Jx | LQG Jx |", "|---|---|---|---|---|"]
    for label, name, overrides, note in CHOICES:
        scn = load_scenario(Path(scenario_dir) / f"{name}.yaml", list(overrides))
        problem = scn.to_problem()
        cells = []
        for ctrl in scn.build_controllers():
            tr = simulate(problem, ctrl)
            cells.append(_f(tr.Jx[-1]) + ("" if tr.status == "ok" else f" ({tr.status})"))
        if progress:
            print(f"  {name}: {label}: {' / '.join(cells)}", flush=True)
        out.append(f"| {name} | {label} | {note} | " + " | ".join(cells) + " |")
    return "\n".join(out) + "\n"


CHOICES_BEGIN, CHOICES_END = "<!-- choices-table:begin -->", "<!-- choices-table:end -->"


def update_block(readme: Path, table: str, begin: str = BEGIN, end: str = END) -> bool:
    text = readme.read_text()
    if begin not in text or end not in text:
        raise ValueError(f"{readme} has no {begin} … {end} block")
    new = re.sub(re.escape(begin) + ".*?" + re.escape(end), lambda _: f"{begin}\n{table}{end}", text,
                 flags=re.S)
    if new != text:
        write_text_atomic(readme, new)
    return new != text


# ---- the parameter studies of Sections 4.2 and 4.6, from the sweeps' summary.csv ----------
#: the sweeps (``drillctl sweep scenarios/sweeps/<name>.yaml``) whose results the claims read
SWEEPS = ("fig06_noise", "fig18a_window", "fig18b_ts", "fig19a_horizon", "fig19b_ar_order")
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


def _grade(k: int, n: int) -> str:
    """"yes" when all n cases pass, "no" when none does, "partly" in between."""
    return "yes" if n and k == n else "no" if k == 0 else "partly"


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
    """Rows that "fail" in the sense of Section 4.6: status not ok, or not converged
    (an angle or velocity error still moves by ≥ 0.01 over the last 2 s)."""
    conv = df["converged"].astype(str).str.lower() == "true" if "converged" in df else False
    return ~(_ok(df) & np.asarray(conv))


def _ms(Ts: float) -> str:
    return f"{_f(1e3 * Ts, 3)} ms"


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
        cells = ", ".join(f"{_f(d.loc[v, 'mean'])} ± {_f(d.loc[v, 'std'] if d.loc[v, 'count'] > 1 else 0.0, 3)}"
                          f" (g = {_f(v)})" for v in picks)
        seeds = int(d["count"].max())
        rows.append(Row(
            "4.2 (Fig 6)",
            f"Jx(8 s) vs noise variance g [N²m²], {ctrl} (grows: mean at the largest g − mean at "
            f"g = {_f(g[0])} > 2 SE, and Spearman ρ(g, mean Jx) ≥ {RHO_RISING['fig06_noise']}; "
            "partly: one of the two)",
            "Jx grows with g",
            f"mean ± SD over {seeds} seeds: {cells}; gap {_f(gap, 3)} vs 2 SE = {_f(2 * se, 3)}; "
            f"ρ = {_f(rho, 2)}; runs not ok: {n_bad}/{len(df)}",
            _grade(int(gap > 2 * se) + int(rho >= RHO_RISING["fig06_noise"]), 2)))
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
            f"{_f(a)}→{_f(b)} s" for a, b in where[:3]) + (", …" if len(where) > 3 else "") + ")")
        holds = "no" if rises < len(ts) else ("yes" if not falls else "partly")
        rows.append(Row(
            "4.6 (Fig 18a)",
            "Jx(8 s) vs T_N = N·Ts, one curve per Ts (rises: Jx(longest T_N) > Jx(shortest) at every "
            "Ts; yes if no step between neighbouring T_N falls, partly if some do)",
            "rises with N for every Ts",
            f"at Ts = {_ms(ref)}: {_f(s.iloc[0])} ({_f(s.index[0])} s) → {_f(s.iloc[-1])} ({_f(s.index[-1])} s); "
            f"rises at {rises}/{len(ts)} Ts; falling steps: {fall_txt}; non-decreasing from "
            f"T_N = {_f(steady_from)} s at every Ts",
            holds))
    fail = _failed(df)
    short = (df["T_N"] < 1.0 - 1e-9).to_numpy()
    k_s, n_s = int((fail & short).sum()), int(short.sum())
    k_l, n_l = int((fail & ~short).sum()), int((~short).sum())
    j0 = ok[ok["T_N"] == ok["T_N"].min()]["Jx"] if len(ok) else ok["Jx"]
    rows.append(Row(
        "4.6 (Fig 18a)",
        "failures at T_N < 1 s (fails: status not ok or not converged; yes if every point with "
        "T_N < 1 s fails, partly if some)",
        "fails for T_N < 1 s",
        f"failed: {k_s}/{n_s} points with T_N < 1 s, {k_l}/{n_l} with T_N ≥ 1 s"
        + (f"; Jx at T_N = {_f(ok['T_N'].min())} s: {_f(j0.min())}…{_f(j0.max())} over Ts" if len(j0) else ""),
        _grade(k_s, n_s)))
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
            f"Jx({_ms(ts[-1])}) − Jx({_ms(ts[0])}) = {_f(diff.min(), 3)}…{_f(diff.max(), 3)}, > 0 at {k}/{n} T_N; "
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
        f"{_f(Jx[0])} ({_ms(Ts[0])}) → {_f(Jx[-1])} ({_ms(Ts[-1])}); ρ = {_f(rho, 2)}; "
        f"{falls}/{len(Jx) - 1} steps fall; failed {n_fail}/{len(df)}",
        _grade(int(rises) + int(falls > 0), 2))]


def _horizon_rows(df) -> list[Row]:
    """Fig 19a: Jx against T_horizon."""
    d = df.sort_values("T_horizon")
    h = d["T_horizon"].to_numpy(float)
    fail = _failed(d)
    ok = _ok(d)
    picks = sorted({float(h[np.argmin(np.abs(h - v))]) for v in (0.2, 0.5, 1.0, 3.0)})
    jx = {v: d["Jx"].to_numpy(float)[np.argmin(np.abs(h - v))] for v in picks}
    at = " / ".join(_f(v) for v in picks) + " s: " + " / ".join(_f(jx[v]) for v in picks)
    if not fail.any():
        t_star, clean, holds, txt = math.nan, False, "no", "none fail"
    else:
        t_star = float(h[~fail & (h > h[fail].max())].min()) if (~fail & (h > h[fail].max())).any() else math.inf
        clean = bool(fail[h < t_star].all())
        holds = "yes" if clean and abs(t_star - 0.5) <= HORIZON_TOL else "partly"
        below = h < 0.5 - 1e-9
        txt = (f"fail at T_h ≤ {_f(h[fail].max())} s ({int((fail & below).sum())}/{int(below.sum())} points "
               f"below 0.5 s, {int((fail & ~below).sum())}/{int((~below).sum())} from 0.5 s)"
               + ("" if clean else "; not a clean threshold"))
    rows = [Row(
        "4.6 (Fig 19a)",
        "Jx(8 s) vs T_horizon (fails: status not ok or not converged; yes if exactly the points "
        f"below some T* fail, |T* − 0.5 s| ≤ {HORIZON_TOL} s)",
        "fails below 0.5 s", f"{txt}; Jx at T_h = {at}", holds)]
    flat = ok & (h >= 1.0 - 1e-9)
    if flat.sum() >= 2:
        j = d["Jx"].to_numpy(float)[flat]
        rel = (j.max() - j.min()) / j.min()
        rows.append(Row(
            "4.6 (Fig 19a)",
            f"Jx(8 s) over T_horizon ≥ 1 s (flat: (max − min)/min < {_f(100 * FLAT_REL)} %)",
            "flat above 1 s",
            f"{_f(j.min())}…{_f(j.max())} over {_f(h[flat].min())}–{_f(h[flat].max())} s: "
            f"{_f(100 * rel, 2)} %; failed {int((fail & (h >= 1.0 - 1e-9)).sum())}/{int(flat.sum())}",
            _yes(rel < FLAT_REL)))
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
        return " / ".join(_f(v, 3) for v in values)

    if theta1:
        k = sum(theta1[w] >= 0 and rel[w][1] >= AR_NO_BETTER for w in theta1)
        rows.append(Row(
            "4.6 (Fig 19b)",
            f"AR(1) forecast f̂ = θ₁ʲ f_i, windows {names} (yes: θ₁ ≥ 0, a monotone forecast, and "
            f"relative RMS error RMS(f̂ − f)/RMS(f) ≥ {AR_NO_BETTER} on every window)",
            "n = 1 cannot oscillate",
            f"θ₁ = {per(theta1[w] for w in theta1)}; rel. RMS {per(rel[w][1] for w in theta1)}",
            _grade(k, len(theta1))))
    has = [w for w in wins if 2 in rel[w].index]
    if has:
        rows.append(Row(
            "4.6 (Fig 19b)",
            f"AR(2) (close: relative RMS error ≤ {AR_CLOSE} on every window; partly: on some)",
            "n = 2 close",
            f"rel. RMS {per(rel[w][2] for w in has)} ({' / '.join(has)})",
            _grade(sum(rel[w][2] <= AR_CLOSE for w in has), len(has))))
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
                "best n > 3 vs AR(3): " + "; ".join(f"{w} {_f(gain[w], 3)} vs {_f(rel[w][3], 3)}" for w in hi),
                "yes" if k == 0 else "no" if k == len(hi) else "partly"))
    return rows


_SWEEP_ROWS = {"fig06_noise": _noise_rows, "fig18a_window": _window_rows, "fig18b_ts": _ts_rows,
               "fig19a_horizon": _horizon_rows, "fig19b_ar_order": _ar_rows}


def sweep_rows(sweeps_dir: Path) -> list[Row]:
    """The claims of Sections 4.2 and 4.6 (SPEC §7) with the measured evidence, one row per
    claim, from ``<sweeps_dir>/<name>/summary.csv`` of each of :data:`SWEEPS` (a sweep without
    results gives no rows). Every row states the criterion that decides "claim holds"."""
    tables = load_sweeps(sweeps_dir)
    return [row for name in SWEEPS if name in tables for row in _SWEEP_ROWS[name](tables[name])]


def missing_sweeps(sweeps_dir: Path) -> list[str]:
    """The sweeps of :data:`SWEEPS` with no summary.csv under ``sweeps_dir``."""
    return [n for n in SWEEPS if not (Path(sweeps_dir) / n / "summary.csv").is_file()]
