"""Every file drillctl reads back (issue #39, item 4), damaged, cut short, of the wrong type or
of the wrong shape, is refused with one line naming it (or read as "not drillctl's", where
that is what the caller documents) — never a traceback: traces.h5 (compare, report), run.json
(report, reproduce), sweep.json and atlas.json (report, the README's atlas block), the lock
file, the expected values of reproduce. In-process and cheap: a synthetic trace, hand-made
JSON. (The journal, summary.parquet and the README blocks are covered in test_atlas.py,
test_store_stream.py and test_report.py.)"""
from __future__ import annotations

import json
import os
import socket
from pathlib import Path

import h5py
import numpy as np
import pytest
from typer.testing import CliRunner

from drillctl.cli import app
from drillctl.errors import InputError
from drillctl.io.atomic import read_json_object
from drillctl.io.folder import FolderLock
from drillctl.io.traces import check_traces, load_traces, write_traces
from drillctl.plant.chain import Plant
from drillctl.sim.simulate import Trace

ROOT = Path(__file__).resolve().parents[2]
K = 11                                              # samples of the synthetic runs
runner = CliRunner()


def _trace() -> Trace:
    nx = Plant().n_states
    t = np.arange(K) * 0.01
    return Trace(t=t, x=np.ones((K, nx)), eps=np.zeros((K, nx)), u=np.zeros(K), f=np.zeros((K, 1)),
                 Jx=np.arange(K, dtype=float), Eu=np.zeros(K), ctrl_ns=np.zeros(K, dtype=np.int64), info={},
                 events=2, status="ok")


@pytest.fixture()
def h5(tmp_path) -> Path:
    """A traces.h5 as drillctl writes it, of the shipped single_friction scenario (no run.json)."""
    from drillctl.run.scenario import root_attrs
    from drillctl.scenario import load_scenario

    scn = load_scenario(ROOT / "scenarios" / "single_friction.yaml")
    path = tmp_path / "run" / "traces.h5"
    path.parent.mkdir()
    write_traces(path, {"adaptive": _trace(), "lqg": _trace()}, Plant(), (3,), root_attrs(scn))
    return path


def _edit(path: Path, fn) -> None:
    with h5py.File(path, "r+") as f:
        fn(f)


def _replace(name: str, value):
    def fn(f):
        del f["lqg"][name]
        f["lqg"][name] = value
    return fn


def _as_group(name: str):
    def fn(f):
        del f["lqg"][name]
        f["lqg"].create_group(name)
    return fn


DAMAGE = {   # what was done to the file -> a fragment of the one-line refusal
    "scenario_yaml an int": (lambda f: f.attrs.__setitem__("scenario_yaml", 5), "no scenario_yaml text"),
    "scenario_yaml bytes": (lambda f: f.attrs.__setitem__("scenario_yaml", np.void(b"\xff\x00")),
                            "no scenario_yaml text"),
    "x a group": (_as_group("x"), "'x' that is not a numeric dataset"),
    "Jx text": (_replace("Jx", np.array([b"a"] * K)), "'Jx' that is not a numeric dataset"),
    "Jx a scalar": (_replace("Jx", 1.0), "'Jx' of shape (), expected 1 dimension"),
    "u cut short": (_replace("u", np.zeros(K - 4)), f"'u' of shape ({K - 4},): {K - 4} samples, where the run has {K}"),
    "eps of other states": (_replace("eps", np.zeros((K, 2))), "'eps' of shape"),
    "events text": (lambda f: f["lqg"].attrs.__setitem__("events", "many"), "events = 'many', not an integer"),
    "status a number": (lambda f: f["lqg"].attrs.__setitem__("status", 3), "status that is not text"),
    "ctrl_ns missing": (lambda f: f["lqg"].__delitem__("ctrl_ns"), "lacks ctrl_ns"),
    "no samples": (lambda f: [f["lqg"].__delitem__(k) or f["lqg"].__setitem__(k, np.zeros((0,) + s[1:]))
                              for k, s in ((k, f["lqg"][k].shape) for k in ("time", "x", "eps", "u", "f", "Jx", "Eu",
                                                                             "ctrl_ns"))], "has no samples"),
}


def test_an_intact_traces_h5_passes_the_check_and_loads(h5):
    check_traces(h5, n_states=Plant().n_states)
    tr = load_traces(h5)["lqg"]
    assert tr.events == 2 and tr.Jx[-1] == K - 1 and tr.x.shape == (K, Plant().n_states)


def test_the_scenario_of_a_traces_h5_whose_yaml_is_no_text_is_an_input_error(h5):
    from drillctl.run.scenario import scenario_of

    assert scenario_of(h5).name == "single_friction"
    _edit(h5, DAMAGE["scenario_yaml an int"][0])
    with pytest.raises(InputError, match="no scenario_yaml text"):
        scenario_of(h5)


@pytest.mark.parametrize("what", DAMAGE)
def test_a_damaged_traces_h5_is_refused_naming_the_file_and_what_is_wrong(h5, what):
    fn, fragment = DAMAGE[what]
    _edit(h5, fn)
    with pytest.raises(InputError) as err:
        check_traces(h5)
    assert str(h5) in str(err.value) and fragment in str(err.value), str(err.value)
    assert "\n" not in str(err.value)


def test_states_of_another_plant_are_refused_when_the_plant_is_known(h5):
    """x and eps and x_hat agree with each other (4 states) but not with the scenario's plant (9)."""
    _edit(h5, lambda f: [_replace(k, np.zeros((K, 4)))(f) for k in ("x", "eps")])
    check_traces(h5)                                            # consistent in itself
    with pytest.raises(InputError, match=r"'x' of shape \(11, 4\): 4 states, where the run has 9"):
        check_traces(h5, n_states=9)


@pytest.mark.parametrize("what", ["eps of other states", "scenario_yaml bytes"])
def test_compare_refuses_a_damaged_traces_h5_with_exit_2_and_one_line(h5, tmp_path, what):
    _edit(h5, DAMAGE[what][0])
    res = runner.invoke(app, ["compare", str(h5.parent), "--out", str(tmp_path / "c")])
    assert res.exit_code == 2, res.output
    assert res.exception is None or isinstance(res.exception, SystemExit), repr(res.exception)
    assert res.output.strip().count("\n") == 0 and str(h5) in res.output, res.output
    assert not (tmp_path / "c").exists()


def test_compare_of_a_file_with_no_controller_says_so(h5, tmp_path):
    _edit(h5, lambda f: [f.__delitem__(k) for k in list(f)])
    res = runner.invoke(app, ["compare", str(h5.parent), "--out", str(tmp_path / "c")])
    assert res.exit_code == 2 and "hold no controller's run" in res.output, res.output


# ---------------------------------------------------------------- JSON files

BAD_JSON = {"not JSON": b"{not json", "empty": b"", "a list": b"[1, 2]", "null": b"null", "a number": b"7",
            "not UTF-8": b"\xff\xfe\x00", "cut short": b'{"name": "gr', "a folder": None}


def _put(path: Path, data: bytes | None) -> None:
    """``path`` holds ``data`` (None: is an empty folder), whatever it held before."""
    path.parent.mkdir(parents=True, exist_ok=True)
    if path.is_dir():
        path.rmdir()
    path.unlink(missing_ok=True)
    if data is None:
        path.mkdir()
    else:
        path.write_bytes(data)


@pytest.mark.parametrize("what", BAD_JSON)
def test_read_json_object_is_none_for_anything_but_a_json_object(tmp_path, what):
    _put(tmp_path / "f.json", BAD_JSON[what])
    assert read_json_object(tmp_path / "f.json") is None
    (tmp_path / "g.json").write_text('{"a": [1]}')
    assert read_json_object(tmp_path / "g.json") == {"a": [1]}


@pytest.mark.parametrize("value", [12345, True, [1], "x", {"a": 1}, None])
def test_a_run_json_with_values_of_the_wrong_type_is_refused_with_a_reason(tmp_path, value):
    """What report and reproduce ask of a run folder: before, a number or a list of numbers under
    "overrides" was a TypeError, a run.json that is a JSON list an AttributeError."""
    from drillctl.paper.execute import _stale_only, vouch_run

    folder = tmp_path / "r"
    yaml_text = (ROOT / "scenarios" / "single_friction.yaml").read_text()
    _put(folder / "run.json", json.dumps({k: value for k in ("overrides", "scenario_sha256", "code_fingerprint",
                                                             "sha256", "source", "scenario")}).encode())
    why = vouch_run(folder, yaml_text)
    assert why and "\n" not in why, why
    assert value != [1] or why == "run with --set 1"
    assert vouch_run(folder, yaml_text, source="x.yaml")
    assert _stale_only(folder, yaml_text) in (True, False)
    for data in BAD_JSON.values():
        _put(folder / "run.json", data)
        assert vouch_run(folder, yaml_text) == "no run.json (not a complete run of drillctl)"


def test_a_sweep_json_of_the_wrong_type_is_no_sweep_for_report(tmp_path):
    from drillctl.paper.execute import _foreign_sweep, vouch_sweep
    from drillctl.sweep import load_study

    study = load_study(ROOT / "scenarios" / "sweeps" / "fig06_noise.yaml")
    folder = tmp_path / "s"
    for data in BAD_JSON.values():
        _put(folder / "sweep.json", data)
        assert _foreign_sweep(folder, study) == ""
        assert vouch_sweep(folder, study)[0].startswith("no sweep.json")
    same = dict(study.fixed)
    for fixed, sweep_set in (([1], None), (5, None), (same, [1]), (same, "seed=3")):
        meta = {"source": str(study.source), "fixed": fixed, "sweep_set": sweep_set}
        _put(folder / "sweep.json", json.dumps(meta).encode())
        why = _foreign_sweep(folder, study)
        assert why.startswith("swept with --set" if fixed != same else "swept with --sweep-set"), why


def test_expected_values_that_are_damaged_are_lines_of_the_drift_not_a_traceback(tmp_path):
    from drillctl.paper.claims import compare_reference
    from drillctl.paper.table import load_table

    table = load_table()
    claim = table.claims[0]

    class Result:                                      # what compare_reference reads of a ClaimResult
        verdict, measured, values = "pass", "1", {"Jx": 1.0}
    Result.claim = claim
    ref = tmp_path / "ref.json"
    for data, fragment in ((b"{no", "cannot be read as JSON"), (b"[1]", "not a JSON object of claims"),
                           (json.dumps({claim.id: [1]}).encode(), "is not {verdict, values}"),
                           (json.dumps({claim.id: {"verdict": "pass", "values": {"Jx": "many"}}}).encode(),
                            "'many', not a number")):
        ref.write_bytes(data)
        lines = compare_reference(ref, [Result()], table)
        assert len(lines) == 1 and fragment in lines[0], lines
    ref.write_text(json.dumps({claim.id: {"verdict": "pass", "values": {"Jx": 1.0}}}))
    assert compare_reference(ref, [Result()], table) == []


@pytest.mark.parametrize("holder", [[1], {"pid": "abc", "host": "h", "command": "c", "since": "s"},
                                    {"pid": 0, "host": socket.gethostname(), "command": "c", "since": "s"},
                                    {"pid": 2 ** 70, "host": socket.gethostname(), "command": "c", "since": "s"},
                                    {"pid": os.getpid()}])
def test_a_lock_file_not_written_by_drillctl_is_another_process_not_a_traceback(tmp_path, holder):
    """A fresh lock that does not read as drillctl's: the folder is refused as being written by
    "another process" (before: AttributeError, ValueError, OverflowError or KeyError)."""
    lock = tmp_path / ".out.lock"
    lock.write_text(json.dumps(holder))
    with pytest.raises(InputError, match="being written by another process"):
        FolderLock(lock, "out").acquire()
    assert lock.read_text() == json.dumps(holder)       # not taken over: it may be someone's


def test_a_folder_in_the_place_of_an_old_lock_is_one_line(tmp_path):
    lock = tmp_path / ".out.lock"
    lock.mkdir()
    (lock / "x").write_text("")
    os.utime(lock, (0, 0))                              # old: taken for stale, but it cannot be removed
    with pytest.raises(InputError, match="cannot take the lock"):
        FolderLock(lock, "out").acquire()


def test_a_run_of_some_of_the_scenarios_controllers_is_not_vouched_for(tmp_path):
    """A run made with -c (here without the LQG) is not the shipped study: reproduce and report
    refuse it, naming what it left out, and do not take it for a stale run to replace."""
    from drillctl.paper.execute import _stale_only, vouch_run
    from drillctl.scenario import load_scenario

    scn = load_scenario(str(ROOT / "scenarios" / "single_friction.yaml"))
    yaml_text = scn.to_yaml()
    names = [c.name for c in scn.controllers]
    assert "lqg" in names and len(names) >= 2
    folder = tmp_path / "r"
    from drillctl.io.provenance import code_fingerprint, sha256_text

    base = {"overrides": [], "scenario_sha256": sha256_text(yaml_text), "code_fingerprint": code_fingerprint(),
            "scenario": scn.name}
    _put(folder / "run.json", json.dumps({**base, "controllers": {n: "ok" for n in names if n != "lqg"}}).encode())
    assert vouch_run(folder, yaml_text) == "run without lqg (-c)"
    assert not _stale_only(folder, yaml_text)
    _put(folder / "run.json", json.dumps({**base, "controllers": {n: "ok" for n in names}}).encode())
    assert "-c" not in vouch_run(folder, yaml_text)
