# Bad inputs for drillctl: each case is one thing wrong with a scenario, a sweep file or the
# command line, and what drillctl must answer (tests/scenario/test_bad_inputs.py runs them all).
#
# Keys of a case:
#   id        short unique slug (the pytest id)
#   what      what is wrong, in one line
#   command   run | validate | sweep (sweep runs with --dry-run unless dry_run: false;
#             run gets --no-progress --no-plots)
#   scenario  YAML text written to case.yaml and passed to the command, or
#   sweep     YAML text written to sweep.yaml; its base.yaml is the `base` text if given, else a
#             copy of scenarios/single_friction.yaml, or
#   raw_hex   the bytes of case.yaml, hex-encoded (binary, UTF-16, latin-1 files)
#   base      (sweep cases) the text of base.yaml
#   args      extra CLI arguments; {tmp} is the test's temporary folder (also the cwd). An
#             argument ending in .yaml replaces the input file on the command line.
#   setup     actions before the run: {touch: path}, {mkdir: path}, {mkdir_readonly: path}
#             (mode 0555), paths relative to {tmp}
#   skip_if_root  skip when the test runs as root (root writes into a mode-0555 folder anyway;
#             out-sysfs covers that case for root)
#   exit      expected exit code (2: bad input)
#   message   fragments that must all appear in stdout + stderr (case-insensitive): the key
#             path of the field at fault where there is one, and a word of the problem
#   must_not  fragments that must not appear ("Traceback" always)
#   absent    paths ({tmp} expanded) that must not exist afterwards
#
# Text macro: {{repeat N X}} in a scenario/sweep/base text is replaced by X repeated N times
# (for the 50 000 brackets, the 2 MB file and the 200 000-character description).
# The scenario texts are scenarios/single_friction.yaml without its comments and without the
# plant's motor constants (their defaults are the same Table 1 values).

# ---- schema: unknown keys, one at every level of a scenario
- id: unknown-key-top
  what: "a top-level key the schema does not have (typo of Ts)"
  command: validate
  exit: 2
  message: ["Tss", "unknown key"]
  scenario: |
    name: single_friction
    description: "Paper 4.1: Table 2 friction on body 3, adaptive LQR vs LQG, T = 8 s"
    duration: 8.0
    omega_d: 10.0
    Ts: 0.005
    Tss: 0.005
    plant:
      kind: lumped_chain
      inertias: [5.56e-2, 0.1, 0.1, 1.2114]
      stiffness: [200.0, 200.0, 200.0]
      damping: [1.0, 1.0, 1.0]
    friction:
      - body: 3
        stages:
          - {t_start: 0.0, kind: stribeck, T_C: 60.0, T_B: 190.0, c_v: 0.05, f_T: 0.001, phi_c: 1.0e-4}
    noise: {variance: 0.0, distribution: uniform, seed: 0}
    cost: {R: 1.0e-4}
    integrator: {kind: hybrid_exponential, substeps: 5}
    controllers:
      - {name: adaptive, kind: adaptive, n: 3, N: 220, N_min: 40, horizon: 1.5}
      - {name: lqg, kind: lqg, V: 1.0, W: 5.5, reading: printed}
    paper:
      adaptive: {Jx: 91.73, Eu: 88000}
      lqg: {Jx: 105.5, Eu: 83000}
- id: unknown-key-plant
  what: "plant.masses is not a plant field"
  command: validate
  exit: 2
  message: ["plant.masses", "unknown key"]
  scenario: |
    name: single_friction
    description: "Paper 4.1: Table 2 friction on body 3, adaptive LQR vs LQG, T = 8 s"
    duration: 8.0
    omega_d: 10.0
    Ts: 0.005
    plant:
      kind: lumped_chain
      inertias: [5.56e-2, 0.1, 0.1, 1.2114]
      stiffness: [200.0, 200.0, 200.0]
      damping: [1.0, 1.0, 1.0]
      masses: [1.0]
    friction:
      - body: 3
        stages:
          - {t_start: 0.0, kind: stribeck, T_C: 60.0, T_B: 190.0, c_v: 0.05, f_T: 0.001, phi_c: 1.0e-4}
    noise: {variance: 0.0, distribution: uniform, seed: 0}
    cost: {R: 1.0e-4}
    integrator: {kind: hybrid_exponential, substeps: 5}
    controllers:
      - {name: adaptive, kind: adaptive, n: 3, N: 220, N_min: 40, horizon: 1.5}
      - {name: lqg, kind: lqg, V: 1.0, W: 5.5, reading: printed}
    paper:
      adaptive: {Jx: 91.73, Eu: 88000}
      lqg: {Jx: 105.5, Eu: 83000}
- id: unknown-key-friction
  what: "friction.0.bodies (for body) is not a field"
  command: validate
  exit: 2
  message: ["friction.0.bodies", "unknown key"]
  scenario: |
    name: single_friction
    description: "Paper 4.1: Table 2 friction on body 3, adaptive LQR vs LQG, T = 8 s"
    duration: 8.0
    omega_d: 10.0
    Ts: 0.005
    plant:
      kind: lumped_chain
      inertias: [5.56e-2, 0.1, 0.1, 1.2114]
      stiffness: [200.0, 200.0, 200.0]
      damping: [1.0, 1.0, 1.0]
    friction:
      - body: 3
        bodies: [3]
        stages:
          - {t_start: 0.0, kind: stribeck, T_C: 60.0, T_B: 190.0, c_v: 0.05, f_T: 0.001, phi_c: 1.0e-4}
    noise: {variance: 0.0, distribution: uniform, seed: 0}
    cost: {R: 1.0e-4}
    integrator: {kind: hybrid_exponential, substeps: 5}
    controllers:
      - {name: adaptive, kind: adaptive, n: 3, N: 220, N_min: 40, horizon: 1.5}
      - {name: lqg, kind: lqg, V: 1.0, W: 5.5, reading: printed}
    paper:
      adaptive: {Jx: 91.73, Eu: 88000}
      lqg: {Jx: 105.5, Eu: 83000}
- id: unknown-key-stage
  what: "a stage with T_S (no such parameter)"
  command: validate
  exit: 2
  message: ["friction.0.stages.0.T_S", "unknown key"]
  scenario: |
    name: single_friction
    description: "Paper 4.1: Table 2 friction on body 3, adaptive LQR vs LQG, T = 8 s"
    duration: 8.0
    omega_d: 10.0
    Ts: 0.005
    plant:
      kind: lumped_chain
      inertias: [5.56e-2, 0.1, 0.1, 1.2114]
      stiffness: [200.0, 200.0, 200.0]
      damping: [1.0, 1.0, 1.0]
    friction:
      - body: 3
        stages:
          - {t_start: 0.0, kind: stribeck, T_C: 60.0, T_B: 190.0, c_v: 0.05, f_T: 0.001, phi_c: 1.0e-4, T_S: 1.0}
    noise: {variance: 0.0, distribution: uniform, seed: 0}
    cost: {R: 1.0e-4}
    integrator: {kind: hybrid_exponential, substeps: 5}
    controllers:
      - {name: adaptive, kind: adaptive, n: 3, N: 220, N_min: 40, horizon: 1.5}
      - {name: lqg, kind: lqg, V: 1.0, W: 5.5, reading: printed}
    paper:
      adaptive: {Jx: 91.73, Eu: 88000}
      lqg: {Jx: 105.5, Eu: 83000}
- id: unknown-key-noise
  what: "noise.seeed (typo)"
  command: validate
  exit: 2
  message: ["noise.seeed", "unknown key"]
  scenario: |
    name: single_friction
    description: "Paper 4.1: Table 2 friction on body 3, adaptive LQR vs LQG, T = 8 s"
    duration: 8.0
    omega_d: 10.0
    Ts: 0.005
    plant:
      kind: lumped_chain
      inertias: [5.56e-2, 0.1, 0.1, 1.2114]
      stiffness: [200.0, 200.0, 200.0]
      damping: [1.0, 1.0, 1.0]
    friction:
      - body: 3
        stages:
          - {t_start: 0.0, kind: stribeck, T_C: 60.0, T_B: 190.0, c_v: 0.05, f_T: 0.001, phi_c: 1.0e-4}
    noise: {variance: 0.0, distribution: uniform, seeed: 0}
    cost: {R: 1.0e-4}
    integrator: {kind: hybrid_exponential, substeps: 5}
    controllers:
      - {name: adaptive, kind: adaptive, n: 3, N: 220, N_min: 40, horizon: 1.5}
      - {name: lqg, kind: lqg, V: 1.0, W: 5.5, reading: printed}
    paper:
      adaptive: {Jx: 91.73, Eu: 88000}
      lqg: {Jx: 105.5, Eu: 83000}
- id: unknown-key-cost
  what: "cost.Q (the field is Q_diag)"
  command: validate
  exit: 2
  message: ["cost.Q", "unknown key"]
  scenario: |
    name: single_friction
    description: "Paper 4.1: Table 2 friction on body 3, adaptive LQR vs LQG, T = 8 s"
    duration: 8.0
    omega_d: 10.0
    Ts: 0.005
    plant:
      kind: lumped_chain
      inertias: [5.56e-2, 0.1, 0.1, 1.2114]
      stiffness: [200.0, 200.0, 200.0]
      damping: [1.0, 1.0, 1.0]
    friction:
      - body: 3
        stages:
          - {t_start: 0.0, kind: stribeck, T_C: 60.0, T_B: 190.0, c_v: 0.05, f_T: 0.001, phi_c: 1.0e-4}
    noise: {variance: 0.0, distribution: uniform, seed: 0}
    cost: {R: 1.0e-4, Q: 1.0}
    integrator: {kind: hybrid_exponential, substeps: 5}
    controllers:
      - {name: adaptive, kind: adaptive, n: 3, N: 220, N_min: 40, horizon: 1.5}
      - {name: lqg, kind: lqg, V: 1.0, W: 5.5, reading: printed}
    paper:
      adaptive: {Jx: 91.73, Eu: 88000}
      lqg: {Jx: 105.5, Eu: 83000}
- id: unknown-key-integrator
  what: "integrator.order is not a field"
  command: validate
  exit: 2
  message: ["integrator.order", "unknown key"]
  scenario: |
    name: single_friction
    description: "Paper 4.1: Table 2 friction on body 3, adaptive LQR vs LQG, T = 8 s"
    duration: 8.0
    omega_d: 10.0
    Ts: 0.005
    plant:
      kind: lumped_chain
      inertias: [5.56e-2, 0.1, 0.1, 1.2114]
      stiffness: [200.0, 200.0, 200.0]
      damping: [1.0, 1.0, 1.0]
    friction:
      - body: 3
        stages:
          - {t_start: 0.0, kind: stribeck, T_C: 60.0, T_B: 190.0, c_v: 0.05, f_T: 0.001, phi_c: 1.0e-4}
    noise: {variance: 0.0, distribution: uniform, seed: 0}
    cost: {R: 1.0e-4}
    integrator: {kind: hybrid_exponential, substeps: 5, order: 4}
    controllers:
      - {name: adaptive, kind: adaptive, n: 3, N: 220, N_min: 40, horizon: 1.5}
      - {name: lqg, kind: lqg, V: 1.0, W: 5.5, reading: printed}
    paper:
      adaptive: {Jx: 91.73, Eu: 88000}
      lqg: {Jx: 105.5, Eu: 83000}
- id: unknown-key-adaptive
  what: "an adaptive controller with window (the field is N)"
  command: validate
  exit: 2
  message: ["controllers.0.window", "unknown key"]
  scenario: |
    name: single_friction
    description: "Paper 4.1: Table 2 friction on body 3, adaptive LQR vs LQG, T = 8 s"
    duration: 8.0
    omega_d: 10.0
    Ts: 0.005
    plant:
      kind: lumped_chain
      inertias: [5.56e-2, 0.1, 0.1, 1.2114]
      stiffness: [200.0, 200.0, 200.0]
      damping: [1.0, 1.0, 1.0]
    friction:
      - body: 3
        stages:
          - {t_start: 0.0, kind: stribeck, T_C: 60.0, T_B: 190.0, c_v: 0.05, f_T: 0.001, phi_c: 1.0e-4}
    noise: {variance: 0.0, distribution: uniform, seed: 0}
    cost: {R: 1.0e-4}
    integrator: {kind: hybrid_exponential, substeps: 5}
    controllers:
      - {name: adaptive, kind: adaptive, n: 3, N: 220, N_min: 40, horizon: 1.5, window: 220}
      - {name: lqg, kind: lqg, V: 1.0, W: 5.5, reading: printed}
    paper:
      adaptive: {Jx: 91.73, Eu: 88000}
      lqg: {Jx: 105.5, Eu: 83000}
- id: unknown-key-lqg
  what: "an LQG controller with a horizon (only adaptive and lqr have one)"
  command: validate
  exit: 2
  message: ["controllers.1.horizon", "unknown key"]
  scenario: |
    name: single_friction
    description: "Paper 4.1: Table 2 friction on body 3, adaptive LQR vs LQG, T = 8 s"
    duration: 8.0
    omega_d: 10.0
    Ts: 0.005
    plant:
      kind: lumped_chain
      inertias: [5.56e-2, 0.1, 0.1, 1.2114]
      stiffness: [200.0, 200.0, 200.0]
      damping: [1.0, 1.0, 1.0]
    friction:
      - body: 3
        stages:
          - {t_start: 0.0, kind: stribeck, T_C: 60.0, T_B: 190.0, c_v: 0.05, f_T: 0.001, phi_c: 1.0e-4}
    noise: {variance: 0.0, distribution: uniform, seed: 0}
    cost: {R: 1.0e-4}
    integrator: {kind: hybrid_exponential, substeps: 5}
    controllers:
      - {name: adaptive, kind: adaptive, n: 3, N: 220, N_min: 40, horizon: 1.5}
      - {name: lqg, kind: lqg, V: 1.0, W: 5.5, reading: printed, horizon: 1.5}
    paper:
      adaptive: {Jx: 91.73, Eu: 88000}
      lqg: {Jx: 105.5, Eu: 83000}

# ---- schema: wrong kinds
- id: kind-controller
  what: "controllers.0.kind: foo"
  command: validate
  exit: 2
  message: ["controllers.0.kind", "foo"]
  scenario: |
    name: single_friction
    description: "Paper 4.1: Table 2 friction on body 3, adaptive LQR vs LQG, T = 8 s"
    duration: 8.0
    omega_d: 10.0
    Ts: 0.005
    plant:
      kind: lumped_chain
      inertias: [5.56e-2, 0.1, 0.1, 1.2114]
      stiffness: [200.0, 200.0, 200.0]
      damping: [1.0, 1.0, 1.0]
    friction:
      - body: 3
        stages:
          - {t_start: 0.0, kind: stribeck, T_C: 60.0, T_B: 190.0, c_v: 0.05, f_T: 0.001, phi_c: 1.0e-4}
    noise: {variance: 0.0, distribution: uniform, seed: 0}
    cost: {R: 1.0e-4}
    integrator: {kind: hybrid_exponential, substeps: 5}
    controllers:
      - {name: adaptive, kind: foo, n: 3, N: 220, N_min: 40, horizon: 1.5}
      - {name: lqg, kind: lqg, V: 1.0, W: 5.5, reading: printed}
    paper:
      adaptive: {Jx: 91.73, Eu: 88000}
      lqg: {Jx: 105.5, Eu: 83000}
- id: kind-controller-missing
  what: "a controller without a kind"
  command: validate
  exit: 2
  message: ["controllers.1.kind"]
  scenario: |
    name: single_friction
    description: "Paper 4.1: Table 2 friction on body 3, adaptive LQR vs LQG, T = 8 s"
    duration: 8.0
    omega_d: 10.0
    Ts: 0.005
    plant:
      kind: lumped_chain
      inertias: [5.56e-2, 0.1, 0.1, 1.2114]
      stiffness: [200.0, 200.0, 200.0]
      damping: [1.0, 1.0, 1.0]
    friction:
      - body: 3
        stages:
          - {t_start: 0.0, kind: stribeck, T_C: 60.0, T_B: 190.0, c_v: 0.05, f_T: 0.001, phi_c: 1.0e-4}
    noise: {variance: 0.0, distribution: uniform, seed: 0}
    cost: {R: 1.0e-4}
    integrator: {kind: hybrid_exponential, substeps: 5}
    controllers:
      - {name: adaptive, kind: adaptive, n: 3, N: 220, N_min: 40, horizon: 1.5}
      - {name: lqg, V: 1.0, W: 5.5, reading: printed}
    paper:
      adaptive: {Jx: 91.73, Eu: 88000}
      lqg: {Jx: 105.5, Eu: 83000}
- id: kind-plant
  what: "plant.kind: beam"
  command: validate
  exit: 2
  message: ["plant.kind", "lumped_chain"]
  scenario: |
    name: single_friction
    description: "Paper 4.1: Table 2 friction on body 3, adaptive LQR vs LQG, T = 8 s"
    duration: 8.0
    omega_d: 10.0
    Ts: 0.005
    plant:
      kind: beam
      inertias: [5.56e-2, 0.1, 0.1, 1.2114]
      stiffness: [200.0, 200.0, 200.0]
      damping: [1.0, 1.0, 1.0]
    friction:
      - body: 3
        stages:
          - {t_start: 0.0, kind: stribeck, T_C: 60.0, T_B: 190.0, c_v: 0.05, f_T: 0.001, phi_c: 1.0e-4}
    noise: {variance: 0.0, distribution: uniform, seed: 0}
    cost: {R: 1.0e-4}
    integrator: {kind: hybrid_exponential, substeps: 5}
    controllers:
      - {name: adaptive, kind: adaptive, n: 3, N: 220, N_min: 40, horizon: 1.5}
      - {name: lqg, kind: lqg, V: 1.0, W: 5.5, reading: printed}
    paper:
      adaptive: {Jx: 91.73, Eu: 88000}
      lqg: {Jx: 105.5, Eu: 83000}
- id: kind-integrator
  what: "integrator.kind: rk4"
  command: validate
  exit: 2
  message: ["integrator.kind", "hybrid_exponential"]
  scenario: |
    name: single_friction
    description: "Paper 4.1: Table 2 friction on body 3, adaptive LQR vs LQG, T = 8 s"
    duration: 8.0
    omega_d: 10.0
    Ts: 0.005
    plant:
      kind: lumped_chain
      inertias: [5.56e-2, 0.1, 0.1, 1.2114]
      stiffness: [200.0, 200.0, 200.0]
      damping: [1.0, 1.0, 1.0]
    friction:
      - body: 3
        stages:
          - {t_start: 0.0, kind: stribeck, T_C: 60.0, T_B: 190.0, c_v: 0.05, f_T: 0.001, phi_c: 1.0e-4}
    noise: {variance: 0.0, distribution: uniform, seed: 0}
    cost: {R: 1.0e-4}
    integrator: {kind: rk4, substeps: 5}
    controllers:
      - {name: adaptive, kind: adaptive, n: 3, N: 220, N_min: 40, horizon: 1.5}
      - {name: lqg, kind: lqg, V: 1.0, W: 5.5, reading: printed}
    paper:
      adaptive: {Jx: 91.73, Eu: 88000}
      lqg: {Jx: 105.5, Eu: 83000}
- id: kind-stage
  what: "a friction stage of kind coulomb"
  command: validate
  exit: 2
  message: ["friction.0.stages.0.kind", "stribeck"]
  scenario: |
    name: single_friction
    description: "Paper 4.1: Table 2 friction on body 3, adaptive LQR vs LQG, T = 8 s"
    duration: 8.0
    omega_d: 10.0
    Ts: 0.005
    plant:
      kind: lumped_chain
      inertias: [5.56e-2, 0.1, 0.1, 1.2114]
      stiffness: [200.0, 200.0, 200.0]
      damping: [1.0, 1.0, 1.0]
    friction:
      - body: 3
        stages:
          - {t_start: 0.0, kind: coulomb, T_C: 60.0, T_B: 190.0, c_v: 0.05, f_T: 0.001, phi_c: 1.0e-4}
    noise: {variance: 0.0, distribution: uniform, seed: 0}
    cost: {R: 1.0e-4}
    integrator: {kind: hybrid_exponential, substeps: 5}
    controllers:
      - {name: adaptive, kind: adaptive, n: 3, N: 220, N_min: 40, horizon: 1.5}
      - {name: lqg, kind: lqg, V: 1.0, W: 5.5, reading: printed}
    paper:
      adaptive: {Jx: 91.73, Eu: 88000}
      lqg: {Jx: 105.5, Eu: 83000}
- id: noise-distribution
  what: "noise.distribution: cauchy"
  command: validate
  exit: 2
  message: ["noise.distribution", "uniform"]
  scenario: |
    name: single_friction
    description: "Paper 4.1: Table 2 friction on body 3, adaptive LQR vs LQG, T = 8 s"
    duration: 8.0
    omega_d: 10.0
    Ts: 0.005
    plant:
      kind: lumped_chain
      inertias: [5.56e-2, 0.1, 0.1, 1.2114]
      stiffness: [200.0, 200.0, 200.0]
      damping: [1.0, 1.0, 1.0]
    friction:
      - body: 3
        stages:
          - {t_start: 0.0, kind: stribeck, T_C: 60.0, T_B: 190.0, c_v: 0.05, f_T: 0.001, phi_c: 1.0e-4}
    noise: {variance: 0.0, distribution: cauchy, seed: 0}
    cost: {R: 1.0e-4}
    integrator: {kind: hybrid_exponential, substeps: 5}
    controllers:
      - {name: adaptive, kind: adaptive, n: 3, N: 220, N_min: 40, horizon: 1.5}
      - {name: lqg, kind: lqg, V: 1.0, W: 5.5, reading: printed}
    paper:
      adaptive: {Jx: 91.73, Eu: 88000}
      lqg: {Jx: 105.5, Eu: 83000}
- id: warmup-unknown
  what: "controllers.0.warmup: nothing (lqr, open_loop or hold)"
  command: validate
  exit: 2
  message: ["controllers.0.warmup", "lqr"]
  scenario: |
    name: single_friction
    description: "Paper 4.1: Table 2 friction on body 3, adaptive LQR vs LQG, T = 8 s"
    duration: 8.0
    omega_d: 10.0
    Ts: 0.005
    plant:
      kind: lumped_chain
      inertias: [5.56e-2, 0.1, 0.1, 1.2114]
      stiffness: [200.0, 200.0, 200.0]
      damping: [1.0, 1.0, 1.0]
    friction:
      - body: 3
        stages:
          - {t_start: 0.0, kind: stribeck, T_C: 60.0, T_B: 190.0, c_v: 0.05, f_T: 0.001, phi_c: 1.0e-4}
    noise: {variance: 0.0, distribution: uniform, seed: 0}
    cost: {R: 1.0e-4}
    integrator: {kind: hybrid_exponential, substeps: 5}
    controllers:
      - {name: adaptive, kind: adaptive, n: 3, N: 220, N_min: 40, horizon: 1.5, warmup: nothing}
      - {name: lqg, kind: lqg, V: 1.0, W: 5.5, reading: printed}
    paper:
      adaptive: {Jx: 91.73, Eu: 88000}
      lqg: {Jx: 105.5, Eu: 83000}
- id: lqg-reading
  what: "controllers.1.reading: misprinted"
  command: validate
  exit: 2
  message: ["controllers.1.reading", "printed"]
  scenario: |
    name: single_friction
    description: "Paper 4.1: Table 2 friction on body 3, adaptive LQR vs LQG, T = 8 s"
    duration: 8.0
    omega_d: 10.0
    Ts: 0.005
    plant:
      kind: lumped_chain
      inertias: [5.56e-2, 0.1, 0.1, 1.2114]
      stiffness: [200.0, 200.0, 200.0]
      damping: [1.0, 1.0, 1.0]
    friction:
      - body: 3
        stages:
          - {t_start: 0.0, kind: stribeck, T_C: 60.0, T_B: 190.0, c_v: 0.05, f_T: 0.001, phi_c: 1.0e-4}
    noise: {variance: 0.0, distribution: uniform, seed: 0}
    cost: {R: 1.0e-4}
    integrator: {kind: hybrid_exponential, substeps: 5}
    controllers:
      - {name: adaptive, kind: adaptive, n: 3, N: 220, N_min: 40, horizon: 1.5}
      - {name: lqg, kind: lqg, V: 1.0, W: 5.5, reading: misprinted}
    paper:
      adaptive: {Jx: 91.73, Eu: 88000}
      lqg: {Jx: 105.5, Eu: 83000}

# ---- schema: missing required keys
- id: missing-name
  what: "no name"
  command: validate
  exit: 2
  message: ["name", "required"]
  scenario: |
    description: "Paper 4.1: Table 2 friction on body 3, adaptive LQR vs LQG, T = 8 s"
    duration: 8.0
    omega_d: 10.0
    Ts: 0.005
    plant:
      kind: lumped_chain
      inertias: [5.56e-2, 0.1, 0.1, 1.2114]
      stiffness: [200.0, 200.0, 200.0]
      damping: [1.0, 1.0, 1.0]
    friction:
      - body: 3
        stages:
          - {t_start: 0.0, kind: stribeck, T_C: 60.0, T_B: 190.0, c_v: 0.05, f_T: 0.001, phi_c: 1.0e-4}
    noise: {variance: 0.0, distribution: uniform, seed: 0}
    cost: {R: 1.0e-4}
    integrator: {kind: hybrid_exponential, substeps: 5}
    controllers:
      - {name: adaptive, kind: adaptive, n: 3, N: 220, N_min: 40, horizon: 1.5}
      - {name: lqg, kind: lqg, V: 1.0, W: 5.5, reading: printed}
    paper:
      adaptive: {Jx: 91.73, Eu: 88000}
      lqg: {Jx: 105.5, Eu: 83000}
- id: missing-duration
  what: "no duration"
  command: validate
  exit: 2
  message: ["duration", "required"]
  scenario: |
    name: single_friction
    description: "Paper 4.1: Table 2 friction on body 3, adaptive LQR vs LQG, T = 8 s"
    omega_d: 10.0
    Ts: 0.005
    plant:
      kind: lumped_chain
      inertias: [5.56e-2, 0.1, 0.1, 1.2114]
      stiffness: [200.0, 200.0, 200.0]
      damping: [1.0, 1.0, 1.0]
    friction:
      - body: 3
        stages:
          - {t_start: 0.0, kind: stribeck, T_C: 60.0, T_B: 190.0, c_v: 0.05, f_T: 0.001, phi_c: 1.0e-4}
    noise: {variance: 0.0, distribution: uniform, seed: 0}
    cost: {R: 1.0e-4}
    integrator: {kind: hybrid_exponential, substeps: 5}
    controllers:
      - {name: adaptive, kind: adaptive, n: 3, N: 220, N_min: 40, horizon: 1.5}
      - {name: lqg, kind: lqg, V: 1.0, W: 5.5, reading: printed}
    paper:
      adaptive: {Jx: 91.73, Eu: 88000}
      lqg: {Jx: 105.5, Eu: 83000}
- id: missing-friction
  what: "no friction list"
  command: validate
  exit: 2
  message: ["friction", "required"]
  scenario: |
    name: single_friction
    description: "Paper 4.1: Table 2 friction on body 3, adaptive LQR vs LQG, T = 8 s"
    duration: 8.0
    omega_d: 10.0
    Ts: 0.005
    plant:
      kind: lumped_chain
      inertias: [5.56e-2, 0.1, 0.1, 1.2114]
      stiffness: [200.0, 200.0, 200.0]
      damping: [1.0, 1.0, 1.0]
    noise: {variance: 0.0, distribution: uniform, seed: 0}
    cost: {R: 1.0e-4}
    integrator: {kind: hybrid_exponential, substeps: 5}
    controllers:
      - {name: adaptive, kind: adaptive, n: 3, N: 220, N_min: 40, horizon: 1.5}
      - {name: lqg, kind: lqg, V: 1.0, W: 5.5, reading: printed}
    paper:
      adaptive: {Jx: 91.73, Eu: 88000}
      lqg: {Jx: 105.5, Eu: 83000}
- id: missing-controllers
  what: "no controllers list"
  command: validate
  exit: 2
  message: ["controllers", "required"]
  scenario: |
    name: single_friction
    description: "Paper 4.1: Table 2 friction on body 3, adaptive LQR vs LQG, T = 8 s"
    duration: 8.0
    omega_d: 10.0
    Ts: 0.005
    plant:
      kind: lumped_chain
      inertias: [5.56e-2, 0.1, 0.1, 1.2114]
      stiffness: [200.0, 200.0, 200.0]
      damping: [1.0, 1.0, 1.0]
    friction:
      - body: 3
        stages:
          - {t_start: 0.0, kind: stribeck, T_C: 60.0, T_B: 190.0, c_v: 0.05, f_T: 0.001, phi_c: 1.0e-4}
    noise: {variance: 0.0, distribution: uniform, seed: 0}
    cost: {R: 1.0e-4}
    integrator: {kind: hybrid_exponential, substeps: 5}
- id: missing-stage-T_C
  what: "a stage without T_C"
  command: validate
  exit: 2
  message: ["friction.0.stages.0.T_C", "required"]
  scenario: |
    name: single_friction
    description: "Paper 4.1: Table 2 friction on body 3, adaptive LQR vs LQG, T = 8 s"
    duration: 8.0
    omega_d: 10.0
    Ts: 0.005
    plant:
      kind: lumped_chain
      inertias: [5.56e-2, 0.1, 0.1, 1.2114]
      stiffness: [200.0, 200.0, 200.0]
      damping: [1.0, 1.0, 1.0]
    friction:
      - body: 3
        stages:
          - {t_start: 0.0, kind: stribeck, T_B: 190.0, c_v: 0.05, f_T: 0.001, phi_c: 1.0e-4}
    noise: {variance: 0.0, distribution: uniform, seed: 0}
    cost: {R: 1.0e-4}
    integrator: {kind: hybrid_exponential, substeps: 5}
    controllers:
      - {name: adaptive, kind: adaptive, n: 3, N: 220, N_min: 40, horizon: 1.5}
      - {name: lqg, kind: lqg, V: 1.0, W: 5.5, reading: printed}
    paper:
      adaptive: {Jx: 91.73, Eu: 88000}
      lqg: {Jx: 105.5, Eu: 83000}
- id: missing-friction-body
  what: "a friction without body"
  command: validate
  exit: 2
  message: ["friction.0.body", "required"]
  scenario: |
    name: single_friction
    description: "Paper 4.1: Table 2 friction on body 3, adaptive LQR vs LQG, T = 8 s"
    duration: 8.0
    omega_d: 10.0
    Ts: 0.005
    plant:
      kind: lumped_chain
      inertias: [5.56e-2, 0.1, 0.1, 1.2114]
      stiffness: [200.0, 200.0, 200.0]
      damping: [1.0, 1.0, 1.0]
    friction:
      - stages:
          - {t_start: 0.0, kind: stribeck, T_C: 60.0, T_B: 190.0, c_v: 0.05, f_T: 0.001, phi_c: 1.0e-4}
    noise: {variance: 0.0, distribution: uniform, seed: 0}
    cost: {R: 1.0e-4}
    integrator: {kind: hybrid_exponential, substeps: 5}
    controllers:
      - {name: adaptive, kind: adaptive, n: 3, N: 220, N_min: 40, horizon: 1.5}
      - {name: lqg, kind: lqg, V: 1.0, W: 5.5, reading: printed}
    paper:
      adaptive: {Jx: 91.73, Eu: 88000}
      lqg: {Jx: 105.5, Eu: 83000}
- id: empty-controllers
  what: "controllers: [] (at least one)"
  command: validate
  exit: 2
  message: ["controllers", "at least 1"]
  scenario: |
    name: single_friction
    description: "Paper 4.1: Table 2 friction on body 3, adaptive LQR vs LQG, T = 8 s"
    duration: 8.0
    omega_d: 10.0
    Ts: 0.005
    plant:
      kind: lumped_chain
      inertias: [5.56e-2, 0.1, 0.1, 1.2114]
      stiffness: [200.0, 200.0, 200.0]
      damping: [1.0, 1.0, 1.0]
    friction:
      - body: 3
        stages:
          - {t_start: 0.0, kind: stribeck, T_C: 60.0, T_B: 190.0, c_v: 0.05, f_T: 0.001, phi_c: 1.0e-4}
    noise: {variance: 0.0, distribution: uniform, seed: 0}
    cost: {R: 1.0e-4}
    integrator: {kind: hybrid_exponential, substeps: 5}
    controllers: []
- id: empty-stages
  what: "friction.0.stages: [] (at least one)"
  command: validate
  exit: 2
  message: ["friction.0.stages", "at least 1"]
  scenario: |
    name: single_friction
    description: "Paper 4.1: Table 2 friction on body 3, adaptive LQR vs LQG, T = 8 s"
    duration: 8.0
    omega_d: 10.0
    Ts: 0.005
    plant:
      kind: lumped_chain
      inertias: [5.56e-2, 0.1, 0.1, 1.2114]
      stiffness: [200.0, 200.0, 200.0]
      damping: [1.0, 1.0, 1.0]
    friction:
      - body: 3
        stages: []
    noise: {variance: 0.0, distribution: uniform, seed: 0}
    cost: {R: 1.0e-4}
    integrator: {kind: hybrid_exponential, substeps: 5}
    controllers:
      - {name: adaptive, kind: adaptive, n: 3, N: 220, N_min: 40, horizon: 1.5}
      - {name: lqg, kind: lqg, V: 1.0, W: 5.5, reading: printed}
    paper:
      adaptive: {Jx: 91.73, Eu: 88000}
      lqg: {Jx: 105.5, Eu: 83000}

# ---- schema: negative or zero where a positive value is needed
- id: Ts-zero
  what: "Ts: 0"
  command: validate
  exit: 2
  message: ["Ts", "greater than 0"]
  scenario: |
    name: single_friction
    description: "Paper 4.1: Table 2 friction on body 3, adaptive LQR vs LQG, T = 8 s"
    duration: 8.0
    omega_d: 10.0
    Ts: 0
    plant:
      kind: lumped_chain
      inertias: [5.56e-2, 0.1, 0.1, 1.2114]
      stiffness: [200.0, 200.0, 200.0]
      damping: [1.0, 1.0, 1.0]
    friction:
      - body: 3
        stages:
          - {t_start: 0.0, kind: stribeck, T_C: 60.0, T_B: 190.0, c_v: 0.05, f_T: 0.001, phi_c: 1.0e-4}
    noise: {variance: 0.0, distribution: uniform, seed: 0}
    cost: {R: 1.0e-4}
    integrator: {kind: hybrid_exponential, substeps: 5}
    controllers:
      - {name: adaptive, kind: adaptive, n: 3, N: 220, N_min: 40, horizon: 1.5}
      - {name: lqg, kind: lqg, V: 1.0, W: 5.5, reading: printed}
    paper:
      adaptive: {Jx: 91.73, Eu: 88000}
      lqg: {Jx: 105.5, Eu: 83000}
- id: duration-negative
  what: "duration: -8.0"
  command: validate
  exit: 2
  message: ["duration", "greater than 0"]
  scenario: |
    name: single_friction
    description: "Paper 4.1: Table 2 friction on body 3, adaptive LQR vs LQG, T = 8 s"
    duration: -8.0
    omega_d: 10.0
    Ts: 0.005
    plant:
      kind: lumped_chain
      inertias: [5.56e-2, 0.1, 0.1, 1.2114]
      stiffness: [200.0, 200.0, 200.0]
      damping: [1.0, 1.0, 1.0]
    friction:
      - body: 3
        stages:
          - {t_start: 0.0, kind: stribeck, T_C: 60.0, T_B: 190.0, c_v: 0.05, f_T: 0.001, phi_c: 1.0e-4}
    noise: {variance: 0.0, distribution: uniform, seed: 0}
    cost: {R: 1.0e-4}
    integrator: {kind: hybrid_exponential, substeps: 5}
    controllers:
      - {name: adaptive, kind: adaptive, n: 3, N: 220, N_min: 40, horizon: 1.5}
      - {name: lqg, kind: lqg, V: 1.0, W: 5.5, reading: printed}
    paper:
      adaptive: {Jx: 91.73, Eu: 88000}
      lqg: {Jx: 105.5, Eu: 83000}
- id: inertia-negative
  what: "plant.inertias.1: -0.1"
  command: validate
  exit: 2
  message: ["plant.inertias.1", "greater than 0"]
  scenario: |
    name: single_friction
    description: "Paper 4.1: Table 2 friction on body 3, adaptive LQR vs LQG, T = 8 s"
    duration: 8.0
    omega_d: 10.0
    Ts: 0.005
    plant:
      kind: lumped_chain
      inertias: [5.56e-2, -0.1, 0.1, 1.2114]
      stiffness: [200.0, 200.0, 200.0]
      damping: [1.0, 1.0, 1.0]
    friction:
      - body: 3
        stages:
          - {t_start: 0.0, kind: stribeck, T_C: 60.0, T_B: 190.0, c_v: 0.05, f_T: 0.001, phi_c: 1.0e-4}
    noise: {variance: 0.0, distribution: uniform, seed: 0}
    cost: {R: 1.0e-4}
    integrator: {kind: hybrid_exponential, substeps: 5}
    controllers:
      - {name: adaptive, kind: adaptive, n: 3, N: 220, N_min: 40, horizon: 1.5}
      - {name: lqg, kind: lqg, V: 1.0, W: 5.5, reading: printed}
    paper:
      adaptive: {Jx: 91.73, Eu: 88000}
      lqg: {Jx: 105.5, Eu: 83000}
- id: stiffness-zero
  what: "plant.stiffness.0: 0"
  command: validate
  exit: 2
  message: ["plant.stiffness.0", "greater than 0"]
  scenario: |
    name: single_friction
    description: "Paper 4.1: Table 2 friction on body 3, adaptive LQR vs LQG, T = 8 s"
    duration: 8.0
    omega_d: 10.0
    Ts: 0.005
    plant:
      kind: lumped_chain
      inertias: [5.56e-2, 0.1, 0.1, 1.2114]
      stiffness: [0.0, 200.0, 200.0]
      damping: [1.0, 1.0, 1.0]
    friction:
      - body: 3
        stages:
          - {t_start: 0.0, kind: stribeck, T_C: 60.0, T_B: 190.0, c_v: 0.05, f_T: 0.001, phi_c: 1.0e-4}
    noise: {variance: 0.0, distribution: uniform, seed: 0}
    cost: {R: 1.0e-4}
    integrator: {kind: hybrid_exponential, substeps: 5}
    controllers:
      - {name: adaptive, kind: adaptive, n: 3, N: 220, N_min: 40, horizon: 1.5}
      - {name: lqg, kind: lqg, V: 1.0, W: 5.5, reading: printed}
    paper:
      adaptive: {Jx: 91.73, Eu: 88000}
      lqg: {Jx: 105.5, Eu: 83000}
- id: damping-negative
  what: "plant.damping.2: -1"
  command: validate
  exit: 2
  message: ["plant.damping.2", "greater than or equal"]
  scenario: |
    name: single_friction
    description: "Paper 4.1: Table 2 friction on body 3, adaptive LQR vs LQG, T = 8 s"
    duration: 8.0
    omega_d: 10.0
    Ts: 0.005
    plant:
      kind: lumped_chain
      inertias: [5.56e-2, 0.1, 0.1, 1.2114]
      stiffness: [200.0, 200.0, 200.0]
      damping: [1.0, 1.0, -1.0]
    friction:
      - body: 3
        stages:
          - {t_start: 0.0, kind: stribeck, T_C: 60.0, T_B: 190.0, c_v: 0.05, f_T: 0.001, phi_c: 1.0e-4}
    noise: {variance: 0.0, distribution: uniform, seed: 0}
    cost: {R: 1.0e-4}
    integrator: {kind: hybrid_exponential, substeps: 5}
    controllers:
      - {name: adaptive, kind: adaptive, n: 3, N: 220, N_min: 40, horizon: 1.5}
      - {name: lqg, kind: lqg, V: 1.0, W: 5.5, reading: printed}
    paper:
      adaptive: {Jx: 91.73, Eu: 88000}
      lqg: {Jx: 105.5, Eu: 83000}
- id: phi_c-zero
  what: "the sticking band half-width phi_c: 0"
  command: validate
  exit: 2
  message: ["friction.0.stages.0.phi_c", "greater than 0"]
  scenario: |
    name: single_friction
    description: "Paper 4.1: Table 2 friction on body 3, adaptive LQR vs LQG, T = 8 s"
    duration: 8.0
    omega_d: 10.0
    Ts: 0.005
    plant:
      kind: lumped_chain
      inertias: [5.56e-2, 0.1, 0.1, 1.2114]
      stiffness: [200.0, 200.0, 200.0]
      damping: [1.0, 1.0, 1.0]
    friction:
      - body: 3
        stages:
          - {t_start: 0.0, kind: stribeck, T_C: 60.0, T_B: 190.0, c_v: 0.05, f_T: 0.001, phi_c: 0.0}
    noise: {variance: 0.0, distribution: uniform, seed: 0}
    cost: {R: 1.0e-4}
    integrator: {kind: hybrid_exponential, substeps: 5}
    controllers:
      - {name: adaptive, kind: adaptive, n: 3, N: 220, N_min: 40, horizon: 1.5}
      - {name: lqg, kind: lqg, V: 1.0, W: 5.5, reading: printed}
    paper:
      adaptive: {Jx: 91.73, Eu: 88000}
      lqg: {Jx: 105.5, Eu: 83000}
- id: c_v-negative
  what: "Stribeck steepness c_v: -0.05"
  command: validate
  exit: 2
  message: ["friction.0.stages.0.c_v", "greater than or equal"]
  scenario: |
    name: single_friction
    description: "Paper 4.1: Table 2 friction on body 3, adaptive LQR vs LQG, T = 8 s"
    duration: 8.0
    omega_d: 10.0
    Ts: 0.005
    plant:
      kind: lumped_chain
      inertias: [5.56e-2, 0.1, 0.1, 1.2114]
      stiffness: [200.0, 200.0, 200.0]
      damping: [1.0, 1.0, 1.0]
    friction:
      - body: 3
        stages:
          - {t_start: 0.0, kind: stribeck, T_C: 60.0, T_B: 190.0, c_v: -0.05, f_T: 0.001, phi_c: 1.0e-4}
    noise: {variance: 0.0, distribution: uniform, seed: 0}
    cost: {R: 1.0e-4}
    integrator: {kind: hybrid_exponential, substeps: 5}
    controllers:
      - {name: adaptive, kind: adaptive, n: 3, N: 220, N_min: 40, horizon: 1.5}
      - {name: lqg, kind: lqg, V: 1.0, W: 5.5, reading: printed}
    paper:
      adaptive: {Jx: 91.73, Eu: 88000}
      lqg: {Jx: 105.5, Eu: 83000}
- id: variance-negative
  what: "noise.variance: -1"
  command: validate
  exit: 2
  message: ["noise.variance", "greater than or equal"]
  scenario: |
    name: single_friction
    description: "Paper 4.1: Table 2 friction on body 3, adaptive LQR vs LQG, T = 8 s"
    duration: 8.0
    omega_d: 10.0
    Ts: 0.005
    plant:
      kind: lumped_chain
      inertias: [5.56e-2, 0.1, 0.1, 1.2114]
      stiffness: [200.0, 200.0, 200.0]
      damping: [1.0, 1.0, 1.0]
    friction:
      - body: 3
        stages:
          - {t_start: 0.0, kind: stribeck, T_C: 60.0, T_B: 190.0, c_v: 0.05, f_T: 0.001, phi_c: 1.0e-4}
    noise: {variance: -1.0, distribution: uniform, seed: 0}
    cost: {R: 1.0e-4}
    integrator: {kind: hybrid_exponential, substeps: 5}
    controllers:
      - {name: adaptive, kind: adaptive, n: 3, N: 220, N_min: 40, horizon: 1.5}
      - {name: lqg, kind: lqg, V: 1.0, W: 5.5, reading: printed}
    paper:
      adaptive: {Jx: 91.73, Eu: 88000}
      lqg: {Jx: 105.5, Eu: 83000}
- id: seed-negative
  what: "noise.seed: -1"
  command: validate
  exit: 2
  message: ["noise.seed", "greater than or equal"]
  scenario: |
    name: single_friction
    description: "Paper 4.1: Table 2 friction on body 3, adaptive LQR vs LQG, T = 8 s"
    duration: 8.0
    omega_d: 10.0
    Ts: 0.005
    plant:
      kind: lumped_chain
      inertias: [5.56e-2, 0.1, 0.1, 1.2114]
      stiffness: [200.0, 200.0, 200.0]
      damping: [1.0, 1.0, 1.0]
    friction:
      - body: 3
        stages:
          - {t_start: 0.0, kind: stribeck, T_C: 60.0, T_B: 190.0, c_v: 0.05, f_T: 0.001, phi_c: 1.0e-4}
    noise: {variance: 0.0, distribution: uniform, seed: -1}
    cost: {R: 1.0e-4}
    integrator: {kind: hybrid_exponential, substeps: 5}
    controllers:
      - {name: adaptive, kind: adaptive, n: 3, N: 220, N_min: 40, horizon: 1.5}
      - {name: lqg, kind: lqg, V: 1.0, W: 5.5, reading: printed}
    paper:
      adaptive: {Jx: 91.73, Eu: 88000}
      lqg: {Jx: 105.5, Eu: 83000}
- id: R-zero
  what: "cost.R: 0"
  command: validate
  exit: 2
  message: ["cost.R", "greater than 0"]
  scenario: |
    name: single_friction
    description: "Paper 4.1: Table 2 friction on body 3, adaptive LQR vs LQG, T = 8 s"
    duration: 8.0
    omega_d: 10.0
    Ts: 0.005
    plant:
      kind: lumped_chain
      inertias: [5.56e-2, 0.1, 0.1, 1.2114]
      stiffness: [200.0, 200.0, 200.0]
      damping: [1.0, 1.0, 1.0]
    friction:
      - body: 3
        stages:
          - {t_start: 0.0, kind: stribeck, T_C: 60.0, T_B: 190.0, c_v: 0.05, f_T: 0.001, phi_c: 1.0e-4}
    noise: {variance: 0.0, distribution: uniform, seed: 0}
    cost: {R: 0.0}
    integrator: {kind: hybrid_exponential, substeps: 5}
    controllers:
      - {name: adaptive, kind: adaptive, n: 3, N: 220, N_min: 40, horizon: 1.5}
      - {name: lqg, kind: lqg, V: 1.0, W: 5.5, reading: printed}
    paper:
      adaptive: {Jx: 91.73, Eu: 88000}
      lqg: {Jx: 105.5, Eu: 83000}
- id: substeps-zero
  what: "integrator.substeps: 0"
  command: validate
  exit: 2
  message: ["integrator.substeps", "greater than or equal"]
  scenario: |
    name: single_friction
    description: "Paper 4.1: Table 2 friction on body 3, adaptive LQR vs LQG, T = 8 s"
    duration: 8.0
    omega_d: 10.0
    Ts: 0.005
    plant:
      kind: lumped_chain
      inertias: [5.56e-2, 0.1, 0.1, 1.2114]
      stiffness: [200.0, 200.0, 200.0]
      damping: [1.0, 1.0, 1.0]
    friction:
      - body: 3
        stages:
          - {t_start: 0.0, kind: stribeck, T_C: 60.0, T_B: 190.0, c_v: 0.05, f_T: 0.001, phi_c: 1.0e-4}
    noise: {variance: 0.0, distribution: uniform, seed: 0}
    cost: {R: 1.0e-4}
    integrator: {kind: hybrid_exponential, substeps: 0}
    controllers:
      - {name: adaptive, kind: adaptive, n: 3, N: 220, N_min: 40, horizon: 1.5}
      - {name: lqg, kind: lqg, V: 1.0, W: 5.5, reading: printed}
    paper:
      adaptive: {Jx: 91.73, Eu: 88000}
      lqg: {Jx: 105.5, Eu: 83000}
- id: horizon-zero
  what: "controllers.0.horizon: 0"
  command: validate
  exit: 2
  message: ["controllers.0.horizon", "greater than 0"]
  scenario: |
    name: single_friction
    description: "Paper 4.1: Table 2 friction on body 3, adaptive LQR vs LQG, T = 8 s"
    duration: 8.0
    omega_d: 10.0
    Ts: 0.005
    plant:
      kind: lumped_chain
      inertias: [5.56e-2, 0.1, 0.1, 1.2114]
      stiffness: [200.0, 200.0, 200.0]
      damping: [1.0, 1.0, 1.0]
    friction:
      - body: 3
        stages:
          - {t_start: 0.0, kind: stribeck, T_C: 60.0, T_B: 190.0, c_v: 0.05, f_T: 0.001, phi_c: 1.0e-4}
    noise: {variance: 0.0, distribution: uniform, seed: 0}
    cost: {R: 1.0e-4}
    integrator: {kind: hybrid_exponential, substeps: 5}
    controllers:
      - {name: adaptive, kind: adaptive, n: 3, N: 220, N_min: 40, horizon: 0.0}
      - {name: lqg, kind: lqg, V: 1.0, W: 5.5, reading: printed}
    paper:
      adaptive: {Jx: 91.73, Eu: 88000}
      lqg: {Jx: 105.5, Eu: 83000}
- id: lqg-V-negative
  what: "controllers.1.V: -1"
  command: validate
  exit: 2
  message: ["controllers.1.V", "greater than 0"]
  scenario: |
    name: single_friction
    description: "Paper 4.1: Table 2 friction on body 3, adaptive LQR vs LQG, T = 8 s"
    duration: 8.0
    omega_d: 10.0
    Ts: 0.005
    plant:
      kind: lumped_chain
      inertias: [5.56e-2, 0.1, 0.1, 1.2114]
      stiffness: [200.0, 200.0, 200.0]
      damping: [1.0, 1.0, 1.0]
    friction:
      - body: 3
        stages:
          - {t_start: 0.0, kind: stribeck, T_C: 60.0, T_B: 190.0, c_v: 0.05, f_T: 0.001, phi_c: 1.0e-4}
    noise: {variance: 0.0, distribution: uniform, seed: 0}
    cost: {R: 1.0e-4}
    integrator: {kind: hybrid_exponential, substeps: 5}
    controllers:
      - {name: adaptive, kind: adaptive, n: 3, N: 220, N_min: 40, horizon: 1.5}
      - {name: lqg, kind: lqg, V: -1.0, W: 5.5, reading: printed}
    paper:
      adaptive: {Jx: 91.73, Eu: 88000}
      lqg: {Jx: 105.5, Eu: 83000}
- id: ar-order-zero
  what: "controllers.0.n: 0"
  command: validate
  exit: 2
  message: ["controllers.0.n", "greater than or equal"]
  scenario: |
    name: single_friction
    description: "Paper 4.1: Table 2 friction on body 3, adaptive LQR vs LQG, T = 8 s"
    duration: 8.0
    omega_d: 10.0
    Ts: 0.005
    plant:
      kind: lumped_chain
      inertias: [5.56e-2, 0.1, 0.1, 1.2114]
      stiffness: [200.0, 200.0, 200.0]
      damping: [1.0, 1.0, 1.0]
    friction:
      - body: 3
        stages:
          - {t_start: 0.0, kind: stribeck, T_C: 60.0, T_B: 190.0, c_v: 0.05, f_T: 0.001, phi_c: 1.0e-4}
    noise: {variance: 0.0, distribution: uniform, seed: 0}
    cost: {R: 1.0e-4}
    integrator: {kind: hybrid_exponential, substeps: 5}
    controllers:
      - {name: adaptive, kind: adaptive, n: 0, N: 220, N_min: 40, horizon: 1.5}
      - {name: lqg, kind: lqg, V: 1.0, W: 5.5, reading: printed}
    paper:
      adaptive: {Jx: 91.73, Eu: 88000}
      lqg: {Jx: 105.5, Eu: 83000}
- id: ar-order-too-high
  what: "controllers.0.n: 25 (at most 20)"
  command: validate
  exit: 2
  message: ["controllers.0.n", "less than or equal"]
  scenario: |
    name: single_friction
    description: "Paper 4.1: Table 2 friction on body 3, adaptive LQR vs LQG, T = 8 s"
    duration: 8.0
    omega_d: 10.0
    Ts: 0.005
    plant:
      kind: lumped_chain
      inertias: [5.56e-2, 0.1, 0.1, 1.2114]
      stiffness: [200.0, 200.0, 200.0]
      damping: [1.0, 1.0, 1.0]
    friction:
      - body: 3
        stages:
          - {t_start: 0.0, kind: stribeck, T_C: 60.0, T_B: 190.0, c_v: 0.05, f_T: 0.001, phi_c: 1.0e-4}
    noise: {variance: 0.0, distribution: uniform, seed: 0}
    cost: {R: 1.0e-4}
    integrator: {kind: hybrid_exponential, substeps: 5}
    controllers:
      - {name: adaptive, kind: adaptive, n: 25, N: 220, N_min: 40, horizon: 1.5}
      - {name: lqg, kind: lqg, V: 1.0, W: 5.5, reading: printed}
    paper:
      adaptive: {Jx: 91.73, Eu: 88000}
      lqg: {Jx: 105.5, Eu: 83000}

# ---- schema: NaN and inf where a finite number is needed
- id: duration-inf
  what: "duration: .inf"
  command: validate
  exit: 2
  message: ["duration", "finite"]
  scenario: |
    name: single_friction
    description: "Paper 4.1: Table 2 friction on body 3, adaptive LQR vs LQG, T = 8 s"
    duration: .inf
    omega_d: 10.0
    Ts: 0.005
    plant:
      kind: lumped_chain
      inertias: [5.56e-2, 0.1, 0.1, 1.2114]
      stiffness: [200.0, 200.0, 200.0]
      damping: [1.0, 1.0, 1.0]
    friction:
      - body: 3
        stages:
          - {t_start: 0.0, kind: stribeck, T_C: 60.0, T_B: 190.0, c_v: 0.05, f_T: 0.001, phi_c: 1.0e-4}
    noise: {variance: 0.0, distribution: uniform, seed: 0}
    cost: {R: 1.0e-4}
    integrator: {kind: hybrid_exponential, substeps: 5}
    controllers:
      - {name: adaptive, kind: adaptive, n: 3, N: 220, N_min: 40, horizon: 1.5}
      - {name: lqg, kind: lqg, V: 1.0, W: 5.5, reading: printed}
    paper:
      adaptive: {Jx: 91.73, Eu: 88000}
      lqg: {Jx: 105.5, Eu: 83000}
- id: omega_d-nan
  what: "omega_d: .nan"
  command: validate
  exit: 2
  message: ["omega_d", "finite"]
  scenario: |
    name: single_friction
    description: "Paper 4.1: Table 2 friction on body 3, adaptive LQR vs LQG, T = 8 s"
    duration: 8.0
    omega_d: .nan
    Ts: 0.005
    plant:
      kind: lumped_chain
      inertias: [5.56e-2, 0.1, 0.1, 1.2114]
      stiffness: [200.0, 200.0, 200.0]
      damping: [1.0, 1.0, 1.0]
    friction:
      - body: 3
        stages:
          - {t_start: 0.0, kind: stribeck, T_C: 60.0, T_B: 190.0, c_v: 0.05, f_T: 0.001, phi_c: 1.0e-4}
    noise: {variance: 0.0, distribution: uniform, seed: 0}
    cost: {R: 1.0e-4}
    integrator: {kind: hybrid_exponential, substeps: 5}
    controllers:
      - {name: adaptive, kind: adaptive, n: 3, N: 220, N_min: 40, horizon: 1.5}
      - {name: lqg, kind: lqg, V: 1.0, W: 5.5, reading: printed}
    paper:
      adaptive: {Jx: 91.73, Eu: 88000}
      lqg: {Jx: 105.5, Eu: 83000}
- id: T_C-nan
  what: "a stage with T_C: .nan"
  command: validate
  exit: 2
  message: ["friction.0.stages.0.T_C", "finite"]
  scenario: |
    name: single_friction
    description: "Paper 4.1: Table 2 friction on body 3, adaptive LQR vs LQG, T = 8 s"
    duration: 8.0
    omega_d: 10.0
    Ts: 0.005
    plant:
      kind: lumped_chain
      inertias: [5.56e-2, 0.1, 0.1, 1.2114]
      stiffness: [200.0, 200.0, 200.0]
      damping: [1.0, 1.0, 1.0]
    friction:
      - body: 3
        stages:
          - {t_start: 0.0, kind: stribeck, T_C: .nan, T_B: 190.0, c_v: 0.05, f_T: 0.001, phi_c: 1.0e-4}
    noise: {variance: 0.0, distribution: uniform, seed: 0}
    cost: {R: 1.0e-4}
    integrator: {kind: hybrid_exponential, substeps: 5}
    controllers:
      - {name: adaptive, kind: adaptive, n: 3, N: 220, N_min: 40, horizon: 1.5}
      - {name: lqg, kind: lqg, V: 1.0, W: 5.5, reading: printed}
    paper:
      adaptive: {Jx: 91.73, Eu: 88000}
      lqg: {Jx: 105.5, Eu: 83000}
- id: variance-inf
  what: "noise.variance: .inf"
  command: validate
  exit: 2
  message: ["noise.variance", "finite"]
  scenario: |
    name: single_friction
    description: "Paper 4.1: Table 2 friction on body 3, adaptive LQR vs LQG, T = 8 s"
    duration: 8.0
    omega_d: 10.0
    Ts: 0.005
    plant:
      kind: lumped_chain
      inertias: [5.56e-2, 0.1, 0.1, 1.2114]
      stiffness: [200.0, 200.0, 200.0]
      damping: [1.0, 1.0, 1.0]
    friction:
      - body: 3
        stages:
          - {t_start: 0.0, kind: stribeck, T_C: 60.0, T_B: 190.0, c_v: 0.05, f_T: 0.001, phi_c: 1.0e-4}
    noise: {variance: .inf, distribution: uniform, seed: 0}
    cost: {R: 1.0e-4}
    integrator: {kind: hybrid_exponential, substeps: 5}
    controllers:
      - {name: adaptive, kind: adaptive, n: 3, N: 220, N_min: 40, horizon: 1.5}
      - {name: lqg, kind: lqg, V: 1.0, W: 5.5, reading: printed}
    paper:
      adaptive: {Jx: 91.73, Eu: 88000}
      lqg: {Jx: 105.5, Eu: 83000}
- id: stiffness-nan
  what: "plant.stiffness.1: .nan"
  command: validate
  exit: 2
  message: ["plant.stiffness.1", "finite"]
  scenario: |
    name: single_friction
    description: "Paper 4.1: Table 2 friction on body 3, adaptive LQR vs LQG, T = 8 s"
    duration: 8.0
    omega_d: 10.0
    Ts: 0.005
    plant:
      kind: lumped_chain
      inertias: [5.56e-2, 0.1, 0.1, 1.2114]
      stiffness: [200.0, .nan, 200.0]
      damping: [1.0, 1.0, 1.0]
    friction:
      - body: 3
        stages:
          - {t_start: 0.0, kind: stribeck, T_C: 60.0, T_B: 190.0, c_v: 0.05, f_T: 0.001, phi_c: 1.0e-4}
    noise: {variance: 0.0, distribution: uniform, seed: 0}
    cost: {R: 1.0e-4}
    integrator: {kind: hybrid_exponential, substeps: 5}
    controllers:
      - {name: adaptive, kind: adaptive, n: 3, N: 220, N_min: 40, horizon: 1.5}
      - {name: lqg, kind: lqg, V: 1.0, W: 5.5, reading: printed}
    paper:
      adaptive: {Jx: 91.73, Eu: 88000}
      lqg: {Jx: 105.5, Eu: 83000}

# ---- schema: checks across fields (the message names the field at fault)
- id: stiffness-length
  what: "four inertias but two springs"
  command: validate
  exit: 2
  message: ["plant.stiffness", "3"]
  scenario: |
    name: single_friction
    description: "Paper 4.1: Table 2 friction on body 3, adaptive LQR vs LQG, T = 8 s"
    duration: 8.0
    omega_d: 10.0
    Ts: 0.005
    plant:
      kind: lumped_chain
      inertias: [5.56e-2, 0.1, 0.1, 1.2114]
      stiffness: [200.0, 200.0]
      damping: [1.0, 1.0, 1.0]
    friction:
      - body: 3
        stages:
          - {t_start: 0.0, kind: stribeck, T_C: 60.0, T_B: 190.0, c_v: 0.05, f_T: 0.001, phi_c: 1.0e-4}
    noise: {variance: 0.0, distribution: uniform, seed: 0}
    cost: {R: 1.0e-4}
    integrator: {kind: hybrid_exponential, substeps: 5}
    controllers:
      - {name: adaptive, kind: adaptive, n: 3, N: 220, N_min: 40, horizon: 1.5}
      - {name: lqg, kind: lqg, V: 1.0, W: 5.5, reading: printed}
    paper:
      adaptive: {Jx: 91.73, Eu: 88000}
      lqg: {Jx: 105.5, Eu: 83000}
- id: one-body
  what: "a chain of one body"
  command: validate
  exit: 2
  message: ["plant.inertias", "at least 2"]
  scenario: |
    name: single_friction
    description: "Paper 4.1: Table 2 friction on body 3, adaptive LQR vs LQG, T = 8 s"
    duration: 8.0
    omega_d: 10.0
    Ts: 0.005
    plant:
      kind: lumped_chain
      inertias: [5.56e-2]
      stiffness: []
      damping: []
    friction:
      - body: 0
        stages:
          - {t_start: 0.0, kind: stribeck, T_C: 60.0, T_B: 190.0, c_v: 0.05, f_T: 0.001, phi_c: 1.0e-4}
    noise: {variance: 0.0, distribution: uniform, seed: 0}
    cost: {R: 1.0e-4}
    integrator: {kind: hybrid_exponential, substeps: 5}
    controllers:
      - {name: adaptive, kind: adaptive, n: 3, N: 220, N_min: 40, horizon: 1.5}
      - {name: lqg, kind: lqg, V: 1.0, W: 5.5, reading: printed}
    paper:
      adaptive: {Jx: 91.73, Eu: 88000}
      lqg: {Jx: 105.5, Eu: 83000}
- id: Q_diag-length
  what: "cost.Q_diag with 8 values for 4 bodies (needs 9)"
  command: validate
  exit: 2
  message: ["cost.Q_diag", "9"]
  scenario: |
    name: single_friction
    description: "Paper 4.1: Table 2 friction on body 3, adaptive LQR vs LQG, T = 8 s"
    duration: 8.0
    omega_d: 10.0
    Ts: 0.005
    plant:
      kind: lumped_chain
      inertias: [5.56e-2, 0.1, 0.1, 1.2114]
      stiffness: [200.0, 200.0, 200.0]
      damping: [1.0, 1.0, 1.0]
    friction:
      - body: 3
        stages:
          - {t_start: 0.0, kind: stribeck, T_C: 60.0, T_B: 190.0, c_v: 0.05, f_T: 0.001, phi_c: 1.0e-4}
    noise: {variance: 0.0, distribution: uniform, seed: 0}
    cost: {R: 1.0e-4, Q_diag: [1, 1, 1, 1, 1, 1, 1, 1]}
    integrator: {kind: hybrid_exponential, substeps: 5}
    controllers:
      - {name: adaptive, kind: adaptive, n: 3, N: 220, N_min: 40, horizon: 1.5}
      - {name: lqg, kind: lqg, V: 1.0, W: 5.5, reading: printed}
    paper:
      adaptive: {Jx: 91.73, Eu: 88000}
      lqg: {Jx: 105.5, Eu: 83000}
- id: friction-body-out-of-range
  what: "friction on body 4 of a 4-body chain (0..3)"
  command: validate
  exit: 2
  message: ["friction.0.body", "4"]
  scenario: |
    name: single_friction
    description: "Paper 4.1: Table 2 friction on body 3, adaptive LQR vs LQG, T = 8 s"
    duration: 8.0
    omega_d: 10.0
    Ts: 0.005
    plant:
      kind: lumped_chain
      inertias: [5.56e-2, 0.1, 0.1, 1.2114]
      stiffness: [200.0, 200.0, 200.0]
      damping: [1.0, 1.0, 1.0]
    friction:
      - body: 4
        stages:
          - {t_start: 0.0, kind: stribeck, T_C: 60.0, T_B: 190.0, c_v: 0.05, f_T: 0.001, phi_c: 1.0e-4}
    noise: {variance: 0.0, distribution: uniform, seed: 0}
    cost: {R: 1.0e-4}
    integrator: {kind: hybrid_exponential, substeps: 5}
    controllers:
      - {name: adaptive, kind: adaptive, n: 3, N: 220, N_min: 40, horizon: 1.5}
      - {name: lqg, kind: lqg, V: 1.0, W: 5.5, reading: printed}
    paper:
      adaptive: {Jx: 91.73, Eu: 88000}
      lqg: {Jx: 105.5, Eu: 83000}
- id: two-frictions-one-body
  what: "two frictions on body 3"
  command: validate
  exit: 2
  message: ["friction.1.body", "one friction"]
  scenario: |
    name: single_friction
    description: "Paper 4.1: Table 2 friction on body 3, adaptive LQR vs LQG, T = 8 s"
    duration: 8.0
    omega_d: 10.0
    Ts: 0.005
    plant:
      kind: lumped_chain
      inertias: [5.56e-2, 0.1, 0.1, 1.2114]
      stiffness: [200.0, 200.0, 200.0]
      damping: [1.0, 1.0, 1.0]
    friction:
      - body: 3
        stages:
          - {t_start: 0.0, kind: stribeck, T_C: 60.0, T_B: 190.0, c_v: 0.05, f_T: 0.001, phi_c: 1.0e-4}
      - body: 3
        stages:
          - {t_start: 0.0, kind: stribeck, T_C: 60.0, T_B: 190.0, c_v: 0.05, f_T: 0.001, phi_c: 1.0e-4}
    noise: {variance: 0.0, distribution: uniform, seed: 0}
    cost: {R: 1.0e-4}
    integrator: {kind: hybrid_exponential, substeps: 5}
    controllers:
      - {name: adaptive, kind: adaptive, n: 3, N: 220, N_min: 40, horizon: 1.5}
      - {name: lqg, kind: lqg, V: 1.0, W: 5.5, reading: printed}
    paper:
      adaptive: {Jx: 91.73, Eu: 88000}
      lqg: {Jx: 105.5, Eu: 83000}
- id: duplicate-controller-names
  what: "two controllers named adaptive"
  command: validate
  exit: 2
  message: ["controllers.1.name", "unique"]
  scenario: |
    name: single_friction
    description: "Paper 4.1: Table 2 friction on body 3, adaptive LQR vs LQG, T = 8 s"
    duration: 8.0
    omega_d: 10.0
    Ts: 0.005
    plant:
      kind: lumped_chain
      inertias: [5.56e-2, 0.1, 0.1, 1.2114]
      stiffness: [200.0, 200.0, 200.0]
      damping: [1.0, 1.0, 1.0]
    friction:
      - body: 3
        stages:
          - {t_start: 0.0, kind: stribeck, T_C: 60.0, T_B: 190.0, c_v: 0.05, f_T: 0.001, phi_c: 1.0e-4}
    noise: {variance: 0.0, distribution: uniform, seed: 0}
    cost: {R: 1.0e-4}
    integrator: {kind: hybrid_exponential, substeps: 5}
    controllers:
      - {name: adaptive, kind: adaptive, n: 3, N: 220, N_min: 40, horizon: 1.5}
      - {name: adaptive, kind: lqg, V: 1.0, W: 5.5, reading: printed}
    paper:
      adaptive: {Jx: 91.73, Eu: 88000}
- id: duration-not-whole-samples
  what: "duration 8.001 s is not a whole number of 5 ms samples"
  command: validate
  exit: 2
  message: ["duration", "whole number"]
  scenario: |
    name: single_friction
    description: "Paper 4.1: Table 2 friction on body 3, adaptive LQR vs LQG, T = 8 s"
    duration: 8.001
    omega_d: 10.0
    Ts: 0.005
    plant:
      kind: lumped_chain
      inertias: [5.56e-2, 0.1, 0.1, 1.2114]
      stiffness: [200.0, 200.0, 200.0]
      damping: [1.0, 1.0, 1.0]
    friction:
      - body: 3
        stages:
          - {t_start: 0.0, kind: stribeck, T_C: 60.0, T_B: 190.0, c_v: 0.05, f_T: 0.001, phi_c: 1.0e-4}
    noise: {variance: 0.0, distribution: uniform, seed: 0}
    cost: {R: 1.0e-4}
    integrator: {kind: hybrid_exponential, substeps: 5}
    controllers:
      - {name: adaptive, kind: adaptive, n: 3, N: 220, N_min: 40, horizon: 1.5}
      - {name: lqg, kind: lqg, V: 1.0, W: 5.5, reading: printed}
    paper:
      adaptive: {Jx: 91.73, Eu: 88000}
      lqg: {Jx: 105.5, Eu: 83000}
- id: N-below-n-plus-1
  what: "window N = 3 for AR order n = 3 (N >= n + 1)"
  command: validate
  exit: 2
  message: ["controllers.0.N", "n + 1"]
  scenario: |
    name: single_friction
    description: "Paper 4.1: Table 2 friction on body 3, adaptive LQR vs LQG, T = 8 s"
    duration: 8.0
    omega_d: 10.0
    Ts: 0.005
    plant:
      kind: lumped_chain
      inertias: [5.56e-2, 0.1, 0.1, 1.2114]
      stiffness: [200.0, 200.0, 200.0]
      damping: [1.0, 1.0, 1.0]
    friction:
      - body: 3
        stages:
          - {t_start: 0.0, kind: stribeck, T_C: 60.0, T_B: 190.0, c_v: 0.05, f_T: 0.001, phi_c: 1.0e-4}
    noise: {variance: 0.0, distribution: uniform, seed: 0}
    cost: {R: 1.0e-4}
    integrator: {kind: hybrid_exponential, substeps: 5}
    controllers:
      - {name: adaptive, kind: adaptive, n: 3, N: 3, N_min: 40, horizon: 1.5}
      - {name: lqg, kind: lqg, V: 1.0, W: 5.5, reading: printed}
    paper:
      adaptive: {Jx: 91.73, Eu: 88000}
      lqg: {Jx: 105.5, Eu: 83000}
- id: N_min-above-N
  what: "N_min = 300 > N = 220"
  command: validate
  exit: 2
  message: ["controllers.0.N_min", "N_min <= N"]
  scenario: |
    name: single_friction
    description: "Paper 4.1: Table 2 friction on body 3, adaptive LQR vs LQG, T = 8 s"
    duration: 8.0
    omega_d: 10.0
    Ts: 0.005
    plant:
      kind: lumped_chain
      inertias: [5.56e-2, 0.1, 0.1, 1.2114]
      stiffness: [200.0, 200.0, 200.0]
      damping: [1.0, 1.0, 1.0]
    friction:
      - body: 3
        stages:
          - {t_start: 0.0, kind: stribeck, T_C: 60.0, T_B: 190.0, c_v: 0.05, f_T: 0.001, phi_c: 1.0e-4}
    noise: {variance: 0.0, distribution: uniform, seed: 0}
    cost: {R: 1.0e-4}
    integrator: {kind: hybrid_exponential, substeps: 5}
    controllers:
      - {name: adaptive, kind: adaptive, n: 3, N: 220, N_min: 300, horizon: 1.5}
      - {name: lqg, kind: lqg, V: 1.0, W: 5.5, reading: printed}
    paper:
      adaptive: {Jx: 91.73, Eu: 88000}
      lqg: {Jx: 105.5, Eu: 83000}
- id: N_min-not-above-n
  what: "N_min = 3 = n (needs n < N_min)"
  command: validate
  exit: 2
  message: ["controllers.0.N_min", "n < N_min"]
  scenario: |
    name: single_friction
    description: "Paper 4.1: Table 2 friction on body 3, adaptive LQR vs LQG, T = 8 s"
    duration: 8.0
    omega_d: 10.0
    Ts: 0.005
    plant:
      kind: lumped_chain
      inertias: [5.56e-2, 0.1, 0.1, 1.2114]
      stiffness: [200.0, 200.0, 200.0]
      damping: [1.0, 1.0, 1.0]
    friction:
      - body: 3
        stages:
          - {t_start: 0.0, kind: stribeck, T_C: 60.0, T_B: 190.0, c_v: 0.05, f_T: 0.001, phi_c: 1.0e-4}
    noise: {variance: 0.0, distribution: uniform, seed: 0}
    cost: {R: 1.0e-4}
    integrator: {kind: hybrid_exponential, substeps: 5}
    controllers:
      - {name: adaptive, kind: adaptive, n: 3, N: 220, N_min: 3, horizon: 1.5}
      - {name: lqg, kind: lqg, V: 1.0, W: 5.5, reading: printed}
    paper:
      adaptive: {Jx: 91.73, Eu: 88000}
      lqg: {Jx: 105.5, Eu: 83000}
- id: stage-not-at-0
  what: "the first stage starts at 0.5 s"
  command: validate
  exit: 2
  message: ["friction.0.stages.0.t_start", "0"]
  scenario: |
    name: single_friction
    description: "Paper 4.1: Table 2 friction on body 3, adaptive LQR vs LQG, T = 8 s"
    duration: 8.0
    omega_d: 10.0
    Ts: 0.005
    plant:
      kind: lumped_chain
      inertias: [5.56e-2, 0.1, 0.1, 1.2114]
      stiffness: [200.0, 200.0, 200.0]
      damping: [1.0, 1.0, 1.0]
    friction:
      - body: 3
        stages:
          - {t_start: 0.5, kind: stribeck, T_C: 60.0, T_B: 190.0, c_v: 0.05, f_T: 0.001, phi_c: 1.0e-4}
    noise: {variance: 0.0, distribution: uniform, seed: 0}
    cost: {R: 1.0e-4}
    integrator: {kind: hybrid_exponential, substeps: 5}
    controllers:
      - {name: adaptive, kind: adaptive, n: 3, N: 220, N_min: 40, horizon: 1.5}
      - {name: lqg, kind: lqg, V: 1.0, W: 5.5, reading: printed}
    paper:
      adaptive: {Jx: 91.73, Eu: 88000}
      lqg: {Jx: 105.5, Eu: 83000}
- id: stage-not-increasing
  what: "two stages both starting at 0.0"
  command: validate
  exit: 2
  message: ["friction.0.stages.1.t_start", "increase"]
  scenario: |
    name: single_friction
    description: "Paper 4.1: Table 2 friction on body 3, adaptive LQR vs LQG, T = 8 s"
    duration: 8.0
    omega_d: 10.0
    Ts: 0.005
    plant:
      kind: lumped_chain
      inertias: [5.56e-2, 0.1, 0.1, 1.2114]
      stiffness: [200.0, 200.0, 200.0]
      damping: [1.0, 1.0, 1.0]
    friction:
      - body: 3
        stages:
          - {t_start: 0.0, kind: stribeck, T_C: 60.0, T_B: 190.0, c_v: 0.05, f_T: 0.001, phi_c: 1.0e-4}
          - {t_start: 0.0, kind: stribeck, T_C: 45.0, T_B: 190.0, c_v: 0.05, f_T: 0.001, phi_c: 1.0e-4}
    noise: {variance: 0.0, distribution: uniform, seed: 0}
    cost: {R: 1.0e-4}
    integrator: {kind: hybrid_exponential, substeps: 5}
    controllers:
      - {name: adaptive, kind: adaptive, n: 3, N: 220, N_min: 40, horizon: 1.5}
      - {name: lqg, kind: lqg, V: 1.0, W: 5.5, reading: printed}
    paper:
      adaptive: {Jx: 91.73, Eu: 88000}
      lqg: {Jx: 105.5, Eu: 83000}
- id: substeps-over-bound
  what: "integrator.substeps: 5000 (at most 1000)"
  command: validate
  exit: 2
  message: ["integrator.substeps", "1000"]
  scenario: |
    name: single_friction
    description: "Paper 4.1: Table 2 friction on body 3, adaptive LQR vs LQG, T = 8 s"
    duration: 8.0
    omega_d: 10.0
    Ts: 0.005
    plant:
      kind: lumped_chain
      inertias: [5.56e-2, 0.1, 0.1, 1.2114]
      stiffness: [200.0, 200.0, 200.0]
      damping: [1.0, 1.0, 1.0]
    friction:
      - body: 3
        stages:
          - {t_start: 0.0, kind: stribeck, T_C: 60.0, T_B: 190.0, c_v: 0.05, f_T: 0.001, phi_c: 1.0e-4}
    noise: {variance: 0.0, distribution: uniform, seed: 0}
    cost: {R: 1.0e-4}
    integrator: {kind: hybrid_exponential, substeps: 5000}
    controllers:
      - {name: adaptive, kind: adaptive, n: 3, N: 220, N_min: 40, horizon: 1.5}
      - {name: lqg, kind: lqg, V: 1.0, W: 5.5, reading: printed}
    paper:
      adaptive: {Jx: 91.73, Eu: 88000}
      lqg: {Jx: 105.5, Eu: 83000}

# ---- strict types: a number is a YAML number, an integer an integer
- id: duration-bool
  what: "duration: true"
  command: validate
  exit: 2
  message: ["duration", "valid number"]
  scenario: |
    name: single_friction
    description: "Paper 4.1: Table 2 friction on body 3, adaptive LQR vs LQG, T = 8 s"
    duration: true
    omega_d: 10.0
    Ts: 0.005
    plant:
      kind: lumped_chain
      inertias: [5.56e-2, 0.1, 0.1, 1.2114]
      stiffness: [200.0, 200.0, 200.0]
      damping: [1.0, 1.0, 1.0]
    friction:
      - body: 3
        stages:
          - {t_start: 0.0, kind: stribeck, T_C: 60.0, T_B: 190.0, c_v: 0.05, f_T: 0.001, phi_c: 1.0e-4}
    noise: {variance: 0.0, distribution: uniform, seed: 0}
    cost: {R: 1.0e-4}
    integrator: {kind: hybrid_exponential, substeps: 5}
    controllers:
      - {name: adaptive, kind: adaptive, n: 3, N: 220, N_min: 40, horizon: 1.5}
      - {name: lqg, kind: lqg, V: 1.0, W: 5.5, reading: printed}
    paper:
      adaptive: {Jx: 91.73, Eu: 88000}
      lqg: {Jx: 105.5, Eu: 83000}
- id: duration-quoted
  what: "duration: \"8.0\" (a string)"
  command: validate
  exit: 2
  message: ["duration", "valid number"]
  scenario: |
    name: single_friction
    description: "Paper 4.1: Table 2 friction on body 3, adaptive LQR vs LQG, T = 8 s"
    duration: "8.0"
    omega_d: 10.0
    Ts: 0.005
    plant:
      kind: lumped_chain
      inertias: [5.56e-2, 0.1, 0.1, 1.2114]
      stiffness: [200.0, 200.0, 200.0]
      damping: [1.0, 1.0, 1.0]
    friction:
      - body: 3
        stages:
          - {t_start: 0.0, kind: stribeck, T_C: 60.0, T_B: 190.0, c_v: 0.05, f_T: 0.001, phi_c: 1.0e-4}
    noise: {variance: 0.0, distribution: uniform, seed: 0}
    cost: {R: 1.0e-4}
    integrator: {kind: hybrid_exponential, substeps: 5}
    controllers:
      - {name: adaptive, kind: adaptive, n: 3, N: 220, N_min: 40, horizon: 1.5}
      - {name: lqg, kind: lqg, V: 1.0, W: 5.5, reading: printed}
    paper:
      adaptive: {Jx: 91.73, Eu: 88000}
      lqg: {Jx: 105.5, Eu: 83000}
- id: n-quoted
  what: "controllers.0.n: \"3\" (a string)"
  command: validate
  exit: 2
  message: ["controllers.0.n", "valid integer"]
  scenario: |
    name: single_friction
    description: "Paper 4.1: Table 2 friction on body 3, adaptive LQR vs LQG, T = 8 s"
    duration: 8.0
    omega_d: 10.0
    Ts: 0.005
    plant:
      kind: lumped_chain
      inertias: [5.56e-2, 0.1, 0.1, 1.2114]
      stiffness: [200.0, 200.0, 200.0]
      damping: [1.0, 1.0, 1.0]
    friction:
      - body: 3
        stages:
          - {t_start: 0.0, kind: stribeck, T_C: 60.0, T_B: 190.0, c_v: 0.05, f_T: 0.001, phi_c: 1.0e-4}
    noise: {variance: 0.0, distribution: uniform, seed: 0}
    cost: {R: 1.0e-4}
    integrator: {kind: hybrid_exponential, substeps: 5}
    controllers:
      - {name: adaptive, kind: adaptive, n: "3", N: 220, N_min: 40, horizon: 1.5}
      - {name: lqg, kind: lqg, V: 1.0, W: 5.5, reading: printed}
    paper:
      adaptive: {Jx: 91.73, Eu: 88000}
      lqg: {Jx: 105.5, Eu: 83000}
- id: seed-bool
  what: "noise.seed: true"
  command: validate
  exit: 2
  message: ["noise.seed", "valid integer"]
  scenario: |
    name: single_friction
    description: "Paper 4.1: Table 2 friction on body 3, adaptive LQR vs LQG, T = 8 s"
    duration: 8.0
    omega_d: 10.0
    Ts: 0.005
    plant:
      kind: lumped_chain
      inertias: [5.56e-2, 0.1, 0.1, 1.2114]
      stiffness: [200.0, 200.0, 200.0]
      damping: [1.0, 1.0, 1.0]
    friction:
      - body: 3
        stages:
          - {t_start: 0.0, kind: stribeck, T_C: 60.0, T_B: 190.0, c_v: 0.05, f_T: 0.001, phi_c: 1.0e-4}
    noise: {variance: 0.0, distribution: uniform, seed: true}
    cost: {R: 1.0e-4}
    integrator: {kind: hybrid_exponential, substeps: 5}
    controllers:
      - {name: adaptive, kind: adaptive, n: 3, N: 220, N_min: 40, horizon: 1.5}
      - {name: lqg, kind: lqg, V: 1.0, W: 5.5, reading: printed}
    paper:
      adaptive: {Jx: 91.73, Eu: 88000}
      lqg: {Jx: 105.5, Eu: 83000}
- id: n-float
  what: "controllers.0.n: 3.0 (a float for an int)"
  command: validate
  exit: 2
  message: ["controllers.0.n", "valid integer"]
  scenario: |
    name: single_friction
    description: "Paper 4.1: Table 2 friction on body 3, adaptive LQR vs LQG, T = 8 s"
    duration: 8.0
    omega_d: 10.0
    Ts: 0.005
    plant:
      kind: lumped_chain
      inertias: [5.56e-2, 0.1, 0.1, 1.2114]
      stiffness: [200.0, 200.0, 200.0]
      damping: [1.0, 1.0, 1.0]
    friction:
      - body: 3
        stages:
          - {t_start: 0.0, kind: stribeck, T_C: 60.0, T_B: 190.0, c_v: 0.05, f_T: 0.001, phi_c: 1.0e-4}
    noise: {variance: 0.0, distribution: uniform, seed: 0}
    cost: {R: 1.0e-4}
    integrator: {kind: hybrid_exponential, substeps: 5}
    controllers:
      - {name: adaptive, kind: adaptive, n: 3.0, N: 220, N_min: 40, horizon: 1.5}
      - {name: lqg, kind: lqg, V: 1.0, W: 5.5, reading: printed}
    paper:
      adaptive: {Jx: 91.73, Eu: 88000}
      lqg: {Jx: 105.5, Eu: 83000}
- id: body-quoted
  what: "friction.0.body: \"3\""
  command: validate
  exit: 2
  message: ["friction.0.body", "valid integer"]
  scenario: |
    name: single_friction
    description: "Paper 4.1: Table 2 friction on body 3, adaptive LQR vs LQG, T = 8 s"
    duration: 8.0
    omega_d: 10.0
    Ts: 0.005
    plant:
      kind: lumped_chain
      inertias: [5.56e-2, 0.1, 0.1, 1.2114]
      stiffness: [200.0, 200.0, 200.0]
      damping: [1.0, 1.0, 1.0]
    friction:
      - body: "3"
        stages:
          - {t_start: 0.0, kind: stribeck, T_C: 60.0, T_B: 190.0, c_v: 0.05, f_T: 0.001, phi_c: 1.0e-4}
    noise: {variance: 0.0, distribution: uniform, seed: 0}
    cost: {R: 1.0e-4}
    integrator: {kind: hybrid_exponential, substeps: 5}
    controllers:
      - {name: adaptive, kind: adaptive, n: 3, N: 220, N_min: 40, horizon: 1.5}
      - {name: lqg, kind: lqg, V: 1.0, W: 5.5, reading: printed}
    paper:
      adaptive: {Jx: 91.73, Eu: 88000}
      lqg: {Jx: 105.5, Eu: 83000}

# ---- YAML readings a person could mistake
- id: yaml-duplicate-key
  what: "duration given twice in one mapping (the second would win silently)"
  command: validate
  exit: 2
  message: ["duplicate key", "duration"]
  scenario: |
    name: single_friction
    description: "Paper 4.1: Table 2 friction on body 3, adaptive LQR vs LQG, T = 8 s"
    duration: 8.0
    omega_d: 10.0
    Ts: 0.005
    duration: 9.0
    plant:
      kind: lumped_chain
      inertias: [5.56e-2, 0.1, 0.1, 1.2114]
      stiffness: [200.0, 200.0, 200.0]
      damping: [1.0, 1.0, 1.0]
    friction:
      - body: 3
        stages:
          - {t_start: 0.0, kind: stribeck, T_C: 60.0, T_B: 190.0, c_v: 0.05, f_T: 0.001, phi_c: 1.0e-4}
    noise: {variance: 0.0, distribution: uniform, seed: 0}
    cost: {R: 1.0e-4}
    integrator: {kind: hybrid_exponential, substeps: 5}
    controllers:
      - {name: adaptive, kind: adaptive, n: 3, N: 220, N_min: 40, horizon: 1.5}
      - {name: lqg, kind: lqg, V: 1.0, W: 5.5, reading: printed}
    paper:
      adaptive: {Jx: 91.73, Eu: 88000}
      lqg: {Jx: 105.5, Eu: 83000}
- id: yaml-leading-zero
  what: "seed: 010 (octal 8 in YAML 1.1, 10 to a person)"
  command: validate
  exit: 2
  message: ["leading zero"]
  scenario: |
    name: single_friction
    description: "Paper 4.1: Table 2 friction on body 3, adaptive LQR vs LQG, T = 8 s"
    duration: 8.0
    omega_d: 10.0
    Ts: 0.005
    plant:
      kind: lumped_chain
      inertias: [5.56e-2, 0.1, 0.1, 1.2114]
      stiffness: [200.0, 200.0, 200.0]
      damping: [1.0, 1.0, 1.0]
    friction:
      - body: 3
        stages:
          - {t_start: 0.0, kind: stribeck, T_C: 60.0, T_B: 190.0, c_v: 0.05, f_T: 0.001, phi_c: 1.0e-4}
    noise: {variance: 0.0, distribution: uniform, seed: 010}
    cost: {R: 1.0e-4}
    integrator: {kind: hybrid_exponential, substeps: 5}
    controllers:
      - {name: adaptive, kind: adaptive, n: 3, N: 220, N_min: 40, horizon: 1.5}
      - {name: lqg, kind: lqg, V: 1.0, W: 5.5, reading: printed}
    paper:
      adaptive: {Jx: 91.73, Eu: 88000}
      lqg: {Jx: 105.5, Eu: 83000}
- id: yaml-merge-key
  what: "a merge key <<: in the noise mapping"
  command: validate
  exit: 2
  message: ["merge key"]
  scenario: |
    name: single_friction
    description: "Paper 4.1: Table 2 friction on body 3, adaptive LQR vs LQG, T = 8 s"
    duration: 8.0
    omega_d: 10.0
    Ts: 0.005
    plant:
      kind: lumped_chain
      inertias: [5.56e-2, 0.1, 0.1, 1.2114]
      stiffness: [200.0, 200.0, 200.0]
      damping: [1.0, 1.0, 1.0]
    friction:
      - body: 3
        stages:
          - {t_start: 0.0, kind: stribeck, T_C: 60.0, T_B: 190.0, c_v: 0.05, f_T: 0.001, phi_c: 1.0e-4}
    defaults: &d {variance: 0.0, distribution: uniform}
    noise:
      <<: *d
      seed: 0
    cost: {R: 1.0e-4}
    integrator: {kind: hybrid_exponential, substeps: 5}
    controllers:
      - {name: adaptive, kind: adaptive, n: 3, N: 220, N_min: 40, horizon: 1.5}
      - {name: lqg, kind: lqg, V: 1.0, W: 5.5, reading: printed}
    paper:
      adaptive: {Jx: 91.73, Eu: 88000}
      lqg: {Jx: 105.5, Eu: 83000}
- id: yaml-exponent-without-dot
  what: "Ts: 5e-3 is a number (YAML 1.1 would read a string): accepted"
  command: validate
  exit: 0
  message: ["ok"]
  scenario: |
    name: single_friction
    description: "Paper 4.1: Table 2 friction on body 3, adaptive LQR vs LQG, T = 8 s"
    duration: 8.0
    omega_d: 10.0
    Ts: 5e-3
    plant:
      kind: lumped_chain
      inertias: [5.56e-2, 0.1, 0.1, 1.2114]
      stiffness: [200.0, 200.0, 200.0]
      damping: [1.0, 1.0, 1.0]
    friction:
      - body: 3
        stages:
          - {t_start: 0.0, kind: stribeck, T_C: 60.0, T_B: 190.0, c_v: 0.05, f_T: 0.001, phi_c: 1.0e-4}
    noise: {variance: 0.0, distribution: uniform, seed: 0}
    cost: {R: 1.0e-4}
    integrator: {kind: hybrid_exponential, substeps: 5}
    controllers:
      - {name: adaptive, kind: adaptive, n: 3, N: 220, N_min: 40, horizon: 1.5}
      - {name: lqg, kind: lqg, V: 1.0, W: 5.5, reading: printed}
    paper:
      adaptive: {Jx: 91.73, Eu: 88000}
      lqg: {Jx: 105.5, Eu: 83000}
- id: yaml-name-no
  what: "name: no is the string 'no' (YAML 1.1 would read false): accepted"
  command: validate
  exit: 0
  message: ["ok"]
  scenario: |
    name: no
    description: "Paper 4.1: Table 2 friction on body 3, adaptive LQR vs LQG, T = 8 s"
    duration: 8.0
    omega_d: 10.0
    Ts: 0.005
    plant:
      kind: lumped_chain
      inertias: [5.56e-2, 0.1, 0.1, 1.2114]
      stiffness: [200.0, 200.0, 200.0]
      damping: [1.0, 1.0, 1.0]
    friction:
      - body: 3
        stages:
          - {t_start: 0.0, kind: stribeck, T_C: 60.0, T_B: 190.0, c_v: 0.05, f_T: 0.001, phi_c: 1.0e-4}
    noise: {variance: 0.0, distribution: uniform, seed: 0}
    cost: {R: 1.0e-4}
    integrator: {kind: hybrid_exponential, substeps: 5}
    controllers:
      - {name: adaptive, kind: adaptive, n: 3, N: 220, N_min: 40, horizon: 1.5}
      - {name: lqg, kind: lqg, V: 1.0, W: 5.5, reading: printed}
    paper:
      adaptive: {Jx: 91.73, Eu: 88000}
      lqg: {Jx: 105.5, Eu: 83000}

# ---- file-level problems
- id: file-binary
  what: "a binary file (NUL and control bytes)"
  command: validate
  exit: 2
  message: ["case.yaml", "UTF-8"]
  raw_hex: 6e616d653a20780000010203040a6475726174696f6e3a20382e300a
- id: file-utf16-bom
  what: "UTF-16 (little endian) with a byte-order mark: read, as YAML 1.2 5.2 asks, then refused for what it lacks"
  command: validate
  exit: 2
  message: ["case.yaml", "friction: field required", "controllers: field required"]
  raw_hex: fffe6e0061006d0065003a002000730069006e0067006c0065005f006600720069006300740069006f006e000a006400750072006100740069006f006e003a00200038002e0030000a00
- id: file-latin1
  what: "latin-1 bytes (caf\\xe9 in the description)"
  command: validate
  exit: 2
  message: ["case.yaml", "UTF-8"]
  raw_hex: 6e616d653a2073696e676c655f6672696374696f6e0a6465736372697074696f6e3a2022436166e92074657374220a6475726174696f6e3a20382e300a6f6d6567615f643a2031302e300a54733a20302e3030350a706c616e743a0a20206b696e643a206c756d7065645f636861696e0a2020696e6572746961733a205b352e3536652d322c20302e312c20302e312c20312e323131345d0a202073746966666e6573733a205b3230302e302c203230302e302c203230302e305d0a202064616d70696e673a205b312e302c20312e302c20312e305d0a6672696374696f6e3a0a20202d20626f64793a20330a202020207374616765733a0a2020202020202d207b745f73746172743a20302e302c206b696e643a20737472696265636b2c20545f433a2036302e302c20545f423a203139302e302c20635f763a20302e30352c20665f543a20302e3030312c207068695f633a20312e30652d347d0a6e6f6973653a207b76617269616e63653a20302e302c20646973747269627574696f6e3a20756e69666f726d2c20736565643a20307d0a636f73743a207b523a20312e30652d347d0a696e7465677261746f723a207b6b696e643a206879627269645f6578706f6e656e7469616c2c2073756273746570733a20357d0a636f6e74726f6c6c6572733a0a20202d207b6e616d653a2061646170746976652c206b696e643a2061646170746976652c206e3a20332c204e3a203232302c204e5f6d696e3a2034302c20686f72697a6f6e3a20312e357d0a20202d207b6e616d653a206c71672c206b696e643a206c71672c20563a20312e302c20573a20352e352c2072656164696e673a207072696e7465647d0a70617065723a0a202061646170746976653a207b4a783a2039312e37332c2045753a2038383030307d0a20206c71673a207b4a783a203130352e352c2045753a2038333030307d0a
- id: file-nested
  what: "50 000 nested brackets"
  command: validate
  exit: 2
  message: ["case.yaml", "nested"]
  scenario: |
    {{repeat 50000 [}}
- id: file-empty
  what: "an empty file"
  command: validate
  exit: 2
  message: ["case.yaml", "empty"]
  scenario: ""
- id: file-list
  what: "a YAML list instead of a mapping"
  command: validate
  exit: 2
  message: ["case.yaml", "mapping"]
  scenario: |
    - name: single_friction
    - duration: 8.0
- id: file-tabs
  what: "a tab indents the plant's keys (line 7)"
  command: validate
  exit: 2
  message: ["case.yaml", "tab", "line 7"]
  scenario: |
    name: single_friction
    description: "Paper 4.1: Table 2 friction on body 3, adaptive LQR vs LQG, T = 8 s"
    duration: 8.0
    omega_d: 10.0
    Ts: 0.005
    plant:
    	kind: lumped_chain
      inertias: [5.56e-2, 0.1, 0.1, 1.2114]
      stiffness: [200.0, 200.0, 200.0]
      damping: [1.0, 1.0, 1.0]
    friction:
      - body: 3
        stages:
          - {t_start: 0.0, kind: stribeck, T_C: 60.0, T_B: 190.0, c_v: 0.05, f_T: 0.001, phi_c: 1.0e-4}
    noise: {variance: 0.0, distribution: uniform, seed: 0}
    cost: {R: 1.0e-4}
    integrator: {kind: hybrid_exponential, substeps: 5}
    controllers:
      - {name: adaptive, kind: adaptive, n: 3, N: 220, N_min: 40, horizon: 1.5}
      - {name: lqg, kind: lqg, V: 1.0, W: 5.5, reading: printed}
    paper:
      adaptive: {Jx: 91.73, Eu: 88000}
      lqg: {Jx: 105.5, Eu: 83000}
- id: file-python-tag
  what: "a !!python/object/apply tag (never constructed)"
  command: validate
  absent: ["{tmp}/pwned"]
  exit: 2
  message: ["case.yaml", "python/object"]
  scenario: |
    name: single_friction
    description: !!python/object/apply:os.system ["touch pwned"]
    duration: 8.0
    omega_d: 10.0
    Ts: 0.005
    plant:
      kind: lumped_chain
      inertias: [5.56e-2, 0.1, 0.1, 1.2114]
      stiffness: [200.0, 200.0, 200.0]
      damping: [1.0, 1.0, 1.0]
    friction:
      - body: 3
        stages:
          - {t_start: 0.0, kind: stribeck, T_C: 60.0, T_B: 190.0, c_v: 0.05, f_T: 0.001, phi_c: 1.0e-4}
    noise: {variance: 0.0, distribution: uniform, seed: 0}
    cost: {R: 1.0e-4}
    integrator: {kind: hybrid_exponential, substeps: 5}
    controllers:
      - {name: adaptive, kind: adaptive, n: 3, N: 220, N_min: 40, horizon: 1.5}
      - {name: lqg, kind: lqg, V: 1.0, W: 5.5, reading: printed}
    paper:
      adaptive: {Jx: 91.73, Eu: 88000}
      lqg: {Jx: 105.5, Eu: 83000}
- id: file-too-large
  what: "a 2 MB file (a comment line of 2 000 000 characters)"
  command: validate
  exit: 2
  message: ["case.yaml", "1000000"]
  scenario: |
    {{repeat 2000000 #}}
    name: single_friction
    description: "Paper 4.1: Table 2 friction on body 3, adaptive LQR vs LQG, T = 8 s"
    duration: 8.0
    omega_d: 10.0
    Ts: 0.005
    plant:
      kind: lumped_chain
      inertias: [5.56e-2, 0.1, 0.1, 1.2114]
      stiffness: [200.0, 200.0, 200.0]
      damping: [1.0, 1.0, 1.0]
    friction:
      - body: 3
        stages:
          - {t_start: 0.0, kind: stribeck, T_C: 60.0, T_B: 190.0, c_v: 0.05, f_T: 0.001, phi_c: 1.0e-4}
    noise: {variance: 0.0, distribution: uniform, seed: 0}
    cost: {R: 1.0e-4}
    integrator: {kind: hybrid_exponential, substeps: 5}
    controllers:
      - {name: adaptive, kind: adaptive, n: 3, N: 220, N_min: 40, horizon: 1.5}
      - {name: lqg, kind: lqg, V: 1.0, W: 5.5, reading: printed}
    paper:
      adaptive: {Jx: 91.73, Eu: 88000}
      lqg: {Jx: 105.5, Eu: 83000}
- id: file-missing
  what: "the scenario file does not exist"
  command: validate
  args: ["nothere.yaml"]
  exit: 2
  message: ["nothere.yaml", "cannot read"]
  scenario: |
    name: single_friction
    description: "Paper 4.1: Table 2 friction on body 3, adaptive LQR vs LQG, T = 8 s"
    duration: 8.0
    omega_d: 10.0
    Ts: 0.005
    plant:
      kind: lumped_chain
      inertias: [5.56e-2, 0.1, 0.1, 1.2114]
      stiffness: [200.0, 200.0, 200.0]
      damping: [1.0, 1.0, 1.0]
    friction:
      - body: 3
        stages:
          - {t_start: 0.0, kind: stribeck, T_C: 60.0, T_B: 190.0, c_v: 0.05, f_T: 0.001, phi_c: 1.0e-4}
    noise: {variance: 0.0, distribution: uniform, seed: 0}
    cost: {R: 1.0e-4}
    integrator: {kind: hybrid_exponential, substeps: 5}
    controllers:
      - {name: adaptive, kind: adaptive, n: 3, N: 220, N_min: 40, horizon: 1.5}
      - {name: lqg, kind: lqg, V: 1.0, W: 5.5, reading: printed}
    paper:
      adaptive: {Jx: 91.73, Eu: 88000}
      lqg: {Jx: 105.5, Eu: 83000}

# ---- names that become file and folder names
- id: name-dotdot
  what: "name: .. (the output folder would be results/..)"
  command: validate
  exit: 2
  message: ["name", "pattern"]
  scenario: |
    name: ..
    description: "Paper 4.1: Table 2 friction on body 3, adaptive LQR vs LQG, T = 8 s"
    duration: 8.0
    omega_d: 10.0
    Ts: 0.005
    plant:
      kind: lumped_chain
      inertias: [5.56e-2, 0.1, 0.1, 1.2114]
      stiffness: [200.0, 200.0, 200.0]
      damping: [1.0, 1.0, 1.0]
    friction:
      - body: 3
        stages:
          - {t_start: 0.0, kind: stribeck, T_C: 60.0, T_B: 190.0, c_v: 0.05, f_T: 0.001, phi_c: 1.0e-4}
    noise: {variance: 0.0, distribution: uniform, seed: 0}
    cost: {R: 1.0e-4}
    integrator: {kind: hybrid_exponential, substeps: 5}
    controllers:
      - {name: adaptive, kind: adaptive, n: 3, N: 220, N_min: 40, horizon: 1.5}
      - {name: lqg, kind: lqg, V: 1.0, W: 5.5, reading: printed}
    paper:
      adaptive: {Jx: 91.73, Eu: 88000}
      lqg: {Jx: 105.5, Eu: 83000}
- id: name-hidden
  what: "name: .hidden"
  command: validate
  exit: 2
  message: ["name", "pattern"]
  scenario: |
    name: .hidden
    description: "Paper 4.1: Table 2 friction on body 3, adaptive LQR vs LQG, T = 8 s"
    duration: 8.0
    omega_d: 10.0
    Ts: 0.005
    plant:
      kind: lumped_chain
      inertias: [5.56e-2, 0.1, 0.1, 1.2114]
      stiffness: [200.0, 200.0, 200.0]
      damping: [1.0, 1.0, 1.0]
    friction:
      - body: 3
        stages:
          - {t_start: 0.0, kind: stribeck, T_C: 60.0, T_B: 190.0, c_v: 0.05, f_T: 0.001, phi_c: 1.0e-4}
    noise: {variance: 0.0, distribution: uniform, seed: 0}
    cost: {R: 1.0e-4}
    integrator: {kind: hybrid_exponential, substeps: 5}
    controllers:
      - {name: adaptive, kind: adaptive, n: 3, N: 220, N_min: 40, horizon: 1.5}
      - {name: lqg, kind: lqg, V: 1.0, W: 5.5, reading: printed}
    paper:
      adaptive: {Jx: 91.73, Eu: 88000}
      lqg: {Jx: 105.5, Eu: 83000}
- id: name-slash
  what: "name: a/b"
  command: validate
  exit: 2
  message: ["name", "pattern"]
  scenario: |
    name: a/b
    description: "Paper 4.1: Table 2 friction on body 3, adaptive LQR vs LQG, T = 8 s"
    duration: 8.0
    omega_d: 10.0
    Ts: 0.005
    plant:
      kind: lumped_chain
      inertias: [5.56e-2, 0.1, 0.1, 1.2114]
      stiffness: [200.0, 200.0, 200.0]
      damping: [1.0, 1.0, 1.0]
    friction:
      - body: 3
        stages:
          - {t_start: 0.0, kind: stribeck, T_C: 60.0, T_B: 190.0, c_v: 0.05, f_T: 0.001, phi_c: 1.0e-4}
    noise: {variance: 0.0, distribution: uniform, seed: 0}
    cost: {R: 1.0e-4}
    integrator: {kind: hybrid_exponential, substeps: 5}
    controllers:
      - {name: adaptive, kind: adaptive, n: 3, N: 220, N_min: 40, horizon: 1.5}
      - {name: lqg, kind: lqg, V: 1.0, W: 5.5, reading: printed}
    paper:
      adaptive: {Jx: 91.73, Eu: 88000}
      lqg: {Jx: 105.5, Eu: 83000}
- id: sweep-name-dotdot
  what: "a sweep named .."
  command: sweep
  exit: 2
  message: ["name", "pattern"]
  sweep: |
    kind: sweep
    name: ..
    base: base.yaml
    seed: 7
    controllers: [adaptive, lqg]
    grid:
      - {name: g, path: noise.variance, values: [0.0, 50.0]}
    plots:
      - {kind: line, x: g, y: Jx, hue: controller, file: noise.png}
- id: sweep-name-slash
  what: "a sweep named a/b"
  command: sweep
  exit: 2
  message: ["name", "pattern"]
  sweep: |
    kind: sweep
    name: a/b
    base: base.yaml
    seed: 7
    controllers: [adaptive, lqg]
    grid:
      - {name: g, path: noise.variance, values: [0.0, 50.0]}
    plots:
      - {kind: line, x: g, y: Jx, hue: controller, file: noise.png}
- id: sweep-plot-file-parent
  what: "a plot file ../x.png outside the output folder"
  command: sweep
  exit: 2
  message: ["plots.0.file", "pattern"]
  sweep: |
    kind: sweep
    name: noise_sweep
    base: base.yaml
    seed: 7
    controllers: [adaptive, lqg]
    grid:
      - {name: g, path: noise.variance, values: [0.0, 50.0]}
    plots:
      - {kind: line, x: g, y: Jx, hue: controller, file: ../x.png}

# ---- cost bounds: refused before any work, the message says how large
- id: cost-duration
  what: "duration: 1.0e9 s (2e11 samples)"
  command: run
  args: ["--out", "{tmp}/out"]
  absent: ["{tmp}/out"]
  exit: 2
  message: ["duration", "samples"]
  scenario: |
    name: single_friction
    description: "Paper 4.1: Table 2 friction on body 3, adaptive LQR vs LQG, T = 8 s"
    duration: 1.0e9
    omega_d: 10.0
    Ts: 0.005
    plant:
      kind: lumped_chain
      inertias: [5.56e-2, 0.1, 0.1, 1.2114]
      stiffness: [200.0, 200.0, 200.0]
      damping: [1.0, 1.0, 1.0]
    friction:
      - body: 3
        stages:
          - {t_start: 0.0, kind: stribeck, T_C: 60.0, T_B: 190.0, c_v: 0.05, f_T: 0.001, phi_c: 1.0e-4}
    noise: {variance: 0.0, distribution: uniform, seed: 0}
    cost: {R: 1.0e-4}
    integrator: {kind: hybrid_exponential, substeps: 5}
    controllers:
      - {name: adaptive, kind: adaptive, n: 3, N: 220, N_min: 40, horizon: 1.5}
      - {name: lqg, kind: lqg, V: 1.0, W: 5.5, reading: printed}
    paper:
      adaptive: {Jx: 91.73, Eu: 88000}
      lqg: {Jx: 105.5, Eu: 83000}
- id: cost-Ts
  what: "Ts: 1.0e-9 for 8 s (8e9 samples, a whole number)"
  command: run
  args: ["--out", "{tmp}/out"]
  absent: ["{tmp}/out"]
  exit: 2
  message: ["samples"]
  scenario: |
    name: single_friction
    description: "Paper 4.1: Table 2 friction on body 3, adaptive LQR vs LQG, T = 8 s"
    duration: 8.0
    omega_d: 10.0
    Ts: 1.0e-9
    plant:
      kind: lumped_chain
      inertias: [5.56e-2, 0.1, 0.1, 1.2114]
      stiffness: [200.0, 200.0, 200.0]
      damping: [1.0, 1.0, 1.0]
    friction:
      - body: 3
        stages:
          - {t_start: 0.0, kind: stribeck, T_C: 60.0, T_B: 190.0, c_v: 0.05, f_T: 0.001, phi_c: 1.0e-4}
    noise: {variance: 0.0, distribution: uniform, seed: 0}
    cost: {R: 1.0e-4}
    integrator: {kind: hybrid_exponential, substeps: 5}
    controllers:
      - {name: adaptive, kind: adaptive, n: 3, N: 220, N_min: 40, horizon: 1.5}
      - {name: lqg, kind: lqg, V: 1.0, W: 5.5, reading: printed}
    paper:
      adaptive: {Jx: 91.73, Eu: 88000}
      lqg: {Jx: 105.5, Eu: 83000}
- id: cost-horizon
  what: "controllers.0.horizon: 1.0e4 s (2e6 steps of 5 ms)"
  command: run
  args: ["--out", "{tmp}/out"]
  absent: ["{tmp}/out"]
  exit: 2
  message: ["controllers.0.horizon", "steps"]
  scenario: |
    name: single_friction
    description: "Paper 4.1: Table 2 friction on body 3, adaptive LQR vs LQG, T = 8 s"
    duration: 8.0
    omega_d: 10.0
    Ts: 0.005
    plant:
      kind: lumped_chain
      inertias: [5.56e-2, 0.1, 0.1, 1.2114]
      stiffness: [200.0, 200.0, 200.0]
      damping: [1.0, 1.0, 1.0]
    friction:
      - body: 3
        stages:
          - {t_start: 0.0, kind: stribeck, T_C: 60.0, T_B: 190.0, c_v: 0.05, f_T: 0.001, phi_c: 1.0e-4}
    noise: {variance: 0.0, distribution: uniform, seed: 0}
    cost: {R: 1.0e-4}
    integrator: {kind: hybrid_exponential, substeps: 5}
    controllers:
      - {name: adaptive, kind: adaptive, n: 3, N: 220, N_min: 40, horizon: 1.0e4}
      - {name: lqg, kind: lqg, V: 1.0, W: 5.5, reading: printed}
    paper:
      adaptive: {Jx: 91.73, Eu: 88000}
      lqg: {Jx: 105.5, Eu: 83000}
- id: cost-description
  what: "a 200 000-character description"
  command: run
  args: ["--out", "{tmp}/out"]
  absent: ["{tmp}/out"]
  exit: 2
  message: ["description", "characters"]
  scenario: |
    name: single_friction
    description: "{{repeat 200000 x}}"
    duration: 8.0
    omega_d: 10.0
    Ts: 0.005
    plant:
      kind: lumped_chain
      inertias: [5.56e-2, 0.1, 0.1, 1.2114]
      stiffness: [200.0, 200.0, 200.0]
      damping: [1.0, 1.0, 1.0]
    friction:
      - body: 3
        stages:
          - {t_start: 0.0, kind: stribeck, T_C: 60.0, T_B: 190.0, c_v: 0.05, f_T: 0.001, phi_c: 1.0e-4}
    noise: {variance: 0.0, distribution: uniform, seed: 0}
    cost: {R: 1.0e-4}
    integrator: {kind: hybrid_exponential, substeps: 5}
    controllers:
      - {name: adaptive, kind: adaptive, n: 3, N: 220, N_min: 40, horizon: 1.5}
      - {name: lqg, kind: lqg, V: 1.0, W: 5.5, reading: printed}
    paper:
      adaptive: {Jx: 91.73, Eu: 88000}
      lqg: {Jx: 105.5, Eu: 83000}
- id: cost-substeps
  what: "integrator.substeps: 5000 on run"
  command: run
  args: ["--out", "{tmp}/out"]
  absent: ["{tmp}/out"]
  exit: 2
  message: ["integrator.substeps", "1000"]
  scenario: |
    name: single_friction
    description: "Paper 4.1: Table 2 friction on body 3, adaptive LQR vs LQG, T = 8 s"
    duration: 8.0
    omega_d: 10.0
    Ts: 0.005
    plant:
      kind: lumped_chain
      inertias: [5.56e-2, 0.1, 0.1, 1.2114]
      stiffness: [200.0, 200.0, 200.0]
      damping: [1.0, 1.0, 1.0]
    friction:
      - body: 3
        stages:
          - {t_start: 0.0, kind: stribeck, T_C: 60.0, T_B: 190.0, c_v: 0.05, f_T: 0.001, phi_c: 1.0e-4}
    noise: {variance: 0.0, distribution: uniform, seed: 0}
    cost: {R: 1.0e-4}
    integrator: {kind: hybrid_exponential, substeps: 5000}
    controllers:
      - {name: adaptive, kind: adaptive, n: 3, N: 220, N_min: 40, horizon: 1.5}
      - {name: lqg, kind: lqg, V: 1.0, W: 5.5, reading: printed}
    paper:
      adaptive: {Jx: 91.73, Eu: 88000}
      lqg: {Jx: 105.5, Eu: 83000}
- id: seed-2-64
  what: "noise.seed: 2**64"
  command: validate
  exit: 2
  message: ["noise.seed"]
  scenario: |
    name: single_friction
    description: "Paper 4.1: Table 2 friction on body 3, adaptive LQR vs LQG, T = 8 s"
    duration: 8.0
    omega_d: 10.0
    Ts: 0.005
    plant:
      kind: lumped_chain
      inertias: [5.56e-2, 0.1, 0.1, 1.2114]
      stiffness: [200.0, 200.0, 200.0]
      damping: [1.0, 1.0, 1.0]
    friction:
      - body: 3
        stages:
          - {t_start: 0.0, kind: stribeck, T_C: 60.0, T_B: 190.0, c_v: 0.05, f_T: 0.001, phi_c: 1.0e-4}
    noise: {variance: 0.0, distribution: uniform, seed: 18446744073709551616}
    cost: {R: 1.0e-4}
    integrator: {kind: hybrid_exponential, substeps: 5}
    controllers:
      - {name: adaptive, kind: adaptive, n: 3, N: 220, N_min: 40, horizon: 1.5}
      - {name: lqg, kind: lqg, V: 1.0, W: 5.5, reading: printed}
    paper:
      adaptive: {Jx: 91.73, Eu: 88000}
      lqg: {Jx: 105.5, Eu: 83000}

# ---- paper values must name a controller and a summary metric
- id: paper-unknown-metric
  what: "paper.adaptive.Foo is not a metric"
  command: validate
  exit: 2
  message: ["paper.adaptive.Foo"]
  scenario: |
    name: single_friction
    description: "Paper 4.1: Table 2 friction on body 3, adaptive LQR vs LQG, T = 8 s"
    duration: 8.0
    omega_d: 10.0
    Ts: 0.005
    plant:
      kind: lumped_chain
      inertias: [5.56e-2, 0.1, 0.1, 1.2114]
      stiffness: [200.0, 200.0, 200.0]
      damping: [1.0, 1.0, 1.0]
    friction:
      - body: 3
        stages:
          - {t_start: 0.0, kind: stribeck, T_C: 60.0, T_B: 190.0, c_v: 0.05, f_T: 0.001, phi_c: 1.0e-4}
    noise: {variance: 0.0, distribution: uniform, seed: 0}
    cost: {R: 1.0e-4}
    integrator: {kind: hybrid_exponential, substeps: 5}
    controllers:
      - {name: adaptive, kind: adaptive, n: 3, N: 220, N_min: 40, horizon: 1.5}
      - {name: lqg, kind: lqg, V: 1.0, W: 5.5, reading: printed}
    paper:
      adaptive: {Jx: 91.73, Eu: 88000, Foo: 1.0}
      lqg: {Jx: 105.5, Eu: 83000}
- id: paper-unknown-controller
  what: "paper.nobody is not a controller of the scenario"
  command: validate
  exit: 2
  message: ["paper.nobody"]
  scenario: |
    name: single_friction
    description: "Paper 4.1: Table 2 friction on body 3, adaptive LQR vs LQG, T = 8 s"
    duration: 8.0
    omega_d: 10.0
    Ts: 0.005
    plant:
      kind: lumped_chain
      inertias: [5.56e-2, 0.1, 0.1, 1.2114]
      stiffness: [200.0, 200.0, 200.0]
      damping: [1.0, 1.0, 1.0]
    friction:
      - body: 3
        stages:
          - {t_start: 0.0, kind: stribeck, T_C: 60.0, T_B: 190.0, c_v: 0.05, f_T: 0.001, phi_c: 1.0e-4}
    noise: {variance: 0.0, distribution: uniform, seed: 0}
    cost: {R: 1.0e-4}
    integrator: {kind: hybrid_exponential, substeps: 5}
    controllers:
      - {name: adaptive, kind: adaptive, n: 3, N: 220, N_min: 40, horizon: 1.5}
      - {name: lqg, kind: lqg, V: 1.0, W: 5.5, reading: printed}
    paper:
      adaptive: {Jx: 91.73, Eu: 88000}
      lqg: {Jx: 105.5, Eu: 83000}
      nobody: {Jx: 1.0}

# ---- --set errors
- id: set-no-equals
  what: "--set duration (no =)"
  command: validate
  args: ["--set", "duration"]
  exit: 2
  message: ["duration", "path.to.key=value"]
  scenario: |
    name: single_friction
    description: "Paper 4.1: Table 2 friction on body 3, adaptive LQR vs LQG, T = 8 s"
    duration: 8.0
    omega_d: 10.0
    Ts: 0.005
    plant:
      kind: lumped_chain
      inertias: [5.56e-2, 0.1, 0.1, 1.2114]
      stiffness: [200.0, 200.0, 200.0]
      damping: [1.0, 1.0, 1.0]
    friction:
      - body: 3
        stages:
          - {t_start: 0.0, kind: stribeck, T_C: 60.0, T_B: 190.0, c_v: 0.05, f_T: 0.001, phi_c: 1.0e-4}
    noise: {variance: 0.0, distribution: uniform, seed: 0}
    cost: {R: 1.0e-4}
    integrator: {kind: hybrid_exponential, substeps: 5}
    controllers:
      - {name: adaptive, kind: adaptive, n: 3, N: 220, N_min: 40, horizon: 1.5}
      - {name: lqg, kind: lqg, V: 1.0, W: 5.5, reading: printed}
    paper:
      adaptive: {Jx: 91.73, Eu: 88000}
      lqg: {Jx: 105.5, Eu: 83000}
- id: set-empty-key
  what: "--set a..b=1"
  command: validate
  args: ["--set", "a..b=1"]
  exit: 2
  message: ["a..b", "empty key"]
  scenario: |
    name: single_friction
    description: "Paper 4.1: Table 2 friction on body 3, adaptive LQR vs LQG, T = 8 s"
    duration: 8.0
    omega_d: 10.0
    Ts: 0.005
    plant:
      kind: lumped_chain
      inertias: [5.56e-2, 0.1, 0.1, 1.2114]
      stiffness: [200.0, 200.0, 200.0]
      damping: [1.0, 1.0, 1.0]
    friction:
      - body: 3
        stages:
          - {t_start: 0.0, kind: stribeck, T_C: 60.0, T_B: 190.0, c_v: 0.05, f_T: 0.001, phi_c: 1.0e-4}
    noise: {variance: 0.0, distribution: uniform, seed: 0}
    cost: {R: 1.0e-4}
    integrator: {kind: hybrid_exponential, substeps: 5}
    controllers:
      - {name: adaptive, kind: adaptive, n: 3, N: 220, N_min: 40, horizon: 1.5}
      - {name: lqg, kind: lqg, V: 1.0, W: 5.5, reading: printed}
    paper:
      adaptive: {Jx: 91.73, Eu: 88000}
      lqg: {Jx: 105.5, Eu: 83000}
- id: set-through-scalar
  what: "--set duration.x=1 (duration is a number)"
  command: validate
  args: ["--set", "duration.x=1"]
  exit: 2
  message: ["duration.x", "not a mapping"]
  scenario: |
    name: single_friction
    description: "Paper 4.1: Table 2 friction on body 3, adaptive LQR vs LQG, T = 8 s"
    duration: 8.0
    omega_d: 10.0
    Ts: 0.005
    plant:
      kind: lumped_chain
      inertias: [5.56e-2, 0.1, 0.1, 1.2114]
      stiffness: [200.0, 200.0, 200.0]
      damping: [1.0, 1.0, 1.0]
    friction:
      - body: 3
        stages:
          - {t_start: 0.0, kind: stribeck, T_C: 60.0, T_B: 190.0, c_v: 0.05, f_T: 0.001, phi_c: 1.0e-4}
    noise: {variance: 0.0, distribution: uniform, seed: 0}
    cost: {R: 1.0e-4}
    integrator: {kind: hybrid_exponential, substeps: 5}
    controllers:
      - {name: adaptive, kind: adaptive, n: 3, N: 220, N_min: 40, horizon: 1.5}
      - {name: lqg, kind: lqg, V: 1.0, W: 5.5, reading: printed}
    paper:
      adaptive: {Jx: 91.73, Eu: 88000}
      lqg: {Jx: 105.5, Eu: 83000}
- id: set-unknown-item
  what: "--set controllers.nope.n=2 (no controller nope)"
  command: validate
  args: ["--set", "controllers.nope.n=2"]
  exit: 2
  message: ["controllers.nope", "no list item"]
  scenario: |
    name: single_friction
    description: "Paper 4.1: Table 2 friction on body 3, adaptive LQR vs LQG, T = 8 s"
    duration: 8.0
    omega_d: 10.0
    Ts: 0.005
    plant:
      kind: lumped_chain
      inertias: [5.56e-2, 0.1, 0.1, 1.2114]
      stiffness: [200.0, 200.0, 200.0]
      damping: [1.0, 1.0, 1.0]
    friction:
      - body: 3
        stages:
          - {t_start: 0.0, kind: stribeck, T_C: 60.0, T_B: 190.0, c_v: 0.05, f_T: 0.001, phi_c: 1.0e-4}
    noise: {variance: 0.0, distribution: uniform, seed: 0}
    cost: {R: 1.0e-4}
    integrator: {kind: hybrid_exponential, substeps: 5}
    controllers:
      - {name: adaptive, kind: adaptive, n: 3, N: 220, N_min: 40, horizon: 1.5}
      - {name: lqg, kind: lqg, V: 1.0, W: 5.5, reading: printed}
    paper:
      adaptive: {Jx: 91.73, Eu: 88000}
      lqg: {Jx: 105.5, Eu: 83000}
- id: set-bad-yaml
  what: "--set controllers.adaptive.n=[1 (unclosed bracket)"
  command: validate
  args: ["--set", "controllers.adaptive.n=[1"]
  exit: 2
  message: ["controllers.adaptive.n", "YAML"]
  scenario: |
    name: single_friction
    description: "Paper 4.1: Table 2 friction on body 3, adaptive LQR vs LQG, T = 8 s"
    duration: 8.0
    omega_d: 10.0
    Ts: 0.005
    plant:
      kind: lumped_chain
      inertias: [5.56e-2, 0.1, 0.1, 1.2114]
      stiffness: [200.0, 200.0, 200.0]
      damping: [1.0, 1.0, 1.0]
    friction:
      - body: 3
        stages:
          - {t_start: 0.0, kind: stribeck, T_C: 60.0, T_B: 190.0, c_v: 0.05, f_T: 0.001, phi_c: 1.0e-4}
    noise: {variance: 0.0, distribution: uniform, seed: 0}
    cost: {R: 1.0e-4}
    integrator: {kind: hybrid_exponential, substeps: 5}
    controllers:
      - {name: adaptive, kind: adaptive, n: 3, N: 220, N_min: 40, horizon: 1.5}
      - {name: lqg, kind: lqg, V: 1.0, W: 5.5, reading: printed}
    paper:
      adaptive: {Jx: 91.73, Eu: 88000}
      lqg: {Jx: 105.5, Eu: 83000}
- id: set-unknown-key
  what: "--set noise.sed=3 (typo)"
  command: validate
  args: ["--set", "noise.sed=3"]
  exit: 2
  message: ["noise.sed", "unknown key"]
  scenario: |
    name: single_friction
    description: "Paper 4.1: Table 2 friction on body 3, adaptive LQR vs LQG, T = 8 s"
    duration: 8.0
    omega_d: 10.0
    Ts: 0.005
    plant:
      kind: lumped_chain
      inertias: [5.56e-2, 0.1, 0.1, 1.2114]
      stiffness: [200.0, 200.0, 200.0]
      damping: [1.0, 1.0, 1.0]
    friction:
      - body: 3
        stages:
          - {t_start: 0.0, kind: stribeck, T_C: 60.0, T_B: 190.0, c_v: 0.05, f_T: 0.001, phi_c: 1.0e-4}
    noise: {variance: 0.0, distribution: uniform, seed: 0}
    cost: {R: 1.0e-4}
    integrator: {kind: hybrid_exponential, substeps: 5}
    controllers:
      - {name: adaptive, kind: adaptive, n: 3, N: 220, N_min: 40, horizon: 1.5}
      - {name: lqg, kind: lqg, V: 1.0, W: 5.5, reading: printed}
    paper:
      adaptive: {Jx: 91.73, Eu: 88000}
      lqg: {Jx: 105.5, Eu: 83000}
- id: set-bad-value
  what: "--set noise.variance=-1"
  command: validate
  args: ["--set", "noise.variance=-1"]
  exit: 2
  message: ["noise.variance", "greater than or equal"]
  scenario: |
    name: single_friction
    description: "Paper 4.1: Table 2 friction on body 3, adaptive LQR vs LQG, T = 8 s"
    duration: 8.0
    omega_d: 10.0
    Ts: 0.005
    plant:
      kind: lumped_chain
      inertias: [5.56e-2, 0.1, 0.1, 1.2114]
      stiffness: [200.0, 200.0, 200.0]
      damping: [1.0, 1.0, 1.0]
    friction:
      - body: 3
        stages:
          - {t_start: 0.0, kind: stribeck, T_C: 60.0, T_B: 190.0, c_v: 0.05, f_T: 0.001, phi_c: 1.0e-4}
    noise: {variance: 0.0, distribution: uniform, seed: 0}
    cost: {R: 1.0e-4}
    integrator: {kind: hybrid_exponential, substeps: 5}
    controllers:
      - {name: adaptive, kind: adaptive, n: 3, N: 220, N_min: 40, horizon: 1.5}
      - {name: lqg, kind: lqg, V: 1.0, W: 5.5, reading: printed}
    paper:
      adaptive: {Jx: 91.73, Eu: 88000}
      lqg: {Jx: 105.5, Eu: 83000}

- id: set-negative-index
  what: "--set controllers.-1.V=2: a negative list index (refused, not the last item)"
  command: validate
  args: ["--set", "controllers.-1.V=2"]
  exit: 2
  message: ["controllers.-1", "negative list index"]
  scenario: |
    name: single_friction
    description: "Paper 4.1: Table 2 friction on body 3, adaptive LQR vs LQG, T = 8 s"
    duration: 8.0
    omega_d: 10.0
    Ts: 0.005
    plant:
      kind: lumped_chain
      inertias: [5.56e-2, 0.1, 0.1, 1.2114]
      stiffness: [200.0, 200.0, 200.0]
      damping: [1.0, 1.0, 1.0]
    friction:
      - body: 3
        stages:
          - {t_start: 0.0, kind: stribeck, T_C: 60.0, T_B: 190.0, c_v: 0.05, f_T: 0.001, phi_c: 1.0e-4}
    noise: {variance: 0.0, distribution: uniform, seed: 0}
    cost: {R: 1.0e-4}
    integrator: {kind: hybrid_exponential, substeps: 5}
    controllers:
      - {name: adaptive, kind: adaptive, n: 3, N: 220, N_min: 40, horizon: 1.5}
      - {name: lqg, kind: lqg, V: 1.0, W: 5.5, reading: printed}
    paper:
      adaptive: {Jx: 91.73, Eu: 88000}
      lqg: {Jx: 105.5, Eu: 83000}

- id: adaptive-window-longer-than-run
  what: "N = N_min = 10^8 on a 200-sample run: refused, not a hang"
  command: validate
  exit: 2
  message: ["controllers.0.N", "samples"]
  scenario: |
    name: single_friction
    description: "Paper 4.1: Table 2 friction on body 3, adaptive LQR vs LQG, T = 8 s"
    duration: 1.0
    omega_d: 10.0
    Ts: 0.005
    plant:
      kind: lumped_chain
      inertias: [5.56e-2, 0.1, 0.1, 1.2114]
      stiffness: [200.0, 200.0, 200.0]
      damping: [1.0, 1.0, 1.0]
    friction:
      - body: 3
        stages:
          - {t_start: 0.0, kind: stribeck, T_C: 60.0, T_B: 190.0, c_v: 0.05, f_T: 0.001, phi_c: 1.0e-4}
    noise: {variance: 0.0, distribution: uniform, seed: 0}
    cost: {R: 1.0e-4}
    integrator: {kind: hybrid_exponential, substeps: 5}
    controllers:
      - {name: adaptive, kind: adaptive, n: 3, N: 100000000, N_min: 100000000, horizon: 1.5}
      - {name: lqg, kind: lqg, V: 1.0, W: 5.5, reading: printed}
    paper:
      adaptive: {Jx: 91.73, Eu: 88000}
      lqg: {Jx: 105.5, Eu: 83000}
# ---- --out problems and -c: refused before the simulation
- id: out-is-file
  what: "--out names an existing regular file"
  command: run
  args: ["--out", "{tmp}/somefile"]
  setup: [{"touch": "somefile"}]
  exit: 2
  message: ["not a folder"]
  scenario: |
    name: single_friction
    description: "Paper 4.1: Table 2 friction on body 3, adaptive LQR vs LQG, T = 8 s"
    duration: 8.0
    omega_d: 10.0
    Ts: 0.005
    plant:
      kind: lumped_chain
      inertias: [5.56e-2, 0.1, 0.1, 1.2114]
      stiffness: [200.0, 200.0, 200.0]
      damping: [1.0, 1.0, 1.0]
    friction:
      - body: 3
        stages:
          - {t_start: 0.0, kind: stribeck, T_C: 60.0, T_B: 190.0, c_v: 0.05, f_T: 0.001, phi_c: 1.0e-4}
    noise: {variance: 0.0, distribution: uniform, seed: 0}
    cost: {R: 1.0e-4}
    integrator: {kind: hybrid_exponential, substeps: 5}
    controllers:
      - {name: adaptive, kind: adaptive, n: 3, N: 220, N_min: 40, horizon: 1.5}
      - {name: lqg, kind: lqg, V: 1.0, W: 5.5, reading: printed}
    paper:
      adaptive: {Jx: 91.73, Eu: 88000}
      lqg: {Jx: 105.5, Eu: 83000}
- id: out-under-file
  what: "--out {tmp}/somefile/x: the parent is a regular file"
  command: run
  args: ["--out", "{tmp}/somefile/x"]
  setup: [{"touch": "somefile"}]
  absent: ["{tmp}/somefile/x"]
  exit: 2
  message: ["somefile", "not a folder"]
  scenario: |
    name: single_friction
    description: "Paper 4.1: Table 2 friction on body 3, adaptive LQR vs LQG, T = 8 s"
    duration: 8.0
    omega_d: 10.0
    Ts: 0.005
    plant:
      kind: lumped_chain
      inertias: [5.56e-2, 0.1, 0.1, 1.2114]
      stiffness: [200.0, 200.0, 200.0]
      damping: [1.0, 1.0, 1.0]
    friction:
      - body: 3
        stages:
          - {t_start: 0.0, kind: stribeck, T_C: 60.0, T_B: 190.0, c_v: 0.05, f_T: 0.001, phi_c: 1.0e-4}
    noise: {variance: 0.0, distribution: uniform, seed: 0}
    cost: {R: 1.0e-4}
    integrator: {kind: hybrid_exponential, substeps: 5}
    controllers:
      - {name: adaptive, kind: adaptive, n: 3, N: 220, N_min: 40, horizon: 1.5}
      - {name: lqg, kind: lqg, V: 1.0, W: 5.5, reading: printed}
    paper:
      adaptive: {Jx: 91.73, Eu: 88000}
      lqg: {Jx: 105.5, Eu: 83000}
- id: out-readonly
  what: "--out inside a folder of mode 0555 (root writes anyway: skipped as root)"
  command: run
  args: ["--out", "{tmp}/ro/out"]
  setup: [{"mkdir_readonly": "ro"}]
  absent: ["{tmp}/ro/out"]
  skip_if_root: true
  exit: 2
  message: ["cannot write"]
  scenario: |
    name: single_friction
    description: "Paper 4.1: Table 2 friction on body 3, adaptive LQR vs LQG, T = 8 s"
    duration: 8.0
    omega_d: 10.0
    Ts: 0.005
    plant:
      kind: lumped_chain
      inertias: [5.56e-2, 0.1, 0.1, 1.2114]
      stiffness: [200.0, 200.0, 200.0]
      damping: [1.0, 1.0, 1.0]
    friction:
      - body: 3
        stages:
          - {t_start: 0.0, kind: stribeck, T_C: 60.0, T_B: 190.0, c_v: 0.05, f_T: 0.001, phi_c: 1.0e-4}
    noise: {variance: 0.0, distribution: uniform, seed: 0}
    cost: {R: 1.0e-4}
    integrator: {kind: hybrid_exponential, substeps: 5}
    controllers:
      - {name: adaptive, kind: adaptive, n: 3, N: 220, N_min: 40, horizon: 1.5}
      - {name: lqg, kind: lqg, V: 1.0, W: 5.5, reading: printed}
    paper:
      adaptive: {Jx: 91.73, Eu: 88000}
      lqg: {Jx: 105.5, Eu: 83000}
- id: out-sysfs
  what: "--out under /sys, where not even root may create a folder"
  command: run
  args: ["--out", "/sys/drillctl-bad-inputs/out"]
  absent: ["/sys/drillctl-bad-inputs"]
  exit: 2
  message: ["/sys/drillctl-bad-inputs", "cannot"]
  scenario: |
    name: single_friction
    description: "Paper 4.1: Table 2 friction on body 3, adaptive LQR vs LQG, T = 8 s"
    duration: 8.0
    omega_d: 10.0
    Ts: 0.005
    plant:
      kind: lumped_chain
      inertias: [5.56e-2, 0.1, 0.1, 1.2114]
      stiffness: [200.0, 200.0, 200.0]
      damping: [1.0, 1.0, 1.0]
    friction:
      - body: 3
        stages:
          - {t_start: 0.0, kind: stribeck, T_C: 60.0, T_B: 190.0, c_v: 0.05, f_T: 0.001, phi_c: 1.0e-4}
    noise: {variance: 0.0, distribution: uniform, seed: 0}
    cost: {R: 1.0e-4}
    integrator: {kind: hybrid_exponential, substeps: 5}
    controllers:
      - {name: adaptive, kind: adaptive, n: 3, N: 220, N_min: 40, horizon: 1.5}
      - {name: lqg, kind: lqg, V: 1.0, W: 5.5, reading: printed}
    paper:
      adaptive: {Jx: 91.73, Eu: 88000}
      lqg: {Jx: 105.5, Eu: 83000}
- id: run-unknown-controller
  what: "-c nope: no such controller; the output folder is not created"
  command: run
  args: ["-c", "nope", "--out", "{tmp}/out"]
  absent: ["{tmp}/out"]
  exit: 2
  message: ["nope"]
  scenario: |
    name: single_friction
    description: "Paper 4.1: Table 2 friction on body 3, adaptive LQR vs LQG, T = 8 s"
    duration: 8.0
    omega_d: 10.0
    Ts: 0.005
    plant:
      kind: lumped_chain
      inertias: [5.56e-2, 0.1, 0.1, 1.2114]
      stiffness: [200.0, 200.0, 200.0]
      damping: [1.0, 1.0, 1.0]
    friction:
      - body: 3
        stages:
          - {t_start: 0.0, kind: stribeck, T_C: 60.0, T_B: 190.0, c_v: 0.05, f_T: 0.001, phi_c: 1.0e-4}
    noise: {variance: 0.0, distribution: uniform, seed: 0}
    cost: {R: 1.0e-4}
    integrator: {kind: hybrid_exponential, substeps: 5}
    controllers:
      - {name: adaptive, kind: adaptive, n: 3, N: 220, N_min: 40, horizon: 1.5}
      - {name: lqg, kind: lqg, V: 1.0, W: 5.5, reading: printed}
    paper:
      adaptive: {Jx: 91.73, Eu: 88000}
      lqg: {Jx: 105.5, Eu: 83000}

# ---- sweep files
- id: sweep-valid
  what: "the valid sweep all sweep cases break (control case)"
  command: sweep
  exit: 0
  message: ["2 points"]
  sweep: |
    kind: sweep
    name: noise_sweep
    base: base.yaml
    seed: 7
    controllers: [adaptive, lqg]
    grid:
      - {name: g, path: noise.variance, values: [0.0, 50.0]}
    plots:
      - {kind: line, x: g, y: Jx, hue: controller, file: noise.png}
- id: sweep-unknown-key
  what: "grids: (typo of grid)"
  command: sweep
  exit: 2
  message: ["grids", "unknown key"]
  sweep: |
    kind: sweep
    name: noise_sweep
    base: base.yaml
    seed: 7
    controllers: [adaptive, lqg]
    grids: []
    grid:
      - {name: g, path: noise.variance, values: [0.0, 50.0]}
    plots:
      - {kind: line, x: g, y: Jx, hue: controller, file: noise.png}
- id: sweep-unknown-axis-key
  what: "an axis with step: (belongs in range)"
  command: sweep
  exit: 2
  message: ["grid.0.step", "unknown key"]
  sweep: |
    kind: sweep
    name: noise_sweep
    base: base.yaml
    seed: 7
    controllers: [adaptive, lqg]
    grid:
      - {name: g, path: noise.variance, values: [0.0, 50.0], step: 1}
    plots:
      - {kind: line, x: g, y: Jx, hue: controller, file: noise.png}
- id: sweep-bad-kind
  what: "kind: swep"
  command: sweep
  exit: 2
  message: ["kind", "swep"]
  sweep: |
    kind: swep
    name: noise_sweep
    base: base.yaml
    seed: 7
    controllers: [adaptive, lqg]
    grid:
      - {name: g, path: noise.variance, values: [0.0, 50.0]}
    plots:
      - {kind: line, x: g, y: Jx, hue: controller, file: noise.png}
- id: sweep-values-and-range
  what: "an axis with both values and range"
  command: sweep
  exit: 2
  message: ["grid.0", "values", "range"]
  sweep: |
    kind: sweep
    name: noise_sweep
    base: base.yaml
    seed: 7
    controllers: [adaptive, lqg]
    grid:
      - {name: g, path: noise.variance, values: [0.0, 50.0], range: {start: 0, stop: 50, num: 2}}
    plots:
      - {kind: line, x: g, y: Jx, hue: controller, file: noise.png}
- id: sweep-range-stop-below-start
  what: "range stop 0 < start 50"
  command: sweep
  exit: 2
  message: ["grid.0.range", "stop"]
  sweep: |
    kind: sweep
    name: noise_sweep
    base: base.yaml
    seed: 7
    controllers: [adaptive, lqg]
    grid:
      - {name: g, path: noise.variance, range: {start: 50, stop: 0, num: 2}}
    plots:
      - {kind: line, x: g, y: Jx, hue: controller, file: noise.png}
- id: sweep-range-step-and-num
  what: "a range with both step and num"
  command: sweep
  exit: 2
  message: ["grid.0.range", "exactly one"]
  sweep: |
    kind: sweep
    name: noise_sweep
    base: base.yaml
    seed: 7
    controllers: [adaptive, lqg]
    grid:
      - {name: g, path: noise.variance, range: {start: 0, stop: 50, step: 10, num: 2}}
    plots:
      - {kind: line, x: g, y: Jx, hue: controller, file: noise.png}
- id: sweep-repeated-values
  what: "grid values [0.0, 50.0, 0.0]"
  command: sweep
  exit: 2
  message: ["grid.0", "unique"]
  sweep: |
    kind: sweep
    name: noise_sweep
    base: base.yaml
    seed: 7
    controllers: [adaptive, lqg]
    grid:
      - {name: g, path: noise.variance, values: [0.0, 50.0, 0.0]}
    plots:
      - {kind: line, x: g, y: Jx, hue: controller, file: noise.png}
- id: sweep-reserved-name
  what: "an axis named Jx (a summary column)"
  command: sweep
  exit: 2
  message: ["grid.0.name", "Jx", "reserved"]
  sweep: |
    kind: sweep
    name: noise_sweep
    base: base.yaml
    seed: 7
    controllers: [adaptive, lqg]
    grid:
      - {name: Jx, path: noise.variance, values: [0.0, 50.0]}
    plots:
      - {kind: line, x: Jx, y: Jx, hue: controller, file: noise.png}
- id: sweep-derived-unknown-name
  what: "a derived expression reads foo, not a value of the sweep"
  command: sweep
  exit: 2
  message: ["derived.0", "foo", "unknown"]
  sweep: |
    kind: sweep
    name: noise_sweep
    base: base.yaml
    seed: 7
    controllers: [adaptive, lqg]
    grid:
      - {name: g, path: noise.variance, values: [0.0, 50.0]}
    derived:
      - {name: W, path: controllers.lqg.W, expr: "5.5 + foo"}
    plots:
      - {kind: line, x: g, y: Jx, hue: controller, file: noise.png}
- id: sweep-derived-import
  what: "expr: __import__('os')"
  command: sweep
  exit: 2
  message: ["derived.0.expr", "not allowed"]
  sweep: |
    kind: sweep
    name: noise_sweep
    base: base.yaml
    seed: 7
    controllers: [adaptive, lqg]
    grid:
      - {name: g, path: noise.variance, values: [0.0, 50.0]}
    derived:
      - {name: W, expr: "__import__('os')"}
    plots:
      - {kind: line, x: g, y: Jx, hue: controller, file: noise.png}
- id: sweep-derived-attribute
  what: "expr: g.real (attribute access)"
  command: sweep
  exit: 2
  message: ["derived.0.expr", "attribute"]
  sweep: |
    kind: sweep
    name: noise_sweep
    base: base.yaml
    seed: 7
    controllers: [adaptive, lqg]
    grid:
      - {name: g, path: noise.variance, values: [0.0, 50.0]}
    derived:
      - {name: W, expr: "g.real"}
    plots:
      - {kind: line, x: g, y: Jx, hue: controller, file: noise.png}
- id: sweep-derived-lambda
  what: "expr: (lambda: 1)()"
  command: sweep
  exit: 2
  message: ["derived.0.expr", "lambda"]
  sweep: |
    kind: sweep
    name: noise_sweep
    base: base.yaml
    seed: 7
    controllers: [adaptive, lqg]
    grid:
      - {name: g, path: noise.variance, values: [0.0, 50.0]}
    derived:
      - {name: W, expr: "(lambda: 1)()"}
    plots:
      - {kind: line, x: g, y: Jx, hue: controller, file: noise.png}
- id: sweep-path-not-a-field
  what: "an axis path noise.varience (typo) is not a scenario field"
  command: sweep
  exit: 2
  message: ["grid.0.path", "noise.varience"]
  sweep: |
    kind: sweep
    name: noise_sweep
    base: base.yaml
    seed: 7
    controllers: [adaptive, lqg]
    grid:
      - {name: g, path: noise.varience, values: [0.0, 50.0]}
    plots:
      - {kind: line, x: g, y: Jx, hue: controller, file: noise.png}
- id: sweep-unknown-controller
  what: "controllers: [nope]"
  command: sweep
  exit: 2
  message: ["controllers.0", "nope"]
  sweep: |
    kind: sweep
    name: noise_sweep
    base: base.yaml
    seed: 7
    controllers: [nope]
    grid:
      - {name: g, path: noise.variance, values: [0.0, 50.0]}
    plots:
      - {kind: line, x: g, y: Jx, hue: controller, file: noise.png}
- id: sweep-seed-axis
  what: "noise.seed as an axis path (it is derived from the sweep's seed)"
  command: sweep
  exit: 2
  message: ["grid.0.path", "noise.seed"]
  sweep: |
    kind: sweep
    name: noise_sweep
    base: base.yaml
    seed: 7
    controllers: [adaptive, lqg]
    grid:
      - {name: g, path: noise.seed, values: [1, 2]}
    plots:
      - {kind: line, x: g, y: Jx, hue: controller, file: noise.png}
- id: sweep-zip-lengths
  what: "zipped axes of 2 and 3 values"
  command: sweep
  exit: 2
  message: ["zip.0", "equal lengths"]
  sweep: |
    kind: sweep
    name: noise_sweep
    base: base.yaml
    seed: 7
    controllers: [adaptive, lqg]
    grid:
      - {name: g, path: noise.variance, values: [0.0, 50.0]}
    zip:
      - axes:
        - {name: V, path: controllers.lqg.V, values: [1.0, 2.0]}
        - {name: W, path: controllers.lqg.W, values: [1.0, 2.0, 3.0]}
    plots:
      - {kind: line, x: g, y: Jx, hue: controller, file: noise.png}
- id: sweep-plot-x-unknown
  what: "a plot of x: T_N, not a value of the sweep"
  command: sweep
  exit: 2
  message: ["plots.0.x", "T_N"]
  sweep: |
    kind: sweep
    name: noise_sweep
    base: base.yaml
    seed: 7
    controllers: [adaptive, lqg]
    grid:
      - {name: g, path: noise.variance, values: [0.0, 50.0]}
    plots:
      - {kind: line, x: T_N, y: Jx, hue: controller, file: noise.png}
- id: sweep-plot-y-not-metric
  what: "a plot of y: foo, not a summary metric"
  command: sweep
  exit: 2
  message: ["plots.0.y", "not a numeric column", "ssi"]
  sweep: |
    kind: sweep
    name: noise_sweep
    base: base.yaml
    seed: 7
    controllers: [adaptive, lqg]
    grid:
      - {name: g, path: noise.variance, values: [0.0, 50.0]}
    plots:
      - {kind: line, x: g, y: foo, hue: controller, file: noise.png}
- id: sweep-seed-negative
  what: "seed: -1"
  command: sweep
  exit: 2
  message: ["seed", "greater than or equal"]
  sweep: |
    kind: sweep
    name: noise_sweep
    base: base.yaml
    seed: -1
    controllers: [adaptive, lqg]
    grid:
      - {name: g, path: noise.variance, values: [0.0, 50.0]}
    plots:
      - {kind: line, x: g, y: Jx, hue: controller, file: noise.png}
- id: sweep-base-missing
  what: "base: nothere.yaml does not exist"
  command: sweep
  exit: 2
  message: ["nothere.yaml", "cannot read"]
  sweep: |
    kind: sweep
    name: noise_sweep
    base: nothere.yaml
    seed: 7
    controllers: [adaptive, lqg]
    grid:
      - {name: g, path: noise.variance, values: [0.0, 50.0]}
    plots:
      - {kind: line, x: g, y: Jx, hue: controller, file: noise.png}
- id: sweep-base-invalid
  what: "the base scenario has duration: -8.0"
  command: sweep
  exit: 2
  message: ["duration", "greater than 0"]
  sweep: |
    kind: sweep
    name: noise_sweep
    base: base.yaml
    seed: 7
    controllers: [adaptive, lqg]
    grid:
      - {name: g, path: noise.variance, values: [0.0, 50.0]}
    plots:
      - {kind: line, x: g, y: Jx, hue: controller, file: noise.png}
  base: |
    name: single_friction
    description: "Paper 4.1: Table 2 friction on body 3, adaptive LQR vs LQG, T = 8 s"
    duration: -8.0
    omega_d: 10.0
    Ts: 0.005
    plant:
      kind: lumped_chain
      inertias: [5.56e-2, 0.1, 0.1, 1.2114]
      stiffness: [200.0, 200.0, 200.0]
      damping: [1.0, 1.0, 1.0]
    friction:
      - body: 3
        stages:
          - {t_start: 0.0, kind: stribeck, T_C: 60.0, T_B: 190.0, c_v: 0.05, f_T: 0.001, phi_c: 1.0e-4}
    noise: {variance: 0.0, distribution: uniform, seed: 0}
    cost: {R: 1.0e-4}
    integrator: {kind: hybrid_exponential, substeps: 5}
    controllers:
      - {name: adaptive, kind: adaptive, n: 3, N: 220, N_min: 40, horizon: 1.5}
      - {name: lqg, kind: lqg, V: 1.0, W: 5.5, reading: printed}
    paper:
      adaptive: {Jx: 91.73, Eu: 88000}
      lqg: {Jx: 105.5, Eu: 83000}
- id: sweep-set-unknown-key
  what: "the sweep's set: names nosuch.key"
  command: sweep
  exit: 2
  message: ["nosuch", "unknown key"]
  sweep: |
    kind: sweep
    name: noise_sweep
    base: base.yaml
    seed: 7
    controllers: [adaptive, lqg]
    set:
      nosuch.key: 1
    grid:
      - {name: g, path: noise.variance, values: [0.0, 50.0]}
    plots:
      - {kind: line, x: g, y: Jx, hue: controller, file: noise.png}
- id: sweep-Ts-exponent
  what: "values: [4e-3, 5e-3] for path Ts are numbers: 2 points"
  command: sweep
  exit: 0
  message: ["2 points"]
  sweep: |
    kind: sweep
    name: noise_sweep
    base: base.yaml
    seed: 7
    controllers: [adaptive, lqg]
    grid:
      - {name: Ts, path: Ts, values: [4e-3, 5e-3]}
    plots:
      - {kind: line, x: Ts, y: Jx, hue: controller, file: noise.png}
- id: sweep-set-axis-path
  what: "--set controllers.lqg.V=99 where an axis sets controllers.lqg.V"
  command: sweep
  args: ["--set", "controllers.lqg.V=99"]
  exit: 2
  message: ["controllers.lqg.V", "set by"]
  sweep: |
    kind: sweep
    name: noise_sweep
    base: base.yaml
    seed: 7
    controllers: [adaptive, lqg]
    grid:
      - {name: V, path: controllers.lqg.V, values: [1.0, 2.0]}
    plots:
      - {kind: line, x: V, y: Jx, hue: controller, file: noise.png}
- id: sweep-set-seed
  what: "--set noise.seed=5 on a sweep (the sweep derives every point's seed)"
  command: sweep
  args: ["--set", "noise.seed=5"]
  exit: 2
  message: ["noise.seed", "seed"]
  sweep: |
    kind: sweep
    name: noise_sweep
    base: base.yaml
    seed: 7
    controllers: [adaptive, lqg]
    grid:
      - {name: g, path: noise.variance, values: [0.0, 50.0]}
    plots:
      - {kind: line, x: g, y: Jx, hue: controller, file: noise.png}

- id: sweep-spelling-grid-set
  what: "one field spelled two ways: grid controllers.0.n and set: controllers.adaptive.n"
  command: sweep
  exit: 2
  message: ["controllers.0.n", "controllers.adaptive.n", "same field"]
  sweep: |
    kind: sweep
    name: noise_sweep
    base: base.yaml
    seed: 7
    controllers: [adaptive, lqg]
    set:
      controllers.adaptive.n: 2
    grid:
      - {name: n, path: controllers.0.n, values: [3, 4]}
    plots:
      - {kind: line, x: n, y: Jx, hue: controller, file: noise.png}
- id: sweep-spelling-set-axis
  what: "--set controllers.0.n=5 where an axis sets controllers.adaptive.n (the same field)"
  command: sweep
  args: ["--set", "controllers.0.n=5"]
  exit: 2
  message: ["controllers.0.n", "controllers.adaptive.n", "set by"]
  sweep: |
    kind: sweep
    name: noise_sweep
    base: base.yaml
    seed: 7
    controllers: [adaptive, lqg]
    grid:
      - {name: n, path: controllers.adaptive.n, values: [3, 4]}
    plots:
      - {kind: line, x: n, y: Jx, hue: controller, file: noise.png}
- id: sweep-set-negative-index
  what: "--set controllers.-2.n=5 on a sweep: a negative list index"
  command: sweep
  args: ["--set", "controllers.-2.n=5"]
  exit: 2
  message: ["controllers.-2", "negative"]
  sweep: |
    kind: sweep
    name: noise_sweep
    base: base.yaml
    seed: 7
    controllers: [adaptive, lqg]
    grid:
      - {name: n, path: controllers.adaptive.n, values: [3, 4]}
    plots:
      - {kind: line, x: n, y: Jx, hue: controller, file: noise.png}
- id: sweep-grid-negative-index
  what: "a grid path controllers.-1.V: a negative list index"
  command: sweep
  exit: 2
  message: ["grid.0.path", "controllers.-1", "negative"]
  sweep: |
    kind: sweep
    name: noise_sweep
    base: base.yaml
    seed: 7
    controllers: [adaptive, lqg]
    grid:
      - {name: V, path: controllers.-1.V, values: [1.0, 2.0]}
    plots:
      - {kind: line, x: V, y: Jx, hue: controller, file: noise.png}


- id: sweep-points-cap-dry-run
  what: "a grid of 10 000 x 1 000 = 10^7 points: refused before enumerating, naming the count and max_points"
  command: sweep
  exit: 2
  message: ["10000000 points", "max_points"]
  sweep: |
    kind: sweep
    name: big_sweep
    base: base.yaml
    seed: 7
    grid:
      - {name: a, range: {start: 0.0, stop: 1.0, num: 10000}}
      - {name: b, range: {start: 0.0, stop: 1.0, num: 1000}}
- id: sweep-points-cap-validate
  what: "drillctl validate of a 10^7-point sweep: refused before enumerating"
  command: validate
  exit: 2
  message: ["10000000 points", "max_points"]
  sweep: |
    kind: sweep
    name: big_sweep
    base: base.yaml
    seed: 7
    grid:
      - {name: a, range: {start: 0.0, stop: 1.0, num: 10000}}
      - {name: b, range: {start: 0.0, stop: 1.0, num: 1000}}
- id: sweep-points-cap-zip
  what: "a 2 x 100 000-value zip (2 * 10^5 points) over the default cap"
  command: sweep
  exit: 2
  message: ["200000 points", "max_points"]
  sweep: |
    kind: sweep
    name: big_sweep
    base: base.yaml
    grid:
      - {name: a, values: [1, 2]}
    zip:
      - axes:
          - {name: b, range: {start: 0, stop: 99999, step: 1}}
- id: sweep-max-points-raised
  what: "max_points: 20 lowers the cap: 40 points refused, naming max_points 20"
  command: sweep
  exit: 2
  message: ["40 points", "max_points", "20"]
  sweep: |
    kind: sweep
    name: big_sweep
    base: base.yaml
    max_points: 20
    grid:
      - {name: a, range: {start: 1, stop: 40, step: 1}}

# ---- expression cost: exit 2 naming the derived value, within seconds
- id: expr-round-int-ndigits
  what: "round(1, -10**15): a 10**(10**15) intermediate"
  command: sweep
  exit: 2
  message: ["derived"]
  sweep: |
    kind: sweep
    name: noise_sweep
    base: base.yaml
    seed: 7
    controllers: [adaptive, lqg]
    grid:
      - {name: g, path: noise.variance, values: [0.0, 50.0]}
    derived:
      - {name: big, path: controllers.lqg.W, expr: "round(1, -10**15)"}
    plots:
      - {kind: line, x: g, y: Jx, hue: controller, file: noise.png}
- id: expr-round-float-ndigits
  what: "round(g, -3*10**7) on a float axis"
  command: sweep
  exit: 2
  message: ["derived"]
  sweep: |
    kind: sweep
    name: noise_sweep
    base: base.yaml
    seed: 7
    controllers: [adaptive, lqg]
    grid:
      - {name: g, path: noise.variance, values: [0.0, 50.0]}
    derived:
      - {name: big, path: controllers.lqg.W, expr: "round(g, -3*10**7)"}
    plots:
      - {kind: line, x: g, y: Jx, hue: controller, file: noise.png}
- id: expr-tower-10
  what: "10**10**10"
  command: sweep
  exit: 2
  message: ["derived"]
  sweep: |
    kind: sweep
    name: noise_sweep
    base: base.yaml
    seed: 7
    controllers: [adaptive, lqg]
    grid:
      - {name: g, path: noise.variance, values: [0.0, 50.0]}
    derived:
      - {name: big, path: controllers.lqg.W, expr: "10**10**10"}
    plots:
      - {kind: line, x: g, y: Jx, hue: controller, file: noise.png}
- id: expr-tower-2
  what: "2**64**64"
  command: sweep
  exit: 2
  message: ["derived"]
  sweep: |
    kind: sweep
    name: noise_sweep
    base: base.yaml
    seed: 7
    controllers: [adaptive, lqg]
    grid:
      - {name: g, path: noise.variance, values: [0.0, 50.0]}
    derived:
      - {name: big, path: controllers.lqg.W, expr: "2**64**64"}
    plots:
      - {kind: line, x: g, y: Jx, hue: controller, file: noise.png}
- id: run-of-a-sweep-file
  what: "a sweep file given to drillctl run"
  command: run
  exit: 2
  message: ["study file (kind: sweep)", "drillctl sweep"]
  must_not: ["Field required", "Traceback"]
  sweep: |
    kind: sweep
    name: noise_sweep
    base: base.yaml
    grid:
      - {name: g, path: noise.variance, values: [0.0, 50.0]}
- id: validate-sweep-with-a-rejected-point
  what: "validate of a sweep whose one point the scenario validator rejects (AR order 30 > 20)"
  command: validate
  exit: 2
  message: ["1 of 2 points would be rejected", "point 1 (n=30)", "controllers.0.n"]
  sweep: |
    kind: sweep
    name: order
    base: base.yaml
    grid:
      - {name: n, path: controllers.adaptive.n, values: [3, 30]}
- id: sinusoid-zero-frequency
  what: "a sinusoidal torque of 0 Hz"
  command: validate
  exit: 2
  message: ["friction.0.stages.0.frequency", "greater than 0"]
  scenario: |
    name: sin
    duration: 1.0
    omega_d: 0.0
    friction:
      - body: 3
        stages: [{kind: sinusoid, amplitude: 10.0, frequency: 0.0}]
    controllers: [{kind: lqg}]
- id: sinusoid-too-fast-for-substeps
  what: "a 200 Hz sinusoid with 5 sub-steps of 1 ms (2 pi f h = 1.26 rad)"
  command: validate
  exit: 2
  message: ["integrator.substeps", "substeps >= 13"]
  scenario: |
    name: sin
    duration: 1.0
    omega_d: 0.0
    friction:
      - body: 3
        stages: [{kind: sinusoid, amplitude: 10.0, frequency: 200.0}]
    controllers: [{kind: lqg}]
- id: sinusoid-stage-with-friction-keys
  what: "a sinusoid stage given T_C"
  command: validate
  exit: 2
  message: ["friction.0.stages.0.T_C", "unknown key"]
  scenario: |
    name: sin
    duration: 1.0
    omega_d: 0.0
    friction:
      - body: 3
        stages: [{kind: sinusoid, amplitude: 10.0, frequency: 1.0, T_C: 60.0}]
    controllers: [{kind: lqg}]
- id: elements-on-a-lumped-chain
  what: "plant.elements without kind: refined_chain"
  command: validate
  exit: 2
  message: ["plant.elements", "refined_chain"]
  scenario: |
    name: r
    duration: 1.0
    plant: {elements: 3}
    friction:
      - body: 3
        stages: [{T_C: 60.0, T_B: 190.0, c_v: 0.05, f_T: 0.001, phi_c: 1.0e-4}]
    controllers: [{kind: lqg}]
- id: refined-too-many-elements
  what: "a refined string of 1000 elements"
  command: validate
  exit: 2
  message: ["plant.elements", "less than or equal to 100"]
  scenario: |
    name: r
    duration: 1.0
    plant: {kind: refined_chain, elements: 1000}
    friction:
      - body: 3
        stages: [{T_C: 60.0, T_B: 190.0, c_v: 0.05, f_T: 0.001, phi_c: 1.0e-4}]
    controllers: [{kind: lqg}]
- id: spectrum-on-a-friction-stage
  what: "a spectrum study whose stage is a friction law"
  command: sweep
  exit: 2
  message: ["not of kind sinusoid"]
  sweep: |
    kind: spectrum
    base: base.yaml
    frequencies: {values: [1.0, 2.0]}
    settle: 1.0
    periods: 1
- id: spectrum-ratio-one-controller-twice
  what: "a spectrum ratio of lqg over lqg"
  command: sweep
  exit: 2
  message: ["ratio", "two different controllers"]
  sweep: |
    kind: spectrum
    base: base.yaml
    ratio: [lqg, lqg]
    frequencies: {values: [1.0, 2.0]}
    settle: 1.0
    periods: 1
- id: spectrum-frequencies-both-forms
  what: "spectrum frequencies given as values and as a range"
  command: sweep
  exit: 2
  message: ["frequencies", "either values or start"]
  sweep: |
    kind: spectrum
    base: base.yaml
    frequencies: {values: [1.0], start: 0.1, stop: 2.0, num: 3}
    settle: 1.0
    periods: 1

# ---- hostile YAML: alias bombs, circular aliases, huge integers (exit 2 within seconds)
- id: yaml-alias-bomb-params
  what: "a billion laughs (10^9 leaves from nine levels of aliases) under a python controller's params"
  command: validate
  exit: 2
  message: ["alias", "expand"]
  scenario: |
    name: single_friction
    duration: 1.0
    Ts: 0.005
    friction:
      - body: 3
        stages:
          - {t_start: 0.0, kind: stribeck, T_C: 60.0, T_B: 190.0, c_v: 0.05, f_T: 0.001, phi_c: 1.0e-4}
    controllers:
      - {name: adaptive, kind: adaptive}
      - name: mine
        kind: python
        class: "drillctl.controllers:PISpeed"
        params:
          a: &a [lol, lol, lol, lol, lol, lol, lol, lol, lol, lol]
          b: &b [*a, *a, *a, *a, *a, *a, *a, *a, *a, *a]
          c: &c [*b, *b, *b, *b, *b, *b, *b, *b, *b, *b]
          d: &d [*c, *c, *c, *c, *c, *c, *c, *c, *c, *c]
          e: &e [*d, *d, *d, *d, *d, *d, *d, *d, *d, *d]
          f: &f [*e, *e, *e, *e, *e, *e, *e, *e, *e, *e]
          g: &g [*f, *f, *f, *f, *f, *f, *f, *f, *f, *f]
          h: &h [*g, *g, *g, *g, *g, *g, *g, *g, *g, *g]
          i: &i [*h, *h, *h, *h, *h, *h, *h, *h, *h, *h]
          Kp: 1.0
- id: yaml-circular-alias-params
  what: "a circular alias (a list that contains itself) under a python controller's params"
  command: validate
  exit: 2
  message: ["circular alias"]
  scenario: |
    name: single_friction
    duration: 1.0
    Ts: 0.005
    friction:
      - body: 3
        stages:
          - {t_start: 0.0, kind: stribeck, T_C: 60.0, T_B: 190.0, c_v: 0.05, f_T: 0.001, phi_c: 1.0e-4}
    controllers:
      - {name: adaptive, kind: adaptive}
      - name: mine
        kind: python
        class: "drillctl.controllers:PISpeed"
        params: {Kp: &k [1.0, *k]}
- id: yaml-huge-integer
  what: "a 5000-digit integer as noise.seed"
  command: validate
  exit: 2
  message: ["noise.seed", "digits"]
  scenario: |
    name: single_friction
    duration: 1.0
    Ts: 0.005
    friction:
      - body: 3
        stages:
          - {t_start: 0.0, kind: stribeck, T_C: 60.0, T_B: 190.0, c_v: 0.05, f_T: 0.001, phi_c: 1.0e-4}
    noise: {seed: {{repeat 5000 7}}}
    controllers:
      - {name: adaptive, kind: adaptive}
- id: yaml-huge-integer-set
  what: "--set duration=<5000 digits>"
  command: validate
  args: ["--set", "duration=77777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777777"]
  exit: 2
  message: ["duration", "digits"]
  scenario: |
    name: single_friction
    duration: 1.0
    Ts: 0.005
    friction:
      - body: 3
        stages:
          - {t_start: 0.0, kind: stribeck, T_C: 60.0, T_B: 190.0, c_v: 0.05, f_T: 0.001, phi_c: 1.0e-4}
    controllers:
      - {name: adaptive, kind: adaptive}

# ---- kind: python (your own controller) and the industry baselines
- id: python-class-not-importable
  what: "kind: python, class names a module that does not exist"
  command: validate
  exit: 2
  message: ["controllers.1.class", "cannot import module"]
  scenario: |
    name: single_friction
    duration: 1.0
    Ts: 0.005
    friction:
      - body: 3
        stages:
          - {t_start: 0.0, kind: stribeck, T_C: 60.0, T_B: 190.0, c_v: 0.05, f_T: 0.001, phi_c: 1.0e-4}
    controllers:
      - {name: adaptive, kind: adaptive}
      - {name: mine, kind: python, class: "no_such_pkg.ctrl:Mine"}
- id: python-class-bad-form
  what: "kind: python, class without the module:Name colon"
  command: validate
  exit: 2
  message: ["controllers.1.class", "package.module:ClassName"]
  scenario: |
    name: single_friction
    duration: 1.0
    Ts: 0.005
    friction:
      - body: 3
        stages:
          - {t_start: 0.0, kind: stribeck, T_C: 60.0, T_B: 190.0, c_v: 0.05, f_T: 0.001, phi_c: 1.0e-4}
    controllers:
      - {name: adaptive, kind: adaptive}
      - {name: mine, kind: python, class: "no_such_pkg.ctrl.Mine"}
- id: python-class-not-a-controller
  what: "kind: python, class names a class without reset and step"
  command: validate
  exit: 2
  message: ["controllers.1.class", "controller contract"]
  scenario: |
    name: single_friction
    duration: 1.0
    Ts: 0.005
    friction:
      - body: 3
        stages:
          - {t_start: 0.0, kind: stribeck, T_C: 60.0, T_B: 190.0, c_v: 0.05, f_T: 0.001, phi_c: 1.0e-4}
    controllers:
      - {name: adaptive, kind: adaptive}
      - {name: mine, kind: python, class: "pathlib:PurePath"}
- id: python-class-missing
  what: "kind: python without class"
  command: validate
  exit: 2
  message: ["controllers.1.class", "Field required"]
  scenario: |
    name: single_friction
    duration: 1.0
    Ts: 0.005
    friction:
      - body: 3
        stages:
          - {t_start: 0.0, kind: stribeck, T_C: 60.0, T_B: 190.0, c_v: 0.05, f_T: 0.001, phi_c: 1.0e-4}
    controllers:
      - {name: adaptive, kind: adaptive}
      - {name: mine, kind: python}
- id: python-params-not-mapping
  what: "kind: python, params a list"
  command: validate
  exit: 2
  message: ["controllers.1.params", "dictionary"]
  scenario: |
    name: single_friction
    duration: 1.0
    Ts: 0.005
    friction:
      - body: 3
        stages:
          - {t_start: 0.0, kind: stribeck, T_C: 60.0, T_B: 190.0, c_v: 0.05, f_T: 0.001, phi_c: 1.0e-4}
    controllers:
      - {name: adaptive, kind: adaptive}
      - {name: mine, kind: python, class: "pathlib:PurePath", params: [1, 2]}
- id: pi-speed-negative-gain
  what: "pi_speed with Kp: -1"
  command: validate
  exit: 2
  message: ["controllers.1.Kp", "greater than or equal"]
  scenario: |
    name: single_friction
    duration: 1.0
    Ts: 0.005
    friction:
      - body: 3
        stages:
          - {t_start: 0.0, kind: stribeck, T_C: 60.0, T_B: 190.0, c_v: 0.05, f_T: 0.001, phi_c: 1.0e-4}
    controllers:
      - {name: adaptive, kind: adaptive}
      - {name: pi, kind: pi_speed, Kp: -1.0}
- id: python-params-not-in-signature
  what: "kind: python whose class does not take a param: refused when validated (its signature), nothing runs"
  command: run
  exit: 2
  message: ["controllers.1.params: mine:", "unexpected keyword argument 'bogus'", "it takes Kp, Ki"]
  scenario: |
    name: single_friction
    duration: 1.0
    Ts: 0.005
    friction:
      - body: 3
        stages:
          - {t_start: 0.0, kind: stribeck, T_C: 60.0, T_B: 190.0, c_v: 0.05, f_T: 0.001, phi_c: 1.0e-4}
    controllers:
      - {name: adaptive, kind: adaptive}
      - {name: mine, kind: python, class: "drillctl.controllers:PISpeed", params: {bogus: 1}}

- id: python-constructor-raises
  what: "kind: python whose constructor raises on its params: that controller fails (exit 1), the other runs"
  command: run
  exit: 1
  message: ["mine: error", "the constructor raised ValueError", "Kp must be a finite number"]
  scenario: |
    name: single_friction
    duration: 1.0
    Ts: 0.005
    friction:
      - body: 3
        stages:
          - {t_start: 0.0, kind: stribeck, T_C: 60.0, T_B: 190.0, c_v: 0.05, f_T: 0.001, phi_c: 1.0e-4}
    controllers:
      - {name: adaptive, kind: adaptive}
      - {name: mine, kind: python, class: "drillctl.controllers:PISpeed", params: {Kp: -1.0}}

# ---- late errors (issue #23): found when the study is read, not after its points ran
- id: spectrum-equal-frequencies-range
  what: "a spectrum range from 1 Hz to 1 Hz in two steps: the same frequency twice"
  command: sweep
  exit: 2
  message: ["frequencies", "start 1.0, stop 1.0, num 2", "must differ", "1 Hz comes more than once"]
  sweep: |
    kind: spectrum
    base: base.yaml
    ratio: []
    controllers: [adaptive]
    frequencies: {start: 1.0, stop: 1.0, num: 2}
    settle: 1.0
    periods: 1
- id: spectrum-equal-frequencies-rounded
  what: "two spectrum frequencies equal to 12 significant digits (the same point id)"
  command: sweep
  exit: 2
  message: ["frequencies.values", "must differ", "1 Hz comes more than once"]
  sweep: |
    kind: spectrum
    base: base.yaml
    ratio: []
    controllers: [adaptive]
    frequencies: {values: [1.0, 1.0000000000001]}
    settle: 1.0
    periods: 1
- id: sweep-string-axis-as-plot-x
  what: "a plot whose x is an axis of strings (the LQG's reading)"
  command: sweep
  exit: 2
  message: ["plots.0.x", "'reading' takes non-numeric values"]
  sweep: |
    kind: sweep
    base: base.yaml
    set: {duration: 0.3}
    grid:
      - {name: reading, path: controllers.lqg.reading, values: [printed, textbook]}
    plots:
      - {kind: line, file: a.png, x: reading, y: Jx}

# ---- terminal control characters in user text are shown escaped, never executed (issue #23)
- id: control-characters-in-a-key
  what: "an unknown key holding an OSC sequence (set the window title) and a carriage return"
  command: validate
  exit: 2
  message: ["bogus\\x1b]0;t\\x07\\rfake", "unknown key"]
  must_not: ["\e", "\r"]
  scenario: |
    name: single_friction
    duration: 1.0
    Ts: 0.005
    "bogus\e]0;t\a\rfake": 1
    friction:
      - body: 3
        stages:
          - {t_start: 0.0, kind: stribeck, T_C: 60.0, T_B: 190.0, c_v: 0.05, f_T: 0.001, phi_c: 1.0e-4}
    controllers:
      - {name: adaptive, kind: adaptive}
- id: control-characters-in-a-controller-name
  what: "a paper: value for a controller named with a carriage return and a right-to-left override"
  command: validate
  exit: 2
  message: ["no controller named", "ad\\rfake\\u202e"]
  must_not: ["\r", "\u202e"]
  scenario: |
    name: single_friction
    duration: 1.0
    Ts: 0.005
    friction:
      - body: 3
        stages:
          - {t_start: 0.0, kind: stribeck, T_C: 60.0, T_B: 190.0, c_v: 0.05, f_T: 0.001, phi_c: 1.0e-4}
    controllers:
      - {name: adaptive, kind: adaptive}
    paper:
      "ad\rfake\u202e": {Jx: 1.0}

# ---- YAML 1.2 streams (chapter 9): one document per file; a byte-order mark only before it
- id: yaml-two-documents
  what: "a scenario file of two documents (a second after ---)"
  command: validate
  exit: 2
  message: ["case.yaml", "more than one yaml document", "line 12", "holds one document"]
  scenario: |
    name: single_friction
    duration: 1.0
    Ts: 0.005
    friction:
      - body: 3
        stages:
          - {t_start: 0.0, kind: stribeck, T_C: 60.0, T_B: 190.0, c_v: 0.05, f_T: 0.001, phi_c: 1.0e-4}
    controllers:
      - {name: adaptive, kind: adaptive}
    ...
    # the next run
    ---
    name: other
- id: yaml-bom-inside-the-document
  what: "a byte-order mark at the start of line 2, inside the document"
  command: validate
  exit: 2
  message: ["case.yaml", "byte-order mark", "line 2", "inside the document"]
  raw_hex: 6e616d653a2073696e676c655f6672696374696f6e0aefbbbf6475726174696f6e3a20312e300a
- id: yaml-version-2
  what: "a %YAML 2.0 directive (a higher major version: the spec says reject)"
  command: validate
  exit: 2
  message: ["case.yaml", "line 1", "version 1.* is required"]
  scenario: |
    %YAML 2.0
    ---
    name: single_friction
- id: yaml-two-version-directives
  what: "two %YAML directives for one document"
  command: validate
  exit: 2
  message: ["case.yaml", "duplicate yaml directive"]
  scenario: |
    %YAML 1.2
    %YAML 1.2
    ---
    name: single_friction
- id: yaml-comments-only
  what: "a stream of comments and markers only (no document)"
  command: validate
  exit: 2
  message: ["case.yaml", "empty", "no yaml document"]
  scenario: |
    # a scenario will be here
    ---
    ...

# ---- hardening round 3 (issue #39): found at validation, not after the simulation
- id: controller-name-slash
  what: "a controller name with '/' (HDF5 would write group b inside group a, after the whole run)"
  command: validate
  exit: 2
  message: ["controllers.1.name", "'/'"]
  scenario: |
    name: single_friction
    description: "Paper 4.1: Table 2 friction on body 3, adaptive LQR vs LQG, T = 8 s"
    duration: 8.0
    omega_d: 10.0
    Ts: 0.005
    plant:
      kind: lumped_chain
      inertias: [5.56e-2, 0.1, 0.1, 1.2114]
      stiffness: [200.0, 200.0, 200.0]
      damping: [1.0, 1.0, 1.0]
    friction:
      - body: 3
        stages:
          - {t_start: 0.0, kind: stribeck, T_C: 60.0, T_B: 190.0, c_v: 0.05, f_T: 0.001, phi_c: 1.0e-4}
    noise: {variance: 0.0, distribution: uniform, seed: 0}
    cost: {R: 1.0e-4}
    integrator: {kind: hybrid_exponential, substeps: 5}
    controllers:
      - {name: adaptive, kind: adaptive, n: 3, N: 220, N_min: 40, horizon: 1.5}
      - {name: "a/b", kind: lqg, V: 1.0, W: 5.5, reading: printed}
- id: controller-name-digits
  what: "a controller named \"0\" (--set controllers.0 is the entry at index 0: the change lands on another controller)"
  command: validate
  exit: 2
  message: ["controllers.1.name", "all digits"]
  scenario: |
    name: single_friction
    description: "Paper 4.1: Table 2 friction on body 3, adaptive LQR vs LQG, T = 8 s"
    duration: 8.0
    omega_d: 10.0
    Ts: 0.005
    plant:
      kind: lumped_chain
      inertias: [5.56e-2, 0.1, 0.1, 1.2114]
      stiffness: [200.0, 200.0, 200.0]
      damping: [1.0, 1.0, 1.0]
    friction:
      - body: 3
        stages:
          - {t_start: 0.0, kind: stribeck, T_C: 60.0, T_B: 190.0, c_v: 0.05, f_T: 0.001, phi_c: 1.0e-4}
    noise: {variance: 0.0, distribution: uniform, seed: 0}
    cost: {R: 1.0e-4}
    integrator: {kind: hybrid_exponential, substeps: 5}
    controllers:
      - {name: adaptive, kind: adaptive, n: 3, N: 220, N_min: 40, horizon: 1.5}
      - {name: "0", kind: lqg, V: 1.0, W: 5.5, reading: printed}
- id: controller-name-dot
  what: "a controller name with a '.' (--set paths split at dots: no --set reaches it)"
  command: validate
  exit: 2
  message: ["controllers.1.name", "'.'"]
  scenario: |
    name: single_friction
    description: "Paper 4.1: Table 2 friction on body 3, adaptive LQR vs LQG, T = 8 s"
    duration: 8.0
    omega_d: 10.0
    Ts: 0.005
    plant:
      kind: lumped_chain
      inertias: [5.56e-2, 0.1, 0.1, 1.2114]
      stiffness: [200.0, 200.0, 200.0]
      damping: [1.0, 1.0, 1.0]
    friction:
      - body: 3
        stages:
          - {t_start: 0.0, kind: stribeck, T_C: 60.0, T_B: 190.0, c_v: 0.05, f_T: 0.001, phi_c: 1.0e-4}
    noise: {variance: 0.0, distribution: uniform, seed: 0}
    cost: {R: 1.0e-4}
    integrator: {kind: hybrid_exponential, substeps: 5}
    controllers:
      - {name: adaptive, kind: adaptive, n: 3, N: 220, N_min: 40, horizon: 1.5}
      - {name: "a.b", kind: lqg, V: 1.0, W: 5.5, reading: printed}
- id: friction-kind-misspelt
  what: "a misspelt friction kind (it used to read as a friction schedule: 16 lines of errors about the schedule's keys)"
  command: validate
  exit: 2
  message: ["friction.0: unknown kind", "kind: bit_rock"]
  scenario: |
    name: single_friction
    duration: 8.0
    plant: {kind: lumped_chain}
    friction:
      - {kind: bit_rok, body: 3, a: 0.108}
    controllers:
      - {name: adaptive, kind: adaptive, n: 3, N: 220, N_min: 40, horizon: 1.5}
- id: plant-kind-misspelt
  what: "a misspelt plant kind (it used to read as a lumped chain: errors about the string's keys)"
  command: validate
  exit: 2
  message: ["plant: unknown kind", "distributed"]
  scenario: |
    name: single_friction
    duration: 8.0
    plant: {kind: distributd}
    friction:
      - {body: 3, stages: [{t_start: 0.0, kind: stribeck, T_C: 60.0, T_B: 190.0, c_v: 0.05, f_T: 0.001, phi_c: 1.0e-4}]}
    controllers:
      - {name: adaptive, kind: adaptive, n: 3, N: 220, N_min: 40, horizon: 1.5}
- id: controller-name-empty
  what: "an empty controller name (HDF5 takes no empty group name: the run failed after simulating)"
  command: validate
  exit: 2
  message: ["controllers.1.name", "empty"]
  scenario: |
    name: single_friction
    description: "Paper 4.1: Table 2 friction on body 3, adaptive LQR vs LQG, T = 8 s"
    duration: 8.0
    omega_d: 10.0
    Ts: 0.005
    plant:
      kind: lumped_chain
      inertias: [5.56e-2, 0.1, 0.1, 1.2114]
      stiffness: [200.0, 200.0, 200.0]
      damping: [1.0, 1.0, 1.0]
    friction:
      - body: 3
        stages:
          - {t_start: 0.0, kind: stribeck, T_C: 60.0, T_B: 190.0, c_v: 0.05, f_T: 0.001, phi_c: 1.0e-4}
    noise: {variance: 0.0, distribution: uniform, seed: 0}
    cost: {R: 1.0e-4}
    integrator: {kind: hybrid_exponential, substeps: 5}
    controllers:
      - {name: adaptive, kind: adaptive, n: 3, N: 220, N_min: 40, horizon: 1.5}
      - {name: "", kind: lqg, V: 1.0, W: 5.5, reading: printed}
- id: controller-name-nul
  what: "a controller name with a NUL character (HDF5 ends the name there)"
  command: validate
  exit: 2
  message: ["controllers.1.name", "NUL"]
  scenario: |
    name: single_friction
    description: "Paper 4.1: Table 2 friction on body 3, adaptive LQR vs LQG, T = 8 s"
    duration: 8.0
    omega_d: 10.0
    Ts: 0.005
    plant:
      kind: lumped_chain
      inertias: [5.56e-2, 0.1, 0.1, 1.2114]
      stiffness: [200.0, 200.0, 200.0]
      damping: [1.0, 1.0, 1.0]
    friction:
      - body: 3
        stages:
          - {t_start: 0.0, kind: stribeck, T_C: 60.0, T_B: 190.0, c_v: 0.05, f_T: 0.001, phi_c: 1.0e-4}
    noise: {variance: 0.0, distribution: uniform, seed: 0}
    cost: {R: 1.0e-4}
    integrator: {kind: hybrid_exponential, substeps: 5}
    controllers:
      - {name: adaptive, kind: adaptive, n: 3, N: 220, N_min: 40, horizon: 1.5}
      - {name: "a\0b", kind: lqg, V: 1.0, W: 5.5, reading: printed}
- id: store-journal-is-a-folder
  what: "the summary store's journal.jsonl is a folder (was: a traceback)"
  command: sweep
  dry_run: false
  args: ["--out", "{tmp}/out", "--jobs", "1", "--no-progress"]
  setup: [{mkdir: out/journal.jsonl}]
  exit: 2
  message: ["cannot write into", "out/journal.jsonl", "is a directory", "the finished points are kept"]
  sweep: |
    kind: sweep
    name: tiny
    base: base.yaml
    store: summary
    set: {duration: 0.3, paper: {}, controllers: [{name: lqr, kind: lqr}]}
    grid:
      - {name: w, path: omega_d, values: [8.0]}
- id: store-parquet-is-a-folder
  what: "the summary store's summary.parquet is a folder (was: a traceback after the points ran)"
  command: sweep
  dry_run: false
  args: ["--out", "{tmp}/out", "--jobs", "1", "--no-progress"]
  setup: [{mkdir: out/summary.parquet}]
  exit: 2
  message: ["summary.parquet is not a regular file", "cannot write into", "out/summary.parquet", "is a directory", "the finished points are kept"]
  sweep: |
    kind: sweep
    name: tiny
    base: base.yaml
    store: summary
    set: {duration: 0.3, paper: {}, controllers: [{name: lqr, kind: lqr}]}
    grid:
      - {name: w, path: omega_d, values: [8.0]}

# ---- issue #39, item 7: a sensor bias no sensor has
- id: sensor-bias-1e300
  what: "a sensor bias of 1e300 (was accepted; every reading and what is computed of it inf)"
  command: validate
  exit: 2
  message: ["sensors.models.phi0.bias", "beyond +-1e+30"]
  scenario: |
    name: single_friction
    description: "Paper 4.1: Table 2 friction on body 3, adaptive LQR vs LQG, T = 8 s"
    duration: 8.0
    omega_d: 10.0
    Ts: 0.005
    plant:
      kind: lumped_chain
      inertias: [5.56e-2, 0.1, 0.1, 1.2114]
      stiffness: [200.0, 200.0, 200.0]
      damping: [1.0, 1.0, 1.0]
    friction:
      - body: 3
        stages:
          - {t_start: 0.0, kind: stribeck, T_C: 60.0, T_B: 190.0, c_v: 0.05, f_T: 0.001, phi_c: 1.0e-4}
    noise: {variance: 0.0, distribution: uniform, seed: 0}
    cost: {R: 1.0e-4}
    integrator: {kind: hybrid_exponential, substeps: 5}
    sensors:
      models:
        phi0: {bias: 1.0e+300}
    controllers:
      - {name: adaptive, kind: adaptive, n: 3, N: 220, N_min: 40, horizon: 1.5}
      - {name: lqg, kind: lqg, V: 1.0, W: 5.5, reading: printed}

# ---- issue #36: telemetry and the estimator's design model, refused before any work
- id: telemetry-period-below-sample
  what: "a telemetry period (1 ms) shorter than the sampling period Ts = 5 ms"
  command: run
  exit: 2
  message: ["sensors.models.dphi0.period", "shorter than the sample"]
  must_not: ["Traceback", "adaptive:"]
  scenario: |
    name: surface_only
    description: "lab chain, surface sensing"
    duration: 8.0
    omega_d: 10.0
    Ts: 0.005
    plant:
      kind: lumped_chain
      inertias: [5.56e-2, 0.1, 0.1, 1.2114]
      stiffness: [200.0, 200.0, 200.0]
      damping: [1.0, 1.0, 1.0]
    friction:
      - body: 3
        stages:
          - {t_start: 0.0, kind: stribeck, T_C: 60.0, T_B: 190.0, c_v: 0.05, f_T: 0.001, phi_c: 1.0e-4}
    noise: {variance: 0.0, distribution: uniform, seed: 0}
    cost: {R: 1.0e-4}
    integrator: {kind: hybrid_exponential, substeps: 5}
    sensors:
      measured: surface
      models:
        dphi0: {variance: 1.0e-4, period: 0.001}
    controllers:
      - {name: adaptive, kind: adaptive, n: 3, N: 220, N_min: 40, horizon: 1.5}
      - {name: lqg, kind: lqg, V: 1.0, W: 5.5, reading: printed}

- id: telemetry-latency-beyond-run
  what: "a telemetry latency (mud pulse, 10 s) longer than the 8 s run"
  command: run
  exit: 2
  message: ["sensors.models.dphi0.latency", "not shorter than the run"]
  must_not: ["Traceback", "adaptive:"]
  scenario: |
    name: surface_only
    description: "lab chain, surface sensing"
    duration: 8.0
    omega_d: 10.0
    Ts: 0.005
    plant:
      kind: lumped_chain
      inertias: [5.56e-2, 0.1, 0.1, 1.2114]
      stiffness: [200.0, 200.0, 200.0]
      damping: [1.0, 1.0, 1.0]
    friction:
      - body: 3
        stages:
          - {t_start: 0.0, kind: stribeck, T_C: 60.0, T_B: 190.0, c_v: 0.05, f_T: 0.001, phi_c: 1.0e-4}
    noise: {variance: 0.0, distribution: uniform, seed: 0}
    cost: {R: 1.0e-4}
    integrator: {kind: hybrid_exponential, substeps: 5}
    sensors:
      measured: surface
      models:
        dphi0: {variance: 1.0e-4, latency: 10.0}
    controllers:
      - {name: adaptive, kind: adaptive, n: 3, N: 220, N_min: 40, horizon: 1.5}
      - {name: lqg, kind: lqg, V: 1.0, W: 5.5, reading: printed}

- id: design-model-not-seen-from-surface
  what: "an estimator design model of 5 flexible modes on the field string measured at the surface only"
  command: run
  exit: 2
  message: ["sensors.design_model", "cannot be seen", "the largest truncation it sees keeps 2"]
  must_not: ["Traceback", "adaptive:"]
  scenario: |
    name: field_well_b
    description: "Well B of Aarsnes & Shor (2018): 2500 m string, 2900 kg m^2 top drive, 60 deg hole; every controller, 40 rpm, T = 30 s"
    duration: 30.0
    omega_d: 4.1887902
    Ts: 0.01
    plant:
      kind: distributed
      sections:
        - {name: drill pipe, length: 2240.92, od: 0.146529, id: 0.123024, G: 61.0e9, rho: 7850.0}
        - {name: BHA 1, length: 48.70, od: 0.150473, id: 0.096207, G: 67.0e9, rho: 7850.0}
        - {name: BHA 2, length: 114.80, od: 0.187322, id: 0.098912, G: 67.0e9, rho: 7850.0}
        - {name: BHA 3, length: 56.70, od: 0.209550, id: 0.071438, G: 67.0e9, rho: 7850.0}
        - {name: BHA 4, length: 38.88, od: 0.247280, id: 0.123391, G: 67.0e9, rho: 7850.0}
      top_inertia: 2900.0
      bit_inertia: 20.0
      cells: 500
      damping: 0.1
      side_friction:
        mu: 0.3
        ratio: 0.65
        omega_s: 1.5
        inclination: {md: [0.0, 500.0, 1600.0, 4000.0], degrees: [0.0, 0.0, 60.0, 60.0]}
      drive: {kind: torque, u_max: 60000.0, lag: 0.005}
      model_elements: 10
    friction:
      - body: 10
        stages:
          - {t_start: 0.0, kind: stribeck, T_C: 3000.0, T_B: 6000.0, c_v: 1.0, f_T: 10.0, phi_c: 0.01}
    noise: {variance: 0.0, distribution: uniform, seed: 0}
    cost: {R: 1.0e-8}
    sensors: {measured: surface, design_model: 5}
    controllers:
      - {name: adaptive, kind: adaptive, n: 3, N: 220, N_min: 40, horizon: 1.5}
      - {name: lqg, kind: lqg, V: 1.0, W: 5.5, reading: printed}
      - {name: lqr, kind: lqr, horizon: 1.5}
      - {name: pi_speed, kind: pi_speed}
      - {name: torque_feedback, kind: torque_feedback}
