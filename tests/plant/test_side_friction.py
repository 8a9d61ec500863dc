"""The side friction of the distributed string against its law (issue #35): Aarsnes & Shor's
Coulomb inclusion as their scheme resolves it (eqs. 20–22 of "Torsional vibrations with bit off
bottom", J. Petroleum Sci. Eng. 163, 2018): inside |ω| ≤ ω_s the friction on a node is the torque
that brings it to rest within the step, limited to ±T_s; above, ±r T_s. Each test is derived from
the law, not from the code: friction never does positive work; a slow string it can stop stops
and stays stopped; a node under a net torque below its threshold is held; the steady torque of
a string sliding with static = kinetic friction is the closed form; the off-bottom stick-slip
cycle converges as the cells double and its torque swing is A&S's estimate (39). The rule this
replaced, f = clip(net torque, ±T_s) inside the band, fails every one of them.

The friction a node felt in a step is read off the kernel's motion alone: the node's net torque
at the step's start (elastic, damping, drive) less its inertia times its change of speed over dt."""
from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

from drillctl.plant.distributed import (
    G_ACCEL,
    DistributedString,
    Drive,
    Inclination,
    Section,
    SideFriction,
    WaveIntegrator,
)

# Well B of A&S's public code (parameters_WellB.m, MAIN.m): the string, μ = 0.3, r = 0.65, ω_s = 1.5
BHA = [(48.7, 0.150473, 0.096207), (114.8, 0.187322, 0.098912), (56.7, 0.209550, 0.071438),
       (38.88, 0.247280, 0.123391)]
WELL_B_SIDE = SideFriction(0.3, 0.65, 1.5, Inclination((0.0, 500.0, 1600.0, 4000.0), (0.0, 0.0, 60.0, 60.0)))
OMEGA_D = 40 / 60 * 2 * math.pi                    # [rad/s], MAIN.m's set-point
PIPE = Section(1000.0, 0.1397, 0.1186, 77e9, 7850.0)
ROOT = Path(__file__).resolve().parents[2]


def well_b(cells: int) -> DistributedString:
    pipe = Section(2500.0 - sum(b[0] for b in BHA), 0.146529, 0.123024, 61e9, 7850.0)
    collars = tuple(Section(L, od, i, 67e9, 7850.0) for L, od, i in BHA)
    return DistributedString((pipe, *collars), top_inertia=2900.0, cells=cells, damping=0.1, side=WELL_B_SIDE)


def horizontal(cells: int = 100, ratio: float = 0.65, damping: float = 0.0, top: float = 10.0) -> DistributedString:
    """1000 m of 5.5" pipe lying in a horizontal hole: the same threshold per metre all along."""
    return DistributedString((PIPE,), top_inertia=top, cells=cells, damping=damping,
                             side=SideFriction(0.3, ratio, 1.5, Inclination((0.0,), (90.0,))))


def net_torque(w: WaveIntegrator, phi: np.ndarray, om: np.ndarray, T_D: float) -> np.ndarray:
    """Every node's torque but the side friction's [N m]: elastic, damping, the drive on node 0."""
    tq = w.k * (phi[:-1] - phi[1:])
    net = -w.c * om
    net[:-1] -= tq
    net[1:] += tq
    net[0] += T_D
    return net


def pi_stick_slip_run(cells: int, T: float, step=None):
    """A&S's off-bottom Well B under their PI (MAIN.m: Kp = 38 kN m s/rad, Ki = 100 kN m/rad, the
    set-point ramped in 1 s, a 10 ms control step) from rest; a fast torque drive. ``step``, if
    given, is called after every time step with (the integrator, dt, phi_before, om_before,
    T_D_before, om_after)."""
    s = well_b(cells)
    w = WaveIntegrator(s, Drive.torque(0.005, 1e9), dt=0.9 * s.stable_step())
    Ts = 0.01
    per = w.steps_per(Ts)
    phi, om = np.zeros(s.n_nodes), np.zeros(s.n_nodes)
    T_D = integral = sp = t = 0.0
    bit, torque = [], []
    for _ in range(int(round(T / Ts))):
        sp += (OMEGA_D - sp) * Ts
        e = sp - om[0]
        u = 38e3 * e + 100e3 * integral
        integral += Ts * e
        if step is None:
            T_D, *_ = w.advance(phi, om, T_D, t, Ts, u)
        else:
            for j in range(per):
                before = (phi.copy(), om.copy(), T_D)
                T_D, *_ = w.advance(phi, om, T_D, t + j * Ts / per, Ts / per, u)
                step(w, Ts / per, *before, om)
        t += Ts
        bit.append(om[-1])
        torque.append(T_D)
    return s, np.array(bit), np.array(torque)


def test_the_side_friction_never_does_positive_work_in_a_stick_slip_run():
    """Each step, each node: the work of its side friction −f ω_new dt (the angle moves by
    ω_new dt) is ≤ 0, and so is its sum over the nodes, in A&S's off-bottom stick-slip (the bit
    stuck at exactly 0 and slipping above ω_s in the same run)."""
    worst_node, worst_sum, total = [-np.inf], [-np.inf], [0.0]

    def step(w, dt, phi, om, T_D, om_new):
        f = net_torque(w, phi, om, T_D) - (om_new - om) / (w.inv_I * dt)
        work = -f * om_new * dt                                     # [J]
        worst_node[0] = max(worst_node[0], float(work.max()))
        worst_sum[0] = max(worst_sum[0], float(work.sum()))
        total[0] += float(work.sum())

    _, bit, _ = pi_stick_slip_run(100, 16.0, step)
    # rounding: f is a difference of torques of 1e4 N m, ω_new of 1e-16 rad/s when stuck
    assert worst_node[0] < 1e-9 and worst_sum[0] < 1e-9, (worst_node, worst_sum)
    slipped = np.argmax(bit > WELL_B_SIDE.omega_s)
    assert slipped > 0 and np.abs(bit[slipped:]).min() < 1e-12, "the run must stick again after slipping"
    assert total[0] < -1e5                                          # and it does dissipate [J]


def test_a_coasting_string_stops_within_a_fraction_of_a_second_and_stays_stopped():
    """1000 m in a horizontal hole, every node at 1 rad/s (inside the static band), no twist,
    no drive torque: the friction can stop it (its hold, 6.9 kN m, against 151 kg m² at 1 rad/s
    would stop a rigid string in 22 ms), so within 0.3 s every node is at rest, and from then to
    3 s none moves."""
    s = horizontal()
    w = WaveIntegrator(s, Drive.torque(0.005, 1e6), dt=0.5 * s.stable_step())
    phi, om = np.zeros(s.n_nodes), np.ones(s.n_nodes)
    w.advance(phi, om, 0.0, 0.0, 0.3, 0.0)
    assert np.abs(om).max() < 1e-12, np.abs(om).max()
    held = phi.copy()
    for k in range(27):
        w.advance(phi, om, 0.0, 0.3 + 0.1 * k, 0.1, 0.0)
        assert np.abs(om).max() < 1e-12 and np.abs(phi - held).max() < 1e-12


def test_a_slow_node_under_a_net_torque_below_its_threshold_stops_in_the_step_and_is_held():
    """A string at rest, one node turning at 0.04 rad/s: its I ω / dt (35 N m) and its net torque
    (0) are below its threshold (69 N m), so (20)–(22) stop it within the one step, and nothing
    moves after."""
    s = horizontal()
    w = WaveIntegrator(s, Drive.torque(0.005, 1e6), dt=0.5 * s.stable_step())
    node = 50
    I, T_s = 1.0 / w.inv_I[node], w.thr[node]
    phi, om = np.zeros(s.n_nodes), np.zeros(s.n_nodes)
    om[node] = 0.04
    assert I * om[node] / w.dt < T_s
    w.advance(phi, om, 0.0, 0.0, w.dt, 0.0)
    assert np.abs(om).max() < 1e-15
    held = phi.copy()
    w.advance(phi, om, 0.0, w.dt, 2.0, 0.0)
    assert np.abs(om).max() < 1e-15 and np.abs(phi - held).max() < 1e-15


def test_a_string_under_a_top_torque_below_its_hold_comes_to_rest_and_is_held():
    """The same string at rest, the top drive pushing 30 % of the string's total hold: the twist
    runs down until enough nodes share the torque, every node then stops (each node's net torque
    below its threshold), and between 2 s and 4 s no node moves."""
    s = horizontal()
    torque = 0.3 * s.chain()["threshold"].sum()
    w = WaveIntegrator(s, Drive.torque(0.005, 1e6), dt=0.5 * s.stable_step())
    phi, om = np.zeros(s.n_nodes), np.zeros(s.n_nodes)
    T_D, *_ = w.advance(phi, om, torque, 0.0, 2.0, torque)
    held = phi.copy()
    assert np.abs(om).max() < 1e-12 and phi[0] > 0.0
    assert np.all(np.abs(net_torque(w, phi, om, T_D)) <= w.thr + 1e-9)
    w.advance(phi, om, T_D, 2.0, 2.0, torque)
    assert np.abs(om).max() < 1e-12 and np.abs(phi - held).max() < 1e-12


@pytest.mark.parametrize("omega_d", [1.0, 3.0], ids=["inside the band", "above it"])
def test_the_steady_torque_with_static_equal_to_kinetic_is_the_closed_form(omega_d):
    """r = 1: the friction is ±F_s = μ g ρ A r_o per metre at any speed. A top drive of 1e10 kg m²
    turning at ω_d drags the string (damping c = 2 N m s/rad per m) from a uniform rotation without
    twist; once it slides steadily the first element carries everything below the top node:
    (F_s + c ω_d)(L − Δx/2) (the top node holds half a cell), to 1e-6, inside the static band as
    above it."""
    s = horizontal(ratio=1.0, damping=2.0, top=1e10)
    w = WaveIntegrator(s, Drive.torque(0.005, 1e6), dt=0.5 * s.stable_step())
    phi, om = np.zeros(s.n_nodes), np.full(s.n_nodes, omega_d)
    w.advance(phi, om, 0.0, 0.0, 12.0, 0.0)
    F_s = 0.3 * G_ACCEL * PIPE.rho * PIPE.area * PIPE.od / 2.0        # [N m/m], sin 90° = 1
    dx = PIPE.length / s.cells
    closed = (F_s + 2.0 * om[0]) * (PIPE.length - dx / 2.0)
    assert w.k[0] * (phi[0] - phi[1]) == pytest.approx(closed, rel=1e-6)
    assert np.abs(om - om[0]).max() < 1e-5 * omega_d                 # every node slides with the top


def test_the_off_bottom_stick_slip_cycle_converges_as_the_cells_double():
    """A&S's off-bottom Well B under their PI for 60 s (their MAIN.m): a stick-slip cycle in which
    the bit stuck over 40 % of the time after 15 s; its period (the surface torque's
    autocorrelation peak), its share of time stuck and its surface-torque swing agree at 100,
    200, 400 and 800 cells (period to one 10 ms sample, the share to 0.02, the swing to 6 %), and
    the swing is A&S's estimate (39), Δτ ≈ 2 τ_m (1 − f_rat), τ_m = Σ T_s (38), within 10 %."""
    out = {}
    for cells in (100, 200, 400, 800):
        s, bit, torque = pi_stick_slip_run(cells, 60.0)
        x = torque[1500:] - torque[1500:].mean()
        ac = np.correlate(x, x, "full")[len(x) - 1:]
        lag = 200 + int(np.argmax(ac[200:2000]))                    # between 2 s and 20 s
        out[cells] = (lag * 0.01, float(np.mean(np.abs(bit[1500:]) < 0.1)), float(np.ptp(torque[1500:])),
                      float(s.chain()["threshold"].sum()))
    period, stuck, swing, tau_m = (np.array(v) for v in zip(*out.values()))
    assert np.all(stuck > 0.4), out
    assert np.ptp(period) <= 0.0101 and np.ptp(stuck) < 0.02 and np.ptp(swing) < 0.06 * swing.mean(), out
    np.testing.assert_allclose(swing, 2 * tau_m * (1 - WELL_B_SIDE.ratio), rtol=0.1)


def test_a_set_point_at_omega_s_itself_is_inside_the_static_band():
    """(22) limits the friction to ±F_s while |ω| ≤ ω_s: at ω_d = ω_s the string can be held at any
    twist below the threshold, so no steady rotation is unique and the operating point is refused;
    just above it is the kinetic one."""
    s = horizontal()
    w = WaveIntegrator(s, Drive.torque(0.005, 1e6), dt=0.5 * s.stable_step())
    assert s.held_at(1.5) and not s.held_at(float(np.nextafter(1.5, 2.0)))
    with pytest.raises(ValueError, match="at or below the side friction's omega_s"):
        w.operating_point(1.5, 0.0)


@pytest.mark.slow
def test_the_rigs_pi_on_the_shipped_field_case_sticks_for_a_large_share_of_the_run():
    """The shipped Well B under the rig's PI, 5 replicates of the league's ensemble (noise seeds 0..4
    of 1 N m rms): the bit is stuck (below 0.1 rad/s) at least 40 % of the 30 s by the lower end of
    the 95 % interval, and sticks again after it first breaks free; the plain LQR ends steady in
    every replicate. Under the old band (a slow node coasting) the PI's bit was stuck 2.3 s."""
    from drillctl.analysis.metrics import summary_metrics
    from drillctl.analysis.stats import t_interval
    from drillctl.controllers import FiniteHorizonLQR
    from drillctl.controllers.industry import PISpeed
    from drillctl.scenario import load_scenario
    from drillctl.sim.simulate import simulate

    stuck, steady = [], []
    for seed in range(5):
        problem = load_scenario(ROOT / "scenarios" / "field_well_b.yaml",
                                ["noise.variance=1.0", f"noise.seed={seed}"]).to_problem()
        n = problem.plant.n_bodies
        tr = simulate(problem, PISpeed("pi"))
        bit = tr.x[:, 2 * n - 1]
        free = int(np.argmax(bit > 1.0))
        assert free > 0 and np.any(np.abs(bit[free:]) < 0.1)
        stuck.append(summary_metrics(tr, problem.plant)["t_stuck"])
        steady.append(summary_metrics(simulate(problem, FiniteHorizonLQR("lqr")), problem.plant)["steady"])
    mean, lo, _ = t_interval(np.array(stuck))
    assert lo > 0.4 * 30.0, stuck
    assert all(steady)


def _reference_steps(w: WaveIntegrator, phi, om, T_D, nsteps, dt, u):
    """The scheme of drillctl.plant.distributed written out in numpy, bit off bottom: the node
    torques at the current angles, the side friction of A&S's (20)–(22) per node (F̃ = net +
    I ω / dt, clipped to ±T_s inside |ω| ≤ ω_s and ±r T_s above), the new speeds, then the angles
    from them, and T_D exactly over the step (dT_D/dt = (u − T_D)/lag)."""
    side = w.string.side
    I = 1.0 / w.inv_I
    a = w.drive_coef[0]
    for _ in range(nsteps):
        net = net_torque(w, phi, om, T_D)
        F = net + I * om / dt
        lim = np.where(np.abs(om) <= side.omega_s, w.thr, side.ratio * w.thr)
        f = np.clip(F, -lim, lim)
        om = om + dt * (net - f) / I
        phi = phi + dt * om
        T_D = u + (T_D - u) * math.exp(a * dt)
    return phi, om, T_D


def test_the_compiled_scheme_is_the_reference_transcription_of_the_law():
    """A&S's off-bottom Well B (100 cells) from rest under a constant 25 kN m command: 2 s of
    break-away, sticking and slipping, stepped by the compiled kernel and by the numpy
    transcription above: the same angles and speeds to 1e-9 of their scale."""
    s = well_b(100)
    w = WaveIntegrator(s, Drive.torque(0.005, 1e9), dt=0.9 * s.stable_step())
    phi, om = np.zeros(s.n_nodes), np.zeros(s.n_nodes)
    ref = (phi.copy(), om.copy(), 0.0)
    T_D, t = 0.0, 0.0
    for _ in range(200):
        T_D, *_ = w.advance(phi, om, T_D, t, 0.01, 25e3)
        ref = _reference_steps(w, *ref, w.steps_per(0.01), 0.01 / w.steps_per(0.01), 25e3)
        t += 0.01
    assert np.abs(om).max() > WELL_B_SIDE.omega_s and np.any(om == 0.0)        # slipping and stuck nodes
    np.testing.assert_allclose(om, ref[1], rtol=0, atol=1e-9 * np.abs(om).max())
    np.testing.assert_allclose(phi, ref[0], rtol=0, atol=1e-9 * np.abs(phi).max())
    assert T_D == pytest.approx(ref[2], rel=1e-12)
