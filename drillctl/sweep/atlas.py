"""The atlas of a sampled sweep (``sample:``; issue #26): where a controller wins, where runs
fail or stick, what matters, and a headline, from the sweep's summary.

For the focus controller a (``sample.focus``, default the first) and each rival b, a sample
counts when both runs ended ok with a finite Jx; a wins there when Jx_a < Jx_b (a tie is no
win). Written into the sweep's folder:

- ``wins.csv``: per rival, the cases, a's win rate with its Wilson interval, and the median and
  quartiles of the relative difference (Jx_a − Jx_b)/Jx_b;
- ``binned.csv``: the same win rate per bin of each parameter (quantile bins, or each value of
  a choice);
- ``outcomes.csv``: per controller, the share of samples whose run failed (diverged, raised,
  non-finite) and whose bit is still in stick-slip at the end (SSI ≥ :data:`STICK_SSI`), each
  with its Wilson interval;
- ``sensitivity.csv``: per rival and parameter, the first-order index of a's win (0/1) and of
  the relative difference, with bootstrap intervals (:func:`drillctl.core.stats.first_order_index`);
- ``headline.md``: the paragraph the README prints;
- ``atlas_<rival>.png``: a's win rate over each pair of parameters, as heat maps.
"""
from __future__ import annotations

import math
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

from ..core.stats import LEVEL, bin_codes, first_order_interval, wilson_interval
from ..errors import POINT_FAILED, SweepError

if TYPE_CHECKING:  # pragma: no cover
    import pandas as pd

    from .spec import SweepSpec

__all__ = ["STICK_SSI", "BINS", "MAP_BINS", "paired_outcomes", "win_table", "binned_wins", "outcome_table",
           "sensitivity_table", "headline", "write_atlas", "vouched_headline", "ATLAS_BEGIN", "ATLAS_END"]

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
    """Per rival, parameter and bin: cases and the win rate with its Wilson interval."""
    import pandas as pd

    rows = []
    for b in rivals:
        d = paired_outcomes(summary, params, focus, b)
        for p in params:
            if d.empty:
                continue
            codes, labels = _bins(d[p], bins)
            win = d["win"].to_numpy()
            for c, label in enumerate(labels):
                sel = win[codes == c]
                rate, lo, hi = wilson_interval(int(sel.sum()), sel.size)
                rows.append({"focus": focus, "rival": b, "parameter": p, "bin": c, "range": label, "n": sel.size,
                             "win_rate": rate, "win_ci_low": lo, "win_ci_high": hi})
    return pd.DataFrame(rows)


def outcome_table(summary: "pd.DataFrame", controllers: list[str]) -> "pd.DataFrame":
    """Per controller: runs, the share failed and the share still in stick-slip at the end (of
    the runs that ended ok), each with its Wilson interval."""
    import pandas as pd

    rows = []
    ran = summary[summary["status"] != "invalid"]
    for c in controllers:
        g = ran[ran["controller"] == c]
        failed = int(g["status"].isin(POINT_FAILED).sum())
        ok = g[g["status"] == "ok"]
        # SSI is NaN when the bit's mean speed over the window is <= 0: stuck, the worst case
        stuck = int((~(ok["ssi"].astype(float) < STICK_SSI)).sum()) if "ssi" in ok else 0
        f, flo, fhi = wilson_interval(failed, len(g))
        s, slo, shi = wilson_interval(stuck, len(ok))
        rows.append({"controller": c, "runs": len(g), "failed": failed, "failed_rate": f, "failed_ci_low": flo,
                     "failed_ci_high": fhi, "stick_slip": stuck, "stick_slip_rate": s, "stick_slip_ci_low": slo,
                     "stick_slip_ci_high": shi})
    return pd.DataFrame(rows)


def sensitivity_table(summary: "pd.DataFrame", params: list[str], focus: str, rivals: list[str],
                      seed: int, bins: int = BINS) -> "pd.DataFrame":
    """Per rival, outcome (win, rel) and parameter: the first-order index with its bootstrap
    interval (resamples from a Generator seeded by the sweep's seed)."""
    import pandas as pd

    rows = []
    rng = np.random.default_rng(seed)
    for b in rivals:
        d = paired_outcomes(summary, params, focus, b)
        for p in params:
            if len(d) < 3:
                continue
            codes, _ = _bins(d[p], bins)
            for outcome in ("win", "rel"):
                s, lo, hi = first_order_interval(codes, d[outcome].to_numpy(), rng)
                rows.append({"focus": focus, "rival": b, "outcome": outcome, "parameter": p, "S1": s,
                             "S1_ci_low": lo, "S1_ci_high": hi})
    return pd.DataFrame(rows)


def _pct(v: float) -> str:
    """A share as a percentage: one decimal, two significant digits below 1 %."""
    if math.isnan(v):
        return "n/a"
    return f"{100 * v:.1f} %" if abs(v) >= 0.01 or v == 0 else f"{100 * v:.2g} %"


def headline(spec: "SweepSpec", wins: "pd.DataFrame", binned: "pd.DataFrame", sens: "pd.DataFrame",
             outcomes: "pd.DataFrame", focus: str, n_points: int) -> str:
    """The paragraph the README prints, every number from the tables. A parameter is said to
    matter only when its first-order index's interval lies above 0."""
    sample = spec.sample
    names = ", ".join(p.name for p in sample.parameters)
    method = "Sobol'" if sample.method == "sobol" else "Latin hypercube"
    extra = f", {n_points} points in all" if n_points != sample.n else ""
    parts = [f"Over this space ({sample.n} {method} samples of {names}{extra}), {focus} beats"]
    parts.append(" and".join(f" {r.rival} in {_pct(r.win_rate)} of {r.n} cases (95 % CI {_pct(r.win_ci_low)}"
                             f"–{_pct(r.win_ci_high)}; (Jx_a − Jx_b)/Jx_b: median {_pct(r.rel_diff_median)}, "
                             f"quartiles {_pct(r.rel_diff_q25)} and {_pct(r.rel_diff_q75)})"
                             for r in wins.itertuples()) + ".")
    for r in wins.itertuples():
        if math.isnan(r.win_rate):
            continue
        s = sens[(sens["rival"] == r.rival) & (sens["outcome"] == "win") & (sens["S1_ci_low"] > 0)] \
            if not sens.empty else sens
        s = s.sort_values("S1", ascending=False) if not s.empty else s
        if s.empty:
            parts.append(f" Against {r.rival}, no single parameter explains who wins (no first-order index's "
                         f"interval lies above 0).")
            continue
        said = []
        for top in s.head(2 if len(wins) <= 2 else 1).itertuples():     # a long list of rivals: one each
            bins = binned[(binned["rival"] == r.rival) & (binned["parameter"] == top.parameter)]
            worst, best = bins.loc[bins["win_rate"].idxmin()], bins.loc[bins["win_rate"].idxmax()]
            said.append(f"{top.parameter} (first-order index {top.S1:.2f}, {100 * LEVEL:.0f} % CI "
                        f"{top.S1_ci_low:.2f}–{top.S1_ci_high:.2f}): it wins {_pct(best['win_rate'])} where "
                        f"{top.parameter} is {best['range']} and {_pct(worst['win_rate'])} where it is "
                        f"{worst['range']}")
        parts.append(f" Against {r.rival}, who wins depends most on " + "; then on ".join(said) + ".")
    fails = "; ".join(f"{o.controller} {_pct(o.failed_rate)} failed, {_pct(o.stick_slip_rate)} in stick-slip at "
                      f"the end" for o in outcomes.itertuples())
    parts.append(f" Runs: {fails}.")
    return "".join(parts)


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
    outcomes = outcome_table(summary, controllers)
    sens = sensitivity_table(summary, params, focus, rivals, spec.seed)
    files = [write_summary(out_dir / "wins.csv", wins), write_summary(out_dir / "binned.csv", binned),
             write_summary(out_dir / "outcomes.csv", outcomes), write_summary(out_dir / "sensitivity.csv", sens)]
    text = headline(spec, wins, binned, sens, outcomes, focus, summary["point_id"].nunique())
    files.append(write_text_atomic(out_dir / "headline.md", text + "\n"))
    files.append(write_json_atomic(out_dir / "atlas.json", {"summary_sha256": _sha256(out_dir / "summary.parquet"),
                                                            "headline": text}))
    if plots and len(params) > 1:               # a map needs a pair of parameters
        from ..figures.atlas import plot_win_map

        for b in rivals:
            d = paired_outcomes(summary, params, focus, b)
            if len(d):
                files.append(plot_win_map(d, params, focus, b, out_dir / f"atlas_{b}.png", MAP_BINS))
    return files


def vouched_headline(out_dir: Path, shipped: Path) -> tuple[str | None, str]:
    """(the headline of the atlas in ``out_dir``, "") when it is the shipped file's (``shipped``,
    no --set or --sweep-set), every point is in its summary.parquet and the current code computed it; else
    (None, why not)."""
    import json

    from ..io.provenance import code_fingerprint
    from . import store
    from .stream import plan_stream
    from .study import load_study

    out_dir = Path(out_dir)
    try:
        meta = json.loads((out_dir / "sweep.json").read_text())
        atlas = json.loads((out_dir / "atlas.json").read_text())
    except (OSError, ValueError) as err:
        return None, f"no finished atlas there ({err})"
    try:
        study = load_study(shipped)
    except SweepError as err:                   # the shipped file itself cannot be read
        return None, str(err)
    if meta.get("spec") != study.spec.model_dump(mode="json") or meta.get("fixed") != json.loads(
            json.dumps(study.fixed)) or meta.get("sweep_set"):
        return None, f"not the shipped {shipped} (its file differs, or it ran with --set or --sweep-set)"
    if meta.get("code") != code_fingerprint():
        return None, "computed by other code (rerun it: make atlas)"
    journal = out_dir / store.JOURNAL
    if (journal.exists() and journal.stat().st_size) or atlas.get("summary_sha256") != _sha256(
            out_dir / "summary.parquet"):
        return None, "its summary.parquet is not the one its atlas was written from (rerun it to finish)"
    plan = plan_stream(study, out_dir)
    stale = sum(1 for p in plan.points() if plan.recorded.get(p.point_id, ("",))[0] != p.scenario_sha)
    if stale:
        return None, f"{stale} of {plan.n_points} points not computed by this code for this file (rerun it)"
    return str(atlas.get("headline", "")).strip() or None, ""


def _sha256(path: Path) -> str:
    import hashlib

    try:
        return hashlib.sha256(Path(path).read_bytes()).hexdigest()
    except OSError:
        return ""
