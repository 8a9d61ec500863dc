"""Sampled sweeps and the atlas (issue #26): the sample's mapping, the first-order indices against
closed forms, the summary store (journal and Parquet), resume after SIGKILL to the same Parquet
content, the Dask engine's identical numbers, the dry run of a 10^5-point plan, and the atlas's
tables against the summary they come from."""
from __future__ import annotations

import itertools
import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
import yaml
from typer.testing import CliRunner

from drillctl.analysis.stats import bin_codes, first_order_index
from drillctl.cli import app
from drillctl.sweep import load_study, plan_sweep, store
from drillctl.sweep.sampling import ParameterSpec, unit_sample

ROOT = Path(__file__).resolve().parents[2]
runner = CliRunner()

CONTROLLERS = [{"name": "adaptive", "kind": "adaptive"}, {"name": "lqg", "kind": "lqg"},
               {"name": "lqr", "kind": "lqr"}]
ATLAS = {
    "kind": "sweep", "name": "mini", "base": str(ROOT / "scenarios" / "atlas_base.yaml"), "seed": 5,
    "set": {"duration": 0.6, "controllers": CONTROLLERS},
    "sample": {"method": "sobol", "n": 8, "parameters": [
        {"name": "frictions", "path": "friction", "labels": ["one", "two"], "values": [
            [{"body": 3, "stages": [{"T_C": 60.0, "T_B": 190.0, "c_v": 0.05, "f_T": 0.001, "phi_c": 1e-4},
                                    {"t_start": 0.3, "T_C": 60.0, "T_B": 190.0, "c_v": 0.05, "f_T": 0.001,
                                     "phi_c": 1e-4}]}],
            [{"body": 3, "stages": [{"T_C": 60.0, "T_B": 190.0, "c_v": 0.05, "f_T": 0.001, "phi_c": 1e-4},
                                    {"t_start": 0.3, "T_C": 60.0, "T_B": 190.0, "c_v": 0.05, "f_T": 0.001,
                                     "phi_c": 1e-4}]},
             {"body": 2, "stages": [{"T_C": 100.0, "T_B": 160.0, "c_v": 0.05, "f_T": 0.001, "phi_c": 1e-4}]}]]},
        {"name": "T_C", "path": "friction.0.stages.0.T_C", "low": 20.0, "high": 200.0},
        {"name": "c_v", "path": "friction.0.stages.0.c_v", "low": 0.01, "high": 0.25, "scale": "log"},
        {"name": "g", "path": "noise.variance", "low": 0.0, "high": 200.0}]},
}


def _write(tmp_path: Path, spec: dict, name: str = "atlas") -> Path:
    f = tmp_path / f"{name}.yaml"
    f.write_text(yaml.safe_dump(spec))
    return f


def _sweep(f: Path, out: Path, *args: str):
    return runner.invoke(app, ["sweep", str(f), "--out", str(out), "--no-progress", *args])


def test_a_latin_hypercube_fills_every_stratum_and_a_sobol_sample_is_seeded():
    u = unit_sample("lhs", 3, 50, seed=9)
    for j in range(3):
        assert sorted(np.floor(u[:, j] * 50).astype(int)) == list(range(50))
    a, b, c = unit_sample("sobol", 4, 100, 1), unit_sample("sobol", 4, 100, 1), unit_sample("sobol", 4, 100, 2)
    assert np.array_equal(a, b) and not np.array_equal(a, c) and a.shape == (100, 4)
    assert ((a >= 0) & (a < 1)).all()


def test_parameters_map_the_unit_interval_linearly_logarithmically_and_onto_choices():
    u = np.array([0.0, 0.5, 0.999999])
    lin = ParameterSpec(name="x", low=2.0, high=4.0).at(u)
    log = ParameterSpec(name="y", low=0.01, high=1.0, scale="log").at(u)
    pick = ParameterSpec(name="z", values=["a", "b", "c"]).at(np.array([0.0, 0.34, 0.67, 0.999]))
    assert lin[:2] == [2.0, 3.0] and abs(lin[2] - 4.0) < 1e-5
    assert log[:2] == [0.01, 0.1] and abs(log[2] - 1.0) < 1e-5       # the geometric middle
    assert pick == ["a", "b", "c", "c"]
    with pytest.raises(ValueError, match="low > 0"):
        ParameterSpec(name="y", low=0.0, high=1.0, scale="log")
    with pytest.raises(ValueError, match="labels"):
        ParameterSpec(name="z", values=[1, 2], labels=["one"])


def test_the_first_order_index_recovers_the_ishigami_functions_known_indices():
    """Ishigami (a = 7, b = 0.1) on [-pi, pi]^3: S1 = 0.3139, S2 = 0.4424, S3 = 0 (x3 acts only
    with x1), a closed form independent of the estimator (Ishigami & Homma 1990)."""
    x = (unit_sample("lhs", 3, 40000, seed=11) * 2 - 1) * np.pi
    y = np.sin(x[:, 0]) + 7 * np.sin(x[:, 1]) ** 2 + 0.1 * x[:, 2] ** 4 * np.sin(x[:, 0])
    s = [first_order_index(bin_codes(x[:, j], 20), y) for j in range(3)]
    assert abs(s[0] - 0.3139) < 0.02 and abs(s[1] - 0.4424) < 0.02 and abs(s[2]) < 0.01
    # noise unrelated to the output: no index beyond its sampling error
    assert abs(first_order_index(bin_codes(np.random.default_rng(3).random(40000), 20), y)) < 0.005


def test_a_sampled_point_sets_its_values_and_a_labelled_choice_sets_the_value_it_names(tmp_path):
    study = load_study(_write(tmp_path, ATLAS))
    plan = plan_sweep(study, tmp_path / "out")
    points = list(plan.points())
    assert len(points) == 8 == plan.n_points
    from drillctl.sweep.plan import Resolution

    resolve = Resolution(study, plan.controllers)
    for p in points:
        q = resolve(p)
        fr = q.scenario["friction"]
        assert len(fr) == {"one": 1, "two": 2}[p.values["frictions"]]
        assert fr[0]["stages"][0]["T_C"] == p.values["T_C"] and q.scenario["noise"]["variance"] == p.values["g"]
        assert 20.0 <= p.values["T_C"] <= 200.0 and 0.01 <= p.values["c_v"] <= 0.25
    assert {p.values["frictions"] for p in points} == {"one", "two"}


def test_the_journal_drops_a_partial_line_and_the_store_reads_a_point_once(tmp_path):
    j = store.Journal(tmp_path)
    j.append("p1", 1, "k1", [{"controller": "a", "Jx": 1.0, "status": "ok", "wall_s": 3.0}])
    j.append("p0", 0, "k0", [{"controller": "a", "Jx": float("nan"), "status": "diverged"}])
    j.close()
    with open(tmp_path / store.JOURNAL, "ab") as fh:
        fh.write(b'{"point_id": "p2", "point": 2, "scen')          # a writer killed mid-line
    assert store.recorded(tmp_path) == {"p1": ("k1", False), "p0": ("k0", True)}
    j = store.Journal(tmp_path)                                    # ends the partial line first
    j.append("p1", 1, "k1b", [{"controller": "a", "Jx": 2.0, "status": "ok"}])
    j.close()
    table = store.read_table(tmp_path)
    assert table["point"].tolist() == [0, 1] and table["Jx"].tolist()[1] == 2.0   # newest, in order
    assert "wall_s" not in table and np.isnan(table["Jx"][0])
    store.compact(tmp_path, {"p0": 1, "p1": 0}, ["point", "point_id"], n_points=3)   # p0 and p1 swapped places
    assert (tmp_path / store.JOURNAL).read_bytes() == b""
    assert store.recorded(tmp_path) == {"p1": ("k1b", False), "p0": ("k0", True)}
    assert store.read_table(tmp_path)["point_id"].tolist() == ["p1", "p0"]           # renumbered, in order
    store.compact(tmp_path, {"p1": 0}, ["point", "point_id"], n_points=3)            # p0 is no longer a point
    assert store.read_table(tmp_path)["point_id"].tolist() == ["p1"]
    (tmp_path / store.PARQUET).write_bytes(b"PAR1 cut short")                         # damaged: computed again
    assert store.recorded(tmp_path) == {} and store.read_table(tmp_path).empty
    assert store.compact(tmp_path, {}, ["point"], n_points=3) == []                  # nothing to write


def _tamper_parquet(path: Path, point_id: str, controller: str, column: str, value) -> None:
    """Set one value of summary.parquet by hand (its row's sha256 kept), as an editor would."""
    t = pd.read_parquet(path)
    t.loc[(t["point_id"] == point_id) & (t["controller"] == controller), column] = value
    t.to_parquet(path, engine="pyarrow", index=False)


def _tamper_journal(path: Path, point_id: str, controller: str, column: str, value) -> None:
    """Set one value of a point's journal line by hand (its row's sha256 kept)."""
    lines = path.read_bytes().splitlines(keepends=True)
    for i, line in enumerate(lines):
        e = json.loads(line)
        if e["point_id"] == point_id:
            for r in e["rows"]:
                if r["controller"] == controller:
                    r[column] = value
            lines[i] = json.dumps(e).encode() + b"\n"
    path.write_bytes(b"".join(lines))


def test_a_row_edited_by_hand_is_not_trusted_and_its_point_not_recorded(tmp_path):
    """Each row carries the sha256 of its content: a value changed in the journal or in
    summary.parquet (its digest kept) leaves that point unrecorded (computed again), names the
    file and the point, and leaves every other point as it was."""
    rows = {"p0": [{"controller": "a", "Jx": 1.5, "Eu": 2, "status": "ok"},
                   {"controller": "b", "Jx": float("nan"), "status": "diverged", "message": "x"}],
            "p1": [{"controller": "a", "Jx": 3.0, "Eu": 4, "status": "ok"},
                   {"controller": "b", "Jx": 3.5, "Eu": 4, "status": "ok"}]}
    j = store.Journal(tmp_path)
    for i, (pid, r) in enumerate(rows.items()):
        j.append(pid, i, f"k{i}", r)
    j.close()
    whole = {"p0": ("k0", True), "p1": ("k1", False)}
    assert store.read_store(tmp_path).damaged == {} and store.recorded(tmp_path) == whole
    journal = tmp_path / store.JOURNAL
    untouched = journal.read_bytes()
    _tamper_journal(journal, "p1", "b", "Jx", 0.5)
    held = store.read_store(tmp_path)
    assert held.recorded() == {"p0": ("k0", True)} and list(held.damaged) == ["p1"]
    assert f"{journal}: point p1: the row of 'b' does not match its sha256" in held.damaged["p1"]
    _tamper_journal(journal, "p1", "b", "Jx", 3.5)                 # put back: trusted again
    assert store.recorded(tmp_path) == whole
    journal.write_bytes(untouched)
    store.compact(tmp_path, {"p0": 0, "p1": 1}, ["point", "point_id"], n_points=2)   # the digests sealed
    parquet = tmp_path / store.PARQUET
    assert pd.read_parquet(parquet)[store.ROW_SHA].str.fullmatch("[0-9a-f]{64}").all()
    assert store.ROW_SHA not in pd.read_csv(tmp_path / "summary.csv")
    assert store.recorded(tmp_path) == whole and store.read_store(tmp_path).damaged == {}
    for column, value in (("Jx", 2.9), ("status", "ok"), ("Eu", None), ("scenario_sha", "k9")):
        sealed = parquet.read_bytes()
        _tamper_parquet(parquet, "p0" if column != "Eu" else "p1", "a" if column != "status" else "b",
                        column, value)
        held = store.read_store(tmp_path)
        pid = "p1" if column == "Eu" else "p0"
        assert set(held.recorded()) == {"p0", "p1"} - {pid}, column
        assert held.damaged[pid].startswith(f"{parquet}: point {pid}: the row of "), held.damaged
        parquet.write_bytes(sealed)
    # sealed: while its bytes are the seal's, its rows are not checked again (10^5 points: seconds)
    with pytest.MonkeyPatch.context() as mp:
        mp.setattr(store, "_row_damage", lambda *a: pytest.fail("a sealed row checked again"))
        assert store.recorded(tmp_path) == whole
        (tmp_path / store.SEAL).write_text("0" * 64 + "  summary.parquet\n")      # a seal of other bytes
        mp.setattr(store, "_row_damage", lambda *a: "checked")
        assert store.recorded(tmp_path) == {}
    # a newer journal line of the point replaces the tampered row: trusted again
    _tamper_parquet(parquet, "p0", "a", "Jx", 2.9)
    j = store.Journal(tmp_path)
    j.append("p0", 0, "k0", rows["p0"])
    j.close()
    assert store.recorded(tmp_path) == whole and store.read_store(tmp_path).damaged == {}
    # a damaged-but-parseable journal line: not trusted, nothing raised
    journal.write_bytes(b'{"point_id": "p1", "point": "one", "scenario_sha": "k1", "rows": []}\n'
                        b'{"point_id": "p0", "point": 0, "scenario_sha": "k0", "rows": [7]}\n')
    held = store.read_store(tmp_path)
    assert held.recorded() == {} and "no point of type int" in held.damaged["p1"], held.damaged
    assert "is not a controller's" in held.damaged["p0"]


def test_an_atlas_runs_resumes_and_writes_its_tables_from_its_summary(tmp_path):
    f, out = _write(tmp_path, ATLAS), tmp_path / "out"
    res = _sweep(f, out, "--jobs", "1")
    assert res.exit_code == 0, res.output
    for name in ("summary.parquet", "summary.csv", "wins.csv", "binned.csv", "outcomes.csv", "sensitivity.csv",
                 "headline.md", "atlas_lqg.png", "atlas_lqr.png"):
        assert (out / name).is_file(), name
    assert not (out / "points").exists()                           # no folder per point
    table = pd.read_parquet(out / "summary.parquet")
    assert len(table) == 24 and (table["status"] == "ok").all()
    # the win table against a count made here from the summary
    wide = table.pivot(index="point_id", columns="controller", values="Jx")
    wins = pd.read_csv(out / "wins.csv").set_index("rival")
    for rival in ("lqg", "lqr"):
        assert wins.loc[rival, "wins"] == int((wide["adaptive"] < wide[rival]).sum())
        assert wins.loc[rival, "n"] == 8
    assert f"{100 * wins.loc['lqg', 'win_rate']:.1f} %" in (out / "headline.md").read_text()
    first = (out / "summary.parquet").read_bytes()
    res = _sweep(f, out, "--jobs", "1")
    assert res.exit_code == 0 and "ran 0 points, skipped 8 finished" in res.output, res.output
    assert (out / "summary.parquet").read_bytes() == first       # the same bytes
    (out / "atlas.json").unlink()
    (out / "atlas.json").mkdir()                                  # a folder where the atlas writes a file
    res = _sweep(f, out, "--jobs", "1")
    assert res.exit_code == 2 and isinstance(res.exception, (SystemExit, type(None))), res.output
    assert "cannot write into" in res.output and "atlas.json" in res.output and "points are kept" in res.output
    assert (out / "summary.parquet").read_bytes() == first


def test_a_tampered_row_is_computed_again_on_resume_and_the_atlas_is_the_untouched_ones(tmp_path):
    """A Jx set by hand in summary.parquet, then in a journal line left by a killed sweep (each
    with its row's sha256 kept): the headline is refused naming the file and point, a resume
    computes that point alone again, and summary.parquet, wins.csv and the headline are those of
    the untouched run."""
    from drillctl.sweep.atlas import vouched_headline

    f, out = _write(tmp_path, ATLAS), tmp_path / "out"
    assert _sweep(f, out, "--jobs", "1").exit_code == 0
    ref = {n: (out / n).read_bytes() for n in ("summary.parquet", "wins.csv", "headline.md")}
    table = pd.read_parquet(out / "summary.parquet")
    wide = table.pivot(index="point_id", columns="controller", values="Jx")
    pid = wide.index[0]                         # make adaptive lose to lqg where it won, or win where it lost
    forged = wide.loc[pid, "lqg"] * (10.0 if wide.loc[pid, "adaptive"] < wide.loc[pid, "lqg"] else 0.1)
    _tamper_parquet(out / "summary.parquet", pid, "adaptive", "Jx", forged)
    text, why = vouched_headline(out, f)
    assert text is None and f"{out / store.PARQUET}: point {pid}: the row of 'adaptive' does not match" in why
    res = _sweep(f, out, "--jobs", "1")
    assert res.exit_code == 0 and "ran 1 points, skipped 7 finished" in res.output, res.output
    assert f"to run again: {out / store.PARQUET}: point {pid}:" in res.output
    assert {n: (out / n).read_bytes() for n in ref} == ref
    assert vouched_headline(out, f) == (ref["headline.md"].decode().strip(), "")
    # the journal a killed sweep leaves (its rows as the sweep wrote them), one line edited
    j = store.Journal(out)
    for (p, i, sha), g in table.groupby(["point_id", "point", "scenario_sha"], sort=False):
        j.append(p, int(i), sha, [{k: v for k, v in r.items() if k not in ("point_id", "point", "scenario_sha",
                                                                          store.ROW_SHA)}
                                  for r in g.to_dict("records")])
    j.close()
    (out / "summary.parquet").unlink()
    _tamper_journal(out / store.JOURNAL, pid, "adaptive", "Jx", forged)
    res = _sweep(f, out, "--jobs", "1")
    assert res.exit_code == 0 and "ran 1 points, skipped 7 finished" in res.output, res.output
    assert f"to run again: {out / store.JOURNAL}: point {pid}:" in res.output
    assert {n: (out / n).read_bytes() for n in ref} == ref


def test_a_damaged_but_parseable_journal_line_is_computed_again_not_a_traceback(tmp_path):
    """A journal line that is JSON but not of the store's shape (a point index that is text, a
    row that is a number) blocked every later resume with a traceback; now its point is run
    again, named, and the summary is the untouched run's."""
    f = _write(tmp_path, {"kind": "sweep", "name": "tiny", "base": str(ROOT / "scenarios" / "single_friction.yaml"),
                          "store": "summary", "set": {"duration": 0.3, "paper": {},
                                                      "controllers": [{"name": "lqr", "kind": "lqr"}]},
                          "grid": [{"name": "w", "path": "omega_d", "values": [8.0, 12.0]}]})
    out = tmp_path / "out"
    assert _sweep(f, out, "--jobs", "1").exit_code == 0
    ref = pd.read_parquet(out / store.PARQUET)
    pid = ref["point_id"].iloc[1]
    for line in (f'{{"point_id": "{pid}", "point": "one", "scenario_sha": "x", "rows": []}}',
                 f'{{"point_id": "{pid}", "point": 1, "scenario_sha": "x", "rows": [7]}}'):
        (out / store.JOURNAL).write_text(line + "\n")
        res = _sweep(f, out, "--jobs", "1")
        assert res.exit_code == 0 and "ran 1 points, skipped 1 finished" in res.output, res.output
        assert f"to run again: {out / store.JOURNAL}: point {pid}: " in res.output
        pd.testing.assert_frame_equal(pd.read_parquet(out / store.PARQUET), ref)


@pytest.mark.slow
def test_a_full_disk_in_a_summary_only_sweep_is_exit_2_and_the_finished_points_are_kept(tmp_path):
    """Files limited to 3000 bytes (RLIMIT_FSIZE: EFBIG, as ENOSPC would be) while the journal
    grows: was a traceback; now exit 2 saying so, and a rerun with room keeps the points the
    journal holds whole and computes the rest."""
    import resource

    f = _write(tmp_path, {"kind": "sweep", "name": "tiny", "base": str(ROOT / "scenarios" / "single_friction.yaml"),
                          "store": "summary", "set": {"duration": 0.3, "paper": {},
                                                      "controllers": [{"name": "lqr", "kind": "lqr"}]},
                          "grid": [{"name": "w", "path": "omega_d", "values": [8.0, 9.0, 10.0, 11.0, 12.0, 13.0]}]})
    out = tmp_path / "out"

    def small_files():
        resource.setrlimit(resource.RLIMIT_FSIZE, (3000, 3000))

    proc = subprocess.run([sys.executable, "-m", "drillctl", "sweep", str(f), "--out", str(out), "--jobs", "1",
                           "--no-progress"], preexec_fn=small_files, capture_output=True, text=True, timeout=120)
    assert proc.returncode == 2, proc.stderr
    assert f"cannot write into {out}: File too large; the finished points are kept" in proc.stderr
    assert "Traceback" not in proc.stderr
    kept = len(store.recorded(out))
    assert 1 <= kept < 6
    res = _sweep(f, out, "--jobs", "1")
    assert res.exit_code == 0 and f"ran {6 - kept} points, skipped {kept} finished" in res.output, res.output
    assert pd.read_parquet(out / store.PARQUET)["point"].tolist() == list(range(6))


@pytest.mark.slow      # ~9 s (make test's time on 2 CPUs)
def test_a_killed_atlas_resumes_to_the_same_parquet_content(tmp_path):
    """SIGKILL of the sweep's process while it runs (its workers end themselves): the rerun
    computes only the points the journal lacks, and summary.parquet is the uninterrupted one's."""
    spec = {**ATLAS, "sample": {**ATLAS["sample"], "n": 24}}
    f = _write(tmp_path, spec)
    ref = tmp_path / "ref"
    assert _sweep(f, ref, "--jobs", "1").exit_code == 0
    out = tmp_path / "out"
    proc = subprocess.Popen([sys.executable, "-m", "drillctl", "sweep", str(f), "--out", str(out), "--jobs", "2",
                             "--no-progress", "--quiet"], stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    journal = out / store.JOURNAL
    deadline = time.monotonic() + 120
    while time.monotonic() < deadline and proc.poll() is None:
        if journal.exists() and journal.read_bytes().count(b"\n") >= 4:
            break
        time.sleep(0.05)
    assert proc.poll() is None, "the sweep finished before it could be killed"
    os.kill(proc.pid, signal.SIGKILL)
    proc.wait()
    kept = journal.read_bytes().count(b"\n")
    assert 4 <= kept < 24 and not (out / "summary.parquet").exists()
    res = _sweep(f, out, "--jobs", "2")
    assert res.exit_code == 0, res.output
    assert f"skipped {kept} finished" in res.output
    pd.testing.assert_frame_equal(pd.read_parquet(out / "summary.parquet"), pd.read_parquet(ref / "summary.parquet"))


def test_ctrl_c_on_a_huge_sweep_writes_what_it_finished_without_making_the_points_it_did_not_reach(
        tmp_path, monkeypatch):
    """Ctrl-C after 3 of 100 000 points: the summary of those 3 is written (numbered as the plan
    numbers them) and no other point is made (the interrupt made all 10^6 of a 10^6-point plan
    again, which took minutes); a resume skips the 3."""
    from drillctl.sweep import stream

    f = _write(tmp_path, {**ATLAS, "sample": {**ATLAS["sample"], "n": 100_000}})
    out = tmp_path / "out"
    plan = stream.plan_stream(load_study(f), out)
    made = []

    def counted(*args, **kw):
        for p in iter_points(*args, **kw):
            made.append(p.index)
            yield p

    def interrupted_engine(runner, tasks, out_dir, jobs, on_done, **kw):
        for i, task in enumerate(tasks):         # as a worker would report a point it could not compute
            on_done(task, None, RuntimeError("not computed"))
            if i == 2:
                raise KeyboardInterrupt

    iter_points = stream.iter_points
    monkeypatch.setattr(stream, "iter_points", counted)
    monkeypatch.setattr(stream, "run_engine", interrupted_engine)
    with pytest.raises(KeyboardInterrupt):
        stream.run_stream(plan, jobs=1, progress=False)
    assert made == [0, 1, 2]
    table = pd.read_parquet(out / store.PARQUET)
    assert sorted(set(table["point"])) == [0, 1, 2] and (table["status"] == "worker_error").all()
    again = stream.plan_stream(load_study(f), out)
    assert sum(again.is_done(p) for p in itertools.islice(again.points(), 5)) == 3


@pytest.mark.slow      # ~8 s: a local Dask cluster (make test's time on 2 CPUs)
def test_the_atlas_on_a_dask_local_cluster_equals_the_local_one(tmp_path):
    pytest.importorskip("distributed")
    f = _write(tmp_path, ATLAS)
    assert _sweep(f, tmp_path / "local", "--jobs", "2").exit_code == 0
    res = _sweep(f, tmp_path / "dask", "--engine", "dask", "--jobs", "2")
    assert res.exit_code == 0, res.output
    assert ((tmp_path / "dask" / "summary.parquet").read_bytes()
            == (tmp_path / "local" / "summary.parquet").read_bytes())


def test_a_dry_run_of_a_100000_point_atlas_counts_validates_its_corners_and_runs_nothing(tmp_path):
    spec = {**ATLAS, "sample": {**ATLAS["sample"], "n": 100_000}}
    spec["sample"]["parameters"] = [*ATLAS["sample"]["parameters"],
                                    {"name": "cv2", "path": "friction.0.stages.1.c_v", "low": 0.01, "high": 400.0}]
    out = tmp_path / "out"
    res = _sweep(_write(tmp_path, spec), out, "--dry-run")
    assert res.exit_code == 0, res.output
    import re

    done, to_run = map(int, re.search(r"done: (\d+) .*to run: (\d+)", res.output).groups())
    assert "100000 points" in res.output and done == 0 and to_run == 100_000
    # c_v = 400 s/rad after the switch breaks the sub-step bound: the points with c_v > 4.66 s/rad
    # (h c_v (T_B - T_C)/I > 0.5; 98.8 % of the range, so 246-256 of 256 draws at 5 sigma), and half
    # the corners, are refused
    inside, bad = map(int, re.search(r"(\d+) points drawn inside the box \((\d+) invalid\)", res.output).groups())
    assert inside == 256 and 246 <= bad < 256, res.output
    assert "its 32 corners (16 invalid)" in res.output and f"invalid: {bad + 16} of those" in res.output
    assert not out.exists()


def test_a_sample_whose_points_are_invalid_is_refused_by_validate_and_shown_by_a_dry_run(tmp_path):
    """Only the upper half of c_v after the switch, [2, 8] s/rad, crosses the sub-step bound
    (4.66 s/rad with T_B - T_C = 130 N m): the dry run finds both, validate exits 2."""
    spec = {**ATLAS, "sample": {**ATLAS["sample"], "n": 50_000}}
    spec["sample"]["parameters"] = [*ATLAS["sample"]["parameters"],
                                    {"name": "cv2", "path": "friction.0.stages.1.c_v", "low": 2.0, "high": 8.0}]
    f = _write(tmp_path, spec)
    res = _sweep(f, tmp_path / "out", "--dry-run")
    assert res.exit_code == 0 and "cv2" in res.output and "rejected by the scenario validator" in res.output
    res = runner.invoke(app, ["validate", str(f)])
    assert res.exit_code == 2 and "would be rejected by the scenario validator" in res.output, res.output
    assert "of 50000 points" in res.output


def test_only_a_complete_run_of_the_shipped_file_gives_the_readme_its_headline(tmp_path):
    from drillctl.sweep.atlas import vouched_headline

    f, out = _write(tmp_path, ATLAS), tmp_path / "out"
    assert _sweep(f, out, "--jobs", "1").exit_code == 0
    text, why = vouched_headline(out, f)
    assert why == "" and text == (out / "headline.md").read_text().strip() and "adaptive beats lqg" in text
    other = _write(tmp_path, {**ATLAS, "seed": 6}, "other")          # another file: refused
    assert vouched_headline(out, other)[0] is None and "not the shipped" in vouched_headline(out, other)[1]
    assert _sweep(f, tmp_path / "set", "--jobs", "1", "--set", "Ts=0.005").exit_code == 0
    assert "--set" in vouched_headline(tmp_path / "set", f)[1]
    # --sweep-set, even of the file's own value (the same spec): refused, here and by report
    import shutil

    shutil.copytree(out, tmp_path / "ss")
    meta = json.loads((out / "sweep.json").read_text())
    (tmp_path / "ss" / "sweep.json").write_text(json.dumps({**meta, "sweep_set": {"seed": ATLAS["seed"]}}))
    assert "--sweep-set" in vouched_headline(tmp_path / "ss", f)[1]
    from drillctl.paper.execute import _foreign_sweep
    from drillctl.sweep import load_study

    assert _foreign_sweep(tmp_path / "ss", load_study(f)) == f"swept with --sweep-set seed={ATLAS['seed']}"
    assert _foreign_sweep(out, load_study(f)) == ""
    atlas = (out / "atlas.json").read_text()
    for bad in ("[1]", "null", json.dumps({**json.loads(atlas), "headline": ["adaptive wins"]})):
        (out / "atlas.json").write_text(bad)                      # read back as the wrong type (#39)
        text, why = vouched_headline(out, f)
        assert text is None and "atlas.json" in why and "\n" not in why, why
    (out / "atlas.json").write_text(atlas)
    meta = json.loads((out / "sweep.json").read_text())
    (out / "sweep.json").write_text("[1]")
    assert vouched_headline(out, f)[0] is None and "sweep.json" in vouched_headline(out, f)[1]
    (out / "sweep.json").write_text(json.dumps({**meta, "code": "0" * 16}))   # as if older code ran it
    assert "other code" in vouched_headline(out, f)[1]


def _params(*extra: dict) -> list[dict]:
    return [*ATLAS["sample"]["parameters"][1:3], *extra]


@pytest.mark.parametrize("sample, why", [
    ({"n": 4, "parameters": _params({"name": "x", "path": "friction.0.stages.0.T_Cx", "low": 1.0, "high": 2.0})},
     "T_Cx"),
    ({"n": 4, "focus": "nosuch", "parameters": _params()}, "sample.focus: 'nosuch' is not run"),
    ({"n": 4, "parameters": _params({"name": "scenario_sha", "low": 0.0, "high": 1.0})}, "reserved"),
    ({"n": 8, "parameters": [{"name": "T_C", "path": "friction.0.stages.0.T_C", "values": [40.0, 60.0]}]},
     "every one is a choice"),
    ({"n": 4, "parameters": _params({"name": "I", "path": "plant.inertias", "values": [[1, 1, 1, 1], [2, 2, 2, 2]]})},
     "needs labels"),
    ({"n": 4, "parameters": _params({"name": "v", "path": "omega_d", "values": [20, 20.0]})}, "unique"),
    ({"n": 4, "parameters": _params({"name": "v", "path": "omega_d", "values": [5.0, 9.0], "low": 1.0})}, "not both"),
])
def test_a_bad_sample_is_refused_before_anything_is_written(tmp_path, sample, why):
    out = tmp_path / "out"
    for args in (("--dry-run",), ("--jobs", "1")):
        res = _sweep(_write(tmp_path, {**ATLAS, "sample": sample}), out, *args)
        assert res.exit_code == 2 and why in res.output, res.output
    assert not out.exists()


def test_odd_but_valid_atlases_finish_without_a_traceback(tmp_path):
    # one sampled parameter beside a grid axis: no pair to map, the tables still written
    one = {**ATLAS, "grid": [{"name": "w", "path": "omega_d", "values": [8.0, 12.0]}],
           "sample": {"n": 3, "parameters": [ATLAS["sample"]["parameters"][1]]}}
    res = _sweep(_write(tmp_path, one, "one"), tmp_path / "one", "--jobs", "1")
    assert res.exit_code == 0, res.output
    assert (tmp_path / "one" / "wins.csv").exists() and not list((tmp_path / "one").glob("*.png"))
    assert "6 points in all" in (tmp_path / "one" / "headline.md").read_text()
    # every point rejected by the validator: exit 1 naming them, no atlas
    bad = {**ATLAS, "sample": {"n": 4, "parameters": _params({"name": "g", "path": "noise.variance",
                                                                "low": -200.0, "high": -1.0})}}
    bad["sample"]["parameters"] = [p for p in bad["sample"]["parameters"] if p["name"] != "g"][:1] + \
        [{"name": "g", "path": "noise.variance", "low": -200.0, "high": -1.0}]
    res = _sweep(_write(tmp_path, bad, "bad"), tmp_path / "bad", "--jobs", "1")
    assert res.exit_code == 1 and "invalid" in res.output and "Traceback" not in res.output, res.output
    assert not (tmp_path / "bad" / "wins.csv").exists()


def test_report_writes_the_atlas_block_of_the_shipped_atlas_into_the_readme(tmp_path):
    import shutil

    shutil.copytree(ROOT / "scenarios", tmp_path / "scenarios")      # the claims' files, a small atlas
    shipped = tmp_path / "scenarios" / "sweeps" / "atlas.yaml"
    shipped.write_text(yaml.safe_dump({**ATLAS, "name": "atlas"}))
    sweeps = tmp_path / "sweeps"
    assert _sweep(shipped, sweeps / "atlas", "--jobs", "1").exit_code == 0
    readme = tmp_path / "README.md"
    readme.write_text((ROOT / "README.md").read_text())
    res = runner.invoke(app, ["report", "--readme", str(readme), "--results", str(tmp_path / "results"),
                              "--sweeps", str(sweeps), "--scenarios", str(tmp_path / "scenarios")])
    assert "atlas updated" in res.output, res.output
    headline = (sweeps / "atlas" / "headline.md").read_text()
    assert f"<!-- atlas:begin -->\n{headline}<!-- atlas:end -->" in readme.read_text()
    # a Jx edited by hand: the store is refused, naming the file, and the block kept
    parquet = sweeps / "atlas" / store.PARQUET
    pid = pd.read_parquet(parquet)["point_id"].iloc[0]
    _tamper_parquet(parquet, pid, "lqg", "Jx", 1e-6)
    readme.write_text(readme.read_text().replace(headline, "the block as it was\n"))
    res = runner.invoke(app, ["report", "--readme", str(readme), "--results", str(tmp_path / "results"),
                              "--sweeps", str(sweeps), "--scenarios", str(tmp_path / "scenarios")])
    assert f"not used for the atlas block: {parquet}: point {pid}: the row of 'lqg'" in res.output, res.output
    assert "<!-- atlas:begin -->\nthe block as it was\n<!-- atlas:end -->" in readme.read_text()


def test_the_win_map_rate_is_each_cells_wins_over_its_samples():
    """drillctl.figures.atlas.win_grid on 5 hand-placed samples in a 3 x 3 grid: cell (y, x) =
    (0, 0) one win of 1, (1, 0) one loss, (1, 1) one win, (2, 2) one win and one loss (0.5);
    the other five cells empty (NaN, count 0)."""
    from drillctl.figures.atlas import win_grid

    rate, count = win_grid(np.array([0, 0, 1, 2, 2]), np.array([0, 1, 1, 2, 2]), np.array([1.0, 0.0, 1.0, 1.0, 0.0]),
                           3, 3)
    nan = np.nan
    np.testing.assert_array_equal(rate, [[1.0, nan, nan], [0.0, 1.0, nan], [nan, nan, 0.5]])
    np.testing.assert_array_equal(count, [[1, 0, 0], [1, 1, 0], [0, 0, 2]])


@pytest.mark.slow          # three sweeps of the mini atlas (~5 s idle, 12 s under load)
def test_a_rerun_that_computed_nothing_keeps_the_maps_and_a_damaged_map_is_drawn_again(tmp_path):
    """The maps are drawn from summary.parquet, the file and the code: a rerun with all three the
    same leaves each map as it is (not rewritten); one whose bytes changed is drawn again, to the
    same bytes."""
    f, out = _write(tmp_path, ATLAS), tmp_path / "out"
    assert _sweep(f, out, "--jobs", "1").exit_code == 0
    png = out / "atlas_lqg.png"
    first, stat = png.read_bytes(), png.stat()
    meta = json.loads((out / "atlas.json").read_text())
    import hashlib

    assert meta["maps"]["atlas_lqg.png"] == hashlib.sha256(first).hexdigest()
    again = _sweep(f, out, "--jobs", "1")
    assert again.exit_code == 0 and "ran 0 points" in again.output and str(png) in again.output
    assert (png.stat().st_ino, png.stat().st_mtime_ns) == (stat.st_ino, stat.st_mtime_ns)
    png.write_bytes(first + b"x")                                         # damaged: drawn again
    assert _sweep(f, out, "--jobs", "1").exit_code == 0 and png.read_bytes() == first


def test_the_win_map_counts_the_samples_of_every_cell_and_labels_the_units(tmp_path):
    import pandas as pd

    from drillctl.figures.atlas import plot_win_map

    rng = np.random.default_rng(3)
    n, params = 300, ["a", "b", "c"]
    d = pd.DataFrame({p: rng.random(n) for p in params})
    d["win"] = rng.random(n) < 0.5
    captured = {}
    import drillctl.figures.atlas as fa

    def keep(fig, path):
        captured["fig"] = fig
        return path

    orig, fa.save_png = fa.save_png, keep
    try:
        plot_win_map(d, params, "adaptive", "lqg", tmp_path / "m.png", 4, units={"a": "N m", "c": "s"})
    finally:
        fa.save_png = orig
    fig = captured["fig"]
    panels = [ax for ax in fig.axes if ax.images]
    assert len(panels) == 3                                               # the lower triangle of 2 x 2
    for ax in panels:                                                     # every sample in one cell
        assert sum(int(t.get_text()) for t in ax.texts) == n
    labels = {ax.get_xlabel() for ax in panels} | {ax.get_ylabel() for ax in panels}
    assert {"a [N m]", "b", "c [s]"} <= labels
