# Section 4.1 with your own controller beside the built-ins. Run from the repository root (so
# that `examples` is importable):  drillctl run examples/byo_single_friction.yaml
name: byo_single_friction
description: "Paper 4.1 (Table 2 friction, T = 8 s): the paper's controllers, the industry baselines and a user's PI"
duration: 8.0
Ts: 0.005
friction:
  - body: 3
    stages:
      - {t_start: 0.0, kind: stribeck, T_C: 60.0, T_B: 190.0, c_v: 0.05, f_T: 0.001, phi_c: 1.0e-4}
controllers:
  - {name: adaptive, kind: adaptive}
  - {name: lqr, kind: lqr}
  - {name: pi_speed, kind: pi_speed}
  - {name: torque_feedback, kind: torque_feedback}
  - {name: my_pi, kind: python, class: "examples.pi_antiwindup:PIAntiWindup", params: {Kp: 2.0, Ki: 5.0, Tt: 0.05}}
