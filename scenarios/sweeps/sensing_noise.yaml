# Beyond the paper (issue #25, study a): how much noise on the two sensors of (24)-(25) the
# adaptive scheme's advantage survives. The 4.1 case, every state measured perfectly (the
# paper's setting), the disturbance estimated by (25) from an accelerometer (l = 0.1 m) and a
# strain gauge whose noise is swept. s is the rms torque error [N m] each sensor alone puts on
# the disturbance: the gauge's rms is s, the accelerometer's s l / I_3 (its reading is scaled
# by I_3 / l in (25)), so the two contribute equally and f's error has rms s sqrt(2).
# rep is a replicate: each point gets its own sensor seed (1000 + rep); the friction itself is
# noise-free, so at s = 0 the replicates are identical. The LQG does not use the disturbance:
# its line is flat, the yardstick the adaptive LQR must stay under.
kind: sweep
name: sensing_noise
description: "Beyond the paper: Jx(8 s) vs noise on the (24)-(25) sensors, adaptive LQR, LQG, LQR"
base: ../single_friction.yaml
seed: 25
controllers: [adaptive, lqg, lqr]
set:
  controllers: [{name: adaptive, kind: adaptive, n: 3, N: 220, N_min: 40, horizon: 1.5},
                {name: lqg, kind: lqg, V: 1.0, W: 5.5, reading: printed},
                {name: lqr, kind: lqr, horizon: 1.5}]
  sensors.disturbance: estimated
  sensors.radius: 0.1
grid:
  - {name: s, values: [0, 0.5, 1, 2, 5, 10, 20]}        # [N m]
  - {name: rep, range: {start: 0, stop: 4, step: 1}}
derived:
  - {name: sensor_seed, path: sensors.seed, expr: "1000 + rep"}
  - {name: gauge_var, path: sensors.models.strain_gauge.variance, expr: "s ** 2"}
  - {name: accel_var, path: sensors.models.accelerometer.variance, expr: "(s * 0.1 / 1.2114) ** 2"}
plots:
  - kind: line
    x: s
    y: Jx
    hue: controller
    file: sensing_noise.png
    title: "Jx(8 s) vs noise on the (25) sensors (mean of 5 sensor seeds, +- sd)"
    errorbars: sd
    mark_unsettled: false
    xlabel: "rms torque error of each (25) sensor, s [N m]"
    ylabel: "$J_x$(8 s) (44) [rad$^2$ s + rad$^2$/s]"
