# Beyond the paper (issue #36): the field string of field_well_b.yaml with what every rig measures and
# nothing more: the top drive's angle (an encoder), its speed and the drive's torque reading (a torque
# drive: the signal `current` is its torque in N m), every control step. No one reads the bit's speed or
# torque: the Kalman filter estimates the string's state on the largest modal truncation these signals
# see (sensors.design_model: auto, here the rigid rotation, the first two flexible modes and the static
# mode; docs/model.md, section 17) and the bit's torque as a random-walk state (disturbance: observer),
# which is what the adaptive LQR's AR model is fed. With field_mud_pulse.yaml (the same plus an at-bit
# speed by mud pulse) it is the field case under rig sensing:
#   drillctl league scenarios/field_surface.yaml scenarios/field_mud_pulse.yaml
name: field_surface
description: "field_well_b measured at the surface only (top-drive angle, speed, torque), the bit's torque estimated; every controller and the string-tuned industry ones"
base: field_well_b.yaml
sensors:
  measured: surface              # phi0, dphi0, current (the drive's torque)
  disturbance: observer          # the bit's torque estimated by the filter, never read
  seed: 1
  models:
    phi0: {resolution: 1.534e-3}                       # 4096 counts a turn [rad]
    dphi0: {variance: 1.0e-4, cutoff: 50.0}            # 0.01 rad/s rms, 50 Hz [(rad/s)^2, Hz]
    current: {variance: 4.0e4, resolution: 10.0}       # the VFD's torque estimate: 200 N m rms, 10 N m steps
controllers:
  - {name: soft_speed, kind: pi_speed, rule: soft_speed}
  - {name: soft_torque, kind: pi_speed, rule: soft_torque}
  - {name: z_torque, kind: torque_feedback, tf_rule: z_torque}
