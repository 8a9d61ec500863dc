"""drillctl report: the paper-vs-measured tables of the README — the claims of
scenarios/paper/claims.yaml judged by drillctl.paper — on synthetic traces and sweep results
whose answers are known by construction."""
from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
from typer.testing import CliRunner

from drillctl.analysis.metrics import settling_time
from drillctl.cli import app
from drillctl.paper.evidence_runs import RunData
from drillctl.paper.execute import StudyState
from drillctl.paper.markdown import Row, render_markdown, update_block
from drillctl.paper.readme import BEGIN, END, SWEEP_BEGIN, SWEEP_END, study_label, table_rows, unvouched
from drillctl.paper.table import load_table
from drillctl.plant.chain import Plant
from drillctl.sim.simulate import Trace

TABLE = load_table()
SWEEPS = [sid for sid, e in TABLE.studies.items() if "sweeps/" in e.file]


def _states(**data) -> dict[str, StudyState]:
    """Every study of the table, with results only where given (study id -> its data: a
    RunData, or a sweep's tidy summary)."""
    return {sid: StudyState(sid, e, Path("results") / sid, data=data.get(sid)) for sid, e in TABLE.studies.items()}


def _paper_rows(**traces) -> list[Row]:
    """The 4.1-4.4 rows judged on ``traces`` (scenario -> controller -> Trace), Table 1 plant."""
    return table_rows(TABLE, _states(**{k: RunData(v, Plant(), None) for k, v in traces.items()}), runs=True)


# ---- synthetic traces --------------------------------------------------------------------
def _trace(t, eps0, Jx, u, n_states=9) -> Trace:
    t = np.asarray(t, float)
    eps = np.zeros((t.size, n_states))
    eps[:, 0] = eps0
    return Trace(t=t, x=eps.copy(), eps=eps, u=np.asarray(u, float) * np.ones(t.size),
                 f=np.zeros((t.size, 1)), Jx=np.asarray(Jx, float) * np.ones(t.size),
                 Eu=np.linspace(0.0, 1.0, t.size), ctrl_ns=np.zeros(t.size, dtype=np.int64),
                 info={}, events=0)


def test_settling_time_of_an_exponential_decay():
    t = np.round(np.arange(0, 101) * 0.1, 10)
    tr = _trace(t, np.exp(-t), 0.0, 0.0)
    # exp(-t) < 0.01 from t > ln 100 = 4.605 s: the first sample on the grid after it is 4.7 s
    assert settling_time(tr, 1, tol=0.01) == pytest.approx(math.ceil(math.log(100) / 0.1) * 0.1)
    # with tol = 0.1: t > ln 10 = 2.303 s -> 2.4 s
    assert settling_time(tr, 1, tol=0.1) == pytest.approx(2.4)


def test_settling_time_never_settles_and_after():
    t = np.round(np.arange(0, 101) * 0.1, 10)
    assert math.isnan(settling_time(_trace(t, 0.5 + 0 * t, 0.0, 0.0), 1))
    # a spike of 1 rad at 3 s on an otherwise settled error: settled "after 1 s" from 3.1 s,
    # and "after 5 s" at once
    eps = np.where(np.isclose(t, 3.0), 1.0, 0.0)
    tr = _trace(t, eps, 0.0, 0.0)
    assert settling_time(tr, 1, after=1.0) == pytest.approx(3.1)
    assert settling_time(tr, 1, after=5.0) == pytest.approx(5.0)


def test_settling_time_looks_at_every_body():
    t = np.round(np.arange(0, 11) * 0.1, 10)
    tr = _trace(t, 0.0, 0.0, 0.0)
    tr.eps[t <= 0.55, 2] = 0.02          # body 2 off until 0.5 s
    assert settling_time(tr, 4) == pytest.approx(0.6)
    assert settling_time(tr, 2) == pytest.approx(0.0)   # bodies 0, 1 only: settled from the start


def test_paper_rows_single_friction_and_two_frictions():
    t = np.round(np.arange(0, 81) * 0.1, 10)
    a = _trace(t, np.where(t < 2.0, 1.0, 0.0), 80.0, 60.0)
    q = _trace(t, 0.0, 100.0, 60.0)
    rows = _paper_rows(single_friction={"adaptive": a, "lqg": q})
    assert [r.study for r in rows] == ["4.1"] * 4          # the 4.2-4.4 studies have no results
    by = {r.paper: r for r in rows}
    assert (by["91.73 / 105.5"].measured, by["91.73 / 105.5"].holds) == ("80 / 100", "")   # a number
    assert (by["13 %"].measured, by["13 %"].holds) == ("20 %", "yes")                    # 1 − 80/100
    assert by["about 2 s"].measured == "2 s"
    worse = _paper_rows(single_friction={"adaptive": q, "lqg": a})
    assert {r.paper: r.holds for r in worse}["13 %"] == "no"

    t = np.round(np.arange(0, 151) * 0.1, 10)
    Jx = np.minimum(t, 2.0) * 50.0                  # 100 at 2 s, flat after
    u = np.where(t < 2.5, 80.0, 60.0) + np.where(t >= 2.5, 0.5 * np.cos(t), 0.0)
    eps0 = np.where(np.isclose(t, 0.8), -2.4, 0.1)
    tf = _trace(t, eps0, Jx, u)
    by = {r.paper: r for r in _paper_rows(two_frictions={"adaptive": tf})}
    assert by["96.04"].measured == "100"
    assert (by["≈ 0"].measured, by["≈ 0"].holds) == ("0", "yes")
    ctrl = by["constant"]
    # max |u − u(15 s)| over t ≥ 2.5 s = max |0.5 cos t − 0.5 cos 15|, < 1 % of 200 V
    want = np.max(np.abs(0.5 * np.cos(t[t >= 2.5]) - 0.5 * np.cos(15.0)))
    assert float(ctrl.measured.split()[0]) == pytest.approx(want, rel=5e-3) and ctrl.holds == "yes"
    assert by["≈ 2.4 rad near 0.8 s"].measured == "2.4 rad at 0.8 s"
    tf = _trace(t, eps0, Jx, np.where(t < 2.5, 80.0, 60.0) + np.where(t >= 2.5, 5.0 * np.cos(t), 0.0))
    assert {r.paper: r.holds for r in _paper_rows(two_frictions={"adaptive": tf})}["constant"] == "no"


def test_paper_rows_step_friction_control_peaks():
    t = np.round(np.arange(0, 901) * 0.01, 10)
    u = 60.0 + 10 * np.exp(-((t - 1.05) / 0.02) ** 2) + 5 * np.exp(-((t - 2.1) / 0.02) ** 2)
    a = _trace(t, np.where(t < 4.0, 0.5, 0.0), 80.0, u)
    q = _trace(t, 0.3 * np.sin(8 * t), 90.0, 60.0)
    by = {r.paper: r for r in _paper_rows(step_friction={"adaptive": a, "lqg": q})}
    assert by["≈ 1.05 s and ≈ 2.1 s"].measured == "1.05 s and 2.1 s"
    back = by["≈ 3 s after"]
    assert (back.measured, back.holds) == ("3 s after", "yes")          # settles at 4 s, switch at 1 s
    never = _trace(t, 0.5 + 0 * t, 80.0, u)
    assert {r.paper: r.holds for r in _paper_rows(step_friction={"adaptive": never, "lqg": q})}["≈ 3 s after"] == "no"


def test_the_first_column_names_the_section_and_the_sweeps_figures():
    assert study_label(TABLE, "single_friction", run=True) == "4.1"
    assert study_label(TABLE, "fig18a_window", run=False) == "4.6 (Fig 18a)"
    assert study_label(TABLE, "fig16_17_spectrum", run=False) == "4.5 (Figs 16–17)"
    # every claim of a study with results is a row of one table, none of both
    data = {sid: object() for sid in TABLE.studies}
    states = _states(**data)
    ids = [c.id for c in TABLE.claims if c.studies]
    assert len(table_rows(TABLE, states, runs=True)) + len(table_rows(TABLE, states, runs=False)) == len(ids)


# ---- markdown and README blocks ----------------------------------------------------------
def test_render_markdown_escapes_pipes_once():
    out = render_markdown([Row("4.1", "max |u|", "a \\| b", "1", "yes")])
    lines = out.splitlines()
    assert lines[0].count("|") == 6 and lines[2] == "| 4.1 | max \\|u\\| | a \\| b | 1 | yes |"


def test_update_block_replaces_only_between_markers(tmp_path):
    readme = tmp_path / "README.md"
    before = "# title\ntext <!-- x:begin --> kept\n<!-- a:begin -->\nold\n<!-- a:end -->\ntail\n"
    readme.write_text(before)
    assert update_block(readme, "new\n", "<!-- a:begin -->", "<!-- a:end -->") is True
    assert readme.read_text() == before.replace("old\n", "new\n")
    assert update_block(readme, "new\n", "<!-- a:begin -->", "<!-- a:end -->") is False
    with pytest.raises(ValueError, match="no <!-- b:begin -->"):
        update_block(readme, "new\n", "<!-- b:begin -->", "<!-- b:end -->")
    readme.write_text("<!-- a:begin -->\nonly the start\n")
    with pytest.raises(ValueError):
        update_block(readme, "new\n", "<!-- a:begin -->", "<!-- a:end -->")
    assert readme.read_text() == "<!-- a:begin -->\nonly the start\n"



def test_update_block_keeps_crlf_outside_the_block(tmp_path):
    """A README with CRLF line endings: every byte outside the block as it was (it was
    rewritten with LF), the block's own text the table's (issue #39)."""
    readme = tmp_path / "README.md"
    head, tail = b"# title\r\ntext\r\n<!-- a:begin -->", b"<!-- a:end -->\r\ntail\r\n"
    readme.write_bytes(head + b"\r\nold\r\n" + tail)
    assert update_block(readme, "new\n", "<!-- a:begin -->", "<!-- a:end -->") is True
    assert readme.read_bytes() == head + b"\nnew\n" + tail
    assert update_block(readme, "new\n", "<!-- a:begin -->", "<!-- a:end -->") is False


def test_update_block_writes_a_symlinked_readme_through(tmp_path):
    """README.md a symlink to a file elsewhere: the target is rewritten, the link kept."""
    (tmp_path / "docs").mkdir()
    target, link = tmp_path / "docs" / "README.md", tmp_path / "README.md"
    target.write_text("<!-- a:begin -->\nold\n<!-- a:end -->\n")
    link.symlink_to(target)
    assert update_block(link, "new\n", "<!-- a:begin -->", "<!-- a:end -->") is True
    assert link.is_symlink() and link.resolve() == target.resolve()
    assert target.read_text() == "<!-- a:begin -->\nnew\n<!-- a:end -->\n"
    assert sorted(p.name for p in tmp_path.rglob("*")) == ["README.md", "README.md", "docs"]   # no temp left


def test_update_block_refuses_an_end_marker_before_its_begin_marker(tmp_path):
    readme = tmp_path / "README.md"
    before = "<!-- a:end -->\nold\n<!-- a:begin -->\n"
    readme.write_text(before)
    with pytest.raises(ValueError, match="its <!-- a:end --> comes before its <!-- a:begin -->"):
        update_block(readme, "new\n", "<!-- a:begin -->", "<!-- a:end -->")
    assert readme.read_text() == before


# ---- synthetic sweep results -------------------------------------------------------------
def _sweep(values: dict, Jx, converged=True, status="ok", controller="adaptive") -> pd.DataFrame:
    """A tidy summary shaped like drillctl sweep's: point, point_id, the values, seed, controller,
    Jx, Eu, ..., converged, ..., status, message."""
    n = max(np.size(v) for v in values.values())
    return pd.DataFrame({"point": np.arange(n), "point_id": [f"{i:016x}" for i in range(n)], **values,
                         "seed": 1, "controller": controller, "Jx": Jx, "Eu": 6.7e4, "t_end": 8.0,
                         "p2p_body0": 1e-4, "p2p_body3": 1e-4, "converged": converged, "ctrl_us": 10.0,
                         "events": 1, "wall_s": 0.5, "status": status, "message": ""})


def _rows(**sweeps) -> dict[str, Row]:
    """The sweep table's rows judged on ``sweeps`` (study id -> summary), by the paper's words."""
    return {r.paper: r for r in table_rows(TABLE, _states(**sweeps), runs=False)}


H = np.round(np.arange(1, 61) * 0.05, 10)                               # 0.05 … 3.0 s


def test_sweep_rows_horizon_claims_hold():
    Jx = np.where(H < 0.5, 1000.0, 90.0 + np.where(H < 1.0, 1.0, 0.0))
    by = _rows(fig19a_horizon=_sweep({"T_horizon": H}, Jx, converged=H >= 0.5))
    fails, flat = by["fails below 0.5 s"], by["flat above 1 s"]
    assert fails.study == "4.6 (Fig 19a)" and set(by) == {"fails below 0.5 s", "flat above 1 s"}
    assert fails.holds == "yes" and fails.measured == "T* = 0.5 s (clean threshold: 1); unsettled 9/60"
    assert flat.holds == "yes" and flat.measured == "90…90: 0 %"


def test_sweep_rows_horizon_claims_fail():
    Jx = 90.0 + 2.0 * H                                               # 92 at 1 s, 96 at 3 s: 4.3 %
    by = _rows(fig19a_horizon=_sweep({"T_horizon": H}, Jx, converged=True))
    assert by["fails below 0.5 s"].holds == "no" and "unsettled 0/60" in by["fails below 0.5 s"].measured
    assert by["flat above 1 s"].holds == "no" and f"{100 * (96 - 92) / 92:.2g} %" in by["flat above 1 s"].measured
    # a status other than ok counts as a failure too, and a threshold at 1.5 s is too far from 0.5 s
    by = _rows(fig19a_horizon=_sweep({"T_horizon": H}, Jx, converged=True, status=np.where(H < 1.5, "diverged", "ok")))
    assert by["fails below 0.5 s"].holds == "partly" and "T* = 1.5 s" in by["fails below 0.5 s"].measured


def test_sweep_rows_window_claims():
    T_N = np.round(np.arange(2, 41) * 0.05, 10)                      # 0.1 … 2.0 s
    # rises with T_N everywhere; fails (not converged) below 1 s at 5 ms only
    df = pd.concat([_sweep({"Ts": ts, "T_N": T_N}, 80.0 + T_N + 100 * ts, converged=(T_N >= 1.0) | (ts < 0.0045))
                    for ts in (0.004, 0.005)], ignore_index=True)
    by = _rows(fig18a_window=df)
    rises, fails = by["rises with N for every Ts"], by["fails for T_N < 1 s"]
    order = by["overall rises with Ts, not monotonically"]
    assert rises.holds == "yes" and rises.measured == "rises at 2/2 Ts; falling steps 0"
    assert fails.holds == "partly" and fails.measured.startswith("unsettled 18/36 points with T_N < 1 s, 0/42")
    assert order.holds == "partly" and "increasing in Ts at 39/39" in order.measured     # monotone


def test_sweep_rows_ts_and_noise():
    Ts = np.round(np.arange(30, 71) * 1e-4, 10)
    wiggle = np.where(np.arange(Ts.size) % 2 == 0, 0.0, 0.5)
    ts_row = _rows(fig18b_ts=_sweep({"Ts": Ts}, 80 + 1000 * Ts + wiggle))["overall rises with Ts, not monotonically"]
    assert ts_row.holds == "yes" and "20/40 steps fall" in ts_row.measured           # rises, saw-tooth
    line = _rows(fig18b_ts=_sweep({"Ts": Ts}, 80 + 1000 * Ts))["overall rises with Ts, not monotonically"]
    flat = _rows(fig18b_ts=_sweep({"Ts": Ts}, 90 + 0 * Ts))["overall rises with Ts, not monotonically"]
    assert (line.holds, flat.holds) == ("partly", "no")                  # monotone; neither

    g = np.repeat([0.0, 50.0, 100.0, 200.0], 4)
    rep = np.tile(np.arange(4), 4)
    spread = np.tile([-1.5, -0.5, 0.5, 1.5], 4) * (g > 0)
    df = pd.concat([_sweep({"g": g, "rep": rep}, 88 + 0.05 * g + spread, controller="adaptive"),
                    _sweep({"g": g, "rep": rep}, 90 + 0.0 * g + spread, controller="lqg")], ignore_index=True)
    rows = [r for r in table_rows(TABLE, _states(fig06_noise=df), runs=False)]
    grows = {r.quantity.split(",")[1].split()[0]: r for r in rows}
    # adaptive: gap 10 ≫ 2 SE = 2·sd/√4 = sd = 1.29, ranks rise: yes; LQG: no gap, ρ = 0: no
    assert [r.study for r in rows] == ["4.2 (Fig 6)"] * 2
    assert grows["adaptive"].holds == "yes" and "gap 10 vs 2 SE = 1.29" in grows["adaptive"].measured
    assert grows["adaptive"].measured.startswith("88 (g = 0) → 98 (g = 200)")
    assert grows["LQG"].holds == "no"


def _ar(rel: dict) -> pd.DataFrame:
    rows = []
    for w, vals in rel.items():
        for n, v in enumerate(vals, start=1):
            rows.append({"window": w, "t_start": 3.5, "t_end": 7.0, "N": 220, "n": n, "order_fitted": n,
                         "rms": v, "rms_first": v, "rel_rms": v, "rel_rms_first": v, "max_abs": v,
                         "signal_rms": 1.0, "signal_rms_first": 1.0, "cond_H": 1.0, "rho_G": 0.99,
                         "theta": "0.98" if n == 1 else " ".join(["0.5"] * n), "status": "ok"})
    return pd.DataFrame(rows)


def test_sweep_rows_ar_order():
    # as the paper says: AR(1) no better than zero, AR(2) close, AR(3) best, AR(4), AR(5) no better
    by = _rows(fig19b_ar_order=_ar({"paper": [1.1, 0.3, 0.1, 0.1, 0.12], "oscillating": [0.95, 0.4, 0.2, 0.19, 0.25],
                                    "early": [1.0, 0.45, 0.15, 0.2, 0.3]}))
    assert {k: r.holds for k, r in by.items()} == {"n = 1 cannot oscillate": "yes", "n = 2 close": "yes",
                                                   "n = 3 best": "partly", "n > 3 no gain": "yes"}
    # (oscillating: AR(4) 0.19 < AR(3) 0.2, but not by 10 %)
    # AR(4) far better than AR(3) on every window, AR(2) best of 1-3 on all
    by = _rows(fig19b_ar_order=_ar({"paper": [0.5, 0.3, 0.6, 0.05, 0.4], "oscillating": [1.2, 0.7, 0.8, 0.1, 0.5],
                                    "early": [1.0, 0.6, 0.7, 0.1, 0.5]}))
    assert {k: r.holds for k, r in by.items()} == {"n = 1 cannot oscillate": "partly", "n = 2 close": "partly",
                                                   "n = 3 best": "no", "n > 3 no gain": "no"}
    assert "best on 0/3, best of n ≤ 3 on 0/3" in by["n = 3 best"].measured


def test_sweep_rows_skip_studies_without_results():
    assert table_rows(TABLE, _states(), runs=False) == [] and list(unvouched(_states(), runs=False)) == SWEEPS
    states = _states(fig19a_horizon=_sweep({"T_horizon": H}, 90.0 + 0 * H))
    assert {r.study for r in table_rows(TABLE, states, runs=False)} == {"4.6 (Fig 19a)"}
    assert list(unvouched(states, runs=False)) == [s for s in SWEEPS if s != "fig19a_horizon"]
    assert table_rows(TABLE, states, runs=True) == []       # nor the 4.1-4.4 rows without their runs


def test_report_command_leaves_blocks_without_vouched_results_as_they_are(tmp_path):
    """A summary.csv that no drillctl sweep vouches for (no sweep.json) is refused with the
    reason; a block with no rows is left as it is, never blanked (the positive path runs on a
    real reproduction in test_reproduce.py)."""
    sweeps = tmp_path / "sweeps"
    path = sweeps / "fig19a_horizon" / "summary.csv"
    path.parent.mkdir(parents=True)
    _sweep({"T_horizon": H}, 90.0 + 0 * H).to_csv(path, index=False)
    readme = tmp_path / "README.md"
    before = f"head\n{BEGIN}\nold runs\n{END}\n{SWEEP_BEGIN}\nold sweeps\n{SWEEP_END}\nfoot\n"
    readme.write_text(before)
    runner = CliRunner()
    res = runner.invoke(app, ["report", "--results", str(tmp_path / "none"), "--sweeps", str(sweeps),
                              "--readme", str(readme)])
    assert res.exit_code == 2, res.output
    assert "fig19a_horizon: not used for the sweep table: refused: no sweep.json" in res.output
    assert readme.read_text() == before and not (sweeps / "claims_table.md").exists()
    res = runner.invoke(app, ["report", "--results", str(tmp_path / "none"), "--sweeps", str(tmp_path / "x"),
                              "--sweep-table"])
    assert res.exit_code == 2
    res = runner.invoke(app, ["report", "--results", str(tmp_path / "none"), "--sweeps", str(sweeps),
                              "--no-sweep-table"])
    assert res.exit_code == 2 and "no vouched runs of single_friction" in res.output


# ---- a README block keeps the rows of the studies without new results (issue #23) ----------
README = Path(__file__).resolve().parents[2] / "README.md"


def _block_lines(text: str, begin: str, end: str) -> list[str]:
    return text.split(begin, 1)[1].split(end, 1)[0].strip("\n").splitlines()


def test_sweep_block_keeps_the_rows_of_studies_without_results():
    """make paper → one sweep → report --readme: only that study's rows change; the other
    studies' rows are kept byte for byte and no "No results yet" note names them."""
    from drillctl.paper.markdown import read_block
    from drillctl.paper.readme import markdown

    kept = read_block(README, SWEEP_BEGIN, SWEEP_END)
    states = _states(fig19a_horizon=_sweep({"T_horizon": H}, 90.0 + 0 * H))
    new = markdown(TABLE, states, runs=False, kept=kept)
    old_lines, new_lines = kept.strip("\n").splitlines(), new.strip("\n").splitlines()
    assert len(new_lines) == len(old_lines) and "No results yet" not in new
    changed = [(a, b) for a, b in zip(old_lines, new_lines) if a != b]
    assert changed and all(a.startswith("| 4.6 (Fig 19a) |") and b.startswith("| 4.6 (Fig 19a) |")
                           for a, b in changed)
    assert [a for a in old_lines if "(Fig 19a)" not in a] == [b for b in new_lines if "(Fig 19a)" not in b]
    # a study with neither results nor a row in the block is still named in the note
    trimmed = "\n".join(line for line in kept.splitlines() if "(Fig 21)" not in line)
    new = markdown(TABLE, states, runs=False, kept=trimmed)
    assert new.endswith("\nNo results yet for fig21_elements (`make sweeps`).\n")
    assert "(Fig 21)" not in new and "| 4.6 (Fig 18a) |" in new
    # without a block the table is the study's rows only, and the note names every other study
    alone = markdown(TABLE, states, runs=False)
    assert {r.study for r in table_rows(TABLE, states, runs=False)} == {"4.6 (Fig 19a)"}
    assert all(s in alone for s in SWEEPS if s != "fig19a_horizon")


def test_paper_block_keeps_the_rows_of_runs_without_results():
    from drillctl.paper.markdown import read_block
    from drillctl.paper.readme import markdown

    kept = read_block(README, BEGIN, END)
    t = np.linspace(0.0, 8.0, 801)
    states = _states(single_friction=RunData({"adaptive": _trace(t, np.exp(-t), 50.0, 1.0),
                                              "lqg": _trace(t, np.exp(-t), 60.0, 1.0)}, Plant(), None))
    new = markdown(TABLE, states, runs=True, kept=kept)
    old_lines, new_lines = kept.strip("\n").splitlines(), new.strip("\n").splitlines()
    assert len(new_lines) == len(old_lines)
    assert [a for a in old_lines if not a.startswith("| 4.1 |")] == [b for b in new_lines
                                                                    if not b.startswith("| 4.1 |")]
    assert old_lines != new_lines


def test_report_readme_changes_only_the_rows_of_the_new_sweep(tmp_path, monkeypatch):
    """The CLI path: the README's own blocks, results for Fig 19a only (the vouched state faked:
    test_reproduce.py runs real sweeps)."""
    import drillctl.paper.readme as readme_mod

    states = _states(fig19a_horizon=_sweep({"T_horizon": H}, 90.0 + 0 * H))
    monkeypatch.setattr(readme_mod, "load_states", lambda *a, **k: states)
    readme = tmp_path / "README.md"
    before = README.read_text()
    readme.write_text(before)
    (tmp_path / "sweeps").mkdir()
    res = CliRunner().invoke(app, ["report", "--results", str(tmp_path / "none"), "--sweeps",
                                   str(tmp_path / "sweeps"), "--readme", str(readme)])
    assert res.exit_code == 0, res.output
    after = readme.read_text()
    assert _block_lines(after, BEGIN, END) == _block_lines(before, BEGIN, END)
    old, new = _block_lines(before, SWEEP_BEGIN, SWEEP_END), _block_lines(after, SWEEP_BEGIN, SWEEP_END)
    assert len(old) == len(new) and "No results yet" not in after
    assert [a for a in old if "(Fig 19a)" not in a] == [b for b in new if "(Fig 19a)" not in b]
    assert any(a != b for a, b in zip(old, new))
    head, tail = before.split(SWEEP_BEGIN)[0], before.split(SWEEP_END)[1]
    assert after.startswith(head) and after.endswith(tail)
    # the sweeps' own claims table holds the new study's rows only
    assert {line.split("|")[1].strip() for line in (tmp_path / "sweeps" / "claims_table.md").read_text()
            .splitlines()[2:] if line.startswith("|")} == {"4.6 (Fig 19a)"}


def test_report_readme_whose_end_marker_comes_first_is_bad_input(tmp_path, monkeypatch):
    """The sweep block's end marker before its begin marker: exit 2 naming both, before any work,
    the README unchanged (it said "already up to date" and exited 0; issue #39)."""
    import drillctl.paper.readme as readme_mod

    states = _states(fig19a_horizon=_sweep({"T_horizon": H}, 90.0 + 0 * H))
    monkeypatch.setattr(readme_mod, "load_states", lambda *a, **k: states)
    readme = tmp_path / "README.md"
    before = f"head\n{SWEEP_END}\nold sweeps\n{SWEEP_BEGIN}\nfoot\n"
    readme.write_text(before)
    (tmp_path / "sweeps").mkdir()
    res = CliRunner().invoke(app, ["report", "--results", str(tmp_path / "none"), "--sweeps",
                                   str(tmp_path / "sweeps"), "--readme", str(readme)])
    assert res.exit_code == 2, res.output
    assert f"its {SWEEP_END} comes before its {SWEEP_BEGIN}" in res.output and "up to date" not in res.output
    assert readme.read_text() == before and not (tmp_path / "sweeps" / "claims_table.md").exists()


def test_report_reads_the_claims_of_its_scenarios_folder(tmp_path):
    """``report --scenarios DIR`` judges DIR/paper/claims.yaml (issue #40; before: always the
    working folder's scenarios/paper/claims.yaml); a DIR without one is judged by the shipped claims."""
    from drillctl.paper.table import CLAIMS_FILE, claims_file

    own = tmp_path / "mine"
    (own / "paper").mkdir(parents=True)
    assert claims_file(own) == CLAIMS_FILE                      # a paper/ folder without claims
    (own / "paper" / "claims.yaml").write_text("studies: {}\nfigures: []\nclaims: [{id: x}]\n")
    assert claims_file(own) == own / "paper" / "claims.yaml"
    assert claims_file(tmp_path / "other") == CLAIMS_FILE
    res = CliRunner().invoke(app, ["report", "--scenarios", str(own), "--results", str(tmp_path / "r"),
                                   "--no-sweep-table"])
    assert res.exit_code == 2, res.output
    assert f"{own / 'paper' / 'claims.yaml'}: invalid claims file" in res.output, res.output
