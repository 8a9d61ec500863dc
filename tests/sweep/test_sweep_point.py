"""A sweep point's task and outcome, and the local engine's worker processes: an outcome pickles
(what a Dask worker sends back) when the controller does not, and the workers give the numbers
of a one-process sweep whichever way they are started (forkserver, spawn)."""
from __future__ import annotations

import pickle
from pathlib import Path

import pandas as pd
import pytest
import yaml

from drillctl.sweep import load_study, plan_sweep, run_sweep
from drillctl.sweep.engines import start_methods
from drillctl.sweep.point import PointTask, compute_point, write_point

ROOT = Path(__file__).resolve().parents[2]
TIMING = ("ctrl_us", "wall_s")


def _plan(tmp_path: Path, controllers: list | None = None, **fields):
    tmp_path.mkdir(parents=True, exist_ok=True)
    base = yaml.safe_load((ROOT / "scenarios" / "step_friction.yaml").read_text())
    base.update(name="built_base", duration=0.6, **fields)
    if controllers is not None:
        base["controllers"] = controllers
        base.pop("paper", None)
    (tmp_path / "base.yaml").write_text(yaml.safe_dump(base, sort_keys=False))
    (tmp_path / "s.yaml").write_text(yaml.safe_dump({
        "kind": "sweep", "name": "built", "base": "base.yaml", "seed": 5,
        "grid": [{"name": "g", "path": "noise.variance", "values": [0.0, 30.0]}]}, sort_keys=False))
    return plan_sweep(load_study(tmp_path / "s.yaml"), tmp_path / "out")


def _tasks(tmp_path: Path, controllers: list | None = None, **fields) -> list[PointTask]:
    plan = _plan(tmp_path, controllers, **fields)
    return [PointTask.of(plan, p) for p in plan.to_run()]


_LOCKED = """
import threading
from examples.pi_antiwindup import PIAntiWindup


class LockedPI(PIAntiWindup):
    def __init__(self, *args, **params):
        super().__init__(*args, **params)
        self.lock = threading.Lock()     # does not pickle
"""


def test_an_outcome_pickles_when_the_controller_does_not(tmp_path, monkeypatch):
    """A point's outcome (what a Dask worker sends back) carries no controller: a user's
    controller that cannot be pickled is simulated, and its outcome still pickles and writes."""
    (tmp_path / "locked.py").write_text(_LOCKED)
    monkeypatch.chdir(tmp_path)
    monkeypatch.syspath_prepend(str(ROOT))
    task = _tasks(tmp_path / "c", [{"name": "locked", "kind": "python", "class": "locked:LockedPI"}])[0]
    outcome = compute_point(task)
    assert outcome.traces["locked"].status == "ok"
    back = pickle.loads(pickle.dumps(outcome))
    assert write_point(tmp_path / "out", task, back).status == "ok"


@pytest.mark.parametrize("method", start_methods())
def test_workers_started_either_way_give_the_numbers_of_one_process(method, tmp_path):
    """A platform without fork (spawn) sweeps as one with a fork server does: the same
    summary, cell by cell (timings aside), as the sweep computed in this process."""
    one = run_sweep(_plan(tmp_path / "one"), jobs=1, progress=False, plots=False)
    two = run_sweep(_plan(tmp_path / method), jobs=2, progress=False, plots=False, start_method=method)
    assert len(two.ran) == len(one.ran) == 2
    pd.testing.assert_frame_equal(two.summary.drop(columns=list(TIMING)), one.summary.drop(columns=list(TIMING)),
                                  check_exact=True)


def test_a_point_runs_only_the_sweeps_controllers(tmp_path):
    """A task naming one of the base's two controllers (the sweep's ``controllers:``) simulates that one only."""
    from dataclasses import replace

    task = replace(_tasks(tmp_path)[0], controllers=("lqg",))
    assert list(compute_point(task).traces) == ["lqg"]


def test_a_points_status_is_its_first_failed_run_and_each_row_the_first_line_of_its_message(tmp_path):
    """Two runs that fail differently, adaptive (diverged, a two-line message) before lqg (error):
    the point is ``diverged`` with adaptive's first line; each row carries the first line of its
    own run's message."""
    from dataclasses import replace

    task = replace(_tasks(tmp_path)[0], summary_only=True)
    outcome = compute_point(task)
    outcome.traces["adaptive"] = replace(outcome.traces["adaptive"], status="diverged",
                                         message="error |e| > 1e6 at t = 0.3 s\nsecond line")
    outcome.traces["lqg"] = replace(outcome.traces["lqg"], status="error", message="ValueError: boom\nTraceback")
    rec = write_point(tmp_path / "out", task, outcome)
    assert (rec.status, rec.message) == ("diverged", "adaptive: error |e| > 1e6 at t = 0.3 s")
    assert {r["controller"]: r["message"] for r in rec.rows} == {"adaptive": "error |e| > 1e6 at t = 0.3 s",
                                                                 "lqg": "ValueError: boom"}
