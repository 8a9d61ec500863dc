"""The distributed torsional string (drillctl.plant.distributed, issue #27): the discretised
wave equation against closed forms — the wave's travel time L/c, the natural frequencies of
pipe + collars + top drive against the roots of the analytic frequency equation, energy without
damping or friction, convergence as the cells double, the operating point, the Coulomb side
friction's hold — and the refusals."""
from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest

from drillctl.plant.distributed import (
    DistributedString,
    Drive,
    Inclination,
    Section,
    SideFriction,
    WaveIntegrator,
    frequency_equation_roots,
)
from drillctl.plant.friction import FrictionLaw

# Well B of Aarsnes & Shor (2018), their parameters_WellB.m: 5.8" pipe (OD 146.529 mm, ID 123.024 mm,
# G = 61 GPa), four BHA components (lengths 48.7, 114.8, 56.7, 38.88 m; G = 67 GPa), rho = 7850 kg/m3,
# top drive 2900 kg m2, measured depth 2500 m, inclination 0 deg to 500 m, 60 deg from 1600 m.
BHA = [(48.7, 0.150473, 0.096207), (114.8, 0.187322, 0.098912), (56.7, 0.209550, 0.071438),
       (38.88, 0.247280, 0.123391)]
MD = 2500.0


def well_b(cells: int = 1000, **kw) -> DistributedString:
    pipe = Section(MD - sum(b[0] for b in BHA), 0.146529, 0.123024, 61e9, 7850.0)
    collars = tuple(Section(L, od, i, 67e9, 7850.0) for L, od, i in BHA)
    return DistributedString((pipe, *collars), top_inertia=2900.0, cells=cells, **kw)


def test_the_wave_speed_and_travel_time_are_the_closed_forms():
    s = well_b()
    assert s.sections[0].c == pytest.approx(math.sqrt(61e9 / 7850.0), rel=1e-15)
    assert s.travel_time == pytest.approx(sum(x.length / math.sqrt(x.G / x.rho) for x in s.sections), rel=1e-12)


def test_a_twist_released_at_the_top_reaches_the_bit_after_L_over_c():
    """A velocity pulse given to the top cells of a uniform pipe, no top-drive inertia to speak
    of: its front reaches the far end after L/c (within a few cells' travel)."""
    pipe = Section(3000.0, 0.1397, 0.1186, 77e9, 7850.0)
    s = DistributedString((pipe,), top_inertia=1e-6, cells=1500)
    w = WaveIntegrator(s, Drive.torque(0.005, 1.0), dt=0.5 * s.stable_step())
    phi, om = np.zeros(s.n_nodes), np.zeros(s.n_nodes)
    om[:5] = 1.0
    t, step, arrival = 0.0, 2e-3, None
    while t < 2.0 and arrival is None:
        w.advance(phi, om, 0.0, t, step, 0.0)
        t += step
        if abs(om[-1]) > 0.05:
            arrival = t
    cell_time = pipe.length / s.cells / pipe.c
    assert arrival is not None and abs(arrival - pipe.length / pipe.c) < 10 * cell_time + step


@pytest.mark.parametrize("bit", ["free", "fixed"])
def test_the_first_three_natural_frequencies_are_the_frequency_equations_roots(bit):
    """Pipe + four collar sections + the top drive's inertia, bit free or held: the discretised
    chain's three lowest frequencies within 1 % of the analytic ones at 1000 cells (much closer,
    in fact: second order in Δx)."""
    s = well_b(1000)
    exact = frequency_equation_roots(s.sections, s.top_inertia, bit, count=3)
    assert len(exact) == 3 and np.all(np.diff(exact) > 0)
    np.testing.assert_allclose(s.natural_frequencies(bit, 3), exact, rtol=1e-2)
    # and the error falls like Δx²: a quarter (or less) when the cells double
    e1 = np.abs(well_b(100).natural_frequencies(bit, 3) - exact)
    e2 = np.abs(well_b(200).natural_frequencies(bit, 3) - exact)
    assert np.all(e2 < 0.35 * e1)


def test_the_frequency_equation_of_a_shaft_with_an_end_inertia():
    """Fixed–free shaft with the inertia at the free end: β L tan(β L) = I_shaft / I_end, the
    classic closed form (I_shaft = ρ J L); checked at the first root."""
    sec = Section(1000.0, 0.14, 0.12, 77e9, 7850.0)
    I_shaft, I_end = sec.rho * sec.J * sec.length, 2.0 * sec.rho * sec.J * sec.length
    (w,) = frequency_equation_roots((sec,), top_inertia=I_end, bit="fixed", count=1)
    bl = w * sec.length / sec.c
    assert bl * math.tan(bl) == pytest.approx(I_shaft / I_end, rel=1e-9)


def test_energy_is_conserved_without_damping_or_friction():
    """Symplectic Euler keeps the energy of the undamped, frictionless chain within O(dt) of its
    start (no drift): the error is small and halves with dt."""
    s = well_b(400)
    errs = []
    for frac in (0.5, 0.25):
        w = WaveIntegrator(s, Drive.torque(0.005, 1.0), dt=frac * s.stable_step())
        phi, om = np.zeros(s.n_nodes), np.zeros(s.n_nodes)
        om[:40] = 1.0
        E0 = w.energy(phi, om)
        dev = 0.0
        for k in range(20):
            w.advance(phi, om, 0.0, 0.5 * k, 0.5, 0.0)
            dev = max(dev, abs(w.energy(phi, om) / E0 - 1.0))
        errs.append(dev)
    assert errs[0] < 1e-3 and errs[1] < 0.7 * errs[0]


def test_the_bit_speed_converges_as_the_cells_double():
    """The top drive steps its torque through a 0.2 s lag; the bit, starting stuck in a Coulomb
    law, breaks away. The bit speed over 4 s at 125, 250, 500 and 1000 cells converges: the
    difference between successive doublings falls at an observed order log2(d_i / d_i+1) of at
    least 0.75 each time (first order: the stick-to-slip switch is not smooth, so second order,
    which the natural frequencies show, cannot be had)."""
    law = FrictionLaw(T_C=2000.0, T_B=2000.0, c_v=0.0, f_T=50.0, phi_c=1e-3)
    traces = []
    for cells in (125, 250, 500, 1000):
        s = well_b(cells, damping=1.0)
        w = WaveIntegrator(s, Drive.torque(0.2, 60e3), dt=0.5 * s.stable_step())
        phi, om, TD = np.zeros(s.n_nodes), np.zeros(s.n_nodes), 0.0
        out = []
        for k in range(80):
            TD, _, _, _ = w.advance(phi, om, TD, 0.05 * k, 0.05, 20e3, law)
            out.append(om[-1])
        traces.append(np.array(out))
    d = [np.abs(b - a).max() for a, b in zip(traces, traces[1:])]
    orders = [math.log2(a / b) for a, b in zip(d, d[1:])]
    assert all(p > 0.75 for p in orders), (d, orders)


def test_a_run_started_at_the_operating_point_stays_there():
    """Side friction in the 60 degree section, distributed damping, a friction law at the bit:
    every node at omega_d with the twist of the steady torques stays there for 20 s, to rounding:
    the angles reach omega_d t ≈ 84 rad (an ulp of 1.4e-14 rad), which the collars' k/I ≈ 1e6 s^-2
    turn into accelerations of order 1e-8 rad/s^2, a random walk below 1e-6 rad/s in 20 s."""
    s = well_b(1000, damping=2.0, side=SideFriction(0.3, 0.65, 1.5, Inclination((0, 500, 1600, 4000),
                                                                                 (0, 0, 60, 60))))
    w = WaveIntegrator(s, Drive.torque(0.005, 60e3), dt=0.9 * s.stable_step())
    law = FrictionLaw(T_C=3000.0, T_B=5000.0, c_v=0.5, f_T=10.0, phi_c=1e-3)
    omega_d = 40 / 60 * 2 * math.pi
    op = w.operating_point(omega_d, law.torque(omega_d))
    # the top drive carries everything: the damping, the kinetic side friction and the bit
    ch = s.chain()
    assert op.T_D == pytest.approx(omega_d * ch["damping"].sum() + 0.65 * ch["threshold"].sum()
                                   + law.torque(omega_d), rel=1e-12)
    phi, om = op.phi0.copy(), np.full(s.n_nodes, omega_d)
    TD, J, events, _ = w.advance(phi, om, op.T_D, 0.0, 20.0, op.u_d, law, 0.0, op,
                                 np.array([0, s.cells]), (np.ones(2), np.ones(2), 0.0))
    assert np.abs(om - omega_d).max() < 1e-6
    assert np.abs(phi - (op.phi0 + omega_d * 20.0)).max() < 1e-6
    assert abs(TD - op.T_D) < 1e-6 and events == 0 and J < 1e-10


def test_the_side_friction_holds_a_string_below_its_threshold():
    """A deviated string at rest, a top-drive torque below the side friction's total static hold:
    no node moves; above the hold, the string turns."""
    s = well_b(200, side=SideFriction(0.3, 0.65, 1.5, Inclination((0, 500, 1600, 4000), (0, 0, 60, 60))))
    hold = s.chain()["threshold"].sum()
    for torque, moves in ((0.3 * hold, False), (3.0 * hold, True)):
        w = WaveIntegrator(s, Drive.torque(0.01, 1e6), dt=0.5 * s.stable_step())
        phi, om = np.zeros(s.n_nodes), np.zeros(s.n_nodes)
        TD = 0.0
        for k in range(40):
            TD, *_ = w.advance(phi, om, TD, 0.1 * k, 0.1, torque)
        assert (np.abs(om[-1]) > 0.1) == moves


def test_the_reduced_model_keeps_the_first_frequency_within_2_percent():
    """The design model: the same string lumped into 10 elements (11 bodies) — its first natural
    frequency within 2 % of the 1000-cell string's, bit free and fixed."""
    for bit in ("free", "fixed"):
        fine = well_b(1000).natural_frequencies(bit, 1)[0]
        coarse = well_b(10).natural_frequencies(bit, 1)[0]
        assert abs(coarse / fine - 1.0) < 0.02


def test_bad_input_is_refused_saying_why():
    with pytest.raises(ValueError, match="length must be > 0"):
        Section(-10.0, 0.14, 0.12, 77e9, 7850.0)
    with pytest.raises(ValueError, match="out of order"):
        Inclination((0.0, 1600.0, 500.0), (0.0, 60.0, 0.0))
    s = well_b(1000)
    with pytest.raises(ValueError, match=r"stability condition dt < 2 / omega_max"):
        WaveIntegrator(s, Drive.torque(0.005, 1.0), dt=1.01 * s.stable_step())
    assert s.stable_step() < min(x.length / n / x.c for x, n in zip(s.sections, s.cells_per_section())) * 1.01
    w = WaveIntegrator(well_b(100, side=SideFriction(0.3, 0.65, 1.5, Inclination((0, 500), (0, 60)))),
                       Drive.torque(0.005, 1.0), dt=0.001)
    with pytest.raises(ValueError, match="below the side friction's omega_s"):
        w.operating_point(1.0, 0.0)



def test_the_step_at_either_stability_bound_itself_is_refused():
    """Symplectic Euler is stable for dt ω_max < 2 only (at equality a mode grows linearly), and
    a DC motor's back-emf for dt < 2 I_top R / K_e²; the bounds themselves are refused."""
    s = well_b(40)
    limit = s.stable_step()
    # ω_max from the generalised eigenproblem K v = ω² M v of the chain, dense
    ch = s.chain()
    n, k = s.n_nodes, ch["stiffness"]
    K = np.zeros((n, n))
    for e in range(n - 1):
        K[e:e + 2, e:e + 2] += k[e] * np.array([[1.0, -1.0], [-1.0, 1.0]])
    w2 = np.linalg.eigvalsh(K / np.sqrt(np.outer(ch["inertia"], ch["inertia"])))
    assert limit == pytest.approx(2.0 / math.sqrt(w2.max()), rel=1e-10)
    torque = Drive.torque(0.005, 1.0)
    with pytest.raises(ValueError, match="stability condition dt < 2 / omega_max"):
        WaveIntegrator(s, torque, dt=limit)
    WaveIntegrator(s, torque, dt=limit * (1 - 1e-9))
    # the top node carries the top drive and half the first cell: 2900 + ρ J Δx / 2
    pipe, dx = s.sections[0], s.elements()[0][0]
    I_top = 2900.0 + pipe.rho * pipe.J * dx / 2.0
    motor = Drive.dc_motor(R=0.01, L=1e-3, K_e=1000.0, u_max=1e3)            # 2 I_top R / K_e² ≈ 6e-5 s
    bound = motor.stable_step(ch["inertia"][0])
    assert bound == pytest.approx(2.0 * I_top * 0.01 / 1000.0 ** 2, rel=1e-12) and bound < limit
    with pytest.raises(ValueError, match="the DC motor's stability condition"):
        WaveIntegrator(s, motor, dt=bound)
    WaveIntegrator(s, motor, dt=bound * (1 - 1e-9))


def test_the_side_friction_is_taken_at_each_cells_middle_and_held_beyond_the_last_station():
    """1000 m of pipe in 4 cells, surveyed 0° at 0 m and 60° at 500 m: the cells' middles at
    125, 375, 625 and 875 m lie at 15°, 45°, 60° and 60° (held), each cell's threshold
    μ g sin θ ρ A r_o Δx shared half and half by its nodes."""
    pipe = Section(1000.0, 0.1397, 0.1186, 77e9, 7850.0)
    inc = Inclination((0.0, 500.0), (0.0, 60.0))
    np.testing.assert_allclose(inc.at(np.array([250.0, 500.0, 600.0, 5000.0])), np.deg2rad([30, 60, 60, 60]),
                               rtol=1e-15)
    s = DistributedString((pipe,), top_inertia=500.0, cells=4, side=SideFriction(mu=0.3, inclination=inc))
    per_m = 0.3 * 9.81 * pipe.rho * (math.pi * (0.1397 ** 2 - 0.1186 ** 2) / 4) * 0.1397 / 2
    cell = [per_m * math.sin(math.radians(d)) * 250.0 for d in (15.0, 45.0, 60.0, 60.0)]
    want = [cell[0] / 2, (cell[0] + cell[1]) / 2, (cell[1] + cell[2]) / 2, (cell[2] + cell[3]) / 2, cell[3] / 2]
    np.testing.assert_allclose(s.chain()["threshold"], want, rtol=1e-12)

# ---- the field scenario in the closed loop ---------------------------------------------------------

from pathlib import Path  # noqa: E402

from typer.testing import CliRunner  # noqa: E402

from drillctl.cli import app  # noqa: E402
from drillctl.controllers import OpenLoop  # noqa: E402
from drillctl.scenario import load_scenario  # noqa: E402
from drillctl.sim.simulate import simulate  # noqa: E402

ROOT = Path(__file__).resolve().parents[2]
FIELD = ROOT / "scenarios" / "field_well_b.yaml"
runner = CliRunner()


def test_the_shipped_field_scenario_is_well_b_and_its_model_keeps_the_first_frequency():
    """The file's string is the one of this module's well_b() (the numbers of parameters_WellB.m),
    and its 10-element design model's first frequency is within 2 % of the 500-cell string's; the
    string's first three within 1 % of the frequency equation's, the bit's inertia at its end."""
    scn = load_scenario(FIELD)
    fs = scn.to_problem().truth.string
    ref = well_b(scn.plant.cells)
    assert fs.string.sections == ref.sections and fs.string.top_inertia == ref.top_inertia
    model = fs.model_plant()
    assert model.n_bodies == 11 and model.drive_lag > 0
    M, _, K = model.chain_matrices()
    lam = np.sort(np.linalg.eigvals(np.linalg.solve(M, K)).real)
    first_model = math.sqrt(lam[1])                                    # lam[0]: the rigid rotation
    first_string = fs.string.natural_frequencies("free", 1)[0]
    assert abs(first_model / first_string - 1.0) < 0.02
    # the first three frequencies of the shipped string within 1 % of the frequency equation's
    exact = frequency_equation_roots(fs.string.sections, fs.string.top_inertia, "free", count=3,
                                     bit_inertia=fs.string.bit_inertia)
    assert fs.string.bit_inertia > 0
    np.testing.assert_allclose(fs.string.natural_frequencies("free", 3), exact, rtol=1e-2)


DC_MOTOR = ["plant.drive={kind: dc_motor, u_max: 800.0, R_DC: 0.05, L: 0.002, K_e: 20.0}"]


@pytest.mark.parametrize("sets", [[], DC_MOTOR], ids=["torque drive", "dc motor"])
def test_a_field_run_held_at_the_operating_point_stays_there(sets):
    """Open loop (u = u_d, the torque command or the voltage that holds the steady rotation)
    from the operating point itself: every measured point stays at omega_d. A run from rest
    instead, through the same loop, is what every controller faces; this checks that the loop's
    reference and the integrator agree, for both drives."""
    from drillctl.sim.simulate import ClosedLoop

    scn = load_scenario(FIELD, ["duration=5.0", *sets])
    problem = scn.to_problem()
    loop = ClosedLoop(problem)
    loop.reset()
    ref = loop._stages.at(0.0).ref
    loop._state.x[:] = ref.x0
    loop._state = loop._integ.initial_state(ref.x0, loop._stages.at(0.0).laws)
    obs = loop._observe()
    while not loop.done:
        obs = loop.advance(obs.u_d)
    assert np.abs(obs.eps).max() < 1e-5, np.abs(obs.eps).max()


@pytest.mark.parametrize("sets", [[], DC_MOTOR], ids=["torque drive", "dc motor"])
def test_every_controller_runs_the_field_case_from_the_cli(tmp_path, sets):
    """drillctl run of the field scenario: every controller ends ok, the summary has a row each."""
    out = tmp_path / "wb"
    args = ["run", str(FIELD), "--out", str(out), "--no-plots", "--set", "duration=5.0"]
    for s_ in sets:
        args += ["--set", s_]
    res = runner.invoke(app, args)
    assert res.exit_code == 0, res.output
    rows = (out / "summary.csv").read_text().splitlines()[1:]
    assert sorted(r.split(",")[1] for r in rows) == ["adaptive", "lqg", "lqr", "pi_speed", "torque_feedback"]
    assert all(",ok" in r for r in rows)
    # a driller's summary (issue #35): the field metrics, and "steady" for the chain's "converged"
    head = next(line.split() for line in res.output.splitlines() if line.split()[:1] == ["controller"])
    assert head == ["controller", "Jx", "Eu", "Jw", "ssi_cycles", "t_stuck", "tq_p2p", "E_drive", "steady",
                    "ctrl_us", "status"], head


def test_an_open_loop_from_rest_sticks_and_slips():
    """The field case in open loop from rest: the bit sticks (mode 0) and slips, as Well B does."""
    scn = load_scenario(FIELD, ["duration=20.0"])
    tr = simulate(scn.to_problem(), OpenLoop("ol"))
    assert tr.status == "ok" and (tr.modes == 0).any() and (tr.modes != 0).any() and tr.events > 2


@pytest.mark.parametrize("sets, where, what", [
    (["plant.sections.0.length=-5"], "plant.sections.0.length", "greater than 0"),
    (["plant.sections.1.id=0.3"], "plant.sections.1", "id < od"),
    (["plant.dt=0.01"], "plant.dt", "stability condition dt < 2 / omega_max"),
    (["plant.side_friction.inclination.md=[0, 1600, 500, 4000]"], "plant.side_friction.inclination", "out of order"),
    (["plant.model_elements=3"], "plant.model_elements", "at least one per section"),
    (["omega_d=1.0"], "omega_d", "below plant.side_friction.omega_s"),
    (["friction.0.body=3"], "friction", "at the bit: body 10"),
])
def test_bad_field_input_is_refused_before_any_work(sets, where, what):
    args = ["validate", str(FIELD)]
    for s in sets:
        args += ["--set", s]
    res = runner.invoke(app, args)
    assert res.exit_code == 2, res.output
    assert f"{where}" in res.output and what in res.output, res.output


def test_the_model_is_measured_at_its_own_points_of_the_string():
    """The design model's body j is read at the string's node nearest its depth: body 0 at the
    top drive (node 0), the last body at the bit (node N), the depths in order, T_D as T_D."""
    from drillctl.sim.simulate import ClosedLoop

    problem = load_scenario(FIELD, ["duration=0.5"]).to_problem()
    fs = problem.truth.string
    nodes = fs.model_nodes()
    depth = fs.string.elements()[1]
    model_depth = dataclasses.replace(fs.string, cells=fs.model_elements).elements()[1]
    assert nodes[0] == 0 and nodes[-1] == fs.string.cells and np.all(np.diff(nodes) > 0)
    assert np.abs(depth[nodes] - model_depth).max() <= np.diff(depth).max()
    loop = ClosedLoop(problem)
    obs = loop.reset()
    for _ in range(20):
        obs = loop.advance(obs.u_d + 5e3)
    x, N, n = loop._state.x, fs.string.n_nodes, problem.plant.n_bodies
    assert obs.x[n] == x[N] and obs.x[2 * n - 1] == x[2 * N - 1] and obs.x[-1] == x[-1]
    assert obs.x[0] == x[0] and obs.x[n - 1] == x[N - 1]


def test_the_field_case_converges_in_cells_under_a_velocity_weakening_bit():
    """The shipped Well B (a bit law falling from 6 to 3 kN m, the bit's own inertia) under the
    rig's PI: the bit sticks and slips, and its stick-slip severity is the same at 250, 500 and
    1000 cells, within 7 % of its mean (a bit node of half a cell only once drove the grid's
    highest mode instead, so the severity followed the cell count; 7 % was 0.05 on the 0.7 of the
    side friction's old static band, about 2.4 under A&S's band, issue #35). The LQR damps it at
    every cell count."""
    from drillctl.analysis.metrics import stick_slip_severity
    from drillctl.controllers import FiniteHorizonLQR
    from drillctl.controllers.industry import PISpeed

    ssi = {}
    for cells in (250, 500, 1000):
        problem = load_scenario(FIELD, [f"plant.cells={cells}"]).to_problem()
        n = problem.plant.n_bodies
        ssi[cells] = [stick_slip_severity(simulate(problem, c), n, 10.0)
                      for c in (PISpeed("pi"), FiniteHorizonLQR("lqr"))]
    assert all(v[0] > 0.3 for v in ssi.values()), ssi                     # stick-slip under the PI
    pi = [v[0] for v in ssi.values()]
    assert max(pi) - min(pi) < 0.07 * np.mean(pi), ssi
    assert all(v[1] < 0.05 for v in ssi.values()), ssi                    # damped by the LQR


def test_a_dc_motor_whose_back_emf_breaks_the_step_is_refused():
    res = runner.invoke(app, ["validate", str(FIELD), "--set",
                              "plant.drive={kind: dc_motor, u_max: 600, R_DC: 1e-6, L: 1e-9, K_e: 1000}"])
    assert res.exit_code == 2 and "plant.drive" in res.output and "2 I_top R_DC / K_e^2" in res.output, res.output
    res = runner.invoke(app, ["validate", str(FIELD), "--set", "plant.drive={kind: torque, u_max: 60000, R_DC: 3}"])
    assert res.exit_code == 2 and "plant.drive.R_DC" in res.output and "not a setting" in res.output, res.output


def test_a_field_runs_resolved_scenario_reads_back():
    """What traces.h5 stores as the resolved scenario (every field, the drive's unused ones at
    their defaults) is a valid scenario again: the figure scripts and compare read it."""
    from drillctl.scenario import parse_scenario

    scn = load_scenario(FIELD)
    again = parse_scenario(scn.model_dump(mode="json", by_alias=True), "resolved")
    assert again.to_problem().truth.string == scn.to_problem().truth.string


def test_a_bit_without_inertia_under_a_weakening_law_is_warned_about():
    res = runner.invoke(app, ["validate", str(FIELD), "--set", "plant.bit_inertia=0"])
    assert res.exit_code == 0 and "plant.bit_inertia = 0" in res.output and "cells" in res.output, res.output
    assert "plant.bit_inertia" not in runner.invoke(app, ["validate", str(FIELD)]).output


def test_the_work_of_a_distributed_run_is_bounded_before_it_starts():
    """plant.dt: 1e-9 on the field case (3000 samples of Ts = 0.01 s, 501 nodes) is 10^7 steps a
    sample: 3000 x 10^7 x 501 = 1.503e13 cell-steps, days of work that validation let through
    (nothing bounded steps x cells, unlike the lumped chain's sub-steps). Refused now, naming the
    count and the limit; the bound's edge from the same count by hand."""
    from drillctl.errors import InputError
    from drillctl.plant.distributed import MAX_CELL_STEPS

    with pytest.raises(InputError, match="plant.dt: 3,000 samples x 10,000,000 steps of dt = 1e-09 s x 501 nodes = "
                                         "15,030,000,000,000 cell-steps; at most 20,000,000,000"):
        load_scenario(FIELD, ["plant.dt=1e-9"])
    per = MAX_CELL_STEPS // (3000 * 501)            # 13306 steps a sample is the most
    load_scenario(FIELD, [f"plant.dt={0.01 / (per - 0.5)!r}"])          # ceil: 13306 steps, at the bound
    with pytest.raises(InputError, match=f"{per + 1:,} steps"):
        load_scenario(FIELD, [f"plant.dt={0.01 / (per + 0.5)!r}"])      # 13307 steps
    with pytest.raises(InputError, match="plant.cells: .* 20,001 nodes"):
        load_scenario(FIELD, ["plant.cells=20000", "duration=60"])       # the default dt: its own bound


def test_the_field_plants_design_model_has_its_elements_plus_one_bodies_and_the_drive_as_given():
    """plant.model_elements = 10 in the shipped file: 11 bodies, in the spec and in the model it
    builds; a DC motor's R_DC = 0.05 Ohm, L = 0.002 H, K_e = 20 N m/A, u_max = 800 V as written."""
    spec = load_scenario(FIELD, DC_MOTOR).plant
    model = spec.build()
    assert spec.model_elements == 10 and spec.n_bodies == 11 == model.n_bodies == len(spec.inertias)
    assert (model.R_DC, model.L, model.K_e, model.u_max, model.drive_lag) == (0.05, 0.002, 20.0, 800.0, 0.0)


@pytest.mark.parametrize("ratio, refused", [(0.05, False), (0.005, True)])
def test_a_dc_motor_is_refused_only_when_its_step_is_over_100_times_below_the_strings(ratio, refused):
    """The DC motor's stable step 2 I_top R_DC / K_e² set to 1/20 of the string's (accepted) and to
    1/200 (refused) by choosing R_DC = ratio · dt_wave · K_e² / (2 I_top), K_e = 20 N m/A."""
    from drillctl.scenario import ScenarioError

    fs = load_scenario(FIELD).to_problem().truth.string
    I_top = fs.string.chain()["inertia"][0]
    R = float(ratio * fs.string.stable_step() * 20.0 ** 2 / (2.0 * I_top))
    sets = [f"plant.drive={{kind: dc_motor, u_max: 800.0, R_DC: {R!r}, L: 0.002, K_e: 20.0}}"]
    if refused:
        with pytest.raises(ScenarioError, match="over 100 times below"):
            load_scenario(FIELD, sets)
    else:
        assert load_scenario(FIELD, sets).plant.drive.R_DC == R
