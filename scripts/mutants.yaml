# Mutants: realistic bugs the test suite must catch (`make mutants`, scripts/mutants.py).
#
# Each entry is one bug, applied alone to a scratch copy of the repository: in `file`, the text
# `original` (found exactly once, else the mutant is reported stale) is replaced by `mutant`,
# and `tests` (pytest arguments: files or node ids, relative to the repository root) are run.
# A mutant is killed when they fail. Grow this list whenever a bug is found that a test missed:
# add the bug here and the test that kills it to the test file of its module.
#
#   id:       a short name, unique
#   file:     the mutated file
#   original: the exact text of the file, found once
#   mutant:   what it is replaced by
#   tests:    what covers the file (keep it the cheap tests that cover it)
#   why:      the bug in words (and, for the issue's survivors, the test that kills it)

- id: horizon-truncates
  file: drillctl/control/lqr.py
  original: "S = max(1, int(round(horizon / Ts)))"
  mutant: "S = max(1, int(horizon / Ts))"
  tests: [tests/control/test_lqr.py]
  why: "int(T/Ts) for round(T/Ts): 1.15 s / 5 ms is 229.99999999999997 -> 229 steps, not 230
    (test_lqr::test_horizon_steps_is_the_nearest_whole_number_of_samples)"

- id: horizon-ceil
  file: drillctl/control/lqr.py
  original: "S = max(1, int(round(horizon / Ts)))"
  mutant: "S = max(1, int(np.ceil(horizon / Ts)))"
  tests: [tests/control/test_lqr.py]
  why: "rounding up: 230.4 samples -> 231"

- id: horizon-zero-steps
  file: drillctl/control/lqr.py
  original: "S = max(1, int(round(horizon / Ts)))"
  mutant: "S = max(0, int(round(horizon / Ts)))"
  tests: [tests/control/test_lqr.py]
  why: "a horizon shorter than half a sample gives S = 0 instead of one step"

- id: kernel-refuses-square-H
  file: drillctl/control/ar_kernel.py
  original: "if m < order:           # fewer equations than weights"
  mutant: "if m <= order:          # fewer equations than weights"
  tests: [tests/control/test_fast_paths.py::test_ar_fit_on_a_square_H_kernel_and_fit_ar_agree,
          tests/control/test_fast_paths.py::test_ar_fit_kernel_equals_fit_ar,
          tests/control/test_fast_paths.py::test_ar_fit_kernel_edge_cases]
  why: "the compiled AR fit rejects N - n == n (a square H) that fit_ar accepts
    (test_fast_paths::test_ar_fit_on_a_square_H_kernel_and_fit_ar_agree)"

- id: fit-ar-refuses-square-H
  file: drillctl/control/ar.py
  original: "rank_deficient = H.shape[0] < order or"
  mutant: "rank_deficient = H.shape[0] <= order or"
  tests: [tests/control/test_ar.py]
  why: "fit_ar rejects a square H (test_ar::test_a_square_H_is_determined_and_accepted)"

- id: fit-ar-accepts-underdetermined
  file: drillctl/control/ar.py
  original: "rank_deficient = H.shape[0] < order or"
  mutant: "rank_deficient = H.shape[0] < order - 1 or"
  tests: [tests/control/test_ar.py]
  why: "fewer equations than weights taken as determined"

- id: rho-slack-sign
  file: drillctl/control/ar.py
  original: "if rho > rho_max * (1.0 + RHO_TOL) or"
  mutant: "if rho > rho_max * (1.0 - RHO_TOL) or"
  tests: [tests/control/test_ar.py, tests/control/test_fast_paths.py::test_pure_sinusoids_at_the_default_guard]
  why: "the stability guard's slack the wrong way: a pure sinusoid (|roots| = 1) refused at rho_max = 1"

- id: coulomb-law-warned
  file: drillctl/scenario/models.py
  original: "elif st.T_B < st.T_C:"
  mutant: "elif st.T_B <= st.T_C:"
  tests: [tests/scenario/test_scenario.py]
  why: "the 'T_B below T_C' warning also for T_B == T_C, a pure Coulomb law
    (test_scenario::test_a_pure_coulomb_law_is_not_warned_about)"

- id: yaml-signed-leading-zero
  file: drillctl/scenario/yamlfile.py
  original: 're.compile(r"^[-+]?0[0-9]+$")'
  mutant: 're.compile(r"^0[0-9]+$")'
  tests: [tests/scenario/test_scenario.py]
  why: "-010 read as -10, +010 as 10
    (test_scenario::test_a_signed_number_with_a_leading_zero_is_refused_with_its_key_path)"

- id: yaml-leading-zero-first-chars
  file: drillctl/scenario/yamlfile.py
  original: 'list("-+0"))'
  mutant: 'list("0"))'
  tests: [tests/scenario/test_scenario.py]
  why: "the resolver is not tried for a scalar starting with a sign: -010 read as -10"

- id: yaml-leading-zero-key-path
  file: drillctl/scenario/yamlfile.py
  original: 'problem = f"{key}: {problem}"'
  mutant: "pass"
  tests: [tests/scenario/test_scenario.py]
  why: "the refusal no longer names the key path"

- id: criterion-le-as-lt
  file: drillctl/paper/criteria.py
  original: "ast.LtE: operator.le"
  mutant: "ast.LtE: operator.lt"
  tests: [tests/paper/test_reproduce.py::test_each_comparison_of_a_criterion_at_its_threshold,
          tests/paper/test_reproduce.py::test_a_claims_criterion_is_data_and_only_arithmetic]
  why: "a claim's `<=` evaluated as `<`: a verdict flips at its threshold
    (test_reproduce::test_each_comparison_of_a_criterion_at_its_threshold)"

- id: criterion-ge-as-gt
  file: drillctl/paper/criteria.py
  original: "ast.GtE: operator.ge"
  mutant: "ast.GtE: operator.gt"
  tests: [tests/paper/test_reproduce.py::test_each_comparison_of_a_criterion_at_its_threshold,
          tests/paper/test_reproduce.py::test_a_claims_criterion_is_data_and_only_arithmetic]
  why: "a claim's `>=` evaluated as `>`"

- id: criterion-and-or
  file: drillctl/paper/criteria.py
  original: "return all(vals) if isinstance(node.op, ast.And) else any(vals)"
  mutant: "return any(vals) if isinstance(node.op, ast.And) else all(vals)"
  tests: [tests/paper/test_reproduce.py::test_each_comparison_of_a_criterion_at_its_threshold,
          tests/paper/test_reproduce.py::test_a_claims_criterion_is_data_and_only_arithmetic,
          tests/paper/test_reproduce.py::test_and_needs_both_sides_or_one]
  why: "`and` and `or` swapped (survived the suite: test_reproduce::test_and_needs_both_sides_or_one)"

- id: seed-bound
  file: "drillctl/scenario/fields.py"
  original: "MAX_SEED = 2**63 - 1"
  mutant: "MAX_SEED = 2**64 - 1"
  tests: [tests/scenario/test_scenario.py]
  why: "a seed an int64 cannot store accepted
    (test_scenario::test_the_seed_bound_is_the_largest_64_bit_signed_integer)"

- id: seed-bound-off-by-one
  file: "drillctl/scenario/fields.py"
  original: "MAX_SEED = 2**63 - 1"
  mutant: "MAX_SEED = 2**63 - 2"
  tests: [tests/scenario/test_scenario.py]
  why: "the largest int64 seed refused"

- id: deviation-sign
  file: drillctl/paper/claims.py
  original: "values[k] / p - 1 if p else math.nan"
  mutant: "1 - values[k] / p if p else math.nan"
  tests: [tests/paper/test_reproduce.py::test_the_deviation_is_measured_relative_to_the_paper]
  why: "paper-vs-measured deviation with its sign flipped
    (test_reproduce::test_the_deviation_is_measured_relative_to_the_paper)"

- id: deviation-inverted
  file: drillctl/paper/claims.py
  original: "values[k] / p - 1 if p else math.nan"
  mutant: "p / values[k] - 1 if p else math.nan"
  tests: [tests/paper/test_reproduce.py::test_the_deviation_is_measured_relative_to_the_paper]
  why: "the deviation relative to the measured value, not the paper's"

- id: noise-seed-not-passed
  file: drillctl/scenario/models.py
  original: "self.noise.seed),"
  mutant: "_NOISE.seed),"
  tests: [tests/scenario/test_scenario.py]
  why: "the scenario's noise seed not passed to the Problem (the default seed used)
    (test_scenario::test_the_noise_of_the_file_is_the_noise_of_the_problem)"

- id: friction-viscous-sign
  file: drillctl/plant/laws.py
  original: "math.exp(e)) + f_T * omega"
  mutant: "math.exp(e)) - f_T * omega"
  tests: [tests/plant/test_friction.py]
  why: "the viscous term of (1) with the wrong sign"

- id: friction-stick-slope-direction
  file: drillctl/plant/friction.py
  original: "return self.slip_branch(self.phi_c, 1) / self.phi_c"
  mutant: "return self.slip_branch(self.phi_c, -1) / self.phi_c"
  tests: [tests/plant/test_friction.py]
  why: "the sticking band's slope from the negative branch: the law jumps at +phi_c"

- id: riccati-sign
  file: drillctl/control/lqr.py
  original: "Pi = Q + AtP @ A - AtP @ B @ Ki"
  mutant: "Pi = Q + AtP @ A + AtP @ B @ Ki"
  tests: [tests/control/test_lqr.py]
  why: "the Riccati recursion (30) with the feedback term's sign flipped"

- id: riccati-one-step-short
  file: drillctl/control/lqr.py
  original: "for i in range(S - 1, -1, -1):"
  mutant: "for i in range(S - 1, 0, -1):"
  tests: [tests/control/test_lqr.py]
  why: "the backward recursion stops one step early: K[0] never computed"

- id: check-window-n-min
  file: drillctl/controllers/adaptive.py
  original: "if not n < N_min <= N:"
  mutant: "if not n <= N_min <= N:"
  tests: [tests/scenario/test_scenario.py, tests/controllers/test_controllers.py]
  why: "N_min = n accepted (the AR fit needs more than n values)"

# issue #41: the atlas's tables and headline, its statistics and the sample (tests/sweep/test_atlas_tables.py)
- id: atlas-tie-is-a-win
  file: drillctl/sweep/atlas.py
  original: 'both["win"] = (both["Jx"] < both["Jx_b"]).astype(float)'
  mutant: 'both["win"] = (both["Jx"] <= both["Jx_b"]).astype(float)'
  tests: [tests/sweep/test_atlas_tables.py]
  why: "a tie (Jx_a == Jx_b) counted as a win of the focus
    (test_atlas_tables::test_a_tie_is_no_win_and_the_margin_is_relative_to_the_rival)"

- id: atlas-margin-over-focus
  file: drillctl/sweep/atlas.py
  original: 'both["rel"] = (both["Jx"] - both["Jx_b"]) / both["Jx_b"]'
  mutant: 'both["rel"] = (both["Jx"] - both["Jx_b"]) / both["Jx"]'
  tests: [tests/sweep/test_atlas_tables.py]
  why: "the relative margin divided by the focus's Jx, not the rival's: the README's medians change
    (test_atlas_tables::test_a_tie_is_no_win_and_the_margin_is_relative_to_the_rival)"

- id: atlas-nonfinite-jx-a-case
  file: drillctl/sweep/atlas.py
  original: 'ok = summary[(summary["status"] == "ok") & np.isfinite(summary["Jx"].astype(float))]'
  mutant: 'ok = summary[summary["status"] == "ok"]'
  tests: [tests/sweep/test_atlas_tables.py]
  why: "a run without a finite Jx paired as a case: a lost comparison, a NaN margin
    (test_atlas_tables::test_a_run_without_a_finite_Jx_is_no_case)"

- id: atlas-stuck-not-stick-slip
  file: drillctl/sweep/atlas.py
  original: 'is_stuck = ~(ok["ssi"].astype(float) < STICK_SSI)'
  mutant: 'is_stuck = (ok["ssi"].astype(float) >= STICK_SSI)'
  tests: [tests/sweep/test_atlas_tables.py]
  why: "a run ending stuck (SSI NaN) not counted in the stick-slip rate
    (test_atlas_tables::test_a_stuck_bit_and_one_at_the_threshold_count_as_stick_slip_and_invalid_runs_not_at_all)"

- id: atlas-stick-threshold-exclusive
  file: drillctl/sweep/atlas.py
  original: 'is_stuck = ~(ok["ssi"].astype(float) < STICK_SSI)'
  mutant: 'is_stuck = ~(ok["ssi"].astype(float) <= STICK_SSI)'
  tests: [tests/sweep/test_atlas_tables.py]
  why: "SSI exactly at the threshold 0.5 not counted as stick-slip"

- id: atlas-invalid-is-a-run
  file: drillctl/sweep/atlas.py
  original: 'ran = summary[summary["status"] != "invalid"]'
  mutant: 'ran = summary'
  tests: [tests/sweep/test_atlas_tables.py]
  why: "a point the scenario refused (invalid) counted as a run in the failed rate's denominator"

- id: atlas-failed-over-ok-runs
  file: drillctl/sweep/atlas.py
  original: 'f, flo, fhi = wilson_interval(failed, len(g))'
  mutant: 'f, flo, fhi = wilson_interval(failed, len(ok))'
  tests: [tests/sweep/test_atlas_tables.py]
  why: "the failed share taken of the runs that ended ok"

- id: atlas-stick-slip-over-all-runs
  file: drillctl/sweep/atlas.py
  original: 's, slo, shi = wilson_interval(stuck, len(ok))'
  mutant: 's, slo, shi = wilson_interval(stuck, len(g))'
  tests: [tests/sweep/test_atlas_tables.py]
  why: "the stick-slip share taken of every run, failed ones included"

- id: atlas-matters-by-point-estimate
  file: drillctl/sweep/atlas.py
  original: 'table["matters"] = (table["n"] >= MIN_SAMPLES) & (table["p_holm"] < 1 - LEVEL)'
  mutant: 'table["matters"] = (table["n"] >= MIN_SAMPLES) & (table["S1"] > 0)'
  tests: [tests/sweep/test_sweep_stats.py::test_an_atlas_of_noise_names_no_driver_and_a_small_one_says_it_is_too_small]
  why: "a parameter said to matter by its point estimate (S1 > 0) where its test does not reject no
    dependence: noise names drivers
    (test_sweep_stats::test_an_atlas_of_noise_names_no_driver_and_a_small_one_says_it_is_too_small)"

- id: atlas-matters-above-min-samples
  file: drillctl/sweep/atlas.py
  original: 'table["matters"] = (table["n"] >= MIN_SAMPLES) & (table["p_holm"] < 1 - LEVEL)'
  mutant: 'table["matters"] = (table["n"] > MIN_SAMPLES) & (table["p_holm"] < 1 - LEVEL)'
  tests: [tests/sweep/test_sweep_stats.py::test_an_atlas_of_noise_names_no_driver_and_a_small_one_says_it_is_too_small]
  why: "the rule's edge moved: at exactly MIN_SAMPLES paired samples no parameter may matter, while the
    headline says there are enough (was atlas-matters-at-zero, an interval from 0 taken as above it: the
    test's p_holm < 5 % that replaced the interval has no such edge a cheap test reaches)
    (test_sweep_stats::test_an_atlas_of_noise_names_no_driver_and_a_small_one_says_it_is_too_small)"

- id: atlas-matters-any-outcome
  file: drillctl/sweep/atlas.py
  original: 's = sens[(sens["rival"] == rival) & (sens["outcome"] == "win") & sens["matters"].astype(bool)]'
  mutant: 's = sens[(sens["rival"] == rival) & sens["matters"].astype(bool)]'
  tests: [tests/sweep/test_atlas_tables.py::test_a_parameter_matters_only_when_its_test_says_so_and_bins_are_contrasted_only_when_full]
  why: "the index of the margin (rel) taken as the index of who wins
    (test_atlas_tables::test_a_parameter_matters_only_when_its_test_says_so_and_bins_are_contrasted_only_when_full)"

- id: stats-index-without-bias
  file: drillctl/analysis/stats.py
  original: "bias = (B - 1) / (n - 1)"
  mutant: "bias = 0.0"
  tests: [tests/sweep/test_atlas_tables.py]
  why: "the first-order index without its small-sample bias term: an irrelevant parameter scores ~0.09 at n = 100
    (test_atlas_tables::test_the_first_order_index_of_an_unrelated_parameter_is_zero_on_average)"

- id: stats-bootstrap-y-apart
  file: drillctl/analysis/stats.py
  original: "boot[r] = first_order_index(codes[i], y[i])"
  mutant: "boot[r] = first_order_index(codes, y[i])"
  tests: [tests/sweep/test_atlas_tables.py]
  why: "the bootstrap resamples y apart from its bins: the interval collapses onto 0
    (test_atlas_tables::test_the_bootstrap_resamples_x_and_y_together)"

- id: stats-bootstrap-narrow-interval
  file: drillctl/analysis/stats.py
  original: "half = float(norm.ppf(0.5 + level / 2)) * se"
  mutant: "half = float(norm.ppf(0.5 + (1 - level) / 2)) * se"
  tests: [tests/sweep/test_atlas_tables.py::test_the_bootstrap_resamples_x_and_y_together]
  why: "the normal interval's z at 1 − level for level: z_0.525 = 0.063, not z_0.975 = 1.96, 31 times
    too narrow (was stats-bootstrap-narrow-quantiles, the same confusion in the percentile interval the
    normal one replaced) (test_atlas_tables::test_the_bootstrap_resamples_x_and_y_together)"

- id: stats-t-n-dof
  file: drillctl/analysis/stats.py
  original: "t.ppf(0.5 + level / 2, n - 1)"
  mutant: "t.ppf(0.5 + level / 2, n)"
  tests: [tests/sweep/test_atlas_tables.py]
  why: "the t interval with n, not n − 1, degrees of freedom
    (test_atlas_tables::test_the_t_interval_has_n_minus_1_degrees_of_freedom)"

- id: stats-t-population-sd
  file: drillctl/analysis/stats.py
  original: "x.std(ddof=1)"
  mutant: "x.std()"
  tests: [tests/sweep/test_atlas_tables.py]
  why: "the t interval from the population standard deviation (ddof 0)"

- id: stats-wilson-centre
  file: drillctl/analysis/stats.py
  original: "centre = (p + z * z / (2 * n)) / (1 + z * z / n)"
  mutant: "centre = (p + z * z / n) / (1 + z * z / n)"
  tests: [tests/sweep/test_atlas_tables.py]
  why: "the Wilson interval's centre with z²/n for z²/(2n)"

- id: stats-bins-split-ties
  file: drillctl/analysis/stats.py
  original: "before = np.cumsum(counts) - counts"
  mutant: "before = np.arange(counts.size) * x.size // counts.size"
  tests: [tests/sweep/test_atlas_tables.py]
  why: "bins of equal numbers of distinct values, not of samples (a heavy tie unbalances them)"

- id: sampling-choice-by-rounding
  file: drillctl/sweep/sampling.py
  original: "return self.shown[min(int(self.u[i] * k), k - 1)]"
  mutant: "return self.shown[int(round(self.u[i] * (k - 1)))]"
  tests: [tests/sweep/test_atlas_tables.py]
  why: "u mapped onto k choices by rounding u (k − 1): the end choices drawn half as often
    (test_atlas_tables::test_a_fine_grid_of_u_picks_each_of_three_choices_a_third_of_the_time)"

- id: sampling-log-as-linear
  file: drillctl/sweep/sampling.py
  original: "elif param.scale == \"log\":"
  mutant: "elif param.scale == \"logarithmic\":"
  tests: [tests/sweep/test_atlas_tables.py]
  why: "scale: log ignored, the range mapped linearly
    (test_atlas_tables::test_a_range_maps_u_linearly_or_geometrically_rounded_to_12_digits)"

- id: sampling-lhs-unseeded
  file: drillctl/sweep/sampling.py
  original: "return qmc.LatinHypercube(d=d, rng=rng).random(n)"
  mutant: "return qmc.LatinHypercube(d=d).random(n)"
  tests: [tests/sweep/test_atlas_tables.py]
  why: "the Latin hypercube ignores the file's seed: other points on every run, a resumed sweep's points differ
    (test_atlas_tables::test_a_latin_hypercube_and_a_sobol_sample_are_their_seeds)"

- id: sampling-sobol-unseeded
  file: drillctl/sweep/sampling.py
  original: "qmc.Sobol(d=d, scramble=True, rng=rng)"
  mutant: "qmc.Sobol(d=d, scramble=True)"
  tests: [tests/sweep/test_atlas_tables.py]
  why: "the Sobol' scrambling ignores the file's seed"

# issue #41: the summary store and the summary-only sweep (tests/sweep/test_store_stream.py)
- id: store-failed-by-last-row
  file: drillctl/sweep/store.py
  original: 'failed = t["status"].isin(POINT_FAILED).groupby(t["point_id"], sort=False).any()'
  mutant: 'failed = t["status"].isin(POINT_FAILED).groupby(t["point_id"], sort=False).last()'
  tests: [tests/sweep/test_store_stream.py::test_the_journal_wins_over_the_parquet_and_a_point_in_both_is_read_once]
  why: "a point failed only when its last controller's run failed (--retry-failed skips it)
    (test_store_stream::test_the_journal_wins_over_the_parquet_and_a_point_in_both_is_read_once)"

- id: store-failed-all
  file: drillctl/sweep/store.py
  original: 'failed = t["status"].isin(POINT_FAILED).groupby(t["point_id"], sort=False).any()'
  mutant: 'failed = t["status"].isin(POINT_FAILED).groupby(t["point_id"], sort=False).all()'
  tests: [tests/sweep/test_store_stream.py::test_the_journal_wins_over_the_parquet_and_a_point_in_both_is_read_once]
  why: "a point failed only when every controller's run failed (was store-journal-failed-all: journal and
    parquet are now read into one table, and Store.recorded decides for both)
    (test_store_stream::test_the_journal_wins_over_the_parquet_and_a_point_in_both_is_read_once)"

- id: store-point-twice
  file: drillctl/sweep/store.py
  original: 'old = old[~old["point_id"].isin(last.keys())]'
  mutant: 'old = old'
  tests: [tests/sweep/test_store_stream.py::test_the_journal_wins_over_the_parquet_and_a_point_in_both_is_read_once]
  why: "a point in both summary.parquet and the journal appears twice in the table (old rows and new), and
    recorded() takes its first, compacted key: a stale result kept (this line now also holds the bug of
    the removed store-parquet-wins)
    (test_store_stream::test_the_journal_wins_over_the_parquet_and_a_point_in_both_is_read_once)"

- id: store-journal-first-entry
  file: drillctl/sweep/store.py
  original: 'last[pid] = (entry, why)'
  mutant: 'last.setdefault(pid, (entry, why))'
  tests: [tests/sweep/test_store_stream.py::test_the_journal_wins_over_the_parquet_and_a_point_in_both_is_read_once]
  why: "of a point journalled twice, the first (older) rows are kept
    (test_store_stream::test_the_journal_wins_over_the_parquet_and_a_point_in_both_is_read_once)"

- id: store-old-points-kept
  file: drillctl/sweep/store.py
  original: 'table = table[table["point_id"].isin(index_of.keys())]'
  mutant: 'table = table'
  tests: [tests/sweep/test_store_stream.py::test_compaction_keeps_this_sweeps_points_and_controllers_renumbered_in_one_column_order]
  why: "rows of a point the file no longer has kept by a complete run's compaction
    (test_store_stream::test_compaction_keeps_this_sweeps_points_and_controllers_renumbered_in_one_column_order)"

- id: store-old-controllers-kept
  file: drillctl/sweep/store.py
  original: 'table = table[table["controller"].isin(controllers)].reset_index(drop=True)'
  mutant: 'table = table.reset_index(drop=True)'
  tests: [tests/sweep/test_store_stream.py]
  why: "rows of a controller the file no longer runs kept by the compaction"

- id: store-csv-threshold
  file: drillctl/sweep/store.py
  original: 'if n_points <= CSV_MAX_POINTS:'
  mutant: 'if n_points < CSV_MAX_POINTS:'
  tests: [tests/sweep/test_store_stream.py]
  why: "no summary.csv for a sweep of exactly CSV_MAX_POINTS points"

- id: store-journal-not-emptied
  file: drillctl/sweep/store.py
  original: 'with atomic_path(out_dir / JOURNAL):'
  mutant: 'if False:'
  tests: [tests/sweep/test_store_stream.py::test_the_journal_wins_over_the_parquet_and_a_point_in_both_is_read_once]
  why: "the journal not emptied once its rows are in summary.parquet
    (test_store_stream::test_the_journal_wins_over_the_parquet_and_a_point_in_both_is_read_once)"

- id: stream-key-without-base
  file: drillctl/sweep/stream.py
  original: '{"base": study.base_data, "controllers": controllers,'
  mutant: '{"controllers": controllers,'
  tests: [tests/sweep/test_store_stream.py]
  why: "the store's key without the base scenario: a stale result after editing the base (survived all 1257
    tests; test_store_stream::test_the_store_key_depends_on_the_base_as_set_the_controllers_the_code_and_the_point)"

- id: stream-key-without-controllers
  file: drillctl/sweep/stream.py
  original: '{"base": study.base_data, "controllers": controllers,'
  mutant: '{"base": study.base_data,'
  tests: [tests/sweep/test_store_stream.py]
  why: "the store's key without the controllers the file runs"

- id: stream-key-without-code
  file: drillctl/sweep/stream.py
  original: '"code": code_fingerprint()}'
  mutant: '"code": ""}'
  tests: [tests/sweep/test_store_stream.py]
  why: "the store's key without the code: results of older code kept"

- id: stream-key-without-point
  file: drillctl/sweep/stream.py
  original: 'hashlib.sha256(f"{self.context}:{point_id}".encode())'
  mutant: 'hashlib.sha256(f"{self.context}".encode())'
  tests: [tests/sweep/test_store_stream.py]
  why: "every point of the sweep under one key"

- id: stream-done-ignores-key
  file: drillctl/sweep/stream.py
  original: 'return hit is not None and hit[0] == p.scenario_sha and not (retry_failed and hit[1])'
  mutant: 'return hit is not None and not (retry_failed and hit[1])'
  tests: [tests/sweep/test_store_stream.py]
  why: "a point recorded under another key skipped as done
    (test_store_stream::test_a_point_is_computed_again_after_its_base_is_edited_and_not_otherwise)"

- id: stream-retry-failed-ignored
  file: drillctl/sweep/stream.py
  original: 'return hit is not None and hit[0] == p.scenario_sha and not (retry_failed and hit[1])'
  mutant: 'return hit is not None and hit[0] == p.scenario_sha'
  tests: [tests/sweep/test_store_stream.py]
  why: "--retry-failed does not compute a failed point again"

- id: stream-interrupt-compacts-seen-only
  file: drillctl/sweep/stream.py
  original: 'reached_only=not complete)'
  mutant: 'reached_only=False)'
  tests: [tests/sweep/test_store_stream.py::test_an_interrupted_run_keeps_the_points_an_earlier_run_finished]
  why: "an interrupted run compacts with the points it saw only: the points an earlier run finished are dropped
    (test_store_stream::test_an_interrupted_run_keeps_the_points_an_earlier_run_finished)"

- id: stream-count-ignores-retry
  file: drillctl/sweep/stream.py
  original: "if sha == plan.key(pid) and not (retry_failed and failed)}"
  mutant: "if sha == plan.key(pid)}"
  tests: [tests/sweep/test_store_stream.py]
  why: "a dry run with --retry-failed counts the failed points as done, not as to run
    (test_store_stream::test_a_dry_run_counts_what_the_store_holds)"

- id: stream-count-failed-not-counted
  file: drillctl/sweep/stream.py
  original: "c.done, c.done_failed = len(done), sum(done.values())"
  mutant: "c.done, c.done_failed = len(done), 0"
  tests: [tests/sweep/test_store_stream.py]
  why: "a dry run does not say how many of the points done failed"

- id: stream-count-trusts-foreign-points
  file: drillctl/sweep/stream.py
  original: "return {pid: keyed[pid] for pid in (ok if c.foreign else ids)}"
  mutant: "return {pid: keyed[pid] for pid in ids}"
  tests: [tests/sweep/test_store_stream.py]
  why: "a dry run counts as done the store's points of another sample of the same base (issue #38 item 5:
    test_store_stream::test_a_dry_run_counts_what_the_store_holds, the seed-6 plan)"

- id: stream-count-checks-nothing-inside
  file: drillctl/sweep/stream.py
  original: "for p in inside_points(plan.study, plan.controllers, min(inside, plan.n_points), plan.study.sweep.seed):"
  mutant: "for p in inside_points(plan.study, plan.controllers, 0, plan.study.sweep.seed):"
  tests: [tests/sweep/test_atlas.py]
  why: "a dry run validates no point inside the box (test_atlas::test_a_dry_run_of_a_100000_point_atlas...)"

- id: decimate-drops-maxima
  file: drillctl/figures/common.py
  original: "keep = np.concatenate([starts, ends, order[starts], order[ends]])"
  mutant: "keep = np.concatenate([starts, ends, order[starts]])"
  tests: [tests/figures/test_figures.py]
  why: "decimation loses each pixel column's largest sample: a peak disappears from the figure (issue #38 item 4)"

- id: vouch-journal-ignored
  file: drillctl/sweep/atlas.py
  original: 'if (journal.exists() and journal.stat().st_size) or atlas.get("summary_sha256") != _sha256('
  mutant: 'if atlas.get("summary_sha256") != _sha256('
  tests: [tests/sweep/test_store_stream.py]
  why: "the README's headline vouched for while the journal holds rows the atlas was not written from
    (test_store_stream::test_the_readme_headline_is_vouched_for_only_while_every_point_is_this_files_and_codes)"

- id: vouch-summary-sha-ignored
  file: drillctl/sweep/atlas.py
  original: 'if (journal.exists() and journal.stat().st_size) or atlas.get("summary_sha256") != _sha256('
  mutant: 'if (journal.exists() and journal.stat().st_size) or False and _sha256('
  tests: [tests/sweep/test_store_stream.py]
  why: "the headline vouched for though summary.parquet is not the one the atlas was written from"

- id: vouch-points-present-only
  file: drillctl/sweep/atlas.py
  original: 'stale = sum(1 for p in plan.points() if plan.recorded.get(p.point_id, ("",))[0] != p.scenario_sha)'
  mutant: 'stale = sum(1 for p in plan.points() if p.point_id not in plan.recorded)'
  tests: [tests/sweep/test_store_stream.py]
  why: "every point present taken as computed for this file: a headline of the old base vouched for after the
    base is edited"

# issue #41: sensing (tests/sensing/test_sensors.py)
- id: sensors-quantise-before-noise
  file: drillctl/sensing/sensors.py
  original: "if k == 0 or self._no_lag:\n            self._lp = np.array(true, dtype=float)\n        else:                                   # lp + (s − lp) is not s in floating point: not for α = 1\n            self._lp = np.where(self._lag, self._lp + self.alpha * (true - self._lp), true)\n        v = self._lp + self.bias\n        if self._noisy:\n            draws = [rng.uniform(-1.0, 1.0) if uni else rng.standard_normal()\n                     for rng, uni in zip(self._rngs, self._uniform)]\n            v[self._noisy] += self._scale * np.array(draws)\n        q = self.q\n        v = np.where(q > 0, np.round(v / np.where(q > 0, q, 1.0)) * q, v)"
  mutant: "if k == 0 or self._no_lag:\n            self._lp = np.array(true, dtype=float)\n        else:                                   # lp + (s − lp) is not s in floating point: not for α = 1\n            self._lp = np.where(self._lag, self._lp + self.alpha * (true - self._lp), true)\n        v = self._lp + self.bias\n        q = self.q\n        v = np.where(q > 0, np.round(v / np.where(q > 0, q, 1.0)) * q, v)\n        if self._noisy:\n            draws = [rng.uniform(-1.0, 1.0) if uni else rng.standard_normal()\n                     for rng, uni in zip(self._rngs, self._uniform)]\n            v[self._noisy] += self._scale * np.array(draws)"
  tests: [tests/sensing/test_sensors.py::test_the_noise_comes_after_the_low_pass_and_before_the_quantisation,
          tests/sensing/test_sensors.py::test_the_whole_chain_against_a_loop_of_the_docstring]
  why: "the noise added after the quantisation, not before (the documented order; caught only end to end before: test_sensors::test_the_noise_comes_after_the_low_pass_and_before_the_quantisation)"

- id: sensors-bias-after-quantise
  file: drillctl/sensing/sensors.py
  original: "v = np.where(q > 0, np.round(v / np.where(q > 0, q, 1.0)) * q, v)"
  mutant: "v = np.where(q > 0, np.round((v - self.bias) / np.where(q > 0, q, 1.0)) * q + self.bias, v)"
  tests: [tests/sensing/test_sensors.py::test_the_bias_is_added_before_the_quantisation,
          tests/sensing/test_sensors.py::test_the_whole_chain_against_a_loop_of_the_docstring]
  why: "the bias added after the quantisation: readings off the grid by the bias
    (test_sensors::test_the_bias_is_added_before_the_quantisation)"

- id: sensors-noise-filtered
  file: drillctl/sensing/sensors.py
  original: "if k == 0 or self._no_lag:\n            self._lp = np.array(true, dtype=float)\n        else:                                   # lp + (s − lp) is not s in floating point: not for α = 1\n            self._lp = np.where(self._lag, self._lp + self.alpha * (true - self._lp), true)\n        v = self._lp + self.bias\n        if self._noisy:\n            draws = [rng.uniform(-1.0, 1.0) if uni else rng.standard_normal()\n                     for rng, uni in zip(self._rngs, self._uniform)]\n            v[self._noisy] += self._scale * np.array(draws)\n        q = self.q\n        v = np.where(q > 0, np.round(v / np.where(q > 0, q, 1.0)) * q, v)"
  mutant: "if self._noisy:\n            draws = [rng.uniform(-1.0, 1.0) if uni else rng.standard_normal()\n                     for rng, uni in zip(self._rngs, self._uniform)]\n            true = np.array(true, dtype=float)\n            true[self._noisy] += self._scale * np.array(draws)\n        if k == 0 or self._no_lag:\n            self._lp = np.array(true, dtype=float)\n        else:                                   # lp + (s − lp) is not s in floating point: not for α = 1\n            self._lp = np.where(self._lag, self._lp + self.alpha * (true - self._lp), true)\n        v = self._lp + self.bias\n        q = self.q\n        v = np.where(q > 0, np.round(v / np.where(q > 0, q, 1.0)) * q, v)"
  tests: [tests/sensing/test_sensors.py::test_the_noise_comes_after_the_low_pass_and_before_the_quantisation]
  why: "the noise added before the low-pass, so filtered by it (the documented order: after)"

- id: sensors-full-state-without-current
  file: drillctl/sensing/sensors.py
  original: "return len(set(self.states_measured)) == 2 * n_bodies + 1 and not self.tob"
  mutant: "return len(set(self.states_measured)) >= 2 * n_bodies and not self.tob"
  tests: [tests/sensing/test_sensors.py::test_every_angle_and_speed_without_the_current_is_not_the_full_state]
  why: "every angle and speed but no current counted as the full state: no estimator, every controller fails
    (8 outputs against 9 states)"

- id: sensors-current-variance-unscaled
  file: drillctl/sensing/sensors.py
  original: 'g ** 2 if s == "current" else 1.0'
  mutant: 'g if s == "current" else 1.0'
  tests: [tests/sensing/test_sensors.py::test_the_current_sensors_variance_is_in_state_units]
  why: "the current's noise variance scaled by K_e, not K_e², into N² m²"

- id: sensors-variance-without-quantisation
  file: drillctl/sensing/sensors.py
  original: "return self.variance + self.resolution ** 2 / 12.0"
  mutant: "return self.variance"
  tests: [tests/sensing/test_sensors.py::test_the_current_sensors_variance_is_in_state_units]
  why: "the estimator not told of the quantisation's q²/12"

# issue #41: the distributed string (tests/plant/test_distributed.py)
- id: distributed-step-at-the-bound
  file: drillctl/plant/distributed.py
  original: "if not 0 < dt < limit:"
  mutant: "if not 0 < dt <= limit:"
  tests: [tests/plant/test_distributed.py::test_the_step_at_either_stability_bound_itself_is_refused]
  why: "dt = 2 / omega_max accepted: symplectic Euler is marginal there (a mode grows linearly)"

- id: distributed-motor-step-at-the-bound
  file: drillctl/plant/distributed.py
  original: "if not dt < motor:"
  mutant: "if not dt <= motor:"
  tests: [tests/plant/test_distributed.py::test_the_step_at_either_stability_bound_itself_is_refused]
  why: "dt = 2 I_top R / K_e² accepted for a DC motor's explicit back-emf"

- id: distributed-motor-bound-without-the-cell
  file: drillctl/plant/distributed.py
  original: 'motor = drive.stable_step(string.chain()["inertia"][0])'
  mutant: 'motor = drive.stable_step(string.top_inertia)'
  tests: [tests/plant/test_distributed.py::test_the_step_at_either_stability_bound_itself_is_refused]
  why: "the motor's bound from the top drive's inertia alone, not its node's (with half the first cell):
    steps the scheme takes stably refused"

- id: distributed-vertical-beyond-the-survey
  file: drillctl/plant/distributed.py
  original: "np.deg2rad(np.interp(x, self.md, self.degrees))"
  mutant: "np.deg2rad(np.interp(x, self.md, self.degrees, right=0.0))"
  tests: [tests/plant/test_distributed.py::test_the_side_friction_is_taken_at_each_cells_middle_and_held_beyond_the_last_station]
  why: "the inclination not held beyond the last survey station (vertical there: no side friction)"

- id: distributed-side-friction-at-the-node
  file: drillctl/plant/distributed.py
  original: "theta = self.side.inclination.at(mid)"
  mutant: "theta = self.side.inclination.at(depth[:-1])"
  tests: [tests/plant/test_distributed.py::test_the_side_friction_is_taken_at_each_cells_middle_and_held_beyond_the_last_station]
  why: "a cell's inclination taken at its top node, not its middle"

- id: distributed-side-friction-diameter
  file: drillctl/plant/distributed.py
  original: "s.rho * s.area * s.od / 2.0"
  mutant: "s.rho * s.area * s.od"
  tests: [tests/plant/test_distributed.py::test_the_side_friction_is_taken_at_each_cells_middle_and_held_beyond_the_last_station]
  why: "the side friction's lever the outer diameter, not the radius r_o"

# issue #41: base: inheritance (tests/scenario/test_scenario_base.py)
- id: inherit-by-position
  file: drillctl/scenario/inherit.py
  original: "i = index.get(name) if name is not None else None"
  mutant: "i = child.index(item) if child.index(item) < len(base) else None"
  tests: [tests/scenario/test_scenario_base.py::test_controllers_are_merged_by_name_whatever_their_order]
  why: "controllers merged by position, not by name: a child listing them in another order updates the wrong ones
    (test_scenario_base::test_controllers_are_merged_by_name_whatever_their_order)"

- id: inherit-no-kind-fallback
  file: drillctl/scenario/inherit.py
  original: '_NAMED_LISTS = {"controllers": "kind"}'
  mutant: '_NAMED_LISTS = {"controllers": None}'
  tests: [tests/scenario/test_scenario_base.py::test_controllers_are_merged_by_name_whatever_their_order]
  why: "a controller without a name not named by its kind: the whole list replaced"

- id: inherit-other-kind-merged
  file: drillctl/scenario/inherit.py
  original: 'elif isinstance(item, dict) and "kind" in item and item["kind"] != out[i].get("kind"):'
  mutant: 'elif False:'
  tests: [tests/scenario/test_scenario_base.py::test_controllers_are_merged_by_name_whatever_their_order]
  why: "an entry of another kind merged into the base's, keeping keys of the old kind"

- id: inherit-mapping-replaced
  file: drillctl/scenario/inherit.py
  original: "out[k] = _merge(base[k], v, k) if k in base else copy.deepcopy(v)"
  mutant: "out[k] = copy.deepcopy(v)"
  tests: [tests/scenario/test_scenario_base.py::test_controllers_are_merged_by_name_whatever_their_order]
  why: "a mapping replaced, not merged key by key"

- id: inherit-paper-inherited
  file: drillctl/scenario/inherit.py
  original: "kept = {k: v for k, v in base.items() if k not in NOT_INHERITED}"
  mutant: "kept = dict(base)"
  tests: [tests/scenario/test_scenario_base.py::test_controllers_are_merged_by_name_whatever_their_order]
  why: "paper: inherited by a variation"

- id: inherit-base-changed
  file: drillctl/scenario/inherit.py
  original: "out = copy.deepcopy(base)\n        for k, v in child.items():"
  mutant: "out = base\n        for k, v in child.items():"
  tests: [tests/scenario/test_scenario_base.py::test_controllers_are_merged_by_name_whatever_their_order]
  why: "the merge writes into the base's mapping (a base read once and shared is changed)"

# issue #41: digests (tests/io/test_digest.py)
- id: digest-first-chunk-only
  file: drillctl/io/digest.py
  original: "while chunk := fh.read(_CHUNK):"
  mutant: "if chunk := fh.read(_CHUNK):"
  tests: [tests/io/test_digest.py]
  why: "only the first MiB of a file hashed: damage past it unseen
    (test_digest::test_a_flipped_byte_past_the_first_mib_changes_the_digest)"

- id: digest-cache-ignores-mtime
  file: drillctl/io/digest.py
  original: "return _sha256_of(os.path.abspath(path), st.st_size, st.st_mtime_ns, st.st_ino)"
  mutant: "return _sha256_of(os.path.abspath(path), st.st_size, 0, st.st_ino)"
  tests: [tests/io/test_digest.py]
  why: "the remembered digest keyed without the mtime: a same-size edit in place served the stale digest
    (test_digest::test_a_same_size_edit_is_not_served_the_remembered_digest)"

- id: digest-cache-ignores-inode
  file: drillctl/io/digest.py
  original: "return _sha256_of(os.path.abspath(path), st.st_size, st.st_mtime_ns, st.st_ino)"
  mutant: "return _sha256_of(os.path.abspath(path), st.st_size, st.st_mtime_ns, 0)"
  tests: [tests/io/test_digest.py]
  why: "the remembered digest keyed without the inode: a file renamed over it with the same size and mtime
    served the stale digest"

- id: digest-seal-includes-run-json
  file: drillctl/io/digest.py
  original: 'names = [p.name for p in folder.iterdir() if p.is_file() and p.name != "run.json"]'
  mutant: 'names = [p.name for p in folder.iterdir() if p.is_file()]'
  tests: [tests/io/test_digest.py]
  why: "run.json's own digest sealed into it: a run is damaged the moment it is sealed"

- id: digest-mismatch-first-file-only
  file: drillctl/io/digest.py
  original: "for name, sha in sorted(recorded.items()):"
  mutant: "for name, sha in sorted(recorded.items())[:1]:"
  tests: [tests/io/test_digest.py]
  why: "only the first recorded file checked: damage to another unseen"

# issue #41: isolation's time limits (tests/controllers/test_isolated_limits.py)
- id: isolated-constructor-unlimited
  file: drillctl/controllers/isolated.py
  original: "limit = min(self.step_timeout, self.run_timeout - self.used)"
  mutant: 'limit = min(self.step_timeout, self.run_timeout - self.used) if msg[0] != "construct" else START_TIMEOUT'
  tests: [tests/controllers/test_isolated_limits.py]
  why: "the step limit not applied to the constructor: a class that hangs while it is built holds the run
    (test_isolated_limits::test_the_step_limit_applies_to_the_constructor)"

- id: isolated-run-limit-per-call
  file: drillctl/controllers/isolated.py
  original: "self.used += time.monotonic() - t0"
  mutant: "self.used = time.monotonic() - t0"
  tests: [tests/controllers/test_isolated_limits.py]
  why: "the run limit applied to each call, not to all calls of the run together
    (test_isolated_limits::test_the_run_limit_counts_every_call_of_a_run_and_starts_again_at_reset)"

- id: isolated-run-limit-not-reset
  file: drillctl/controllers/isolated.py
  original: "self._child.used, self._k = 0.0, 0"
  mutant: "self._k = 0"
  tests: [tests/controllers/test_isolated_limits.py]
  why: "the run limit counted over every run of the process, not from each reset"

# issue #41: a sweep's replicate and paired statistics (tests/sweep/test_sweep_stats.py)
- id: paired-tie-is-a-win
  file: drillctl/sweep/stats.py
  original: "rate, rlo, rhi = wilson_interval(int((d < 0).sum()), d.size)"
  mutant: "rate, rlo, rhi = wilson_interval(int((d <= 0).sum()), d.size)"
  tests: [tests/sweep/test_sweep_stats.py::test_paired_differences_and_win_rates_by_hand]
  why: "a replicate where a and b tie counted as a win of a (identical controllers would win every time)"

- id: paired-difference-reversed
  file: drillctl/sweep/stats.py
  original: "d = (wide[a] - wide[b]).dropna().to_numpy(dtype=float)"
  mutant: "d = (wide[b] - wide[a]).dropna().to_numpy(dtype=float)"
  tests: [tests/sweep/test_sweep_stats.py::test_paired_differences_and_win_rates_by_hand]
  why: "the paired difference Jx_b − Jx_a: its mean's sign and a's win rate flipped"

- id: stats-nonfinite-jx-kept
  file: drillctl/sweep/stats.py
  original: 'return summary[(summary["status"] == "ok") & np.isfinite(summary["Jx"].astype(float))]'
  mutant: 'return summary[summary["status"] == "ok"]'
  tests: [tests/sweep/test_sweep_stats.py::test_replicate_statistics_by_hand]
  why: "a run ok without a finite Jx counted as a replicate (a NaN mean)"

- id: replicate-population-sd
  file: drillctl/sweep/stats.py
  original: "float(x.std(ddof=1)) if x.size > 1 else math.nan"
  mutant: "float(x.std()) if x.size > 1 else math.nan"
  tests: [tests/sweep/test_sweep_stats.py::test_replicate_statistics_by_hand]
  why: "the replicates' sd with ddof 0"

# issue #41: the state estimator (tests/sensing/test_sensors.py's filter-form test, against python-control's dlqe)
- id: estimator-f-of-now
  file: drillctl/control/estimator.py
  original: "pred = self.A @ self.z + self.B * self.u_prev + self.D @ self.f_prev"
  mutant: "pred = self.A @ self.z + self.B * self.u_prev + self.D @ np.asarray(f, dtype=float).reshape(-1)"
  tests: [tests/sensing/test_sensors.py::test_the_estimator_gain_is_dlqe_in_filter_form]
  why: "the prediction from f_k, not f_{k−1}"

- id: estimator-prior-zero
  file: drillctl/control/estimator.py
  original: "pred, self.started = self.prior, True"
  mutant: "pred, self.started = np.zeros_like(self.prior), True"
  tests: [tests/sensing/test_sensors.py::test_the_estimator_gain_is_dlqe_in_filter_form]
  why: "the first prediction 0, not the at-rest prior −x_d(0)"

- id: estimator-predictor-gain
  file: drillctl/control/estimator.py
  original: "return Sigma @ C.T @ np.linalg.inv(Rw + C @ Sigma @ C.T), Sigma"
  mutant: "return A @ Sigma @ C.T @ np.linalg.inv(Rw + C @ Sigma @ C.T), Sigma"
  tests: [tests/sensing/test_sensors.py::test_the_estimator_gain_is_dlqe_in_filter_form]
  why: "the predictor-form gain A L used in the filter form"

- id: sampling-sobol-too-short
  file: drillctl/sweep/sampling.py
  original: "m = max(0, math.ceil(math.log2(n)))"
  mutant: "m = max(0, math.floor(math.log2(n)))"
  tests: [tests/sweep/test_atlas_tables.py]
  why: "the Sobol' sequence drawn to 2^floor(log2 n) points: fewer than n samples
    (test_atlas_tables::test_a_sobol_sample_of_n_points_is_the_first_n_of_its_power_of_2)"

# issue #41, build item 2: the modules added or rewritten since this list was first written
# (git log --diff-filter=A after fc3c2eb, or rewritten since: core metrics, plant, simulate; io
# frames, traces; sweep engines, plan, point; scenario yamlfile, overrides, field_plant; figures)
- id: metrics-ssi-no-factor-2
  file: drillctl/analysis/metrics.py
  original: "return float((w.max() - w.min()) / (2.0 * w.mean()))"
  mutant: "return float((w.max() - w.min()) / w.mean())"
  tests: [tests/analysis/test_engineer_metrics.py]
  why: "the stick-slip severity without its factor 2: a full stick-slip scores 2, not 1"

- id: metrics-stuck-signed
  file: drillctl/analysis/metrics.py
  original: "stuck = np.abs(_bit_speed(trace, n_bodies)[:-1]) < threshold"
  mutant: "stuck = _bit_speed(trace, n_bodies)[:-1] < threshold"
  tests: [tests/analysis/test_engineer_metrics.py]
  why: "a bit turning backwards (negative speed) counted as stuck
    (test_engineer_metrics::test_a_bit_turning_backwards_is_not_stuck)"

- id: metrics-converged-angles-only
  file: drillctl/analysis/metrics.py
  original: "block = trace.eps[sl, : 2 * n_bodies]"
  mutant: "block = trace.eps[sl, :n_bodies]"
  tests: [tests/analysis/test_engineer_metrics.py, tests/io/test_io.py::test_converged_on_synthetic_traces]
  why: "convergence judged on the angle errors only: a velocity oscillation passes
    (test_io::test_converged_on_synthetic_traces)"

- id: metrics-current-of-a-torque-drive
  file: drillctl/analysis/metrics.py
  original: "if plant.drive_lag == 0 else float(\"nan\")"
  mutant: "if plant.drive_lag >= 0 else float(\"nan\")"
  tests: [tests/analysis/test_engineer_metrics.py]
  why: "a torque drive (no motor current) reports a peak current T_D / K_e
    (test_engineer_metrics::test_a_torque_drive_reports_no_motor_current)"

- id: plant-torque-drive-command-sign
  file: drillctl/plant/chain.py
  original: "B[2 * n, 0] = 1.0 / self.drive_lag"
  mutant: "B[2 * n, 0] = -1.0 / self.drive_lag"
  tests: [tests/plant/test_plant.py]
  why: "the torque drive follows −u: Ṫ_D = (−u − T_D) / lag
    (test_plant::test_a_torque_drive_follows_its_command_with_its_lag)"

- id: plant-torque-drive-lag-as-rate
  file: drillctl/plant/chain.py
  original: "A[2 * n, 2 * n] = -1.0 / self.drive_lag"
  mutant: "A[2 * n, 2 * n] = -1.0 * self.drive_lag"
  tests: [tests/plant/test_plant.py]
  why: "the lag [s] used as a rate [1/s]: the drive's pole at −lag, not −1/lag
    (test_plant::test_a_torque_drive_follows_its_command_with_its_lag)"

- id: plant-friction-body-past-the-chain
  file: drillctl/plant/chain.py
  original: "if not 0 <= b < n_bodies:"
  mutant: "if not 0 <= b <= n_bodies:"
  tests: [tests/plant/test_plant.py]
  why: "a friction on body n (one past the last) accepted"

- id: plant-ss-inputs-swapped
  file: drillctl/plant/chain.py
  original: "B=np.hstack([B, D])"
  mutant: "B=np.hstack([D, B])"
  tests: [tests/plant/test_plant.py, tests/plant/test_state_space.py]
  why: "the state-space model's input columns in the wrong order (T_F first, u second)"

- id: sim-torque-drive-work-of-an-angle
  file: drillctl/sim/simulate.py
  original: "self.Eu += abs(u * self._x[self.plant.n_bodies]) * self.problem.Ts"
  mutant: "self.Eu += abs(u * self._x[self.plant.n_bodies - 1]) * self.problem.Ts"
  tests: [tests/plant/test_integrator.py, tests/sim/test_fastloop.py]
  why: "a torque drive's work from the last angle, not the top drive's speed φ̇_0 (index n)"

- id: sim-noise-drawn-at-T
  file: drillctl/sim/simulate.py
  original: "if self.k < self.K else np.zeros(self.m)"
  mutant: "if self.k <= self.K else np.zeros(self.m)"
  tests: [tests/plant/test_integrator.py, tests/sim/test_fastloop.py]
  why: "friction noise added at the last sample T, which has no interval after it"

- id: sim-clip-one-sided
  file: drillctl/plant/laws.py
  original: "if -u_max > u:"
  mutant: "if False:"
  tests: [tests/plant/test_integrator.py, tests/sim/test_fastloop.py]
  why: "the voltage clipped at +u_max only: −1e4 V applied as such
    (test_integrator::test_the_loop_clips_the_voltage_both_ways)"

- id: sim-predraw-one-short
  file: drillctl/sim/simulate.py
  original: "block[1:self.K] = self.problem.noise.draw(self._rng, self.m, self.K - 1)"
  mutant: "block[1:self.K - 1] = self.problem.noise.draw(self._rng, self.m, self.K - 2)"
  tests: [tests/plant/test_integrator.py, tests/sim/test_fastloop.py]
  why: "the pre-drawn noise of the compiled path stops one interval early (the last one noise-free)"

- id: frames-n-bodies-rounded-up
  file: drillctl/io/frames.py
  original: "return (nx - 1) // 2"
  mutant: "return (nx + 1) // 2"
  tests: [tests/io/test_io.py]
  why: "n = (2n + 1 + 1) / 2: one body too many, so the state labels do not fit
    (test_io::test_the_frame_names_each_column_by_its_body_label_and_index)"

- id: frames-mode-of-the-first-friction
  file: drillctl/io/frames.py
  original: "cols[f\"mode_{tag}\"], units[f\"mode_{tag}\"] = modes[:, j], \"1\""
  mutant: "cols[f\"mode_{tag}\"], units[f\"mode_{tag}\"] = modes[:, 0], \"1\""
  tests: [tests/io/test_io.py]
  why: "every friction's mode column holds the first friction's modes
    (test_io::test_the_frame_names_each_column_by_its_body_label_and_index)"

- id: frames-diagnostic-columns-from-1
  file: drillctl/io/frames.py
  original: "col = key + \"\".join(f\"_{i}\" for i in idx)"
  mutant: "col = key + \"\".join(f\"_{i + 1}\" for i in idx)"
  tests: [tests/io/test_io.py]
  why: "diagnostic columns named from 1 (as the file's ar_lag scale): ar_theta_1_2 is then column 0, lag 1
    (test_io::test_the_frame_names_each_column_by_its_body_label_and_index)"

- id: traces-ar-lag-from-0
  file: drillctl/io/traces.py
  original: "scales[dim] = np.arange(1, size + 1, dtype=np.int64)"
  mutant: "scales[dim] = np.arange(size, dtype=np.int64)"
  tests: [tests/io/test_io.py]
  why: "the ar_lag scale from 0: θ_j of (37) is labelled j − 1"

- id: traces-load-drops-modes
  file: drillctl/io/traces.py
  original: "modes=d.get(\"mode\"),"
  mutant: "modes=None,"
  tests: [tests/io/test_io.py]
  why: "load_traces loses the friction modes the file holds
    (test_io::test_the_friction_modes_are_read_back)"

- id: traces-state-label-read-as-a-diagnostic
  file: drillctl/io/traces.py
  original: "if k not in _CORE and k != \"state_label\" and not h5py.h5ds.is_scale(grp[k].id)}"
  mutant: "if k not in _CORE and not h5py.h5ds.is_scale(grp[k].id)}"
  tests: [tests/io/test_io.py]
  why: "the state_label coordinate loaded into the trace's info as if a controller diagnostic"

- id: engines-jobs-zero-accepted
  file: drillctl/sweep/engines.py
  original: "if jobs is not None and jobs < 1:"
  mutant: "if jobs is not None and jobs < 0:"
  tests: [tests/sweep/test_sweep.py]
  why: "--jobs 0 accepted
    (test_sweep::test_engine_options_need_a_job_and_leftovers_go_from_every_point_folder)"

- id: engines-finished-points-lost
  file: drillctl/sweep/engines.py
  original: "lost = [t for t in running.values() if not (point_dir(Path(out_dir), t.point_id) / \"point.json\").exists()]"
  mutant: "lost = [t for t in running.values() if (point_dir(Path(out_dir), t.point_id) / \"point.json\").exists()]"
  tests: [tests/sweep/test_sweep.py]
  why: "when a worker dies, the points written to the end reported failed and the half-done ones kept
    (test_sweep::test_when_a_worker_dies_the_points_not_written_are_reported_and_the_rest_computed_here)"

- id: engines-leftovers-top-only
  file: drillctl/sweep/engines.py
  original: "for tmp in [*out.glob(\".*.tmp\"), *out.glob(\"points/*/.*.tmp\")]:"
  mutant: "for tmp in [*out.glob(\".*.tmp\")]:"
  tests: [tests/sweep/test_sweep.py]
  why: "a killed worker's temporary files in the point folders left behind
    (test_sweep::test_engine_options_need_a_job_and_leftovers_go_from_every_point_folder)"

- id: plan-retry-failed-inverted
  file: drillctl/sweep/plan.py
  original: "skip = self.done - (self.done_failed if retry_failed else frozenset())"
  mutant: "skip = self.done - (frozenset() if retry_failed else self.done_failed)"
  tests: [tests/sweep/test_sweep.py]
  why: "--retry-failed the wrong way round: failed points rerun without it, kept with it"

- id: plan-failed-means-error-only
  file: drillctl/sweep/plan.py
  original: "if meta.get(\"status\") != \"ok\":"
  mutant: "if meta.get(\"status\") == \"error\":"
  tests: [tests/sweep/test_sweep.py]
  why: "a diverged or non-finite point not counted as failed (--retry-failed skips it)"

- id: plan-corners-at-the-last-grid-value
  file: drillctl/sweep/plan.py
  original: "first = {a.name: a.points()[0] for a in spec.grid}"
  mutant: "first = {a.name: a.points()[-1] for a in spec.grid}"
  tests: [tests/sweep/test_sweep.py]
  why: "the sample's corners checked at the grid axes' last values, not their first
    (test_sweep::test_the_corners_of_a_sample_hold_the_grid_at_its_first_value_and_failed_points_are_rerun_on_request)"

- id: plan-seed-without-free-values
  file: drillctl/sweep/plan.py
  original: "seed = point_seed(spec.seed, {\"fixed\": study.fixed, \"overrides\": overrides, \"free\": free})"
  mutant: "seed = point_seed(spec.seed, {\"fixed\": study.fixed, \"overrides\": overrides})"
  tests: [tests/sweep/test_sweep.py]
  why: "points that differ only in a value without a path (a repetition axis) share one noise seed"

- id: point-status-of-the-last-bad-run
  file: drillctl/sweep/point.py
  original: "return bad[0] if bad else (\"ok\", \"\")"
  mutant: "return bad[-1] if bad else (\"ok\", \"\")"
  tests: [tests/sweep/test_sweep_point.py]
  why: "the point's status from its last failed run, not its first
    (test_sweep_point::test_a_points_status_is_its_first_failed_run_and_each_row_the_first_line_of_its_message)"

- id: point-message-last-line
  file: drillctl/sweep/point.py
  original: "row[\"message\"] = msg.splitlines()[0] if msg else \"\""
  mutant: "row[\"message\"] = msg.splitlines()[-1] if msg else \"\""
  tests: [tests/sweep/test_sweep_point.py]
  why: "a row's message the last line of the run's message (a traceback's tail), not the first
    (test_sweep_point::test_a_points_status_is_its_first_failed_run_and_each_row_the_first_line_of_its_message)"

- id: point-runs-every-controller
  file: drillctl/sweep/point.py
  original: "for ctrl in scn.build_controllers() if ctrl.name in task.controllers}"
  mutant: "for ctrl in scn.build_controllers()}"
  tests: [tests/sweep/test_sweep_point.py]
  why: "the sweep's controllers: list ignored, every controller of the base run
    (test_sweep_point::test_a_point_runs_only_the_sweeps_controllers)"

- id: yaml-utf32le-bom-read-as-utf16
  file: drillctl/scenario/yamlfile.py
  original: "(b\"\\xff\\xfe\\x00\\x00\", \"utf-32-le\"), "
  mutant: ""
  tests: [tests/scenario/test_yaml_streams.py]
  why: "the UTF-32LE byte-order mark not tried before UTF-16LE's, which it begins with"

- id: yaml-utf16be-without-bom
  file: drillctl/scenario/yamlfile.py
  original: "if len(head) >= 2 and head[0] == 0:"
  mutant: "if len(head) >= 2 and head[1] == 0:"
  tests: [tests/scenario/test_yaml_streams.py]
  why: "a UTF-16BE file without a byte-order mark (NUL first) read as UTF-16LE"

- id: yaml-duplicate-key-line-from-0
  file: drillctl/scenario/yamlfile.py
  original: "(first on line {seen[key] + 1})"
  mutant: "(first on line {seen[key]})"
  tests: [tests/scenario/test_yaml_streams.py, tests/scenario/test_scenario.py]
  why: "a duplicate key's first line counted from 0 (the mark's line, not the editor's)
    (test_scenario::test_a_duplicate_key_names_the_line_of_its_first_use)"

- id: yaml-octal-not-read
  file: drillctl/scenario/yamlfile.py
  original: "int(text, 0) if text.startswith((\"0o\", \"0x\")) else int(text)"
  mutant: "int(text, 0) if text.startswith(\"0x\") else int(text)"
  tests: [tests/scenario/test_scenario.py]
  why: "0o10 (YAML 1.2 octal) not read as 8"

- id: overrides-split-at-the-last-equals
  file: drillctl/scenario/overrides.py
  original: "path, raw = item.split(\"=\", 1)"
  mutant: "path, raw = item.rsplit(\"=\", 1)"
  tests: [tests/scenario/test_scenario.py]
  why: "--set key=a=b split at the last '=': the path takes part of the value
    (test_scenario::test_override_edges_are_read_as_written)"

- id: overrides-index-one-past-the-end
  file: drillctl/scenario/overrides.py
  original: "return i if i < len(node) else None"
  mutant: "return i if i <= len(node) else None"
  tests: [tests/scenario/test_scenario.py]
  why: "a list index equal to the length taken as an item: an IndexError, not the ScenarioError naming the key
    (test_scenario::test_override_edges_are_read_as_written)"

- id: overrides-add-controller-renamed
  file: drillctl/scenario/overrides.py
  original: "if isinstance(entry.get(\"kind\"), str) and \"name\" not in entry:"
  mutant: "if isinstance(entry.get(\"kind\"), str):"
  tests: [tests/scenario/test_scenario.py]
  why: "--add-controller '{kind: pi_speed, name: pi}' renamed pi_speed: the given name lost
    (test_scenario::test_override_edges_are_read_as_written)"

- id: overrides-canonical-keeps-names
  file: drillctl/scenario/overrides.py
  original: "keys[depth] = str(idx)"
  mutant: "keys[depth] = key"
  tests: [tests/scenario/test_scenario.py]
  why: "controllers.adaptive.n and controllers.0.n not the same canonical path
    (test_scenario::test_override_edges_are_read_as_written)"

- id: field-plant-bodies-are-elements
  file: drillctl/scenario/field_plant.py
  original: "return self.model_elements + 1"
  mutant: "return self.model_elements"
  tests: [tests/plant/test_distributed.py]
  why: "the design model's bodies counted as its elements (one too few)
    (test_distributed::test_the_field_plants_design_model_has_its_elements_plus_one_bodies_and_the_drive_as_given)"

- id: field-plant-unused-settings-swapped
  file: drillctl/scenario/field_plant.py
  original: "unused = {\"torque\": (\"R_DC\", \"L\", \"K_e\"), \"dc_motor\": (\"lag\",)}[self.kind]"
  mutant: "unused = {\"torque\": (\"lag\",), \"dc_motor\": (\"R_DC\", \"L\", \"K_e\")}[self.kind]"
  tests: [tests/plant/test_distributed.py]
  why: "a drive's own settings refused and the other kind's accepted"

- id: field-plant-motor-ratio-10
  file: drillctl/scenario/field_plant.py
  original: "if motor < 0.01 * wave:"
  mutant: "if motor < 0.1 * wave:"
  tests: [tests/plant/test_distributed.py]
  why: "a DC motor refused when its stable step is 10 times below the string's, not 100
    (test_distributed::test_a_dc_motor_is_refused_only_when_its_step_is_over_100_times_below_the_strings)"

- id: field-plant-dc-motor-R-L-swapped
  file: drillctl/scenario/field_plant.py
  original: "Drive.dc_motor(R=self.R_DC, L=self.L, K_e=self.K_e, u_max=self.u_max)"
  mutant: "Drive.dc_motor(R=self.L, L=self.R_DC, K_e=self.K_e, u_max=self.u_max)"
  tests: [tests/plant/test_distributed.py]
  why: "the DC motor's resistance and inductance swapped
    (test_distributed::test_the_field_plants_design_model_has_its_elements_plus_one_bodies_and_the_drive_as_given)"

- id: figures-win-count-transposed
  file: drillctl/figures/atlas.py
  original: "np.add.at(count, (codes_y, codes_x), 1.0)"
  mutant: "np.add.at(count, (codes_x, codes_y), 1.0)"
  tests: [tests/sweep/test_atlas.py::test_the_win_map_rate_is_each_cells_wins_over_its_samples,
          tests/sweep/test_atlas.py::test_an_atlas_runs_resumes_and_writes_its_tables_from_its_summary]
  why: "the samples per cell counted with x and y swapped: the win rate of a cell over another's count"

- id: figures-win-rate-over-all-samples
  file: drillctl/figures/atlas.py
  original: "wins / np.maximum(count, 1.0)"
  mutant: "wins / np.maximum(count.sum(), 1.0)"
  tests: [tests/sweep/test_atlas.py::test_the_win_map_rate_is_each_cells_wins_over_its_samples,
          tests/sweep/test_atlas.py::test_an_atlas_runs_resumes_and_writes_its_tables_from_its_summary]
  why: "the win rate of a cell over every sample, not the cell's
    (test_atlas::test_the_win_map_rate_is_each_cells_wins_over_its_samples)"

- id: figures-sem-over-n-minus-1
  file: drillctl/figures/sweep.py
  original: "\"sem\": sd / np.sqrt(max(len(vals), 1))"
  mutant: "\"sem\": sd / np.sqrt(max(len(vals) - 1, 1))"
  tests: [tests/sweep/test_sweep.py]
  why: "the standard error of the mean over sqrt(n − 1), not sqrt(n)
    (test_sweep::test_a_sweep_line_is_the_mean_of_the_ok_rows_with_their_standard_error)"

- id: figures-mean-includes-failed
  file: drillctl/figures/sweep.py
  original: "vals = ok.loc[ok[spec.x] == x, spec.y].astype(float)"
  mutant: "vals = sub.loc[sub[spec.x] == x, spec.y].astype(float)"
  tests: [tests/sweep/test_sweep.py]
  why: "the failed rows averaged into a sweep plot's line
    (test_sweep::test_a_sweep_line_is_the_mean_of_the_ok_rows_with_their_standard_error)"

# ---- the RGD bit-rock law (issue #37) -------------------------------------------------------
- id: bitrock-wrong-sector
  file: drillctl/plant/bitrock_step.py
  original: "self.sector = 2.0 * math.pi / self.law.n_blades"
  mutant: "self.sector = 2.0 * math.pi / (self.law.n_blades + 1)"
  tests: [tests/plant/test_bitrock.py]
  why: "the delay over 2 pi/(n+1) of rotation, not 2 pi/n (test_delay_is_one_blade_pass_at_steady_rotation)"

- id: bitrock-nearest-history
  file: drillctl/plant/bitrock_step.py
  original: "return (state.prof_U[i] + frac * (state.prof_U[j] - state.prof_U[i]),"
  mutant: "return (state.prof_U[i],"
  tests: [tests/plant/test_bitrock.py]
  why: "the profile read at the cell below instead of interpolated (test_steady_drilling_is_an_exact_equilibrium)"

- id: bitrock-cutting-torque-factor
  file: drillctl/plant/bitrock.py
  original: "return self.zeta * self.a * self.epsilon * d, 0.5 * self.a * self.a * self.epsilon * d"
  mutant: "return self.zeta * self.a * self.epsilon * d, self.a * self.a * self.epsilon * d"
  tests: [tests/plant/test_bitrock.py]
  why: "T_c = a^2 eps d, not a^2 eps d / 2 (test_steady_state_follows_the_closed_forms)"

- id: bitrock-no-torsional-hold
  file: drillctl/plant/bitrock_step.py
  original: "return min(max(T_rest, -T_f), T_cut + T_f)"
  mutant: "return T_cut + T_f"
  tests: [tests/plant/test_bitrock.py]
  why: "the law's torque on a bit at rest, which turns it backwards (test_zero_cutting_coefficient_is_the_contact_friction)"

- id: bitrock-no-axial-hold
  file: drillctl/plant/bitrock_step.py
  original: "W_f = min(max(M * V / h + F, 0.0), self.law.contact[0])"
  mutant: "W_f = self.law.contact[0]"
  tests: [tests/plant/test_bitrock.py]
  why: "the contact force always full, so it lifts a bit at rest (test_the_rock_holds_a_bit_that_neither_turns_nor_cuts_through)"

- id: bitrock-air-surface
  file: drillctl/plant/bitrock_step.py
  original: "state.prof_U[i] = max(U_a + s * (state.U - U_a), ahead)"
  mutant: "state.prof_U[i] = U_a + s * (state.U - U_a)"
  tests: [tests/plant/test_bitrock.py]
  why: "a bit in the air records its height as the rock (test_a_bit_in_the_air_leaves_the_rock_as_it_was)"

- id: bitrock-backwards-full-chip
  file: drillctl/plant/bitrock_step.py
  original: "            theta = phi + self.sector * math.floor((phi_max - phi) / self.sector)"
  mutant: "            theta = phi - self.sector"
  tests: [tests/plant/test_bitrock.py]
  why: "a bit turned back reads the chip of the blade ahead (test_a_bit_turned_back_rides_on_its_own_cut)"

- id: bitrock-held-bit-loses-chip
  file: drillctl/plant/bitrock_step.py
  original: "if phi >= phi_max - self.bit.cell:"
  mutant: "if phi >= phi_max:"
  tests: [tests/plant/test_bitrock.py]
  why: "a held bit whose angle creeps by rounding loses its cut and sinks
    (test_a_bit_held_by_the_rock_while_the_string_winds_up_keeps_its_cut)"

- id: bitrock-no-stability-check
  file: drillctl/plant/bitrock.py
  original: "        if self.dt * wa > STABILITY_MARGIN:"
  mutant: "        if False:"
  tests: [tests/plant/test_bitrock.py]
  why: "a step beyond dt omega_a <= 1 accepted (test_the_scheme_refuses_a_step_beyond_its_stability_condition)"

- id: bitrock-no-damping
  file: drillctl/plant/bitrock_step.py
  original: "V_new = (V + h * (F - W_f) / M) / (1.0 + h * self.bit.damping / M)"
  mutant: "V_new = (V + h * (F - W_f) / M)"
  tests: [tests/plant/test_bitrock.py]
  why: "the axial damping dropped (test_steady_drilling_is_an_exact_equilibrium, the damped case)"

- id: bitrock-linear-delay-term-sign
  file: drillctl/studies/bitrock_stability.py
  original: "c[i_phi] = -coupling * law.n_blades * s.V / omega"
  mutant: "c[i_phi] = coupling * law.n_blades * s.V / omega"
  tests: [tests/studies/test_bitrock_stability.py]
  why: "the delay's own variation with the wrong sign (a bit that speeds up cutting deeper): the
    full scheme's U - Vt no longer follows the DDE
    (test_bitrock_stability::test_the_scheme_follows_the_linearisation_and_its_delay_term)"

- id: bitrock-linear-generator-drops-delay
  file: drillctl/studies/bitrock_stability.py
  original: "M[:d, nodes * d:] = dde.A1"
  mutant: "M[:d, nodes * d:] = 0.0 * dde.A1"
  tests: [tests/studies/test_bitrock_stability.py]
  why: "the collocated generator without its delayed term: the Lambert-W branches are not found
    (test_bitrock_stability::test_roots_of_a_scalar_delay_equation_are_its_lambert_w_branches)"

- id: bitrock-linear-pi-integrator-sign
  file: drillctl/studies/bitrock_stability.py
  original: "return np.zeros((1, 1)), B, Kx, np.array([-g * ki])"
  mutant: "return np.zeros((1, 1)), B, Kx, np.array([g * ki])"
  tests: [tests/studies/test_bitrock_stability.py]
  why: "the PI's integral fed back with the wrong sign; the rig's PI barely integrates, so only the
    pure-integral case sees it
    (test_bitrock_stability::test_continuous_controller_forms_follow_the_sampled_controllers)"

# ---- issue #34: the laws' compiled steps and records, the truth of a problem ----------------

- id: lqg-predicts-with-u-d
  file: drillctl/control/steps.py
  original: "pred = np.dot(A, x_hat) + b * floats[U_PREV]"
  mutant: "pred = np.dot(A, x_hat) + b * u_d"
  tests: [tests/controllers/test_controllers.py::test_lqg_filter_step_by_hand]
  why: "the LQG's prediction p = A x̂ + B u with the operating-point input u_d for the u^ε applied
    last (test_controllers::test_lqg_filter_step_by_hand)"

- id: lqr-step-sign
  file: drillctl/control/steps.py
  original: "return u_d - np.dot(k_x, eps)"
  mutant: "return u_d + np.dot(k_x, eps)"
  tests: [tests/controllers/test_controllers.py::test_lqg_filter_step_by_hand]
  why: "u = u_d + K ε for u_d − K ε (28), the feedback of every LQR-type law reversed
    (test_controllers::test_lqg_filter_step_by_hand)"

- id: adaptive-due-one-late
  file: drillctl/control/steps.py
  original: "if ints[COUNT] >= ints[N_MIN]:"
  mutant: "if ints[COUNT] > ints[N_MIN]:"
  tests: [tests/controllers/test_controllers.py::test_adaptive_step_equals_augmented_lqr]
  why: "the AR term first at l = N_min + 1, one sample late (Algorithm 1: l ≥ N_min)
    (test_controllers::test_adaptive_step_equals_augmented_lqr)"

- id: hold-warmup-sign
  file: drillctl/control/steps.py
  original: "u_eps -= np.dot(beta_sum, f)"
  mutant: "u_eps += np.dot(beta_sum, f)"
  tests: [tests/controllers/test_controllers.py::test_warmup_open_loop_and_hold]
  why: "the hold warm-up adds the held disturbance's forecast term instead of subtracting it
    (test_controllers::test_warmup_open_loop_and_hold)"

- id: adaptive-fits-the-whole-window
  file: drillctl/control/steps.py
  original: "l = min(ints[COUNT], ints[WINDOW])"
  mutant: "l = ints[WINDOW]"
  tests: [tests/controllers/test_controllers.py::test_adaptive_step_equals_augmented_lqr]
  why: "the fit on all N values of the window while fewer than N were seen (the zeros it starts
    with fitted too) (test_controllers::test_adaptive_step_equals_augmented_lqr)"

- id: law-step-wrong-limit
  file: drillctl/control/steps.py
  original: "return saturate(u, floats[U_MAX])"
  mutant: "return saturate(u, floats[COND_MAX])"
  tests: [tests/sim/test_fastloop.py::test_a_refined_string_and_a_torque_drive_take_the_compiled_path]
  why: "the compiled loop's law saturated to ±cond_max (0 for the LQG: u = 0) for ±u_max
    (test_fastloop::test_a_refined_string_and_a_torque_drive_take_the_compiled_path)"

- id: record-count-on-warmup
  file: drillctl/control/record.py
  original: "CODE, AR_ORDER, WINDOW, N_MIN, WARMUP, COUNT = range(6)"
  mutant: "CODE, AR_ORDER, WINDOW, N_MIN, WARMUP, COUNT = 0, 1, 2, 3, 4, 4"
  tests: [tests/controllers/test_controllers.py::test_warmup_lqr_equals_finite_horizon_lqr]
  why: "the count's index one low, on the warm-up code: counting turns the lqr warm-up into
    open_loop after one sample (test_controllers::test_warmup_lqr_equals_finite_horizon_lqr)"

- id: record-u-prev-on-flag
  file: drillctl/control/record.py
  original: "U_MAX, COND_MAX, RHO_MAX, U_PREV, HAS_X_HAT = range(5)"
  mutant: "U_MAX, COND_MAX, RHO_MAX, U_PREV, HAS_X_HAT = 0, 1, 2, 4, 4"
  tests: [tests/controllers/test_controllers.py::test_lqg_filter_step_by_hand]
  why: "u_prev's index one high, on the x̂ flag: the LQG predicts with u^ε = 1 V always
    (test_controllers::test_lqg_filter_step_by_hand)"

- id: record-window-and-n-min-swapped
  file: drillctl/control/record.py
  original: "ints = np.array([code, n, N, N_min, warmup, 0], dtype=np.int64)"
  mutant: "ints = np.array([code, n, N_min, N, warmup, 0], dtype=np.int64)"
  tests: [tests/controllers/test_controllers.py::test_adaptive_step_equals_augmented_lqr]
  why: "the record built with N and N_min in each other's slots
    (test_controllers::test_adaptive_step_equals_augmented_lqr)"

- id: truth-refined-as-lumped
  file: drillctl/scenario/models.py
  original: "return Refined(self.elements, self.reading, self.interior_q) if self.kind == \"refined_chain\" else Lumped()"
  mutant: "return Lumped()"
  tests: [tests/sim/test_truth.py]
  why: "a refined problem's truth named Lumped; the two classes behave alike, so only the type
    tells (test_truth::test_a_refined_problem_puts_the_bits_friction_on_the_last_node)"

- id: truth-refined-measure-dropped
  file: drillctl/sim/truth.py
  original: "r.node_of_body.__getitem__), r.Q, r.measure)"
  mutant: "r.node_of_body.__getitem__), r.Q, None)"
  tests: [tests/sim/test_truth.py]
  why: "the refined chain measured as if it were the model: its whole state for the model's
    (test_truth::test_a_refined_problem_puts_the_bits_friction_on_the_last_node)"

- id: truth-field-compiled
  file: drillctl/sim/truth.py
  original: "string: \"FieldString\"\n    compiled = False"
  mutant: "string: \"FieldString\"\n    compiled = True"
  tests: [tests/sim/test_truth.py]
  why: "the field string offered to the compiled loop, which integrates only the chain
    (test_truth::test_a_field_problem_integrates_the_string_and_measures_the_model_at_its_nodes)"

- id: truth-bit-rock-records-no-bit
  file: drillctl/sim/truth.py
  original: "compiled = False\n    records_bit = True"
  mutant: "compiled = False\n    records_bit = False"
  tests: [tests/sim/test_truth.py]
  why: "a bit-rock run's trace without its ROP, WOB, TOB, depth of cut and delay
    (test_truth::test_a_bit_rock_problem_drills_with_its_own_integrator_and_records_the_bit)"

- id: lqg-estimate-before-a-step
  file: drillctl/controllers/lqg.py
  original: "return law.x_hat.copy() if law.floats[HAS_X_HAT] else None"
  mutant: "return law.x_hat.copy()"
  tests: [tests/controllers/test_controllers.py::test_lqg_estimate_is_none_before_a_step_then_a_copy_of_the_step_s_x_hat]
  why: "estimate() gives the zeros of a fresh record for the x̂ no step has made
    (test_controllers::test_lqg_estimate_is_none_before_a_step_then_a_copy_of_the_step_s_x_hat)"

- id: lqg-estimate-live
  file: drillctl/controllers/lqg.py
  original: "return law.x_hat.copy() if law.floats[HAS_X_HAT] else None"
  mutant: "return law.x_hat if law.floats[HAS_X_HAT] else None"
  tests: [tests/controllers/test_controllers.py::test_lqg_estimate_is_none_before_a_step_then_a_copy_of_the_step_s_x_hat]
  why: "estimate() hands out the record's own x̂, which the next step overwrites
    (test_controllers::test_lqg_estimate_is_none_before_a_step_then_a_copy_of_the_step_s_x_hat)"

- id: adaptive-info-live
  file: drillctl/controllers/adaptive.py
  original: "\"ar_theta\": law.theta.copy()"
  mutant: "\"ar_theta\": law.theta"
  tests: [tests/controllers/test_controllers.py::test_adaptive_info_is_a_copy_of_the_last_fit]
  why: "info() hands out the record's own θ, which the next sample's fit overwrites
    (test_controllers::test_adaptive_info_is_a_copy_of_the_last_fit)"

- id: fastloop-steps-a-copy-of-x-hat
  file: drillctl/sim/fastloop.py
  original: "law.pred0, law.x_hat, law.pi"
  mutant: "law.pred0, law.x_hat.copy(), law.pi"
  tests: [tests/sim/test_fastloop.py::test_the_controller_ends_in_the_same_state]
  why: "the compiled loop steps a copy of the LQG's x̂: the controller's record is not where the loop
    left it (test_fastloop::test_the_controller_ends_in_the_same_state, which compares the whole record)"

- id: lqg-keeps-the-unsaturated-u
  file: drillctl/control/steps.py
  original: "floats[U_PREV] = u - u_d"
  mutant: "floats[U_PREV] = lqr_step(x_hat, u_d, k_x) - u_d"
  tests: [tests/controllers/test_controllers.py::test_lqg_filter_step_by_hand]
  why: "the LQG predicts with the u^ε it asked for, not the saturated one the drive applied
    (test_controllers::test_lqg_filter_step_by_hand[1.0-8])"

- id: design-without-the-field-string
  file: drillctl/sim/simulate.py
  original: "outputs=outputs, field=problem.truth.string)"
  mutant: "outputs=outputs, field=None)"
  tests: [tests/sim/test_truth.py]
  why: "a field run's controllers designed without the string they are tuned for
    (test_truth::test_a_field_problem_integrates_the_string_and_measures_the_model_at_its_nodes)"

- id: start-ignored
  file: drillctl/sim/simulate.py
  original: "x0 = np.zeros(self.plant.n_states) if at_rest else stage.ref.at(0.0)"
  mutant: "x0 = np.zeros(self.plant.n_states)"
  tests: [tests/sim/test_start.py]
  why: "every run from rest whatever problem.start says
    (test_start::test_a_run_started_at_the_operating_point_stays_there)"

- id: start-bit-axially-at-rest
  file: drillctl/sim/truth.py
  original: "V0=0.0 if at_rest else integ.steady.V)"
  mutant: "V0=0.0)"
  tests: [tests/sim/test_start.py]
  why: "a bit started at the operating point turning but not advancing: not steady drilling
    (test_start::test_a_bit_started_drilling_steadily_above_c_star_drills_at_the_closed_form)"

- id: refined-from-a-fixed-q
  file: drillctl/sim/truth.py
  original: "r = refine(problem.plant, self.elements, self.reading, problem.Q, self.interior_q)"
  mutant: "r = refine(problem.plant, self.elements, self.reading, np.eye(problem.Q.shape[0]), self.interior_q)"
  tests: [tests/sim/test_truth.py]
  why: "the refined chain's Jx weight not the problem's Q (a replace(Q=...) that does not reach it)
    (test_truth::test_a_changed_q_or_bit_reaches_what_is_integrated)"

- id: estimator-prior-always-at-rest
  file: drillctl/sim/simulate.py
  original: "return -x_d0 if problem.start == \"rest\" else np.zeros_like(x_d0)"
  mutant: "return -x_d0"
  tests: [tests/sim/test_start.py]
  why: "a run started at the operating point whose estimator believes the rig is at rest
    (test_start::test_an_estimator_started_at_the_operating_point_knows_it)"
