"""No traceback after the work is done (issue #23): inputs that used to be found bad only when
the results were being drawn or written now exit 2 naming the file before any work, or end
with the failures drawn, and nothing already written is lost."""
from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import pandas as pd
import pytest
import yaml
from typer.testing import CliRunner

from drillctl.cli import app

ROOT = Path(__file__).resolve().parents[2]


def _cli(*args: str):
    return CliRunner().invoke(app, [*args])


def _tree(d: Path) -> dict[str, bytes]:
    return {str(p.relative_to(d)): p.read_bytes() for p in sorted(d.rglob("*")) if p.is_file()}


@pytest.fixture(scope="module")
def two_runs(tmp_path_factory) -> tuple[Path, Path]:
    root = tmp_path_factory.mktemp("late")
    data = yaml.safe_load((ROOT / "scenarios" / "step_friction.yaml").read_text())
    (root / "short.yaml").write_text(yaml.safe_dump({**data, "duration": 0.3}))
    for name in ("a", "b"):
        res = _cli("run", str(root / "short.yaml"), "--out", str(root / name), "-c", "lqg", "--no-plots",
                   "--no-progress", "--quiet")
        assert res.exit_code == 0, res.output
    return root / "a", root / "b"


def _copy(src: Path, dst: Path) -> Path:
    import shutil

    shutil.copytree(src, dst)
    return dst


def test_compare_of_a_truncated_traces_file_exits_2_naming_it(two_runs, tmp_path):
    a = _copy(two_runs[0], tmp_path / "a")
    b = _copy(two_runs[1], tmp_path / "b")
    (b / "traces.h5").write_bytes(b"")                       # cut to 0 bytes: its sha256 differs
    before = _tree(tmp_path)
    res = _cli("compare", str(a), str(b), "--out", str(tmp_path / "cmp"))
    assert res.exit_code == 2, res.output
    assert f"{b / 'traces.h5'} was changed after drillctl wrote it (0 bytes" in res.output, res.output
    assert _tree(tmp_path) == before and not (tmp_path / "cmp").exists()


def test_compare_of_a_cut_traces_file_without_run_json_exits_2(two_runs, tmp_path):
    a = _copy(two_runs[0], tmp_path / "a")
    b = tmp_path / "b"
    b.mkdir()
    (b / "traces.h5").write_bytes((two_runs[1] / "traces.h5").read_bytes()[:3000])
    res = _cli("compare", str(a), str(b), "--out", str(tmp_path / "cmp"))
    assert res.exit_code == 2, res.output
    assert f"{b / 'traces.h5'}: cannot be read as HDF5" in res.output and "cut short" in res.output
    assert not (tmp_path / "cmp").exists()


def test_compare_of_an_hdf5_file_that_is_no_run_exits_2(two_runs, tmp_path):
    import h5py

    a = _copy(two_runs[0], tmp_path / "a")
    b = tmp_path / "b"
    b.mkdir()
    with h5py.File(b / "traces.h5", "w") as f:
        f.attrs["scenario_yaml"] = "name: x"
        f.create_group("lqg")
    res = _cli("compare", str(a), str(b), "--out", str(tmp_path / "cmp"))
    assert res.exit_code == 2 and "lacks time" in res.output, res.output


@pytest.mark.parametrize("make, why", [
    (lambda tmp: tmp / "missing.md", "no such file"),
    (lambda tmp: tmp, "not a regular file"),
    (lambda tmp: (tmp / "plain.md", (tmp / "plain.md").write_text("# no blocks\n"))[0], "holds none of the blocks"),
    (lambda tmp: (tmp / "bin.md", (tmp / "bin.md").write_bytes(b"\xff\xfe\x00"))[0], "cannot be read as UTF-8"),
], ids=["missing", "a-folder", "no-blocks", "not-utf8"])
def test_report_readme_that_cannot_be_rewritten_exits_2_before_any_work(tmp_path, monkeypatch, make, why):
    """The README checked before the states are loaded or a table written (it used to fail with
    a traceback once the tables were made)."""
    import drillctl.paper.readme as readme_mod
    from drillctl.paper.execute import StudyState
    from drillctl.paper.table import load_table

    H = [round(0.05 * i, 10) for i in range(1, 61)]
    states = {sid: StudyState(sid, e, tmp_path / sid) for sid, e in load_table().studies.items()}
    states["fig19a_horizon"].data = pd.DataFrame({"point": range(60), "T_horizon": H, "controller": "adaptive",
                                                  "Jx": 90.0, "converged": True, "status": "ok"})
    monkeypatch.setattr(readme_mod, "load_states", lambda *a, **k: states)
    (tmp_path / "sweeps").mkdir()
    readme = make(tmp_path)
    res = _cli("report", "--results", str(tmp_path / "none"), "--sweeps", str(tmp_path / "sweeps"),
               "--readme", str(readme))
    assert res.exit_code == 2 and not isinstance(res.exception, (OSError, ValueError)), res.output
    assert f"--readme {readme}: {why}" in res.output, res.output
    assert not (tmp_path / "sweeps" / "claims_table.md").exists()          # nothing was written


def _sweep(tmp_path: Path, body: dict) -> Path:
    path = tmp_path / "s.yaml"
    path.write_text(yaml.safe_dump({"kind": "sweep", "name": "s", "base": str(ROOT / "scenarios/single_friction.yaml"),
                                    "set": {"duration": 0.3}, **body}))
    return path


def test_a_sweep_whose_every_point_is_invalid_draws_its_plot_and_exits_1(tmp_path):
    path = _sweep(tmp_path, {"grid": [{"name": "N", "path": "controllers.adaptive.N", "values": [5, 6]}],
                             "plots": [{"kind": "line", "file": "a.png", "x": "N", "y": "Jx"}]})
    res = _cli("sweep", str(path), "--out", str(tmp_path / "out"), "--jobs", "1", "--no-progress")
    assert res.exit_code == 1 and isinstance(res.exception, SystemExit), res.output
    assert "2 failed" in res.output and "controllers.0.N_min" in res.output
    assert (tmp_path / "out" / "a.png").stat().st_size > 0
    assert set(pd.read_csv(tmp_path / "out" / "summary.csv")["status"]) == {"invalid"}


def test_a_spectrum_whose_every_run_failed_draws_its_figures_and_exits_1(tmp_path):
    """Every run of the study diverges (omega_d = 1e200): the amplitude figures (log-log) have
    nothing to draw, and used to raise from matplotlib after every point was computed."""
    (tmp_path / "sp.yaml").write_text(yaml.safe_dump({
        "kind": "spectrum", "name": "sp", "base": str(ROOT / "scenarios" / "sinusoid.yaml"),
        "frequencies": {"values": [1.0, 2.0]}, "settle": 0.5, "periods": 1,
        "figures": [{"file": "fig.png", "body": 1}]}))
    proc = subprocess.run([sys.executable, "-m", "drillctl", "sweep", "sp.yaml", "--out", "out", "--jobs", "1",
                           "--no-progress", "--set", "omega_d=1e200"], cwd=tmp_path, capture_output=True,
                          text=True, timeout=300)
    assert proc.returncode == 1, proc.stdout + proc.stderr
    assert "Traceback" not in proc.stderr and "diverged" in proc.stderr, proc.stderr
    for name in ("fig.png", "ratio.png", "spectrum.csv", "summary.csv"):
        assert (tmp_path / "out" / name).stat().st_size > 0, name
    assert json.loads((tmp_path / "out" / "sweep.json").read_text())["name"] == "sp"
