# Beyond the paper (issue #37): the paper's rig (Table 1) drilling with a drag bit under the
# bit-rock interaction of Richard, Germay & Detournay, "A simplified model to explore the root
# cause of stick-slip vibrations in drilling systems with drag bits", J. Sound Vib. 305 (2007)
# 432-456: the depth of cut d = n (U(t) - U(t - t_n)) over the last 2 pi/n of the bit's rotation
# (a state-dependent delay) gives the weight and torque on bit; the bit's axial motion is its own.
# Read drillctl/plant/bitrock.py and bitrock_step.py for the model and docs/model.md (section 16)
# for the scheme. Where each number comes from:
#   [AvdW] the RGD law's parameters as Aarsnes & van de Wouw (J. Sound Vib. 444 (2019) 127-151)
#          publish them with their code (ulfjakob/AxialTorsionalDrillString, Coupled/parameters.m);
#   [T1]   the paper's rig, Table 1 (as scenarios/single_friction.yaml);
#   [ours] chosen here, with the reason given.
name: bit_rock_rgd
description: "Table 1 rig drilling under the RGD bit-rock law (depth of cut over the last 2 pi/n, WOB 1.53 kN on the bit); every controller, 10 rad/s, T = 8 s"
duration: 8.0          # [s], as the paper's 4.1 runs
omega_d: 10.0          # [rad/s], the paper's set-point (4.1)
Ts: 0.005              # [s], the paper's
plant:
  kind: lumped_chain   # [T1]
  inertias: [5.56e-2, 0.1, 0.1, 1.2114]   # [kg m^2]
  stiffness: [200.0, 200.0, 200.0]        # [N m/rad]
  damping: [1.0, 1.0, 1.0]                # [N m s/rad]
  R_DC: 0.472          # [Ohm]
  L: 7.85e-3           # [H]
  K_e: 4.9             # [N m/A]
  u_max: 200.0         # [V]
friction:
  - kind: bit_rock
    body: 3            # the bit: the chain's last body [T1]
    a: 0.108           # [m] bit radius [AvdW]
    epsilon: 60.0e6    # [Pa] intrinsic specific energy [AvdW]
    zeta: 0.6          # [-] [AvdW]
    sigma: 60.0e6      # [Pa] contact stress [AvdW]
    # [ours] a sharp bit: AvdW's 11 mm of wear flat gives a contact torque of 2.3 kN m, beyond the
    # rig motor's K_e u_max / R_DC = 2.08 kN m; 0.15 mm gives 58 N m, the size of Table 2's T_C
    ell: 0.15e-3       # [m]
    mu: 0.6            # [-] [AvdW]
    gamma: 1.0         # [-] [AvdW]
    n_blades: 4        # [AvdW]
    mass: 50.0         # [kg] [ours] the bit and its sub on a lab rig
    damping: 0.0       # [N s/m] [ours] none, as RGD's model (its axial steady state is then unstable)
    # [ours] 1528 N on the bit: a depth of cut of 0.143 mm a revolution, 0.82 m/h at 10 rad/s,
    # and a steady TOB of 81.5 N m (cutting 50 + contact 31.5), inside the rig motor's range
    hook: {kind: load, wob: 1528.0}
    # [s] [ours] dt omega_a = 0.14 (omega_a = sqrt(n zeta a epsilon / M) = 558 rad/s); the bit speed
    # converges here (under the PI: SSI over the last 2 s 0.095, 0.020, 0.019 and mean ROP 1.152, 1.211,
    # 1.219 m/h at dt = 5e-4, 2.5e-4, 1e-4 s with 50, 100, 250 cells)
    dt: 2.5e-4
    history_cells: 100 # [ours] per blade sector; omega_max dt = 0.0125 <= 2 pi/(4 x 100) = 0.0157
    omega_max: 50.0    # [rad/s] 5 omega_d [AvdW's omegaMAX = 5 omega0]
noise: {variance: 0.0, distribution: uniform, seed: 0}
cost: {R: 1.0e-4}      # Q = diag(I_8, 0) (46), as the paper's
controllers:
  - {name: adaptive, kind: adaptive, n: 3, N: 220, N_min: 40, horizon: 1.5}
  - {name: lqg, kind: lqg, V: 1.0, W: 5.5, reading: printed}
  - {name: lqr, kind: lqr, horizon: 1.5}
  - {name: pi_speed, kind: pi_speed}
  - {name: torque_feedback, kind: torque_feedback}
  - {name: open_loop, kind: open_loop}
