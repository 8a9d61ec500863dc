"""The Gymnasium environment (drillctl.gym_env): Gymnasium's own checker passes, and a
controller's actions reproduce simulate()'s trace to the bit (the same loop, step by step)."""
from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

gym = pytest.importorskip("gymnasium")

from drillctl.controllers import AdaptiveLQR, FiniteHorizonLQR  # noqa: E402
from drillctl.gym_env import DrillStringEnv  # noqa: E402
from drillctl.sim.simulate import design_for, simulate  # noqa: E402

ROOT = Path(__file__).resolve().parents[2]


def test_gymnasiums_env_checker_passes():
    from gymnasium.utils.env_checker import check_env

    env = DrillStringEnv(ROOT / "scenarios" / "friction_noise_g200.yaml", ["duration=0.5"])
    check_env(env, skip_render_check=True)


SHIPPED = sorted(p.name for p in (ROOT / "scenarios").glob("*.yaml"))
#: each shipped scenario, cut short, and the refined string of Section 4.7 (the plant simulated
#: is not the controller's model: the environment must integrate the refined one)
#: what a scenario cut to 0.6 s must change besides: a telemetry latency (mud pulse, 6 s) no shorter
#: than the run is refused, so the mud-pulse case's downhole links (speed, torque) become a wired pipe's
SHORTER = {"field_mud_pulse.yaml": ["sensors.models.dphi10.link=wired_pipe", "sensors.models.tob.link=wired_pipe"]}
CASES = [(name, ["duration=0.6", *SHORTER.get(name, [])]) for name in SHIPPED] + [
    ("single_friction.yaml", ["duration=0.6", "plant.kind=refined_chain", "plant.elements=5"])]


def _episode(env, ctrl):
    """Drive ``env`` with ``ctrl``'s voltages; returns (voltages, observed ε, return, last info, terminated)."""
    ctrl.reset(design_for(env.problem))
    obs, _ = env.reset()
    sensors = env.problem.sensors           # with sensors, the observation is what they measure
    nx = env.problem.plant.n_states if sensors is None else len(sensors.measured)
    total, us, eps = 0.0, [], [obs[:nx]]
    done, term, info = False, False, {}
    while not done:
        u = ctrl.step(obs[:nx], obs[nx:-1], obs[-1])
        obs, reward, term, trunc, info = env.step(np.array([u]))
        us.append(u)
        if not term:
            eps.append(obs[:nx])
        total += reward
        done = term or trunc
    return np.array(us), np.array(eps), total, info, term


#: the rig-sensing field cases (issue #36) each take seconds (a distributed string with an estimator on
#: every one of eight controllers): make test-slow runs them
RIG = ("field_mud_pulse.yaml", "field_surface.yaml")


@pytest.mark.parametrize("name,sets", [pytest.param(n, s, marks=pytest.mark.slow) if n in RIG else (n, s)
                                       for n, s in CASES], ids=[" ".join([n, *s[1:]]) for n, s in CASES])
def test_every_shipped_scenario_episode_equals_simulate(name, sets):
    """A built-in controller's actions through the environment: ε (with sensors, the measured
    outputs) and u sample for sample and the return −Jx(T) equal simulate()'s (to 1e-12), on
    every shipped scenario and on a refined string (where the environment once simulated the
    4-body model)."""
    from drillctl.scenario import load_scenario

    scn = load_scenario(ROOT / "scenarios" / name, sets)
    env = DrillStringEnv(scn)
    ref = simulate(env.problem, scn.build_controllers()[0])
    us, eps, total, info, term = _episode(env, scn.build_controllers()[0])
    assert ref.status == "ok" and not term
    np.testing.assert_array_equal(us, ref.u[:-1])
    np.testing.assert_array_equal(eps, ref.eps if ref.y is None else ref.y)
    assert -total == pytest.approx(ref.Jx[-1], rel=1e-12, abs=1e-12) and info["Jx"] == ref.Jx[-1]


@pytest.mark.parametrize("make", [lambda: FiniteHorizonLQR("lqr"), lambda: AdaptiveLQR("adaptive")])
def test_a_controllers_actions_reproduce_simulate_with_noise(make):
    """Noise on (g = 200): ε, u and the return −Jx(T) equal simulate()'s, sample for sample."""
    env = DrillStringEnv(ROOT / "scenarios" / "friction_noise_g200.yaml", ["duration=1.0"])
    ref = simulate(env.problem, make())
    us, eps, total, info, term = _episode(env, make())
    assert not term
    np.testing.assert_array_equal(us, ref.u[:-1])
    np.testing.assert_array_equal(eps, ref.eps)
    assert -total == pytest.approx(ref.Jx[-1], rel=1e-12) and info["Jx"] == ref.Jx[-1]


def test_a_run_that_diverges_terminates_where_simulate_stops():
    """Voltages of alternating sign at the limit drive nothing to divergence, so force it:
    a non-finite action stops the episode (terminated), as a non-finite u stops simulate."""
    env = DrillStringEnv(ROOT / "scenarios" / "single_friction.yaml", ["duration=0.1"])
    env.reset()
    env.step(np.array([10.0]))
    obs, reward, term, trunc, info = env.step(np.array([np.nan]))
    assert term and not trunc and info["diverged"] and reward == 0.0 and "non-finite" in info["message"]
    with pytest.raises(RuntimeError, match="reset"):
        env.step(np.array([0.0]))


def test_reset_seed_reseeds_the_noise():
    env = DrillStringEnv(ROOT / "scenarios" / "friction_noise_g200.yaml", ["duration=0.1"])
    a, _ = env.reset(seed=5)
    b, _ = env.reset(seed=5)
    c, _ = env.reset(seed=6)
    np.testing.assert_array_equal(a, b)
    assert not np.array_equal(a, c)


def test_an_action_is_one_voltage_and_one_beyond_u_max_is_clipped_with_a_word():
    env = DrillStringEnv(ROOT / "scenarios" / "single_friction.yaml", ["duration=0.1"])
    env.reset()
    for bad in ([1.0, 2.0], [], [[1.0]] * 2):
        with pytest.raises(ValueError, match=r"one voltage u \[V\] \(shape \(1,\)\)"):
            env.step(np.array(bad))
    with pytest.warns(UserWarning, match="clipped"):
        obs_big, _, _, _, info = env.step(np.array([1e6]))
    assert info["clipped"] and info["u"] == env.loop.u_max == 200.0
    import warnings

    with warnings.catch_warnings():
        warnings.simplefilter("error")          # warned once: a second clip says it in info only
        assert env.step(-1e6)[4]["clipped"] and not env.step(np.float64(3.0))[4]["clipped"]
    env.reset()
    obs_max, *_, info = env.step([200.0])       # the clipped step is the step at the limit, to the bit
    assert not info["clipped"]
    np.testing.assert_array_equal(obs_big, obs_max)


def test_reset_without_a_seed_does_not_replay_the_episode():
    """Gymnasium: a seeded environment is not reseeded by reset(seed=None). The first reset()
    is the scenario's own seed (simulate's run); the next draws a new one from np_random,
    reproducibly after a given seed."""
    path = ROOT / "scenarios" / "friction_noise_g200.yaml"
    env = DrillStringEnv(path, ["duration=0.1"])
    first, info = env.reset()
    second, info2 = env.reset()
    assert info["seed"] is None and isinstance(info2["seed"], int) and not np.array_equal(first, second)
    np.testing.assert_array_equal(first, env.reset(seed=env.problem.noise.seed)[0])
    again = DrillStringEnv(path, ["duration=0.1"])
    np.testing.assert_array_equal(again.reset()[0], first)
    np.testing.assert_array_equal(again.reset()[0], second)       # the same stream of episodes
    seeded = [env.reset(seed=5)[0], env.reset()[0], env.reset(seed=5)[0], env.reset()[0]]
    np.testing.assert_array_equal(seeded[0], seeded[2])
    np.testing.assert_array_equal(seeded[1], seeded[3])
    assert not np.array_equal(seeded[0], seeded[1])


def test_gymnasium_make_builds_it_and_its_checker_passes():
    from gymnasium.utils.env_checker import check_env

    env = gym.make("drillctl.gym_env:DrillString-v0", scenario=str(ROOT / "scenarios" / "friction_noise_g200.yaml"),
                   overrides=["duration=0.2"])
    assert isinstance(env.unwrapped, DrillStringEnv) and env.spec.id == "DrillString-v0"
    check_env(env.unwrapped, skip_render_check=True)
