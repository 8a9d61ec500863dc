# Section 4.5 at one frequency: model (4) without a friction law, a sinusoidal torque on body 3
# (1 Hz, 10 N m), both controllers steering the state to the origin (omega_d = 0). The spectrum
# study (sweeps/fig16_17_spectrum.yaml) runs this at 61 frequencies from 0.1 to 20 Hz.
name: sinusoid
description: "Paper 4.5 at 1 Hz: 10 N m sinusoidal torque on body 3, no friction, steer to the origin"
duration: 10.0
omega_d: 0.0
Ts: 0.005
friction:
  - body: 3
    stages:
      - {kind: sinusoid, amplitude: 10.0, frequency: 1.0, phase: 0.0}
controllers:
  - {kind: adaptive, name: adaptive, n: 3, N: 220, N_min: 40}
  - {kind: lqg, name: lqg, V: 1.0, W: 5.5}
