"""Output layer: metrics, HDF5 traces, CSV summary, plots."""
from __future__ import annotations

import re
import subprocess
import sys
from pathlib import Path

import h5py
import numpy as np
import pandas as pd
import pytest
import xarray as xr

import drillctl.io.traces as traces_mod
from drillctl.analysis.metrics import CONVERGED_TOL, converged, peak_to_peak, summary_metrics
from drillctl.controllers import LQG, AdaptiveLQR
from drillctl.figures.run import FIGURES, draw_figure, plot_run
from drillctl.io.summary import summary_table, write_summary
from drillctl.io.traces import load_traces, read_attrs, read_traces, write_traces
from drillctl.plant.chain import Plant, state_labels
from drillctl.plant.friction import FrictionLaw, FrictionSchedule
from drillctl.sim.simulate import Problem, Trace, simulate

TABLE2 = FrictionLaw(T_C=60.0, T_B=190.0, c_v=0.05, f_T=0.001, phi_c=1e-4)   # SPEC §6, Table 2
ROOT = {"scenario": "tiny", "scenario_yaml": "name: tiny\nduration: 0.3\n", "drillctl_version": "0.1.0",
        "seed": 7}
CORE = ("x", "eps", "u", "f", "Jx", "Eu", "ctrl_ns")
PNG_SIGNATURE = b"\x89PNG\r\n\x1a\n"


@pytest.fixture(scope="module")
def problem() -> Problem:
    return Problem(plant=Plant(), frictions=(FrictionSchedule.constant(3, TABLE2),), omega_d=10.0,
                   Ts=0.005, duration=0.3, Q=np.diag([1.0] * 8 + [0.0]), R=1e-4)


@pytest.fixture(scope="module")
def runs(problem: Problem) -> dict[str, Trace]:
    return {"adaptive": simulate(problem, AdaptiveLQR("adaptive", N_min=10, N=20)),
            "lqg": simulate(problem, LQG("lqg"))}


@pytest.fixture(scope="module")
def h5file(tmp_path_factory, problem: Problem, runs: dict[str, Trace]) -> Path:
    path = tmp_path_factory.mktemp("h5") / "tiny.h5"
    write_traces(path, runs, problem.plant, problem.friction_bodies, ROOT)
    return path


def synthetic(t: np.ndarray, eps: np.ndarray, status: str = "ok", n_fr: int = 1) -> Trace:
    K, nx = eps.shape
    return Trace(t=t, x=eps.copy(), eps=eps, u=np.zeros(K), f=np.zeros((K, n_fr)), Jx=np.zeros(K),
                 Eu=np.zeros(K), ctrl_ns=np.zeros(K, dtype=np.int64), info={}, events=0, status=status)


# ---------------------------------------------------------------- HDF5 round trip

def test_arrays_round_trip_exactly(h5file: Path, runs: dict[str, Trace]) -> None:
    data = read_traces(h5file)
    assert list(data) == ["adaptive", "lqg"]                      # file keeps the run order
    assert "ar_theta" in runs["adaptive"].info                    # the diagnostics are exercised
    for name, tr in runs.items():
        d = data[name]
        np.testing.assert_array_equal(d["time"], tr.t)
        for key in CORE:
            ref = getattr(tr, key)
            assert d[key].dtype == ref.dtype and d[key].shape == ref.shape
            assert np.array_equal(d[key], ref), key
        for key, ref in tr.info.items():
            assert d[key].dtype == ref.dtype
            assert np.array_equal(d[key], ref, equal_nan=True), key
        assert list(d["state"]) == list(d["state_label"]) == state_labels(4)      # names, as str
        np.testing.assert_array_equal(d["friction"], [3])
    np.testing.assert_array_equal(data["adaptive"]["ar_lag"], [1, 2, 3])


def test_load_traces_rebuilds_trace(h5file: Path, runs: dict[str, Trace]) -> None:
    loaded = load_traces(h5file)
    for name, tr in runs.items():
        lt = loaded[name]
        assert (lt.status, lt.message, lt.events) == (tr.status, tr.message, tr.events)
        assert set(lt.info) == set(tr.info)
        for key in ("t",) + CORE:
            assert np.array_equal(getattr(lt, key), getattr(tr, key))


def test_attributes(h5file: Path, runs: dict[str, Trace]) -> None:
    attrs = read_attrs(h5file)
    for key, value in ROOT.items():
        assert attrs["/"][key] == value
    assert attrs["/"]["n_bodies"] == 4
    assert list(attrs["/"]["friction_bodies"]) == [3]
    for name, tr in runs.items():
        a = attrs[name]
        assert (a["status"], a["message"], a["events"]) == (tr.status, tr.message, tr.events)
    with h5py.File(h5file, "r") as h5:
        for grp in h5.values():
            for key, ds in grp.items():
                assert ds.attrs["units"] != "" and ds.attrs["description"] != "", key
        state = h5["adaptive/state"]
        assert state.attrs["labels"] == "phi0,phi1,phi2,phi3,dphi0,dphi1,dphi2,dphi3,T_D"
        assert list(state.attrs["units_per_state"]) == ["rad"] * 4 + ["rad/s"] * 4 + ["N m"]
        assert h5["adaptive/time"].attrs["units"] == "s"
        assert h5["adaptive/u"].attrs["units"] == "V"
        assert h5["adaptive/f"].attrs["units"] == "N m"
        assert h5["adaptive/Eu"].attrs["units"] == "J"


def test_xarray_opens_groups_with_named_dims(h5file: Path, runs: dict[str, Trace]) -> None:
    for name, tr in runs.items():
        with xr.open_dataset(h5file, group=name, engine="h5netcdf") as ds:
            assert not [d for d in ds.dims if str(d).startswith("phony")]
            assert ds["x"].dims == ("time", "state")
            assert ds["eps"].dims == ("time", "state")
            assert ds["u"].dims == ("time",)
            assert ds["f"].dims == ("time", "friction")
            assert ds.sizes["time"] == len(tr.t) and ds.sizes["state"] == 9
            assert ds["Jx"].dtype == np.float64 and ds["ctrl_ns"].dtype == np.int64   # not decoded
            np.testing.assert_array_equal(ds["time"].values, tr.t)
            np.testing.assert_array_equal(ds["eps"].values, tr.eps)
            assert ds.attrs["status"] == tr.status
            if name == "adaptive":
                assert ds["ar_theta"].dims == ("time", "friction", "ar_lag")
                assert ds["ar_order"].dims == ("time", "friction")


def test_no_friction_dimension_of_size_zero(tmp_path: Path) -> None:
    t = np.arange(5) * 0.1
    tr = synthetic(t, np.ones((5, 9)), n_fr=0)
    path = write_traces(tmp_path / "nofr.h5", {"lqr": tr}, Plant(), (), {"scenario": "spectrum"})
    with xr.open_dataset(path, group="lqr", engine="h5netcdf") as ds:
        assert ds.sizes["friction"] == 0 and ds["f"].dims == ("time", "friction")


# ---------------------------------------------------------------- atomic writing

def test_failed_write_leaves_no_file(tmp_path: Path, problem: Problem, runs: dict[str, Trace],
                                     monkeypatch: pytest.MonkeyPatch) -> None:
    calls = {"n": 0}
    real = h5py.Group.create_dataset

    def flaky(self, *args, **kwargs):                 # fail in the middle of the second group
        calls["n"] += 1
        if calls["n"] == 16:
            raise OSError("disk full")
        return real(self, *args, **kwargs)

    monkeypatch.setattr(h5py.Group, "create_dataset", flaky)
    target = tmp_path / "out.h5"
    with pytest.raises(OSError, match="disk full"):
        write_traces(target, runs, problem.plant, problem.friction_bodies, ROOT)
    assert calls["n"] == 16
    assert list(tmp_path.iterdir()) == []             # neither the final name nor the temporary


def test_failed_write_keeps_previous_file(tmp_path: Path, problem: Problem, runs: dict[str, Trace],
                                          monkeypatch: pytest.MonkeyPatch) -> None:
    target = tmp_path / "out.h5"
    write_traces(target, {"lqg": runs["lqg"]}, problem.plant, problem.friction_bodies, ROOT)
    before = target.read_bytes()

    def boom(*args, **kwargs):
        raise RuntimeError("interrupted")

    monkeypatch.setattr(traces_mod, "_write_group", boom)
    with pytest.raises(RuntimeError):
        write_traces(target, runs, problem.plant, problem.friction_bodies, ROOT)
    assert target.read_bytes() == before
    assert [p.name for p in tmp_path.iterdir()] == ["out.h5"]


def test_bad_shape_is_rejected_before_writing(tmp_path: Path, runs: dict[str, Trace]) -> None:
    with pytest.raises(ValueError, match="shape"):
        write_traces(tmp_path / "bad.h5", runs, Plant(inertias=(1.0, 1.0), stiffness=(1.0,), damping=(1.0,)),
                     (1,), ROOT)
    assert list(tmp_path.iterdir()) == []


def test_failed_summary_write_leaves_no_file(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    def boom(self, *args, **kwargs):
        raise RuntimeError("interrupted")

    monkeypatch.setattr(pd.DataFrame, "to_csv", boom)
    with pytest.raises(RuntimeError):
        write_summary(tmp_path / "summary.csv", pd.DataFrame({"a": [1]}))
    assert list(tmp_path.iterdir()) == []


# ---------------------------------------------------------------- metrics and summary

def test_the_summary_times_the_controller_calls_of_the_python_loop(problem: Problem) -> None:
    from drillctl.controllers import LQG
    from drillctl.sim.simulate import simulate

    tr = simulate(problem, LQG("lqg"), compiled=False)
    row = summary_table("tiny", {"lqg": tr}, problem.plant).iloc[0]
    assert np.all(tr.ctrl_ns > 0) and row["ctrl_us"] == pytest.approx(tr.ctrl_ns.mean() / 1000.0)


def test_summary_matches_trace(problem: Problem, runs: dict[str, Trace]) -> None:
    df = summary_table("tiny", runs, problem.plant)
    assert list(df.columns) == ["scenario", "controller", "Jx", "Eu", "t_end", "p2p_body0", "p2p_body3",
                                "converged", "ctrl_us", "events", "ssi", "t_stuck", "i_peak", "u_peak",
                                "t_settle", "ssi_cycles", "Jw", "tq_p2p", "E_drive", "steady", "status"]
    assert list(df["controller"]) == ["adaptive", "lqg"]
    for (_, row), tr in zip(df.iterrows(), runs.values()):
        assert row["scenario"] == "tiny"
        assert row["Jx"] == tr.Jx[-1] and row["Eu"] == tr.Eu[-1]
        assert row["t_end"] == pytest.approx(0.3, abs=1e-12)
        # a 0.3 s run lies inside the 2 s window: peak-to-peak over the whole run
        assert row["p2p_body0"] == np.ptp(tr.eps[:, 0])
        assert row["p2p_body3"] == np.ptp(tr.eps[:, 3])
        assert not row["converged"]                     # too short to judge
        # the compiled path times no single controller call (ctrl_ns -1): no mean time is claimed
        assert np.all(tr.ctrl_ns == -1) and np.isnan(row["ctrl_us"])
        assert row["events"] == tr.events and row["status"] == tr.status
        assert row["u_peak"] == np.abs(tr.u).max() and row["i_peak"] == np.abs(tr.x[:, 8]).max() / 4.9
        w = tr.x[:, 7]                                  # bit speed; 0.3 s lies inside the 2 s window
        assert row["ssi"] == pytest.approx(np.ptp(w) / (2 * w.mean()), rel=1e-14) if w.mean() > 0 \
            else np.isnan(row["ssi"])


def test_peak_to_peak_window(runs: dict[str, Trace]) -> None:
    tr = runs["lqg"]
    tail = tr.eps[-21:, 3]                             # t ∈ [0.2, 0.3] s: 21 samples at Ts = 5 ms
    assert peak_to_peak(tr, 3, window=0.1) == tail.max() - tail.min()


def test_converged_on_synthetic_traces() -> None:
    t = np.arange(0, 3.0 + 1e-9, 0.01)
    settled = np.zeros((len(t), 9))
    settled[:, 0] = 0.3                                # a constant offset is allowed
    settled[:, 8] = np.sin(t)                          # T_D is not judged
    assert converged(synthetic(t, settled), 4)
    assert not converged(synthetic(t, settled, status="diverged"), 4)
    wobble = settled.copy()
    wobble[:, 5] += 0.6 * CONVERGED_TOL * np.sin(20 * t)   # p2p 1.2 tol: body 1 still oscillates
    assert not converged(synthetic(t, wobble), 4)
    early = settled.copy()
    early[t < 0.9, 2] = 1.0                            # transient before the last 2 s
    assert converged(synthetic(t, early), 4)
    assert not converged(synthetic(t, early), 4, window=2.5)
    m = summary_metrics(synthetic(t, early), Plant())
    assert m["p2p_body0"] == 0.0 and m["p2p_body3"] == 0.0 and m["converged"]


def test_summary_last_body_name_follows_chain() -> None:
    plant = Plant(inertias=(1.0, 1.0, 1.0), stiffness=(1.0, 1.0), damping=(1.0, 1.0))
    t = np.arange(4) * 0.1
    eps = np.zeros((4, 7))
    eps[:, 2] = [0.0, 1.0, -0.5, 0.2]
    m = summary_metrics(synthetic(t, eps), plant)
    assert "p2p_body2" in m and "p2p_body3" not in m and m["p2p_body2"] == 1.5


def test_paper_columns(problem: Problem, runs: dict[str, Trace]) -> None:
    paper = {"adaptive": {"Jx": 91.73, "Eu": 88000.0}, "lqg": {"Jx": 105.5}, "absent": {"Jx": 1.0}}
    df = summary_table("tiny", runs, problem.plant, paper)
    cols = list(df.columns)
    assert cols[cols.index("Jx"):cols.index("Jx") + 3] == ["Jx", "paper_Jx", "delta_Jx_pct"]
    assert cols[cols.index("Eu"):cols.index("Eu") + 3] == ["Eu", "paper_Eu", "delta_Eu_pct"]
    a, q = df.iloc[0], df.iloc[1]
    assert a["paper_Jx"] == 91.73 and q["paper_Jx"] == 105.5
    assert a["delta_Jx_pct"] == pytest.approx(100 * (runs["adaptive"].Jx[-1] - 91.73) / 91.73)
    assert q["delta_Jx_pct"] == pytest.approx(100 * (runs["lqg"].Jx[-1] - 105.5) / 105.5)
    assert a["delta_Eu_pct"] == pytest.approx(100 * (runs["adaptive"].Eu[-1] - 88000.0) / 88000.0)
    assert np.isnan(q["paper_Eu"]) and np.isnan(q["delta_Eu_pct"])
    with pytest.raises(ValueError, match="not a summary column"):
        summary_table("tiny", runs, problem.plant, {"lqg": {"J_x": 1.0}})


def test_summary_csv_round_trip(tmp_path: Path, problem: Problem, runs: dict[str, Trace]) -> None:
    df = summary_table("tiny", runs, problem.plant, {"adaptive": {"Jx": 91.73}})
    path = write_summary(tmp_path / "summary.csv", df)
    back = pd.read_csv(path)
    assert list(back.columns) == list(df.columns)
    pd.testing.assert_frame_equal(back, df, check_dtype=False)
    assert [p.name for p in tmp_path.iterdir()] == ["summary.csv"]


# ---------------------------------------------------------------- plots and layering

def test_plots_are_pngs_and_deterministic(tmp_path: Path, problem: Problem, runs: dict[str, Trace]) -> None:
    first = plot_run(runs, problem.plant, tmp_path / "a", "tiny")
    second = plot_run(runs, problem.plant, tmp_path / "b", "tiny")
    names = ["speeds.png", "phase_portrait.png", "cost_control.png", "errors.png"]
    assert [p.name for p in first] == names == list(FIGURES)
    for p, q in zip(first, second):
        data = p.read_bytes()
        assert data.startswith(PNG_SIGNATURE) and len(data) > 10_000
        assert data == q.read_bytes()
    assert sorted(p.name for p in (tmp_path / "a").iterdir()) == sorted(names)


def _line(ax, label: str):
    (line,) = [ln for ln in ax.lines if ln.get_label() == label]
    return line


def test_speeds_show_the_bit_and_the_top_drive_in_rad_s_and_rpm(problem: Problem, runs: dict[str, Trace]) -> None:
    plant = problem.plant
    fig = draw_figure("speeds.png", runs, plant, "tiny")
    bit, top = fig.axes[0], fig.axes[1]
    for name, tr in runs.items():
        np.testing.assert_array_equal(_line(bit, name).get_ydata(), tr.x[:, 2 * plant.n_bodies - 1])  # φ̇_3
        np.testing.assert_array_equal(_line(top, name).get_ydata(), tr.x[:, plant.n_bodies])   # φ̇_0
        np.testing.assert_array_equal(_line(bit, name).get_xdata(), tr.t)
    ref = _line(bit, r"set point $\omega_d$").get_ydata()
    np.testing.assert_allclose(ref[-1], problem.omega_d)
    for ax in (bit, top):             # the second axis reads rpm = rad/s · 60 / (2π)
        (sec,) = ax.child_axes
        assert sec.get_ylabel() == "speed [rpm]"
        assert sec._functions[0](problem.omega_d) == pytest.approx(problem.omega_d * 60 / (2 * np.pi))


def test_phase_portrait_is_bit_speed_against_twist(problem: Problem, runs: dict[str, Trace]) -> None:
    plant, last = problem.plant, problem.plant.n_bodies - 1
    ax = draw_figure("phase_portrait.png", runs, plant, "tiny").axes[0]
    for name, tr in runs.items():
        line = _line(ax, name)
        np.testing.assert_array_equal(line.get_xdata(), tr.x[:, 0] - tr.x[:, last])          # φ_0 − φ_3 [rad]
        np.testing.assert_array_equal(line.get_ydata(), tr.x[:, 2 * plant.n_bodies - 1])     # φ̇_3 [rad/s]
    assert "twist" in ax.get_xlabel() and "[rad]" in ax.get_xlabel() and "[rad/s]" in ax.get_ylabel()


@pytest.mark.parametrize("name", FIGURES)
def test_every_axis_has_a_unit_and_the_title_every_change(name: str, problem: Problem,
                                                           runs: dict[str, Trace]) -> None:
    changes = ["friction.0.stages.1.t_start=2.0", "controllers.adaptive.N=200", "noise.variance=50",
               "plant.inertias=[0.0556, 0.1, 0.1, 1.5]", "controllers.lqg.W=5.5", "Ts=0.004"]
    fig = draw_figure(name, runs, problem.plant, "Paper 4.3: stage 1 for t < 1 s\nsecond line", [2.0], changes)
    title = fig._suptitle.get_text()
    assert title.startswith("Paper 4.3: stage 1 for t < 1 s:") and "second line" not in title
    assert "…" not in title and " ".join(title.split("\n")[1:]).startswith("changed by --set:")
    for item in changes:             # wrapped at spaces, never cut
        assert item in title.replace("\n", " "), item
    for ax in fig.axes + [c for a in fig.axes for c in a.child_axes]:
        assert re.search(r"\[[^\]]+\]", ax.get_ylabel()), (name, ax.get_ylabel())
    labels = [t.get_text() for ax in fig.axes if ax.get_legend() for t in ax.get_legend().get_texts()]
    if name != "phase_portrait.png":        # the stage switch is marked at its own time
        assert "friction stage switch at t = 2 s" in labels, labels


def test_layers_do_not_leak() -> None:
    code = ("import sys, drillctl.analysis.metrics, drillctl.sim.simulate;"
            "bad = [m for m in ('h5py', 'pandas', 'matplotlib', 'yaml') if m in sys.modules];"
            "assert not bad, bad;"
            "import drillctl.figures.run;"
            "assert 'matplotlib.pyplot' not in sys.modules")
    subprocess.run([sys.executable, "-c", code], check=True)


# ---------------------------------------------------------------- rows written without pandas

def _random_rows(rng: np.random.Generator) -> list[dict]:
    """A small table of the values a summary holds, each column of one kind or mixed, with
    missing values (None, NaN, a missing key) and numpy scalars."""
    values = {"b": [True, False, np.bool_(True), np.bool_(False)],
              "i": [0, 1, -3, 10 ** 12, np.int64(7)],
              "f": [0.1 + 0.2, -0.0, 1e-5, 1e22, np.inf, -np.inf, 8.0, np.float64(3.5700000000000003), -2.5e-300],
              "s": ["ok", "a,b", 'q"t', "x y", "", "error: x"]}
    kinds = [str(rng.choice(list("bifs"))) if rng.random() < 0.8 else None for _ in range(rng.integers(1, 6))]
    rows = []
    for _ in range(rng.integers(1, 5)):
        row = {}
        for j, kind in enumerate(kinds):
            r = rng.random()
            if r < 0.05 and j > 0:
                continue                                      # the key is missing in this row
            pool = values[kind or str(rng.choice(list("bifs")))]
            row[f"c{j}"] = [None, np.nan][rng.integers(2)] if r < 0.2 else pool[rng.integers(len(pool))]
        rows.append(row)
    return rows


def test_rows_are_written_and_printed_as_pandas_writes_and_prints_them():
    """Against pandas itself on 2000 seeded random tables: the CSV bytes of
    ``DataFrame(rows).to_csv(index=False)`` and the console table of ``to_string``."""
    from drillctl.io.rows import columns, csv_text, to_string

    rng = np.random.default_rng(20261214)
    fmt = lambda v: f"{v:.6g}"      # noqa: E731 - the run table's format
    for _ in range(2000):
        rows = _random_rows(rng)
        df = pd.DataFrame(rows)
        assert csv_text(rows) == df.to_csv(index=False), rows
        cols = columns(rows)
        assert to_string(rows, cols, fmt, "-") == df[cols].to_string(index=False, float_format=fmt, na_rep="-"), rows


def test_summary_rows_are_the_summary_table(problem: Problem, runs: dict[str, Trace]) -> None:
    """summary_rows (what a run writes) and summary_table (pandas) give the same CSV, with the
    paper's columns, a controller the paper does not give and a failed run."""
    from drillctl.io.rows import csv_text
    from drillctl.io.summary import summary_rows

    runs = {**runs, "broken": Trace.empty(problem.plant.n_states, len(problem.frictions), "error", "boom")}
    paper = {"adaptive": {"Jx": 91.73, "Eu": 88000.0}, "lqg": {"Jx": 105.5}}
    for p in (paper, None):
        rows = summary_rows("tiny", runs, problem.plant, p)
        table = summary_table("tiny", runs, problem.plant, p)
        assert csv_text(rows) == table.to_csv(index=False)
        assert list(table.columns) == list(rows[0])
    assert list(rows[0]) == list(summary_table("tiny", runs, problem.plant).columns)
    cols = list(summary_rows("tiny", runs, problem.plant, paper)[0])
    assert cols[cols.index("Jx") + 1:cols.index("Jx") + 3] == ["paper_Jx", "delta_Jx_pct"]


def test_friction_law_ticks_do_not_run_together(tmp_path: Path, monkeypatch) -> None:
    """Fig 3's zoom panel (|ω| ≤ 1 rad/s) had labels -1.00-0.75-0.50... touching each other."""
    import drillctl.figures.friction as friction

    drawn, save = [], friction.save_png
    monkeypatch.setattr(friction, "save_png", lambda fig, path: drawn.append(fig) or save(fig, path))
    law = FrictionLaw(T_C=60.0, T_B=190.0, c_v=0.05, f_T=0.001, phi_c=1e-4)        # Table 2
    friction.plot_friction_laws([("T_F", law)], 10.0, tmp_path / "fig03.png", "Fig 3")
    renderer = drawn[0].canvas.get_renderer()
    for ax in drawn[0].axes:
        boxes = sorted((t.get_window_extent(renderer) for t in ax.get_xticklabels() if t.get_text()),
                       key=lambda b: b.x0)
        gaps = [b.x0 - a.x1 for a, b in zip(boxes, boxes[1:])]
        assert min(gaps) > 5, (ax.get_title(), [t.get_text() for t in ax.get_xticklabels()], gaps)


def _two_friction_trace() -> Trace:
    """3 samples of a 2-body chain (x = [φ0, φ1, φ̇0, φ̇1, T_D]) with frictions on bodies 1 and 0:
    every entry a different number, the modes of the two frictions different, and an AR
    diagnostic of shape (3 samples, 2 frictions, 3 lags) holding 100 k + 10 j + lag."""
    K = 3
    x = np.arange(K * 5, dtype=float).reshape(K, 5)
    theta = np.array([[[100 * k + 10 * j + lag for lag in range(3)] for j in range(2)] for k in range(K)],
                     dtype=float)
    modes = np.array([[1, 0], [0, -1], [1, 1]], dtype=np.int8)
    return Trace(t=np.arange(K) * 0.5, x=x, eps=-x, u=np.array([1.0, 2.0, 3.0]),
                 f=np.array([[10.0, 20.0], [11.0, 21.0], [12.0, 22.0]]), Jx=np.zeros(K), Eu=np.zeros(K),
                 ctrl_ns=np.zeros(K, dtype=np.int64), info={"ar_theta": theta}, events=2, modes=modes)


def test_the_frame_names_each_column_by_its_body_label_and_index() -> None:
    """drillctl.io.frames.trace_frame on a hand-made trace: x_dphi1 is state entry 3 (2 bodies),
    mode_body0 is the second friction's modes, ar_theta_1_2 is friction column 1, lag index 2
    (so 100 k + 12), each diagnostic index counted from 0."""
    from drillctl.io.frames import trace_frame

    tr = _two_friction_trace()
    df = trace_frame(tr, friction_bodies=(1, 0))
    assert [c for c in df.columns if c.startswith("x_")] == ["x_phi0", "x_phi1", "x_dphi0", "x_dphi1", "x_T_D"]
    np.testing.assert_array_equal(df["x_dphi1"], [3.0, 8.0, 13.0])
    np.testing.assert_array_equal(df["f_body0"], [20.0, 21.0, 22.0])
    np.testing.assert_array_equal(df["mode_body1"], [1, 0, 1])
    np.testing.assert_array_equal(df["mode_body0"], [0, -1, 1])
    np.testing.assert_array_equal(df["ar_theta_1_2"], [12.0, 112.0, 212.0])
    np.testing.assert_array_equal(df["ar_theta_0_0"], [0.0, 100.0, 200.0])
    assert "ar_theta_2_3" not in df.columns and df.attrs["units"]["x_dphi1"] == "rad/s"


def test_the_friction_modes_are_read_back(tmp_path: Path) -> None:
    """load_traces gives back the modes write_traces stored (the hand-made trace's, per friction)."""
    tr = _two_friction_trace()
    plant = Plant(inertias=(1.0, 1.0), stiffness=(1.0,), damping=(0.0,))
    path = write_traces(tmp_path / "m.h5", {"hand": tr}, plant, (1, 0), ROOT)
    np.testing.assert_array_equal(load_traces(path)["hand"].modes, tr.modes)


def test_a_torque_drive_run_labels_u_and_eu_as_the_drives(tmp_path):
    """On a field string's top drive u is a torque command and Eu the drive's work ∫|u φ̇₀| dt: the
    file, the xarray view and the DataFrame say so; on the paper's DC motor, volts and (45)."""
    from drillctl import api

    field = api.run(str(Path(__file__).resolve().parents[2] / "scenarios" / "field_well_b.yaml"),
                    ["duration=0.2"], controllers=[{"kind": "open_loop"}], out=tmp_path / "f")
    with h5py.File(tmp_path / "f" / "traces.h5", "r") as h5:
        grp = h5["open_loop"]
        assert grp["u"].attrs["units"] == "N m" and "torque command" in grp["u"].attrs["description"]
        assert "|u phi0'|" in grp["Eu"].attrs["description"]
        n = int(h5.attrs["n_bodies"])
        u, om, Eu = grp["u"][:], grp["x"][:, n], grp["Eu"][:]        # x[:, n]: φ̇₀, the top's speed
    ds = field.to_xarray("open_loop")
    assert ds["u"].attrs["units"] == "N m" and field.to_pandas("open_loop").attrs["units"]["u"] == "N m"
    t, k = field.runs["open_loop"].t, 15
    assert om[k] > 0.1 and Eu[k + 1] - Eu[k] == pytest.approx(abs(u[k] * om[k]) * (t[1] - t[0]), rel=1e-9)
    lab = api.run(str(Path(__file__).resolve().parents[2] / "scenarios" / "single_friction.yaml"), ["duration=0.2"],
                  controllers=[{"kind": "open_loop"}])
    assert lab.to_xarray("open_loop")["u"].attrs["units"] == "V"
