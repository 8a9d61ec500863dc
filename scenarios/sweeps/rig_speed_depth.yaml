# Beyond the paper (issue #36, item 4): where each controller holds the bit out of stick-slip when
# it has only what a rig measures. scenarios/field_surface.yaml (Well B of Aarsnes & Shor 2018 on the
# distributed string, measured at the surface only: the top drive's angle, speed and torque; the bit's
# torque estimated by the Kalman filter) against the bit-speed set-point (40-120 rpm) and the measured
# depth (1500-3500 m: the drill pipe's length changes, the 259 m BHA stays, Well B's profile, vertical
# to 500 m and 60 degrees from 1600 m). The industry's controllers are tuned for each string by their
# rules (soft speed and soft torque from the pipe's impedance and the clamped-top first mode, Z-Torque),
# so they follow the depth; the rig's stiff PI keeps A&S's gains. Every point is 3 replicates, each
# with its own seed of a tiny bit-torque noise (1 N m rms, as the field sweep's) and its own seed of
# the sensors' noise. scripts/fig_rig_map.py draws the stick-slip map (docs/img/rig_speed_depth.png):
# a replicate is in stick-slip when its bit stops (below 0.1 rad/s) in the last two first-mode periods.
# 27 points x 6 controllers: 11.5 min wall with --jobs 2 on 2 CPUs shared with other work (measured once;
# the points' own wall times sum to 21.6 min).
kind: sweep
name: rig_speed_depth
description: "Beyond the paper: stick-slip on Well B under rig sensing (surface only) vs set-point and measured depth"
base: ../field_surface.yaml
seed: 36
replicates: 3
controllers: [adaptive, lqg, pi_speed, soft_speed, soft_torque, z_torque]
set: {noise.variance: 1.0}
grid:
  - {name: rpm, values: [40, 80, 120]}
  - {name: md, values: [1500, 2500, 3500]}               # [m]
derived:
  - {name: omega_d, path: omega_d, expr: "rpm * 2 * 3.141592653589793 / 60"}
  - {name: pipe_length, path: plant.sections.0.length, expr: "md - 259.08"}
  - {name: sensor_seed, path: sensors.seed, expr: "1000 + replicate"}
plots:
  - kind: line
    x: rpm
    y: ssi_cycles
    hue: controller
    file: ssi_controllers.png
    title: "Well B under rig sensing (surface only): stick-slip severity vs set-point (mean over 1500-3500 m and replicates, 95 % CI)"
    errorbars: ci95
    mark_unsettled: false
    xlabel: "bit-speed set-point [rpm]"
    ylabel: "ssi_cycles: SSI over 2 first-mode periods [-]"
  - kind: line
    x: md
    y: t_stuck
    hue: controller
    file: t_stuck_depth.png
    title: "Well B under rig sensing (surface only): time the bit is stuck in 30 s vs measured depth (mean over set-points and replicates, 95 % CI)"
    errorbars: ci95
    mark_unsettled: false
    xlabel: "measured depth [m]"
    ylabel: "t_stuck: bit below 0.1 rad/s [s]"
