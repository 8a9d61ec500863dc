"""A Gymnasium environment over a scenario, so that reinforcement-learning controllers can be
trained on drillctl's plant (``pip install 'drillctl[gym]'``).

One episode is one run of the scenario, one ``step`` one sampling interval, in the order of
:func:`drillctl.core.simulate.simulate`: at t_k the observation holds the measured error ε_k
[rad, rad/s, N m], the measured disturbance f_k of each friction [N m] and the operating-point
voltage u_d [V]; the action is the voltage u_k [V] (clipped to ±u_max), held over [t_k, t_k+1);
the reward is −∫ εᵀQε dt over the interval, so the return of an episode is −Jx(T) (44). The
episode is truncated at T and terminated when the run diverges (as ``simulate`` stops it).
``reset(seed=s)`` reseeds the friction noise (default: the scenario's ``noise.seed``); with the
same seed and actions an episode is the same to the bit, and a controller's actions reproduce
``simulate``'s trace (``tests/test_gym_env.py``).
"""
from __future__ import annotations

from pathlib import Path
from typing import Any, Iterable

import gymnasium as gym
import numpy as np

from .core.integrator import HybridIntegrator, check_substeps
from .core.simulate import DIVERGED_ERROR
from .scenario import Scenario, load_scenario

__all__ = ["DrillStringEnv"]


class DrillStringEnv(gym.Env):
    """The closed loop of a scenario as a Gymnasium environment (see the module docstring).

    Parameters
    ----------
    scenario : a Scenario, or a scenario file.
    overrides : ``--set``-style overrides when ``scenario`` is a file.
    """

    metadata = {"render_modes": []}

    def __init__(self, scenario: Scenario | str | Path, overrides: Iterable[str] = ()):
        scn = scenario if isinstance(scenario, Scenario) else load_scenario(scenario, list(overrides))
        self.problem = problem = scn.to_problem()
        plant = problem.plant
        check_substeps(plant, problem.frictions, problem.Ts, problem.substeps)
        self.m = len(problem.frictions)
        self.u_max = plant.u_max
        self.vel = [plant.velocity_index(b) for b in problem.friction_bodies]
        n_obs = plant.n_states + self.m + 1
        self.observation_space = gym.spaces.Box(-np.inf, np.inf, shape=(n_obs,), dtype=np.float64)
        self.action_space = gym.spaces.Box(-self.u_max, self.u_max, shape=(1,), dtype=np.float64)
        self._seed = scn.noise.seed

    def _observe(self) -> np.ndarray:
        """ε_k, f_k, u_d at t_k; draws the noise of [t_k, t_k+1) (none at T), as simulate does."""
        p = self.problem
        tk = self.k * p.Ts
        stage = self.stages.at(tk)
        x = self.state.x
        self.noise = p.noise.draw(self.rng, self.m) if self.k < self.K else np.zeros(self.m)
        f = np.array([law.torque(x[i]) for law, i in zip(stage.laws, self.vel)]) - stage.ref.friction_d + self.noise
        self.eps = x - stage.ref.at(tk)                                  # ε = x − x_d(t_k) (16)
        return np.concatenate([self.eps, f, [stage.ref.u_d]])

    def reset(self, *, seed: int | None = None, options: dict[str, Any] | None = None):
        super().reset(seed=seed)
        p = self.problem
        self.rng = np.random.default_rng(self._seed if seed is None else seed)
        self.integ = HybridIntegrator(p.plant, p.friction_bodies, p.Ts, p.substeps, p.Q)
        self.stages = p.stages()
        self.state = self.integ.initial_state(np.zeros(p.plant.n_states), self.stages.at(0.0).laws)
        self.k, self.K, self.Jx = 0, p.n_samples, 0.0
        return self._observe(), {"t": 0.0, "Jx": 0.0}

    def step(self, action):
        p = self.problem
        u = min(max(float(np.asarray(action, dtype=float).reshape(-1)[0]), -self.u_max), self.u_max)
        tk = self.k * p.Ts
        if not (np.isfinite(u) and np.isfinite(self.state.x).all()) or np.abs(self.eps).max() > DIVERGED_ERROR:
            obs = np.concatenate([self.eps, np.zeros(self.m), [0.0]])
            return obs, 0.0, True, False, {"t": tk, "Jx": self.Jx, "diverged": True}
        self.state, dJ = self.integ.advance_sample(self.state, tk, (self.k + 1) * p.Ts, u, self.noise, self.stages)
        self.Jx += dJ
        self.k += 1
        obs = self._observe()
        return obs, -dJ, False, self.k >= self.K, {"t": self.k * p.Ts, "Jx": self.Jx, "u": u}
