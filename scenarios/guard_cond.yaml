# Where the order guard lambda (cond_max) of the adaptive controller matters. Section 4.1 with the
# friction on body 3 replaced by pure Coulomb friction: T_B = T_C = 60 N m and no viscous term
# (f_T = 0), so on the slipping branch T_F(omega) = T_C exactly and the measured disturbance
# T_F^eps = T_F(omega_3) - T_F(omega_d) is exactly 0 once body 3 slips forwards (here from about
# 0.065 s, and it never sticks again).
#
# N samples later the AR window holds fewer than n nonzero values: H of (38) loses rank, its
# smallest singular values are exactly 0 and cond(H) = inf. With the default lambda = 1e8 (or any
# finite lambda) those orders are rejected, the order falls to 0 and the controller applies the
# disturbance-free law; with cond_max = .inf the least-squares fit (37) divides by a zero singular
# value and the adaptive controller raises (the run is recorded with status "error"). With Table 2's
# viscous term f_T = 0.001 N m s/rad the disturbance is small but not exactly 0, H keeps its rank
# and lambda changes nothing (rows of the choices table: drillctl report --choices, make paper).
#
# single_friction.yaml (base:) with that friction and the guards written out; the paper has no
# numbers for this case (its paper: values are not inherited).
base: single_friction.yaml
name: guard_cond
description: "Order guard: 4.1 with pure Coulomb friction on body 3 (T_B = T_C = 60 N m, f_T = 0): the disturbance becomes exactly 0 (T = 8 s)"
friction:
  - body: 3
    stages:
      - {t_start: 0.0, kind: stribeck, T_C: 60.0, T_B: 60.0, c_v: 0.05, f_T: 0.0, phi_c: 1.0e-4}
controllers:
  - {name: adaptive, cond_max: 1.0e8, rho_max: 1.0}     # merged into the base's adaptive entry
