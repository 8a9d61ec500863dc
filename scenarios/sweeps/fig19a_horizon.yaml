# Fig 19a (Section 4.6, SPEC §6 horizon): Jx at 8 s of the adaptive controller against the LQR
# horizon T_horizon = S Ts, on the Section 4.1 case with the defaults n = 3, N = 220, N_min = 40,
# Ts = 5 ms. S = round(T_horizon / Ts) is computed by the controller.
kind: sweep
name: fig19a_horizon
description: "Fig 19a: Jx(8 s) of the adaptive LQR vs T_horizon (n = 3, N = 220, Ts = 5 ms)"
base: ../single_friction.yaml
seed: 20190418
controllers: [adaptive]
grid:
  - {name: T_horizon, path: controllers.adaptive.horizon, range: {start: 0.05, stop: 3.0, step: 0.05}}  # [s], 60 values
plots:
  - kind: line
    x: T_horizon
    y: Jx
    file: fig19a.png
    title: "Fig 19a: adaptive LQR, Jx(8 s) vs T_horizon (n = 3, N = 220, Ts = 5 ms)"
    xlabel: "$T_{horizon}$ [s]"
    ylabel: "$J_x$(8 s) (44) [rad$^2$ s + rad$^2$/s]"
    yscale: log            # Jx grows by an order of magnitude where short horizons fail
