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
  file: drillctl/core/lqr.py
  original: "S = max(1, int(round(horizon / Ts)))"
  mutant: "S = max(1, int(horizon / Ts))"
  tests: [tests/test_lqr.py]
  why: "int(T/Ts) for round(T/Ts): 1.15 s / 5 ms is 229.99999999999997 -> 229 steps, not 230
    (test_lqr::test_horizon_steps_is_the_nearest_whole_number_of_samples)"

- id: horizon-ceil
  file: drillctl/core/lqr.py
  original: "S = max(1, int(round(horizon / Ts)))"
  mutant: "S = max(1, int(np.ceil(horizon / Ts)))"
  tests: [tests/test_lqr.py]
  why: "rounding up: 230.4 samples -> 231"

- id: horizon-zero-steps
  file: drillctl/core/lqr.py
  original: "S = max(1, int(round(horizon / Ts)))"
  mutant: "S = max(0, int(round(horizon / Ts)))"
  tests: [tests/test_lqr.py]
  why: "a horizon shorter than half a sample gives S = 0 instead of one step"

- id: kernel-refuses-square-H
  file: drillctl/core/kernels.py
  original: "if m < order:           # fewer equations than weights"
  mutant: "if m <= order:          # fewer equations than weights"
  tests: [tests/test_fast_paths.py::test_ar_fit_on_a_square_H_kernel_and_fit_ar_agree,
          tests/test_fast_paths.py::test_ar_fit_kernel_equals_fit_ar,
          tests/test_fast_paths.py::test_ar_fit_kernel_edge_cases]
  why: "the compiled AR fit rejects N - n == n (a square H) that fit_ar accepts
    (test_fast_paths::test_ar_fit_on_a_square_H_kernel_and_fit_ar_agree)"

- id: fit-ar-refuses-square-H
  file: drillctl/core/ar.py
  original: "rank_deficient = H.shape[0] < order or"
  mutant: "rank_deficient = H.shape[0] <= order or"
  tests: [tests/test_ar.py]
  why: "fit_ar rejects a square H (test_ar::test_a_square_H_is_determined_and_accepted)"

- id: fit-ar-accepts-underdetermined
  file: drillctl/core/ar.py
  original: "rank_deficient = H.shape[0] < order or"
  mutant: "rank_deficient = H.shape[0] < order - 1 or"
  tests: [tests/test_ar.py]
  why: "fewer equations than weights taken as determined"

- id: rho-slack-sign
  file: drillctl/core/ar.py
  original: "if rho > rho_max * (1.0 + RHO_TOL) or"
  mutant: "if rho > rho_max * (1.0 - RHO_TOL) or"
  tests: [tests/test_ar.py, tests/test_fast_paths.py::test_pure_sinusoids_at_the_default_guard]
  why: "the stability guard's slack the wrong way: a pure sinusoid (|roots| = 1) refused at rho_max = 1"

- id: coulomb-law-warned
  file: drillctl/scenario/models.py
  original: "elif st.T_B < st.T_C:"
  mutant: "elif st.T_B <= st.T_C:"
  tests: [tests/test_scenario.py]
  why: "the 'T_B below T_C' warning also for T_B == T_C, a pure Coulomb law
    (test_scenario::test_a_pure_coulomb_law_is_not_warned_about)"

- id: yaml-signed-leading-zero
  file: drillctl/scenario/yamlfile.py
  original: 're.compile(r"^[-+]?0[0-9]+$")'
  mutant: 're.compile(r"^0[0-9]+$")'
  tests: [tests/test_scenario.py]
  why: "-010 read as -10, +010 as 10
    (test_scenario::test_a_signed_number_with_a_leading_zero_is_refused_with_its_key_path)"

- id: yaml-leading-zero-first-chars
  file: drillctl/scenario/yamlfile.py
  original: 'list("-+0"))'
  mutant: 'list("0"))'
  tests: [tests/test_scenario.py]
  why: "the resolver is not tried for a scalar starting with a sign: -010 read as -10"

- id: yaml-leading-zero-key-path
  file: drillctl/scenario/yamlfile.py
  original: 'problem = f"{key}: {problem}"'
  mutant: "pass"
  tests: [tests/test_scenario.py]
  why: "the refusal no longer names the key path"

- id: criterion-le-as-lt
  file: drillctl/paper/criteria.py
  original: "ast.LtE: operator.le"
  mutant: "ast.LtE: operator.lt"
  tests: [tests/test_reproduce.py::test_each_comparison_of_a_criterion_at_its_threshold,
          tests/test_reproduce.py::test_a_claims_criterion_is_data_and_only_arithmetic]
  why: "a claim's `<=` evaluated as `<`: a verdict flips at its threshold
    (test_reproduce::test_each_comparison_of_a_criterion_at_its_threshold)"

- id: criterion-ge-as-gt
  file: drillctl/paper/criteria.py
  original: "ast.GtE: operator.ge"
  mutant: "ast.GtE: operator.gt"
  tests: [tests/test_reproduce.py::test_each_comparison_of_a_criterion_at_its_threshold,
          tests/test_reproduce.py::test_a_claims_criterion_is_data_and_only_arithmetic]
  why: "a claim's `>=` evaluated as `>`"

- id: criterion-and-or
  file: drillctl/paper/criteria.py
  original: "return all(vals) if isinstance(node.op, ast.And) else any(vals)"
  mutant: "return any(vals) if isinstance(node.op, ast.And) else all(vals)"
  tests: [tests/test_reproduce.py::test_each_comparison_of_a_criterion_at_its_threshold,
          tests/test_reproduce.py::test_a_claims_criterion_is_data_and_only_arithmetic,
          tests/test_reproduce.py::test_and_needs_both_sides_or_one]
  why: "`and` and `or` swapped (survived the suite: test_reproduce::test_and_needs_both_sides_or_one)"

- id: seed-bound
  file: drillctl/scenario/models.py
  original: "MAX_SEED = 2**63 - 1"
  mutant: "MAX_SEED = 2**64 - 1"
  tests: [tests/test_scenario.py]
  why: "a seed an int64 cannot store accepted
    (test_scenario::test_the_seed_bound_is_the_largest_64_bit_signed_integer)"

- id: seed-bound-off-by-one
  file: drillctl/scenario/models.py
  original: "MAX_SEED = 2**63 - 1"
  mutant: "MAX_SEED = 2**63 - 2"
  tests: [tests/test_scenario.py]
  why: "the largest int64 seed refused"

- id: deviation-sign
  file: drillctl/paper/claims.py
  original: "values[k] / p - 1 if p else math.nan"
  mutant: "1 - values[k] / p if p else math.nan"
  tests: [tests/test_reproduce.py::test_the_deviation_is_measured_relative_to_the_paper]
  why: "paper-vs-measured deviation with its sign flipped
    (test_reproduce::test_the_deviation_is_measured_relative_to_the_paper)"

- id: deviation-inverted
  file: drillctl/paper/claims.py
  original: "values[k] / p - 1 if p else math.nan"
  mutant: "p / values[k] - 1 if p else math.nan"
  tests: [tests/test_reproduce.py::test_the_deviation_is_measured_relative_to_the_paper]
  why: "the deviation relative to the measured value, not the paper's"

- id: noise-seed-not-passed
  file: drillctl/scenario/models.py
  original: "self.noise.seed),"
  mutant: "_NOISE.seed),"
  tests: [tests/test_scenario.py]
  why: "the scenario's noise seed not passed to the Problem (the default seed used)
    (test_scenario::test_the_noise_of_the_file_is_the_noise_of_the_problem)"

- id: friction-viscous-sign
  file: drillctl/core/friction.py
  original: "MAX_EXP_ARG))) + self.f_T * omega"
  mutant: "MAX_EXP_ARG))) - self.f_T * omega"
  tests: [tests/test_friction.py]
  why: "the viscous term of (1) with the wrong sign"

- id: friction-stick-slope-direction
  file: drillctl/core/friction.py
  original: "return self.slip_branch(self.phi_c, 1) / self.phi_c"
  mutant: "return self.slip_branch(self.phi_c, -1) / self.phi_c"
  tests: [tests/test_friction.py]
  why: "the sticking band's slope from the negative branch: the law jumps at +phi_c"

- id: riccati-sign
  file: drillctl/core/lqr.py
  original: "Pi = Q + A.T @ Pn @ A - A.T @ Pn @ B @ Ki"
  mutant: "Pi = Q + A.T @ Pn @ A + A.T @ Pn @ B @ Ki"
  tests: [tests/test_lqr.py]
  why: "the Riccati recursion (30) with the feedback term's sign flipped"

- id: riccati-one-step-short
  file: drillctl/core/lqr.py
  original: "for i in range(S - 1, -1, -1):"
  mutant: "for i in range(S - 1, 0, -1):"
  tests: [tests/test_lqr.py]
  why: "the backward recursion stops one step early: K[0] never computed"

- id: check-window-n-min
  file: drillctl/controllers/adaptive.py
  original: "if not n < N_min <= N:"
  mutant: "if not n <= N_min <= N:"
  tests: [tests/test_scenario.py, tests/test_controllers.py]
  why: "N_min = n accepted (the AR fit needs more than n values)"
