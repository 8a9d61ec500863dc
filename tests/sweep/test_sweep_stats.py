"""Replicates and paired statistics of a sweep (drillctl.sweep.stats, issue #26 first part): the
intervals against their nominal coverage on synthetic data, replicates that reproduce to the
byte, paired differences on the same noise (zero for two identical controllers)."""
from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
import yaml
from typer.testing import CliRunner

from drillctl.analysis.stats import t_interval, wilson_interval
from drillctl.cli import app
from drillctl.sweep.spec import SweepSpec

ROOT = Path(__file__).resolve().parents[2]
runner = CliRunner()


def test_the_t_interval_covers_a_known_mean_at_its_nominal_rate():
    """4000 seeded samples of 8 normal values (mean 3, sd 2): the 95 % interval holds 3 in
    95 % ± 3 binomial standard errors of them (and a 3σ-wide miss on either side is rare)."""
    rng = np.random.default_rng(26)
    hits = 0
    for _ in range(4000):
        _, lo, hi = t_interval(rng.normal(3.0, 2.0, size=8))
        hits += lo <= 3.0 <= hi
    se = np.sqrt(0.95 * 0.05 / 4000)
    assert abs(hits / 4000 - 0.95) < 3 * se


def test_the_wilson_interval_covers_a_known_rate_near_its_nominal_rate():
    rng = np.random.default_rng(27)
    hits = 0
    for _ in range(4000):
        wins = int((rng.random(40) < 0.3).sum())
        _, lo, hi = wilson_interval(wins, 40)
        hits += lo <= 0.3 <= hi
    assert 0.92 < hits / 4000 < 0.98                 # discrete: near, not at, 95 %


def test_intervals_of_too_little_data_are_nan_and_of_constant_data_zero_width():
    assert np.isnan(t_interval(np.array([1.0]))[1]) and np.isnan(wilson_interval(0, 0)[0])
    assert t_interval(np.array([2.0, 2.0, 2.0])) == (2.0, 2.0, 2.0)



#: Student's t quantiles at 97.5 % in closed form: 1 degree of freedom tan(π (p − 1/2)), 2 (2p − 1)/√(2p(1 − p))
T1 = math.tan(math.pi * 0.475)                                          # 12.706
T2 = 0.95 / math.sqrt(2 * 0.975 * 0.025)                                # 4.303
#: the standard normal's 97.5 % quantile (a table value)
Z = 1.959963984540054


def _wilson(k: int, n: int) -> tuple[float, float]:
    p, z2 = k / n, Z * Z
    centre, half = (p + z2 / (2 * n)) / (1 + z2 / n), Z / (1 + z2 / n) * math.sqrt(p * (1 - p) / n + z2 / (4 * n * n))
    return (0.0 if k == 0 else centre - half), (1.0 if k == n else centre + half)


def _replicates() -> pd.DataFrame:
    """Point g = 1 over 3 replicates: a 1, 2, 6; b 2, 2, 3 (a tie at replicate 1); c 5, diverged,
    1; and a run ok without a finite Jx. Point g = 2: one replicate, a 1 and b 2."""
    rows = [(1, 0, "a", "ok", 1.0), (1, 1, "a", "ok", 2.0), (1, 2, "a", "ok", 6.0),
            (1, 0, "b", "ok", 2.0), (1, 1, "b", "ok", 2.0), (1, 2, "b", "ok", 3.0),
            (1, 0, "c", "ok", 5.0), (1, 1, "c", "diverged", math.nan), (1, 2, "c", "ok", 1.0),
            (2, 0, "a", "ok", 1.0), (2, 0, "b", "ok", 2.0), (2, 0, "c", "ok", math.nan)]
    return pd.DataFrame(rows, columns=["g", "replicate", "controller", "status", "Jx"])


def test_replicate_statistics_by_hand():
    from drillctl.sweep.stats import replicate_stats

    t = replicate_stats(_replicates(), ["g"]).set_index(["g", "controller"])
    assert t["n"].tolist() == [3, 3, 2, 1, 1]                          # c: its failed run and NaN Jx left out
    a = t.loc[(1, "a")]                                                 # mean 3, sd √7
    assert (a["Jx_mean"], a["Jx_sd"]) == (3.0, pytest.approx(math.sqrt(7.0), rel=1e-12))
    half = T2 * math.sqrt(7.0) / math.sqrt(3.0)
    assert (a["Jx_ci_low"], a["Jx_ci_high"]) == (pytest.approx(3 - half, rel=1e-12), pytest.approx(3 + half))
    c = t.loc[(1, "c")]                                                 # 5 and 1: mean 3, sd 2√2, 1 dof
    half = T1 * 2 * math.sqrt(2.0) / math.sqrt(2.0)
    assert c["Jx_mean"] == 3.0 and c["Jx_ci_low"] == pytest.approx(3 - half, rel=1e-12)
    assert math.isnan(t.loc[(2, "a"), "Jx_sd"]) and math.isnan(t.loc[(2, "a"), "Jx_ci_low"])


def test_paired_differences_and_win_rates_by_hand():
    """d(a, b) = −1, 0, 3: mean 2/3, sd √(13/3), a wins 1 of 3 (the tie is no win); d(a, c)
    over the replicates both finished = −4, 5; d(b, c) = −3, 2."""
    from drillctl.sweep.stats import paired_stats

    t = paired_stats(_replicates(), ["g"], ["a", "b", "c"]).set_index(["g", "a", "b"])
    assert t.index.tolist() == [(1, "a", "b"), (1, "a", "c"), (1, "b", "c"), (2, "a", "b")]
    assert t["n"].tolist() == [3, 2, 2, 1]
    ab = t.loc[(1, "a", "b")]
    half = T2 * math.sqrt(13 / 3) / math.sqrt(3.0)
    assert ab["Jx_diff_mean"] == pytest.approx(2 / 3, rel=1e-12)
    assert ab["Jx_diff_ci_low"] == pytest.approx(2 / 3 - half, rel=1e-12)
    assert ab["Jx_diff_ci_high"] == pytest.approx(2 / 3 + half, rel=1e-12)
    assert ab["win_rate_a"] == 1 / 3
    assert (ab["win_ci_low"], ab["win_ci_high"]) == tuple(pytest.approx(v, abs=1e-12) for v in _wilson(1, 3))
    assert t["Jx_diff_mean"].tolist()[1:3] == [0.5, -0.5] and t["win_rate_a"].tolist()[1:] == [0.5, 0.5, 1.0]
    ac = t.loc[(1, "a", "c")]                                           # sd of (−4, 5): √40.5
    assert ac["Jx_diff_ci_high"] == pytest.approx(0.5 + T1 * math.sqrt(40.5) / math.sqrt(2.0), rel=1e-12)
    assert math.isnan(t.loc[(2, "a", "b"), "Jx_diff_ci_low"])

SWEEP = {
    "kind": "sweep", "name": "reps", "base": str(ROOT / "scenarios" / "friction_noise_g200.yaml"), "seed": 3,
    "replicates": 3,
    "set": {"duration": 0.5, "controllers": [{"name": "adaptive", "kind": "adaptive"}, {"name": "lqg", "kind": "lqg"},
                                             {"name": "twin", "kind": "adaptive"}]},
    "grid": [{"name": "g", "path": "noise.variance", "values": [50, 200]}],
}


def _sweep(tmp_path: Path, name: str, spec: dict) -> Path:
    f = tmp_path / f"{name}.yaml"
    f.write_text(yaml.safe_dump(spec))
    out = tmp_path / f"out_{name}"
    res = runner.invoke(app, ["sweep", str(f), "--out", str(out), "--jobs", "1", "--no-progress", "--no-plots"])
    assert res.exit_code == 0, res.output
    return out


def test_replicates_pair_the_noise_and_reproduce_to_the_byte(tmp_path):
    a, b = _sweep(tmp_path, "a", SWEEP), _sweep(tmp_path, "b", SWEEP)
    for name in ("stats.csv", "paired.csv"):
        assert (a / name).read_bytes() == (b / name).read_bytes()
    sa, sb = pd.read_csv(a / "summary.csv"), pd.read_csv(b / "summary.csv")
    pd.testing.assert_frame_equal(sa.drop(columns=["wall_s", "ctrl_us"], errors="ignore"),
                                  sb.drop(columns=["wall_s", "ctrl_us"], errors="ignore"))
    # three replicates a point, each its own seed, and the noise changes Jx between them
    assert sorted(sa["replicate"].unique()) == [0, 1, 2]
    assert sa.groupby("g")["seed"].nunique().tolist() == [3, 3]
    stats = pd.read_csv(a / "stats.csv")
    assert (stats["n"] == 3).all() and (stats["Jx_sd"] > 0).all()
    # the interval is the t interval of the summary's own rows
    for _, row in stats.iterrows():
        x = sa[(sa["g"] == row["g"]) & (sa["controller"] == row["controller"])]["Jx"].to_numpy()
        assert np.allclose([row["Jx_mean"], row["Jx_ci_low"], row["Jx_ci_high"]], t_interval(x), rtol=1e-12)
    paired = pd.read_csv(a / "paired.csv")
    twin = paired[(paired["a"] == "adaptive") & (paired["b"] == "twin")]
    # two identical controllers on the same noise: no difference at all, and no wins (ties)
    assert (twin["Jx_diff_mean"] == 0).all() and (twin["Jx_diff_ci_low"] == 0).all() and (twin["win_rate_a"] == 0).all()
    lqg = paired[(paired["a"] == "adaptive") & (paired["b"] == "lqg")]
    for _, row in lqg.iterrows():
        d = (sa[(sa["g"] == row["g"]) & (sa["controller"] == "adaptive")].set_index("replicate")["Jx"]
             - sa[(sa["g"] == row["g"]) & (sa["controller"] == "lqg")].set_index("replicate")["Jx"])
        assert row["Jx_diff_mean"] == pytest.approx(d.mean(), rel=1e-12)
        assert row["win_rate_a"] == pytest.approx((d < 0).mean())


def test_replicates_read_as_a_last_grid_axis_and_cannot_clash_with_one():
    spec = SweepSpec.model_validate(SWEEP)
    assert [a.name for a in spec.grid] == ["g", "replicate"] and spec.grid[-1].points() == [0, 1, 2]
    again = SweepSpec.model_validate(spec.model_dump(mode="json"))         # what sweep.json stores
    assert [a.name for a in again.grid] == ["g", "replicate"] and again.n_points() == spec.n_points() == 6
    clash = {**SWEEP, "grid": [*SWEEP["grid"], {"name": "replicate", "values": [0, 1]}]}
    with pytest.raises(ValueError, match="already named replicate"):
        SweepSpec.model_validate(clash)


def test_a_sweep_without_replicates_writes_no_statistics(tmp_path):
    spec = {**SWEEP, "replicates": 1}
    out = _sweep(tmp_path, "one", spec)
    assert not (out / "stats.csv").exists() and not (out / "paired.csv").exists()


def test_the_code_fingerprint_covers_the_whole_package():
    """A sweep point computed by other code is computed again: the fingerprint hashes every
    source file of drillctl (it once hashed only drillctl/io/, so a change of the core resumed
    points computed before it)."""
    from drillctl.io.provenance import package_root, source_files

    names = {p.relative_to(package_root()).as_posix() for p in source_files()}
    assert {"sim/simulate.py", "sensing/sensors.py", "controllers/adaptive.py", "cli/commands.py",
            "io/provenance.py"} <= names


# ---------------------------------------------------------------- the atlas's statistics on synthetic data

from drillctl.analysis.stats import bin_codes, first_order_interval, first_order_p, holm  # noqa: E402
from drillctl.sweep import atlas  # noqa: E402

PARAMS = ["x1", "x2", "x3", "x4", "choice"]


def _summary(n: int, seed: int, win_of=None) -> pd.DataFrame:
    """n samples of four uniform parameters and a three-way choice; Jx of adaptive, lqg and lqr
    lognormal and independent of them, unless ``win_of(samples)`` gives P(adaptive wins)."""
    rng = np.random.default_rng(seed)
    x = pd.DataFrame({f"x{i}": rng.random(n) for i in range(1, 5)})
    x["choice"] = rng.choice(["a", "b", "c"], size=n)
    x["point_id"] = [f"p{i}" for i in range(n)]
    rows = []
    for c in ("adaptive", "lqg", "lqr"):
        rows.append(x.assign(controller=c, status="ok", Jx=rng.lognormal(0.0, 0.3, n), ssi=rng.random(n)))
    out = pd.concat(rows, ignore_index=True)
    if win_of is not None:                      # adaptive's Jx below or above both rivals' with P = win_of
        wins = rng.random(n) < win_of(x)
        a = out["controller"] == "adaptive"
        out.loc[a, "Jx"] = np.where(wins, 0.1, 10.0)
    return out


def _atlas(summary: pd.DataFrame, seed: int = 1):
    spec = SweepSpec.model_validate({"kind": "sweep", "base": "b.yaml", "seed": seed, "sample": {
        "n": summary["point_id"].nunique(),
        "parameters": [{"name": f"x{i}", "low": 0.0, "high": 1.0} for i in range(1, 5)]
        + [{"name": "choice", "values": ["a", "b", "c"]}]}})
    rivals = ["lqg", "lqr"]
    wins = atlas.win_table(summary, PARAMS, "adaptive", rivals)
    binned = atlas.binned_wins(summary, PARAMS, "adaptive", rivals)
    sens = atlas.sensitivity_table(summary, PARAMS, "adaptive", rivals, seed)
    outcomes = atlas.outcome_table(summary, ["adaptive", *rivals])
    text = atlas.headline(spec, wins, binned, sens, outcomes, "adaptive", summary["point_id"].nunique())
    return text, sens, binned


def test_every_sensitivity_estimate_lies_inside_its_own_interval():
    """Near S1 = 0 (no dependence, 64 samples: the case of the 64-sample atlas, where 4 of 40
    percentile intervals missed their estimate) and far from it (a step in the win rate)."""
    rng = np.random.default_rng(4)
    for _ in range(40):
        codes = bin_codes(rng.random(64), 10)
        for y in ((rng.random(64) < 0.5).astype(float), rng.normal(size=64), (codes >= 5) + rng.normal(0, 0.3, 64)):
            s, lo, hi, se = first_order_interval(codes, y, rng, resamples=50)
            assert lo <= s <= hi and se > 0
    _, sens, _ = _atlas(_summary(64, 0))
    assert sens["S1"].notna().sum() == 20
    assert ((sens["S1_sim_low"] <= sens["S1_ci_low"]) & (sens["S1_ci_low"] <= sens["S1"])
            & (sens["S1"] <= sens["S1_ci_high"]) & (sens["S1_ci_high"] <= sens["S1_sim_high"])).all()


def test_the_no_dependence_p_value_is_uniform_and_holm_keeps_the_family_error():
    """Under independence P(p < 0.05) is 5 % ± 3 binomial se, for a 0/1 outcome (χ², 600
    draws) and a continuous one (Kruskal-Wallis, 300); Holm over 10 such p-values rejects any
    in at most 5 % (+ 3 se) of 150 families."""
    rng = np.random.default_rng(40)
    hits = {"win": 0, "rel": 0}
    for i in range(600):
        codes = bin_codes(rng.random(300), 10)
        hits["win"] += first_order_p(codes, (rng.random(300) < 0.4).astype(float)) < 0.05
        if i < 300:
            hits["rel"] += first_order_p(codes, rng.lognormal(0.0, 1.0, 300)) < 0.05
    families = 0
    for _ in range(150):
        p = [first_order_p(bin_codes(rng.random(200), 10), (rng.random(200) < 0.5).astype(float))
             for _ in range(10)]
        families += (holm(np.array(p)) < 0.05).any()
    for key, runs in (("win", 600), ("rel", 300)):
        assert abs(hits[key] / runs - 0.05) < 3 * np.sqrt(0.05 * 0.95 / runs), (key, hits[key])
    assert families / 150 < 0.05 + 3 * np.sqrt(0.05 * 0.95 / 150)


def test_an_atlas_of_noise_names_no_driver_and_a_small_one_says_it_is_too_small():
    """Wins independent of every parameter, 300 samples, seeds 1 and 3 (the 95 % percentile
    intervals of the code before put 2 win indices above 0 in each, and it named them)."""
    for seed in (1, 3):
        text, sens, _ = _atlas(_summary(300, seed))
        assert "depends most on" not in text and text.count("no single parameter explains who wins") == 2
        assert not sens[sens["outcome"] == "win"]["matters"].any()
    small, _, _ = _atlas(_summary(64, 7, lambda x: 0.05 + 0.9 * (x["x1"] > 0.5)))     # a real, strong driver
    assert "depends most on" not in small and "64 paired samples are too few to say what the win depends on" in small
    assert "adaptive 0.0 % (95 % CI 0.0 %–5.7 %) failed" in small                     # Wilson(0, 64): 3.84/67.84
    at_min, _, _ = _atlas(_summary(atlas.MIN_SAMPLES, 7, lambda x: 0.05 + 0.9 * (x["x1"] > 0.5)))
    assert "who wins depends most on x1 (" in at_min and "too few" not in at_min


def test_a_driver_is_named_with_bins_that_hold_enough_samples_and_differ():
    """The win depends on the choice: 'a' 80 %, 'b' 20 %, and its rare value 'c' (12 of the
    samples, every one a win) is too small a bin to quote: no '100.0 %'."""
    def win_of(x):
        return np.select([x["choice"] == "a", x["choice"] == "b"], [0.8, 0.2], 1.0)

    s = _summary(600, 3, win_of)
    keep = (s["choice"] != "c") | s["point_id"].isin(s[s["choice"] == "c"]["point_id"].unique()[:12])
    s = s[keep]
    text, sens, binned = _atlas(s)
    assert "who wins depends most on choice (" in text and "100.0 %" not in text
    assert set(sens[sens["matters"]]["parameter"]) == {"choice"}
    c = binned[(binned["parameter"] == "choice") & (binned["range"] == "c")]
    assert (c["n"] == 12).all() and (c["win_rate"] == 1.0).all() and c["p_vs_rest"].isna().all()
    # the bins quoted: a and b, their win rates counted here
    pairs = s.pivot(index="point_id", columns="controller", values="Jx")
    choice = s.drop_duplicates("point_id").set_index("point_id")["choice"].loc[pairs.index]
    rates = (pairs["adaptive"] < pairs["lqg"]).groupby(choice.to_numpy()).mean()
    assert (f"it wins {100 * rates['a']:.1f} % where choice is a and {100 * rates['b']:.1f} % where it is b"
            in text)


def test_outcomes_compare_stick_slip_with_the_focus_on_the_same_samples():
    """Exact McNemar: 10 samples, the focus never in stick-slip, the rival in 8 of them (and the
    third controller in none): p = 2 · 0.5⁸ = 0.0078125; below MIN_SAMPLES it is not a finding."""
    ids = [f"p{i}" for i in range(10)]
    ssi = {"adaptive": [0.1] * 10, "lqg": [0.9] * 8 + [0.1] * 2, "lqr": [0.1] * 10}
    s = pd.DataFrame([{"point_id": i, "controller": c, "status": "ok", "Jx": 1.0, "ssi": v}
                      for c, vs in ssi.items() for i, v in zip(ids, vs)])
    t = atlas.outcome_table(s, ["adaptive", "lqg", "lqr"], "adaptive").set_index("controller")
    assert t.loc["lqg", "stick_slip_p"] == pytest.approx(2 * 0.5 ** 8, rel=1e-12)
    assert t.loc["lqr", "stick_slip_p"] == 1.0 and np.isnan(t.loc["adaptive", "stick_slip_p"])
    assert t.loc["lqg", "stick_slip_p_holm"] == pytest.approx(2 * 2 * 0.5 ** 8, rel=1e-12)   # Holm over 2
    assert not t["stick_slip_differs"].any()                            # 10 paired samples: too few
    big = pd.concat([s.assign(point_id=s["point_id"] + f"_{r}") for r in range(20)], ignore_index=True)
    t = atlas.outcome_table(big, ["adaptive", "lqg", "lqr"], "adaptive").set_index("controller")
    assert t["stick_slip_differs"].tolist() == [False, True, False] and (t["paired"] == 200).all()


def test_a_real_driver_is_named_where_the_wald_interval_still_reaches_0():
    """256 samples, the win 70 % where choice is 'a' and 35 % elsewhere (seed 3): the χ² test is
    sure (Holm-adjusted p = 5.8e-5 over the 10 indices), while S1 ± z se, whose se is large for a small index, dips
    below 0 after the Bonferroni widening; the headline names it (as the 256-sample atlas names
    frictions: p_holm 8e-8, wins 34 % vs 71 %, simultaneous low −0.001)."""
    text, sens, _ = _atlas(_summary(256, 3, lambda x: 0.35 + 0.35 * (x["choice"] == "a")))
    row = sens[(sens["parameter"] == "choice") & (sens["outcome"] == "win")]
    assert (row["S1_sim_low"] < 0).all() and (row["p_holm"] < 1e-3).all() and row["matters"].all()
    p = float(row["p_holm"].iloc[0])
    assert text.count(f"who wins depends most on choice (first-order index 0.09, p = {p:.2g} after a Holm "
                      "correction over 10)") == 2                        # 2 rivals x 5 parameters
