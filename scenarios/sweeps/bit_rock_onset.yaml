# Beyond the paper (issue #37): the stick-slip map's onset at 10 and 20 rad/s resolved to 200 N
# (scenarios/sweeps/bit_rock_map.yaml brackets it between its 2 and 3 kN points), to set beside the
# load at which the bounce lifts a rigidly turning bit off the bottom (2.38-2.47 kN at these
# set-points, drillctl/studies/bitrock_stability.lift_off_load; docs/studies.md). Everything else
# is the map's: its base, axial damping, noise, seed, replicates and runs from rest.
kind: sweep
name: bit_rock_onset
description: "Beyond the paper: the RGD bit's stick-slip onset in WOB at 10 and 20 rad/s, 200 N apart, the rig's PI and the adaptive LQR"
base: ../bit_rock_rgd.yaml
seed: 37
controllers: [pi_speed, adaptive]
set:
  friction.0.damping: 5000.0          # [N s/m], the map's
  noise.variance: 1.0                 # [N^2 m^2], the map's
replicates: 3
grid:
  - {name: hook_load, path: friction.0.hook.wob, values: [2000.0, 2200.0, 2400.0, 2600.0, 2800.0, 3000.0]}   # [N]
  - {name: omega_d, path: omega_d, values: [10.0, 20.0]}                                             # [rad/s]
plots:
  - kind: line
    x: hook_load
    y: ssi
    hue: omega_d
    hue_unit: "rad/s"
    file: ssi_onset.png
    title: "RGD bit on the Table 1 rig: stick-slip severity vs WOB near the onset (95 % t interval)"
    errorbars: ci95
    mark_unsettled: false
    xlabel: "weight on bit (hook load) [N]"
    ylabel: "SSI (max - min) / (2 mean) of the bit speed"
