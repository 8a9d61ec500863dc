# Beyond the paper (issue #25, study c): surface-only against full measurement. The sensors
# of scenarios/surface_only.yaml (an encoder, a speed signal and a current sensor at the top
# drive; the (25) accelerometer and strain gauge downhole), with every state measured through
# the same kind of sensors (full: encoders of 4096 counts on every body, speeds of 0.01 rad/s
# rms) or only the surface's three (surface: phi0, dphi0, current, the other six states from
# the Kalman estimator). The downhole pair's telemetry delay d is swept.
# rep: each point's sensor seed is 1000 + rep.
kind: sweep
name: sensing_surface
description: "Beyond the paper: Jx(8 s), surface-only against full measurement, vs telemetry delay"
base: ../surface_only.yaml
seed: 25
controllers: [adaptive, lqg, lqr]
set:
  sensors.models.phi1: {resolution: 1.534e-3}
  sensors.models.phi2: {resolution: 1.534e-3}
  sensors.models.phi3: {resolution: 1.534e-3}
  sensors.models.dphi1: {variance: 1.0e-4, cutoff: 100.0}
  sensors.models.dphi2: {variance: 1.0e-4, cutoff: 100.0}
  sensors.models.dphi3: {variance: 1.0e-4, cutoff: 100.0}
grid:
  - {name: measured, path: sensors.measured, values: [full, surface]}
  - {name: d, values: [0, 5, 10, 20]}                               # [samples]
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
    hue: measured
    controllers: [adaptive]
    file: sensing_surface_adaptive.png
    title: "adaptive LQR: Jx(8 s), full vs surface-only measurement (5 sensor seeds, +- sd)"
    errorbars: sd
    mark_unsettled: false
    xlabel: "telemetry delay of the (25) sensors [ms]"
    ylabel: "$J_x$(8 s) (44) [rad$^2$ s + rad$^2$/s]"
  - kind: line
    x: delay_ms
    y: Jx
    hue: measured
    controllers: [lqg]
    file: sensing_surface_lqg.png
    title: "LQG: Jx(8 s), full vs surface-only measurement (5 sensor seeds, +- sd)"
    errorbars: sd
    mark_unsettled: false
    xlabel: "telemetry delay of the (25) sensors [ms]"
    ylabel: "$J_x$(8 s) (44) [rad$^2$ s + rad$^2$/s]"
  - kind: line
    x: delay_ms
    y: Jx
    hue: measured
    controllers: [lqr]
    file: sensing_surface_lqr.png
    title: "plain LQR: Jx(8 s), full vs surface-only measurement (5 sensor seeds, +- sd)"
    errorbars: sd
    mark_unsettled: false
    xlabel: "telemetry delay of the (25) sensors [ms]"
    ylabel: "$J_x$(8 s) (44) [rad$^2$ s + rad$^2$/s]"
