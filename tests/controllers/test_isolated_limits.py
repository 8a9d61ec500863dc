"""The time limits of a controller run in its own process (drillctl.controllers.isolated, issue
#41), on a class defined here (a forked child has it) that sleeps where it is told: the step
limit applies to each call, the constructor's included; the run limit to all calls of one run
together, counted again from each reset."""
from __future__ import annotations

import re
import time

import numpy as np
import pytest

from drillctl.controllers import Controller
from drillctl.controllers.isolated import ControllerProcessError, IsolatedController
from drillctl.plant import FrictionLaw, FrictionSchedule, Plant
from drillctl.sim.simulate import Problem, design_for


class Sleepy(Controller):
    """Sleeps ``init`` [s] in its constructor and ``step`` [s] in each step."""

    def __init__(self, name, init=0.0, step=0.0):
        super().__init__(name)
        self.pause = step
        time.sleep(init)

    def _reset_impl(self, design):
        pass

    def _step_impl(self, eps, f, u_d):
        time.sleep(self.pause)
        return u_d


@pytest.fixture(scope="module")
def design():
    law = FrictionLaw(T_C=60.0, T_B=190.0, c_v=0.05, f_T=0.001, phi_c=1e-4)
    return design_for(Problem(Plant(), (FrictionSchedule.constant(3, law),), omega_d=10.0, Ts=0.005,
                              duration=0.05, Q=np.eye(9), R=1.0))


def _steps(c: IsolatedController, n: int) -> None:
    for _ in range(n):
        c.step(np.zeros(9), np.zeros(1), 1.0)


def test_the_step_limit_applies_to_the_constructor(design):
    c = IsolatedController("slow", Sleepy, {"init": 0.5}, step_timeout=0.2, run_timeout=60.0)
    try:
        t0 = time.monotonic()
        with pytest.raises(ControllerProcessError, match=r"ran past step_timeout = 0.2 s in its constructor"):
            c.reset(design)
        assert time.monotonic() - t0 < 0.45                        # killed at the limit, not when it woke
    finally:
        c.close()


def test_the_run_limit_counts_every_call_of_a_run_and_starts_again_at_reset(design):
    """Steps of 0.02 s under a run limit of 0.3 s (and a step limit of 1 s): eight steps, a reset,
    eight more, fine (0.32 s in all, 0.16 s a run); a run past 0.3 s ends by its sixteenth step
    (15 steps sleep 0.30 s), and not before its eighth however slow the machine (0.037 s a call)."""
    c = IsolatedController("slow", Sleepy, {"step": 0.02}, step_timeout=1.0, run_timeout=0.3)
    try:
        c.reset(design)
        _steps(c, 8)
        c.reset(design)
        _steps(c, 8)
        with pytest.raises(ControllerProcessError, match=r"ran past run_timeout = 0.3 s \(all its calls in this "
                                                         r"run\) at step \d+: its process was killed") as err:
            _steps(c, 20)
        assert 8 <= int(re.search(r"at step (\d+)", str(err.value)).group(1)) <= 16
    finally:
        c.close()
