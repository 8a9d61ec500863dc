"""drillctl sweep: sweep files, the expression evaluator, parallel and Dask execution, resume,
failure recording, and the Fig 19b AR prediction study."""
from __future__ import annotations

import json
import os
import shutil
import signal
import sys
import time
from pathlib import Path

import h5py
import numpy as np
import pandas as pd
import pytest
import yaml
from faultlib import start_sweep_and_wait_for_a_point
from typer.testing import CliRunner

import drillctl.run.scenario as runner_mod
import drillctl.sweep.point as point_mod
from drillctl.cli import app
from drillctl.studies.ar_prediction import forecast_window
from drillctl.studies.expr import Expr, ExprError
from drillctl.sweep import RangeSpec, load_study, plan_sweep, point_seed, run_sweep

ROOT = Path(__file__).resolve().parents[2]
BASE = ROOT / "scenarios" / "single_friction.yaml"
SHIPPED = sorted((ROOT / "scenarios" / "sweeps").glob("*.yaml"))
DRILLCTL = Path(sys.executable).with_name("drillctl")
runner = CliRunner()


def write_sweep(tmp_path: Path, body: dict, name: str = "s.yaml") -> Path:
    data = {"kind": "sweep", "base": str(BASE), **body}
    path = tmp_path / name
    path.write_text(yaml.safe_dump(data, sort_keys=False))
    return path


#: 4 short points with friction noise (so the derived seeds matter), adaptive and LQG
SMALL = {"name": "small", "seed": 11, "set": {"duration": 0.4},
         "grid": [{"name": "N", "path": "controllers.adaptive.N", "values": [30, 60]},
                  {"name": "g", "path": "noise.variance", "values": [1.0, 50.0]}],
         "derived": [{"name": "N_min", "path": "controllers.adaptive.N_min", "expr": "min(N, 20)"}]}


def cli(*args: str):
    return runner.invoke(app, list(args))


# ---------------------------------------------------------------- expression evaluator

@pytest.mark.parametrize("expr, values, expected", [
    ("round(T_N / Ts)", {"T_N": 1.5, "Ts": 0.005}, 300),
    ("min(N, round(0.2 / Ts))", {"N": 60, "Ts": 0.005}, 40),
    ("min(N, round(0.2 / Ts))", {"N": 30, "Ts": 0.005}, 30),
    ("Ts * round(8.0 / Ts)", {"Ts": 0.007}, 0.007 * 1143),
    ("max(2, int(7 / 2)) ** 2 - -1", {}, 10),
    ("floor(x) + ceil(x) + abs(-x) % 2", {"x": 2.5}, 2 + 3 + 0.5),
])
def test_expr_evaluates_arithmetic(expr, values, expected):
    assert Expr(expr).evaluate(values) == expected


@pytest.mark.parametrize("expr", [
    "__import__('os').system('echo hacked')",
    "().__class__.__bases__[0].__subclasses__()",
    "open('/etc/passwd')",
    "eval('1')",
    "x.real",
    "a[0]",
    "lambda: 1",
    "'text'",
    "[1, 2]",
    "(1, 2)",
    "round(x, ndigits=2)",
    "min(*xs)",
    "1 if x else 2",
    "x < 2",
    "x and y",
    "(y := 2)",
    "_secret + 1",
    "f'{x}'",
    "x; y",
    "True + 1",
    "round",
    "1 << 40",
])
def test_expr_rejects_unsafe_or_unsupported(expr):
    with pytest.raises(ExprError):
        Expr(expr)


@pytest.mark.parametrize("expr, values", [
    ("10 ** 100 ** 2", {}), ("x / 0", {"x": 1}), ("missing + 1", {}), ("x * 2", {"x": "a"}),
    ("(-8) ** 0.5", {}), ("9 ** 9 ** 2", {}),
])
def test_expr_evaluation_errors_are_expr_errors(expr, values):
    with pytest.raises(ExprError):
        Expr(expr).evaluate(values)


def test_expr_reports_names():
    assert Expr("min(N, round(0.2 / Ts))").names == {"N", "Ts"}


# ---------------------------------------------------------------- planning

def test_range_values_are_clean_decimals():
    assert RangeSpec(start=0.3, stop=2.0, step=0.1).values() == [round(0.3 + 0.1 * k, 10) for k in range(18)]
    assert RangeSpec(start=0.003, stop=0.007, step=0.00025).values()[-1] == 0.007
    assert RangeSpec(start=0.0, stop=1.0, num=5).values() == [0.0, 0.25, 0.5, 0.75, 1.0]
    ints = RangeSpec(start=0, stop=9, step=1).values()
    assert ints == list(range(10)) and all(type(v) is int for v in ints)


def test_grid_zip_order_derived_values_and_seeds(tmp_path):
    path = write_sweep(tmp_path, {
        "seed": 3, "grid": [{"name": "Ts", "path": "Ts", "values": [0.004, 0.005]}],
        "zip": [{"axes": [{"name": "T_N", "values": [0.5, 1.0]},
                          {"name": "n", "path": "controllers.adaptive.n", "values": [2, 3]}]}],
        "derived": [{"name": "N", "path": "controllers.adaptive.N", "expr": "round(T_N / Ts)"},
                    {"name": "N_min", "path": "controllers.adaptive.N_min", "expr": "min(N, round(0.2 / Ts))"}]})
    plan = plan_sweep(load_study(path), tmp_path / "out")
    got = [(p.values["Ts"], p.values["T_N"], p.values["n"], p.values["N"], p.values["N_min"]) for p in plan.points]
    assert got == [(0.004, 0.5, 2, 125, 50), (0.004, 1.0, 3, 250, 50),
                   (0.005, 0.5, 2, 100, 40), (0.005, 1.0, 3, 200, 40)]
    assert len({p.point_id for p in plan.points}) == 4
    p = plan.points[2]
    assert p.scenario["controllers"][0]["N"] == 100 and p.scenario["Ts"] == 0.005
    assert p.scenario["noise"]["seed"] == p.seed == p.overrides["noise.seed"]
    # the seed is SeedSequence([sweep seed, point key words]) -> independent of order and workers
    again = plan_sweep(load_study(path), tmp_path / "elsewhere")
    assert [q.seed for q in again.points] == [q.seed for q in plan.points]
    assert [q.point_id for q in again.points] == [q.point_id for q in plan.points]
    key = {"fixed": {}, "overrides": {"Ts": 0.005, "controllers.adaptive.n": 2, "controllers.adaptive.N": 100,
                                      "controllers.adaptive.N_min": 40}, "free": {"T_N": 0.5}}
    assert p.seed == point_seed(3, key)
    assert len({q.seed for q in plan.points}) == 4


def test_changed_seed_changes_ids_and_seeds(tmp_path):
    a = plan_sweep(load_study(write_sweep(tmp_path, {**SMALL, "seed": 1}, "a.yaml")), tmp_path / "o")
    b = plan_sweep(load_study(write_sweep(tmp_path, {**SMALL, "seed": 2}, "b.yaml")), tmp_path / "o")
    assert not {p.seed for p in a.points} & {p.seed for p in b.points}
    assert not {p.point_id for p in a.points} & {p.point_id for p in b.points}


@pytest.mark.parametrize("shipped", SHIPPED, ids=[p.stem for p in SHIPPED])
def test_shipped_sweep_files_are_valid(shipped, tmp_path):
    res = cli("sweep", str(shipped), "--dry-run", "--out", str(tmp_path / "o"))
    assert res.exit_code == 0, res.output
    study = load_study(shipped)
    if study.spec.kind == "sweep":
        plan = plan_sweep(study, tmp_path / "o")
        if study.sweep.summary_only:             # the atlas: a dry run validates its first points and corners
            from drillctl.sweep.stream import count_stream

            c = count_stream(plan)
            assert c.invalid == 0 == c.corners_invalid and c.inside == min(plan.n_points, 256) and c.corners
        else:
            assert not plan.invalid
        assert plan.n_points >= 10
        assert f"{plan.n_points} points" in res.output and f"to run: {plan.n_points}" in res.output


def test_fig18a_derives_a_valid_window_for_every_point():
    plan = plan_sweep(load_study(ROOT / "scenarios/sweeps/fig18a_window.yaml"), "/nonexistent")
    for p in plan.points:
        v = p.values
        assert 3 < v["N_min"] <= v["N"] and v["N"] == round(v["T_N"] / v["Ts"])
        assert abs(v["duration"] - 8.0) <= v["Ts"] / 2
    assert sorted({p.values["Ts"] for p in plan.points}) == [0.003, 0.004, 0.005, 0.006, 0.007]


# ---------------------------------------------------------------- bad input: exit 2 with the key path

@pytest.mark.parametrize("body, needle", [
    ({"grid": [{"name": "N", "pathh": "controllers.adaptive.N", "values": [1]}]}, "grid.0.pathh: unknown key"),
    ({"grid": [{"name": "N", "path": "controllers.nope.N", "values": [60]}]}, "grid.0.path"),
    ({"grid": [{"name": "N", "path": "controllers.adaptive.Nx", "values": [60]}]}, "grid.0.path"),
    ({"grid": [{"name": "x", "values": [1]}],
      "derived": [{"name": "N", "expr": "__import__('os').getcwd()"}]}, "derived.0.expr"),
    ({"grid": [{"name": "x", "values": [1]}], "derived": [{"name": "N", "expr": "y + 1"}]}, "unknown name"),
    ({"grid": [{"name": "x", "range": {"start": 0, "stop": 1, "step": 0.5, "num": 3}}]}, "grid.0.range"),
    ({"grid": [{"name": "x", "values": [1]}], "controllers": ["pid"]}, "controllers.0"),
    ({"grid": [{"name": "x", "values": [1]}], "plots": [{"kind": "bar", "x": "x", "file": "a.png"}]}, "plots.0.kind"),
    ({"grid": [{"name": "Jx", "values": [1]}]}, "cannot name a value"),
    ({"grid": [{"name": "ssi", "values": [1]}]}, "cannot name a value"),
    ({"grid": [{"name": "p2p_body3", "values": [1]}]}, "cannot name a value"),
    # a column the summary of the 4-body chain lacks: refused when loaded, before any point runs
    ({"grid": [{"name": "x", "values": [1]}],
      "plots": [{"kind": "line", "x": "x", "y": "p2p_body9", "file": "a.png"}]}, "plots.0.y: 'p2p_body9'"),
    ({"grid": [{"name": "x", "values": [1]}],
      "plots": [{"kind": "line", "x": "x", "y": "status", "file": "a.png"}]}, "plots.0.y: 'status'"),
    ({"grid": [{"name": "v", "values": ["a", "b"]}],
      "plots": [{"kind": "line", "x": "v", "file": "a.png"}]}, "plots.0.x: 'v' takes non-numeric values"),
    ({"grid": [{"name": "s", "path": "noise.seed", "values": [1]}]}, "noise.seed"),
    ({"zip": [{"axes": [{"name": "a", "values": [1, 2]}, {"name": "b", "values": [1]}]}]}, "zip.0"),
    ({"grid": []}, "at least one axis"),
])
def test_bad_sweep_file_exits_2_naming_the_key(tmp_path, body, needle):
    path = write_sweep(tmp_path, body)
    res = cli("sweep", str(path), "--out", str(tmp_path / "o"))
    assert res.exit_code == 2, res.output
    assert str(path) in res.output and needle in res.output, res.output
    assert not (tmp_path / "o").exists()


def test_a_variant_of_a_sweep_is_refused_the_folder_of_the_sweep_and_the_sweep_that_of_a_variant(tmp_path):
    """``--set`` or ``--sweep-set`` into the folder of the sweep made without them (the default
    results/sweeps/<name> of a shipped study, say) is refused before anything is written: its
    compaction would drop the sweep's points from the summary (found by hand: 8 rows of an atlas
    became 4). The same changes again resume; the plain sweep into a variant's folder is refused."""
    from drillctl.errors import InputError
    from drillctl.sweep.engines import sweep_folder

    path = write_sweep(tmp_path, SMALL)
    out = tmp_path / "o"

    def enter(overrides=(), sweep_set=()):
        plan = plan_sweep(load_study(path, list(overrides), list(sweep_set)), out)
        with sweep_folder(plan, "local", None, 1):
            pass

    enter()                                             # writes sweep.json, runs no point
    before = (out / "sweep.json").read_bytes()
    for overrides, sweep_set, said in ((["Ts=0.004"], [], "--set Ts=0.004"), ([], ["seed=12"], "--sweep-set seed=12")):
        with pytest.raises(InputError, match=f"made with no --set or --sweep-set, this one has {said}"):
            enter(overrides, sweep_set)
        assert (out / "sweep.json").read_bytes() == before
    enter()                                             # the sweep itself resumes
    res = cli("sweep", str(path), "--out", str(out), "--set", "Ts=0.004", "--dry-run")
    assert res.exit_code == 2 and "this one has --set Ts=0.004" in res.output, res.output   # as the run would
    out = tmp_path / "variant"
    enter(["Ts=0.004"])
    enter(["Ts=0.004"])                                 # the variant resumes in its own folder
    with pytest.raises(InputError, match="made with --set Ts=0.004, this one has no --set or --sweep-set"):
        enter()
    from drillctl.sweep import default_out_dir

    # without --out, a variant has a folder of its own
    assert default_out_dir(load_study(path)) == Path("results/sweeps/small")
    variant = default_out_dir(load_study(path, ["Ts=0.004"]))
    assert variant.parent == Path("results/sweeps") and variant.name.startswith("small-")
    assert variant == default_out_dir(load_study(path, ["Ts=0.004"])) != default_out_dir(load_study(path, ["Ts=0.002"]))
    assert default_out_dir(load_study(path, [], ["seed=12"])) not in (variant, Path("results/sweeps/small"))


def test_a_folder_where_a_points_file_belongs_is_exit_2_naming_it(tmp_path):
    """A point's point.json replaced by a folder, then the point run again (its files no longer
    match): "cannot write into ..., the finished points are kept", exit 2, naming the file
    (issue #39 item 4; before: exit 1, the point failed with a worker_error)."""
    path = write_sweep(tmp_path, {"name": "one", "set": {"duration": 0.1},
                                  "grid": [{"name": "g", "path": "noise.variance", "values": [0.0]}]})
    out = tmp_path / "o"
    assert cli("sweep", str(path), "--out", str(out), "--jobs", "1", "--no-progress", "--no-plots").exit_code == 0
    (point,) = (out / "points").iterdir()
    (point / "point.json").unlink()
    (point / "point.json").mkdir()
    res = cli("sweep", str(path), "--out", str(out), "--jobs", "1", "--no-progress", "--no-plots")
    assert res.exit_code == 2, res.output
    assert "cannot write into" in res.output and str(point / "point.json") in res.output, res.output
    assert "points are kept" in res.output and "Traceback" not in res.output


def test_validate_reports_every_mistake_of_a_sweep_file_at_once(tmp_path):
    """A sweep file's mistakes come in one ``validate`` (issue #40; before: one per run): the
    file's own (a repeated value, a repeated name, a plot of no value, a hue of no value), then,
    once those are fixed, every controller its base lacks — each line naming its key."""
    body = {"grid": [{"name": "g", "path": "noise.variance", "values": [0, 1]},
                     {"name": "g", "path": "omega_d", "values": [1]}, {"name": "h", "values": [1, 1]}],
            "plots": [{"kind": "line", "x": "gg", "y": "Jx", "file": "a.png", "hue": "zz"}]}
    res = cli("validate", str(write_sweep(tmp_path, body)))
    assert res.exit_code == 2, res.output
    for line in ("  grid.2.values: values of axis h must be unique", "  grid.1.name: value names must be unique",
                 "  plots.0.x: 'gg' is not a value of the sweep", "  plots.0.hue: 'zz' is neither"):
        assert line in res.output, res.output
    body = {"grid": [{"name": "g", "path": "noise.variance", "values": [0, 1]}],
            "controllers": ["adaptive", "lqgg", "pid"]}
    res = cli("validate", str(write_sweep(tmp_path, body)))
    assert res.exit_code == 2, res.output
    assert "invalid sweep file\n  controllers.1: no controller 'lqgg'" in res.output, res.output
    assert "\n  controllers.2: no controller 'pid'" in res.output, res.output


def test_a_sweep_plots_the_stick_slip_metrics(tmp_path, monkeypatch):
    import drillctl.figures.sweep as figures

    drawn, save = {}, figures.save_png
    monkeypatch.setattr(figures, "save_png",
                        lambda fig, path: drawn.setdefault(Path(path).name, fig) and save(fig, path))
    path = write_sweep(tmp_path, {
        "name": "ssi", "set": {"duration": 0.6}, "controllers": ["lqg"],
        "grid": [{"name": "W", "path": "controllers.lqg.W", "values": [1.0, 5.5]}],
        "plots": [{"kind": "line", "x": "W", "y": y, "file": f"{y}.png", "mark_unsettled": False}
                  for y in ("ssi", "t_stuck", "t_settle")]})
    res = cli("sweep", str(path), "--out", str(tmp_path / "o"), "--jobs", "1", "--no-progress")
    assert res.exit_code == 0, res.output
    s = pd.read_csv(tmp_path / "o" / "summary.csv")
    for y in ("ssi", "t_stuck", "t_settle"):
        assert (tmp_path / "o" / f"{y}.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
        (line,) = drawn[f"{y}.png"].axes[0].lines
        np.testing.assert_array_equal(line.get_xdata(), s["W"])
        np.testing.assert_array_equal(line.get_ydata(), s[y])


def _drawn_sweep(monkeypatch, tmp_path, rows: list[dict], plot):
    import drillctl.figures.sweep as figures

    drawn, save = [], figures.save_png
    monkeypatch.setattr(figures, "save_png", lambda fig, path: drawn.append(fig) or save(fig, path))
    figures.plot_sweep(pd.DataFrame(rows), plot, tmp_path / "f.png", "t")
    return drawn[0]


def test_sweep_figures_keep_error_bars_legends_and_units_readable(tmp_path, monkeypatch):
    from drillctl.sweep.spec import SweepSpec

    def shipped_plot(name: str):
        return SweepSpec.model_validate(yaml.safe_load((ROOT / "scenarios" / "sweeps" / name).read_text())).plots[0]

    for path in SHIPPED:                   # every Jx axis with its unit, every other metric named
        for plot in getattr(SweepSpec.model_validate(yaml.safe_load(path.read_text())) if "kind: sweep" in
                            path.read_text() else None, "plots", []):
            if plot.y == "Jx":
                assert "[rad$^2$ s + rad$^2$/s]" in plot.ylabel, (path.name, plot.ylabel)
            else:
                assert plot.ylabel and plot.y.upper() in plot.ylabel.upper(), (path.name, plot.ylabel)
    rng = np.random.default_rng(0)
    gs = [0, 1, 2, 5, 10, 20, 50, 100, 200]
    rows = [{"g": g, "rep": r, "controller": c, "Jx": 80 + 0.1 * g + rng.normal(0, 3), "status": "ok",
             "converged": True} for g in gs for r in range(4) for c in ("adaptive", "lqg")]
    fig = _drawn_sweep(monkeypatch, tmp_path, rows, shipped_plot("fig06_noise.yaml"))
    ax = fig.axes[0]
    xa, xl = (np.asarray(c.lines[0].get_xdata()) for c in ax.containers)   # the two controllers' error bars
    assert np.all(xl - xa > 0.005 * 200) and np.all(np.abs((xa + xl) / 2 - gs) < 1e-9 * 200)   # apart, centred
    renderer = fig.canvas.get_renderer()
    assert not ax.get_legend().get_window_extent(renderer).overlaps(ax.get_window_extent(renderer))
    rows = [{"T_N": t, "Ts": ts, "controller": "adaptive", "Jx": 1.0, "status": "ok", "converged": True}
            for t in (0.5, 1.0) for ts in (0.004, 0.005)]
    fig = _drawn_sweep(monkeypatch, tmp_path, rows, shipped_plot("fig18a_window.yaml"))
    assert [t.get_text() for t in fig.axes[0].get_legend().get_texts()] == ["Ts = 0.004 s", "Ts = 0.005 s"]
    plot = SweepSpec.model_validate({"kind": "sweep", "base": "b.yaml", "grid": [{"name": "W", "values": [1]}],
                                     "plots": [{"kind": "line", "x": "W", "y": "t_stuck", "file": "a.png"}]}).plots[0]
    rows = [{"W": 1.0, "controller": "lqg", "t_stuck": 0.2, "status": "ok", "converged": True}]
    assert _drawn_sweep(monkeypatch, tmp_path, rows, plot).axes[0].get_ylabel() == "t_stuck [s]"


def test_bad_kind_and_missing_base_exit_2(tmp_path):
    p = tmp_path / "k.yaml"
    p.write_text("kind: grid\nbase: x.yaml\n")
    res = cli("sweep", str(p))
    assert res.exit_code == 2 and "kind" in res.output
    p.write_text("kind: sweep\nbase: missing.yaml\ngrid: [{name: x, values: [1]}]\n")
    res = cli("sweep", str(p))
    assert res.exit_code == 2 and "base" in res.output and "missing.yaml" in res.output


def test_bad_engine_options_exit_2(tmp_path):
    path = write_sweep(tmp_path, SMALL)
    assert cli("sweep", str(path), "--engine", "slurm", "--out", str(tmp_path / "o")).exit_code == 2
    assert cli("sweep", str(path), "--scheduler", "tcp://x:1", "--out", str(tmp_path / "o")).exit_code == 2


# ---------------------------------------------------------------- --sweep-set: the sweep file's own fields

def _plan_rows(study, out):
    plan = plan_sweep(study, out)
    return plan.n_points, [(p.point_id, p.seed, p.values) for p in plan.points]


@pytest.mark.parametrize("items, edit", [
    (["seed=7"], lambda d: d.update(seed=7)),
    (["replicates=3"], lambda d: d.update(replicates=3)),
    (["grid.g.values=[5.0]"], lambda d: d["grid"][1].update(values=[5.0])),
    (["grid.1.values=[5.0, 9.0, 20.0]", "grid.N.values=[45]"],
     lambda d: (d["grid"][1].update(values=[5.0, 9.0, 20.0]), d["grid"][0].update(values=[45]))),
    (["set.duration=0.3"], lambda d: d["set"].update(duration=0.3)),
    (["set.Ts=0.004"], lambda d: d["set"].update(Ts=0.004)),
    (["set.controllers.adaptive.n=3"], lambda d: d["set"].update({"controllers.adaptive.n": 3})),
])
def test_a_sweep_set_item_is_the_file_edited_by_hand(tmp_path, items, edit):
    """--sweep-set gives the points (ids, seeds, values) of the same file edited by hand."""
    body = json.loads(json.dumps(SMALL))
    edit(body)
    by_hand = load_study(write_sweep(tmp_path, body, "edited.yaml"))
    study = load_study(write_sweep(tmp_path, SMALL), sweep_set=items)
    assert _plan_rows(study, tmp_path / "o") == _plan_rows(by_hand, tmp_path / "o")
    assert study.spec == by_hand.spec and study.fixed == by_hand.fixed
    assert list(study.sweep_set) == [i.split("=")[0] for i in items]
    assert _plan_rows(study, tmp_path / "o") != _plan_rows(load_study(write_sweep(tmp_path, SMALL)), tmp_path / "o")


def test_a_sweep_set_of_an_axis_values_replaces_its_range_and_shrinks_the_atlas():
    study = load_study(ROOT / "scenarios/sweeps/fig18b_ts.yaml", sweep_set=["grid.Ts.values=[0.004, 0.005]"])
    assert [p.values["Ts"] for p in plan_sweep(study, "/nonexistent").points] == [0.004, 0.005]
    assert study.spec.grid[0].range is None
    back = load_study(ROOT / "scenarios/sweeps/fig18b_ts.yaml",
                      sweep_set=["grid.Ts.values=[1]", "grid.Ts.range={start: 0.004, stop: 0.006, step: 0.001}"])
    assert back.spec.grid[0].values is None and back.spec.grid[0].points() == [0.004, 0.005, 0.006]
    atlas = load_study(ROOT / "scenarios/sweeps/atlas.yaml", sweep_set=["sample.n=64"])
    assert atlas.spec.sample.n == 64 and plan_sweep(atlas, "/nonexistent").n_points == 64
    full = load_study(ROOT / "scenarios/sweeps/atlas.yaml")
    assert full.spec.sample.n == 10000 and full.sweep_set == {}
    assert atlas.spec.model_dump() == {**full.spec.model_dump(), "sample": {**full.spec.sample.model_dump(), "n": 64}}


@pytest.mark.parametrize("args, message", [
    (["--set", "sample.n=64"], "'sample' is a field of the sweep file, not of its base scenario (--set changes "
                               "the base); use --sweep-set sample.n=64"),
    (["--set", "replicates=2"], "use --sweep-set replicates=2"),
    (["--sweep-set", "sample.n=64"], "--sweep-set sample.n: the file has no 'sample' to change (give it "
                                      "whole: --sweep-set sample={...})"),    # SMALL has no sample
    (["--sweep-set", "grid.N.valuez=[1]"], "grid.0.valuez: unknown key (did you mean 'values'?)"),
    (["--sweep-set", "replicates=0"], "invalid sweep file (with --sweep-set replicates)\n  replicates: Input "
                                      "should be greater than or equal to 1"),
    (["--sweep-set", "grid.nosuch.values=[1]"], "--sweep-set grid.nosuch: no list item 'nosuch'"),
    (["--sweep-set", "kind=spectrum"], "the kind of a study cannot be changed"),
    (["--sweep-set", "seed"], "--sweep-set 'seed': expected path.to.key=value"),
    (["--sweep-set", "seed=[1"], "--sweep-set 'seed=[1': value is not valid YAML"),
    (["--set", "noise.seed=3"], "change it (--sweep-set seed=N)"),
    (["--set", "duration=1"], "set by the sweep file's set.duration; change it with --sweep-set set.duration=1"),
])
def test_a_bad_sweep_set_or_a_set_of_the_file_exits_2_naming_it(tmp_path, args, message):
    path = write_sweep(tmp_path, SMALL)
    for command in (["validate", str(path)], ["sweep", str(path), "--dry-run", "--out", str(tmp_path / "o")]):
        res = cli(*command, *args)
        assert res.exit_code == 2 and message in res.output, res.output


def test_a_sweep_set_is_recorded_in_sweep_json_and_refused_on_a_scenario(tmp_path):
    path = write_sweep(tmp_path, SMALL)
    res = cli("sweep", str(path), "--out", str(tmp_path / "o"), "--no-progress", "--jobs", "1", "--no-plots",
              "--sweep-set", "grid.N.values=[30]", "--sweep-set", "grid.g.values=[1.0]", "--set", "Ts=0.004")
    assert res.exit_code == 0, res.output
    meta = json.loads((tmp_path / "o" / "sweep.json").read_text())
    assert meta["sweep_set"] == {"grid.N.values": [30], "grid.g.values": [1.0]}
    assert meta["fixed"] == {"duration": 0.4, "Ts": 0.004} and meta["n_points"] == 1
    assert meta["spec"]["grid"][0]["values"] == [30] and meta["spec"]["grid"][1]["values"] == [1.0]
    res = cli("validate", str(BASE), "--sweep-set", "seed=1")
    assert res.exit_code == 2 and "this is a scenario (use --set)" in res.output


# ---------------------------------------------------------------- the same numbers everywhere

def _numbers(summary: pd.DataFrame) -> pd.DataFrame:
    return summary[["point_id", "controller", "seed", "Jx", "Eu", "t_end", "status"]].reset_index(drop=True)


def _trace_arrays(out: Path, point_id: str) -> dict[str, np.ndarray]:
    with h5py.File(out / "points" / point_id / "traces.h5", "r") as h5:
        return {f"{g}/{k}": h5[g][k][()] for g in h5 for k in ("x", "u", "f", "Jx")}


def test_ctrl_c_while_the_pool_starts_its_workers_is_handled_once_they_have_started():
    # a worker interrupted half-way through its start is unknown to the pool, which cannot stop
    # it: Ctrl-C is held back while the workers start, then raised as usual
    from drillctl.run import interrupts

    before = signal.getsignal(signal.SIGINT)
    signal.signal(signal.SIGINT, signal.SIG_DFL)
    interrupts.install()
    reached = False
    try:
        with pytest.raises(KeyboardInterrupt):
            with interrupts.held():
                os.kill(os.getpid(), signal.SIGINT)
                time.sleep(0.2)
                reached = True
        assert reached and interrupts.requested()
        assert signal.getsignal(signal.SIGINT) is not signal.SIG_DFL     # drillctl's handler is back
    finally:
        signal.signal(signal.SIGINT, before)
        interrupts._flag.clear()


@pytest.mark.slow
def test_a_local_pool_has_let_go_of_its_queues_when_the_sweep_returns(tmp_path):
    # a pool thread still holding its queues when the process leaves leaves their named
    # semaphores to multiprocessing's resource tracker, which prints "leaked semaphore" warnings
    # to the user; the sweep waits for the pool to let go of them
    import threading

    path = write_sweep(tmp_path, SMALL)
    res = run_sweep(plan_sweep(load_study(path), tmp_path / "out"), jobs=2, progress=False, plots=False)
    assert len(res.ran) == 4
    alive = [t.name for t in threading.enumerate() if "ExecutorManager" in type(t).__name__]
    assert not alive, alive


@pytest.mark.slow
def test_one_two_workers_and_dask_give_identical_numbers(tmp_path):
    distributed = pytest.importorskip("distributed")
    path = write_sweep(tmp_path, SMALL)
    study = load_study(path)
    serial = run_sweep(plan_sweep(study, tmp_path / "j1"), jobs=1, progress=False, plots=False)
    pool = run_sweep(plan_sweep(study, tmp_path / "j2"), jobs=2, progress=False, plots=False)
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=False,
                                  dashboard_address=None) as cluster:
        res = cli("sweep", str(path), "--out", str(tmp_path / "dask"), "--engine", "dask",
                  "--scheduler", cluster.scheduler_address, "--no-plots")
    assert res.exit_code == 0, res.output
    assert "ran 4 points" in res.output
    assert len(serial.ran) == len(pool.ran) == 4
    assert (serial.summary["status"] == "ok").all() and len(serial.summary) == 8
    assert serial.summary["seed"].nunique() == 4
    csv = {k: pd.read_csv(tmp_path / k / "summary.csv") for k in ("j1", "j2", "dask")}
    pd.testing.assert_frame_equal(_numbers(serial.summary), _numbers(csv["j1"]), check_exact=True)
    for other in ("j2", "dask"):
        pd.testing.assert_frame_equal(_numbers(csv["j1"]), _numbers(csv[other]), check_exact=True)
    for pid in serial.summary["point_id"].unique():
        a = _trace_arrays(tmp_path / "j1", pid)
        for other in ("j2", "dask"):
            b = _trace_arrays(tmp_path / other, pid)
            assert a.keys() == b.keys()
            for k in a:
                np.testing.assert_array_equal(a[k], b[k], err_msg=f"{other} {pid} {k}")
    # the noise seed reached the runs: different g or seed gives different friction signals
    f = [_trace_arrays(tmp_path / "j1", pid)["adaptive/f"] for pid in serial.summary["point_id"].unique()]
    assert not np.array_equal(f[0], f[1])


@pytest.mark.slow
def test_a_dask_worker_that_cannot_import_the_users_controller_names_itself_and_the_fix(tmp_path, monkeypatch):
    """A ``kind: python`` controller importable where the sweep is planned but not on the workers
    (their folder and sys.path lack its package): each point fails naming the worker's address,
    the module and the fix (PYTHONPATH when starting the workers); workers started with the
    package on their path compute it (issue #24: the error named neither)."""
    distributed = pytest.importorskip("distributed")
    proj = tmp_path / "proj"
    (proj / "userctl_issue24").mkdir(parents=True)
    (proj / "userctl_issue24" / "__init__.py").write_text("")
    (proj / "userctl_issue24" / "pi.py").write_text((ROOT / "examples" / "pi_antiwindup.py").read_text())
    elsewhere = tmp_path / "elsewhere"
    elsewhere.mkdir()
    monkeypatch.chdir(elsewhere)
    with distributed.LocalCluster(n_workers=1, threads_per_worker=1, processes=True,
                                  dashboard_address=None) as cluster:   # started before the package is on the path
        monkeypatch.chdir(proj)                  # where the user plans the sweep: the package imports
        base = tmp_path / "base.yaml"
        base.write_text(BASE.read_text().replace("controllers:", "controllers:\n  - {name: my_pi, kind: python, "
                                                 "class: 'userctl_issue24.pi:PIAntiWindup'}", 1))
        path = write_sweep(tmp_path, {"name": "user", "base": str(base), "controllers": ["my_pi"],
                                      "set": {"duration": 0.2},
                                      "grid": [{"name": "Kp", "path": "controllers.my_pi.params.Kp",
                                                "values": [1.0, 2.0]}]})
        study = load_study(path)
        res = run_sweep(plan_sweep(study, tmp_path / "out"), engine="dask", scheduler=cluster.scheduler_address,
                        progress=False, plots=False)
        worker = next(iter(cluster.scheduler_info["workers"]))
    msgs = list(res.summary["message"])
    assert list(res.summary["status"]) == ["worker_error"] * 2, msgs
    for m in msgs:
        assert m.startswith(f"SweepError: worker {worker}: cannot import 'userctl_issue24.pi' "
                            "(No module named 'userctl_issue24'): start the workers with that package's "
                            "folder on their PYTHONPATH"), m
        assert f"this worker's folder: {elsewhere}" in m
    # workers that have the package on their path (here: a LocalCluster started from its folder)
    monkeypatch.syspath_prepend(str(proj))
    again = run_sweep(plan_sweep(study, tmp_path / "out"), engine="dask", jobs=1, progress=False, plots=False)
    assert list(again.summary["status"]) == ["ok"] * 2, list(again.summary["message"])


# ---------------------------------------------------------------- resume

def _stamp(out: Path, point_id: str) -> dict[str, tuple[int, int]]:
    d = out / "points" / point_id
    return {f.name: (f.stat().st_ino, f.stat().st_mtime_ns) for f in sorted(d.iterdir())}


def test_killed_sweep_resumes_without_recomputing(tmp_path):
    Ns = [40, 50, 60, 70, 80, 90, 100, 110]
    body = {"name": "killme", "seed": 5, "controllers": ["adaptive"], "set": {"duration": 3.0},
            "grid": [{"name": "N", "path": "controllers.adaptive.N", "values": Ns}]}
    path = write_sweep(tmp_path, body)
    out = tmp_path / "out"
    proc = start_sweep_and_wait_for_a_point(path, out, tmp_path, jobs=1)
    try:
        os.killpg(proc.pid, signal.SIGKILL)             # a crash: no clean-up at all
    finally:
        proc.wait(timeout=30)
    assert proc.returncode == -signal.SIGKILL
    finished = [p.parent.name for p in out.glob("points/*/point.json")]
    assert 1 <= len(finished) < len(Ns)
    before = {pid: _stamp(out, pid) for pid in finished}

    res = cli("sweep", str(path), "--out", str(out), "--dry-run")
    assert f"done: {len(finished)} (0 failed)" in res.output and f"to run: {len(Ns) - len(finished)}" in res.output

    res = cli("sweep", str(path), "--out", str(out), "--jobs", "1", "--no-progress", "--no-plots")
    assert res.exit_code == 0, res.output
    assert f"ran {len(Ns) - len(finished)} points, skipped {len(finished)} finished" in res.output
    for pid, stamp in before.items():
        assert _stamp(out, pid) == stamp                 # untouched: same inode, same mtime
    summary = pd.read_csv(out / "summary.csv")
    assert list(summary["N"]) == Ns and (summary["status"] == "ok").all()
    assert len(list(out.glob("points/*/point.json"))) == len(Ns)
    assert not list(out.rglob("*.tmp"))                  # no half-written file was left to read


@pytest.mark.slow
def test_ctrl_c_with_two_workers_exits_130_and_resumes(tmp_path):
    # --jobs 2: two workers started by the fork server compute and write points; Ctrl-C (SIGINT to the process group,
    # as a terminal sends it) stops them, keeps what is finished and leaves no half-written file
    Ns = [40, 50, 60, 70, 80, 90, 100, 110]
    body = {"name": "ctrlc", "seed": 6, "controllers": ["adaptive"], "set": {"duration": 3.0},
            "grid": [{"name": "N", "path": "controllers.adaptive.N", "values": Ns}]}
    path = write_sweep(tmp_path, body)
    out = tmp_path / "out"
    proc = start_sweep_and_wait_for_a_point(path, out, tmp_path, jobs=2)
    try:
        os.killpg(proc.pid, signal.SIGINT)
        _, err = proc.communicate(timeout=30)
    finally:
        if proc.poll() is None:
            os.killpg(proc.pid, signal.SIGKILL)
            proc.wait(timeout=30)
    assert proc.returncode == 130, err.decode()
    assert "resume" in err.decode()
    finished = [p.parent.name for p in out.glob("points/*/point.json")]
    assert 1 <= len(finished) < len(Ns)
    assert not list(out.rglob("*.tmp"))
    assert len(pd.read_csv(out / "summary.csv")) == len(finished)
    before = {pid: _stamp(out, pid) for pid in finished}
    res = cli("sweep", str(path), "--out", str(out), "--jobs", "2", "--no-progress", "--no-plots")
    assert res.exit_code == 0, res.output
    assert f"ran {len(Ns) - len(finished)} points, skipped {len(finished)} finished" in res.output
    for pid, stamp in before.items():
        assert _stamp(out, pid) == stamp
    summary = pd.read_csv(out / "summary.csv")
    assert list(summary["N"]) == Ns and (summary["status"] == "ok").all()


def test_interrupt_keeps_finished_points_and_rerun_computes_the_rest(tmp_path, monkeypatch):
    path = write_sweep(tmp_path, {"name": "intr", "controllers": ["lqg"], "set": {"duration": 0.2},
                                  "grid": [{"name": "g", "path": "noise.variance", "values": [0, 1, 2, 3, 4]}]})
    out = tmp_path / "out"
    calls: list[int] = []
    real = point_mod.compute_point

    def flaky(task):
        calls.append(task.index)
        if len(calls) == 3:
            raise KeyboardInterrupt                      # Ctrl-C during the third point
        return real(task)

    monkeypatch.setattr(point_mod, "compute_point", flaky)
    res = cli("sweep", str(path), "--out", str(out), "--jobs", "1", "--no-progress")
    assert res.exit_code == 130 and "resume" in res.output
    assert len(pd.read_csv(out / "summary.csv")) == 2    # the summary of what is done
    calls.clear()
    monkeypatch.setattr(point_mod, "compute_point", real)
    plan = plan_sweep(load_study(path), out)
    assert len(plan.done) == 2 and len(plan.to_run()) == 3
    result = run_sweep(plan, jobs=1, progress=False, plots=False)
    assert len(result.ran) == 3 and len(result.skipped) == 2 and result.ok
    assert list(result.summary["g"]) == [0, 1, 2, 3, 4]


def test_changed_base_scenario_reruns_points(tmp_path):
    base = tmp_path / "base.yaml"
    base.write_text(BASE.read_text())
    path = tmp_path / "s.yaml"
    path.write_text(yaml.safe_dump({"kind": "sweep", "base": "base.yaml", "controllers": ["lqg"],
                                    "set": {"duration": 0.1},
                                    "grid": [{"name": "g", "path": "noise.variance", "values": [0, 1]}]}))
    run_sweep(plan_sweep(load_study(path), tmp_path / "o"), jobs=1, progress=False, plots=False)
    assert len(plan_sweep(load_study(path), tmp_path / "o").to_run()) == 0
    base.write_text(BASE.read_text().replace("omega_d: 10.0", "omega_d: 9.0"))
    assert len(plan_sweep(load_study(path), tmp_path / "o").to_run()) == 2


# ---------------------------------------------------------------- failing points

@pytest.mark.filterwarnings("ignore:overflow encountered:RuntimeWarning")
def test_failing_points_are_recorded_and_the_others_finish(tmp_path, monkeypatch):
    # point 0 fine; point 1: omega_d = 1e200 puts the error past DIVERGED_ERROR at once (status
    # diverged, recorded by the simulation itself); point 2: N = 2 is
    # rejected by the scenario validator (invalid); point 3: the simulation raises (error)
    path = write_sweep(tmp_path, {
        "name": "fails", "set": {"duration": 0.3},
        "zip": [{"axes": [{"name": "omega_d", "path": "omega_d", "values": [10.0, 1.0e200, 10.0, 9.0]},
                          {"name": "N", "path": "controllers.adaptive.N", "values": [60, 60, 2, 60]}]}],
        "derived": [{"name": "N_min", "path": "controllers.adaptive.N_min", "expr": "min(N, 40)"}],
        "plots": [{"kind": "line", "x": "N", "y": "Jx", "hue": "controller", "file": "f.png"}]})
    real = runner_mod.simulate

    def boom(problem, controller, *a, **k):
        if problem.omega_d == 9.0 and controller.name == "adaptive":
            raise RuntimeError("injected failure")
        return real(problem, controller, *a, **k)

    monkeypatch.setattr(runner_mod, "simulate", boom)
    out = tmp_path / "out"
    res = cli("sweep", str(path), "--out", str(out), "--jobs", "1", "--no-progress")
    assert res.exit_code == 1, res.output
    s = pd.read_csv(out / "summary.csv", keep_default_na=False)
    status = {(r.point, r.controller): r.status for r in s.itertuples()}
    assert status == {(0, "adaptive"): "ok", (0, "lqg"): "ok", (1, "adaptive"): "diverged", (1, "lqg"): "diverged",
                      (2, "adaptive"): "invalid", (2, "lqg"): "invalid",
                      (3, "adaptive"): "error", (3, "lqg"): "ok"}
    msg = dict(zip(zip(s.point, s.controller), s.message))
    assert "N = 2 must be >= n + 1" in msg[(2, "adaptive")]
    assert "injected failure" in msg[(3, "adaptive")]
    assert "error |ε| > 1e+06" in msg[(1, "lqg")]
    assert (out / "f.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    meta = json.loads((out / "points" / s.loc[s.point == 3, "point_id"].iloc[0] / "point.json").read_text())
    assert meta["status"] == "error"
    # a rerun skips the recorded failures (still exit 1); --retry-failed runs them again
    monkeypatch.setattr(runner_mod, "simulate", real)
    res = cli("sweep", str(path), "--out", str(out), "--jobs", "1", "--no-progress", "--no-plots")
    assert res.exit_code == 1 and "ran 0 points" in res.output
    res = cli("sweep", str(path), "--out", str(out), "--jobs", "1", "--no-progress", "--no-plots",
              "--retry-failed")
    assert "ran 2 points" in res.output                  # the non-finite and the error point
    s = pd.read_csv(out / "summary.csv", keep_default_na=False)
    assert s.loc[s.point == 3, "status"].tolist() == ["ok", "ok"]


# ---------------------------------------------------------------- Fig 19b

def test_ar2_forecasts_a_damped_sinusoid_exactly_and_ar1_cannot():
    # f_k = r^k cos(w k) satisfies f_k = 2 r cos(w) f_{k-1} - r^2 f_{k-2}: exactly AR(2)
    Ts, r, w = 0.005, 0.995, 2 * np.pi * 1.4 * 0.005
    k = np.arange(1601)
    t, f = k * Ts, 5.0 * r ** k * np.cos(w * k + 0.3)
    res = forecast_window(t, f, [1, 2, 3], 220, 3.5, 7.0, 0.5)
    by_n = {fc.n: fc for fc in res.forecasts}
    assert res.i_start == 700 and res.i_window0 == 481 and res.i_end == 1400
    assert by_n[2].order == 2
    np.testing.assert_allclose(by_n[2].theta, [2 * r * np.cos(w), -r ** 2], rtol=1e-9)
    assert by_n[2].rel_rms < 1e-8
    assert by_n[1].rel_rms > 0.5                        # a first-order model cannot oscillate
    assert np.isclose(res.signal_rms, np.sqrt(np.mean(f[701:1401] ** 2)))


def test_ar_prediction_study_from_the_cli(tmp_path):
    path = tmp_path / "ar.yaml"
    path.write_text(yaml.safe_dump({
        "kind": "ar_prediction", "name": "ar", "base": str(BASE), "set": {"duration": 1.6},
        "controller": "adaptive", "orders": [1, 2, 3], "N": 100,
        "windows": [{"name": "w", "t_start": 1.0, "t_end": 1.6}], "file": "ar.png"}))
    out = tmp_path / "out"
    res = cli("sweep", str(path), "--out", str(out))
    assert res.exit_code == 0, res.output
    s = pd.read_csv(out / "summary.csv")
    assert list(s["n"]) == [1, 2, 3] and (s["status"] == "ok").all()
    assert np.all(np.isfinite(s["rms"])) and np.all(s["rms_first"] > 0)
    fc = pd.read_csv(out / "forecast.csv")
    assert len(fc) == 121 and {"measurement", "ar1", "ar2", "ar3"} <= set(fc.columns)
    assert (out / "ar.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    path.write_text(path.read_text().replace("t_end: 1.6", "t_end: 2.0"))
    res = cli("sweep", str(path), "--out", str(out))
    assert res.exit_code == 2 and "windows.0.t_end" in res.output


@pytest.mark.slow
def test_a_dask_scheduler_that_accepts_and_never_answers_times_out(monkeypatch):
    """A listener on 127.0.0.1 that accepts the TCP connection and never speaks: connecting
    gives up after DASK_CONNECT_TIMEOUT with a SweepError naming the address, not a hang."""
    pytest.importorskip("distributed")
    import socket
    import threading

    import drillctl.sweep.engines as engines_mod
    from drillctl.errors import SweepError

    monkeypatch.setattr(engines_mod, "DASK_CONNECT_TIMEOUT", 3.0)
    srv = socket.socket()
    srv.bind(("127.0.0.1", 0))
    srv.listen(8)
    accepted: list[socket.socket] = []

    def accept() -> None:
        while True:
            try:
                accepted.append(srv.accept()[0])
            except OSError:                     # the socket was closed: the test is over
                return

    thread = threading.Thread(target=accept, daemon=True)
    thread.start()
    address = f"tcp://127.0.0.1:{srv.getsockname()[1]}"
    try:
        t0 = time.monotonic()
        with pytest.raises(SweepError, match="no answer within") as err:
            engines_mod.DaskEngine(address, 1)
        assert address in str(err.value)
        assert time.monotonic() - t0 < 20
    finally:
        srv.close()
        for conn in accepted:
            conn.close()
        thread.join(5)


def test_a_sweep_line_is_the_mean_of_the_ok_rows_with_their_standard_error():
    """drillctl.figures.sweep._draw_line on hand-made rows: at x = 1 the ok values 1, 2, 3 (mean
    2, sd 1, sem 1/√3), at x = 2 the ok values 4, 6 (mean 5, sd √2, sem 1) and a failed row of
    100 left out of the mean (a cross on the axis instead)."""
    from matplotlib.figure import Figure

    from drillctl.figures.sweep import _draw_line
    from drillctl.sweep.spec import PlotSpec

    rows = pd.DataFrame({"x": [1.0, 1.0, 1.0, 2.0, 2.0, 2.0], "Jx": [1.0, 2.0, 3.0, 4.0, 6.0, 100.0],
                         "status": ["ok"] * 5 + ["error"], "converged": [True] * 6})
    spec = PlotSpec(kind="line", x="x", y="Jx", file="a.png", errorbars="sem", mark_unsettled=False)
    ax = Figure().subplots()
    assert _draw_line(ax, rows, spec, "C0", "-", "hand") == (0, 1)
    np.testing.assert_allclose(ax.lines[0].get_ydata(), [2.0, 5.0], rtol=1e-15)
    bars = [np.asarray(seg) for seg in ax.collections[0].get_segments()]    # (x, y − e) to (x, y + e)
    np.testing.assert_allclose([(b[1, 1] - b[0, 1]) / 2 for b in bars], [1 / np.sqrt(3), 1.0], rtol=1e-12)


def test_engine_options_need_a_job_and_leftovers_go_from_every_point_folder(tmp_path):
    """--jobs 0 is refused, 1 is not; a killed writer's temporary files (.name.tmp) go, from the
    sweep folder and from each point's folder, and the finished files stay."""
    from drillctl.errors import SweepError
    from drillctl.sweep.engines import _remove_leftovers, check_engine

    with pytest.raises(SweepError, match="--jobs 0: need at least 1"):
        check_engine("local", None, 0)
    check_engine("local", None, 1)
    point = tmp_path / "points" / "abc"
    point.mkdir(parents=True)
    for name in (".summary.csv.1.tmp", "points/abc/.traces.h5.2.tmp", "points/abc/summary.csv", "summary.csv"):
        (tmp_path / name).write_text("x")
    _remove_leftovers(tmp_path)
    assert sorted(str(p.relative_to(tmp_path)) for p in tmp_path.rglob("*") if p.is_file()) == [
        "points/abc/summary.csv", "summary.csv"]


def test_the_corners_of_a_sample_hold_the_grid_at_its_first_value_and_failed_points_are_rerun_on_request(tmp_path):
    """corner_points: a parameter sampled on [20, 50] N m beside a grid axis of 1 and 50 gives
    the corners T_C = 20 and 50, each with the grid axis at its first value, 1. SweepPlan.to_run:
    of the points a (done), b (done, failed) and c, c runs; with retry_failed, b and c."""
    from dataclasses import replace

    from drillctl.sweep.plan import corner_points

    path = write_sweep(tmp_path, {"name": "c", "grid": [{"name": "g", "path": "noise.variance", "values": [1.0, 50.0]}],
                                  "sample": {"method": "sobol", "n": 4, "parameters": [
                                      {"name": "T_C", "path": "friction.0.stages.0.T_C", "low": 20.0, "high": 50.0}]}})
    study = load_study(path)
    corners = list(corner_points(study, ("adaptive",)))
    assert [c.values for c in corners] == [{"g": 1.0, "T_C": 20.0}, {"g": 1.0, "T_C": 50.0}]
    assert not any(c.error for c in corners)
    plan = plan_sweep(load_study(write_sweep(tmp_path, SMALL, "grid.yaml")), tmp_path / "out")
    a, b, c = (replace(plan.points[0], point_id=i) for i in "abc")
    plan = replace(plan, points=[a, b, c], done=frozenset("ab"), done_failed=frozenset("b"))
    assert [p.point_id for p in plan.to_run()] == ["c"]
    assert [p.point_id for p in plan.to_run(retry_failed=True)] == ["b", "c"]


def test_a_box_with_more_corners_than_a_dry_run_checks_gives_that_many_of_its_corners(tmp_path):
    """corner_points with ``most`` below the box's 2^3 corners: that many, distinct, each one of
    the corners (the k-th of itertools.product decoded right), the same for the same seed."""
    from drillctl.sweep.plan import corner_points, n_corners

    path = write_sweep(tmp_path, {"name": "c", "sample": {"method": "sobol", "n": 4, "parameters": [
        {"name": "T_C", "path": "friction.0.stages.0.T_C", "low": 20.0, "high": 50.0},
        {"name": "w", "path": "omega_d", "low": 5.0, "high": 20.0},
        {"name": "g", "path": "noise.variance", "low": 0.0, "high": 200.0}]}})
    study = load_study(path)
    every = [tuple(c.values.items()) for c in corner_points(study, ("adaptive",))]
    some = [tuple(c.values.items()) for c in corner_points(study, ("adaptive",), most=3, seed=1)]
    assert n_corners(study) == 8 == len(set(every))
    assert len(set(some)) == 3 and set(some) <= set(every)
    assert some == [tuple(c.values.items()) for c in corner_points(study, ("adaptive",), most=3, seed=1)]


def test_when_a_worker_dies_the_points_not_written_are_reported_and_the_rest_computed_here(tmp_path, monkeypatch):
    """_run_processes with 2 workers whose pool breaks on p0 while p1 has written its point.json
    (the pool replaced by one that says so; no process started): p0 is reported with the pool's
    error, p1 is left as finished (not reported: the summary reads it from disk), p2 and p3 are
    computed in this process."""
    from concurrent.futures import Future
    from concurrent.futures.process import BrokenProcessPool

    import drillctl.sweep.engines as engines
    from drillctl.sweep.point import PointRecord, PointTask

    class BrokenPool:
        def submit(self, fn, task, out_dir):
            fut = Future()
            if task.point_id == "p0":
                fut.set_exception(BrokenProcessPool("a worker died"))
            return fut                                   # p1: still running when the pool broke

    tasks = [PointTask(f"p{i}", i, {}, ("a",), "s.yaml") for i in range(4)]
    (tmp_path / "points" / "p1").mkdir(parents=True)
    (tmp_path / "points" / "p1" / "point.json").write_text("{}")
    monkeypatch.setattr(engines, "_pool", lambda jobs, method: BrokenPool())
    monkeypatch.setattr(engines, "_stop", lambda ex, before: None)
    monkeypatch.setattr(engines, "run_point", lambda t, out: PointRecord(t.point_id, "ok", "", [], 0.0))
    done = []
    engines._run_processes(tasks, str(tmp_path), 2, lambda t, rec, err: done.append(
        (t.point_id, rec.status if rec else type(err).__name__)))
    assert done == [("p0", "BrokenProcessPool"), ("p2", "ok"), ("p3", "ok")]


def test_a_point_whose_folder_became_a_file_is_computed_again(tmp_path):
    """A finished point's folder replaced by a file: the next run computes it again into a
    folder (it failed at every run, the file in the way; issue #39), with the numbers of the
    first run; the other point is skipped."""
    from drillctl.sweep.layout import point_dir

    path = tmp_path / "s.yaml"
    path.write_text(yaml.safe_dump({"kind": "sweep", "base": str(BASE), "controllers": ["lqg"],
                                    "set": {"duration": 0.1},
                                    "grid": [{"name": "g", "path": "noise.variance", "values": [0, 1]}]}))
    first = run_sweep(plan_sweep(load_study(path), tmp_path / "o"), jobs=1, progress=False, plots=False)
    pid = first.summary["point_id"].iloc[0]
    d = point_dir(tmp_path / "o", pid)
    shutil.rmtree(d)
    d.write_text("not a folder\n")
    plan = plan_sweep(load_study(path), tmp_path / "o")
    assert [p.point_id for p in plan.to_run()] == [pid]
    again = run_sweep(plan, jobs=1, progress=False, plots=False)
    assert again.ok and len(again.ran) == 1 and len(again.skipped) == 1, again.summary.to_dict("records")
    assert d.is_dir() and (d / "point.json").is_file()
    assert len(plan_sweep(load_study(path), tmp_path / "o").to_run()) == 0
    pd.testing.assert_frame_equal(_numbers(again.summary), _numbers(first.summary))


def test_a_bit_rock_sweep_may_plot_its_bit_metrics_and_no_axis_takes_their_names():
    """A sweep's summary.csv holds one column per name: an axis named wob would overwrite the
    measured weight on bit of every bit-rock row (it did, in the shipped map); rop, wob and tob are
    what a bit-rock sweep's plot may show, and only there."""
    runner = CliRunner()
    src = ROOT / "scenarios" / "sweeps" / "bit_rock_map.yaml"
    ok = runner.invoke(app, ["validate", str(src), "--sweep-set", "plots.0.y=rop"])
    assert ok.exit_code == 0, ok.output
    clash = runner.invoke(app, ["validate", str(src), "--sweep-set", "grid.hook_load.name=wob"])
    assert clash.exit_code == 2 and "grid.0.name: 'wob' cannot name a value" in clash.output, clash.output
    lumped = runner.invoke(app, ["validate", str(ROOT / "scenarios" / "sweeps" / "fig06_noise.yaml"),
                                 "--sweep-set", "plots.0.y=rop"])
    assert lumped.exit_code == 2 and "'rop' is not a numeric column" in lumped.output, lumped.output


def test_an_unknown_axis_path_is_named_as_set_takes_it_without_pydantics_union_tags():
    """pydantic locates an error in a friction entry at friction.0.bit_rock.hook...: the message
    names the path a user types, friction.0.hook.wobb, with the key it meant."""
    res = runner.invoke(app, ["sweep", str(ROOT / "scenarios" / "sweeps" / "bit_rock_map.yaml"), "--dry-run",
                              "--sweep-set", "grid.hook_load.path=friction.0.hook.wobb"])
    assert res.exit_code == 2 and "(unknown key friction.0.hook.wobb) (did you mean 'wob'?)" in res.output, res.output
