"""The tidy summary of a sweep: rows built without pandas when the sweep computed every point,
the rows of points finished before read back from their files (pandas) when it resumes, and a
DataFrame of them on request. A sweep computed at once and one resumed must write the same
bytes, and those must be what pandas writes of the DataFrame."""
from __future__ import annotations

import csv
import math
from pathlib import Path

import numpy as np
import pytest
import yaml

from drillctl.sweep import collect_summary, load_study, plan_sweep, run_sweep
from drillctl.sweep.summary import failed_points, summary_frame, summary_rows, write_summary_csv

ROOT = Path(__file__).resolve().parents[2]
BASE = ROOT / "scenarios" / "single_friction.yaml"


def _write(tmp_path: Path, body: dict) -> Path:
    path = tmp_path / "s.yaml"
    path.write_text(yaml.safe_dump({"kind": "sweep", "base": str(BASE), **body}, sort_keys=False))
    return path


#: points 1 and 4 diverge, 2 is rejected by the validator (invalid), 0 and 3 are fine (int and
#: float values of N, one of them derived)
FAILS = {"name": "fails", "set": {"duration": 0.3},
         "zip": [{"axes": [{"name": "omega_d", "path": "omega_d", "values": [10.0, 1.0e200, 10.0, 9.0, 2.0e200]},
                           {"name": "N", "path": "controllers.adaptive.N", "values": [60, 60, 2, 45, 60]}]}],
         "derived": [{"name": "N_min", "path": "controllers.adaptive.N_min", "expr": "min(N / 2, 20)"}]}


@pytest.mark.filterwarnings("ignore:overflow encountered:RuntimeWarning")
def test_summary_rows_give_the_bytes_pandas_gives(tmp_path):
    study = load_study(_write(tmp_path, FAILS))
    out = tmp_path / "out"
    res = run_sweep(plan_sweep(study, out), jobs=1, progress=False, plots=False)
    assert res._summary is None                                # written from the rows, no DataFrame made
    text = (out / "summary.csv").read_text()
    statuses = [r["status"] for r in res.rows]
    assert statuses == ["ok", "ok", "diverged", "diverged", "invalid", "invalid", "ok", "ok", "diverged", "diverged"]
    # what pandas writes of the same rows; and of the points read back from their files
    assert res.summary.to_csv(index=False) == text
    assert collect_summary(plan_sweep(study, out)).to_csv(index=False) == text
    assert res.n_failed_points == 3 == int(res.summary.loc[res.summary["status"] != "ok", "point_id"].nunique())
    assert not res.ok


def test_summary_rows_of_mixed_and_missing_columns_match_pandas(tmp_path):
    # rows the points could give: columns that some points lack, NaN and None, ints and floats in
    # one column, bools with a gap, a worker's error (three columns only); one point unfinished
    study = load_study(_write(tmp_path, {
        "name": "mixed", "grid": [{"name": "g", "path": "noise.variance", "values": [0, 1.5, 2, 3, 4]}]}))
    plan = plan_sweep(study, tmp_path / "out")
    rng = np.random.default_rng(7)
    rows = {}
    ids = [p.point_id for p in plan.points]
    for k, pid in enumerate(ids[:4]):
        rows[pid] = [{"scenario": "x", "controller": c, "Jx": float(rng.normal()), "Eu": int(rng.integers(9)),
                      "events": (3 if k != 1 else 2.5), "converged": bool(rng.integers(2)),
                      **({"extra": "only here"} if k == 2 else {}), "status": "ok",
                      "message": (math.nan if k == 1 else "")} for c in plan.controllers]
    rows[ids[1]][0].pop("converged")
    rows[ids[2]][1]["Jx"] = math.nan
    rows[ids[3]] = [{"controller": c, "status": "worker_error", "message": "BrokenProcessPool: gone"}
                    for c in plan.controllers]
    got = summary_rows(plan, rows, read_back=False)
    assert got is not None and len(got) == 2 * 4
    write_summary_csv(tmp_path / "rows.csv", plan, got)
    expected = summary_frame(plan, got)
    assert (tmp_path / "rows.csv").read_text() == expected.to_csv(index=False)
    # the point's columns lead, status and message close, the others as they first appear
    assert list(got[0]) == ["point", "point_id", "g", "seed", "controller", "Jx", "Eu", "events", "converged",
                            "extra", "status", "message"]
    # gaps NaN, every message a string; a column of ints with a gap a column of floats
    assert all(isinstance(r["message"], str) for r in got) and math.isnan(got[2]["converged"])
    assert expected["point"].dtype == "int64" and expected["Eu"].dtype == "float64"
    eu = [r["Eu"] for r in csv.DictReader((tmp_path / "rows.csv").open())]
    assert eu[-2:] == ["", ""] and all(v.endswith(".0") for v in eu[:-2])
    assert failed_points(got) == 1
    # nothing finished: the header only, as pandas writes an empty table
    write_summary_csv(tmp_path / "empty.csv", plan, summary_rows(plan, {}))
    assert (tmp_path / "empty.csv").read_text() == collect_summary(plan, {}).to_csv(index=False)
    assert (tmp_path / "empty.csv").read_text().startswith("point,point_id,g,seed,controller,Jx,Eu,status")


@pytest.mark.parametrize("body", [
    {"name": "resume", "grid": [{"name": "g", "path": "noise.variance", "values": [0, 1, 2]}]},
    # a derived value that fails on one point (60 // 0): that point is invalid and has no value of
    # d, so d is a column of ints with a gap (floats) whether the rows are at hand or read back
    {"name": "gap", "grid": [{"name": "k", "values": [1, 2, 0]}], "derived": [{"name": "d", "expr": "60 // k"}]},
])
def test_a_resumed_sweep_writes_the_summary_a_sweep_at_once_writes(tmp_path, body):
    path = _write(tmp_path, {**body, "controllers": ["lqg"], "set": {"duration": 0.2}})
    out = tmp_path / "out"
    first = run_sweep(plan_sweep(load_study(path), out), jobs=1, progress=False, plots=False)
    text = (out / "summary.csv").read_text()
    (out / "summary.csv").unlink()
    plan = plan_sweep(load_study(path), out)
    assert summary_rows(plan, {}, read_back=False) is None     # finished points: read back from disk
    again = run_sweep(plan, jobs=1, progress=False, plots=False)
    assert again.skipped == first.ran and _same_but_nan(again.rows, first.rows)
    assert (out / "summary.csv").read_text() == text == again.summary.to_csv(index=False)
    if body["name"] == "gap":
        assert [r["d"] for r in first.rows] == [60, 30, None] and ",60.0," in text and ",30.0," in text


def _same_but_nan(a: list[dict], b: list[dict]) -> bool:
    """Equal rows, NaN equal to NaN."""
    def norm(rows):
        return [{k: ("nan" if isinstance(v, float) and math.isnan(v) else v) for k, v in r.items()} for r in rows]
    return norm(a) == norm(b)
