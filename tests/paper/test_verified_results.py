"""Finished results are verified before they are trusted (issue #23, item 3): each run and each
sweep point records the sha256 of every file it wrote; a sweep recomputes a point whose files
no longer match, ``drillctl report`` refuses a damaged run or point naming the file (exit 2),
``drillctl reproduce`` recomputes it."""
from __future__ import annotations

import hashlib
import json
import shutil
import subprocess
import sys
from pathlib import Path

import pandas as pd
import pytest
import yaml
from typer.testing import CliRunner

from drillctl.cli import app

ROOT = Path(__file__).resolve().parents[2]
EXE = str(Path(sys.executable).with_name("drillctl"))
TIMING = ["ctrl_us", "wall_s"]


def _cli(*args: str):
    return CliRunner().invoke(app, [*args])


def _sha(path: Path) -> str:
    return hashlib.sha256(path.read_bytes()).hexdigest()


def _sweep_file(tmp_path: Path) -> Path:
    path = tmp_path / "s.yaml"
    path.write_text(yaml.safe_dump({
        "kind": "sweep", "name": "small", "base": str(ROOT / "scenarios" / "single_friction.yaml"), "seed": 11,
        "set": {"duration": 0.4}, "grid": [{"name": "g", "path": "noise.variance", "values": [1.0, 50.0]}]}))
    return path


def _points(out: Path) -> list[Path]:
    return sorted(p for p in (out / "points").iterdir() if p.is_dir())


def _numbers(csv: Path) -> pd.DataFrame:
    return pd.read_csv(csv).drop(columns=TIMING, errors="ignore")


@pytest.fixture(scope="module")
def small_sweep(tmp_path_factory) -> tuple[Path, Path]:
    """A finished sweep of 2 short points (its file, its folder)."""
    root = tmp_path_factory.mktemp("verified")
    path = _sweep_file(root)
    res = _cli("sweep", str(path), "--out", str(root / "sw"), "--jobs", "1", "--no-progress", "--no-plots")
    assert res.exit_code == 0, res.output
    return path, root / "sw"


def _copy(small_sweep, tmp_path: Path) -> tuple[Path, Path]:
    path, out = small_sweep
    shutil.copytree(out, tmp_path / "sw")
    return path, tmp_path / "sw"


def test_a_run_records_the_sha256_of_every_file_it_wrote(tmp_path):
    scn = tmp_path / "short.yaml"
    data = yaml.safe_load((ROOT / "scenarios" / "step_friction.yaml").read_text())
    scn.write_text(yaml.safe_dump({**data, "duration": 0.3}))
    res = _cli("run", str(scn), "--out", str(tmp_path / "run"), "-c", "lqg", "--no-progress", "--quiet")
    assert res.exit_code == 0, res.output
    meta = json.loads((tmp_path / "run" / "run.json").read_text())
    files = sorted(p.name for p in (tmp_path / "run").iterdir() if p.name != "run.json")
    assert "traces.h5" in files and any(f.endswith(".png") for f in files)
    assert meta["sha256"] == {f: _sha(tmp_path / "run" / f) for f in files}
    assert sorted(meta["files"]) == sorted([*files, "run.json"])


def test_a_point_records_the_sha256_of_its_files(small_sweep):
    _, out = small_sweep
    for d in _points(out):
        meta = json.loads((d / "point.json").read_text())
        assert meta["sha256"] == {f: _sha(d / f) for f in ("summary.csv", "traces.h5")}


def test_resume_recomputes_a_truncated_and_an_edited_point(small_sweep, tmp_path):
    path, out = _copy(small_sweep, tmp_path)
    before = _numbers(out / "summary.csv")
    a, b = _points(out)
    (a / "traces.h5").write_bytes(b"")                             # truncated to 0 bytes
    rows = pd.read_csv(b / "summary.csv")
    rows.loc[0, "Jx"] = 1e9                                        # edited by hand
    rows.to_csv(b / "summary.csv", index=False)
    dry = _cli("sweep", str(path), "--out", str(out), "--dry-run")
    assert dry.exit_code == 0 and "done: 0 (0 failed), invalid: 0, to run: 2" in dry.output, dry.output
    assert f"{a / 'traces.h5'} was changed after drillctl wrote it (0 bytes" in dry.output
    assert f"{b / 'summary.csv'} was changed after drillctl wrote it" in dry.output
    res = _cli("sweep", str(path), "--out", str(out), "--jobs", "1", "--no-progress", "--no-plots")
    assert res.exit_code == 0 and "ran 2 points, skipped 0 finished" in res.output, res.output
    pd.testing.assert_frame_equal(_numbers(out / "summary.csv"), before)
    assert (a / "traces.h5").stat().st_size > 0 and 1e9 not in pd.read_csv(b / "summary.csv")["Jx"].tolist()
    again = _cli("sweep", str(path), "--out", str(out), "--dry-run")
    assert "done: 2 (0 failed), invalid: 0, to run: 0" in again.output, again.output


def test_a_point_without_its_files_sha256_is_computed_again(small_sweep, tmp_path):
    """point.json written by a drillctl that recorded no sha256: not trusted."""
    path, out = _copy(small_sweep, tmp_path)
    d = _points(out)[0]
    meta = json.loads((d / "point.json").read_text())
    del meta["sha256"]
    (d / "point.json").write_text(json.dumps(meta))
    dry = _cli("sweep", str(path), "--out", str(out), "--dry-run")
    assert "to run: 1" in dry.output and "records no sha256 of its files" in dry.output, dry.output


def test_the_report_refuses_an_edited_sweep_point_naming_the_file(small_sweep, tmp_path):
    """vouch_sweep (what report and reproduce use) on a point whose Jx was set to 1e9 by hand:
    refused as damaged, naming the file, with no data to judge."""
    from drillctl.paper.execute import DAMAGED, vouch_sweep
    from drillctl.sweep import load_study

    path, out = _copy(small_sweep, tmp_path)
    study = load_study(path)
    why, data = vouch_sweep(out, study)
    assert why == "" and len(data) == 4
    top = pd.read_csv(out / "summary.csv")                       # the sweep's own table: never read back
    top.loc[0, "Jx"] = 1e9
    top.to_csv(out / "summary.csv", index=False)
    why, again = vouch_sweep(out, study)
    assert why == "" and again["Jx"].tolist() == data["Jx"].tolist() and 1e9 not in again["Jx"].tolist()
    d = _points(out)[1]
    rows = pd.read_csv(d / "summary.csv")
    rows.loc[0, "Jx"] = 1e9
    rows.to_csv(d / "summary.csv", index=False)
    why, data = vouch_sweep(out, study)
    assert data is None and why.startswith(DAMAGED) and f"{d / 'summary.csv'} was changed" in why


def _short_tree(tmp_path: Path) -> tuple[Path, Path]:
    scenarios = tmp_path / "scenarios"
    scenarios.mkdir()
    text = (ROOT / "scenarios" / "single_friction.yaml").read_text().replace("duration: 8.0", "duration: 0.5")
    (scenarios / "single_friction.yaml").write_text(text)
    return scenarios, tmp_path / "results"


def test_the_report_refuses_a_damaged_run_naming_the_file(tmp_path):
    from drillctl.paper.readme import load_states
    from drillctl.paper.table import load_table
    from drillctl.run.scenario import run_scenario
    from drillctl.scenario import load_scenario

    scenarios, results = _short_tree(tmp_path)
    run_scenario(load_scenario(scenarios / "single_friction.yaml"), results / "single_friction", plots=False,
                 progress=False)

    def state():
        return load_states(load_table(), results, results / "sweeps", scenarios)["single_friction"]

    assert state().data is not None
    traces = results / "single_friction" / "traces.h5"
    traces.write_bytes(traces.read_bytes()[:100])                  # cut short
    st = state()
    assert st.data is None and st.damaged and f"{traces} was changed after drillctl wrote it (100 bytes" in st.refused
    res = _cli("report", "--results", str(results), "--sweeps", str(tmp_path / "none"),
               "--scenarios", str(scenarios))
    assert res.exit_code == 2 and f"{traces} was changed after drillctl wrote it" in res.output, res.output


def test_report_exits_2_naming_damaged_results_and_keeps_their_rows(tmp_path, monkeypatch):
    """Every other study fine, one sweep damaged: the report is written for the others, the damaged
    study's rows are kept as the README has them (not judged), and the command exits 2 naming it."""
    import drillctl.paper.readme as readme_mod
    from drillctl.paper.execute import DAMAGED, StudyState
    from drillctl.paper.readme import SWEEP_BEGIN, SWEEP_END
    from drillctl.paper.table import load_table

    table = load_table()
    H = [round(0.05 * i, 10) for i in range(1, 61)]
    good = pd.DataFrame({"point": range(60), "T_horizon": H, "controller": "adaptive", "Jx": 90.0,
                         "converged": True, "status": "ok"})
    states = {sid: StudyState(sid, e, tmp_path / sid) for sid, e in table.studies.items()}
    states["fig19a_horizon"].data = good
    bad = tmp_path / "fig18b_ts" / "points" / "ab" / "summary.csv"
    states["fig18b_ts"].refused = f"{DAMAGED}{bad} was changed after drillctl wrote it"
    monkeypatch.setattr(readme_mod, "load_states", lambda *a, **k: states)
    readme = tmp_path / "README.md"
    before = (ROOT / "README.md").read_text()
    readme.write_text(before)
    (tmp_path / "sweeps").mkdir()
    res = _cli("report", "--results", str(tmp_path / "none"), "--sweeps", str(tmp_path / "sweeps"),
               "--readme", str(readme))
    assert res.exit_code == 2, res.output
    assert f"{bad} was changed after drillctl wrote it" in res.output and "fig18b_ts" in res.output
    old = before.split(SWEEP_BEGIN)[1].split(SWEEP_END)[0].splitlines()
    new = readme.read_text().split(SWEEP_BEGIN)[1].split(SWEEP_END)[0].splitlines()
    assert [r for r in old if "(Fig 18b)" in r] == [r for r in new if "(Fig 18b)" in r] != []


@pytest.mark.slow
def test_reproduce_recomputes_a_damaged_run(tmp_path):
    shutil.copytree(ROOT / "scenarios", tmp_path / "scenarios")
    shutil.copytree(ROOT / "results/reference", tmp_path / "results/reference")

    def reproduce():
        return subprocess.run([EXE, "reproduce", "--quick", "--study", "single_friction"], cwd=tmp_path,
                              capture_output=True, text=True, timeout=400)

    first = reproduce()
    assert first.returncode == 0, first.stderr[-2000:]
    folder = tmp_path / "results/reproduction-quick/single_friction"
    report = (folder.parent / "REPORT.md").read_bytes()
    (folder / "traces.h5").write_bytes(b"")
    again = reproduce()
    assert again.returncode == 0, again.stderr[-2000:]
    assert "study single_friction: ran in" in again.stdout
    meta = json.loads((folder / "run.json").read_text())
    assert meta["sha256"]["traces.h5"] == _sha(folder / "traces.h5")
    assert (folder.parent / "REPORT.md").read_bytes() == report


@pytest.mark.slow      # ~7 s: a Dask scheduler (make test's time on 2 CPUs)
def test_a_dask_scheduler_without_workers_ends_the_sweep_keeping_nothing_lost(small_sweep, tmp_path, monkeypatch):
    """After connecting, no Dask operation waits for good: a scheduler with no worker (none
    started, or all died) ends the sweep after DASK_NO_WORKER_TIMEOUT with a SweepError naming
    the scheduler; the folder's finished points are kept and the lock released."""
    pytest.importorskip("distributed")
    import threading

    from distributed import LocalCluster

    import drillctl.sweep.engines as engines_mod
    from drillctl.errors import SweepError
    from drillctl.sweep import load_study, plan_sweep, run_sweep

    monkeypatch.setattr(engines_mod, "DASK_NO_WORKER_TIMEOUT", 3.0)
    path, out = _copy(small_sweep, tmp_path)
    a = _points(out)[0]
    (a / "traces.h5").write_bytes(b"")                      # one point to compute again
    kept = (_points(out)[1] / "point.json").read_bytes()
    cluster = LocalCluster(n_workers=0, processes=False, dashboard_address=None)
    try:
        plan = plan_sweep(load_study(path), out)
        errors: list[BaseException] = []

        def sweep() -> None:
            try:
                run_sweep(plan, engine="dask", scheduler=cluster.scheduler_address, progress=False, plots=False)
            except BaseException as e:          # noqa: BLE001 - looked at below
                errors.append(e)

        thread = threading.Thread(target=sweep, daemon=True)
        thread.start()
        thread.join(60)
        assert not thread.is_alive(), "the sweep still waits for a worker after 60 s"
        assert len(errors) == 1 and isinstance(errors[0], SweepError), errors
        assert f"no Dask worker at {cluster.scheduler_address} for 3 s" in str(errors[0])
    finally:
        cluster.close()
    assert (_points(out)[1] / "point.json").read_bytes() == kept
    assert not (out.parent / f".{out.name}.lock").exists()
