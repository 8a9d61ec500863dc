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

ROOT = Path(__file__).resolve().parents[2]
BASE = ROOT / "scenarios" / "step_friction.yaml"
SETS = ["duration=1.5", "noise.variance=50"]


def _env() -> dict:
    return {k: v for k, v in os.environ.items() if k != "PYTHONPATH"}


@pytest.mark.slow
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


# ---- controller objects, in memory -------------------------------------------------------------
SHORT = ["duration=1.0", "noise.variance=50"]


def test_controller_objects_give_the_summary_of_the_same_entries(tmp_path):
    """Objects and dict entries, in memory: the same rows (timing aside), in the given order, on
    the same noise; and the same as drillctl run's files (the dict entries with out=)."""
    from drillctl.controllers import LQG, AdaptiveLQR, FiniteHorizonLQR

    entries = [{"kind": "adaptive"}, {"kind": "lqg", "W": 10.0}, {"kind": "lqr"}]
    objects = [AdaptiveLQR("adaptive"), LQG("lqg", W=10.0), FiniteHorizonLQR("lqr")]
    by_dict = api.run(BASE, SHORT, controllers=entries)
    by_obj = api.run(BASE, SHORT, controllers=objects)
    mixed = api.run(BASE, SHORT, controllers=[objects[0], entries[1]], extra=[objects[2]])
    files = api.run(BASE, SHORT, controllers=entries, out=tmp_path / "r")
    ref = pd.read_csv(tmp_path / "r" / "summary.csv").drop(columns="ctrl_us")
    assert list(ref["controller"]) == ["adaptive", "lqg", "lqr"]
    for out in (by_dict, by_obj, mixed, files):
        pd.testing.assert_frame_equal(out.summary.drop(columns="ctrl_us"), ref, check_exact=True)
        for name in ref["controller"]:
            np.testing.assert_array_equal(out.traces[name]["u"].values, files.runs[name].u)
    assert by_obj.controllers["lqg"] is objects[1] and objects[1].K.shape == (1, 9)   # designed by the run
    scn = api.load(BASE, SHORT)             # no --set given to run: the paper's columns stay, by name
    with_paper = [api.run(scn, controllers=c).summary.drop(columns="ctrl_us")
                  for c in (entries, objects, [objects[0], entries[1], objects[2]])]
    for df in with_paper[1:]:
        pd.testing.assert_frame_equal(df, with_paper[0], check_exact=True)
    assert with_paper[1].set_index("controller").loc["adaptive", "paper_Jx"] == scn.paper["adaptive"]["Jx"]
    assert files.controllers["lqg"].L.shape == (9, 9)
    with pytest.raises(ValueError, match="scenario entries"):
        api.run(BASE, SHORT, controllers=objects, out=tmp_path / "objects")
    with pytest.raises(ValueError, match="used twice"):
        api.run(BASE, SHORT, controllers=[LQG("x"), {"kind": "lqr", "name": "x"}])
    with pytest.raises(TypeError, match=r"extra\[0\]"):
        api.run(BASE, SHORT, extra=["lqr"])


def test_without_out_nothing_is_written(tmp_path, monkeypatch):
    """No run folder, no temporary folder: the working directory and the temp dir stay empty."""
    import tempfile

    cwd, tmp = tmp_path / "cwd", tmp_path / "tmp"
    cwd.mkdir()
    tmp.mkdir()
    monkeypatch.chdir(cwd)
    monkeypatch.setattr(tempfile, "tempdir", str(tmp))
    out = api.run(BASE, ["duration=0.5"], extra=[{"kind": "pi_speed", "name": "pi"}])
    assert out.out_dir is None and list(out.summary["controller"])[-1] == "pi"
    assert out.traces["pi"]["u"].attrs["units"] == "V"
    assert list(cwd.iterdir()) == [] and list(tmp.iterdir()) == []
    with pytest.raises(ValueError, match="give out="):
        api.run(BASE, ["duration=0.5"], plots=True)


def test_a_state_is_selected_by_its_name_and_its_names_read_as_str(tmp_path):
    """``.sel(state="dphi3")`` on the Dataset of drillctl.api and on xarray's reading of traces.h5;
    the names as str from drillctl's reader, and from h5py with ``.asstr()`` (issue #24: the state
    axis was an integer index, so a name could not be selected, and the names read as bytes)."""
    xr = pytest.importorskip("xarray")
    pytest.importorskip("h5netcdf")
    from drillctl.io.traces import read_traces
    from drillctl.plant.chain import state_labels

    out = api.run(BASE, ["duration=0.3"], out=tmp_path / "r")
    names = state_labels(4)
    tr = out.runs["adaptive"]
    np.testing.assert_array_equal(out.traces["adaptive"]["x"].sel(state="dphi3").values, tr.x[:, 7])
    with xr.open_dataset(tmp_path / "r" / "traces.h5", group="adaptive", engine="h5netcdf") as ds:
        np.testing.assert_array_equal(ds["x"].sel(state="dphi3").values, tr.x[:, 7])
        np.testing.assert_array_equal(ds["eps"].sel(state=["phi0", "T_D"]).values, tr.eps[:, [0, 8]])
        assert list(ds["state"].values) == names == list(ds["state_label"].values)
    data = read_traces(tmp_path / "r" / "traces.h5")["adaptive"]
    assert [type(v) for v in data["state"]] == [str] * 9 and list(data["state"]) == names
    assert list(data["state_label"]) == names
    with h5py.File(tmp_path / "r" / "traces.h5", "r") as h5:
        assert list(h5["adaptive/state"].asstr()[()]) == names


def test_the_in_memory_dataset_is_the_file_group(tmp_path):
    """Trace -> xarray.Dataset (drillctl.io.frames) equals xarray's reading of traces.h5 —
    values, coordinates, attributes — for every controller of a short run (AR diagnostics and
    two frictions included), and the DataFrame holds the same numbers."""
    xr = pytest.importorskip("xarray")
    pytest.importorskip("h5netcdf")
    from drillctl.io.frames import trace_dataset

    out = api.run(ROOT / "scenarios" / "two_frictions.yaml", ["duration=0.5"], out=tmp_path / "r")
    assert out.friction_bodies == (3, 2)
    for name, tr in out.runs.items():
        with xr.open_dataset(tmp_path / "r" / "traces.h5", group=name, engine="h5netcdf") as ds:
            xr.testing.assert_identical(trace_dataset(tr, out.friction_bodies, name), ds.load())
        df = out.to_pandas(name)
        assert len(df) == len(tr.t) and df.index.name == "k"
        np.testing.assert_array_equal(df["x_dphi3"], tr.x[:, 7])
        np.testing.assert_array_equal(df["eps_T_D"], tr.eps[:, 8])
        np.testing.assert_array_equal(df[["f_body3", "f_body2"]].to_numpy(), tr.f)
        np.testing.assert_array_equal(df["Jx"], tr.Jx)
        assert df.attrs["units"]["u"] == "V" and df.attrs["units"]["x_phi0"] == "rad"
    assert "ar_theta_1_2" in out.to_pandas("adaptive")


#: every module of the numerical core with Examples sections (one per public function); numpy only
CORE_DOCTESTED = ("drillctl.plant.chain", "drillctl.plant.friction", "drillctl.plant.stages",
                  "drillctl.plant.distributed", "drillctl.sensing.sensors", "drillctl.control.ar",
                  "drillctl.control.lqr", "drillctl.control.contract", "drillctl.control.estimator",
                  "drillctl.sim.simulate", "drillctl.analysis.metrics", "drillctl.analysis.stats")


def test_the_doctests_run():
    """The Examples sections of the core and of the modules this API leans on (numpydoc, ``>>>``)."""
    import doctest
    import importlib

    def check(name):
        res = doctest.testmod(importlib.import_module(name))
        assert res.attempted > 0 and res.failed == 0, (name, res)

    for name in CORE_DOCTESTED:
        check(name)
    pytest.importorskip("control")
    pytest.importorskip("xarray")
    for name in ("drillctl.io.frames", "drillctl.api"):
        check(name)
