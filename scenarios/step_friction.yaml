# Section 4.3: the friction characteristic switches at t = 1 s (Table 3); T_F(omega_d) is the same
# for both stages, so the operating point does not move.
name: step_friction
description: "Paper 4.3 (Figs 10-12): Table 3 stage 1 for t < 1 s, stage 2 after, T = 9 s"
duration: 9.0
omega_d: 10.0
Ts: 0.005
friction:
  - body: 3
    stages:
      - {t_start: 0.0, kind: stribeck, T_C: 200.0, T_B: 210.0, c_v: 0.05, f_T: 0.001, phi_c: 1.0e-4}
      - {t_start: 1.0, kind: stribeck, T_C: 45.0, T_B: 310.5518, c_v: 0.05, f_T: 0.001, phi_c: 1.0e-4}
controllers:
  - {name: adaptive, kind: adaptive, n: 3, N: 220, N_min: 40, horizon: 1.5}
  - {name: lqg, kind: lqg, V: 1.0, W: 5.5, reading: printed}
paper:
  adaptive: {Jx: 82.25, Eu: 95300}
  lqg: {Jx: 90.28, Eu: 93400}
