"""Rig sensing on the distributed string (issue #36): telemetry in seconds, the estimator's design
model chosen by what the sensors see, and the delay-aware Kalman filter. Each test holds the code
to something independent of it: a closed form, a brute-force filter written out step by step, the
exact response of a linear model."""
from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from drillctl.control.contract import Design
from drillctl.control.estimator import DelayAwareEstimator, Outputs, StateEstimator, kalman_gain
from drillctl.control.reduced import MIN_MARGIN, largest_seen, modal_design, modal_shapes
from drillctl.plant.chain import Plant, discretise
from drillctl.scenario.sensing import LINKS, SensorModelSpec
from drillctl.sensing.sensors import SensorBank, SensorModel, Sensors

ROOT = Path(__file__).resolve().parents[2]
TS = 0.005


# ---- telemetry in seconds --------------------------------------------------------------------
def test_mud_pulse_link_gives_its_period_latency_and_word_in_samples():
    link = LINKS["mud_pulse"]
    m = SensorModelSpec(link="mud_pulse", full_scale=10.0).build(Ts=0.01)
    assert (m.every, m.delay) == (round(link.period / 0.01), round(link.latency / 0.01))
    assert m.resolution == pytest.approx(20.0 / 2 ** link.bits)       # 2 full_scale / 2^bits
    # a setting given wins over the link's
    m = SensorModelSpec(link="mud_pulse", full_scale=10.0, latency=1.0, bits=8).build(Ts=0.01)
    assert (m.every, m.delay, m.resolution) == (400, 100, pytest.approx(20.0 / 256))


def test_a_word_length_needs_its_range_and_excludes_a_resolution():
    with pytest.raises(ValueError, match="full_scale"):
        SensorModelSpec(bits=12)
    with pytest.raises(ValueError, match="not both"):
        SensorModelSpec(bits=12, full_scale=1.0, resolution=0.1)
    with pytest.raises(ValueError, match="not both"):
        SensorModelSpec(period=0.1, every=3)


def test_period_shorter_than_the_sample_and_fractional_samples_are_refused():
    with pytest.raises(ValueError, match="shorter than the sample"):
        SensorModelSpec(period=0.001).samples(TS)
    with pytest.raises(ValueError, match="whole number of samples"):
        SensorModelSpec(latency=0.0123).samples(TS)
    assert SensorModelSpec(period=TS, latency=0.05).samples(TS) == (1, 10)


# ---- the modal truncation ---------------------------------------------------------------------
def _chain(n=3, I=1.0, k=4.0):
    return Plant(inertias=(I,) * n, stiffness=(k,) * (n - 1), damping=(0.0,) * (n - 1), drive_lag=0.01, u_max=1.0)


def test_kept_modes_keep_their_frequencies_and_the_whole_basis_is_the_model():
    # a uniform free chain of 3 equal bodies: ω² = k/I (1, 3) (eigenvalues of [[1,-1,0],[-1,2,-1],[0,-1,1]])
    p = _chain()
    _, w, _ = modal_shapes(p)
    assert w == pytest.approx([0.0, 2.0, 2.0 * np.sqrt(3.0)], abs=1e-6)   # √ of a round-off 0: 1e-8
    md = modal_design(p, (2,), 1, ("phi0", "dphi0", "current"))
    im = np.sort(np.abs(np.linalg.eigvals(md.A).imag))
    assert np.any(np.isclose(im, 2.0, atol=1e-9))                # the kept flexible mode, exactly
    assert np.allclose(md.W @ md.V, np.eye(md.size), atol=1e-12)
    full = modal_design(p, (2,), 2, ("phi0",))                   # every mode: similar to A itself
    A, _, _ = p.matrices((2,))
    assert np.allclose(full.V @ full.A @ full.W, A, atol=1e-9)


def test_a_mode_with_a_node_at_the_measured_body_is_not_seen():
    # measured at the middle body of the symmetric chain: the antisymmetric shape (1, 0, -1) (and the
    # static shape under a bit torque, which is that shape once the rigid rotation is taken out) do not
    # move it, so no truncation is seen; measured at the top every shape moves it
    p = _chain()
    mid = ("phi1", "dphi1")
    C_mid = Sensors(measured=mid).output_matrix(3)
    assert modal_design(p, (2,), 1, mid).margins[1] < 1e-12
    assert largest_seen(p, (2,), mid, C_mid) is None
    top = ("phi0", "dphi0", "current")
    assert largest_seen(p, (2,), top, Sensors(measured=top).output_matrix(3)) == 2


def test_a_slow_telemetry_reading_sees_only_the_modes_below_its_nyquist_frequency():
    # the middle body's angle misses the antisymmetric mode (ω = 2 rad/s); the bit body's speed sees it
    # when read every sample, but not when read so rarely that its Nyquist frequency is below 2 rad/s:
    # then only the rigid rotation and the (quasi-static) static mode are seen
    p = _chain()
    meas = ("phi1", "dphi2")
    C = Sensors(measured=meas).output_matrix(3)
    assert largest_seen(p, (2,), meas, C, {"phi1": 1e3, "dphi2": 1e3}) == 2
    assert largest_seen(p, (2,), meas, C, {"phi1": 1e3, "dphi2": 1.0}) == 0
    slow = Sensors(measured=meas, models={"dphi2": SensorModel(every=400)})
    assert slow.nyquist(0.01)["dphi2"] == pytest.approx(np.pi / 4.0)         # a value every 4 s


def test_the_observer_sees_a_bit_torque_through_the_motion_only():
    from drillctl.control.reduced import disturbance_seen

    p = _chain()                                                   # a torque drive: T_D follows u alone
    torque = Sensors(measured=("current",)).output_matrix(3)
    top = Sensors(measured=("phi0", "dphi0", "current")).output_matrix(3)
    assert not disturbance_seen(p, (2,), torque, None)
    assert disturbance_seen(p, (2,), top, None)
    assert disturbance_seen(p, (2,), top, 1, ("phi0", "dphi0", "current"))


def test_speeds_alone_do_not_see_the_rigid_rotation():
    p = _chain()
    assert modal_design(p, (2,), 0, ("dphi0",)).margins[0] == 0.0
    assert largest_seen(p, (2,), ("dphi0",), Sensors(measured=("dphi0",)).output_matrix(3)) is None
    assert MIN_MARGIN > 0


# ---- the delay-aware filter against a brute-force one ------------------------------------------
def _lab(delays, everys, f_delay=0, measured=("phi0", "dphi0", "current")):
    plant = Plant()
    A, B, D = plant.matrices((3,))
    disc = discretise(A, B, D, TS)
    sensors = Sensors(measured=measured, models={s: SensorModel(variance=1e-4, delay=d, every=e)
                                                 for s, d, e in zip(measured, delays, everys)})
    C = sensors.output_matrix(plant.n_bodies)
    out = Outputs(C=C, names=measured, noise_cov=sensors.noise_cov(plant), process_cov=sensors.process_cov(disc.D_d),
                  prior=np.zeros(9), every=tuple(everys), delay=tuple(delays), f_delay=f_delay, delay_aware=True)
    return Design(disc, np.eye(9), 1e-4, 200.0, plant=plant, outputs=out), sensors


def _linear_run(design, sensors, K=400, seed=3):
    """A noise-free run of the design model itself, its readings through the sensors' delays and
    hold: (true states, readings, inputs u, disturbances f as they arrive, f true)."""
    rng = np.random.default_rng(seed)
    d = design.disc
    x = rng.normal(0.0, 0.1, 9)
    u = rng.normal(0.0, 5.0, K)
    f = rng.normal(0.0, 2.0, (K, 1))
    models = [sensors.model(s) for s in sensors.measured]
    bank = SensorBank([SensorModel(delay=m.delay, every=m.every) for m in models], TS)
    bank.reset(0)
    fbank = SensorBank([SensorModel(delay=design.outputs.f_delay)], TS)
    fbank.reset(0)
    xs, ys, fs = [], [], []
    for k in range(K):
        xs.append(x.copy())
        ys.append(bank.read(k, design.outputs.C @ x))
        fs.append(fbank.read(k, f[k]))
        x = d.A_d @ x + d.B_d[:, 0] * u[k] + d.D_d @ f[k]
    return np.array(xs), np.array(ys), u, np.array(fs), f


def _brute(design, ys, u, fs, f_true):
    """The estimate at every k by re-filtering: a time-varying Kalman filter at s = k − H over
    every reading taken at t_s, then the fast outputs' steady filter from s to k, written out."""
    out, d = design.outputs, design.disc
    A, B, D, C = d.A_d, d.B_d[:, 0], d.D_d, out.C
    every, delay = np.array(out.every), np.array(out.delay)
    H = int(max(delay.max(), out.f_delay))
    Qw, Rw = out.process_cov, out.noise_cov
    _, Sigma = kalman_gain(A, C, Qw, Rw)
    fast = np.flatnonzero((delay == 0) & (every == 1))
    LF = kalman_gain(A, C[fast], Qw, Rw[np.ix_(fast, fast)])[0] if fast.size else np.zeros((9, 0))
    K = len(u)
    lag = []                              # x̂_{s|s}
    z, P = None, Sigma.copy()
    for s in range(K):
        pred = out.prior if s == 0 else A @ z + B * u[s - 1] + D @ f_true[s - 1]
        if s > 0:
            P = A @ P @ A.T + Qw
        rows = [j for j in range(C.shape[0]) if s % every[j] == 0]
        if rows:
            y = np.array([ys[s + delay[j], j] if s + delay[j] < K else np.nan for j in rows])
            Cr = C[rows]
            G = P @ Cr.T @ np.linalg.inv(Cr @ P @ Cr.T + Rw[np.ix_(rows, rows)])
            z = pred + G @ (y - Cr @ pred)
            P = P - G @ Cr @ P
            P = 0.5 * (P + P.T)
        else:
            z = pred
        lag.append(z)
    est = []
    for k in range(K):
        s = k - H
        if s >= 0:
            e, j0 = lag[s], s + 1
        else:
            e = out.prior + LF @ (ys[0, fast] - C[fast] @ out.prior)
            j0 = 1
        for j in range(j0, k + 1):
            pred = A @ e + B * u[j - 1] + D @ fs[j - 1]
            e = pred + LF @ (ys[j, fast] - C[fast] @ pred)
        est.append(e)
    return np.array(est)


@pytest.mark.parametrize("delays, everys, f_delay", [((0, 0, 0), (1, 1, 1), 0), ((0, 7, 0), (1, 4, 1), 0),
                                                     ((0, 0, 0), (1, 1, 1), 10), ((12, 12, 12), (1, 1, 1), 0),
                                                     ((5, 0, 0), (1, 1, 1), 3)])
def test_delay_aware_filter_is_the_refiltering_it_stands_for(delays, everys, f_delay):
    design, sensors = _lab(delays, everys, f_delay)
    xs, ys, u, fs, f = _linear_run(design, sensors, K=60)
    est = DelayAwareEstimator(design)
    got = []
    for k in range(len(u)):
        got.append(est.update(ys[k], fs[k]).copy())
        est.applied(u[k])
    ref = _brute(design, ys, u, fs, f)
    H = max(max(delays), f_delay)
    # the lagged filter's readings must all exist: the last H samples of the brute force peek past the end
    n = len(u) - H
    assert np.allclose(np.array(got)[:n], ref[:n], rtol=1e-9, atol=1e-9)


def test_known_delay_gives_back_the_estimate_a_steady_filter_loses():
    # every reading 12 samples late (60 ms), no noise: the delay-aware estimate converges to the true
    # state; the steady filter, which uses each reading as if it were now, keeps an error
    design, sensors = _lab((12, 12, 12), (1, 1, 1))
    xs, ys, u, fs, f = _linear_run(design, sensors, K=800)
    aware, steady = DelayAwareEstimator(design), StateEstimator(design)
    err_a, err_s = [], []
    for k in range(len(u)):
        err_a.append(np.abs(aware.update(ys[k], fs[k]) - xs[k])[4])      # the bit's speed dphi3
        err_s.append(np.abs(steady.update(ys[k], fs[k]) - xs[k])[4])
        aware.applied(u[k])
        steady.applied(u[k])
    late = slice(600, None)                                              # after 3 s
    assert max(err_a[late]) < 1e-3
    assert max(err_s[late]) > 10 * max(err_a[late])


@pytest.mark.parametrize("aware", [False, True])
def test_observer_recovers_an_unmeasured_constant_bit_torque(aware):
    # disturbance: observer: the filter carries the bit's disturbance as a random-walk state. On a
    # noise-free run of the linear model with a constant disturbance it is never told, from the top
    # drive's angle, speed and current alone, its estimate converges to that disturbance and the
    # bit's speed estimate to the bit's speed
    import dataclasses

    design, sensors = _lab((0, 0, 0), (1, 1, 1))
    design = dataclasses.replace(design, outputs=dataclasses.replace(design.outputs, f_variance=1e-2,
                                                                     delay_aware=aware))
    d = design.disc
    x, f = np.zeros(9), np.array([7.5])                              # [N m], never read by the filter
    rng = np.random.default_rng(1)
    est = DelayAwareEstimator(design) if aware else StateEstimator(design)
    for _ in range(1600):                                            # 8 s
        y = design.outputs.C @ x
        eps_hat, x_now = est.update(y, np.zeros(1)), x
        u = float(rng.normal(0.0, 2.0))
        est.applied(u)
        x = d.A_d @ x + d.B_d[:, 0] * u + d.D_d @ f
    assert est.f_hat == pytest.approx(f, abs=1e-3)
    assert abs(eps_hat[7] - x_now[7]) < 1e-3                         # the bit's speed dphi3 [rad/s]


def test_controllers_act_on_the_observed_disturbance_not_on_the_reading():
    import dataclasses

    from drillctl.control.contract import Controller

    class Record(Controller):
        def _reset_impl(self, design):
            self.seen = []

        def _step_impl(self, eps, f, u_d):
            self.seen.append(f.copy())
            return u_d

    design, _ = _lab((0, 0, 0), (1, 1, 1))
    design = dataclasses.replace(design, outputs=dataclasses.replace(design.outputs, f_variance=1e-2))
    c = Record("r")
    c.reset(design)
    c.step(np.zeros(3), np.array([1e9]), 0.0)          # the plant's value must not reach the law
    assert c.seen[0] == pytest.approx(c._estimator.f_hat)
    assert abs(c.seen[0][0]) < 1.0


# ---- the field string under surface sensing -----------------------------------------------------
def _field(*sets):
    from drillctl.scenario.load import load_scenario

    return load_scenario(ROOT / "scenarios" / "field_well_b.yaml", list(sets))


@pytest.mark.slow
def test_surface_design_model_on_the_field_string_is_observable_and_its_estimate_converges():
    # the bit on bottom with a constant torque (no Stribeck drop) and no side friction (the static band
    # is not the linear model's, and its law is not this test's): a run the linear design model describes
    # up to the modes it leaves out; no noise. The estimate of the bit's speed from the top drive's angle,
    # speed and torque must converge: its largest error in each 5 s window from 5 s on at most 0.7 of the
    # window's before, and below 0.05 rad/s after 20 s (measured: 0.39, 0.16, 0.077, 0.038, 0.020 rad/s
    # over 5-10 ... 25-30 s, halving every 5 s; the residual is the 1.2 Hz mode the truncation leaves out)
    from drillctl.sensing.sensors import unobservable_states
    from drillctl.sim.simulate import design_for, simulate

    sc = _field("sensors.measured=surface", "friction.0.stages.0.T_B=3000.0", "plant.side_friction.mu=0.0",
                "controllers=[{kind: lqr}]")
    problem = sc.to_problem()
    design = design_for(problem)
    md = design.outputs.modal
    assert md is not None and md.flexible == 2 and md.margins.min() >= MIN_MARGIN
    assert not unobservable_states(md.A, design.outputs.C @ md.V, [f"z{i}" for i in range(md.size)])
    trace = simulate(problem, sc.build_controllers()[0])
    assert trace.status == "ok"
    _assert_converges(trace, problem.plant.n_bodies)


def _assert_converges(trace, n):
    """The bit-speed estimate's error shrinks window by window (5 s each, from 5 s) and ends small."""
    err = np.abs(trace.x_hat[:, 2 * n - 1] - trace.x[:, 2 * n - 1])
    peaks = [err[(trace.t >= t0) & (trace.t < t0 + 5.0)].max() for t0 in (5.0, 10.0, 15.0, 20.0, 25.0)]
    assert all(b < 0.7 * a for a, b in zip(peaks, peaks[1:])), peaks
    assert err[trace.t >= 20.0].max() < 0.05, peaks


@pytest.mark.slow
def test_surface_observer_on_the_field_string_estimates_bit_speed_without_the_bit_torque():
    # as above, but the bit's disturbance is not given to anyone: the filter estimates it
    # (disturbance: observer); measured 0.61, 0.17, 0.065, 0.027, 0.012 rad/s over 5-10 ... 25-30 s
    from drillctl.sim.simulate import simulate

    sc = _field("sensors.measured=surface", "sensors.disturbance=observer", "friction.0.stages.0.T_B=3000.0",
                "plant.side_friction.mu=0.0", "controllers=[{kind: lqr}]")
    problem = sc.to_problem()
    trace = simulate(problem, sc.build_controllers()[0])
    assert trace.status == "ok"
    _assert_converges(trace, problem.plant.n_bodies)


@pytest.mark.slow
@pytest.mark.parametrize("measured", ["surface", "surface_downhole"])
def test_field_well_b_runs_every_controller_from_rig_sensing(measured, tmp_path):
    r = subprocess.run([sys.executable, "-m", "drillctl", "run", str(ROOT / "scenarios" / "field_well_b.yaml"),
                        "--set", f"sensors.measured={measured}", "--set", "duration=5.0", "--out", str(tmp_path),
                        "--no-progress", "--no-plots"], capture_output=True, text=True, timeout=600)
    assert r.returncode == 0, r.stderr
    for name in ("adaptive", "lqg", "lqr", "pi_speed", "torque_feedback"):
        assert name in r.stdout


@pytest.mark.slow
def test_the_field_league_under_rig_sensing_runs(tmp_path):
    # the infrastructure of the rig-sensing league: every built-in and string-tuned controller on the
    # surface-only field case (cut to 5 s), through `drillctl league`, each run ending ok
    short = tmp_path / "field_surface_short.yaml"
    short.write_text(f"name: field_surface_short\nbase: {ROOT / 'scenarios' / 'field_surface.yaml'}\nduration: 5.0\n")
    r = subprocess.run([sys.executable, "-m", "drillctl", "league", str(short), "--out", str(tmp_path / "out")],
                       capture_output=True, text=True, timeout=900)
    assert r.returncode == 0, r.stdout + r.stderr
    table = (tmp_path / "out" / "league.csv").read_text()
    for name in ("adaptive", "lqg", "lqr", "open_loop", "pi_speed", "torque_feedback", "soft_speed", "soft_torque",
                 "z_torque"):
        assert name in table
