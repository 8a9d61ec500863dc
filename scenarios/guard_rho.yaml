# Where the stability guard (rho_max) of the adaptive controller matters. Section 4.4's two
# frictions (Table 4: T1 on body 3, T2 on body 2), and at t = 2 s T1 switches to the second stage
# of Table 3 (T_C = 45, T_B = 310.5518 N m). Unlike Table 3's pair, this switch raises T_F(omega_d)
# of T1 (from about 145 to 206 N m), so the operating point x_d, u_d moves with it.
#
# After the switch the AR window straddles two friction laws; the least-squares fits of it can put a
# root of the companion matrix G outside the unit circle, and such a forecast grows over the 1.5 s
# horizon. With the default rho_max = 1 those orders are rejected and the run settles again; with
# rho_max = .inf the adaptive controller falls into stick-slip (compare the guard_rho rows of the
# choices table: drillctl report --choices, make paper). With the switch at 1.5 s instead of 2 s
# the guard changes nothing (a row of the same table).
#
# two_frictions.yaml (base:) with T1's second stage and the guards written out (a friction list
# is replaced whole, so both frictions are given); the paper has no numbers for this case.
base: two_frictions.yaml
name: guard_rho
description: "Stability guard: Table 4 frictions on bodies 3 and 2; at 2 s T1 switches to Table 3's second stage (T = 15 s)"
friction:
  - body: 3
    stages:
      - {t_start: 0.0, kind: stribeck, T_C: 60.0, T_B: 200.0, c_v: 0.05, f_T: 0.001, phi_c: 1.0e-4}
      - {t_start: 2.0, kind: stribeck, T_C: 45.0, T_B: 310.5518, c_v: 0.05, f_T: 0.001, phi_c: 1.0e-4}
  - body: 2
    stages:
      - {t_start: 0.0, kind: stribeck, T_C: 100.0, T_B: 160.0, c_v: 0.05, f_T: 0.001, phi_c: 1.0e-4}
controllers:
  - {name: adaptive, cond_max: 1.0e8, rho_max: 1.0}     # merged into the base's adaptive entry
