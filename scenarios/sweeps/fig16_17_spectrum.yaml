# Figs 16-17 (Section 4.5, SPEC §6 spectrum): steady-state amplitudes of phi and dphi of every
# body (and of u) under a sinusoidal torque on body 3, adaptive LQR vs LQG, 61 frequencies
# log-spaced over [0.1, 20] Hz. Each frequency runs settle = 8 s, then measures whole periods:
# at least 3, and at least 2 s of them (so 6 periods at 3 Hz, 40 at 20 Hz, 3 at 0.1 Hz = 30 s). The slowest LQG
# closed-loop mode decays as e^(-t/1 s), so after 8 s a transient is 3e-4 of its start.
kind: spectrum
name: fig16_17_spectrum
description: "Figs 16-17: amplitude spectra under a 10 N m sinusoidal torque on body 3"
base: ../sinusoid.yaml
controllers: [adaptive, lqg]
frequencies: {start: 0.1, stop: 20.0, num: 61, spacing: log}
settle: 8.0
periods: 3
min_window: 2.0
residual_max: 0.01
ratio: [lqg, adaptive]
figures:
  - {file: fig16.png, body: 1, title: "Fig 16: amplitude spectra of body 1 (adaptive vs LQG)"}
  - {file: fig17.png, body: 3, title: "Fig 17: amplitude spectra of body 3 (adaptive vs LQG)"}
