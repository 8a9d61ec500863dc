# Beyond the paper (issue #25, study b): how late the disturbance may arrive. The 4.1 case,
# every state measured perfectly, the disturbance estimated by (25) from the accelerometer
# and the strain gauge of sensing_noise.yaml at s = 1 N m, both delayed by d samples (Ts = 5 ms),
# as a telemetry link would delay them. The adaptive LQR fits its AR model to, and forecasts
# from, the value that has arrived: a delay of d samples shifts its forecast d samples late.
# rep: each point's sensor seed is 1000 + rep.
kind: sweep
name: sensing_delay
description: "Beyond the paper: Jx(8 s) vs the delay of the (25) disturbance, adaptive LQR, LQG, LQR"
base: ../single_friction.yaml
seed: 25
controllers: [adaptive, lqg, lqr]
set:
  controllers: [{name: adaptive, kind: adaptive, n: 3, N: 220, N_min: 40, horizon: 1.5},
                {name: lqg, kind: lqg, V: 1.0, W: 5.5, reading: printed},
                {name: lqr, kind: lqr, horizon: 1.5}]
  sensors.disturbance: estimated
  sensors.radius: 0.1
  sensors.models.strain_gauge.variance: 1.0                  # s = 1 N m
  sensors.models.accelerometer.variance: 6.814e-3            # (s l / I_3)^2 [(m/s^2)^2]
grid:
  - {name: d, values: [0, 1, 2, 5, 10, 20, 40]}                   # [samples]
  - {name: rep, range: {start: 0, stop: 4, step: 1}}
derived:
  - {name: sensor_seed, path: sensors.seed, expr: "1000 + rep"}
  - {name: gauge_delay, path: sensors.models.strain_gauge.delay, expr: "d"}
  - {name: accel_delay, path: sensors.models.accelerometer.delay, expr: "d"}
  - {name: delay_ms, expr: "d * 5"}          # Ts = 5 ms
plots:
  - kind: line
    x: delay_ms
    y: Jx
    hue: controller
    file: sensing_delay.png
    title: "Jx(8 s) vs delay of the (25) disturbance (mean of 5 sensor seeds, +- sd)"
    errorbars: sd
    mark_unsettled: false
    xlabel: "delay of the accelerometer and the strain gauge [ms]"
    ylabel: "$J_x$(8 s) (44) [rad$^2$ s + rad$^2$/s]"
