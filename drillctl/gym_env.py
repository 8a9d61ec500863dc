"""A Gymnasium environment over a scenario, so that reinforcement-learning controllers can be
trained on drillctl's plant (``pip install 'drillctl[gym]'``).

One episode is one run of the scenario, one ``step`` one sampling interval of the one closed
loop :class:`drillctl.sim.simulate.ClosedLoop` that :func:`~drillctl.sim.simulate.simulate`
drives: at t_k the observation holds the measured error ε_k [rad, rad/s, N m] (with a
scenario's ``sensors:``, the measured outputs y_k as the sensors read them), the measured
disturbance f_k of each friction [N m] and the operating-point voltage u_d [V]; the action is
the voltage u_k [V] (clipped to ±u_max), held over [t_k, t_k+1);
the reward is −∫ εᵀQε dt over the interval, so the return of an episode is −Jx(T) (44). The
episode is truncated at T and terminated when the run diverges (as ``simulate`` stops it).
``reset(seed=s)`` reseeds the friction noise and the sensors with s; the first ``reset()``
without a seed runs the scenario's own ``noise.seed`` and ``sensors.seed`` (so that it is
``simulate``'s run), and a later one is not a replay: as Gymnasium has it, a seeded
environment is not reseeded, and the episode's seed is drawn from ``np_random`` (seeded by the
last seed given, or by the scenario's ``noise.seed``; ``info["seed"]`` is the episode's seed,
None for the scenario's own). With the same seeds and actions an
episode is the same to the bit, and a controller's actions reproduce ``simulate``'s trace
(``tests/sim/test_gym_env.py``). An action is one voltage (shape (1,), or a scalar): another shape
is a ValueError; one beyond ±u_max is clipped, with ``info["clipped"]`` and a warning the first
time. ``gymnasium.make("drillctl.gym_env:DrillString-v0", scenario=...)`` builds it.
"""
from __future__ import annotations

import warnings
from pathlib import Path
from typing import Any, Iterable

import gymnasium as gym
import numpy as np

from .scenario import Scenario, load_scenario
from .sim.simulate import ClosedLoop, Observation

__all__ = ["DrillStringEnv", "ENV_ID"]

#: the id under which ``gymnasium.make`` finds it (``"drillctl.gym_env:DrillString-v0"`` imports
#: this module first)
ENV_ID = "DrillString-v0"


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
        self.loop = ClosedLoop(problem)
        sensors = problem.sensors
        n_meas = problem.plant.n_states if sensors is None else len(sensors.measured)
        n_obs = n_meas + self.loop.m + 1
        self.observation_space = gym.spaces.Box(-np.inf, np.inf, shape=(n_obs,), dtype=np.float64)
        u_max = self.loop.u_max
        self.action_space = gym.spaces.Box(-u_max, u_max, shape=(1,), dtype=np.float64)
        self._reset_before, self._warned = False, False

    @staticmethod
    def _obs(o: Observation) -> np.ndarray:
        return np.concatenate([o.measured, o.f, [o.u_d]])

    def reset(self, *, seed: int | None = None, options: dict[str, Any] | None = None):
        super().reset(seed=seed)
        episode_seed = seed
        if seed is None and not self._reset_before:     # the scenario's seeds; later episodes drawn after it
            self.np_random = np.random.default_rng(self.problem.noise.seed)
        elif seed is None:
            episode_seed = int(self.np_random.integers(0, 2**63 - 1))
        self._reset_before = True
        return self._obs(self.loop.reset(episode_seed)), {"t": 0.0, "Jx": 0.0, "seed": episode_seed}

    def step(self, action):
        loop = self.loop
        a = np.asarray(action, dtype=float)
        if a.size != 1 or a.ndim > 1:
            raise ValueError(f"action: one voltage u [V] (shape (1,)), not an array of shape {a.shape}")
        u = float(a.reshape(-1)[0])
        clipped = abs(u) > loop.u_max
        if clipped and not self._warned:
            self._warned = True
            warnings.warn(f"action {u:g} V is beyond the action space's +-{loop.u_max:g} V: clipped "
                          "(info['clipped'] says so at each step; warned once)", stacklevel=2)
        before = loop.observation
        obs = loop.advance(u)
        if obs is None:                                 # diverged at t_k: nothing integrated
            return (np.concatenate([before.measured, np.zeros(loop.m), [0.0]]), 0.0, True, False,
                    {"t": before.t, "Jx": loop.Jx, "diverged": True, "message": loop.message})
        return self._obs(obs), -loop.dJ, False, obs.k >= loop.K, {"t": obs.t, "Jx": loop.Jx, "u": loop.u,
                                                                   "clipped": clipped}


gym.register(id=ENV_ID, entry_point=DrillStringEnv, disable_env_checker=False)
