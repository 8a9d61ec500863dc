# Beyond the paper (issue #37): the stick-slip map of the RGD bit on the Table 1 rig
# (scenarios/bit_rock_rgd.yaml) over the weight on bit (the hook load) and the set-point speed,
# for the rig's PI, the industry's torque feedback and the LQR-types, each point an ensemble of
# replicates that differ in the friction noise on the bit torque (its seed from the sweep's).
# Fixed for every point, ours: an axial damping of 5e3 N s/m, an eighth of the linear boundary
# c* = 3.94e4 N s/m of the axial delay equation (docs/model.md, section 16), so the axial steady
# state is unstable at every point (as RGD's) but the bit's bounces stay bounded up to 4 kN
# (without damping they do not from 2.5 kN on); noise of variance 1 N^2 m^2 (Section 4.2's g = 1).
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
  - {name: wob, path: friction.0.hook.wob, values: [1200.0, 2000.0, 3000.0, 4000.0]}   # [N]
  - {name: omega_d, path: omega_d, values: [5.0, 10.0, 20.0]}                         # [rad/s]
plots:
  - kind: line
    x: wob
    y: ssi
    hue: controller
    file: ssi_wob.png
    title: "RGD bit on the Table 1 rig: stick-slip severity vs WOB (mean over set-points and replicates, +- sd)"
    errorbars: sd
    mark_unsettled: false
    xlabel: "weight on bit (hook load) [N]"
    ylabel: "SSI (max - min) / (2 mean) of the bit speed"
  - kind: line
    x: wob
    y: ssi
    hue: omega_d
    hue_unit: "rad/s"
    controllers: [pi_speed]
    file: ssi_pi_speed.png
    title: "RGD bit, the rig's PI: stick-slip severity vs WOB, per set-point"
    errorbars: sd
    mark_unsettled: false
    xlabel: "weight on bit (hook load) [N]"
    ylabel: "SSI (max - min) / (2 mean) of the bit speed"
