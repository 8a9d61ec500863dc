# Section 4.2: the 4.1 case with zero-mean uniform noise of variance g = 200 N^2 m^2 on the friction.
# The noise is drawn once per sample, held over the interval, acts on the plant and is measured.
name: friction_noise_g200
description: "Paper 4.2 (Figs 6-9): Table 2 friction plus uniform noise, variance g = 200 N^2 m^2, T = 8 s"
duration: 8.0
omega_d: 10.0
Ts: 0.005
friction:
  - body: 3
    stages:
      - {t_start: 0.0, kind: stribeck, T_C: 60.0, T_B: 190.0, c_v: 0.05, f_T: 0.001, phi_c: 1.0e-4}
noise: {variance: 200.0, distribution: uniform, seed: 20190202}
controllers:
  - {name: adaptive, kind: adaptive, n: 3, N: 220, N_min: 40, horizon: 1.5}
  - {name: lqg, kind: lqg, V: 1.0, W: 5.5, reading: printed}
paper:
  adaptive: {Jx: 101.3}
