# Section 4.1: one friction (Table 2) on body 3, steer from rest to omega_d = 10 rad/s.
name: single_friction
description: "Paper 4.1 (Figs 3-5): Table 2 friction on body 3, adaptive LQR vs LQG, T = 8 s"
duration: 8.0          # [s]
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
      - {t_start: 0.0, kind: stribeck, T_C: 60.0, T_B: 190.0, c_v: 0.05, f_T: 0.001, phi_c: 1.0e-4}
noise: {variance: 0.0, distribution: uniform, seed: 0}
cost: {R: 1.0e-4}      # Q = diag(I_8, 0) by default (46)
integrator: {kind: hybrid_exponential, substeps: 5}
controllers:
  - {name: adaptive, kind: adaptive, n: 3, N: 220, N_min: 40, horizon: 1.5}
  - {name: lqg, kind: lqg, V: 1.0, W: 5.5, reading: printed}
paper:
  adaptive: {Jx: 91.73, Eu: 88000}
  lqg: {Jx: 105.5, Eu: 83000}
