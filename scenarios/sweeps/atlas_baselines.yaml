# The atlas with every built-in controller (issue #26, beyond the paper; described in docs/studies.md):
# the space and sample of atlas.yaml, its first 1024 samples (a Sobol' prefix: the same parameter
# values; the noise seeds derive from this file's settings, so they differ), and beside
# the adaptive LQR, the LQG and the plain LQR the baselines: open loop, the rig's PI on the speed and
# torque feedback (Python loop, about 45 friction events a run: a point takes three times as long,
# which is why atlas.yaml leaves them out).
#
# Where does the adaptive LQR win? (atlas.yaml's own comment follows)
#
# A scrambled Sobol' sample of the friction space around the paper's cases: every sample is a
# 9 s run from rest of the Table 1 chain under a friction on the bit that switches once, with
# or without 4.4's second friction on body 2, and the adaptive LQR, the LQG and the plain LQR run on
# the same noise.
# The ranges bracket each of the paper's cases (4.1-4.4) with room on each side; each range's
# reasoning is in its `why`. The atlas writes wins.csv, binned.csv, outcomes.csv,
# sensitivity.csv, headline.md and atlas_<rival>.png beside summary.parquet.
kind: sweep
name: atlas_baselines
description: "Atlas of every built-in controller: 1024 samples of atlas.yaml's space"
base: ../atlas_base.yaml
seed: 2026
set:
  controllers:
    - {name: adaptive, kind: adaptive, n: 3, N: 220, N_min: 40, horizon: 1.5}
    - {name: lqg, kind: lqg, V: 1.0, W: 5.5, reading: printed}
    - {name: lqr, kind: lqr, horizon: 1.5}
    - {name: open_loop, kind: open_loop}
    - {name: pi_speed, kind: pi_speed}
    - {name: torque_feedback, kind: torque_feedback}
sample:
  method: sobol
  n: 1024
  focus: adaptive
  parameters:
    - name: frictions
      path: friction
      labels: [one, two]
      values:
        - [{body: 3, stages: [{t_start: 0.0, T_C: 60.0, T_B: 190.0, c_v: 0.05, f_T: 0.001, phi_c: 1.0e-4},
                              {t_start: 1.0, T_C: 60.0, T_B: 190.0, c_v: 0.05, f_T: 0.001, phi_c: 1.0e-4}]}]
        - [{body: 3, stages: [{t_start: 0.0, T_C: 60.0, T_B: 190.0, c_v: 0.05, f_T: 0.001, phi_c: 1.0e-4},
                              {t_start: 1.0, T_C: 60.0, T_B: 190.0, c_v: 0.05, f_T: 0.001, phi_c: 1.0e-4}]},
           {body: 2, stages: [{t_start: 0.0, T_C: 100.0, T_B: 160.0, c_v: 0.05, f_T: 0.001, phi_c: 1.0e-4}]}]
      why: "4.1-4.3 have one friction, on the bit; 4.4 adds T2 = Table 4's law on body 2"
    - name: T_C
      path: friction.0.stages.0.T_C
      low: 20.0
      high: 200.0
      why: "Coulomb torque before the switch [N m]: the paper's 45 (4.3 after), 60 (4.1, 4.2, 4.4), 100 (4.4 T2), 200 (4.3 before)"
    - name: dT
      low: 0.0
      high: 300.0
      why: "T_B - T_C [N m], the stick-slip drive: the paper's 10 (4.3 before), 60, 130 (4.1), 140 (4.4), 266 (4.3 after)"
    - name: c_v
      path: friction.0.stages.0.c_v
      low: 0.01
      high: 0.25
      scale: log
      why: "Stribeck steepness [s/rad], one value for both stages: the paper's 0.05 throughout, a factor 5 each way"
    - name: f_T
      path: friction.0.stages.0.f_T
      low: 0.0002
      high: 0.005
      scale: log
      why: "viscous coefficient [N m s/rad], both stages: the paper's 0.001, a factor 5 each way"
    - name: omega_d
      path: omega_d
      low: 5.0
      high: 20.0
      why: "set point [rad/s]: the paper's 10 (every case), half and twice it"
    - name: t_switch
      path: friction.0.stages.1.t_start
      low: 1.0
      high: 5.0
      why: "time of the friction switch [s]: the paper's 1 s (4.3) to 5 s, which leaves 4 s of the 9 s run after it"
    - name: T_C2
      path: friction.0.stages.1.T_C
      low: 20.0
      high: 200.0
      why: "Coulomb torque after the switch [N m], the range of T_C"
    - name: dT2
      low: 0.0
      high: 300.0
      why: "T_B - T_C after the switch [N m], the range of dT (T_C2 = T_C and dT2 = dT is no switch)"
    - name: g
      path: noise.variance
      low: 0.0
      high: 200.0
      why: "variance of the friction noise [N^2 m^2]: the paper's 0 (4.1), 1 and 200 (4.2)"
derived:
  - {name: T_B, path: friction.0.stages.0.T_B, expr: "T_C + dT"}
  - {name: T_B2, path: friction.0.stages.1.T_B, expr: "T_C2 + dT2"}
  - {name: c_v2, path: friction.0.stages.1.c_v, expr: "c_v"}
  - {name: f_T2, path: friction.0.stages.1.f_T, expr: "f_T"}
