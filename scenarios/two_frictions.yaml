# Section 4.4: T1 on body 3 and T2 on body 2 (Table 4); one AR model per measured friction (48)-(49).
name: two_frictions
description: "Paper 4.4 (Figs 13-15): Table 4, T1 on body 3, T2 on body 2, T = 15 s"
duration: 15.0
omega_d: 10.0
Ts: 0.005
friction:
  - body: 3
    stages:
      - {t_start: 0.0, kind: stribeck, T_C: 60.0, T_B: 200.0, c_v: 0.05, f_T: 0.001, phi_c: 1.0e-4}
  - body: 2
    stages:
      - {t_start: 0.0, kind: stribeck, T_C: 100.0, T_B: 160.0, c_v: 0.05, f_T: 0.001, phi_c: 1.0e-4}
controllers:
  - {name: adaptive, kind: adaptive, n: 3, N: 220, N_min: 40, horizon: 1.5}
  - {name: lqg, kind: lqg, V: 1.0, W: 5.5, reading: printed}
paper:
  adaptive: {Jx: 96.04}
