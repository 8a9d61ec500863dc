# Section 4.2: the 4.1 case with zero-mean uniform noise of variance g = 1 N^2 m^2 on the friction.
# The noise is drawn once per sample, held over the interval, acts on the plant and is measured.
# Everything else is single_friction.yaml (base:); the paper's values are this section's own.
base: single_friction.yaml
name: friction_noise_g1
description: "Paper 4.2 (Figs 6-9): Table 2 friction plus uniform noise, variance g = 1 N^2 m^2, T = 8 s"
noise: {variance: 1.0, distribution: uniform, seed: 20190202}
paper:
  adaptive: {Jx: 91.3}
