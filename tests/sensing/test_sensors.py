"""Sensors and output feedback (issue #25), each claim against something the code under test did
not produce: the direct reading of the disturbance, the module's formulas written out by hand or
in a tiny loop here, statistics of the noise, python-control's dlqe/dlqr, and the runs without a
``sensors:`` section."""
from __future__ import annotations

import csv
import functools
import math
from pathlib import Path

import numpy as np
import pytest
from typer.testing import CliRunner

from drillctl.cli import app
from drillctl.control.estimator import StateEstimator, kalman_gain
from drillctl.controllers import LQG, OpenLoop
from drillctl.plant.chain import Plant
from drillctl.scenario import load_scenario
from drillctl.sensing.sensors import SensorBank, SensorModel, Sensors
from drillctl.sim.simulate import ClosedLoop, NoiseSpec, design_for, simulate

ROOT = Path(__file__).resolve().parents[2]
SCENARIOS = ROOT / "scenarios"
runner = CliRunner()
TS = 0.005
#: Table 1: the bit's inertia I_3 [kg m²], the motor constant K_e [N m/A]
I_BIT, K_E = 1.2114, 4.9
SIGNALS = ["phi0", "phi1", "phi2", "phi3", "dphi0", "dphi1", "dphi2", "dphi3", "current"]


def scenario(name: str, *sets: str, add: list[str] | None = None):
    return load_scenario(SCENARIOS / name, list(sets), add)


def rel(a, b) -> float:
    return float(np.abs(np.asarray(a) - np.asarray(b)).max() / np.abs(np.asarray(b)).max())


def drive(problem, voltage):
    """Run ``problem``'s ClosedLoop with u_k = voltage(obs_k); every observation's f, y, true
    state, error and the friction modes after each sample."""
    loop = ClosedLoop(problem)
    obs = loop.reset()
    rows = [(obs.f, obs.y, obs.x, obs.eps, loop.modes)]
    while not loop.done:
        obs = loop.advance(voltage(obs))
        rows.append((obs.f, obs.y, obs.x, obs.eps, loop.modes))
    assert loop.status == "ok" and obs.k == problem.n_samples
    f, y, x, eps, modes = zip(*rows)
    return (np.array(f), None if y[0] is None else np.array(y), np.array(x), np.array(eps), np.array(modes))


def wobble(obs) -> float:
    """The same voltage history for both runs compared: u_d plus a slow swing [V]."""
    return obs.u_d + 40.0 * math.sin(7.0 * obs.t)


# --- 1. (24)-(25) noise-free give the direct disturbance -------------------------------------------

@pytest.mark.parametrize("name, sets", [
    ("step_friction.yaml", ["duration=2.0"]),                          # stage switch at 1 s
    ("single_friction.yaml", ["duration=2.0"]),                        # sticks at the start
    ("two_frictions.yaml", ["duration=2.0"]),                          # bodies 3 and 2 (interior)
    ("sinusoid.yaml", ["duration=2.0"]),                               # a torque of time only
    ("friction_noise_g200.yaml", ["duration=2.0"]),                    # friction noise on
    ("single_friction.yaml", ["duration=1.0", "plant.kind=refined_chain", "plant.elements=5"]),
])
def test_noise_free_24_25_sensors_give_the_direct_disturbance(name, sets):
    direct = scenario(name, *sets).to_problem()
    est = scenario(name, *sets, "sensors.disturbance=estimated").to_problem()
    assert direct.sensors is None and est.sensors.disturbance == "estimated"
    f_d, _, x_d, _, modes = drive(direct, wobble)
    f_e, _, x_e, _, modes_e = drive(est, wobble)
    np.testing.assert_array_equal(x_e, x_d)                             # the same plant path
    np.testing.assert_array_equal(modes_e, modes)
    assert f_e.shape == f_d.shape == (direct.n_samples + 1, len(direct.frictions))
    assert np.abs(f_e - f_d).max() <= 1e-9                              # N m, every sample
    assert np.abs(f_d).max() > 1.0                                      # not a comparison of zeros
    if name == "sinusoid.yaml":
        return
    assert (modes == 0).any() and (modes != 0).any()                    # sticking and slipping samples
    assert (modes[1:] != modes[:-1]).any()                              # and switches between them
    assert (modes[0] == 0).all()                                        # stuck at the start
    if name == "step_friction.yaml":
        assert direct.frictions[0].t_starts == (0.0, 1.0) and direct.duration > 1.0   # a stage switch
        k = round(1.0 / TS)
        assert np.abs(f_e[k - 5:k + 5] - f_d[k - 5:k + 5]).max() <= 1e-9
    if name == "two_frictions.yaml":
        assert [fr.body for fr in direct.frictions] == [3, 2]
        assert (modes[:, 1] == 0).any() and (modes[:, 1] != 0).any()    # the interior body too


@pytest.mark.parametrize("model, radius, shift", [
    ("{strain_gauge: {bias: 2.0}}", 0.1, 2.0),                          # f = T_B − I a / l − T_F(ω_d)
    ("{accelerometer: {bias: 0.5}}", 0.1, -I_BIT * 0.5 / 0.1),          # a bias b in a: −I_3 b / l
    ("{accelerometer: {bias: 0.5}}", 0.25, -I_BIT * 0.5 / 0.25),
])
def test_a_biased_pair_sensor_shifts_the_disturbance_by_25(model, radius, shift):
    """(25) written out: a strain gauge reading T_B + b gives f + b; an accelerometer reading
    a + b gives f − I_3 b / l (l = sensors.radius)."""
    sets = ["duration=0.5"]
    f_d, *_ = drive(scenario("single_friction.yaml", *sets).to_problem(), wobble)
    f_e, *_ = drive(scenario("single_friction.yaml", *sets, "sensors.disturbance=estimated",
                             f"sensors.radius={radius}", f"sensors.models={model}").to_problem(), wobble)
    assert np.abs(f_e - f_d - shift).max() <= 1e-9


# --- 2. the sensor bank against the module's formulas ----------------------------------------------

def read_all(models, inputs, seed=0) -> np.ndarray:
    bank = SensorBank(models, TS)
    bank.reset(seed)
    return np.array([bank.read(k, np.atleast_1d(np.asarray(s, dtype=float))).copy() for k, s in enumerate(inputs)])


def reference_chain(m: SensorModel, s: list[float]) -> list[float]:
    """The module docstring's steps 1, 2, 4, 5, 6 (no noise), one sample at a time."""
    alpha = 1.0 - math.exp(-2.0 * math.pi * m.cutoff * TS)
    out, produced, lp, held = [], [], None, None
    for k, sk in enumerate(s):
        lp = sk if k == 0 else lp + alpha * (sk - lp)
        v = lp + m.bias
        if m.resolution:
            v = round(v / m.resolution) * m.resolution
        if k % m.every == 0:
            held = v
        produced.append(held)
        out.append(produced[k - m.delay] if k >= m.delay else produced[0])
    return out


def test_low_pass_is_the_first_order_step_response():
    fc = 20.0
    alpha = 1.0 - math.exp(-2.0 * math.pi * fc * TS)                   # 0.46651...
    assert alpha == pytest.approx(0.466512, abs=1e-6)
    s = [3.0] + [1.0] * 12                                               # started at s_0, then a step to 1
    got = read_all([SensorModel(cutoff=fc)], s)[:, 0]
    want = [1.0 + 2.0 * (1.0 - alpha) ** k for k in range(13)]           # y_k = 1 + 2 (1 − α)^k
    np.testing.assert_allclose(got, want, rtol=0, atol=1e-12)
    assert got[0] == 3.0


def test_quantisation_rounds_to_the_resolution():
    s = [0.1, 0.13, 0.37, -0.38, 1.0, 0.6, -0.12]
    got = read_all([SensorModel(resolution=0.25)], s)[:, 0]
    np.testing.assert_allclose(got, [0.0, 0.25, 0.25, -0.5, 1.0, 0.5, 0.0], rtol=0, atol=1e-15)


def test_bias_is_added():
    got = read_all([SensorModel(bias=-0.75)], [10.0 * k for k in range(5)])[:, 0]
    np.testing.assert_array_equal(got, [-0.75, 9.25, 19.25, 29.25, 39.25])


def test_delay_hands_on_the_value_of_d_samples_before():
    got = read_all([SensorModel(delay=3)], [10.0 * k + 5.0 for k in range(8)])[:, 0]
    np.testing.assert_array_equal(got, [5.0, 5.0, 5.0, 5.0, 15.0, 25.0, 35.0, 45.0])


def test_channels_with_different_delays_in_one_bank():
    got = read_all([SensorModel(), SensorModel(delay=2), SensorModel(delay=5)],
                   [[10.0 * k, 10.0 * k, 10.0 * k] for k in range(8)])
    np.testing.assert_array_equal(got[:, 0], [0, 10, 20, 30, 40, 50, 60, 70])
    np.testing.assert_array_equal(got[:, 1], [0, 0, 0, 10, 20, 30, 40, 50])
    np.testing.assert_array_equal(got[:, 2], [0, 0, 0, 0, 0, 0, 10, 20])


def test_slower_update_holds_between_updates():
    got = read_all([SensorModel(every=3)], [10.0 * k for k in range(9)])[:, 0]
    np.testing.assert_array_equal(got, [0, 0, 0, 30, 30, 30, 60, 60, 60])
    # a slower update, then a delay: the held value of t_{k−1}
    got = read_all([SensorModel(every=2, delay=1)], [10.0 * k for k in range(6)])[:, 0]
    np.testing.assert_array_equal(got, [0, 0, 0, 20, 20, 40])


def test_the_whole_chain_against_a_loop_of_the_docstring():
    m = SensorModel(cutoff=15.0, bias=0.3, resolution=0.05, every=3, delay=4)
    s = [2.0 * math.sin(0.07 * k) + 0.01 * k for k in range(60)]
    got = read_all([m], s)[:, 0]
    np.testing.assert_allclose(got, reference_chain(m, s), rtol=0, atol=1e-12)


def test_the_bias_is_added_before_the_quantisation():
    # bias first: round((s + 0.1)/0.25)·0.25 (0.2 -> 0.25, 0.4 -> 0.5, -0.1 -> 0); after: 0.1, 0.6, -0.15
    got = read_all([SensorModel(bias=0.1, resolution=0.25)], [0.1, 0.3, -0.2])[:, 0]
    assert got.tolist() == [0.25, 0.5, 0.0]


def test_the_noise_comes_after_the_low_pass_and_before_the_quantisation():
    """A constant 0.1 with gaussian noise of sd 0.2, a 2 Hz low-pass and a resolution of 0.5:
    every reading is on the grid, and it is 0.5 when 0.1 + n > 0.25, with probability
    1 − Φ(0.75) = 0.2266, and −0.5 when n < −0.35, Φ(−1.75) = 0.0401 (the noise unfiltered;
    through the low-pass its sd would be 0.2 √(α/(2 − α)) = 0.035 and every reading 0)."""
    n, q, sd = 4000, 0.5, 0.2
    got = read_all([SensorModel(variance=sd * sd, resolution=q, cutoff=2.0)], [0.1] * n, seed=5)[:, 0]
    assert np.array_equal(got, np.round(got / q) * q)
    def phi(z: float) -> float:                                          # the standard normal's cdf
        return 0.5 * math.erfc(-z / math.sqrt(2.0))

    for value, p in ((0.5, 1 - phi(0.15 / sd)), (-0.5, phi(-0.35 / sd))):
        assert abs(np.mean(got == value) - p) < 5 * math.sqrt(p * (1 - p) / n), value


def test_every_angle_and_speed_without_the_current_is_not_the_full_state():
    eight = Sensors(measured=tuple(SIGNALS[:-1]))
    assert not eight.full_state(4) and eight.output_feedback(4)             # 8 outputs, 9 states: estimated
    assert eight.output_matrix(4).shape == (8, 9)
    every = Sensors(measured=tuple(SIGNALS))
    assert every.full_state(4) and not every.output_feedback(4)
    assert every.measured_index(4).tolist() == list(range(9))
    assert Sensors(measured=tuple(SIGNALS), filter="kalman").output_feedback(4)


def test_the_current_sensors_variance_is_in_state_units():
    """The current's noise [A²] on T_D = K_e i is K_e² times it [N² m²]; a perfect sensor gets
    the floor, and quantisation adds q²/12."""
    sensors = Sensors(measured=("phi0", "dphi0", "current"),
                      models={"current": SensorModel(variance=0.01), "dphi0": SensorModel(resolution=0.3)})
    np.testing.assert_allclose(np.diag(sensors.noise_cov(Plant())), [1e-12, 0.09 / 12, 0.01 * K_E ** 2],
                               rtol=1e-12, atol=0)


N_DRAWS = 20000


@pytest.mark.parametrize("distribution, kurtosis", [("uniform", 1.8), ("gaussian", 3.0)])
def test_noise_mean_and_variance_within_their_bounds(distribution, kurtosis):
    var, level = 0.04, 7.0
    got = read_all([SensorModel(variance=var, distribution=distribution)], [level] * N_DRAWS, seed=11)[:, 0]
    e = got - level
    # 5 standard errors: of the mean √(var/n), of the sample variance √((κ − 1)/n) var
    assert abs(e.mean()) < 5.0 * math.sqrt(var / N_DRAWS)
    assert abs(e.var() - var) < 5.0 * math.sqrt((kurtosis - 1.0) / N_DRAWS) * var
    if distribution == "uniform":                                        # on ±√(3 var), nowhere else
        assert np.abs(e).max() <= math.sqrt(3.0 * var)
        assert np.abs(e).max() > 0.99 * math.sqrt(3.0 * var)
    else:
        assert np.abs(e).max() > 3.5 * math.sqrt(var)                   # tails a uniform has not
    # a new draw every sample: neighbours uncorrelated
    assert abs(np.corrcoef(e[1:], e[:-1])[0, 1]) < 5.0 / math.sqrt(N_DRAWS)


def test_the_same_seed_gives_the_same_readings():
    models = [SensorModel(variance=1.0), SensorModel(variance=2.0, distribution="uniform", resolution=0.1)]
    s = [[0.0, 1.0]] * 50
    a, b, c = read_all(models, s, seed=3), read_all(models, s, seed=3), read_all(models, s, seed=4)
    np.testing.assert_array_equal(a, b)
    assert not np.array_equal(a, c)


def test_sensor_noise_is_independent_of_the_friction_noise():
    """friction_noise_g200 run open loop: the sensors' seed changes the readings, not the plant
    (the friction noise draws, Trace.x and Trace.f read direct) — the same as with no sensors."""
    sets = ["duration=1.0", "sensors.models={dphi0: {variance: 0.01}, phi3: {variance: 1.0e-4}}"]
    traces = [simulate(scenario("friction_noise_g200.yaml", *s).to_problem(), OpenLoop("ol"))
              for s in (["duration=1.0"], [*sets, "sensors.seed=1"], [*sets, "sensors.seed=2"])]
    bare, one, two = traces
    assert bare.y is None and np.abs(np.diff(bare.f[:, 0])).max() > 5.0   # the friction noise is on
    for t in (one, two):
        np.testing.assert_array_equal(t.x, bare.x)
        np.testing.assert_array_equal(t.f, bare.f)
        np.testing.assert_array_equal(t.u, bare.u)
    noisy = [SIGNALS.index("phi3"), SIGNALS.index("dphi0")]
    assert not np.array_equal(one.y[:, noisy[0]], two.y[:, noisy[0]])
    assert not np.array_equal(one.y[:, noisy[1]], two.y[:, noisy[1]])
    quiet = [i for i in range(9) if i not in noisy]
    np.testing.assert_array_equal(one.y[:, quiet], bare.eps[:, quiet])  # the perfect sensors read ε
    # the noise is the configured size: 0.1 rad/s rms on dphi0
    err = one.y[:, SIGNALS.index("dphi0")] - bare.eps[:, SIGNALS.index("dphi0")]
    assert 0.07 < err.std() < 0.13


def test_equal_seeds_do_not_make_the_sensor_noise_a_copy_of_the_friction_noise():
    """Independent continuous draws never coincide; with noise.seed = sensors.seed = 7 every
    normalised uniform sensor draw is one of the friction noise's draws."""
    sets = ["duration=0.5", "noise.seed=7"]
    bare = simulate(scenario("friction_noise_g200.yaml", *sets).to_problem(), OpenLoop("ol"))
    noisy = simulate(scenario("friction_noise_g200.yaml", *sets, "sensors.seed=7",
                              "sensors.models={dphi0: {variance: 3.0, distribution: uniform}}").to_problem(),
                     OpenLoop("ol"))
    np.testing.assert_array_equal(noisy.x, bare.x)
    sensor = (noisy.y[:-1, 4] - bare.eps[:-1, 4]) / 3.0                 # on ±1: ±√(3 · 3) / 3
    # the friction noise of the run (variance 200, uniform on ±√600), normalised to ±1
    fric = np.random.default_rng(7).uniform(-1.0, 1.0, size=4 * len(sensor))
    np.testing.assert_allclose(NoiseSpec(200.0, "uniform", 7).draw(np.random.default_rng(7), 3) / math.sqrt(600.0),
                               fric[:3], rtol=1e-12)
    common = np.isin(np.round(sensor, 9), np.round(fric, 9))
    assert common.sum() == 0, f"{common.sum()} of {len(sensor)} sensor draws are friction noise draws"


def test_the_current_sensor_works_in_amperes():
    """A current sensor of resolution 0.5 A reads T_D / K_e rounded to 0.5 A: T_D to 2.45 N m;
    a variance of 0.01 A² is (0.1 K_e)² in T_D."""
    p = scenario("single_friction.yaml", "duration=0.5", "sensors.measured=[phi0, current]",
                 "sensors.models={current: {resolution: 0.5}}").to_problem()
    _, y, x, eps, _ = drive(p, wobble)
    reading = y[:, 1] + (x - eps)[:, 8]                                  # y = reading − x_d
    want = np.round(x[:, 8] / K_E / 0.5) * 0.5 * K_E
    assert np.abs(reading - want).max() < 1e-9
    assert len(np.unique(np.round(reading / (0.5 * K_E), 6))) > 3
    p = scenario("single_friction.yaml", "duration=2.0", "sensors.models={current: {variance: 0.01}}").to_problem()
    _, y, x, eps, _ = drive(p, wobble)
    err = y[:, 8] - eps[:, 8]
    assert abs(err.std() - 0.1 * K_E) < 5.0 * 0.1 * K_E * math.sqrt(2.0 / len(err))


# --- 3. the Kalman estimator with every state measured and vanishing noise -------------------------

TINY = "{" + ", ".join(f"{s}: {{variance: 1.0e-14}}" for s in SIGNALS) + "}"


@functools.lru_cache(maxsize=None)
def jx_of(*sets: str) -> dict[str, float]:
    s = scenario("single_friction.yaml", "duration=2.0", *sets, add=["lqr"])
    p = s.to_problem()
    return {c.name: float(simulate(p, c).Jx[-1]) for c in s.build_controllers()}


def test_the_estimator_on_every_state_with_vanishing_noise_gives_the_full_state_numbers():
    p = scenario("single_friction.yaml", "duration=2.0", "sensors.filter=kalman", f"sensors.models={TINY}").to_problem()
    out = design_for(p).outputs
    assert out is not None and out.C.shape == (9, 9)                    # the estimator does run
    np.testing.assert_array_equal(out.noise_cov, 1e-12 * np.eye(9))    # 1e-14 (× K_e²) floored to 1e-12
    full, est = jx_of(), jx_of("sensors.filter=kalman", f"sensors.models={TINY}")
    for name in ("adaptive", "lqr"):                                    # state feedback through ε̂
        assert full[name] > 10.0
        assert abs(est[name] - full[name]) <= 1e-6 * full[name], name
    # the LQG is its own output-feedback law (W, V of (43) whatever the sensors say); with outputs
    # its first prediction is the at-rest prior −x_d(0) instead of the paper's x̂_{−1} = 0, which
    # moves Jx(2 s) by ~7e-4 relative (90.073 against 90.008): it is checked against a reference
    # loop below instead


def reference_lqg_jx(problem, start_at_prior: bool) -> float:
    """Algorithm 3 written out with python-control's gains (filter form from dlqe's Σ), C = I,
    driving the problem's ClosedLoop on ε; the first prediction 0 or the at-rest ε_0."""
    control = pytest.importorskip("control")
    d = design_for(problem).disc
    A, B = d.A_d, d.B_d
    K = control.dlqr(A, B, problem.Q, np.array([[problem.R]]))[0][0]
    _, Sigma, _ = control.dlqe(A, np.eye(9), np.eye(9), 5.5 * np.eye(9), 1.0 * np.eye(9))   # printed
    L = Sigma @ np.linalg.inv(Sigma + np.eye(9))
    loop = ClosedLoop(problem)
    obs = loop.reset()
    x_hat, u_prev = None, 0.0
    while not loop.done:
        eps = obs.measured
        if x_hat is None:
            pred = obs.eps.copy() if start_at_prior else np.zeros(9)    # at rest: ε_0 = −x_d(0)
        else:
            pred = A @ x_hat + B[:, 0] * u_prev
        x_hat = pred + L @ (eps - pred)
        u = min(max(obs.u_d - float(K @ x_hat), -200.0), 200.0)
        u_prev = u - obs.u_d
        obs = loop.advance(u)
    return loop.Jx


def test_the_lqg_with_every_state_measured_is_algorithm_3_started_at_0():
    """Algorithm 3 written out reproduces the LQG without sensors, and with filter: kalman on
    every state (nearly noise-free sensors) too: with C = I the LQG keeps the paper's start
    x̂_{−1} = 0 (the at-rest prior is for a measured subset only); the at-rest start would differ."""
    full, est = jx_of(), jx_of("sensors.filter=kalman", f"sensors.models={TINY}")
    bare = scenario("single_friction.yaml", "duration=2.0").to_problem()
    assert abs(reference_lqg_jx(bare, False) - full["lqg"]) <= 1e-8 * full["lqg"]
    with_outputs = scenario("single_friction.yaml", "duration=2.0", "sensors.filter=kalman").to_problem()
    assert abs(reference_lqg_jx(with_outputs, False) - est["lqg"]) <= 1e-6 * est["lqg"]
    assert abs(reference_lqg_jx(with_outputs, True) - est["lqg"]) > 1e-5 * est["lqg"]


# --- 4. the estimator gain against python-control ---------------------------------------------------

SURFACE = ["sensors.measured=[phi0, dphi0, current]",
           "sensors.models={phi0: {resolution: 1.0e-3}, dphi0: {variance: 1.0e-4, cutoff: 100.0}, "
           "current: {variance: 9.0e-4, resolution: 0.01}}",
           "sensors.disturbance_variance=2.0", "sensors.state_variance=1.0e-5"]


def test_the_estimator_gain_is_dlqe_in_filter_form():
    control = pytest.importorskip("control")
    p = scenario("single_friction.yaml", "duration=1.0", *SURFACE).to_problem()
    design = design_for(p)
    A, B, D = design.disc.A_d, design.disc.B_d, design.disc.D_d
    C = np.eye(9)[[0, 4, 8]]
    # the model's covariances written out from the module's rules: R_w in state units (the
    # current's A² times K_e²; a resolution adds q²/12), Q_w = var_f D_d D_dᵀ + var_x I
    Rw = np.diag([1e-6 / 12.0, 1e-4, (9e-4 + 1e-4 / 12.0) * K_E ** 2])
    Qw = 2.0 * D @ D.T + 1e-5 * np.eye(9)
    out = design.outputs
    np.testing.assert_array_equal(out.C, C)
    np.testing.assert_allclose(out.noise_cov, Rw, rtol=1e-12, atol=0)
    np.testing.assert_allclose(out.process_cov, Qw, rtol=1e-12, atol=1e-30)
    L_p, P, _ = control.dlqe(A, np.eye(9), C, Qw, Rw)                  # predictor form
    est = StateEstimator(design)
    assert est.L.shape == (9, 3)
    assert rel(A @ est.L, L_p) < 1e-8
    assert rel(est.Sigma, P) < 1e-8
    L, S = kalman_gain(A, C, Qw, Rw)
    assert rel(A @ L, L_p) < 1e-8
    # the recursion: filter form ε̂_k = p_k + L (y_k − C p_k) against the predictor form
    # x⁻_{k+1} = A x⁻_k + B u_k + D f_k + L_p (y_k − C x⁻_k), x⁻_0 the prior
    rng = np.random.default_rng(5)
    x_minus = out.prior.copy()
    for _ in range(30):
        y, f, u = rng.normal(size=3), rng.normal(size=1) * 50.0, float(rng.normal() * 20.0)
        eps_hat = est.update(y, f)
        np.testing.assert_allclose(eps_hat, x_minus + est.L @ (y - C @ x_minus), rtol=0, atol=1e-9)
        est.applied(u)
        x_next = A @ x_minus + B[:, 0] * u + D @ f + L_p @ (y - C @ x_minus)
        np.testing.assert_allclose(A @ eps_hat + B[:, 0] * u + D @ f, x_next, rtol=1e-9, atol=1e-9)
        x_minus = x_next


@pytest.mark.parametrize("reading", ["printed", "textbook"])
def test_the_lqg_gain_with_a_measured_set_is_dlqe(reading):
    control = pytest.importorskip("control")
    p = scenario("single_friction.yaml", "duration=1.0", *SURFACE).to_problem()
    design = design_for(p)
    A, D = design.disc.A_d, design.disc.D_d
    c = LQG("lqg", V=1.0, W=5.5, reading=reading)
    c.reset(design)
    C = np.eye(9)[[0, 4, 8]]
    np.testing.assert_array_equal(c.C, C)
    assert c.L.shape == (9, 3)
    if reading == "printed":
        L_p, _, _ = control.dlqe(A, np.eye(9), C, 5.5 * np.eye(9), 1.0 * np.eye(3))
    else:
        L_p, _, _ = control.dlqe(A, D, C, 1.0 * np.eye(1), 5.5 * np.eye(3))
    assert rel(A @ c.L, L_p) < 1e-8


# --- 5. refusals -------------------------------------------------------------------------------------

def validate(name: str, *sets: str):
    args = ["validate", str(SCENARIOS / name)]
    for s in sets:
        args += ["--set", s]
    return runner.invoke(app, args)


def test_an_unobservable_measured_set_is_refused_naming_the_hidden_states():
    res = validate("surface_only.yaml", "sensors.measured=[dphi0,dphi3]", "sensors.models={}")
    assert res.exit_code == 2, res.output
    assert "sensors.measured" in res.output
    assert "phi0, phi1, phi2, phi3" in res.output and "Traceback" not in res.output
    # an angle makes them seen
    res = validate("surface_only.yaml", "sensors.measured=[phi3,dphi3]", "sensors.models={}")
    assert res.exit_code == 0, res.output


@pytest.mark.parametrize("name, sets, path, what", [
    ("surface_only.yaml", ["sensors.models.dphi0.variance=-1.0"], "sensors.models.dphi0.variance", "0"),
    ("surface_only.yaml", ["sensors.models.accelerometer.delay=1600"], "sensors.models.accelerometer.delay",
     "1600 samples"),                                                   # 8 s / 5 ms = 1600 samples
    ("surface_only.yaml", ["sensors.models.phi0.every=1600"], "sensors.models.phi0.every", "1600"),
    ("surface_only.yaml", ["sensors.radius=0"], "sensors.radius", "greater than 0"),
    ("surface_only.yaml", ["sensors.radius=-0.1"], "sensors.radius", "greater than 0"),
    ("surface_only.yaml", ["sensors.measured=[phi0, dphi0, curent]", "sensors.models={}"], "sensors.measured.2",
     "did you mean 'current'"),
    ("surface_only.yaml", ["sensors.models.strain_guage.variance=1.0"], "sensors.models.strain_guage",
     "did you mean 'strain_gauge'"),
    ("single_friction.yaml", ["sensors.models.accelerometer.variance=1.0"], "sensors.models.accelerometer",
     "disturbance: estimated"),
    ("surface_only.yaml", ["friction.0.body=0"], "sensors.disturbance", "body 0"),
])
def test_bad_sensor_settings_are_refused_with_their_key_path(name, sets, path, what):
    res = validate(name, *sets)
    assert res.exit_code == 2, res.output
    assert path in res.output and what in res.output, res.output
    assert "Traceback" not in res.output


def test_a_delay_just_shorter_than_the_run_is_accepted():
    assert validate("surface_only.yaml", "sensors.models.accelerometer.delay=1599").exit_code == 0


def test_a_model_for_an_unmeasured_signal_is_named():
    """A model of a state signal that is not measured is valid (a sweep may switch the measured
    set, as sensing_surface.yaml does) but reported as a warning naming its key path; a model of
    a signal the chain does not have is refused."""
    res = validate("surface_only.yaml", "sensors.measured=[phi0, dphi0, current]", "sensors.models.dphi3.variance=1.0")
    assert res.exit_code == 0 and "sensors.models.dphi3" in res.output and "not used" in res.output, res.output
    res = validate("surface_only.yaml", "sensors.models.dphi7.variance=1.0")
    assert res.exit_code == 2 and "sensors.models.dphi7" in res.output, res.output


# --- 6. without sensors: nothing changes --------------------------------------------------------------

def test_no_sensors_section_is_bit_identical_to_perfect_full_measurement():
    bare = scenario("single_friction.yaml", "duration=2.0")
    full = scenario("single_friction.yaml", "duration=2.0", "sensors.filter=auto")
    pb, pf = bare.to_problem(), full.to_problem()
    assert pb.sensors is None and pf.sensors is not None and len(pf.sensors.measured) == 9
    for cb, cf in zip(bare.build_controllers(), full.build_controllers()):
        assert cb.name == cf.name and cb.name in ("adaptive", "lqg")
        tb, tf = simulate(pb, cb), simulate(pf, cf)
        for key in ("x", "u", "Jx", "Eu", "f", "eps"):
            assert np.array_equal(getattr(tb, key), getattr(tf, key)), (cb.name, key)
        assert tb.y is None and np.array_equal(tf.y, tb.eps)
        assert tb.Jx[-1] > 10.0


# --- 7. surface_only end to end -------------------------------------------------------------------------

def summary_rows(path: Path) -> list[dict[str, str]]:
    """summary.csv as text, the timing columns (controller time per step) left out."""
    with open(path, newline="") as fh:
        rows = list(csv.DictReader(fh))
    return [{k: v for k, v in r.items() if not k.endswith("_us") and "wall" not in k} for r in rows]


def test_surface_only_runs_end_to_end_and_reproducibly(tmp_path):
    rows = []
    for j in range(2):
        out = tmp_path / f"run{j}"
        res = runner.invoke(app, ["run", str(SCENARIOS / "surface_only.yaml"), "--out", str(out),
                                  "--no-progress", "--no-plots"])
        assert res.exit_code == 0, res.output
        rows.append(summary_rows(out / "summary.csv"))
    assert [r["controller"] for r in rows[0]] == ["adaptive", "lqg", "lqr"]
    assert all(r["status"] == "ok" for r in rows[0])
    assert all(math.isfinite(float(r["Jx"])) and float(r["Jx"]) > 10.0 for r in rows[0])
    assert rows[0] == rows[1]                                           # the same text, byte for byte


# --- found by a stranger's campaign -----------------------------------------------------------------

def test_one_channels_noise_does_not_move_another_channels():
    """Each noisy channel has a stream of its own: making the strain gauge noisy, or noise-free,
    leaves dphi0's readings (and so the LQG, which reads no disturbance) exactly as they were."""
    runs = [simulate(scenario("surface_only.yaml", "duration=1.0", f"sensors.models.strain_gauge.variance={v}")
                     .to_problem(), LQG("lqg")) for v in (0.25, 0.0, 1.0)]
    for tr in runs[1:]:
        np.testing.assert_array_equal(tr.y, runs[0].y)
        assert tr.Jx[-1] == runs[0].Jx[-1]


def test_filter_kalman_leaves_the_lqg_the_papers():
    """With every state measured the LQG's own filter is the paper's (C = I, started at 0):
    filter: kalman gives the state-feedback controllers an estimator, not the LQG a new prior."""
    bare = simulate(scenario("single_friction.yaml", "duration=1.0").to_problem(), LQG("lqg"))
    kal = simulate(scenario("single_friction.yaml", "duration=1.0", "sensors.filter=kalman").to_problem(), LQG("lqg"))
    np.testing.assert_array_equal(kal.x, bare.x)


def test_reset_with_a_seed_reseeds_the_sensors_too():
    """ClosedLoop.reset(seed) (the Gymnasium environment's reset(seed=s)) draws new sensor noise."""
    loop = ClosedLoop(scenario("surface_only.yaml", "duration=0.2").to_problem())
    a = [loop.reset(0).y.copy()] + [loop.advance(0.0).y.copy() for _ in range(5)]
    b = [loop.reset(5).y.copy()] + [loop.advance(0.0).y.copy() for _ in range(5)]
    c = [loop.reset(0).y.copy()] + [loop.advance(0.0).y.copy() for _ in range(5)]
    assert not np.array_equal(np.array(a), np.array(b))
    np.testing.assert_array_equal(np.array(a), np.array(c))


@pytest.mark.parametrize("setting", ["sensors.models.phi0.resolution=1e300", "sensors.models.current.resolution=1e160",
                                     "sensors.models.current.variance=1e308"])
def test_a_sensor_whose_noise_overflows_is_refused_by_validate(setting):
    res = validate("surface_only.yaml", setting)
    assert res.exit_code == 2 and setting.split("=")[0].rsplit(".", 1)[0] in res.output, res.output


@pytest.mark.parametrize("setting", ["sensors.models.phi0.bias=1e300", "sensors.models.current.bias=-1e300",
                                     "sensors.models.dphi0.bias=1.0000001e30"])
def test_a_sensor_bias_beyond_the_bound_is_refused_by_validate(setting):
    """|bias| <= 1e30 = sqrt(MAX_SENSOR_VARIANCE) (issue #39: 1e300 was accepted)."""
    res = validate("surface_only.yaml", setting)
    key = setting.split("=")[0]
    assert res.exit_code == 2 and f"{key}: " in res.output and "beyond +-1e+30" in res.output, res.output


def test_a_sensor_bias_at_the_bound_is_accepted():
    assert validate("surface_only.yaml", "sensors.models.phi0.bias=-1e30").exit_code == 0
