# Beyond the paper (issue #37): the stick-slip map of the RGD bit on the Table 1 rig
# (scenarios/bit_rock_rgd.yaml) over the weight on bit (the hook load) and the set-point speed,
# for the rig's PI, the industry's torque feedback and the LQR-types, each point an ensemble of
# replicates that differ in the friction noise on the bit torque (its seed from the sweep's).
# Fixed for every point, ours: an axial damping of 5e3 N s/m, an eighth of the linear boundary
# c* = 3.94e4 N s/m of the axial delay equation (docs/model.md, section 16), so the axial steady
# state is unstable at every point (as RGD's); without damping the bit's bounces grow without
# bound from 2.5 kN on, with it they stay within 2 cm of the start up to 3 kN (at 4 kN and 20
# rad/s the PI's and torque feedback's bit still ends above its start). Noise of variance
# 1 N^2 m^2 (Section 4.2's g = 1). Where the bit sticks and slips (3-4 kN) its SSI converges in
# dt within about 20 % (PI at 3 kN, 10 rad/s: 0.725 at dt = 2.5e-4 s, 0.608 at 1.25e-4 s) and its
# mean ROP does not (the bounces are chaotic); below the onset both converge (PI at 2 kN,
# 5 rad/s: SSI 0.305, 0.309). docs/studies.md has the map.
kind: sweep
name: bit_rock_map
description: "Beyond the paper: stick-slip severity of the RGD bit on the Table 1 rig vs WOB and set-point, PI, torque feedback, LQR, adaptive LQR"
base: ../bit_rock_rgd.yaml
seed: 37
controllers: [pi_speed, torque_feedback, lqr, adaptive]
set:
  friction.0.damping: 5000.0          # [N s/m]
  noise.variance: 1.0                 # [N^2 m^2]
replicates: 3
grid:
  - {name: hook_load, path: friction.0.hook.wob, values: [1200.0, 2000.0, 3000.0, 4000.0]}   # [N]
  - {name: omega_d, path: omega_d, values: [5.0, 10.0, 20.0]}                         # [rad/s]
plots:
  - kind: line
    x: hook_load
    y: ssi
    hue: controller
    file: ssi_wob.png
    title: "RGD bit on the Table 1 rig: stick-slip severity vs WOB (mean over set-points and replicates, 95 % t interval)"
    errorbars: ci95
    mark_unsettled: false
    xlabel: "weight on bit (hook load) [N]"
    ylabel: "SSI (max - min) / (2 mean) of the bit speed"
  - kind: line
    x: hook_load
    y: ssi
    hue: omega_d
    hue_unit: "rad/s"
    controllers: [pi_speed]
    file: ssi_pi_speed.png
    title: "RGD bit, the rig's PI: stick-slip severity vs WOB, per set-point"
    errorbars: ci95
    mark_unsettled: false
    xlabel: "weight on bit (hook load) [N]"
    ylabel: "SSI (max - min) / (2 mean) of the bit speed"
