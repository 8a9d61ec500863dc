# Beyond the paper (issue #36, item 4): the companion of rig_speed_depth.yaml over the hole's
# inclination. scenarios/field_surface.yaml (Well B at 2500 m measured at the surface only) with the
# tangent section's angle (Well B's profile: vertical to 500 m, building to the angle at 1600 m and
# holding it) at 0, 30 and 60 degrees (60: the shipped case; the side friction grows with sin of the
# angle, 0 has none), against the bit-speed set-point. 3 replicates a point, each with its own seed of
# the 1 N m rms bit-torque noise and of the sensors' noise; scripts/fig_rig_map.py --axis inclination
# draws its map (docs/img/rig_speed_inclination.png). 27 points x 6 controllers: 8.5 min wall with
# --jobs 2 on 2 shared CPUs (measured once; the points' own wall times sum to 16.1 min).
kind: sweep
name: rig_speed_inclination
description: "Beyond the paper: stick-slip on Well B under rig sensing (surface only) vs set-point and hole inclination"
base: ../field_surface.yaml
seed: 37
replicates: 3
controllers: [adaptive, lqg, pi_speed, soft_speed, soft_torque, z_torque]
set: {noise.variance: 1.0}
grid:
  - {name: rpm, values: [40, 80, 120]}
  - {name: inclination, values: [0, 30, 60]}            # [degrees] of the tangent section
derived:
  - {name: omega_d, path: omega_d, expr: "rpm * 2 * 3.141592653589793 / 60"}
  - {name: angle_build, path: plant.side_friction.inclination.degrees.2, expr: "inclination"}
  - {name: angle_hold, path: plant.side_friction.inclination.degrees.3, expr: "inclination"}
  - {name: sensor_seed, path: sensors.seed, expr: "1000 + replicate"}
plots:
  - kind: line
    x: rpm
    y: ssi_cycles
    hue: controller
    file: ssi_controllers.png
    title: "Well B under rig sensing (surface only): stick-slip severity vs set-point (mean over inclinations and replicates, 95 % CI)"
    errorbars: ci95
    mark_unsettled: false
    xlabel: "bit-speed set-point [rpm]"
    ylabel: "ssi_cycles: SSI over 2 first-mode periods [-]"
