# Beyond the paper (issue #36): the field string of field_well_b.yaml measured as a rig measures it.
# At the surface, every control step: the top drive's angle (an encoder), its speed and the drive's
# torque reading (a torque drive: the signal `current` is its torque in N m). Downhole, an at-bit tool's
# speed and torque (tob: the torque the string applies to the bit, a strain gauge on the near-bit sub)
# sent up by mud-pulse telemetry: a new value every 4 s, 6 s late, 12-bit words (the mud_pulse link of
# drillctl/scenario/sensing.py, whose numbers it cites: a frame of these two words). The bit's
# disturbance is still the Kalman filter's to estimate (disturbance: observer), now helped by the late
# torque reading, and the adaptive LQR's AR model is fed that estimate. The estimator works on the largest
# modal truncation of the design model these signals see (sensors.design_model: auto; docs/model.md,
# section 17) and uses each reading for the instant it was taken (sensors.estimator: delay_aware). The
# industry controllers are tuned for the string: soft speed and soft torque (Kyllingstad & Nessjoen
# 2009) from the drill pipe's impedance and the clamped-top first mode, Z-Torque (Dwars 2015).
name: field_mud_pulse
description: "field_well_b measured at the surface plus an at-bit speed and torque by mud pulse (4 s, 6 s late); every controller and the string-tuned industry ones"
base: field_well_b.yaml
sensors:
  measured: surface_downhole     # phi0, dphi0, current (the drive's torque), dphi10 (the bit's speed), tob
  seed: 1
  disturbance: observer          # the bit's torque estimated by the filter, never read
  models:
    phi0: {resolution: 1.534e-3}                       # 4096 counts a turn [rad]
    dphi0: {variance: 1.0e-4, cutoff: 50.0}            # 0.01 rad/s rms, 50 Hz [(rad/s)^2, Hz]
    current: {variance: 4.0e4, resolution: 10.0}       # the VFD's torque estimate: 200 N m rms, 10 N m steps
    dphi10: {variance: 2.5e-3, link: mud_pulse, full_scale: 20.0}   # 0.05 rad/s rms; +-20 rad/s in 12 bits
    tob: {variance: 1.0e4, link: mud_pulse, full_scale: 20000.0}    # ours: 100 N m rms; +-20 kN m in 12 bits [N m]
controllers:
  - {name: soft_speed, kind: pi_speed, rule: soft_speed}
  - {name: soft_torque, kind: pi_speed, rule: soft_torque}
  - {name: z_torque, kind: torque_feedback, tf_rule: z_torque}
