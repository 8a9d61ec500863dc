# Beyond the paper (issue #25): the 4.1 case measured as a rig would measure it.
# At the surface: the top drive's angle (an encoder), its speed and the motor current, the
# signals a rig always has. Downhole: the accelerometer and the strain gauge of the paper's
# Fig. 2, which give the bit's disturbance by (24)-(25), arrive late (telemetry) and noisy.
# The three state-feedback controllers get a Kalman estimate of the other six states; the
# LQG's output matrix of (41) is the same three rows. Compare with single_friction.yaml
# (every state and the disturbance read off the plant, the paper's setting).
name: surface_only
description: "Surface-only sensing on 4.1: top-drive angle and speed and motor current measured, the bit's disturbance by (24)-(25) 10 samples late"
duration: 8.0          # [s]
omega_d: 10.0          # [rad/s]
Ts: 0.005              # [s]
plant:
  kind: lumped_chain   # Table 1
  inertias: [5.56e-2, 0.1, 0.1, 1.2114]   # [kg m^2]
  stiffness: [200.0, 200.0, 200.0]        # [N m/rad]
  damping: [1.0, 1.0, 1.0]                # [N m s/rad]
  R_DC: 0.472          # [Ohm]
  L: 7.85e-3           # [H]
  K_e: 4.9             # [N m/A]
  u_max: 200.0         # [V]
friction:
  - body: 3
    stages:
      - {t_start: 0.0, kind: stribeck, T_C: 60.0, T_B: 190.0, c_v: 0.05, f_T: 0.001, phi_c: 1.0e-4}
noise: {variance: 0.0, distribution: uniform, seed: 0}
cost: {R: 1.0e-4}      # Q = diag(I_8, 0) by default (46)
integrator: {kind: hybrid_exponential, substeps: 5}
sensors:
  measured: surface         # phi0, dphi0, current: the top drive's angle and speed, the motor current
  disturbance: estimated   # T_dist = I_3 a / l - T_B (25)
  radius: 0.1              # l of (24) [m]: the accelerometer 10 cm off the bit's axis
  seed: 1                  # the sensors' own noise stream
  models:
    # an encoder of 4096 counts per turn on the top drive
    phi0: {resolution: 1.534e-3}                       # 2 pi / 4096 [rad]
    # its speed, differenced and filtered: 0.01 rad/s rms, 100 Hz bandwidth
    dphi0: {variance: 1.0e-4, cutoff: 100.0}           # [(rad/s)^2], [Hz]
    # a current sensor: 0.03 A rms on a 12-bit converter over +-20 A
    current: {variance: 9.0e-4, resolution: 0.01}      # [A^2], [A]
    # downhole: 0.05 m/s^2 rms and 0.5 N m rms, 10 samples (50 ms) of telemetry latency: a
    # fast downhole link (mud-pulse telemetry takes seconds); scenarios/sweeps/sensing_delay.yaml
    # and sensing_surface.yaml show what each latency costs
    accelerometer: {variance: 2.5e-3, delay: 10}        # [(m/s^2)^2], [samples]
    strain_gauge: {variance: 0.25, delay: 10}           # [(N m)^2], [samples]
controllers:
  - {name: adaptive, kind: adaptive, n: 3, N: 220, N_min: 40, horizon: 1.5}
  - {name: lqg, kind: lqg, V: 1.0, W: 5.5, reading: printed}
  - {name: lqr, kind: lqr, horizon: 1.5}
