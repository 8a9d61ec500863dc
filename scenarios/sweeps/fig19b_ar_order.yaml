# Fig 19b (Section 4.6, SPEC §6 ar_order): prediction of the measured friction signal by AR(n)
# models. The signal is trace.f of the adaptive run of scenarios/single_friction.yaml (Section 4.1:
# T_F^eps(phi3'(t)) of (20), no noise). For each window: fit AR(n) by least squares (37) on the N
# samples ending at t_start (drillctl.control.ar.fit_ar, no order guard: cond_max = rho_max = inf, so
# the order asked for is the order fitted), then run the model free from there to t_end
# (drillctl.control.lqr.forecast); the error is the RMS over (t_start, t_end] and over its first
# first_span seconds.
#
# Windows: "paper" is the paper's span [3.5, 7] s with N = 220. In our 4.1 run the adaptive
# controller has almost settled by 3.5 s: the signal there is a decaying oscillation of a few
# 1e-2 N m (the paper's Fig 19b shows about 0.1 N m). "oscillating" and "early" forecast where the
# signal still swings by several N m: from 1.5 s with N = 220 (fit on 0.405-1.5 s), and from 1.0 s
# with N = 140 (fit on 0.305-1.0 s, after the sticking phase of the first 0.3 s).
kind: ar_prediction
name: fig19b_ar_order
description: "Fig 19b: AR(n) forecasts of the measured friction torque of the 4.1 adaptive run"
base: ../single_friction.yaml
controller: adaptive
friction: 0
orders: [1, 2, 3, 4, 5]
N: 220
cond_max: .inf
rho_max: .inf
first_span: 0.5          # [s]
windows:
  - {name: paper, t_start: 3.5, t_end: 7.0}
  - {name: oscillating, t_start: 1.5, t_end: 3.5}
  - {name: early, t_start: 1.0, t_end: 3.0, N: 140}
file: fig19b.png
