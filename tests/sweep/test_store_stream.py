"""The summary store and the summary-only sweep on hand-made records (issue #41): which record
of a point wins when it is both in summary.parquet and in the journal (the journal's, newer),
that such a point is read once, that a point failed when any of its runs failed, what the
compaction keeps (this sweep's points and controllers, renumbered, in one column order), what
the store's key depends on (the base scenario as set, the controllers, the code, the point), and
that an interrupted run keeps the points an earlier run finished. No point is simulated: the
engine is replaced by one that records each point as a worker error."""
from __future__ import annotations

import math
from pathlib import Path

import pytest
import yaml

from drillctl.sweep import load_study, store
from drillctl.sweep import stream as stream_module
from drillctl.sweep.stream import plan_stream, run_stream

ROOT = Path(__file__).resolve().parents[2]
LEAD = ["point", "point_id", "controller", "Jx"]


def _journal(out: Path, *entries: tuple[str, int, str, list[dict]]) -> None:
    j = store.Journal(out)
    for e in entries:
        j.append(*e)
    j.close()


def _ok(controller: str, jx: float) -> dict:
    return {"controller": controller, "Jx": jx, "status": "ok"}


def _diverged(controller: str) -> dict:
    return {"controller": controller, "Jx": math.nan, "status": "diverged"}


def test_the_journal_wins_over_the_parquet_and_a_point_in_both_is_read_once(tmp_path):
    _journal(tmp_path, ("p0", 0, "k0", [_ok("a", 1.0), _ok("b", 2.0)]),
             ("p1", 1, "k1", [_diverged("a"), _ok("b", 3.0)]))           # p1 failed in its first run only
    store.compact(tmp_path, {"p0": 0, "p1": 1}, LEAD, n_points=2)
    assert (tmp_path / store.JOURNAL).read_bytes() == b""
    assert store.recorded(tmp_path) == {"p0": ("k0", False), "p1": ("k1", True)}
    # p0 computed again twice (its base edited, say): the last entry is its record
    _journal(tmp_path, ("p0", 0, "k0a", [_ok("a", 4.0), _ok("b", 4.0)]),
             ("p0", 0, "k0b", [_ok("a", 5.0), _diverged("b")]))
    assert store.recorded(tmp_path) == {"p0": ("k0b", True), "p1": ("k1", True)}
    table = store.read_table(tmp_path)
    assert table["point_id"].tolist() == ["p0", "p0", "p1", "p1"]
    assert table["scenario_sha"].tolist() == ["k0b", "k0b", "k1", "k1"]
    assert table["Jx"].tolist()[0] == 5.0 and math.isnan(table["Jx"][1]) and table["Jx"].tolist()[3] == 3.0
    store.compact(tmp_path, {"p0": 0, "p1": 1}, LEAD, n_points=2)      # the same table, from the parquet alone
    assert (tmp_path / store.JOURNAL).read_bytes() == b""
    assert store.read_table(tmp_path)["scenario_sha"].tolist() == ["k0b", "k0b", "k1", "k1"]


def test_compaction_replaces_a_symlinked_journal_and_leaves_its_target_as_it_was(tmp_path):
    """journal.jsonl a link to a file outside the folder: compaction emptied that file (issue
    #39); now the link is replaced by an empty journal, the outside file keeps its bytes."""
    out, elsewhere = tmp_path / "out", tmp_path / "elsewhere"
    out.mkdir()
    elsewhere.mkdir()
    _journal(elsewhere, ("p0", 0, "k0", [_ok("a", 1.0)]))
    target = elsewhere / store.JOURNAL
    before = target.read_bytes()
    (out / store.JOURNAL).symlink_to(target)
    store.compact(out, {"p0": 0}, LEAD, n_points=1)
    assert target.read_bytes() == before and before.count(b"\n") == 1
    assert not (out / store.JOURNAL).is_symlink() and (out / store.JOURNAL).read_bytes() == b""
    assert store.recorded(out) == {"p0": ("k0", False)}                  # its rows are in summary.parquet


def test_a_symlinked_journal_is_not_appended_to(tmp_path):
    """Opening the journal for a sweep never writes through a link to a file outside the folder
    (its rows were appended there): OSError ELOOP naming it, which the sweep reports as
    "cannot write into <out>", exit 2 (issue #39)."""
    import errno

    out = tmp_path / "out"
    out.mkdir()
    target = tmp_path / "elsewhere.jsonl"
    target.write_bytes(b'{"x": 1}')                     # no newline: the journal would end the line
    (out / store.JOURNAL).symlink_to(target)
    with pytest.raises(OSError, match="it is a symlink; the journal must be a file of the folder itself") as err:
        store.Journal(out)
    assert err.value.errno == errno.ELOOP and err.value.filename == str(out / store.JOURNAL)
    assert target.read_bytes() == b'{"x": 1}'


def test_compaction_keeps_this_sweeps_points_and_controllers_renumbered_in_one_column_order(tmp_path):
    _journal(tmp_path,
             ("p0", 0, "k0", [{**_ok("a", 1.0), "ssi": 0.1, "Eu": 7.0}, {**_ok("b", 2.0), "ssi": 0.2, "Eu": 8.0}]),
             ("p1", 1, "k1", [{"controller": c, "status": "invalid", "message": "no"} for c in "ab"]),
             ("p2", 2, "k2", [_ok("a", 3.0), _ok("b", 4.0)]))
    # p2 is no longer a point of the file, the grid put p1 first, and only b still runs
    files = store.compact(tmp_path, {"p1": 0, "p0": 1}, LEAD, n_points=store.CSV_MAX_POINTS, controllers=["b"])
    assert files == [tmp_path / store.PARQUET, tmp_path / store.SEAL, tmp_path / "summary.csv"]
    t = store.read_table(tmp_path)
    assert t.columns.tolist() == LEAD + ["Eu", "ssi", "status", "message", "scenario_sha", store.ROW_SHA]
    assert t["point_id"].tolist() == ["p1", "p0"] and t["point"].tolist() == [0, 1]
    assert t["controller"].tolist() == ["b", "b"] and t["status"].tolist() == ["invalid", "ok"]
    # one point more than summary.csv is written for: the earlier one is removed
    assert store.compact(tmp_path, {"p1": 0, "p0": 1}, LEAD, n_points=store.CSV_MAX_POINTS + 1) == \
        [tmp_path / store.PARQUET, tmp_path / store.SEAL]
    assert not (tmp_path / "summary.csv").exists()


# -- the summary-only sweep ------------------------------------------------------------------

SWEEP = {"kind": "sweep", "name": "mini", "base": "base.yaml", "seed": 5,
         "sample": {"method": "sobol", "n": 4, "parameters": [
             {"name": "T_C", "path": "friction.0.stages.0.T_C", "low": 20.0, "high": 200.0}]}}


def _files(tmp_path: Path, base_edit: tuple[str, str] | None = None, **sweep) -> Path:
    """A sweep of 4 sampled points of the atlas's base (edited: the line ``base_edit[0]`` replaced)."""
    text = (ROOT / "scenarios" / "atlas_base.yaml").read_text()
    if base_edit:
        assert base_edit[0] in text
        text = text.replace(*base_edit)
    (tmp_path / "base.yaml").write_text(text)
    f = tmp_path / "sweep.yaml"
    f.write_text(yaml.safe_dump({**SWEEP, **sweep}))
    return f


def _keys(f: Path) -> dict[str, str]:
    """Point id -> the key the store records it with."""
    return {p.point_id: p.scenario_sha for p in plan_stream(load_study(f), f.parent / "out").points()}


def test_the_store_key_depends_on_the_base_as_set_the_controllers_the_code_and_the_point(tmp_path, monkeypatch):
    same = _keys(_files(tmp_path))
    assert len(same) == 4 and len(set(same.values())) == 4                 # one key per point
    assert _keys(_files(tmp_path)) == same                                  # the same files: the same keys
    # the file's set is in the point's id (its overrides), so in its key
    assert not set(_keys(_files(tmp_path, set={"duration": 8.0})).values()) & set(same.values())
    changed = {"base edited": _keys(_files(tmp_path, ("omega_d: 10.0 ", "omega_d: 11.0 "))),
               "controllers": _keys(_files(tmp_path, controllers=["adaptive", "lqr"]))}
    import drillctl.io.provenance as provenance

    monkeypatch.setattr(provenance, "code_fingerprint", lambda: "other code")
    changed["code"] = _keys(_files(tmp_path))
    for what, keys in changed.items():
        assert keys.keys() == same.keys(), what                             # the same points (ids) ...
        assert not set(keys.values()) & set(same.values()), what            # ... none with its old key


def _run(f: Path, monkeypatch, label: str, stop_after: int | None = None, retry_failed: bool = False):
    """run_stream with an engine that records each point as a worker error (its message
    ``label``) and raises KeyboardInterrupt after ``stop_after`` points."""
    def run_engine(engine, tasks, out_dir, jobs, on_done, start_method=None):
        for done, t in enumerate(tasks, 1):
            on_done(t, None, RuntimeError(label))
            if done == stop_after:
                raise KeyboardInterrupt

    monkeypatch.setattr(stream_module, "run_engine", run_engine)
    return run_stream(plan_stream(load_study(f), f.parent / "out"), jobs=1, progress=False,
                      retry_failed=retry_failed)


def test_a_point_is_computed_again_after_its_base_is_edited_and_not_otherwise(tmp_path, monkeypatch):
    f = _files(tmp_path)
    first = _run(f, monkeypatch, "first")
    assert len(first.ran) == 4 and first.summary["point_id"].nunique() == 4
    again = _run(f, monkeypatch, "again")
    assert again.ran == [] and again.skipped == first.ran
    assert set(again.summary["message"]) == {"RuntimeError: first"}
    f = _files(tmp_path, ("omega_d: 10.0 ", "omega_d: 11.0 "))
    edited = _run(f, monkeypatch, "edited")
    assert edited.ran == first.ran and len(edited.summary) == len(first.summary) == 12     # 4 points × 3 runs
    assert set(edited.summary["message"]) == {"RuntimeError: edited"}


def test_an_interrupted_run_keeps_the_points_an_earlier_run_finished(tmp_path, monkeypatch):
    f = _files(tmp_path)
    first = _run(f, monkeypatch, "first")                                   # 4 points, each a worker error
    with pytest.raises(KeyboardInterrupt):
        _run(f, monkeypatch, "retried", stop_after=1, retry_failed=True)   # the first is retried, then ^C
    assert (f.parent / "out" / store.JOURNAL).read_bytes() == b""          # compacted on the way out
    table = store.read_table(f.parent / "out")
    assert table["point_id"].tolist() == [pid for pid in first.ran for _ in range(3)]
    assert table["message"].tolist() == ["RuntimeError: retried"] * 3 + ["RuntimeError: first"] * 9


def test_a_dry_run_counts_what_the_store_holds(tmp_path, monkeypatch):
    from drillctl.sweep.stream import count_stream

    f = _files(tmp_path)
    _run(f, monkeypatch, "first")                                           # 4 points, each a worker error
    plan = plan_stream(load_study(f), f.parent / "out")
    c = count_stream(plan)
    assert (c.n_points, c.done, c.done_failed, c.to_run, c.inside, c.invalid) == (4, 4, 4, 0, 4, 0)
    assert (c.verified, c.foreign) == (4, 0)                                # made again from the file: its own
    c = count_stream(plan, retry_failed=True)                               # the failed ones would run again
    assert (c.n_points, c.done, c.done_failed, c.to_run, c.inside, c.invalid) == (4, 0, 0, 4, 4, 0)
    assert (c.corners, c.corners_invalid) == (2, 0)                         # T_C at 20 and at 200
    # the same base, controllers and code (the store's keys match) but another sample: not done
    other = plan_stream(load_study(_files(tmp_path, seed=6)), f.parent / "out")
    c = count_stream(other)
    assert (c.done, c.to_run, c.verified, c.foreign) == (0, 4, 4, 4)
    # a store of more points of the same file (n = 4, then n = 2): the first two are done
    fewer = plan_stream(load_study(_files(tmp_path, sample={**SWEEP["sample"], "n": 2})), f.parent / "out")
    c = count_stream(fewer)
    assert (c.n_points, c.done, c.to_run, c.foreign) == (2, 2, 0, 2)


def test_the_readme_headline_is_vouched_for_only_while_every_point_is_this_files_and_codes(tmp_path, monkeypatch):
    """vouched_headline (drillctl.sweep.atlas) of a finished run: refused while the journal holds
    rows, when summary.parquet is not the one the atlas was written from, and after the base is
    edited (every point's key changes: 4 stale points), though the sweep file is the same."""
    import hashlib
    import json

    from drillctl.sweep.atlas import vouched_headline

    f = _files(tmp_path)
    out = f.parent / "out"
    _run(f, monkeypatch, "first")
    sha = hashlib.sha256((out / store.PARQUET).read_bytes()).hexdigest()
    (out / "atlas.json").write_text(json.dumps({"summary_sha256": sha, "headline": "H"}))
    assert vouched_headline(out, f) == ("H", "")
    store.Journal(out).append("p", 0, "k", [{"controller": "a", "status": "ok"}])     # a run not yet compacted
    assert vouched_headline(out, f)[0] is None and "not the one its atlas was written from" in \
        vouched_headline(out, f)[1]
    (out / store.JOURNAL).write_bytes(b"")
    (out / "atlas.json").write_text(json.dumps({"summary_sha256": "0" * 64, "headline": "H"}))
    assert vouched_headline(out, f)[0] is None
    (out / "atlas.json").write_text(json.dumps({"summary_sha256": sha, "headline": "H"}))
    _files(tmp_path, ("omega_d: 10.0 ", "omega_d: 11.0 "))                 # the same sweep file, its base edited
    assert vouched_headline(out, f) == (None, "4 of 4 points not computed by this code for this file (rerun it)")

