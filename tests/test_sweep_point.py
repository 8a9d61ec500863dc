"""What a local sweep's worker gets for a point: the scenario built by the sweep's own process
(:class:`drillctl.sweep.point.BuiltScenario`), so that the worker validates nothing and
imports no scenario schema (pydantic); the scenario data alone when user code
(``kind: python``) is among the controllers or the built problem is large (a refined chain).
Both give the same files."""
from __future__ import annotations

import dataclasses
import pickle
import subprocess
import sys
from pathlib import Path

import h5py
import numpy as np
import pandas as pd
import yaml

from drillctl.runner import root_attrs
from drillctl.scenario import parse_scenario
from drillctl.sweep import load_study, plan_sweep
from drillctl.sweep import engines
from drillctl.sweep.point import PointTask, compute_point, write_point

ROOT = Path(__file__).resolve().parents[1]
TIMING = ("ctrl_us", "wall_s")


def _tasks(tmp_path: Path, controllers: list | None = None, **fields) -> list[PointTask]:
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
    plan = plan_sweep(load_study(tmp_path / "s.yaml"), tmp_path / "out")
    return [PointTask.of(plan, p) for p in plan.to_run()]


def _written(out: Path, task: PointTask) -> tuple[dict, dict, pd.DataFrame]:
    write_point(out, task, compute_point(task))
    d = out / "points" / task.point_id
    with h5py.File(d / "traces.h5") as f:
        attrs = {k: (v.item() if isinstance(v, np.generic) else v) for k, v in f.attrs.items()}
        data: dict = {}
        f.visititems(lambda name, obj: data.__setitem__(name, obj[()]) if isinstance(obj, h5py.Dataset) else None)
    rows = pd.read_csv(d / "summary.csv").drop(columns=list(TIMING))
    return attrs, data, rows


def test_a_point_built_by_the_sweep_writes_what_a_point_the_worker_validates_writes(tmp_path):
    """The same traces (but the controllers' timings), the same root attributes (the scenario's
    YAML, name, seed: those `drillctl run` writes) and the same summary rows, whether the task
    carries the built scenario or only its data."""
    tasks = [t.prebuilt() for t in _tasks(tmp_path)]
    assert tasks and all(t.built is not None for t in tasks)
    for t in tasks:
        built = _written(tmp_path / "built", t)
        parsed = _written(tmp_path / "parsed", dataclasses.replace(t, built=None))
        assert built[0] == parsed[0]
        run_attrs = root_attrs(parse_scenario(t.scenario))        # what `drillctl run` writes of it
        assert {k: built[0][k] for k in run_attrs} == run_attrs and "scenario_yaml" in run_attrs
        assert yaml.safe_load(built[0]["scenario_yaml"])["noise"]["seed"] == t.seed == built[0]["seed"]
        assert sorted(built[1]) == sorted(parsed[1]) and built[1]
        for name, values in built[1].items():
            if not name.endswith("ctrl_ns"):
                np.testing.assert_array_equal(values, parsed[1][name], err_msg=name)
        assert len(built[2]) == 2
        pd.testing.assert_frame_equal(built[2], parsed[2], check_exact=True)


# unpickles the tasks the test wrote (as a worker does), runs each, then prints whether the
# scenario schema was imported
_WORKER = """
import pickle, sys
from drillctl.sweep.point import run_point
for task in pickle.load(open(sys.argv[1], "rb")):
    assert run_point(task, sys.argv[2]).status == "ok"
print("pydantic" in sys.modules, "drillctl.scenario" in sys.modules)
"""


def _worker_imports(tmp_path: Path, tasks: list[PointTask]) -> list[str]:
    (tmp_path / "tasks.pickle").write_bytes(pickle.dumps(tasks))
    res = subprocess.run([sys.executable, "-c", _WORKER, str(tmp_path / "tasks.pickle"), str(tmp_path / "w")],
                         cwd=ROOT, capture_output=True, text=True, timeout=300)
    assert res.returncode == 0, res.stdout + res.stderr
    return res.stdout.split()[-2:]


def test_a_worker_runs_a_built_point_without_the_scenario_schema(tmp_path):
    """What the sweep's fork server preloads (the worker's modules) and a worker's built
    points, run in a fresh process from their pickles, import neither pydantic nor the
    scenario package; a task whose controllers include user code is not built (and is
    validated where it runs)."""
    code = "import sys, drillctl.sweep.engines; print('pydantic' in sys.modules, 'drillctl.scenario' in sys.modules)"
    res = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=120)
    assert res.stdout.split() == ["False", "False"], res.stdout + res.stderr
    tasks = [t.prebuilt() for t in _tasks(tmp_path / "a")]
    assert _worker_imports(tmp_path / "a", tasks) == ["False", "False"]
    user = [{"kind": "adaptive"}, {"name": "my_pi", "kind": "python", "class": "examples.pi_antiwindup:PIAntiWindup"}]
    tasks = _tasks(tmp_path / "b", user)
    assert tasks and all(t.prebuilt() is t for t in tasks)
    assert _worker_imports(tmp_path / "b", tasks) == ["True", "True"]


def test_what_the_queue_hands_out_is_built_unless_large_and_tasks_compare_without_it(tmp_path):
    """The local queue's pickle of a task: built for the paper's chain (a few KB), the data only
    for a refined chain of many elements (its problem is megabytes); a task equals itself built
    (``built`` is not compared: it holds numpy arrays)."""
    small = _tasks(tmp_path / "small")[0]
    refined = _tasks(tmp_path / "refined", plant={"kind": "refined_chain", "elements": 60})[0]
    assert pickle.loads(engines._task_pickle(small)).built is not None
    assert len(pickle.dumps(refined.prebuilt())) > engines.BUILT_MAX_BYTES
    assert pickle.loads(engines._task_pickle(refined)).built is None
    assert small.prebuilt() == small and small.prebuilt().prebuilt() is not small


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
