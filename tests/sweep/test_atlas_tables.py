"""The atlas's statistics on hand-made data with answers computed by hand or by an independent
formula (issue #41): wins and ties, the relative margin and its quartiles, the failed and
stick-slip outcomes (a stuck bit, SSI NaN, counts as stick-slip), the Wilson and t intervals,
the binned win rates, the first-order index (its small-sample bias term) and its bootstrap
(which resamples (x, y) pairs together), and the sample's mapping of u onto choices and its seed."""
from __future__ import annotations

import math

import numpy as np
import pandas as pd
import pytest

from drillctl.analysis.stats import bin_codes, first_order_index, first_order_interval, t_interval, wilson_interval
from drillctl.sweep.atlas import binned_wins, headline, outcome_table, paired_outcomes, win_table
from drillctl.sweep.sampling import ParameterSpec, unit_sample
from drillctl.sweep.spec import SweepSpec

#: the standard normal's 97.5 % quantile (a table value, not scipy's)
Z975 = 1.959963984540054

# Six points, focus "a" against rival "b":
#   p0: 1 vs 2     a wins           rel (1 - 2)/2 = -0.5
#   p1: 3 vs 3     a tie: no win    rel 0
#   p2: 4 vs 2     b wins           rel (4 - 2)/2 = +1
#   p3: 1 vs 4     a wins           rel (1 - 4)/4 = -0.75
#   p4: b diverged                  not a case
#   p5: a's Jx NaN; b invalid       not a case
# x sorts the cases p0 (0.1), p3 (0.2) | p1 (0.3), p2 (0.4): two bins, a wins 2/2 then 0/2.
# SSI of a's ok runs: 0.1, NaN (stuck), 0.7, 0.5 (at the threshold), 0.2, 0.3 -> 3 of 6 in stick-slip.
ROWS = [
    ("p0", 0.1, "u", "a", "ok", 1.0, 0.1), ("p0", 0.1, "u", "b", "ok", 2.0, 0.9),
    ("p1", 0.3, "v", "a", "ok", 3.0, math.nan), ("p1", 0.3, "v", "b", "ok", 3.0, 0.1),
    ("p2", 0.4, "v", "a", "ok", 4.0, 0.7), ("p2", 0.4, "v", "b", "ok", 2.0, 0.49),
    ("p3", 0.2, "u", "a", "ok", 1.0, 0.5), ("p3", 0.2, "u", "b", "ok", 4.0, 0.2),
    ("p4", 0.5, "u", "a", "ok", 1.0, 0.2), ("p4", 0.5, "u", "b", "diverged", math.nan, math.nan),
    ("p5", 0.6, "v", "a", "ok", math.nan, 0.3), ("p5", 0.6, "v", "b", "invalid", math.nan, math.nan),
]


def _summary() -> pd.DataFrame:
    return pd.DataFrame(ROWS, columns=["point_id", "x", "mode", "controller", "status", "Jx", "ssi"])


def _wilson_by_quadratic(k: int, n: int) -> tuple[float, float]:
    """The Wilson interval as the roots in p of (k/n − p)² = z² p (1 − p)/n."""
    ph, z2 = k / n, Z975 ** 2
    lo, hi = sorted(np.roots([1 + z2 / n, -(2 * ph + z2 / n), ph * ph]).real)
    return lo, hi


def test_a_tie_is_no_win_and_the_margin_is_relative_to_the_rival():
    d = paired_outcomes(_summary(), ["x"], "a", "b")
    assert d.index.tolist() == ["p0", "p1", "p2", "p3"]            # failed, invalid and NaN Jx left out
    assert d["win"].tolist() == [1.0, 0.0, 0.0, 1.0]
    assert d["rel"].tolist() == [-0.5, 0.0, 1.0, -0.75]


def test_a_run_without_a_finite_Jx_is_no_case():
    rows = [("p0", 0.1, "u", "a", "ok", 1.0, 0.1), ("p0", 0.1, "u", "b", "ok", math.nan, 0.1),
            ("p1", 0.2, "u", "a", "ok", math.inf, 0.1), ("p1", 0.2, "u", "b", "ok", 2.0, 0.1),
            ("p2", 0.3, "u", "a", "ok", 1.0, 0.1), ("p2", 0.3, "u", "b", "ok", 2.0, 0.1)]
    d = paired_outcomes(pd.DataFrame(rows, columns=_summary().columns), ["x"], "a", "b")
    assert d.index.tolist() == ["p2"] and d["rel"].tolist() == [-0.5]


def test_the_win_table_counts_cases_wins_quartiles_and_the_wilson_interval():
    w = win_table(_summary(), ["x"], "a", ["b"]).iloc[0]
    assert (w["n"], w["wins"], w["win_rate"]) == (4, 2, 0.5)
    lo, hi = _wilson_by_quadratic(2, 4)
    assert w["win_ci_low"] == pytest.approx(lo, abs=1e-12) and w["win_ci_high"] == pytest.approx(hi, abs=1e-12)
    # rel sorted: -0.75, -0.5, 0, 1; linear interpolation at positions 0.75, 1.5, 2.25
    assert w["rel_diff_q25"] == pytest.approx(-0.5625)
    assert w["rel_diff_median"] == pytest.approx(-0.25)
    assert w["rel_diff_q75"] == pytest.approx(0.25)


def test_the_binned_win_rate_of_a_range_and_of_a_choice():
    b = binned_wins(_summary(), ["x", "mode"], "a", ["b"], bins=2)
    x = b[b["parameter"] == "x"]
    assert x["range"].tolist() == ["[0.1, 0.2]", "[0.3, 0.4]"]
    assert x["n"].tolist() == [2, 2] and x["win_rate"].tolist() == [1.0, 0.0]
    mode = b[b["parameter"] == "mode"]                  # p0, p3 are "u" (both won); p1, p2 "v" (neither)
    assert mode["range"].tolist() == ["u", "v"] and mode["win_rate"].tolist() == [1.0, 0.0]
    lo, hi = _wilson_by_quadratic(2, 2)
    assert x["win_ci_low"].iloc[0] == pytest.approx(lo, abs=1e-12) and x["win_ci_high"].iloc[0] == 1.0


def test_a_stuck_bit_and_one_at_the_threshold_count_as_stick_slip_and_invalid_runs_not_at_all():
    o = outcome_table(_summary(), ["a", "b"]).set_index("controller")
    # a: six ok runs; SSI NaN (stuck), 0.7 and 0.5 (the threshold itself) are stick-slip
    assert (o.loc["a", "runs"], o.loc["a", "failed"], o.loc["a", "stick_slip"]) == (6, 0, 3)
    assert o.loc["a", "stick_slip_rate"] == 0.5
    lo, hi = _wilson_by_quadratic(3, 6)
    assert o.loc["a", "stick_slip_ci_low"] == pytest.approx(lo, abs=1e-12)
    assert o.loc["a", "stick_slip_ci_high"] == pytest.approx(hi, abs=1e-12)
    # b: p5 invalid is not a run; p4 diverged is 1 failed of 5; of its 4 ok runs only 0.9 is stick-slip
    assert (o.loc["b", "runs"], o.loc["b", "failed"], o.loc["b", "stick_slip"]) == (5, 1, 1)
    assert o.loc["b", "failed_rate"] == 0.2 and o.loc["b", "stick_slip_rate"] == 0.25


def _headline(sens_rows: list[tuple]) -> str:
    """The headline of the six-point summary with a hand-made sensitivity table: rows of
    (outcome, parameter, S1, S1_ci_low, S1_ci_high, p_holm, matters) against rival b."""
    spec = SweepSpec.model_validate({"kind": "sweep", "base": "base.yaml", "sample": {"method": "lhs", "n": 6,
                                     "parameters": [{"name": "x", "low": 0.0, "high": 1.0},
                                                    {"name": "mode", "values": ["u", "v"]}]}})
    s, params = _summary(), ["x", "mode"]
    sens = pd.DataFrame([{"focus": "a", "rival": "b", "outcome": o, "parameter": p, "S1": v, "S1_ci_low": lo,
                          "S1_ci_high": hi, "p_holm": ph, "matters": m} for o, p, v, lo, hi, ph, m in sens_rows])
    return headline(spec, win_table(s, params, "a", ["b"]), binned_wins(s, params, "a", ["b"], bins=2), sens,
                    outcome_table(s, ["a", "b"]), "a", 6)


def test_the_headline_says_the_hand_computed_numbers():
    text = _headline([("win", "x", 0.2, 0.05, 0.35, 1e-3, True)])
    # 2 wins of 4: Wilson centre 1/2, half-width z/(1 + z²/4)·√(1/16 + z²/64) = 0.3499
    assert "a beats b in 50.0 % of 4 cases (95 % CI 15.0 %–85.0 %; (Jx_a − Jx_b)/Jx_b: median -25.0 %, " \
           "quartiles -56.2 % and 25.0 %)." in text
    # 4 paired samples: below 200 (20 in each of 10 bins) no parameter is named, whatever its index
    assert " 4 paired samples are too few to say what the win depends on" in text and "depends most" not in text
    # each outcome's share with its Wilson interval (the roots of the quadratic): a 0 of 6 failed,
    # 3 of 6 in stick-slip; b 1 of 5 failed, 1 of its 4 ok runs in stick-slip
    ci = lambda k, n: "(95 % CI {:.1f} %–{:.1f} %)".format(*(100 * v for v in _wilson_by_quadratic(k, n)))
    assert text.endswith(f" Runs: a 0.0 % {ci(0, 6)} failed, 50.0 % {ci(3, 6)} in stick-slip at the end; "
                         f"b 20.0 % {ci(1, 5)} failed, 25.0 % {ci(1, 4)} in stick-slip at the end.")


def test_a_parameter_matters_only_when_its_test_says_so_and_bins_are_contrasted_only_when_full():
    """The sentence on what the win depends on (past the sample-size rule): only parameters whose
    index ``matters`` (its Holm-corrected test), the larger index first, never an index of the
    margin; two bins only when each holds 20 samples and their win rates differ (two-proportion
    test: 18 of 20 against 2 of 20, z = 5.06, p = 4e-7)."""
    from drillctl.sweep.atlas import _drivers

    sens = pd.DataFrame([
        {"rival": "b", "outcome": "win", "parameter": "x", "S1": 0.2, "p_holm": 0.012, "matters": True},
        {"rival": "b", "outcome": "win", "parameter": "mode", "S1": 0.3, "p_holm": 0.3, "matters": False},
        {"rival": "b", "outcome": "rel", "parameter": "mode", "S1": 0.9, "p_holm": 1e-9, "matters": True}])
    binned = pd.DataFrame([
        {"rival": "b", "parameter": "x", "range": "[0, 0.5]", "n": 20, "wins": 18, "win_rate": 0.9},
        {"rival": "b", "parameter": "x", "range": "[0.5, 1]", "n": 20, "wins": 2, "win_rate": 0.1},
        {"rival": "b", "parameter": "x", "range": "[1, 2]", "n": 19, "wins": 0, "win_rate": 0.0}])
    text = _drivers("b", sens, binned, 2)
    assert text == (" Against b, who wins depends most on x (first-order index 0.20, p = 0.012 after a Holm "
                    "correction over 2): it wins 90.0 % where x is [0, 0.5] and 10.0 % where it is [0.5, 1].")
    # bins of 20 that do not differ (11 of 20 against 9 of 20: p = 0.53) are not set against each other
    even = binned.iloc[:2].assign(wins=[11, 9], win_rate=[0.55, 0.45])
    assert _drivers("b", sens, even, 2).endswith("after a Holm correction over 2).")
    none = sens.assign(matters=[False, False, True])
    assert _drivers("b", none, binned, 2) == (" Against b, no single parameter explains who wins (no first-order "
                                              "index is above 0 after a Holm correction over the 2 indices).")


@pytest.mark.parametrize("k, n", [(1, 3), (2, 4), (8, 10), (5, 37), (36, 37)])
def test_the_wilson_interval_is_the_root_pair_of_its_quadratic(k, n):
    rate, lo, hi = wilson_interval(k, n)
    want = _wilson_by_quadratic(k, n)
    assert rate == k / n and lo == pytest.approx(want[0], abs=1e-12) and hi == pytest.approx(want[1], abs=1e-12)
    # the interval of the losses is the mirror image
    _, lo2, hi2 = wilson_interval(n - k, n)
    assert lo2 == pytest.approx(1 - hi, abs=1e-12) and hi2 == pytest.approx(1 - lo, abs=1e-12)


def test_the_wilson_interval_ends_exactly_at_0_and_1():
    assert wilson_interval(0, 7)[1] == 0.0 and wilson_interval(7, 7)[2] == 1.0
    assert wilson_interval(0, 7)[2] == pytest.approx(_wilson_by_quadratic(0, 7)[1], abs=1e-12)
    assert wilson_interval(7, 7)[1] == pytest.approx(_wilson_by_quadratic(7, 7)[0], abs=1e-12)


def test_the_t_interval_has_n_minus_1_degrees_of_freedom():
    """With 2 degrees of freedom the t quantile has a closed form, t_p = (2p − 1) √(2 / (4p(1 − p)))."""
    p = 0.975
    t2 = (2 * p - 1) * math.sqrt(2 / (4 * p * (1 - p)))                 # 4.3027
    m, lo, hi = t_interval(np.array([1.0, 2.0, 6.0]))                   # mean 3, sd √7
    half = t2 * math.sqrt(7.0) / math.sqrt(3.0)
    assert m == 3.0 and lo == pytest.approx(3 - half, rel=1e-12) and hi == pytest.approx(3 + half, rel=1e-12)


def test_bins_of_equal_counts_keep_ties_together():
    x = np.array([5.0, 1.0, 4.0, 2.0, 3.0, 6.0])
    assert bin_codes(x, 3).tolist() == [2, 0, 1, 0, 1, 2]
    assert bin_codes(np.array([1.0, 1.0, 1.0, 1.0, 2.0, 3.0]), 2).tolist() == [0, 0, 0, 0, 1, 1]
    assert bin_codes(np.array(["b", "a", "b"]), 10).tolist() == [1, 0, 1]


def test_the_first_order_index_by_hand():
    """Bins {1, 3} and {5, 7}: η² = (2·2² + 2·2²)/(9 + 1 + 1 + 9) = 0.8; bias (B − 1)/(n − 1) = 1/3;
    S = (0.8 − 1/3)/(1 − 1/3) = 0.7."""
    codes, y = np.array([0, 0, 1, 1]), np.array([1.0, 3.0, 5.0, 7.0])
    assert first_order_index(codes, y) == pytest.approx(0.7, abs=1e-12)
    # three bins of two: means 2, 4, 12 (y mean 6); η² = 2(16 + 4 + 36)/(25 + 9 + 9 + 1 + 25 + 49) = 112/118
    codes, y = np.array([0, 0, 1, 1, 2, 2]), np.array([1.0, 3.0, 3.0, 5.0, 11.0, 13.0])
    eta2, bias = 112 / 118, 2 / 5
    assert first_order_index(codes, y) == pytest.approx((eta2 - bias) / (1 - bias), abs=1e-12)
    assert math.isnan(first_order_index(np.array([0, 1, 2]), np.array([1.0, 2.0, 3.0])))   # n < 2B
    assert math.isnan(first_order_index(codes, np.full(6, 2.0)))                           # y constant


def test_the_first_order_index_of_an_unrelated_parameter_is_zero_on_average():
    """Independent normal x and y, n = 100 in 10 bins: η² has mean (B − 1)/(n − 1) = 0.091 (its
    Beta((B−1)/2, (n−B)/2) law); the index, less that bias, averages 0 (sd 0.045 each, 0.0022
    over 400 seeds)."""
    rng = np.random.default_rng(41)
    s = [first_order_index(bin_codes(rng.standard_normal(100), 10), rng.standard_normal(100)) for _ in range(400)]
    assert abs(np.mean(s)) < 0.01


def test_the_bootstrap_resamples_x_and_y_together():
    """y = x + noise of the same variance: S = 0.5 (less a little for 10 bins); a bootstrap that
    draws y apart from its bins would centre its interval on 0."""
    rng = np.random.default_rng(7)
    x = rng.random(2000)
    y = x + rng.random(2000)
    s, lo, hi, _ = first_order_interval(bin_codes(x, 10), y, np.random.default_rng(1))
    assert 0.44 < s < 0.52 and lo < s < hi
    assert 0.4 < lo and hi < 0.56
    # its width is that of S over fresh samples of the same law (0.054; the bootstrap's 0.051)
    rng = np.random.default_rng(8)
    fresh = []
    for _ in range(200):
        x = rng.random(2000)
        fresh.append(first_order_index(bin_codes(x, 10), x + rng.random(2000)))
    width = np.diff(np.quantile(fresh, [0.025, 0.975]))[0]
    assert 0.7 < (hi - lo) / width < 1.4


def test_a_fine_grid_of_u_picks_each_of_three_choices_a_third_of_the_time():
    u = np.arange(3000) / 3000                          # 0, 1/3000, ..., 2999/3000
    picks = ParameterSpec(name="z", values=["a", "b", "c"]).at(u)
    assert [picks.count(c) for c in "abc"] == [1000, 1000, 1000]
    assert picks[999:1001] == ["a", "b"] and picks[1999:2001] == ["b", "c"]      # floor(u k): 1/3 is "b"
    labelled = ParameterSpec(name="z", values=[[1], [2]], labels=["one", "two"]).at(np.array([0.49, 0.5]))
    assert labelled == ["one", "two"]


def test_a_range_maps_u_linearly_or_geometrically_rounded_to_12_digits():
    u = np.array([0.0, 0.25, 0.5])
    assert ParameterSpec(name="z", low=2.0, high=10.0).at(u) == [2.0, 4.0, 6.0]
    assert ParameterSpec(name="z", low=0.01, high=100.0, scale="log").at(u) == [0.01, 0.1, 1.0]   # 0.01·10⁴ᵘ
    assert ParameterSpec(name="z", low=0.0, high=1.0).at(np.array([1 / 3])) == [0.333333333333]


def test_a_latin_hypercube_and_a_sobol_sample_are_their_seeds():
    for method in ("lhs", "sobol"):
        a, b, c = (unit_sample(method, 2, 16, seed) for seed in (4, 4, 5))
        assert np.array_equal(a, b), method                        # the file's seed: the same points
        assert not np.array_equal(a, c), method                    # another seed: other points


def test_a_sobol_sample_of_n_points_is_the_first_n_of_its_power_of_2():
    """10 points are the first 10 of the 16-point scrambled sequence of the same seed, so a
    sweep grown from 10 to 16 samples keeps its first 10 points."""
    ten, sixteen = unit_sample("sobol", 3, 10, 8), unit_sample("sobol", 3, 16, 8)
    assert ten.shape == (10, 3) and np.array_equal(ten, sixteen[:10])
    # a whole power of 2 is balanced: each half of every coordinate holds half the points
    assert (np.sort((sixteen < 0.5).sum(axis=0)) == [8, 8, 8]).all()
