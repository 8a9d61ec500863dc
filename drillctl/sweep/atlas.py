"""The atlas of a sampled sweep (``sample:``; issue #26): where a controller wins, where runs
fail or stick, what matters, and a headline, from the sweep's summary.

For the focus controller a (``sample.focus``, default the first) and each rival b, a sample
counts when both runs ended ok with a finite Jx; a wins there when Jx_a < Jx_b (a tie is no
win). Written into the sweep's folder:

- ``wins.csv``: per rival, the cases, a's win rate with its Wilson interval, and the median and
  quartiles of the relative difference (Jx_a − Jx_b)/Jx_b;
- ``binned.csv``: the same win rate per bin of each parameter (quantile bins, or each value of
  a choice), tested against the rest of the parameter's samples (Holm-adjusted);
- ``outcomes.csv``: per controller, the share of samples whose run failed (diverged, raised,
  non-finite) and whose bit is still in stick-slip at the end (SSI ≥ :data:`STICK_SSI`), each
  with its Wilson interval, and a rival's stick-slip share against the focus's (paired test);
- ``sensitivity.csv``: per rival and parameter, the first-order index of a's win (0/1) and of
  the relative difference, with bootstrap intervals (:func:`drillctl.analysis.stats.first_order_index`),
  its test of no dependence and the multiplicity correction over rivals x parameters;
- ``headline.md``: the paragraph the README prints: it names what the win depends on only from
  :data:`MIN_SAMPLES` samples on and only for indices that pass the correction;
- ``atlas_<rival>.png``: a's win rate over each pair of parameters, as heat maps.
"""
from __future__ import annotations

import math
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

from ..analysis.stats import (
    LEVEL,
    bin_codes,
    first_order_interval,
    first_order_p,
    holm,
    two_proportion_p,
    wilson_interval,
)
from ..errors import POINT_FAILED, SweepError

if TYPE_CHECKING:  # pragma: no cover
    import pandas as pd

    from .spec import SweepSpec

__all__ = ["STICK_SSI", "BINS", "MAP_BINS", "MIN_PER_BIN", "MIN_SAMPLES", "paired_outcomes", "win_table",
           "binned_wins", "outcome_table", "sensitivity_table", "headline", "write_atlas", "vouched_headline",
           "ATLAS_BEGIN", "ATLAS_END"]

#: the README's block that holds the shipped atlas's headline (``drillctl report --readme``)
ATLAS_BEGIN, ATLAS_END = "<!-- atlas:begin -->", "<!-- atlas:end -->"

#: a run whose bit speed swings by at least its mean over the last 2 s (SSI ≥ 0.5: the swing is
#: at least the mean speed, (max − min) ≥ ω̄), or whose bit has a mean speed ≤ 0 there (SSI NaN:
#: stuck), counts as still in stick-slip at the end
STICK_SSI = 0.5
#: bins of each parameter for binned.csv and the sensitivity indices
BINS = 10
#: bins of each parameter of a heat map
MAP_BINS = 5
#: the fewest samples a bin needs before its win rate is set against another's
MIN_PER_BIN = 20
#: the fewest paired samples from which the atlas names what the win depends on: MIN_PER_BIN in
#: each of the BINS bins (64 samples put 6 in a bin, and the bins' 95 % intervals span ±40 %)
MIN_SAMPLES = MIN_PER_BIN * BINS


def paired_outcomes(summary: "pd.DataFrame", params: list[str], focus: str, rival: str) -> "pd.DataFrame":
    """Per sample both runs of which ended ok with a finite Jx: the parameters, ``win`` (1 when
    Jx_focus < Jx_rival) and ``rel`` = (Jx_focus − Jx_rival)/Jx_rival."""
    ok = summary[(summary["status"] == "ok") & np.isfinite(summary["Jx"].astype(float))]
    a = ok[ok["controller"] == focus].set_index("point_id")
    b = ok[ok["controller"] == rival].set_index("point_id")["Jx"].rename("Jx_b")
    both = a[params + ["Jx"]].join(b, how="inner")
    both["win"] = (both["Jx"] < both["Jx_b"]).astype(float)
    both["rel"] = (both["Jx"] - both["Jx_b"]) / both["Jx_b"]
    return both


def win_table(summary: "pd.DataFrame", params: list[str], focus: str, rivals: list[str]) -> "pd.DataFrame":
    """Per rival: cases, wins, the win rate and its Wilson interval, the relative difference's quartiles."""
    import pandas as pd

    rows = []
    for b in rivals:
        d = paired_outcomes(summary, params, focus, b)
        rate, lo, hi = wilson_interval(int(d["win"].sum()), len(d))
        q = d["rel"].quantile([0.25, 0.5, 0.75]) if len(d) else pd.Series([math.nan] * 3, index=[0.25, 0.5, 0.75])
        rows.append({"focus": focus, "rival": b, "n": len(d), "wins": int(d["win"].sum()), "win_rate": rate,
                     "win_ci_low": lo, "win_ci_high": hi, "rel_diff_q25": q[0.25], "rel_diff_median": q[0.5],
                     "rel_diff_q75": q[0.75]})
    return pd.DataFrame(rows)


def _bins(x: "pd.Series", bins: int) -> tuple[np.ndarray, list[str]]:
    """Codes of ``x``'s bins and a label of each ("[lo, hi]", or the value of a choice)."""
    values = x.to_numpy()
    numeric = np.issubdtype(values.dtype, np.number)
    codes = bin_codes(values if numeric else values.astype(str), bins)
    labels = []
    for c in range(int(codes.max()) + 1 if codes.size else 0):
        v = values[codes == c]
        if not numeric:
            labels.append(str(v[0]))
        elif len(np.unique(v)) == 1:
            labels.append(f"{v[0]:.4g}")
        else:
            labels.append(f"[{v.min():.4g}, {v.max():.4g}]")
    return codes, labels


def binned_wins(summary: "pd.DataFrame", params: list[str], focus: str, rivals: list[str],
                bins: int = BINS) -> "pd.DataFrame":
    """Per rival, parameter and bin: cases, the win rate with its Wilson interval, and whether it
    differs from the rate of the parameter's other bins: ``p_vs_rest`` (two-proportion z test;
    NaN for a bin, or a rest, of fewer than :data:`MIN_PER_BIN` samples), ``p_holm`` (Holm across
    the rival's bins of every parameter) and ``differs`` (p_holm < 5 %)."""
    import pandas as pd

    rows = []
    for b in rivals:
        d = paired_outcomes(summary, params, focus, b)
        first = len(rows)
        for p in params:
            if d.empty:
                continue
            codes, labels = _bins(d[p], bins)
            win = d["win"].to_numpy()
            for c, label in enumerate(labels):
                sel, rest = win[codes == c], win[codes != c]
                rate, lo, hi = wilson_interval(int(sel.sum()), sel.size)
                p_rest = two_proportion_p(int(sel.sum()), sel.size, int(rest.sum()), rest.size) \
                    if min(sel.size, rest.size) >= MIN_PER_BIN else math.nan
                rows.append({"focus": focus, "rival": b, "parameter": p, "bin": c, "range": label, "n": sel.size,
                             "wins": int(sel.sum()), "win_rate": rate, "win_ci_low": lo, "win_ci_high": hi,
                             "p_vs_rest": p_rest})
        adjusted = holm(np.array([r["p_vs_rest"] for r in rows[first:]]))
        for r, q in zip(rows[first:], adjusted):    # Holm across this rival's bins of every parameter
            r["p_holm"], r["differs"] = q, bool(q < 1 - LEVEL)
    return pd.DataFrame(rows)


def outcome_table(summary: "pd.DataFrame", controllers: list[str], focus: str | None = None) -> "pd.DataFrame":
    """Per controller: runs, the share failed and the share still in stick-slip at the end (of
    the runs that ended ok), each with its Wilson interval; and for a rival of ``focus``, whether
    its stick-slip share differs from the focus's on the same samples: ``stick_slip_p`` (exact
    McNemar test: of the samples where one of the two ends in stick-slip, how many are the
    focus's), Holm across the rivals (``stick_slip_p_holm``), and ``stick_slip_differs``
    (p_holm < 5 % on at least :data:`MIN_SAMPLES` paired samples, the headline's rule)."""
    import pandas as pd

    rows, stuck_of = [], {}
    ran = summary[summary["status"] != "invalid"]
    for c in controllers:
        g = ran[ran["controller"] == c]
        failed = int(g["status"].isin(POINT_FAILED).sum())
        ok = g[g["status"] == "ok"]
        # SSI is NaN when the bit's mean speed over the window is <= 0: stuck, the worst case
        is_stuck = ~(ok["ssi"].astype(float) < STICK_SSI) if "ssi" in ok else pd.Series(False, index=ok.index)
        stuck_of[c] = pd.Series(is_stuck.to_numpy(), index=ok["point_id"].to_numpy())
        stuck = int(is_stuck.sum())
        f, flo, fhi = wilson_interval(failed, len(g))
        s, slo, shi = wilson_interval(stuck, len(ok))
        rows.append({"controller": c, "runs": len(g), "failed": failed, "failed_rate": f, "failed_ci_low": flo,
                     "failed_ci_high": fhi, "stick_slip": stuck, "stick_slip_rate": s, "stick_slip_ci_low": slo,
                     "stick_slip_ci_high": shi})
    if focus in stuck_of:
        from scipy.stats import binomtest

        for r in rows:
            a, b = stuck_of[focus].align(stuck_of[r["controller"]], join="inner")
            only_a, only_b = int((a & ~b).sum()), int((b & ~a).sum())
            r["paired"] = len(a)
            r["stick_slip_p"] = (math.nan if r["controller"] == focus else 1.0 if only_a + only_b == 0
                                 else float(binomtest(only_a, only_a + only_b, 0.5).pvalue))
        adjusted = holm(np.array([r["stick_slip_p"] for r in rows]))
        for r, q in zip(rows, adjusted):
            r["stick_slip_p_holm"] = q
            r["stick_slip_differs"] = bool(q < 1 - LEVEL and r["paired"] >= MIN_SAMPLES)
    return pd.DataFrame(rows)


def sensitivity_table(summary: "pd.DataFrame", params: list[str], focus: str, rivals: list[str],
                      seed: int, bins: int = BINS) -> "pd.DataFrame":
    """Per rival, outcome (win, rel) and parameter: n, the first-order index S1 with its bootstrap
    standard error and 95 % normal interval (resamples from a Generator seeded by the sweep's
    seed; the interval holds S1), the p-value of no dependence (:func:`first_order_p`), and,
    over the family of one outcome's rivals x parameters (m indices), Bonferroni-simultaneous
    intervals S1 ± z_{1−0.05/(2m)} se (``S1_sim_*``) and Holm-adjusted p-values. ``matters``:
    n ≥ :data:`MIN_SAMPLES` and p_holm < 5 %."""
    import pandas as pd
    from scipy.stats import norm

    rows = []
    rng = np.random.default_rng(seed)
    for b in rivals:
        d = paired_outcomes(summary, params, focus, b)
        for p in params:
            if len(d) < 3:
                continue
            codes, _ = _bins(d[p], bins)
            for outcome in ("win", "rel"):
                y = d[outcome].to_numpy()
                s, lo, hi, se = first_order_interval(codes, y, rng)
                rows.append({"focus": focus, "rival": b, "outcome": outcome, "parameter": p, "n": len(d), "S1": s,
                             "S1_ci_low": lo, "S1_ci_high": hi, "S1_se": se, "p_value": first_order_p(codes, y)})
    table = pd.DataFrame(rows)
    if table.empty:
        return table
    for _, g in table.groupby("outcome"):     # the family: every rival x parameter of one outcome
        z = float(norm.ppf(1 - (1 - LEVEL) / (2 * len(g))))
        table.loc[g.index, "S1_sim_low"] = g["S1"] - z * g["S1_se"]
        table.loc[g.index, "S1_sim_high"] = g["S1"] + z * g["S1_se"]
        table.loc[g.index, "p_holm"] = holm(g["p_value"].to_numpy())
    # the test, not the Wald interval, decides: its interval by inversion excludes 0 exactly when
    # p < the level, where S1 ± z se, whose se shrinks near 0, missed a driver of p = 4e-9
    table["matters"] = (table["n"] >= MIN_SAMPLES) & (table["p_holm"] < 1 - LEVEL)
    return table


def _p(v: float) -> str:
    """A p-value as the headline gives it: "= 0.012", or "< 1e-6"."""
    return "< 1e-6" if v < 1e-6 else f"= {v:.2g}"


def _pct(v: float) -> str:
    """A share as a percentage: one decimal, two significant digits below 1 %."""
    if math.isnan(v):
        return "n/a"
    return f"{100 * v:.1f} %" if abs(v) >= 0.01 or v == 0 else f"{100 * v:.2g} %"


def headline(spec: "SweepSpec", wins: "pd.DataFrame", binned: "pd.DataFrame", sens: "pd.DataFrame",
             outcomes: "pd.DataFrame", focus: str, n_points: int) -> str:
    """The paragraph the README prints, every number from the tables. Under MIN_SAMPLES paired
    samples it names no parameter (and gives each run outcome's interval); from there on a
    parameter is said to matter only when its index ``matters`` (sensitivity_table), and two
    of its bins are set against each other only when both hold MIN_PER_BIN samples and differ."""
    sample = spec.sample
    names = ", ".join(p.name for p in sample.parameters)
    method = "Sobol'" if sample.method == "sobol" else "Latin hypercube"
    extra = f", {n_points} points in all" if n_points != sample.n else ""
    parts = [f"Over this space ({sample.n} {method} samples of {names}{extra}), {focus} beats"]
    parts.append(" and".join(f" {r.rival} in {_pct(r.win_rate)} of {r.n} cases (95 % CI {_pct(r.win_ci_low)}"
                             f"–{_pct(r.win_ci_high)}; (Jx_a − Jx_b)/Jx_b: median {_pct(r.rel_diff_median)}, "
                             f"quartiles {_pct(r.rel_diff_q25)} and {_pct(r.rel_diff_q75)})"
                             for r in wins.itertuples()) + ".")
    if not wins.empty and int(wins["n"].min()) < MIN_SAMPLES:
        parts.append(f" {int(wins['n'].min())} paired samples are too few to say what the win depends on (the atlas "
                     f"names a parameter from {MIN_SAMPLES} on: {MIN_PER_BIN} in each of its {BINS} bins).")
    else:
        parts += [_drivers(r.rival, sens, binned, 2 if len(wins) <= 2 else 1)      # a long list of rivals: one each
                  for r in wins.itertuples() if not math.isnan(r.win_rate)]
    small = not outcomes.empty and int(outcomes["runs"].min()) < MIN_SAMPLES     # then each share with its interval
    ci = (lambda o, k: f" (95 % CI {_pct(getattr(o, k + '_ci_low'))}–{_pct(getattr(o, k + '_ci_high'))})"
          if small else "")
    fails = "; ".join(f"{o.controller} {_pct(o.failed_rate)}{ci(o, 'failed')} failed, {_pct(o.stick_slip_rate)}"
                      f"{ci(o, 'stick_slip')} in stick-slip at the end" for o in outcomes.itertuples())
    parts.append(f" Runs: {fails}.")
    return "".join(parts)


def _drivers(rival: str, sens: "pd.DataFrame", binned: "pd.DataFrame", top: int) -> str:
    """The headline's sentence on what the win against ``rival`` depends on: the ``top``
    parameters whose index ``matters`` (sensitivity_table), each with its Holm-adjusted p-value
    (not the interval S1 ± 1.96 se, which may span 0 where the test is sure), its two most different
    bins of at least MIN_PER_BIN samples when their win rates differ (two-proportion test,
    Bonferroni over the pairs of such bins)."""
    s = sens[(sens["rival"] == rival) & (sens["outcome"] == "win") & sens["matters"].astype(bool)] \
        if not sens.empty else sens
    if s.empty:
        m = int((sens["outcome"] == "win").sum()) if not sens.empty else 0
        return (f" Against {rival}, no single parameter explains who wins (no first-order index is above 0 "
                f"after a Holm correction over the {m} indices).")
    said = []
    for t in s.sort_values("S1", ascending=False).head(top).itertuples():
        m = int((sens["outcome"] == "win").sum())
        text = f"{t.parameter} (first-order index {t.S1:.2f}, p {_p(t.p_holm)} after a Holm correction over {m})"
        bins = binned[(binned["rival"] == rival) & (binned["parameter"] == t.parameter)
                      & (binned["n"] >= MIN_PER_BIN)]
        if len(bins) >= 2:
            worst, best = bins.loc[bins["win_rate"].idxmin()], bins.loc[bins["win_rate"].idxmax()]
            p = two_proportion_p(int(best["wins"]), int(best["n"]), int(worst["wins"]), int(worst["n"]))
            if p * len(bins) * (len(bins) - 1) / 2 < 1 - LEVEL:
                text += (f": it wins {_pct(best['win_rate'])} where {t.parameter} is {best['range']} and "
                         f"{_pct(worst['win_rate'])} where it is {worst['range']}")
        said.append(text)
    return f" Against {rival}, who wins depends most on " + "; then on ".join(said) + "."


def write_atlas(summary: "pd.DataFrame", spec: "SweepSpec", controllers: list[str], out_dir: Path,
                plots: bool = True) -> list[Path]:
    """The atlas's tables, headline and figures (see the module's docstring)."""
    from ..io.atomic import write_json_atomic, write_text_atomic
    from ..io.summary import write_summary

    out_dir = Path(out_dir)
    params = [p.name for p in spec.sample.parameters]
    focus = spec.sample.focus or controllers[0]
    rivals = [c for c in controllers if c != focus]
    if not rivals or "Jx" not in summary or not (summary["status"] == "ok").any():
        return []                               # nothing to compare: one controller, or no run ended ok
    wins = win_table(summary, params, focus, rivals)
    binned = binned_wins(summary, params, focus, rivals)
    outcomes = outcome_table(summary, controllers, focus)
    sens = sensitivity_table(summary, params, focus, rivals, spec.seed)
    files = [write_summary(out_dir / "wins.csv", wins), write_summary(out_dir / "binned.csv", binned),
             write_summary(out_dir / "outcomes.csv", outcomes), write_summary(out_dir / "sensitivity.csv", sens)]
    text = headline(spec, wins, binned, sens, outcomes, focus, summary["point_id"].nunique())
    files.append(write_text_atomic(out_dir / "headline.md", text + "\n"))
    summary_sha = _sha256(out_dir / "summary.parquet")
    maps: dict[str, str] = {}                   # file name -> sha256, of the maps in the folder
    if plots and len(params) > 1:               # a map needs a pair of parameters
        from ..figures.atlas import plot_win_map

        drawn = _drawn_maps(out_dir, summary_sha, spec)
        for b in rivals:
            name = f"atlas_{b}.png"
            if name not in drawn:               # else: the same summary, file and code, the same map
                d = paired_outcomes(summary, params, focus, b)
                if not len(d):
                    continue
                plot_win_map(d, params, focus, b, out_dir / name, MAP_BINS,
                             units={p.name: p.unit for p in spec.sample.parameters})
            maps[name] = drawn.get(name) or _sha256(out_dir / name)
    files.append(write_json_atomic(out_dir / "atlas.json", {"summary_sha256": summary_sha, "headline": text,
                                                            "maps": maps, "maps_of": _maps_of(spec)}))
    return files + [out_dir / name for name in maps]


def _maps_of(spec: "SweepSpec") -> str:
    """What the maps are drawn from besides the summary: the sweep file and the code."""
    import hashlib
    import json

    from ..io.provenance import code_fingerprint

    return hashlib.sha256(json.dumps([spec.model_dump(mode="json"), code_fingerprint(), MAP_BINS],
                                     sort_keys=True).encode()).hexdigest()


def _drawn_maps(out_dir: Path, summary_sha: str, spec: "SweepSpec") -> dict[str, str]:
    """The maps already in ``out_dir`` that an earlier call drew from this summary.parquet
    (``summary_sha``), sweep file and code, and that are still the files it wrote (name ->
    sha256): a rerun that computed nothing does not draw them again (~2.5 s each)."""
    import json

    try:
        atlas = json.loads((out_dir / "atlas.json").read_text())
    except (OSError, ValueError):
        return {}
    maps = atlas.get("maps") if isinstance(atlas, dict) else None
    if (not isinstance(maps, dict) or not summary_sha or atlas.get("summary_sha256") != summary_sha
            or atlas.get("maps_of") != _maps_of(spec)):
        return {}
    return {n: sha for n, sha in maps.items() if isinstance(n, str) and isinstance(sha, str) and sha
            and "/" not in n and _sha256(out_dir / n) == sha}


def vouched_headline(out_dir: Path, shipped: Path) -> tuple[str | None, str]:
    """(the headline of the atlas in ``out_dir``, "") when it is the shipped file's (``shipped``,
    no --set or --sweep-set), every point is in its summary.parquet, every row matches its sha256
    and the current code computed it; else (None, why not)."""
    import json

    from ..io.atomic import read_json_object
    from ..io.provenance import code_fingerprint
    from . import store
    from .stream import plan_stream
    from .study import load_study

    out_dir = Path(out_dir)
    meta, atlas = read_json_object(out_dir / "sweep.json"), read_json_object(out_dir / "atlas.json")
    if meta is None or atlas is None:
        name = "sweep.json" if meta is None else "atlas.json"
        return None, f"no finished atlas there (no {out_dir / name} that can be read as a JSON object)"
    try:
        study = load_study(shipped)
    except SweepError as err:                   # the shipped file itself cannot be read
        return None, str(err)
    if meta.get("spec") != study.spec.model_dump(mode="json") or meta.get("fixed") != json.loads(
            json.dumps(study.fixed)) or meta.get("sweep_set"):
        return None, f"not the shipped {shipped} (its file differs, or it ran with --set or --sweep-set)"
    if meta.get("code") != code_fingerprint():
        return None, "computed by other code (rerun it: make atlas)"
    plan = plan_stream(study, out_dir)
    if plan.damaged:                            # rows that do not match their sha256
        return None, f"{next(iter(plan.damaged.values()))} (rerun it to compute them again)"
    journal = out_dir / store.JOURNAL
    if (journal.exists() and journal.stat().st_size) or atlas.get("summary_sha256") != _sha256(
            out_dir / "summary.parquet"):
        return None, "its summary.parquet is not the one its atlas was written from (rerun it to finish)"
    stale = sum(1 for p in plan.points() if plan.recorded.get(p.point_id, ("",))[0] != p.scenario_sha)
    if stale:
        return None, f"{stale} of {plan.n_points} points not computed by this code for this file (rerun it)"
    text = atlas.get("headline")
    if not isinstance(text, str) or not text.strip():
        return None, f"{out_dir / 'atlas.json'} holds no headline text (rerun it)"
    return text.strip(), ""


def _sha256(path: Path) -> str:
    import hashlib

    try:
        return hashlib.sha256(Path(path).read_bytes()).hexdigest()
    except OSError:
        return ""
