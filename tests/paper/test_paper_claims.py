"""The paper's qualitative claims for Sections 4.1-4.4 (SPEC §7), on the shipped scenarios,
and the long-run stability a converged run must keep."""
from __future__ import annotations

from functools import lru_cache
from pathlib import Path

import numpy as np
import pytest

from drillctl.analysis.metrics import converged
from drillctl.scenario import load_scenario
from drillctl.sim.simulate import simulate

SCENARIOS = Path(__file__).resolve().parents[2] / "scenarios"


@lru_cache(maxsize=None)
def run(name: str, controller: str, *overrides: str):
    scn = load_scenario(SCENARIOS / f"{name}.yaml", list(overrides))
    ctrl = next(c for c in scn.build_controllers() if c.name == controller)
    return simulate(scn.to_problem(), ctrl)


def jx_at(tr, t):
    return float(tr.Jx[int(round(t / (tr.t[1] - tr.t[0])))])


def test_41_adaptive_beats_lqg_and_both_converge():
    a, q = run("single_friction", "adaptive"), run("single_friction", "lqg")
    assert a.Jx[-1] < q.Jx[-1]
    assert converged(a, 4)


def test_42_jx_grows_with_noise_and_errors_stay_bounded():
    j0 = run("single_friction", "adaptive").Jx[-1]
    g1, g200 = run("friction_noise_g1", "adaptive"), run("friction_noise_g200", "adaptive")
    assert j0 < g1.Jx[-1] < g200.Jx[-1]
    for tr in (g1, g200):
        assert tr.status == "ok"
        assert np.max(np.abs(tr.eps[tr.t >= 3.0, :4])) < 1.0     # bounded, far below the 3 rad start


def test_43_lqg_left_oscillating_while_adaptive_converges():
    a, q = run("step_friction", "adaptive"), run("step_friction", "lqg")
    assert a.Jx[-1] < q.Jx[-1]
    assert converged(a, 4)
    assert not converged(q, 4)
    last = q.t >= q.t[-1] - 2.0
    assert np.ptp(q.eps[last, 0]) > 0.1 and np.ptp(q.eps[last, 3]) > 0.1
    # before the switch both controllers stabilise and their costs are similar (paper, 4.3)
    assert jx_at(a, 1.0) == pytest.approx(jx_at(q, 1.0), rel=0.05)


def test_44_two_frictions_converge_and_jx_is_flat_from_5_to_15_s():
    a = run("two_frictions", "adaptive")
    assert converged(a, 4)
    assert jx_at(a, 15.0) - jx_at(a, 5.0) < 1e-4 * jx_at(a, 15.0)


@pytest.mark.parametrize("name", ["single_friction", "step_friction", "two_frictions", "friction_noise_g1",
                                  "friction_noise_g200"])
def test_converged_runs_stay_converged_for_60_s(name):
    """The AR fit of a decayed friction signal must not destabilise the loop (SPEC §3)."""
    a = run(name, "adaptive", "duration=60")
    assert a.status == "ok"
    if name.startswith("friction_noise"):
        # noise keeps Jx growing; it must grow at a steady rate, not explode
        rate_early = (jx_at(a, 15.0) - jx_at(a, 5.0)) / 10.0
        rate_late = (jx_at(a, 60.0) - jx_at(a, 50.0)) / 10.0
        assert rate_late < 2.0 * rate_early
        assert np.max(np.abs(a.eps[a.t >= 5.0, :4])) < 0.5          # bounded: a sixth of the 3 rad start
    else:
        assert converged(a, 4)
        assert jx_at(a, 60.0) - jx_at(a, 5.0) < 1e-4 * jx_at(a, 60.0)
