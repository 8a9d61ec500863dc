"""The linear stability of steady drilling under the RGD bit–rock law (issue #37,
drillctl/studies/bitrock_stability.py): the chain, its controller and the bit's axial motion
coupled through the depth of cut and its state-dependent delay. The root finder against the
Lambert-W closed form of a scalar delay equation; the coupled characteristic equation against its
decoupled axial limit (RGD's equation, BitRock.axial_roots), against the same equation with the
rest eliminated by hand, against direct simulation of the linearised DDE and against the full
nonlinear scheme; and what the linearisation says of the stick-slip map's points."""
from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.special import lambertw

from drillctl.plant import FrictionSchedule, Plant
from drillctl.plant.bitrock import BitRock, BitRockLaw, Hook
from drillctl.plant.bitrock_step import BitRockIntegrator
from drillctl.plant.stages import StageTable
from drillctl.studies import bitrock_stability as bs

# the shipped scenario's bit (scenarios/bit_rock_rgd.yaml) and the map's axial damping
LAW = BitRockLaw(a=0.108, epsilon=60e6, zeta=0.6, sigma=60e6, ell=0.15e-3, mu=0.6, gamma=1.0, n_blades=4)
PLANT = Plant()
Q = np.diag([1.0] * 8 + [0.0])
TS = 0.005
MAP_DAMPING = 5000.0                                    # [N s/m] scenarios/sweeps/bit_rock_map.yaml


def _bit(wob=1528.0, damping=0.0, dt=5e-4, cells=50, omega_max=50.0) -> BitRock:
    return BitRock(body=3, law=LAW, mass=50.0, damping=damping, hook=Hook("load", wob=wob), dt=dt,
                   history_cells=cells, omega_max=omega_max)


def test_roots_of_a_scalar_delay_equation_are_its_lambert_w_branches():
    """ẋ = −a x(t − τ): s + a e^(−sτ) = 0 has the roots s_k = W_k(−aτ)/τ (Lambert's W, branch k),
    and at aτ = π/2 the rightmost pair sits on the axis at ±iπ/(2τ) (Hayes' boundary). Every
    branch with ℑs < 150 1/s (what 40 nodes on [−τ, 0] resolve, ℑs τ < 45) is found, to 1e-10."""
    tau = 0.3
    for a_tau in (0.5, 1.2, math.pi / 2):
        dde = bs.LinearDDE(A0=np.zeros((1, 1)), A1=np.array([[-a_tau / tau]]), tau=tau, i_u=0, i_phi=0,
                           b=np.ones(1), c=np.ones(1))
        found = [r for r in bs.roots(dde, nodes=40, above=-30.0) if r.imag < 150.0]
        exact = sorted((complex(w.real, abs(w.imag)) for w in (lambertw(-a_tau, k) / tau for k in range(31))
                        if abs(w.imag) < 150.0), key=lambda r: -r.real)          # branch k ≥ 0: ℑ ≥ 0
        assert len(found) == len(exact) >= 7
        assert np.allclose(found, exact, rtol=1e-10, atol=1e-10)
    assert abs(found[0] - 1j * math.pi / (2 * tau)) < 1e-10


def test_decoupled_limit_is_rgds_axial_delay_equation():
    """With the delay's own variation dropped (coupling 0) the cut no longer feels the torsion,
    and the DDE's roots include those of M s² + c s + K (1 − e^(−sτ)) = 0 that BitRock.axial_roots
    finds by Newton on the scalar equation; with it (coupling 1, the model) the rightmost root
    moves by < 2e-3 1/s (its frequency by < 0.01 rad/s): the torsion is no reason for the 13 %
    between the simulated growth (15.2 1/s) and this root (17.4 1/s) that test_bitrock reports."""
    omega = 40.0                                               # a short delay: a small spectral problem
    bit = _bit()
    axial = bit.axial_roots(omega, count=3)
    alone = bs.roots(bs.linearise(PLANT, bit, omega, "open_loop", coupling=0.0), nodes=30, above=-5.0)
    for r in axial:
        assert min(abs(q - r) for q in alone) < 1e-8 * abs(r)
    alone = bit.axial_roots(10.0)[0]
    coupled = bs.newton_root(bs.linearise(PLANT, bit, 10.0, "open_loop"), alone)
    assert alone.real == pytest.approx(17.3826, abs=1e-4)
    assert 0 < abs(coupled.real - alone.real) < 2e-3 and abs(coupled - alone) < 1e-2


@pytest.mark.parametrize("controller", bs.CONTROLLERS)
def test_eliminated_characteristic_function_vanishes_at_the_roots(controller):
    """det Δ(s) = 0 (the state-space DDE) and χ(s) = P + K E − c_φ E P g = 0 (every state but the
    cut eliminated by hand) have the same roots: χ at each root of det, 4 kN at 5 rad/s (the
    strongest coupling of the map), is below 1e-9 of its terms' size, and the torsional root
    moves by more than that when the coupling is dropped."""
    bit = _bit(wob=4000.0, damping=MAP_DAMPING)
    dde = bs.linearise(PLANT, bit, 5.0, controller)
    for start in (complex(5.0, 555.0), complex(-0.8, 7.1), complex(0.02, 40.0)):
        r = bs.newton_root(dde, start)
        scale = abs(bit.mass * r * r) + LAW.axial_stiffness
        assert abs(bs.scalar_characteristic(dde, bit, r)) < 1e-9 * scale, (controller, r)
    tors = bs.newton_root(dde, complex(-0.8, 7.1))
    alone = bs.newton_root(bs.linearise(PLANT, bit, 5.0, controller, coupling=0.0), complex(-0.8, 7.1))
    assert abs(tors - alone) > 1e-4
    assert abs(bs.scalar_characteristic(dde, bit, alone)) > 1e-6 * (abs(bit.mass * alone ** 2) + LAW.axial_stiffness)


def test_linearised_dde_grows_at_its_rightmost_root():
    """Direct simulation (Heun, h = τ/1600) of the linearised DDE from a generic history: after
    2 s the rightmost root dominates; the envelope grows at its real part (17.38 1/s) within 1 %,
    and the oscillation's period is 2π/ℑs within 1 %."""
    bit = _bit()
    dde = bs.linearise(PLANT, bit, 10.0, "open_loop")
    root = bs.newton_root(dde, bit.axial_roots(10.0)[0])
    z0 = np.zeros(dde.size)
    z0[dde.i_u + 1], z0[7] = 1e-6, 1e-3                               # u̇ and the bit's speed
    t, Z = bs.simulate_linear(dde, z0, 3.0, 1600)
    u = Z[:, dde.i_u]
    win = dde.tau
    env = [np.abs(u[(t >= a) & (t < a + win)]).max() for a in (2.0, 2.8)]
    assert math.log(env[1] / env[0]) / 0.8 == pytest.approx(root.real, rel=0.01)
    tail = (t >= 2.8)
    ups = np.nonzero((u[tail][:-1] < 0) & (u[tail][1:] >= 0))[0]
    period = np.diff(t[tail][ups]).mean()
    assert period == pytest.approx(2 * math.pi / root.imag, rel=0.01)


def _scheme_deviation(bit: BitRock, omega: float, d_omega: float, T: float) -> tuple[np.ndarray, np.ndarray]:
    """The full scheme from steady drilling at ``omega`` with the bit's speed raised by
    ``d_omega`` [rad/s] at t = 0, the voltage u_d held: (t, [U − V t, bit speed − ω]) each sample."""
    stages = StageTable(PLANT, omega, (FrictionSchedule(3, (0.0,), (bit,)),))
    ref = stages.at(0.0).ref
    integ = BitRockIntegrator(PLANT, bit, omega, TS, Q)
    V = bit.steady(omega).V
    x0 = ref.x0.copy()
    x0[7] += d_omega
    state, rows = integ.initial_state(x0, None, V0=V), []
    n = int(round(T / TS))
    for k in range(n):
        state, _ = integ.advance_sample(state, k * TS, (k + 1) * TS, ref.u_d, np.zeros(1), stages)
        rows.append((state.U - V * (k + 1) * TS, state.x[7] - ref.at((k + 1) * TS)[7]))
    return TS * np.arange(1, n + 1), np.array(rows)


def test_the_scheme_follows_the_linearisation_and_its_delay_term():
    """The bit kicked 0.05 rad/s faster, axially damped above the boundary (6e4 N s/m), 4 kN at
    5 rad/s: the full nonlinear scheme's axial deviation U − Vt (which only the delay's own
    variation −(nV/ω)(φ − φ(t − τ)) in δd drives) and bit speed follow the linearised DDE's
    within 2 % and 0.2 % of their peaks over 0.5 s; the DDE without that term (coupling 0) leaves
    U on its steady line and misses the speed by > 5 %."""
    bit = _bit(wob=4000.0, damping=6e4, dt=5e-4, cells=25, omega_max=6.25)
    t_s, dev = _scheme_deviation(bit, 5.0, 0.05, 0.5)
    err = {}
    for coupling in (1.0, 0.0):
        dde = bs.linearise(PLANT, bit, 5.0, "open_loop", coupling=coupling)
        z0 = np.zeros(dde.size)
        z0[7] = 0.05
        t, Z = bs.simulate_linear(dde, z0, 0.5, 1000, past=np.zeros(dde.size))
        err[coupling] = [np.abs(np.interp(t_s, t, Z[:, i]) - dev[:, j]).max() / np.abs(dev[:, j]).max()
                         for j, i in enumerate((dde.i_u, 7))]
    assert np.abs(dev[:, 0]).max() > 1e-7                              # [m]: the cut moved the bit
    assert err[1.0][0] < 0.02 and err[1.0][1] < 0.002, err
    assert err[0.0][0] > 0.99 and err[0.0][1] > 0.05, err


def test_the_map_is_linearly_unstable_at_every_point_and_no_root_crosses_in_its_range():
    """What the linearisation says of scenarios/sweeps/bit_rock_map.yaml (c_a = 5e3 N s/m, the
    rig's PI, 1.2–4 kN, 5–20 rad/s): under a load hook the axial equation holds no hook load
    (M, c_a, K and τ do not depend on it), so the rightmost root is the same at 1.2 and 4 kN to
    0.1 % and positive at every set-point, and the first hook load at which another root crosses
    the axis (D-subdivision in the load; at that load det Δ has its root on the axis) lies above
    the map's 4 kN: the onset of stick-slip the map
    finds between 1.2 and 3 kN is not a change of linear stability."""
    for omega in (5.0, 10.0, 20.0):
        start = _bit(damping=MAP_DAMPING).axial_roots(omega)[0]
        right = [bs.newton_root(bs.linearise(PLANT, _bit(wob=w, damping=MAP_DAMPING), omega, "pi_speed"), start)
                 for w in (1200.0, 4000.0)]
        assert right[0].real > 1.0 and abs(right[1] - right[0]) < 1e-3 * abs(right[0])
        first, w = bs.wob_crossings(PLANT, _bit(wob=3000.0, damping=MAP_DAMPING), omega, "pi_speed",
                                    grid=8001)[0]
        assert first > 4000.0
        on_axis = bs.newton_root(bs.linearise(PLANT, _bit(wob=first, damping=MAP_DAMPING), omega, "pi_speed"),
                                 complex(0.0, w))
        assert abs(on_axis.real) < 1e-6 and abs(on_axis.imag - w) < 1e-6 * w     # the load's root is on the axis


@pytest.mark.slow
@pytest.mark.parametrize("damping,wob,linear_rate,tol", [(0.0, 1528.0, 16.38, 0.01),
                                                          (MAP_DAMPING, 1200.0, 10.18, 0.015)])
def test_the_schemes_growth_converges_to_the_linearisations_as_dt_halves(damping, wob, linear_rate, tol):
    """test_bitrock's measure of the growth (envelopes over one delay at 0.1 and 0.7 s after V is
    perturbed by 1e-6 of itself, 10 rad/s, u_d held) on the linearised DDE: without damping at
    1528 N (test_bitrock's case) 16.38 1/s, not the rightmost root's 17.38 (the next roots, 14.2
    and 12.4 1/s, still weigh in over 0.6 s); at the map's damping and lightest load, below the
    onset of stick-slip, 10.18 1/s. The full scheme's measure approaches it as dt and the cell
    halve, the gap shrinking each time, and within 1 % (1.5 % damped) at dt = 1.25e-4 s."""
    from drillctl.plant.bitrock_step import BitRockIntegrator as Integ

    def envelope_rate(t, dev, tau):
        env = [dev[(t >= a) & (t < a + tau)].max() for a in (0.1, 0.7)]
        return math.log(env[1] / env[0]) / 0.6

    bit = _bit(wob=wob, damping=damping)
    dde = bs.linearise(PLANT, bit, 10.0, "open_loop")
    V = bit.steady(10.0).V
    z0 = np.zeros(dde.size)
    z0[dde.i_u + 1] = 1e-6 * V
    t, Z = bs.simulate_linear(dde, z0, 0.9, 3200, past=np.zeros(dde.size))
    ts = TS * np.arange(1, 181)
    linear = envelope_rate(ts, np.abs(np.interp(ts, t, Z[:, dde.i_u + 1])), dde.tau)
    assert linear == pytest.approx(linear_rate, abs=0.01)
    gaps = []
    for m in (1, 2, 4):
        b = _bit(wob=wob, damping=damping, dt=5e-4 / m, cells=50 * m)
        stages = StageTable(PLANT, 10.0, (FrictionSchedule(3, (0.0,), (b,)),))
        ref = stages.at(0.0).ref
        integ = Integ(PLANT, b, 10.0, TS, Q)
        state, dev = integ.initial_state(ref.x0, None, V0=V * (1 + 1e-6)), []
        for k in range(180):
            state, _ = integ.advance_sample(state, k * TS, (k + 1) * TS, ref.u_d, np.zeros(1), stages)
            dev.append(abs(state.V - V))
        gaps.append(abs(envelope_rate(ts, np.array(dev), dde.tau) - linear))
    assert gaps[0] > gaps[1] > gaps[2] and gaps[2] < tol * linear, gaps


def test_damping_crossings_of_the_axial_limit_are_the_closed_form():
    """D-subdivision in c_a with the coupling dropped: the crossings below 130 rad/s are RGD's
    closed form (zeros of −MΩ² + K(1 − cos Ωτ), c_a = −K sin(Ωτ)/Ω; the largest, 3.94e4 N s/m at
    39.36 rad/s, is test_bitrock's c* = 3.94e4), each a pair leaving the right half-plane as c_a grows."""
    from scipy.optimize import brentq

    omega, K, M = 10.0, LAW.axial_stiffness, 50.0
    tau = 2 * math.pi / (LAW.n_blades * omega)
    f = lambda w: -M * w * w + K * (1 - math.cos(w * tau))            # noqa: E731
    grid = np.linspace(1.0, 130.0, 5201)
    exact = sorted((-K * math.sin(w * tau) / w, w) for w in
                   (brentq(f, a, b) for a, b in zip(grid[:-1], grid[1:]) if f(a) * f(b) < 0))
    found = bs.damping_crossings(PLANT, _bit(damping=MAP_DAMPING), omega, "open_loop", omega_max=130.0,
                                 grid=5201, coupling=0.0)
    positive = [(c, w) for c, w in exact if c > 0]
    assert len(found) == len(positive) == 3
    for (c, w, direction), (c_ex, w_ex) in zip(found, positive):
        assert c == pytest.approx(c_ex, rel=1e-8) and w == pytest.approx(w_ex, rel=1e-8) and direction == -1
    assert found[-1][0] == pytest.approx(3.9387e4, rel=1e-4)


def test_coupled_damping_crossing_puts_a_root_of_det_on_the_axis():
    """The coupled D-subdivision (from the eliminated χ, its c_φ at its own c_a) and det Δ agree:
    at each crossing below 130 rad/s, with the rig's PI at 3 kN, the root of det Δ near iΩ has
    ℜs < 1e-6 1/s. The coupling moves the axial crossings (at 39.4 rad/s, next to the chain's
    44 rad/s mode, by more than 1 % from the closed form's) and adds one the axial limit lacks: the
    torsion's mode (~7 rad/s) entering the right half-plane at a large damping (> 1e5 N s/m), where
    the damper, not the load, sets the ROP and the cut's torque weakens with the bit's speed."""
    bit = _bit(wob=3000.0, damping=MAP_DAMPING)
    found = bs.damping_crossings(PLANT, bit, 10.0, "pi_speed", omega_max=130.0, grid=5201)
    alone = bs.damping_crossings(PLANT, bit, 10.0, "pi_speed", omega_max=130.0, grid=5201, coupling=0.0)
    assert len(found) == 4 and len(alone) == 3
    tors = min(found, key=lambda r: r[1])
    assert tors[1] < 10.0 and tors[2] == 1 and tors[0] > 1e5
    found.remove(tors)
    for c, w, _ in found:
        r = bs.newton_root(bs.linearise(PLANT, bs._with_damping(bit, c), 10.0, "pi_speed"), complex(0.0, w))
        assert abs(r.real) < 1e-6 and abs(r.imag - w) < 1e-6 * w
    low = min(found, key=lambda r: r[1])
    assert abs(low[0] / min(alone, key=lambda r: r[1])[0] - 1) > 0.01


@pytest.mark.parametrize("controller,gains,top_tol", [("pi_speed", None, 0.02), ("pi_speed", (0.0, 100.0), 0.02),
                                                     ("torque_feedback", None, 0.1)])
def test_continuous_controller_forms_follow_the_sampled_controllers(controller, gains, top_tol):
    """The linearisation's controllers against drillctl's own (sampled at 5 ms, no saturation) on
    the chain with a linear viscous bit friction (0.5 N m s/rad): from rest to 10 rad/s, the
    continuous closed loop (expm) follows the simulated run's bit speed within 1 % and the top's
    within ``top_tol`` of the 10 rad/s swing (the torque feedback's 200 Hz low-pass and the
    sampling are left out of its form). The rig's PI barely integrates (Ki = 1.9 N m/rad): a
    pure integral PI (Ki = 100) tests that part."""
    from scipy.linalg import expm

    from drillctl.controllers import PISpeed, TorqueFeedback
    from drillctl.plant.friction import FrictionLaw
    from drillctl.sim.simulate import Problem, simulate

    f_t, plant = 0.5, Plant(u_max=1e6)
    law = FrictionLaw(T_C=0.0, T_B=0.0, c_v=0.05, f_T=f_t, phi_c=1e-4)
    prob = Problem(plant=plant, frictions=(FrictionSchedule.constant(3, law),), omega_d=10.0, Ts=TS,
                   duration=1.5, Q=Q, R=1e-4)
    kw = {} if gains is None else {"Kp": gains[0], "Ki": gains[1]}
    ctrl = PISpeed("pi", **kw) if controller == "pi_speed" else TorqueFeedback("tf")
    tr = simulate(prob, ctrl)
    ref = prob.stages().at(0.0).ref
    eps = tr.x - np.array([ref.at(t) for t in tr.t])
    n = plant.n_bodies
    A, B, D = plant.matrices((3,))
    A = A + f_t * D @ np.eye(1, 2 * n + 1, n + 3)                     # −f_T φ̇_3 on the bit
    Ax, Bx, Kx, Kxi = bs._controller(controller, plant, gains)
    nx = 2 * n + 1
    Acl = np.block([[A - np.outer(B[:, 0], Kx), -np.outer(B[:, 0], Kxi)], [Bx, Ax]])
    z0 = np.zeros(Acl.shape[0])
    z0[:nx] = eps[0]
    if controller == "torque_feedback":                                # the high-pass starts without a kick
        z0[nx + 1] = Bx[1] @ eps[0] / -Ax[1, 1]
    step = expm(Acl * TS)
    Z = [z0]
    for _ in tr.t[1:]:
        Z.append(step @ Z[-1])
    Z = np.array(Z)
    assert np.abs(Z[:, n + 3] - eps[:, n + 3]).max() < 0.01 * 10.0
    assert np.abs(Z[:, n] - eps[:, n]).max() < top_tol * 10.0


@pytest.mark.slow
def test_above_the_linear_damping_boundary_the_heaviest_map_points_do_not_stick_and_slip():
    """Where the linearisation has a boundary, along the axial damping, it bounds the onset from
    above: with c_a = 1.1 c* (c* from the D-subdivision, every root then in the left half-plane)
    the map's heaviest points (4 kN, 5/10/20 rad/s, the PI, the map's noise, seed 1, runs from
    rest as the map's) turn smoothly (SSI < 0.1; the map's smooth points are below 0.08 and its
    stick-slip above 0.2), while at the map's 5e3 N s/m the same point sticks and slips
    (SSI > 0.5). The onset itself lies far below c* (docs/studies.md: between 5e3 and 1e4 N s/m at
    3 kN, 10 rad/s)."""
    from pathlib import Path

    from drillctl.analysis.metrics import summary_metrics
    from drillctl.scenario.load import load_scenario
    from drillctl.sim.simulate import simulate

    scenario = Path(__file__).resolve().parents[2] / "scenarios" / "bit_rock_rgd.yaml"

    def ssi(c: float, omega: float) -> float:
        sets = [f"friction.0.damping={c}", "friction.0.hook.wob=4000.0", f"omega_d={omega}",
                "noise.variance=1.0", "noise.seed=1", "controllers=[{kind: pi_speed}]"]
        scn = load_scenario(scenario, sets)
        prob = scn.to_problem()
        tr = simulate(prob, scn.build_controllers()[0])
        assert tr.status == "ok"
        return summary_metrics(tr, prob.plant)["ssi"]

    for omega in (5.0, 10.0, 20.0):
        c_star = max(c for c, _, d in bs.damping_crossings(PLANT, _bit(wob=4000.0, damping=MAP_DAMPING), omega,
                                                             "pi_speed", omega_max=300.0, grid=12001) if d < 0)
        assert 3.8e4 < c_star < 4.0e4
        assert ssi(1.1 * c_star, omega) < 0.1, omega
    assert ssi(MAP_DAMPING, 10.0) > 0.5


def test_a_rigidly_turning_bit_with_damping_above_c_star_drills_steadily():
    """Above the axial delay equation's boundary c* ≈ 3.9e4 N s/m the steady drilling state is
    stable, so the bit that a rigid string turns at 10 rad/s under 4 kN stays on bottom, and its
    torque and ROP are the closed form's (BitRock.steady: T = ½a²εd + ½μγa²ℓσ, V = ωd/(2π))."""
    bit = _bit(wob=4000.0, damping=5e4, dt=2.5e-4, cells=100)
    steady = bit.steady(10.0)
    b = bs.rigid_bounce(PLANT, bit, 10.0, duration=2.0, window=1.0)
    assert b.off_bottom == 0.0
    assert b.tob_mean == pytest.approx(steady.T, rel=1e-7) and b.tob_std < 1e-3 * steady.T
    assert b.rop == pytest.approx(steady.V, rel=1e-6)


def test_a_rigidly_turning_bit_at_the_maps_damping_bounces_off_bottom_under_a_high_load():
    """At the map's damping (an eighth of c*) steady drilling is unstable: under 4 kN at 20 rad/s
    the bit's bounce grows from rounding (the run starts in steady drilling) until, within the
    map's 8 s, it leaves the bottom for much of the time and the torque swings by more than its
    mean; over the first second it has not grown yet."""
    bit = _bit(wob=4000.0, damping=MAP_DAMPING, dt=2.5e-4, cells=100)
    b = bs.rigid_bounce(PLANT, bit, 20.0, duration=8.0, window=2.0)
    assert b.off_bottom > 0.3 and b.tob_std > b.tob_mean > 0.0
    early = bs.rigid_bounce(PLANT, bit, 20.0, duration=1.0, window=1.0)
    assert early.off_bottom == 0.0 and early.tob_std < 1e-3 * early.tob_mean


@pytest.mark.slow
def test_the_maps_onset_at_10_and_20_rad_s_is_where_the_rigidly_turning_bit_lifts_off():
    """The stick-slip map (docs/studies.md) finds the onset between 2 and 3 kN at 10 and 20 rad/s
    and between 1.2 and 2 kN at 5 rad/s, under every controller; its finer sweep
    (scenarios/sweeps/bit_rock_onset.yaml) between 2.4 and 2.6 kN at 10 and 20 rad/s. The load at
    which the bit turned at the set speed by a rigid string first leaves the bottom within the
    map's 8 s lies within the bisection's 50 N of that bracket at 10 and 20 rad/s, at the
    scenario's dt and at half of it; at 5 rad/s it does not leave the bottom up to 4 kN: there
    stick-slip sets in with the bit on bottom."""
    for dt, cells in ((2.5e-4, 100), (1.25e-4, 200)):
        bit = _bit(damping=MAP_DAMPING, dt=dt, cells=cells)
        for omega in (10.0, 20.0):
            lo, hi = bs.lift_off_load(PLANT, bit, omega, 1200.0, 4000.0)
            assert 2400.0 - 50.0 < lo < hi < 2600.0 + 50.0, (dt, omega, lo, hi)
    assert bs.lift_off_load(PLANT, _bit(damping=MAP_DAMPING, dt=2.5e-4, cells=100), 5.0, 1200.0, 4000.0) is None
