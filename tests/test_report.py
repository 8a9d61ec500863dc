"""drillctl.report: the paper-vs-measured tables, on synthetic traces and sweep results whose
answers are known by construction."""
from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
from typer.testing import CliRunner

from drillctl.cli import app
from drillctl.core.simulate import Trace
from drillctl.core.metrics import settling_time
from drillctl.report import (SWEEP_BEGIN, SWEEP_END, SWEEPS, Row, missing_sweeps, paper_rows,
                             render_markdown, sweep_rows, update_block)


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
    rows = paper_rows({"single_friction": {"adaptive": a, "lqg": q}})
    assert [r.study for r in rows] == ["4.1"] * 4
    by = {r.quantity: r for r in rows}
    assert by["Jx(8 s) adaptive / LQG"].measured == "80 / 100"
    better = by["adaptive better than LQG by"]
    assert (better.measured, better.holds) == ("20 %", "yes")            # 1 − 80/100
    assert [r for r in rows if "on the reference" in r.quantity][0].measured == "2 s"

    t = np.round(np.arange(0, 151) * 0.1, 10)
    Jx = np.minimum(t, 2.0) * 50.0                  # 100 at 2 s, flat after
    u = np.where(t < 2.5, 80.0, 60.0) + np.where(t >= 2.5, 0.5 * np.cos(t), 0.0)
    eps0 = np.where(np.isclose(t, 0.8), -2.4, 0.1)
    tf = _trace(t, eps0, Jx, u)
    rows = paper_rows({"two_frictions": {"adaptive": tf}})
    by = {r.quantity.split(":")[0]: r for r in rows}
    assert by["Jx(15 s) adaptive"].measured == "100"
    assert (by["Jx constant after the transient"].measured, by["Jx constant after the transient"].holds) == ("0", "yes")
    ctrl = [r for r in rows if r.quantity.startswith("control constant")][0]
    # max |u − u(15 s)| over t ≥ 2.5 s = max |0.5 cos t − 0.5 cos 15|, < 1 % of 200 V
    want = np.max(np.abs(0.5 * np.cos(t[t >= 2.5]) - 0.5 * np.cos(15.0)))
    assert float(ctrl.measured.split()[0]) == pytest.approx(want, rel=5e-3) and ctrl.holds == "yes"
    assert by["body-0 error peak"].measured == "2.4 rad at 0.8 s"


def test_paper_rows_step_friction_control_peaks():
    t = np.round(np.arange(0, 901) * 0.01, 10)
    u = 60.0 + 10 * np.exp(-((t - 1.05) / 0.02) ** 2) + 5 * np.exp(-((t - 2.1) / 0.02) ** 2)
    a = _trace(t, np.where(t < 4.0, 0.5, 0.0), 80.0, u)
    q = _trace(t, 0.3 * np.sin(8 * t), 90.0, 60.0)
    rows = paper_rows({"step_friction": {"adaptive": a, "lqg": q}})
    peaks = [r for r in rows if "control peaks" in r.quantity][0]
    assert peaks.measured == "1.05 s and 2.1 s"
    back = [r for r in rows if "errors → 0" in r.quantity][0]
    assert (back.measured, back.holds) == ("3 s after", "yes")          # settles at 4 s, switch at 1 s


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


# ---- synthetic sweep results -------------------------------------------------------------
def _write_sweep(root: Path, name: str, values: dict, Jx, converged=True, status="ok",
                 controller="adaptive") -> None:
    """A summary.csv shaped like drillctl sweep's: point, point_id, the values, seed, controller,
    Jx, Eu, ..., converged, ..., status, message."""
    n = max(np.size(v) for v in values.values())
    df = pd.DataFrame({"point": np.arange(n), "point_id": [f"{i:016x}" for i in range(n)], **values,
                       "seed": 1, "controller": controller, "Jx": Jx, "Eu": 6.7e4, "t_end": 8.0,
                       "p2p_body0": 1e-4, "p2p_body3": 1e-4, "converged": converged, "ctrl_us": 10.0,
                       "events": 1, "wall_s": 0.5, "status": status, "message": ""})
    path = root / name / "summary.csv"
    path.parent.mkdir(parents=True, exist_ok=True)
    if path.exists():
        df = pd.concat([pd.read_csv(path), df], ignore_index=True)
    df.to_csv(path, index=False)


def _rows(root: Path, paper: str) -> list[Row]:
    return [r for r in sweep_rows(root) if r.paper == paper]


def test_sweep_rows_horizon_claims_hold(tmp_path):
    h = np.round(np.arange(1, 61) * 0.05, 10)                          # 0.05 … 3.0 s
    Jx = np.where(h < 0.5, 1000.0, 90.0 + np.where(h < 1.0, 1.0, 0.0))
    _write_sweep(tmp_path, "fig19a_horizon", {"T_horizon": h}, Jx, converged=h >= 0.5)
    fails, = _rows(tmp_path, "fails below 0.5 s")
    flat, = _rows(tmp_path, "flat above 1 s")
    assert fails.holds == "yes" and "unsettled at T_h ≤ 0.45 s (9/9 points below 0.5 s, 0/51 from 0.5 s)" in fails.measured
    assert "Jx at T_h = 0.2 / 0.5 / 1 / 3 s: 1000 / 91 / 90 / 90" in fails.measured
    assert flat.holds == "yes" and "0 %" in flat.measured


def test_sweep_rows_horizon_claims_fail(tmp_path):
    h = np.round(np.arange(1, 61) * 0.05, 10)
    Jx = 90.0 + 2.0 * h                                               # 92 at 1 s, 96 at 3 s: 4.3 %
    _write_sweep(tmp_path, "fig19a_horizon", {"T_horizon": h}, Jx, converged=True)
    fails, = _rows(tmp_path, "fails below 0.5 s")
    flat, = _rows(tmp_path, "flat above 1 s")
    assert fails.holds == "no" and "none unsettled" in fails.measured
    assert flat.holds == "no" and f"{100 * (96 - 92) / 92:.2g} %" in flat.measured
    # a status other than ok counts as a failure too, and a threshold at 1.5 s is too far from 0.5 s
    root = tmp_path / "b"
    _write_sweep(root, "fig19a_horizon", {"T_horizon": h}, Jx, converged=True,
                 status=np.where(h < 1.5, "diverged", "ok"))
    fails, = _rows(root, "fails below 0.5 s")
    assert fails.holds == "partly" and "unsettled at T_h ≤ 1.45 s" in fails.measured


def test_sweep_rows_window_claims(tmp_path):
    Ts = [0.004, 0.005]
    T_N = np.round(np.arange(2, 41) * 0.05, 10)                      # 0.1 … 2.0 s
    for ts in Ts:          # rises with T_N everywhere; fails (not converged) below 1 s at 5 ms only
        _write_sweep(tmp_path, "fig18a_window", {"Ts": ts, "T_N": T_N}, 80.0 + T_N + 100 * ts,
                     converged=(T_N >= 1.0) | (ts < 0.0045))
    rises, = _rows(tmp_path, "rises with N for every Ts")
    fails, = _rows(tmp_path, "fails for T_N < 1 s")
    order, = _rows(tmp_path, "overall rises with Ts, not monotonically")
    assert rises.holds == "yes" and "80.6 (0.1 s) → 82.5 (2 s)" in rises.measured
    assert fails.holds == "partly" and "unsettled: 18/36 points with T_N < 1 s, 0/42" in fails.measured
    assert order.holds == "partly" and "increasing in Ts at 39/39 T_N" in order.measured  # monotone


def test_sweep_rows_ts_and_noise(tmp_path):
    Ts = np.round(np.arange(30, 71) * 1e-4, 10)
    wiggle = np.where(np.arange(Ts.size) % 2 == 0, 0.0, 0.5)
    _write_sweep(tmp_path, "fig18b_ts", {"Ts": Ts}, 80 + 1000 * Ts + wiggle)   # rises, saw-tooth
    ts_row, = _rows(tmp_path, "overall rises with Ts, not monotonically")
    assert ts_row.holds == "yes" and "20/40 steps fall" in ts_row.measured

    g = np.repeat([0.0, 50.0, 100.0, 200.0], 4)
    rep = np.tile(np.arange(4), 4)
    spread = np.tile([-1.5, -0.5, 0.5, 1.5], 4) * (g > 0)
    _write_sweep(tmp_path, "fig06_noise", {"g": g, "rep": rep}, 88 + 0.05 * g + spread, controller="adaptive")
    _write_sweep(tmp_path, "fig06_noise", {"g": g, "rep": rep}, 90 + 0.0 * g + spread, controller="lqg")
    grows = {r.quantity.split(",")[1].split()[0]: r for r in _rows(tmp_path, "Jx grows with g")}
    # adaptive: gap 10 ≫ 2 SE = 2·sd/√4 = sd = 1.29, ranks rise: yes; LQG: no gap, ρ = 0: no
    assert grows["adaptive"].holds == "yes" and "gap 10 vs 2 SE = 1.29" in grows["adaptive"].measured
    assert "88 ± 0 (g = 0), 90.5 ± 1.29 (g = 50)" in grows["adaptive"].measured
    assert grows["lqg"].holds == "no"


def test_sweep_rows_ar_order(tmp_path):
    def write(root, rel):
        rows = []
        for w, vals in rel.items():
            for n, v in enumerate(vals, start=1):
                rows.append({"window": w, "t_start": 3.5, "t_end": 7.0, "N": 220, "n": n, "order_fitted": n,
                             "rms": v, "rms_first": v, "rel_rms": v, "rel_rms_first": v, "max_abs": v,
                             "signal_rms": 1.0, "signal_rms_first": 1.0, "cond_H": 1.0, "rho_G": 0.99,
                             "theta": "0.98" if n == 1 else " ".join(["0.5"] * n), "status": "ok"})
        (root / "fig19b_ar_order").mkdir(parents=True)
        pd.DataFrame(rows).to_csv(root / "fig19b_ar_order" / "summary.csv", index=False)

    # as the paper says: AR(1) no better than zero, AR(2) close, AR(3) best, AR(4), AR(5) no better
    write(tmp_path / "a", {"w1": [1.1, 0.3, 0.1, 0.1, 0.12], "w2": [0.95, 0.4, 0.2, 0.19, 0.25]})
    by = {r.paper: r.holds for r in sweep_rows(tmp_path / "a")}
    assert by == {"n = 1 cannot oscillate": "yes", "n = 2 close": "yes", "n = 3 best": "partly",
                  "n > 3 no gain": "yes"}    # w2: AR(4) 0.19 < AR(3) 0.2, but not by 10 %
    # AR(4) far better than AR(3) on every window, AR(2) best of 1-3 on both
    write(tmp_path / "b", {"w1": [0.5, 0.3, 0.6, 0.05, 0.4], "w2": [1.2, 0.7, 0.8, 0.1, 0.5]})
    rows = {r.paper: r for r in sweep_rows(tmp_path / "b")}
    assert {k: r.holds for k, r in rows.items()} == {"n = 1 cannot oscillate": "partly", "n = 2 close": "partly",
                                                    "n = 3 best": "no", "n > 3 no gain": "no"}
    assert "best n: 4 / 4, of n ≤ 3: 2 / 2" in rows["n = 3 best"].measured


def test_sweep_rows_skip_missing_studies(tmp_path):
    assert sweep_rows(tmp_path) == [] and missing_sweeps(tmp_path) == list(SWEEPS)
    h = np.round(np.arange(1, 61) * 0.05, 10)
    _write_sweep(tmp_path, "fig19a_horizon", {"T_horizon": h}, 90.0 + 0 * h)
    assert {r.study for r in sweep_rows(tmp_path)} == {"4.6 (Fig 19a)"}
    assert missing_sweeps(tmp_path) == [s for s in SWEEPS if s != "fig19a_horizon"]


def test_report_command_writes_the_sweep_table(tmp_path):
    sweeps = tmp_path / "sweeps"
    h = np.round(np.arange(1, 61) * 0.05, 10)
    _write_sweep(sweeps, "fig19a_horizon", {"T_horizon": h}, 90.0 + 0 * h)
    readme = tmp_path / "README.md"
    readme.write_text(f"head\n{SWEEP_BEGIN}\nstale table\n{SWEEP_END}\nfoot\n")
    runner = CliRunner()
    # no 4.1-4.4 traces under results/: skipped with a note, the sweep table is still written
    res = runner.invoke(app, ["report", "--results", str(tmp_path / "none"), "--sweeps", str(sweeps),
                              "--readme", str(readme)])
    assert res.exit_code == 0, res.output
    table = (sweeps / "claims_table.md").read_text()
    assert "flat above 1 s" in table and "No results yet for fig06_noise" in table
    text = readme.read_text()
    assert text.startswith(f"head\n{SWEEP_BEGIN}\n| study |") and text.endswith(f"{SWEEP_END}\nfoot\n")
    assert "stale table" not in text
    # nothing to tabulate at all: bad input
    res = runner.invoke(app, ["report", "--results", str(tmp_path / "none"), "--sweeps", str(tmp_path / "x"),
                              "--sweep-table"])
    assert res.exit_code == 2
    res = runner.invoke(app, ["report", "--results", str(tmp_path / "none"), "--sweeps", str(sweeps),
                              "--no-sweep-table"])
    assert res.exit_code == 2
