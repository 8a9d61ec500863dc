"""drillctl.api gives the numbers the CLI writes for the same scenario, and its example runs."""
from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import h5py
import numpy as np
import pandas as pd
import pytest

from drillctl import api
from drillctl.errors import ScenarioError

ROOT = Path(__file__).resolve().parents[1]
BASE = ROOT / "scenarios" / "step_friction.yaml"
SETS = ["duration=1.5", "noise.variance=50"]


def _env() -> dict:
    return {k: v for k, v in os.environ.items() if k != "PYTHONPATH"}


def test_api_returns_the_numbers_of_the_cli(tmp_path):
    """The same scenario and --set: summary.csv cell by cell (timing aside) and every trace array."""
    cli = subprocess.run([sys.executable, "-m", "drillctl", "run", str(BASE), *sum((["--set", s] for s in SETS), []),
                          "--out", str(tmp_path / "cli"), "--no-plots", "--no-progress", "--quiet"],
                         cwd=ROOT, env=_env(), capture_output=True, text=True, timeout=120)
    assert cli.returncode == 0, cli.stderr
    out = api.run(BASE, SETS, out=tmp_path / "api")
    ref = pd.read_csv(tmp_path / "cli" / "summary.csv")
    assert list(out.summary.columns) == list(ref.columns)
    pd.testing.assert_frame_equal(out.summary.drop(columns="ctrl_us"), ref.drop(columns="ctrl_us"),
                                  check_exact=True)
    with h5py.File(tmp_path / "cli" / "traces.h5") as f:
        for name, ds in out.traces.items():
            for key in ("x", "eps", "u", "f", "Jx", "Eu"):
                np.testing.assert_array_equal(ds[key].values, f[name][key][()])
            np.testing.assert_array_equal(ds["time"].values, f[name]["time"][()])
    assert out.row("adaptive")["Jx"] == ref.set_index("controller").loc["adaptive", "Jx"]


def test_api_controllers_replace_and_extend(tmp_path):
    scn = api.load(BASE, ["duration=0.5"])
    out = api.run(scn, controllers=[{"kind": "lqr"}], extra=[{"kind": "pi_speed", "name": "pi"}], out=tmp_path / "r")
    assert list(out.summary["controller"]) == ["lqr", "pi"]
    with pytest.raises(ScenarioError, match=r"controllers\.0\.kind"):
        api.with_controllers(scn, [{"kind": "pid"}])


def test_the_api_example_runs():
    res = subprocess.run([sys.executable, "examples/api_example.py"], cwd=ROOT, env=_env(), capture_output=True,
                         text=True, timeout=120)
    assert res.returncode == 0, res.stderr
    assert "my_pi: bit speed at T" in res.stdout and "pi_speed" in res.stdout
