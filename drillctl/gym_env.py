"""A Gymnasium environment over a scenario, so that reinforcement-learning controllers can be
trained on drillctl's plant (``pip install 'drillctl[gym]'``).

One episode is one run of the scenario, one ``step`` one sampling interval of the one closed
loop :class:`drillctl.core.simulate.ClosedLoop` that :func:`~drillctl.core.simulate.simulate`
drives: at t_k the observation holds the measured error ε_k [rad, rad/s, N m] (with a
scenario's ``sensors:``, the measured outputs y_k as the sensors read them), the measured
disturbance f_k of each friction [N m] and the operating-point voltage u_d [V]; the action is
the voltage u_k [V] (clipped to ±u_max), held over [t_k, t_k+1);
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

from .core.simulate import ClosedLoop, Observation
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
        self.loop = ClosedLoop(problem)
        sensors = problem.sensors
        n_meas = problem.plant.n_states if sensors is None else len(sensors.measured)
        n_obs = n_meas + self.loop.m + 1
        self.observation_space = gym.spaces.Box(-np.inf, np.inf, shape=(n_obs,), dtype=np.float64)
        u_max = self.loop.u_max
        self.action_space = gym.spaces.Box(-u_max, u_max, shape=(1,), dtype=np.float64)

    @staticmethod
    def _obs(o: Observation) -> np.ndarray:
        return np.concatenate([o.measured, o.f, [o.u_d]])

    def reset(self, *, seed: int | None = None, options: dict[str, Any] | None = None):
        super().reset(seed=seed)
        return self._obs(self.loop.reset(seed)), {"t": 0.0, "Jx": 0.0}

    def step(self, action):
        loop = self.loop
        u = float(np.asarray(action, dtype=float).reshape(-1)[0])
        before = loop.observation
        obs = loop.advance(u)
        if obs is None:                                 # diverged at t_k: nothing integrated
            return (np.concatenate([before.measured, np.zeros(loop.m), [0.0]]), 0.0, True, False,
                    {"t": before.t, "Jx": loop.Jx, "diverged": True, "message": loop.message})
        return self._obs(obs), -loop.dJ, False, obs.k >= loop.K, {"t": obs.t, "Jx": loop.Jx, "u": loop.u}
