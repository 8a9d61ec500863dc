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

from drillctl.cli import app
from drillctl.core.stats import t_interval, wilson_interval
from drillctl.sweep.spec import SweepSpec

ROOT = Path(__file__).resolve().parents[1]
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
    assert {"core/simulate.py", "core/sensors.py", "controllers/adaptive.py", "cli/commands.py",
            "io/provenance.py"} <= names
