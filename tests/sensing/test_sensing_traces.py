"""What a sensing run records (issue #40, item 3): the estimate x̂ the controllers acted on, the
true disturbance read off the plant and the measured one, the outputs by name, in the trace, in
traces.h5, in the API's tables and in its figure. Each claim against something the recording did
not produce: the true state (which a noise-free full measurement must give back), the sensors'
noise statistics written out by hand, Algorithm 3 run here on the trace's own y and u."""
from __future__ import annotations

import math
from pathlib import Path

import h5py
import numpy as np
import pytest

from drillctl import api
from drillctl.controllers import LQG
from drillctl.scenario import load_scenario
from drillctl.sim.simulate import simulate

ROOT = Path(__file__).resolve().parents[2]
SCENARIOS = ROOT / "scenarios"
#: Table 1: the bit's inertia I_3 [kg m²]
I_BIT = 1.2114


def problem_and_controllers(name: str, *sets: str, add: list[str] | None = None):
    s = load_scenario(SCENARIOS / name, list(sets), add)
    return s.to_problem(), s.build_controllers()


def test_a_noise_free_full_measurement_gives_back_the_true_state_and_disturbance():
    p, ctrls = problem_and_controllers("single_friction.yaml", "duration=0.25", "sensors.measured=full",
                                       "sensors.disturbance=estimated", add=["lqr"])
    for c in ctrls:
        if isinstance(c, LQG):                   # its own filter weighs y: checked below
            continue
        tr = simulate(p, c)
        assert tr.status == "ok" and tr.x_hat.shape == tr.x.shape == (51, 9)
        scale = np.abs(tr.x).max(axis=0)
        assert np.abs(tr.x_hat - tr.x).max(axis=0).max() <= 1e-12 * scale.max(), c.name    # to rounding
        assert np.abs(tr.f - tr.f_true).max() <= 1e-9                   # (24)-(25) noise-free: N m
        assert np.abs(tr.f_true).max() > 10.0                            # not a comparison of zeros
        assert tr.outputs == ("phi0", "phi1", "phi2", "phi3", "dphi0", "dphi1", "dphi2", "dphi3", "current")


def test_the_lqgs_estimate_is_algorithm_3_on_the_recorded_outputs():
    """x̂ − x_d of the trace is the LQG's x̂ of Algorithm 3, line 2, run here on the trace's y and u
    from x̂_{−1} = 0 (every state measured: the paper's start)."""
    p, ctrls = problem_and_controllers("single_friction.yaml", "duration=0.5", "sensors.measured=full",
                                       "sensors.models={dphi3: {variance: 0.01}}")
    lqg = next(c for c in ctrls if isinstance(c, LQG))
    tr = simulate(p, lqg)
    u_d = p.stages().at(0.0).ref.u_d                                     # one stage: u_d constant
    A, b, L = lqg.A, lqg.B[:, 0], lqg.L
    x_hat, u_prev, rows = np.zeros(9), 0.0, []
    for k in range(len(tr.t)):
        pred = np.zeros(9) if k == 0 else A @ x_hat + b * u_prev
        x_hat = pred + L @ (tr.y[k] - pred)
        u_prev = tr.u[k] - u_d
        rows.append(x_hat)
    x_d = tr.x - tr.eps
    np.testing.assert_allclose(tr.x_hat - x_d, np.array(rows), rtol=0, atol=1e-9)
    assert np.abs(tr.x_hat - tr.x).max() > 1e-4                         # a filter, not the measurement


def test_the_measured_disturbance_differs_from_the_true_one_by_the_sensors_noise():
    """f − f_true = n_g − (I_b / l) n_a by (25): strain-gauge noise of variance v_g [N² m²] and an
    accelerometer's of variance v_a [(m/s²)²] give an error of mean 0 and variance
    v_g + (I_b / l)² v_a; the measured outputs' error y − C ε has the encoder's variance."""
    v_g, v_a, v_phi, radius = 4.0, 0.01, 1e-6, 0.1
    models = (f"{{strain_gauge: {{variance: {v_g}}}, accelerometer: {{variance: {v_a}}}, "
              f"phi0: {{variance: {v_phi}}}}}")
    p, ctrls = problem_and_controllers("single_friction.yaml", "duration=4.0", "sensors.measured=full",
                                       "sensors.disturbance=estimated", f"sensors.radius={radius}",
                                       f"sensors.models={models}", "sensors.seed=3")
    tr = simulate(p, next(c for c in ctrls if c.name == "adaptive"))
    n = len(tr.t)
    e = (tr.f - tr.f_true)[:, 0]
    var = v_g + (I_BIT / radius) ** 2 * v_a                               # 4 + 1.4675 N² m²
    # 5 standard errors: of the mean √(var/n), of a Gaussian's sample variance √(2/n) var
    assert abs(e.mean()) < 5.0 * math.sqrt(var / n)
    assert abs(e.var() - var) < 5.0 * math.sqrt(2.0 / n) * var
    assert abs(np.corrcoef(e[1:], e[:-1])[0, 1]) < 5.0 / math.sqrt(n)    # a new draw every sample
    w = tr.y[:, 0] - tr.eps[:, 0]                                         # phi0's encoder noise [rad]
    assert abs(w.var() - v_phi) < 5.0 * math.sqrt(2.0 / n) * v_phi
    assert np.abs(tr.y[:, 1:] - tr.eps[:, 1:]).max() <= 1e-12 * np.abs(tr.x).max()   # the others perfect


def test_direct_reading_leaves_the_disturbance_true_under_noisy_state_sensors():
    p, ctrls = problem_and_controllers("single_friction.yaml", "duration=0.5", "sensors.measured=full",
                                       "sensors.models={dphi3: {variance: 0.01}}")
    tr = simulate(p, ctrls[0])
    np.testing.assert_array_equal(tr.f, tr.f_true)                       # disturbance: direct


def test_no_sensors_record_no_estimate():
    p, ctrls = problem_and_controllers("single_friction.yaml", "duration=0.1")
    tr = simulate(p, ctrls[0])
    assert tr.x_hat is None and tr.f_true is None and tr.y is None and tr.outputs is None


@pytest.fixture(scope="module")
def sensing_run(tmp_path_factory):
    out = tmp_path_factory.mktemp("sensing") / "run"
    return api.run(SCENARIOS / "surface_only.yaml", ["duration=0.2"], out=out), out


def test_traces_h5_names_the_estimate_the_disturbances_and_the_outputs(sensing_run):
    result, out = sensing_run
    with h5py.File(out / "traces.h5") as h5:
        for name in ("adaptive", "lqg", "lqr"):
            g = h5[name]
            assert g["output"].asstr()[()].tolist() == ["phi0", "dphi0", "current"]
            assert g["y"].attrs["units_per_output"].tolist() == ["rad", "rad/s", "N m"]
            assert [d[0].name.rsplit("/", 1)[-1] for d in g["y"].dims] == ["time", "output"]
            assert g["x_hat"].attrs["units"] == "rad | rad/s | N m"
            assert [d[0].name.rsplit("/", 1)[-1] for d in g["x_hat"].dims] == ["time", "state"]
            assert g["x_hat"].shape == g["x"].shape == (41, 9)
            assert g["f_true"].attrs["units"] == "N m" and g["f_true"].shape == g["f"].shape == (41, 1)
            assert "plant" in g["f_true"].attrs["description"]
            np.testing.assert_array_equal(g["x_hat"][()], result.runs[name].x_hat)
            np.testing.assert_array_equal(g["f_true"][()], result.runs[name].f_true)
            assert not np.array_equal(g["f"][()], g["f_true"][()])       # 10 samples late, noisy


def test_the_api_tables_name_the_sensing_columns(sensing_run):
    result, _ = sensing_run
    tr = result.runs["adaptive"]
    df = result.to_pandas("adaptive")
    for col, unit in (("y_phi0", "rad"), ("y_dphi0", "rad/s"), ("y_current", "N m"), ("x_hat_dphi3", "rad/s"),
                      ("f_true_body3", "N m"), ("f_body3", "N m")):
        assert df.attrs["units"][col] == unit, col
    np.testing.assert_array_equal(df["x_hat_dphi3"], tr.x_hat[:, 7])
    np.testing.assert_array_equal(df["f_true_body3"], tr.f_true[:, 0])
    np.testing.assert_array_equal(df["y_current"], tr.y[:, 2])
    ds = result.to_xarray("adaptive")
    np.testing.assert_array_equal(ds["y"].sel(output="dphi0").values, tr.y[:, 1])
    np.testing.assert_array_equal(ds["x_hat"].sel(state="dphi3").values, tr.x_hat[:, 7])
    assert ds["y"].attrs["units_per_output"] == ["rad", "rad/s", "N m"]


def test_load_traces_reads_the_sensing_datasets_back(sensing_run):
    from drillctl.io.traces import load_traces

    result, out = sensing_run
    back = load_traces(out / "traces.h5")["lqr"]
    assert back.outputs == ("phi0", "dphi0", "current") and "x_hat" not in back.info
    np.testing.assert_array_equal(back.x_hat, result.runs["lqr"].x_hat)


def test_the_sensing_figure_is_drawn_for_a_sensing_run_only(sensing_run, tmp_path, monkeypatch):
    from drillctl.figures import run as figures

    result, _ = sensing_run
    plant = result.scenario.to_problem().plant
    png = figures.plot_one(figures.SENSING_FIGURE, result.runs, plant, tmp_path, "surface only")
    assert png == tmp_path / "sensing.png" and png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    axes = figures.draw_figure("sensing.png", result.runs, plant, "t").axes
    assert [ax.get_ylabel() for ax in axes] == [r"$\varepsilon_{\varphi_0}$ [rad]", r"$\dot\varphi_0$ [rad/s]",
                                                r"$\dot\varphi_{3}$ [rad/s]", r"$T_F^\varepsilon$ [N m]"]
    # the bit-speed panel: each controller's true speed and its estimate, the data of the trace
    lines = {ln.get_label(): ln.get_ydata() for ln in axes[2].get_lines()}
    np.testing.assert_array_equal(lines["lqr: estimate"], result.runs["lqr"].x_hat[:, 7])
    np.testing.assert_array_equal(lines["lqr: true"], result.runs["lqr"].x[:, 7])
    disturbance = {ln.get_label(): ln.get_ydata() for ln in axes[3].get_lines()}
    np.testing.assert_array_equal(disturbance["adaptive: measured"], result.runs["adaptive"].f[:, 0])
    np.testing.assert_array_equal(disturbance["adaptive: true"], result.runs["adaptive"].f_true[:, 0])
    drawn: list[str] = []                       # which figures plot_run draws, without drawing them
    monkeypatch.setattr(figures, "plot_one", lambda name, *a, **k: drawn.append(name) or Path(name))
    figures.plot_run(result.runs, plant, tmp_path, "t")
    assert drawn == [*figures.FIGURES, "sensing.png"]
    drawn.clear()
    p, ctrls = problem_and_controllers("single_friction.yaml", "duration=0.05")
    figures.plot_run({c.name: simulate(p, c) for c in ctrls}, p.plant, tmp_path, "t")
    assert drawn == list(figures.FIGURES)


def test_the_state_feedback_estimate_is_the_kalman_filter_fed_the_recorded_signals(sensing_run):
    """Surface-only: the LQR acts on the base's Kalman estimate; a fresh filter fed the trace's y,
    f and u^ε here gives the x̂ − x_d the trace recorded, sample by sample (not one sample late)."""
    from drillctl.control.estimator import StateEstimator
    from drillctl.sim.simulate import design_for

    result, _ = sensing_run
    p = result.scenario.to_problem()
    tr = result.runs["lqr"]
    est, u_d, rows = StateEstimator(design_for(p)), p.stages().at(0.0).ref.u_d, []
    for k in range(len(tr.t)):
        rows.append(est.update(tr.y[k], tr.f[k]).copy())
        est.applied(tr.u[k] - u_d)
    np.testing.assert_allclose(tr.x_hat - (tr.x - tr.eps), np.array(rows), rtol=0, atol=1e-9)
    assert np.abs(tr.x_hat - tr.x)[:, 7].max() > 0.1                  # the bit's speed is not measured
