# Fig 18a (Section 4.6, SPEC §6 window_and_ts): Jx at 8 s of the adaptive controller against the
# length of the measurement window T_N = N Ts, one curve per sampling period Ts, T_horizon = 1.5 s,
# n = 3, on the Section 4.1 case (Table 2 friction, omega_d = 10 rad/s).
#
# Derived values (evaluated per point, in order):
#   N        = round(T_N / Ts)            window [samples]; the realised window is N Ts (column T_N_eff)
#   N_min    = min(N, round(0.2 / Ts))    samples before the AR model is used: the paper's 40 samples
#                                         at Ts = 5 ms kept as 0.2 s at every Ts; min() keeps
#                                         n < N_min <= N, which the scenario validator requires
#   duration = Ts * round(8 / Ts)         8 s is not a whole number of samples for Ts = 3, 6, 7 ms
#                                         (the validator rejects it), so those runs end at the
#                                         nearest sample: 8.001, 7.998, 8.001 s; Jx is flat by then
kind: sweep
name: fig18a_window
description: "Fig 18a: Jx(8 s) of the adaptive LQR vs T_N = N Ts, one curve per Ts (T_horizon = 1.5 s, n = 3)"
base: ../single_friction.yaml
seed: 20190418
controllers: [adaptive]
set:
  controllers.adaptive.n: 3
  controllers.adaptive.horizon: 1.5
grid:
  - {name: Ts, path: Ts, values: [0.003, 0.004, 0.005, 0.006, 0.007]}       # [s]
  - {name: T_N, range: {start: 0.1, stop: 2.0, step: 0.05}}                # [s], 39 values
derived:
  - {name: N, path: controllers.adaptive.N, expr: "round(T_N / Ts)"}
  - {name: N_min, path: controllers.adaptive.N_min, expr: "min(N, round(0.2 / Ts))"}
  - {name: T_N_eff, expr: "N * Ts"}
  - {name: duration, path: duration, expr: "Ts * round(8.0 / Ts)"}
plots:
  - kind: line
    x: T_N
    y: Jx
    hue: Ts
    hue_unit: s
    file: fig18a.png
    title: "Fig 18a: adaptive LQR, Jx(8 s) vs T_N = N Ts (T_horizon = 1.5 s, n = 3)"
    xlabel: "$T_N = N\\,T_s$ [s]"
    ylabel: "$J_x$(8 s) (44) [rad$^2$ s + rad$^2$/s]"
