"""The Gymnasium environment (drillctl.gym_env): Gymnasium's own checker passes, and a
controller's actions reproduce simulate()'s trace to the bit (the same loop, step by step)."""
from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

gym = pytest.importorskip("gymnasium")

from drillctl.controllers import AdaptiveLQR, FiniteHorizonLQR  # noqa: E402
from drillctl.core.simulate import design_for, simulate  # noqa: E402
from drillctl.gym_env import DrillStringEnv  # noqa: E402

ROOT = Path(__file__).resolve().parents[1]


def test_gymnasiums_env_checker_passes():
    from gymnasium.utils.env_checker import check_env

    env = DrillStringEnv(ROOT / "scenarios" / "friction_noise_g200.yaml", ["duration=0.5"])
    check_env(env, skip_render_check=True)


@pytest.mark.parametrize("make", [lambda: FiniteHorizonLQR("lqr"), lambda: AdaptiveLQR("adaptive")])
def test_a_controllers_actions_reproduce_simulate(make):
    """Noise on (g = 200): ε, u and the return −Jx(T) equal simulate()'s, sample for sample."""
    env = DrillStringEnv(ROOT / "scenarios" / "friction_noise_g200.yaml", ["duration=1.0"])
    ref = simulate(env.problem, make())
    ctrl = make()
    ctrl.reset(design_for(env.problem))
    obs, _ = env.reset()
    nx = env.problem.plant.n_states
    total, us, eps = 0.0, [], [obs[:nx]]
    done = False
    while not done:
        u = ctrl.step(obs[:nx], obs[nx:-1], obs[-1])
        obs, reward, term, trunc, info = env.step(np.array([u]))
        us.append(u)
        eps.append(obs[:nx])
        total += reward
        done = term or trunc
    assert not term
    np.testing.assert_array_equal(np.array(us), ref.u[:-1])
    np.testing.assert_array_equal(np.array(eps), ref.eps)
    assert -total == pytest.approx(ref.Jx[-1], rel=1e-12) and info["Jx"] == ref.Jx[-1]


def test_reset_seed_reseeds_the_noise():
    env = DrillStringEnv(ROOT / "scenarios" / "friction_noise_g200.yaml", ["duration=0.1"])
    a, _ = env.reset(seed=5)
    b, _ = env.reset(seed=5)
    c, _ = env.reset(seed=6)
    np.testing.assert_array_equal(a, b)
    assert not np.array_equal(a, c)
