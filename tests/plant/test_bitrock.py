"""The RGD bit–rock law on the lumped chain (issue #37): the steady drilling state is an exact
equilibrium of the scheme, with the closed forms d = 2πV/ω, W = ζaεd + aℓσ, T = ½a²εd + ½μγa²ℓσ
and t_n = 2π/(nω); with ε = 0 the bit is the wear flats' Coulomb friction; the traces converge
at first order as the step and the history's cell halve; bad input is refused before any work."""
from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest
from typer.testing import CliRunner

from drillctl.cli import app
from drillctl.errors import InputError
from drillctl.plant import FrictionLaw, FrictionSchedule, Plant, reference
from drillctl.plant.bitrock import BitRock, BitRockLaw, Hook
from drillctl.plant.bitrock_step import BitRockIntegrator
from drillctl.plant.stages import StageTable
from drillctl.scenario.load import load_scenario
from drillctl.sim import Problem, simulate
from drillctl.sim.truth import BitRockDrilling

ROOT = Path(__file__).resolve().parents[2]
SCENARIO = ROOT / "scenarios" / "bit_rock_rgd.yaml"
# the shipped scenario's law (a, eps, zeta, sigma, mu, gamma, n of Aarsnes & van de Wouw's RGD set)
A, EPS, ZETA, SIGMA, ELL, MU, GAMMA, N = 0.108, 60e6, 0.6, 60e6, 0.15e-3, 0.6, 1.0, 4
LAW = BitRockLaw(a=A, epsilon=EPS, zeta=ZETA, sigma=SIGMA, ell=ELL, mu=MU, gamma=GAMMA, n_blades=N)
W_S = 1528.0                                             # [N] the scenario's hook load
OMEGA_D, TS = 10.0, 0.005
PLANT = Plant()
Q = np.diag([1.0] * 8 + [0.0])


def _bit(law=LAW, hook=Hook("load", wob=W_S), damping=0.0, dt=5e-4, cells=50, omega_max=50.0) -> BitRock:
    return BitRock(body=3, law=law, mass=50.0, damping=damping, hook=hook, dt=dt, history_cells=cells,
                   omega_max=omega_max)


def _from_steady(bit: BitRock, samples: int, Ts: float = TS, omega_d: float = OMEGA_D, du: float = 0.0):
    """Step ``bit`` on the Table 1 chain from its steady drilling state at ``omega_d`` with
    u_d + ``du`` held; returns (state, reference, every sample's (bit speed, U, d))."""
    stages = StageTable(PLANT, omega_d, (FrictionSchedule(3, (0.0,), (bit,)),))
    ref = stages.at(0.0).ref
    integ = BitRockIntegrator(PLANT, bit, omega_d, Ts, Q)
    state = integ.initial_state(ref.x0, None, V0=bit.steady(omega_d).V)
    rows = []
    for k in range(samples):
        state, _ = integ.advance_sample(state, k * Ts, (k + 1) * Ts, ref.u_d + du, np.zeros(1), stages)
        rows.append((state.x[7], state.U, state.depth))
    return state, ref, np.array(rows)


def test_steady_state_follows_the_closed_forms():
    """Hand algebra of the law: under a hook load W_s the cut carries W_s − aℓσ."""
    s = _bit().steady(OMEGA_D)
    d = (W_S - A * ELL * SIGMA) / (ZETA * A * EPS)                       # W_s = ζaεd + aℓσ
    assert math.isclose(s.d, d, rel_tol=1e-13)
    assert math.isclose(s.V, d * OMEGA_D / (2 * math.pi), rel_tol=1e-13)     # d = 2πV/ω
    assert math.isclose(s.W, W_S, rel_tol=1e-13)
    assert math.isclose(s.T, 0.5 * A * A * EPS * d + 0.5 * MU * GAMMA * A * (A * ELL * SIGMA), rel_tol=1e-13)
    assert math.isclose(s.t_n, 2 * math.pi / (N * OMEGA_D), rel_tol=1e-15)
    rop = _bit(hook=Hook("rop", rop=2e-4, stiffness=1e6), damping=300.0).steady(OMEGA_D)
    W = ZETA * A * EPS * 2 * math.pi * 2e-4 / OMEGA_D + A * ELL * SIGMA
    assert math.isclose(rop.W, W, rel_tol=1e-13) and math.isclose(rop.stretch, (W + 300.0 * 2e-4) / 1e6, rel_tol=1e-13)


@pytest.mark.parametrize("hook,damping", [(Hook("load", wob=W_S), 0.0), (Hook("load", wob=W_S), 2e4),
                                          (Hook("rop", rop=2e-4, stiffness=1e6), 0.0)])
def test_steady_drilling_is_an_exact_equilibrium(hook, damping):
    """Started on the steady state with u_d held, the chain stays on x_d(t) and the bit on its
    ROP, depth of cut, WOB, TOB and delay, to rounding, over 20 samples (200 steps)."""
    bit = _bit(hook=hook, damping=damping)
    s = bit.steady(OMEGA_D)
    state, ref, _ = _from_steady(bit, 20)
    t = 20 * TS
    assert np.abs(state.x - ref.at(t)).max() < 1e-11                     # rad (x_d's angles ≈ 1 rad)
    assert abs(state.V - s.V) < 1e-12 * s.V and abs(state.U - s.V * t) < 1e-12 * s.V * t
    d = 2 * math.pi * s.V / OMEGA_D                                      # d = 2πV/ω
    assert abs(state.depth - d) < 1e-11 * d
    assert abs(state.wob - (ZETA * A * EPS * d + A * ELL * SIGMA)) < 1e-9          # [N]
    assert abs(state.torques[0] - (0.5 * A * A * EPS * d + 0.5 * MU * GAMMA * A * A * ELL * SIGMA)) < 1e-10
    assert ref.friction_d[0] == pytest.approx(s.T, rel=1e-15)            # the operating point carries T


@pytest.mark.parametrize("omega", [4.0, 10.0, 25.0])
def test_delay_is_one_blade_pass_at_steady_rotation(omega):
    """t_n = 2π/(n ω) at steady rotation: the state-dependent delay read off the profile."""
    state, _, _ = _from_steady(_bit(), 10, omega_d=omega)
    assert abs(state.delay - 2 * math.pi / (N * omega)) < 1e-12


def test_zero_cutting_coefficient_is_the_contact_friction():
    """ε = 0: the operating point is the Coulomb law's of level T_f = ½μγa²ℓσ; a run from rest
    holds the bit at rest first, never turns it backwards, and puts exactly T_f on it whenever
    it turns, and no cutting weight."""
    law0 = BitRockLaw(a=A, epsilon=0.0, zeta=ZETA, sigma=SIGMA, ell=ELL, mu=MU, gamma=GAMMA, n_blades=N)
    T_f = 0.5 * MU * GAMMA * A * A * ELL * SIGMA
    bit = _bit(law=law0, damping=1e4, hook=Hook("load", wob=1500.0))
    coulomb = FrictionLaw(T_C=T_f, T_B=T_f, c_v=0.0, f_T=0.0, phi_c=1e-6)
    ref_bit = reference(PLANT, OMEGA_D, (bit,), (3,))
    ref_coulomb = reference(PLANT, OMEGA_D, (coulomb,), (3,))
    assert np.allclose(ref_bit.x0, ref_coulomb.x0, rtol=1e-14, atol=1e-14) and ref_bit.u_d == pytest.approx(
        ref_coulomb.u_d, rel=1e-14)
    from drillctl.controllers import OpenLoop

    prob = Problem(PLANT, (FrictionSchedule(3, (0.0,), (bit,)),), omega_d=OMEGA_D, Ts=TS, duration=0.3, Q=Q,
                   R=1e-4, truth=BitRockDrilling())
    tr = simulate(prob, OpenLoop("ol"))
    # the contact holds the bit until the twist exceeds T_f, and never turns it backwards
    assert tr.x[1, 7] == 0.0 and tr.x[:, 7].min() >= 0.0
    turning = tr.x[1:, 7] > 0.01
    assert turning.sum() > 20
    tob = tr.info["bit_tob"][1:]                                         # mean over each interval
    both = turning & (tr.x[:-1, 7] > 0.01)                               # turning over the whole interval
    assert both.sum() > 20 and np.allclose(tob[both], T_f, rtol=1e-14)
    assert np.allclose(tr.info["bit_wob"][1:][both], A * ELL * SIGMA, rtol=1e-14)   # W_f only


def _at_rest(bit_history: BitRock, bit: BitRock, samples: int, U0: float = 0.0):
    """The chain at rest, u = 0, the profile of ``bit_history``'s steady drilling up to t = 0
    and the bit at U0 [m]; stepped with ``bit``'s hook for ``samples`` samples."""
    stages = StageTable(PLANT, OMEGA_D, (FrictionSchedule(3, (0.0,), (bit,)),))
    state = BitRockIntegrator(PLANT, bit_history, OMEGA_D, TS, Q).initial_state(np.zeros(9), None)
    state.U = U0
    integ = BitRockIntegrator(PLANT, bit, OMEGA_D, TS, Q)
    for k in range(samples):
        state, _ = integ.advance_sample(state, k * TS, (k + 1) * TS, 0.0, np.zeros(1), stages)
    return state


def test_the_rock_holds_a_bit_that_neither_turns_nor_cuts_through():
    """Set-valued contact: a bit at rest on bottom under a hook load below W_c + aℓσ stays at
    rest, and the rock carries the whole load (WOB = W_s), the contact force within [0, aℓσ]."""
    state = _at_rest(_bit(), _bit(hook=Hook("load", wob=1200.0)), 10)
    W_c = ZETA * A * EPS * (W_S - A * ELL * SIGMA) / (ZETA * A * EPS)       # the profile's cut
    assert W_c < 1200.0 < W_c + A * ELL * SIGMA
    assert state.V == 0.0 and state.U == 0.0 and state.x[7] == 0.0
    assert state.wob == pytest.approx(1200.0, rel=1e-14)


def test_a_bit_off_bottom_feels_no_rock():
    """Unilateral: 5 mm above the bottom (d < 0) the bit falls freely under the hook load,
    U = W_s t²/(2M) to the order of the step, with WOB = TOB = 0."""
    state = _at_rest(_bit(), _bit(), 2, U0=-5e-3)
    t = 2 * TS
    assert state.wob == 0.0 and state.torques[0] == 0.0 and state.depth < 0
    assert state.V == pytest.approx(W_S * t / 50.0, rel=1e-12)                 # symplectic Euler: V exact
    assert state.U + 5e-3 == pytest.approx(W_S * t * t / 100.0, rel=0.06)      # U to O(dt/t) = 5 %


def test_a_bit_in_the_air_leaves_the_rock_as_it_was():
    """Turning 1 m above the bottom for 0.2 s (more than one blade pass, less than two), the
    profile keeps the rock the blades passed over: the surface under the blade is the steady
    history's, one sector further back, U = V_d (θ − Φ_0)/ω_d, not the bit's height in the air."""
    bit = _bit()
    stages = StageTable(PLANT, OMEGA_D, (FrictionSchedule(3, (0.0,), (bit,)),))
    ref = stages.at(0.0).ref
    integ = BitRockIntegrator(PLANT, bit, OMEGA_D, TS, Q)
    state = integ.initial_state(ref.x0, None)
    state.U = -1.0
    for k in range(40):
        state, _ = integ.advance_sample(state, k * TS, (k + 1) * TS, ref.u_d, np.zeros(1), stages)
    sector, phi0, phi = 2 * math.pi / N, ref.x0[3], state.x[3]
    assert phi0 < phi - sector < phi0 + sector and state.wob == 0.0 and state.U < -0.3
    surface = bit.steady(OMEGA_D).V * (phi - 2 * sector - phi0) / OMEGA_D
    d, _ = integ._depth(state)
    assert d == pytest.approx(N * (state.U - surface), rel=1e-12)


def test_a_bit_turned_back_rides_on_its_own_cut():
    """Turned back by 0.2 rad (less than a blade pass) after steady drilling, the blade sits on
    the rock it cut itself 0.2/ω_d ago: d = n V 0.2/ω_d, not the full chip; t_n = 0.2/ω_d."""
    bit = _bit()
    state, _, _ = _from_steady(bit, 10)
    integ = BitRockIntegrator(PLANT, bit, OMEGA_D, TS, Q)
    state.x[3] -= 0.2
    d, delay = integ._depth(state)
    V = bit.steady(OMEGA_D).V
    assert d == pytest.approx(N * V * 0.2 / OMEGA_D, rel=1e-9) and delay == pytest.approx(0.2 / OMEGA_D, rel=1e-9)


def test_a_bit_held_by_the_rock_while_the_string_winds_up_keeps_its_cut():
    """From rest under u_d, the bit is held (ω = 0) while the string winds up; it neither sinks
    nor loses its chip: U = 0 and d = d(ω_d), the rock carrying the hook load W_s exactly."""
    from drillctl.controllers import OpenLoop

    bit = _bit()
    prob = Problem(PLANT, (FrictionSchedule(3, (0.0,), (bit,)),), omega_d=OMEGA_D, Ts=TS, duration=0.05, Q=Q,
                   R=1e-4, truth=BitRockDrilling())
    tr = simulate(prob, OpenLoop("ol"))
    held = np.nonzero(tr.x[:, 7] == 0.0)[0]
    assert held.size > 5 and np.all(np.diff(held) == 1)
    assert np.all(tr.info["bit_position"][held] == 0.0)
    assert np.allclose(tr.info["bit_depth"][held], bit.steady(OMEGA_D).d, rtol=1e-12)
    assert np.allclose(tr.info["bit_wob"][held[1:]], W_S, rtol=1e-12)


def test_traces_converge_as_the_step_and_the_history_cell_halve():
    """From the steady state, 20 V above u_d for 0.24 s (past one delay): the differences of
    bit speed, U and d between dt, dt/2 and dt/4 (history cells 12, 24, 48) shrink at least as
    first order (the torque held over each step: order 1)."""
    runs = [_from_steady(_bit(damping=2e4, dt=1e-3 / m, cells=12 * m, omega_max=40.0), 30, Ts=8e-3, du=20.0)[2]
            for m in (1, 2, 4)]
    coarse, fine = np.abs(runs[0] - runs[1]).max(axis=0), np.abs(runs[1] - runs[2]).max(axis=0)
    assert np.all(fine > 0)
    assert np.all(coarse / fine > 1.8), coarse / fine
    assert fine[0] < 1e-6                                                # rad/s, of ≈ 10 rad/s


def _axial_deviation(damping: float, T: float, eps: float) -> np.ndarray:
    """|V − V_s| [m/s] each sample of a run from the steady state with V perturbed by ``eps``."""
    bit = _bit(damping=damping)
    stages = StageTable(PLANT, OMEGA_D, (FrictionSchedule(3, (0.0,), (bit,)),))
    ref = stages.at(0.0).ref
    integ = BitRockIntegrator(PLANT, bit, OMEGA_D, TS, Q)
    V = bit.steady(OMEGA_D).V
    state, dev = integ.initial_state(ref.x0, None, V0=V * (1 + eps)), []
    for k in range(int(round(T / TS))):
        state, _ = integ.advance_sample(state, k * TS, (k + 1) * TS, ref.u_d, np.zeros(1), stages)
        dev.append(abs(state.V - V))
    return np.array(dev)


def test_axial_roots_cross_the_axis_on_the_boundary_of_the_delay_equation():
    """On the stability boundary s = iΩ of M s² + c s + K (1 − e^(−sτ)) = 0: −MΩ² + K(1 − cos Ωτ) = 0
    and c = −K sin(Ωτ)/Ω. At that c, the computed root at Ω has real part 0."""
    K, M, tau = N * ZETA * A * EPS, 50.0, 2 * math.pi / (N * OMEGA_D)
    lo, hi = 30.0, 2 * math.pi / tau - 1e-9                # the first crossing, below 2π/τ: bisection
    for _ in range(200):
        mid = 0.5 * (lo + hi)
        lo, hi = (mid, hi) if -M * mid * mid + K * (1 - math.cos(mid * tau)) > 0 else (lo, mid)
    W = 0.5 * (lo + hi)
    c = -K * math.sin(W * tau) / W
    roots = _bit(damping=c).axial_roots(OMEGA_D, count=50)
    near = min(roots, key=lambda r: abs(r.imag - W))
    assert abs(near.imag - W) < 1e-6 * W and abs(near.real) < 1e-9


def test_the_undamped_axial_motion_grows_at_the_delay_equations_rate():
    """RGD's finding: without damping steady drilling is unstable. A 1e-6 perturbation of V
    grows at the rightmost root's rate (17.4 1/s here), measured between the envelopes over one
    delay at 0.1 s and 0.7 s, within 15 % (not the torsional coupling, which moves the root by
    1e-3 1/s: this measure gives 16.38 1/s on the linearised DDE itself, the next roots still
    weighing in, and the scheme at dt ω_a = 0.28 is 7 % below that; test_bitrock_stability)."""
    dev, tau = _axial_deviation(0.0, 0.9, 1e-6), 2 * math.pi / (N * OMEGA_D)
    t = np.arange(1, dev.size + 1) * TS
    env = [dev[(t >= a) & (t < a + tau)].max() for a in (0.1, 0.7)]
    sigma = _bit().axial_roots(OMEGA_D)[0].real
    assert sigma == pytest.approx(17.38, abs=0.01)
    assert math.log(env[1] / env[0]) / 0.6 == pytest.approx(sigma, rel=0.15)


@pytest.mark.slow
@pytest.mark.parametrize("damping,grows", [(2e4, True), (6e4, False)])
def test_damping_either_side_of_the_linear_boundary(damping, grows):
    """The linear boundary is c* = 3.94e4 N s/m here (max over the crossings of −K sin(Ωτ)/Ω);
    half of it leaves the perturbation growing over 2 s, one and a half damps it."""
    assert (_bit(damping=damping).axial_roots(OMEGA_D)[0].real > 0) == grows
    dev, tau = _axial_deviation(damping, 2.5, 1e-3), 2 * math.pi / (N * OMEGA_D)
    t = np.arange(1, dev.size + 1) * TS
    env = [dev[(t >= a) & (t < a + tau)].max() for a in (0.3, 2.3)]
    assert (env[1] > 3 * env[0]) if grows else (env[1] < env[0] / 3)


@pytest.mark.parametrize("setting,where", [
    ("friction.0.epsilon=-1", "friction.0.epsilon: Input should be greater than or equal to 0"),
    ("friction.0.zeta=-0.1", "friction.0.zeta: Input should be greater than or equal to 0"),
    ("friction.0.n_blades=0", "friction.0.n_blades: Input should be greater than or equal to 1"),
    ("friction.0.dt=0.0025", "friction.0.dt: dt = 0.0025 s breaks the axial step's stability condition"),
    ("friction.0.history_cells=200", "friction.0.history_cells: history_cells = 200 is finer than the step"),
    ("friction.0.hook.wob=900", "friction.0.hook.wob: hook wob = 900 N does not exceed the contact force"),
    ("friction.0.dt=0.0003", "friction.0.dt: Ts = 0.005 s is not a whole number of bit-rock steps"),
    ("friction.0.body=2", "friction.0.body: the bit is the last body, 3"),
    ("omega_d=0", "friction.0.kind: bit_rock needs omega_d > 0 rad/s"),
    ("plant.kind=refined_chain;plant.elements=2", "friction.0.kind: bit_rock needs plant kind lumped_chain"),
    ("sensors={measured: [dphi0, dphi3]}", "friction.0.kind: bit_rock with sensors is not available yet"),
    ("omega_d=50", "friction.0.omega_max: 50 rad/s is not above omega_d = 50 rad/s"),
    ("duration=4000;friction.0.dt=1e-6;friction.0.history_cells=10",
     "friction.0.dt: 800,000 samples x 5000 substeps = 4,000,000,000 integrator sub-steps; at most 50,000,000"),
])
def test_bad_bit_rock_input_is_refused_with_its_key(setting, where):
    with pytest.raises(InputError) as err:
        load_scenario(SCENARIO, setting.split(";"))
    assert where in str(err.value)


def test_cli_refuses_bad_bit_rock_input_with_exit_2_before_any_work(tmp_path):
    """Exit 2 and no output folder: the refusal comes before any simulation."""
    out = tmp_path / "run"
    for setting in ("friction.0.epsilon=-1", "friction.0.n_blades=0", "friction.0.dt=0.0025"):
        res = CliRunner().invoke(app, ["run", str(SCENARIO), "-o", str(out), "--no-progress", "--set", setting])
        assert res.exit_code == 2, res.output
        assert not out.exists()


def test_the_scheme_refuses_a_step_beyond_its_stability_condition():
    """dt ω_a ≤ 1 with ω_a = √(n ζ a ε / M): 558 rad/s for the scenario's bit."""
    wa = math.sqrt(N * ZETA * A * EPS / 50.0)
    assert _bit().omega_axial == pytest.approx(wa, rel=1e-14)
    assert _bit(dt=0.99 / wa, cells=2).stability_problem() is None
    assert _bit(dt=1.01 / wa, cells=2).stability_problem()[0] == "dt"


@pytest.mark.slow
def test_zero_cutting_run_converges_to_the_coulomb_law_run():
    """ε = 0 against the hybrid integrator's run with the Coulomb law T_C = T_B = T_f (its own
    sticking band): from rest, u_d held, 1 s; the difference halves with the step."""
    from drillctl.controllers import OpenLoop

    law0 = BitRockLaw(a=A, epsilon=0.0, zeta=ZETA, sigma=SIGMA, ell=ELL, mu=MU, gamma=GAMMA, n_blades=N)
    T_f = law0.contact[1]
    coulomb = Problem(PLANT, (FrictionSchedule.constant(3, FrictionLaw(T_f, T_f, 0.0, 0.0, 1e-6)),),
                      omega_d=OMEGA_D, Ts=TS, duration=1.0, Q=Q, R=1e-4, substeps=20)
    ref = simulate(coulomb, OpenLoop("ol"))
    diffs = []
    for m in (1, 2, 4):
        bit = _bit(law=law0, damping=1e4, hook=Hook("load", wob=1500.0), dt=5e-4 / m, cells=10 * m, omega_max=40.0)
        tr = simulate(Problem(PLANT, (FrictionSchedule(3, (0.0,), (bit,)),), omega_d=OMEGA_D, Ts=TS, duration=1.0,
                              Q=Q, R=1e-4, truth=BitRockDrilling()), OpenLoop("ol"))
        assert np.abs(tr.x - ref.x).max() < 1e-4
        diffs.append(np.abs(tr.f - ref.f).max())                        # the breakaway's sample: O(dt)
    assert diffs[0] / diffs[1] > 1.8 and diffs[1] / diffs[2] > 1.8, diffs


@pytest.mark.slow
def test_the_shipped_scenario_runs_from_the_cli_for_every_controller(tmp_path):
    out = tmp_path / "run"
    res = CliRunner().invoke(app, ["run", str(SCENARIO), "-o", str(out), "--no-progress"])
    assert res.exit_code == 0, res.output
    rows = (out / "summary.csv").read_text().splitlines()
    header = rows[0].split(",")
    assert {"rop", "wob", "tob"} <= set(header) and len(rows) == 1 + 6
    for row in rows[1:]:
        cells = dict(zip(header, row.split(",")))
        assert cells["status"] == "ok"
        # the hook's force is constant: over the run, the mean WOB is the hook load within the
        # bit's momentum change M ΔV/T (≤ 50 kg × 20 mm/s / 8 s = 0.13 N)
        assert abs(float(cells["wob"]) - W_S) < 0.2
    assert (out / "bit_rock.png").exists()


@pytest.mark.slow
def test_stick_slip_sets_in_with_the_weight_on_bit():
    """The map's onset (docs/studies.md) on an ensemble of its own: the PI at 10 rad/s with the
    sweep's axial damping and noise, three seeds of its own. At 1.2 kN the bit turns smoothly
    (SSI < 0.05 for every seed), at 3 kN it sticks and slips (SSI > 0.5 for every seed)."""
    from drillctl.analysis.metrics import summary_metrics

    ssi = {}
    for wob in (1200.0, 3000.0):
        for seed in (1, 2, 3):
            sets = ["friction.0.damping=5000", f"friction.0.hook.wob={wob}", "noise.variance=1.0",
                    f"noise.seed={seed}", "controllers=[{kind: pi_speed}]"]
            scn = load_scenario(SCENARIO, sets)
            prob = scn.to_problem()
            tr = simulate(prob, scn.build_controllers()[0])
            assert tr.status == "ok"
            ssi[wob, seed] = summary_metrics(tr, prob.plant)["ssi"]
    assert all(ssi[1200.0, s] < 0.05 for s in (1, 2, 3)), ssi
    assert all(ssi[3000.0, s] > 0.5 for s in (1, 2, 3)), ssi
