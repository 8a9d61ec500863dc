# Beyond the paper (issue #27): a field-scale string. Well B of Aarsnes & Shor, "Torsional
# vibrations with bit off bottom: modeling, characterization and field data validation",
# J. Petroleum Sci. Eng. 163 (2018) 712-721, as their published parameters give it
# (Open-Source-Drilling-Community/Aarsnes-and-Shor-Torsional-Model, parameters_WellB.m and
# MAIN.m): the string at 2500 m measured depth, the top drive of the rig, the side friction of
# the 60 degree hole. The bit friction is ours: A&S's Well B is off bottom (no bit torque); here
# the bit is on bottom with a velocity-weakening Stribeck law falling from 6 to 3 kN m (their
# well gives no bit data), so that there is stick-slip to cure and a disturbance to measure. Read drillctl/plant/distributed.py for
# the model and docs/model.md (section 15) for the scheme.
#
# Which source each number comes from (issue #35). The paper and the public code differ, and this file takes the
# public code's set (parameters_WellB.m, MAIN.m), the one set published as runnable numbers:
#   side friction  code: mu = 0.3, fRat = 0.65, oThres = 1.5 rad/s (MAIN.m)   <- shipped
#                  paper: mu_s = 0.885, mu_d = 0.425 (f_rat = 0.48), omega_threshold = 0.9 rad/s, fitted to
#                  Well B's surface torque at 1714-1733 m and 2235 m (captions of its Figs. 15 and 16)
#   inclination    code: 0 deg to 500 m, 60 deg from 1600 m (parameters_WellB.m)   <- shipped
#                  paper: Well B's survey (Fig. 12a) is vertical to 300 m and holds 45 (then 40) deg beyond
#                  ~1250 m; "the tangent section of [Well C] is 60 deg instead of the 45 deg as in Well B" (sec. 5.4),
#                  so the code's profile is Well C's tangent angle on Well B's string
#   depth          code: MD = 2500 m (MAIN.m)   <- shipped; paper: Well B fitted at 1714-2235 m
#   BHA            code: four components (LcV, ODV, IDV) averaged into one 230 m collar; paper: "a 230 meter
#                  5 3/4 in OD BHA"; here the four components as sections (259.08 m: departure (1) below)
#   PI, top drive  both: Kp = 38 kN m s/rad, Ki = 100 kN m/rad (paper eqs. 7-9, MAIN.m), I_TD = 2900 kg m^2
#   grid           paper: 500 cells; code: 1000 cells; here 500
# Why the code's set: the paper gives its fit only as three numbers for a survey it draws but does not tabulate,
# and a mu of 0.885 stands for the normal forces its torsional-only model leaves out (tortuosity, axial load,
# sec. 2.3); the code's set is the one its authors run. docs/model.md (section 15) keeps this table.
name: field_well_b
description: "Well B of Aarsnes & Shor (2018): 2500 m string, 2900 kg m^2 top drive, 60 deg hole; every controller, 40 rpm, T = 30 s"
duration: 30.0         # [s]
omega_d: 4.1887902     # [rad/s] = 40 rpm, A&S's set-point (MAIN.m: omega_stat = 40/60*2*pi)
Ts: 0.01               # [s], A&S's control step (MAIN.m: p.dt = .01)
plant:
  kind: distributed
  sections:
    # 5.8" drill pipe, OD 146.529 mm, ID 123.024 mm, G = 61 GPa (parameters_WellB.m), the rest of the 2500 m
    - {name: drill pipe, length: 2240.92, od: 0.146529, id: 0.123024, G: 61.0e9, rho: 7850.0}
    # the BHA's four components, lengths and diameters of parameters_WellB.m (LcV, ODV, IDV), G = 67 GPa.
    # A&S lump them into one collar of 230 m with an averaged polar moment; here each is a section
    # (259.08 m in all), their J = pi (od^4 - id^4) / 32 (parameters_WellB.m's average carries an
    # extra factor pi: docs/model.md says what that would change)
    - {name: BHA 1, length: 48.70, od: 0.150473, id: 0.096207, G: 67.0e9, rho: 7850.0}
    - {name: BHA 2, length: 114.80, od: 0.187322, id: 0.098912, G: 67.0e9, rho: 7850.0}
    - {name: BHA 3, length: 56.70, od: 0.209550, id: 0.071438, G: 67.0e9, rho: 7850.0}
    - {name: BHA 4, length: 38.88, od: 0.247280, id: 0.123391, G: 67.0e9, rho: 7850.0}
  top_inertia: 2900.0  # [kg m^2], "actual top drive measured mass moment of inertia" (parameters_WellB.m)
  # ours: the bit with its near-bit sub and stabiliser lumped, the inertia of 7.4 m of the last
  # collar. A bit node of half a cell only (bit_inertia 0) shrinks with the cells, and under a
  # velocity-weakening bit law it drives the grid's highest mode instead of the string's (the
  # results then depend on the cell count: docs/model.md, section 15)
  bit_inertia: 20.0    # [kg m^2]
  cells: 500           # about 5 m a cell: the first three frequencies within 0.1 % of the frequency equation's
  damping: 0.1         # [N m s/rad per m]: ours (A&S's k_t enters their scheme per time step, not as a c)
  side_friction:
    mu: 0.3            # A&S's static friction (MAIN.m)
    ratio: 0.65        # dynamic / static (MAIN.m: fRat)
    omega_s: 1.5       # [rad/s] (MAIN.m: oThres)
    inclination: {md: [0.0, 500.0, 1600.0, 4000.0], degrees: [0.0, 0.0, 60.0, 60.0]}   # parameters_WellB.m
  drive: {kind: torque, u_max: 60000.0, lag: 0.005}   # 60 kN m (Simulator4nDOF's clip), a 5 ms VFD torque loop
  model_elements: 10   # the design model: 11 bodies; its first frequency within 2 % of the string's
friction:
  - body: bit          # the last body of the design model (body 10 of its 11); follows plant.model_elements
    stages:
      - {t_start: 0.0, kind: stribeck, T_C: 3000.0, T_B: 6000.0, c_v: 1.0, f_T: 10.0, phi_c: 0.01}
noise: {variance: 0.0, distribution: uniform, seed: 0}
# the league ranks this case by the bit-speed error cost Jw = int (w_bit - w_d)^2 dt (Jx weighs 11 design-body
# angles, and a stick-slipping PI can lead on it), and each of its rows is the mean with its 95 % interval over 10
# replicates: the stick-slip is chaotic (one ulp in a speed moves a run's peak bit speed by ~10 %), so one run
# is not a result. Replicate r: a bit-torque noise of variance 1 N^2 m^2 (1 N m rms against the 3-6 kN m of the
# bit law), seed r -- a tiny perturbation that leaves the settled runs where they are (docs/studies.md)
league: {rank_by: Jw, replicates: 10, noise_variance: 1.0}
cost: {R: 1.0e-8}      # [1/(N m)^2]: u is a torque of kN m here, Q = diag(I_22, 0) (46)
controllers:
  - {name: adaptive, kind: adaptive, n: 3, N: 220, N_min: 40, horizon: 1.5}
  - {name: lqg, kind: lqg, V: 1.0, W: 5.5, reading: printed}
  - {name: lqr, kind: lqr, horizon: 1.5}
  - {name: pi_speed, kind: pi_speed}
  - {name: torque_feedback, kind: torque_feedback}
