# Fig 18b (Section 4.6, SPEC §6 window_and_ts): Jx at 8 s of the adaptive controller against the
# sampling period Ts at a fixed window T_N = 1.5 s, n = 3, T_horizon = 1.5 s, Section 4.1 case.
#
# Derived values (per point, in order):
#   N        = round(1.5 / Ts)            the window of T_N = 1.5 s in samples (realised: T_N_eff = N Ts)
#   N_min    = min(N, round(0.2 / Ts))    0.2 s of warm-up at every Ts (the paper's 40 samples at
#                                         5 ms); keeps n < N_min <= N as the validator requires
#   duration = Ts * round(8 / Ts)         the whole number of samples nearest to 8 s (8 s itself is
#                                         not one for most of these Ts); Jx is flat by then
kind: sweep
name: fig18b_ts
description: "Fig 18b: Jx(8 s) of the adaptive LQR vs Ts at T_N = 1.5 s, n = 3, T_horizon = 1.5 s"
base: ../single_friction.yaml
seed: 20190418
controllers: [adaptive]
set:
  controllers.adaptive.n: 3
  controllers.adaptive.horizon: 1.5
grid:
  - {name: Ts, path: Ts, range: {start: 0.003, stop: 0.007, step: 0.0001}}   # [s], 41 values
derived:
  - {name: N, path: controllers.adaptive.N, expr: "round(1.5 / Ts)"}
  - {name: N_min, path: controllers.adaptive.N_min, expr: "min(N, round(0.2 / Ts))"}
  - {name: T_N_eff, expr: "N * Ts"}
  - {name: duration, path: duration, expr: "Ts * round(8.0 / Ts)"}
plots:
  - kind: line
    x: Ts
    y: Jx
    file: fig18b.png
    title: "Fig 18b: adaptive LQR, Jx(8 s) vs Ts (T_N = 1.5 s, n = 3, T_horizon = 1.5 s)"
    xlabel: "$T_s$ [s]"
    ylabel: "$J_x$(8 s) (44) [rad$^2$ s + rad$^2$/s]"
