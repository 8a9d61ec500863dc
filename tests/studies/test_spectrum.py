"""Section 4.5: the sinusoidal torque, the amplitude estimator and the spectrum study, against
independent references (closed forms, the exact solution of the linear plant with a sinusoidal
input, and the LQG closed loop's frequency response)."""
from __future__ import annotations

import textwrap

import numpy as np
import pandas as pd
import pytest
from scipy.linalg import expm

from drillctl.plant.chain import Plant
from drillctl.plant.friction import FrictionSchedule, Sinusoid
from drillctl.plant.integrator import HybridIntegrator, check_substeps
from drillctl.plant.stages import StageTable
from drillctl.scenario import load_scenario
from drillctl.sim.simulate import design_for
from drillctl.studies.spectrum import fit_sinusoid, ratio_table, spectrum_table
from drillctl.sweep import load_study, plan_sweep
from drillctl.sweep.run import run_sweep


def test_fit_recovers_a_sinusoid_beside_a_decaying_transient():
    f, A, ph, c = 2.5, 0.7, 0.4, -0.3
    t = np.arange(0, 12, 0.005)
    q = A * np.sin(2 * np.pi * f * t + ph) + c + 5.0 * np.exp(-t / 0.5)
    win = t >= 12 - 4 / f                                  # the last 4 whole periods
    fit = fit_sinusoid(t[win], q[win], f)
    assert fit.amplitude == pytest.approx(A, rel=1e-8)     # e^-20 of transient left
    assert fit.offset == pytest.approx(c, abs=1e-7)
    assert fit.phase == pytest.approx(ph, abs=1e-8)
    assert fit.rel_residual < 1e-7
    early = t < 4 / f                                      # the transient is still there
    assert fit_sinusoid(t[early], q[early], f).rel_residual > 0.1


def test_fit_flags_a_response_at_another_frequency():
    t = np.arange(0, 4, 0.005)
    q = np.sin(2 * np.pi * 1.0 * t) + 0.5 * np.sin(2 * np.pi * 3.0 * t)
    fit = fit_sinusoid(t, q, 1.0)
    assert fit.amplitude == pytest.approx(1.0, rel=1e-9)   # whole periods: the harmonic is orthogonal
    assert fit.rel_residual == pytest.approx(0.5, rel=1e-6)


def _forced_response(plant: Plant, a: float, f: float, t_end: float) -> np.ndarray:
    """x(t_end) of ẋ = Ax + D a sin(2πft) from rest, by the exact exponential of the plant
    augmented with the oscillator (sin, cos)."""
    A, _, D = plant.matrices((3,))
    nx, w = A.shape[0], 2 * np.pi * f
    M = np.zeros((nx + 2, nx + 2))
    M[:nx, :nx], M[:nx, nx] = A, a * D[:, 0]
    M[nx, nx + 1], M[nx + 1, nx] = w, -w
    z0 = np.zeros(nx + 2)
    z0[nx + 1] = 1.0                                       # sin(0) = 0, cos(0) = 1
    return (expm(M * t_end) @ z0)[:nx]


@pytest.mark.parametrize("f", [0.3, 4.0, 19.0])
def test_integrator_with_a_sinusoid_matches_the_exact_solution(f):
    plant = Plant()
    law = Sinusoid(amplitude=10.0, frequency=f)
    sched = (FrictionSchedule.constant(3, law),)
    Ts, substeps = 0.005, 5
    integ = HybridIntegrator(plant, (3,), Ts, substeps, np.eye(9))
    stages = StageTable(plant, 0.0, sched)
    state = integ.initial_state(np.zeros(9), (law,))
    for k in range(400):
        state, _ = integ.advance_sample(state, k * Ts, (k + 1) * Ts, 0.0, np.zeros(1), stages)
    exact = _forced_response(plant, 10.0, f, 400 * Ts)
    assert np.abs(state.x - exact).max() <= 1e-5 * np.abs(exact).max()


def test_a_sub_step_too_long_for_the_frequency_is_refused():
    law = Sinusoid(amplitude=1.0, frequency=100.0)        # 2π f h = 0.63 rad at h = 1 ms
    with pytest.raises(ValueError, match="substeps >= 7"):
        check_substeps(Plant(), (FrictionSchedule.constant(3, law),), 0.005, 5)


def _lqg_amplitudes(f: float) -> tuple[np.ndarray, float]:
    """Steady-state amplitudes of x_k and u_k of the sampled LQG loop on the linear plant with
    a 10 N m sinusoid on body 3, from the frequency response of the closed loop (the plant
    discretised exactly with the oscillator; the controller's own gains)."""
    scn = load_scenario("scenarios/sinusoid.yaml")
    pb = scn.to_problem()
    lqg = next(c for c in scn.build_controllers() if c.name == "lqg")
    lqg.reset(design_for(pb))
    A, B, D = pb.plant.matrices((3,))
    nx, Ts, w = A.shape[0], pb.Ts, 2 * np.pi * f
    M = np.zeros((nx + 3, nx + 3))
    M[:nx, :nx], M[:nx, nx], M[:nx, nx + 2] = A, 10.0 * D[:, 0], B[:, 0]
    M[nx, nx + 1], M[nx + 1, nx] = w, -w
    E = expm(M * Ts)
    Phi, Gw, Gu = E[:nx, :nx], E[:nx, nx:nx + 2], E[:nx, nx + 2]
    # loop state z_k = [x_k, x̂_{k-1}, u_{k-1}]: pred = A_d x̂ + B_d u, x̂_k = pred + S (x_k − pred)
    n = 2 * nx + 1
    P = np.hstack([np.zeros((nx, nx)), lqg.A, lqg.B])
    X = np.hstack([np.eye(nx), np.zeros((nx, nx + 1))])
    XH = P + lqg.L @ (X - P)
    U = -lqg.K[0] @ XH
    F = np.vstack([Phi @ X + np.outer(Gu, U), XH, U[None, :]])
    G = np.vstack([Gw, np.zeros((nx + 1, 2))])
    Z = np.linalg.solve(np.exp(1j * w * Ts) * np.eye(n) - F, G @ np.array([-1j, 1.0]))
    return np.abs(Z[:nx]), float(abs(Z[2 * nx]))


@pytest.fixture(scope="module")
def lqg_study(tmp_path_factory):
    d = tmp_path_factory.mktemp("spectrum")
    (d / "study.yaml").write_text(textwrap.dedent(f"""\
        kind: spectrum
        base: {__import__('os').path.abspath('scenarios/sinusoid.yaml')}
        controllers: [lqg]
        ratio: []
        frequencies: {{values: [0.25, 2.0, 17.0]}}
        settle: 10.0
        periods: 2
        min_window: 1.0
        figures: [{{file: f1.png, body: 1}}]
        """))
    plan = plan_sweep(load_study(d / "study.yaml"), d / "out")
    res = run_sweep(plan, jobs=1, progress=False)
    return res, d / "out"


def test_lqg_amplitudes_match_the_closed_loop_frequency_response(lqg_study):
    res, out = lqg_study
    assert res.ok
    tidy = pd.read_csv(out / "spectrum.csv")
    for f in (0.25, 2.0, 17.0):
        amp_x, amp_u = _lqg_amplitudes(f)
        rows = tidy[np.isclose(tidy["frequency"], f)]
        for q, off in (("phi", 0), ("dphi", 4)):
            for b in (1, 3):
                got = rows[(rows["quantity"] == q) & (rows["body"] == b)]["amplitude"].item()
                assert got == pytest.approx(amp_x[off + b], rel=1e-3), (f, q, b)
        assert rows[rows["quantity"] == "u"]["amplitude"].item() == pytest.approx(amp_u, rel=1e-3)
    assert (tidy[tidy["quantity"] == "dphi"]["rel_residual"] < 1e-3).all()
    assert (out / "f1.png").is_file() and not (out / "ratio.csv").exists()


def test_the_study_is_resumable(lqg_study):
    res, out = lqg_study
    plan = plan_sweep(res.plan.study, out)
    assert len(plan.to_run()) == 0                           # every frequency is done


def test_ratio_table_divides_the_named_controllers():
    s = pd.DataFrame({"frequency": [1.0, 1.0], "controller": ["lqg", "adaptive"], "status": ["ok", "ok"],
                      "amp_phi0": [4.0, 2.0], "res_phi0": [0.0, 0.0], "amp_u": [1.0, 3.0], "res_u": [0, 0]})
    r = ratio_table(spectrum_table(s), "lqg", "adaptive")
    assert r.set_index("quantity")["ratio"].to_dict() == {"phi": 2.0, "u": pytest.approx(1 / 3)}


def test_spectrum_needs_a_sinusoid_stage(tmp_path):
    from drillctl.errors import SweepError

    (tmp_path / "s.yaml").write_text(textwrap.dedent(f"""\
        kind: spectrum
        base: {__import__('os').path.abspath('scenarios/single_friction.yaml')}
        frequencies: {{values: [1.0]}}
        settle: 1.0
        periods: 1
        """))
    with pytest.raises(SweepError, match="not of kind sinusoid"):
        load_study(tmp_path / "s.yaml")


def test_compiled_path_equals_the_reference_path_with_a_sinusoid():
    from drillctl.sim.simulate import simulate

    scn = load_scenario("scenarios/sinusoid.yaml", ["duration=2.0", "friction.0.stages.0.frequency=7.0"])
    pb = scn.to_problem()
    for name in ("adaptive", "lqg"):
        fast = simulate(pb, next(c for c in scn.build_controllers() if c.name == name))
        ref = simulate(pb, next(c for c in scn.build_controllers() if c.name == name), fast_integrator=False)
        assert np.abs(fast.x - ref.x).max() <= 1e-11 * np.abs(ref.x).max()
        assert fast.Jx[-1] == pytest.approx(ref.Jx[-1], rel=1e-12)
