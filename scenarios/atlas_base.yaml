# The base of the atlas (scenarios/sweeps/atlas.yaml, issue #26): the Table 1 chain of the paper,
# steered from rest to omega_d, with one friction on the bit (body 3) that switches at t = 1 s to a
# second law (4.3's form). The atlas samples every friction value, the switch time, the speed,
# the noise and whether a second friction (4.4's T2 on body 2) acts; the values here are 4.3's
# and are only the atlas's placeholders. The three controllers of the paper's kind run (adaptive
# LQR, LQG, plain LQR); the baselines (open loop, a rig's PI, torque feedback) are left out of the
# shipped atlas: on the Python loop, and sticking and slipping through about 45 friction events a
# run, they make a point three times as long (docs/studies.md). Add them here to include them.
name: atlas_base
description: "Atlas base: Table 1 chain, a switched friction on the bit (4.3), T = 9 s"
duration: 9.0          # [s], as 4.3
omega_d: 10.0          # [rad/s]
Ts: 0.005              # [s]
plant:
  kind: lumped_chain   # Table 1
  inertias: [5.56e-2, 0.1, 0.1, 1.2114]   # [kg m^2]
  stiffness: [200.0, 200.0, 200.0]        # [N m/rad]
  damping: [1.0, 1.0, 1.0]                # [N m s/rad]
  R_DC: 0.472          # [Ohm]
  L: 7.85e-3           # [H]
  K_e: 4.9             # [N m/A]
  u_max: 200.0         # [V]
friction:
  - body: 3
    stages:
      - {t_start: 0.0, kind: stribeck, T_C: 200.0, T_B: 210.0, c_v: 0.05, f_T: 0.001, phi_c: 1.0e-4}
      - {t_start: 1.0, kind: stribeck, T_C: 45.0, T_B: 310.5518, c_v: 0.05, f_T: 0.001, phi_c: 1.0e-4}
noise: {variance: 0.0, distribution: uniform, seed: 0}
cost: {R: 1.0e-4}      # Q = diag(I_8, 0) by default (46)
integrator: {kind: hybrid_exponential, substeps: 5}
controllers:
  - {name: adaptive, kind: adaptive, n: 3, N: 220, N_min: 40, horizon: 1.5}
  - {name: lqg, kind: lqg, V: 1.0, W: 5.5, reading: printed}
  - {name: lqr, kind: lqr, horizon: 1.5}
