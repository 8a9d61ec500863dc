"""The results folder (drillctl/io/folder.py) and the run's provenance: one complete run at a
time, replaced only on request, one writer at a time, nothing left by a failure."""
from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from drillctl.errors import InputError
from drillctl.io.folder import FolderLock, RunFolder
from drillctl.run import interrupts


def _fill(d: Path, text: str) -> None:
    (d / "summary.csv").write_text(text)


def test_a_new_folder_appears_only_when_committed(tmp_path):
    out = tmp_path / "run"
    folder = RunFolder(out)
    with folder as staging:
        _fill(staging, "new")
        assert not out.exists()                       # nothing under the final name yet
        folder.commit()
    assert (out / "summary.csv").read_text() == "new"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["run"]     # no staging, no lock left


def test_an_existing_run_is_replaced_only_with_force(tmp_path):
    out = tmp_path / "run"
    out.mkdir()
    _fill(out, "old")
    with pytest.raises(InputError, match="already holds a run.*--force"):
        with RunFolder(out):
            pass
    folder = RunFolder(out, force=True)
    with folder as staging:
        _fill(staging, "new")
        folder.commit()
    assert (out / "summary.csv").read_text() == "new" and folder.replaced
    assert sorted(p.name for p in tmp_path.iterdir()) == ["run"]


def test_a_failure_before_commit_leaves_the_previous_run(tmp_path):
    out = tmp_path / "run"
    out.mkdir()
    _fill(out, "old")
    with pytest.raises(RuntimeError):
        with RunFolder(out, force=True) as staging:
            _fill(staging, "half")
            raise RuntimeError("crash in the middle")
    assert (out / "summary.csv").read_text() == "old"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["run"]


def test_a_second_writer_is_refused_and_a_stale_lock_taken_over(tmp_path):
    out = tmp_path / "run"
    with RunFolder(out):
        with pytest.raises(InputError, match=f"being written by pid {os.getpid()}"):
            with RunFolder(out):
                pass
    # a lock whose process is gone (a SIGKILLed run) does not block the next one
    dead = subprocess.run([sys.executable, "-c", "import os; print(os.getpid())"], capture_output=True,
                          text=True).stdout.strip()
    lock = tmp_path / ".run.lock"
    import socket
    lock.write_text(json.dumps({"pid": int(dead), "host": socket.gethostname(), "command": "x", "since": "y"}))
    staging_left = tmp_path / ".run.staging-999999"
    staging_left.mkdir()
    folder = RunFolder(out)
    with folder as staging:
        assert not staging_left.exists()               # what a killed run left is removed
        _fill(staging, "new")
        folder.commit()
    assert not lock.exists()


def test_paths_that_cannot_be_a_results_folder(tmp_path):
    (tmp_path / "file").write_text("x")
    for bad in (tmp_path / "file", tmp_path / "file" / "sub"):
        with pytest.raises(InputError, match="is not a folder"):
            RunFolder(bad)
    old = Path.cwd()
    try:
        os.chdir(tmp_path)
        (tmp_path / "a.txt").write_text("x")
        with pytest.raises(InputError, match="current folder"):
            RunFolder(tmp_path, force=True)
    finally:
        os.chdir(old)


def test_lock_release_is_idempotent(tmp_path):
    lock = FolderLock(tmp_path / ".x.lock", "x")
    lock.acquire()
    lock.release()
    lock.release()
    assert not (tmp_path / ".x.lock").exists()


def test_run_json_is_the_provenance_of_the_run(tmp_path):
    from drillctl.run.scenario import run_scenario
    from drillctl.scenario import load_scenario

    scn = load_scenario("scenarios/single_friction.yaml", ["duration=0.5"])
    res = run_scenario(scn, tmp_path / "r", plots=False, progress=False, overrides=["duration=0.5"])
    meta = json.loads((tmp_path / "r" / "run.json").read_text())
    import hashlib
    # the stored scenario is the one that ran: changed by --set, so without the paper's values
    stored = scn.model_copy(update={"paper": {}}).to_yaml()
    assert meta["scenario_sha256"] == hashlib.sha256(stored.encode()).hexdigest()
    assert meta["paper_comparison"].startswith("omitted")
    assert meta["overrides"] == ["duration=0.5"] and meta["seed"] == 0
    assert meta["controllers"] == {"adaptive": "ok", "lqg": "ok"}
    assert set(meta["versions"]) >= {"python", "numpy", "scipy", "numba"}
    assert sorted(meta["files"]) == sorted(p.name for p in res.files)
    assert sorted(p.name for p in (tmp_path / "r").iterdir()) == sorted(meta["files"])


def test_an_interrupt_inside_a_kernel_is_not_recorded_as_a_failure(monkeypatch):
    """Ctrl-C inside a numba kernel surfaces as SystemError ('returned a result with an
    exception set'); with the interrupt flag set, run_controller raises KeyboardInterrupt
    instead of returning a trace with status 'error'."""
    import drillctl.run.scenario as runner_mod
    from drillctl.scenario import load_scenario

    scn = load_scenario("scenarios/single_friction.yaml", ["duration=0.1"])
    problem, ctrl = scn.to_problem(), scn.build_controllers()[0]

    def interrupted(*a, **k):
        interrupts._flag.set()
        raise SystemError("CPUDispatcher(<function advance_smooth>) returned a result with an exception set")

    monkeypatch.setattr(runner_mod, "simulate", interrupted)
    try:
        with pytest.raises(KeyboardInterrupt):
            runner_mod.run_controller(problem, ctrl)
    finally:
        interrupts._flag.clear()
    monkeypatch.setattr(runner_mod, "simulate", lambda *a, **k: (_ for _ in ()).throw(SystemError("x")))
    assert runner_mod.run_controller(problem, ctrl).status == "error"   # without an interrupt: a failure


def test_friction_modes_are_recorded_and_agree_with_the_velocities():
    """mode[k] is the friction body's mode at t_k: sticking exactly when |ω| < φ_c (checked on
    the recorded state, an independent reading of the same instants)."""
    from drillctl.run.scenario import run_controller
    from drillctl.scenario import load_scenario

    scn = load_scenario("scenarios/step_friction.yaml", ["duration=3.0"])
    problem = scn.to_problem()
    tr = run_controller(problem, scn.build_controllers()[1])        # the LQG run slips and sticks
    law = problem.frictions[0].laws[-1]
    omega = tr.x[:, problem.plant.velocity_index(problem.frictions[0].body)]
    expect = np.where(np.abs(omega) < law.phi_c, 0, np.sign(omega)).astype(np.int8)
    assert tr.modes.shape == (len(tr.t), 1)
    clear = np.abs(np.abs(omega) - law.phi_c) > 1e-9                 # away from the boundary itself
    np.testing.assert_array_equal(tr.modes[clear, 0], expect[clear])
    assert int(np.count_nonzero(np.diff(tr.modes[:, 0]))) <= tr.events


def test_the_state_axis_has_names_in_xarray(tmp_path):
    xr = pytest.importorskip("xarray")
    from drillctl.run.scenario import run_scenario
    from drillctl.scenario import load_scenario

    scn = load_scenario("scenarios/single_friction.yaml", ["duration=0.2"])
    run_scenario(scn, tmp_path / "r", plots=False, progress=False)
    ds = xr.open_dataset(tmp_path / "r" / "traces.h5", group="lqg", engine="h5netcdf")
    assert list(ds["state_label"].values) == ["phi0", "phi1", "phi2", "phi3", "dphi0", "dphi1", "dphi2",
                                              "dphi3", "T_D"]
    assert "state_label" in ds["x"].coords and ds["mode"].dims == ("time", "friction")


def test_the_report_refuses_runs_it_cannot_vouch_for(tmp_path):
    """A run changed by --set, or of a scenario file edited since, does not enter the paper table
    (drillctl report names the reason); the shipped run does."""
    from drillctl.paper.readme import load_states, unvouched
    from drillctl.paper.table import load_table
    from drillctl.run.scenario import run_scenario
    from drillctl.scenario import load_scenario

    table = load_table()
    scenarios = tmp_path / "scenarios"
    scenarios.mkdir()
    text = (Path("scenarios") / "single_friction.yaml").read_text().replace("duration: 8.0", "duration: 0.5")
    (scenarios / "single_friction.yaml").write_text(text)
    results = tmp_path / "results"

    def state():
        return load_states(table, results, results / "sweeps", scenarios)["single_friction"]

    shipped = load_scenario(scenarios / "single_friction.yaml")
    run_scenario(shipped, results / "single_friction", plots=False, progress=False)
    assert state().data is not None and not state().refused
    changed = load_scenario(scenarios / "single_friction.yaml", ["noise.variance=200"])
    res = run_scenario(changed, results / "single_friction", plots=False, progress=False, force=True,
                       overrides=["noise.variance=200"])
    assert not any(c.startswith("paper_") for c in res.summary.columns)   # no paper comparison
    st = state()
    assert st.data is None and "--set noise.variance=200" in st.refused
    run_scenario(shipped, results / "single_friction", plots=False, progress=False, force=True)
    (scenarios / "single_friction.yaml").write_text(text.replace("T_B: 190.0", "T_B: 191.0"))
    assert "differs" in state().refused
    assert "single_friction" in unvouched(load_states(table, results, results / "sweeps", scenarios), runs=True)


# ---- no output target destroys input (issue #23) --------------------------------------------
def _tree(d: Path) -> dict[str, bytes]:
    """Every file under ``d``, by its path relative to ``d``, with its bytes."""
    return {str(p.relative_to(d)): p.read_bytes() for p in sorted(d.rglob("*")) if p.is_file()}


def _short_scenario(path: Path) -> Path:
    import yaml

    data = yaml.safe_load((Path(__file__).resolve().parents[2] / "scenarios" / "step_friction.yaml").read_text())
    data.update(duration=0.3)
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(yaml.safe_dump(data))
    return path


def _cli(*args: str):
    from typer.testing import CliRunner

    from drillctl.cli import app

    return CliRunner().invoke(app, [*args])


@pytest.fixture(scope="module")
def one_run(tmp_path_factory) -> Path:
    """A real run folder (step_friction for 0.3 s, the LQG only, no figures)."""
    root = tmp_path_factory.mktemp("one_run")
    scn = _short_scenario(root / "short.yaml")
    res = _cli("run", str(scn), "--out", str(root / "run"), "-c", "lqg", "--no-plots", "--no-progress", "--quiet")
    assert res.exit_code == 0, res.output
    return root / "run"


def _refused(res, folder: Path, before: dict[str, bytes], why: str) -> None:
    assert res.exit_code == 2, res.output
    assert f"{folder}" in res.output and "refused" in res.output and why in res.output, res.output
    assert _tree(folder) == before


def test_run_force_refuses_the_folder_of_the_scenario_it_runs(tmp_path):
    scn = _short_scenario(tmp_path / "inner" / "base.yaml")
    before = _tree(tmp_path / "inner")
    res = _cli("run", str(scn), "--out", str(tmp_path / "inner"), "--force", "--no-plots", "--no-progress")
    _refused(res, tmp_path / "inner", before, "it holds")
    # at any depth, and by the resolved paths
    deep = _short_scenario(tmp_path / "top" / "a" / "b.yaml")
    before = _tree(tmp_path / "top")
    res = _cli("run", str(deep), "--out", str(tmp_path / "top" / "a" / ".." / ".."), "--force", "--no-progress")
    assert res.exit_code == 2 and "an input of this command" in res.output and _tree(tmp_path / "top") == before


def test_run_force_refuses_a_sweep_folder_and_a_folder_of_other_files(tmp_path):
    scn = _short_scenario(tmp_path / "short.yaml")
    sweep = tmp_path / "sweep"
    (sweep / "points" / "00ab").mkdir(parents=True)
    (sweep / "sweep.json").write_text('{"name": "s"}')
    (sweep / "summary.csv").write_text("point,Jx\n0,1\n")
    (sweep / "points" / "00ab" / "row.json").write_text("{}")
    before = _tree(sweep)
    _refused(_cli("run", str(scn), "--out", str(sweep), "--force", "--no-progress"), sweep, before, "a sweep")
    mine = tmp_path / "mine"
    mine.mkdir()
    (mine / "thesis.tex").write_text("years of work")
    (mine / "summary.csv").write_text("mine too")
    before = _tree(mine)
    _refused(_cli("run", str(scn), "--out", str(mine), "--force", "--no-progress"), mine, before,
             "files that drillctl did not write (thesis.tex)")


def test_run_force_still_replaces_a_run(one_run, tmp_path):
    out = tmp_path / "run"
    import shutil

    shutil.copytree(one_run, out)
    (out / "old_figure.png").write_bytes(b"png")
    scn = _short_scenario(tmp_path / "short.yaml")
    res = _cli("run", str(scn), "--out", str(out), "-c", "adaptive", "--force", "--no-plots", "--no-progress")
    assert res.exit_code == 0, res.output
    assert sorted(_tree(out)) == ["run.json", "summary.csv", "traces.h5"]
    assert "adaptive" in (out / "summary.csv").read_text()


def test_compare_refuses_an_output_that_is_or_holds_or_lies_in_an_input(one_run, tmp_path):
    import shutil

    a, b = tmp_path / "a", tmp_path / "b"
    shutil.copytree(one_run, a)
    shutil.copytree(one_run, b)
    before = _tree(tmp_path)
    for out in (a, tmp_path, a / "figs"):
        res = _cli("compare", str(a), str(b), "--out", str(out), "--force")
        assert res.exit_code == 2 and "an input of this command" in res.output, res.output
        assert _tree(tmp_path) == before and not (a / "figs").exists()
    # an ordinary compare, then --force over its own figures
    for _ in range(2):
        res = _cli("compare", str(a), str(b), "--out", str(tmp_path / "cmp"), "--force")
        assert res.exit_code == 0, res.output
    assert _tree(a) == {k[2:]: v for k, v in before.items() if k.startswith("a/")}
    assert sorted(_tree(tmp_path / "cmp")) and all(n.endswith(".png") for n in _tree(tmp_path / "cmp"))


def test_sweep_refuses_a_run_folder_and_another_sweeps_folder(one_run, tmp_path):
    import shutil

    root = Path(__file__).resolve().parents[2]
    run = tmp_path / "run"
    shutil.copytree(one_run, run)
    before = _tree(run)
    res = _cli("sweep", str(root / "scenarios" / "sweeps" / "fig19a_horizon.yaml"), "--out", str(run), "--quiet")
    _refused(res, run, before, "a run of drillctl run (run.json)")
    other = tmp_path / "other"
    other.mkdir()
    (other / "sweep.json").write_text(json.dumps({"name": "fig18b_ts"}))
    (other / "summary.csv").write_text("point,Jx\n0,1\n")
    before = _tree(other)
    res = _cli("sweep", str(root / "scenarios" / "sweeps" / "fig19a_horizon.yaml"), "--out", str(other), "--quiet")
    _refused(res, other, before, "the sweep 'fig18b_ts'")
    from drillctl.io.folder import check_sweep_folder

    check_sweep_folder(other, "fig18b_ts")                        # its own folder: resumed
    check_sweep_folder(tmp_path / "absent", "fig18b_ts")


def test_a_rerun_replaces_the_files_its_run_json_lists(tmp_path):
    """An AR study's folder (forecast.csv besides a run's files, listed in its run.json) is
    brought up to date by a rerun, as before; a file it does not list stops the rerun."""
    import yaml

    root = Path(__file__).resolve().parents[2]
    path = tmp_path / "ar.yaml"
    path.write_text(yaml.safe_dump({
        "kind": "ar_prediction", "name": "ar", "base": str(root / "scenarios" / "single_friction.yaml"),
        "set": {"duration": 1.6}, "controller": "adaptive", "orders": [1, 2], "N": 100,
        "windows": [{"name": "w", "t_start": 1.0, "t_end": 1.6}], "file": "ar.png"}))
    out = tmp_path / "out"
    for _ in range(2):
        res = _cli("sweep", str(path), "--out", str(out), "--quiet")
        assert res.exit_code == 0, res.output
    assert "forecast.csv" in json.loads((out / "run.json").read_text())["files"]
    (out / "notes.txt").write_text("mine")
    before = _tree(out)
    _refused(_cli("sweep", str(path), "--out", str(out), "--quiet"), out, before, "(notes.txt)")


def test_the_lock_is_the_folders_whatever_the_spelling_of_its_path(tmp_path):
    """One folder, one lock: a symlink to it, a path through a symlinked parent and a path with
    '..' lead to the lock beside the folder itself (not beside the symlink)."""
    real = tmp_path / "a" / "real"
    real.mkdir(parents=True)
    (tmp_path / "link").symlink_to(real)
    (tmp_path / "alias").symlink_to(tmp_path / "a")
    lock = tmp_path / "a" / ".real.lock"
    for spelling in (real, tmp_path / "link", tmp_path / "alias" / "real", tmp_path / "a" / ".." / "a" / "real"):
        assert FolderLock.of(spelling).path == lock, spelling
    assert FolderLock.of(tmp_path / "alias" / "new").path == tmp_path / "a" / ".new.lock"   # not there yet
    with RunFolder(real):
        with pytest.raises(InputError, match=f"being written by pid {os.getpid()}"):
            with RunFolder(tmp_path / "link", force=True):
                pass


def test_a_second_sweep_or_run_into_a_symlink_of_the_folder_is_refused_naming_the_holder(tmp_path):
    """A sweep into a symlink of a folder another sweep holds exits 2 naming the holder and
    changes nothing there (before, its lock was beside the symlink and it went ahead); so does a
    run."""
    from typer.testing import CliRunner

    from drillctl.cli import app

    root = Path(__file__).resolve().parents[2]
    sweep = tmp_path / "s.yaml"
    sweep.write_text(f"kind: sweep\nname: tiny\nbase: {root / 'scenarios' / 'single_friction.yaml'}\n"
                     "store: summary\nset: {duration: 0.3, paper: {}, controllers: [{name: lqr, kind: lqr}]}\n"
                     "grid:\n  - {name: w, path: omega_d, values: [8.0, 12.0]}\n")
    real, link = tmp_path / "real", tmp_path / "link"
    runner = CliRunner()
    assert runner.invoke(app, ["sweep", str(sweep), "--out", str(real), "--no-progress", "--jobs", "1"]).exit_code == 0
    link.symlink_to(real)
    before = {p.name: p.read_bytes() for p in real.iterdir()}
    run_real, run_link = tmp_path / "run", tmp_path / "run_link"
    run_real.mkdir()
    run_link.symlink_to(run_real)
    holders = [FolderLock.of(real), FolderLock.of(run_real)]        # what the first sweep and run hold
    for h in holders:
        h.acquire()
    try:
        res = runner.invoke(app, ["sweep", str(sweep), "--out", str(link), "--no-progress", "--jobs", "1",
                                  "--retry-failed"])
        assert res.exit_code == 2 and f"being written by pid {os.getpid()}" in res.output, res.output
        res = runner.invoke(app, ["run", str(root / "scenarios" / "single_friction.yaml"), "--out", str(run_link),
                                  "--no-progress", "--no-plots", "--set", "duration=0.1"])
        assert res.exit_code == 2 and f"being written by pid {os.getpid()}" in res.output, res.output
    finally:
        for h in holders:
            h.release()
    assert {p.name: p.read_bytes() for p in real.iterdir()} == before and not any(run_real.iterdir())


def test_a_folder_of_someone_elses_files_is_refused_without_offering_force(tmp_path):
    """--force would refuse it too (it replaces only what drillctl wrote), so the message without
    --force must not offer it."""
    out = tmp_path / "notes"
    out.mkdir()
    (out / "notes.txt").write_text("mine")
    for force in (False, True):
        with pytest.raises(InputError) as err:
            with RunFolder(out, force=force):
                pass
        assert "did not write (notes.txt)" in str(err.value) and "--force" not in str(err.value)
    assert (out / "notes.txt").read_text() == "mine"
