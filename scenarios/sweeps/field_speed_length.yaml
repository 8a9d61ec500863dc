# Beyond the paper (issue #27): stick-slip on the field case against the bit-speed set-point
# and the string's length. scenarios/field_well_b.yaml (Well B of Aarsnes & Shor 2018 on a
# distributed string) with every controller; the set-point from 30 to 120 rpm and the measured
# depth from 1500 to 3500 m (the drill pipe's length changes, the 259 m BHA stays; the hole's
# profile is Well B's, vertical to 500 m and 60 degrees from 1600 m). ssi_cycles is the stick-slip
# severity (max - min)/(2 mean) of the bit speed over the last two periods of the string's first
# mode (11 s at 2500 m: the window follows the string); Jx weighs the design model's 11 bodies.
# The stick-slip is sensitive (a perturbation of 1e-6 moves a run by a whole slip), so every point
# is 5 replicates, each with its own seed of a tiny bit-torque noise (1 N m rms against the 3-6 kN m
# of the bit law, as the league's ensemble of the case), and each figure gives the mean with its
# 95 % interval (stats.csv: per point and controller).
kind: sweep
name: field_speed_length
description: "Beyond the paper: stick-slip severity and Jx on Well B vs bit-speed set-point and measured depth"
base: ../field_well_b.yaml
seed: 27
replicates: 5
set: {noise.variance: 1.0}
grid:
  - {name: rpm, values: [30, 60, 90, 120]}
  - {name: md, values: [1500, 2500, 3500]}               # [m]
derived:
  - {name: omega_d, path: omega_d, expr: "rpm * 2 * 3.141592653589793 / 60"}
  - {name: pipe_length, path: plant.sections.0.length, expr: "md - 259.08"}
plots:
  - kind: line
    x: rpm
    y: ssi_cycles
    hue: md
    hue_unit: "m"
    controllers: [adaptive]
    file: ssi_adaptive.png
    title: "Well B, adaptive LQR: stick-slip severity vs set-point, per measured depth"
    mark_unsettled: false
    xlabel: "bit-speed set-point [rpm]"
    ylabel: "ssi_cycles: SSI over 2 first-mode periods [-]"
  - kind: line
    x: rpm
    y: ssi_cycles
    hue: md
    hue_unit: "m"
    controllers: [pi_speed]
    file: ssi_pi_speed.png
    title: "Well B, the rig's stiff PI: stick-slip severity vs set-point, per measured depth"
    mark_unsettled: false
    xlabel: "bit-speed set-point [rpm]"
    ylabel: "ssi_cycles: SSI over 2 first-mode periods [-]"
  - kind: line
    x: rpm
    y: ssi_cycles
    hue: controller
    file: ssi_controllers.png
    title: "Well B: stick-slip severity vs set-point, every controller (mean over 1500-3500 m and replicates, 95 % CI)"
    errorbars: ci95
    mark_unsettled: false
    xlabel: "bit-speed set-point [rpm]"
    ylabel: "ssi_cycles: SSI over 2 first-mode periods [-]"
