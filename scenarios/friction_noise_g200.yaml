# Section 4.2: the 4.1 case with zero-mean uniform noise of variance g = 200 N^2 m^2 on the friction.
# The noise is drawn once per sample, held over the interval, acts on the plant and is measured.
# friction_noise_g1.yaml (base:) with the variance changed; the paper's values are this case's own.
base: friction_noise_g1.yaml
name: friction_noise_g200
description: "Paper 4.2 (Figs 6-9): Table 2 friction plus uniform noise, variance g = 200 N^2 m^2, T = 8 s"
noise: {variance: 200.0}
paper:
  adaptive: {Jx: 101.3}
