# Fig 6 (Section 4.2; study fig06_noise of scenarios/paper/claims.yaml, described in
# docs/studies.md): Jx at 8 s against the variance g of the zero-mean
# uniform noise added to the friction torque (drawn per sample, held, acting on the plant and
# measured), adaptive LQR and LQG, Section 4.1 case otherwise.
#
# rep is a replicate index with no scenario field: each (g, rep) point gets its own noise seed,
# derived from the sweep's seed; the figure shows the mean over the 10 replicates with the
# standard error of that mean as error bars (the spread between seeds is large at high g: the
# noise changes when the string breaks away). At g = 0 the replicates are identical: no noise.
# With noise the errors never stop moving, so "not settled" is not marked.
kind: sweep
name: fig06_noise
description: "Fig 6: Jx(8 s) vs friction-noise variance g, adaptive LQR and LQG"
base: ../single_friction.yaml
seed: 20190202
controllers: [adaptive, lqg]
set:
  noise.distribution: uniform
grid:
  - {name: g, path: noise.variance, values: [0, 1, 2, 5, 10, 20, 35, 50, 75, 100, 125, 150, 175, 200]}   # [N^2 m^2]
  - {name: rep, range: {start: 0, stop: 9, step: 1}}
plots:
  - kind: line
    x: g
    y: Jx
    hue: controller
    file: fig06.png
    title: "Fig 6: Jx(8 s) vs noise variance g (mean of 10 noise seeds, +- standard error)"
    errorbars: sem
    mark_unsettled: false
    xlabel: "g [N$^2$ m$^2$]"
    ylabel: "$J_x$(8 s) (44) [rad$^2$ s + rad$^2$/s]"
