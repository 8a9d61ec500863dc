# Beyond the paper (issue #27): stick-slip on the field case against the bit-speed set-point
# and the string's length. scenarios/field_well_b.yaml (Well B of Aarsnes & Shor 2018 on a
# distributed string) with every controller; the set-point from 30 to 120 rpm and the measured
# depth from 1500 to 3500 m (the drill pipe's length changes, the 259 m BHA stays; the hole's
# profile is Well B's, vertical to 500 m and 60 degrees from 1600 m). SSI is the stick-slip
# severity (max - min)/(2 mean) of the bit speed over the last part of the run
# (docs/model.md, metrics); Jx weighs the design model's 11 bodies.
kind: sweep
name: field_speed_length
description: "Beyond the paper: stick-slip severity and Jx on Well B vs bit-speed set-point and measured depth"
base: ../field_well_b.yaml
seed: 27
grid:
  - {name: rpm, values: [30, 60, 90, 120]}
  - {name: md, values: [1500, 2500, 3500]}               # [m]
derived:
  - {name: omega_d, path: omega_d, expr: "rpm * 2 * 3.141592653589793 / 60"}
  - {name: pipe_length, path: plant.sections.0.length, expr: "md - 259.08"}
plots:
  - kind: line
    x: rpm
    y: ssi
    hue: md
    hue_unit: "m"
    controllers: [adaptive]
    file: ssi_adaptive.png
    title: "Well B, adaptive LQR: stick-slip severity vs set-point, per measured depth"
    mark_unsettled: false
    xlabel: "bit-speed set-point [rpm]"
    ylabel: "SSI (max - min) / (2 mean) of the bit speed"
  - kind: line
    x: rpm
    y: ssi
    hue: md
    hue_unit: "m"
    controllers: [pi_speed]
    file: ssi_pi_speed.png
    title: "Well B, the rig's stiff PI: stick-slip severity vs set-point, per measured depth"
    mark_unsettled: false
    xlabel: "bit-speed set-point [rpm]"
    ylabel: "SSI (max - min) / (2 mean) of the bit speed"
  - kind: line
    x: rpm
    y: ssi
    hue: controller
    file: ssi_controllers.png
    title: "Well B: stick-slip severity vs set-point, every controller (mean over 1500-3500 m, +- sd)"
    errorbars: sd
    mark_unsettled: false
    xlabel: "bit-speed set-point [rpm]"
    ylabel: "SSI (max - min) / (2 mean) of the bit speed"
