"""The CLI end to end, as a user runs it."""
from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import h5py
import numpy as np
import pandas as pd
import pytest
import yaml
from typer.testing import CliRunner

from drillctl import __version__
from drillctl.cli import app

ROOT = Path(__file__).resolve().parents[2]
runner = CliRunner()


def short_scenario(tmp_path: Path, **changes) -> Path:
    data = yaml.safe_load((ROOT / "scenarios" / "step_friction.yaml").read_text())
    data.update(duration=1.2, **changes)
    data["controllers"][0].update(N_min=20)
    path = tmp_path / "short.yaml"
    path.write_text(yaml.safe_dump(data))
    return path


def test_run_writes_the_three_outputs(tmp_path):
    scn = short_scenario(tmp_path)
    out = tmp_path / "out"
    res = runner.invoke(app, ["run", str(scn), "--out", str(out), "--no-progress"])
    assert res.exit_code == 0, res.output
    assert {"traces.h5", "summary.csv", "speeds.png", "phase_portrait.png", "cost_control.png",
            "errors.png"} <= {p.name for p in out.iterdir()}
    df = pd.read_csv(out / "summary.csv")
    assert list(df["controller"]) == ["adaptive", "lqg"]
    with h5py.File(out / "traces.h5") as f:
        assert f.attrs["drillctl_version"] == __version__
        resolved = yaml.safe_load(f.attrs["scenario_yaml"])
        assert resolved["duration"] == 1.2 and resolved["controllers"][0]["N_min"] == 20
        for name in ("adaptive", "lqg"):
            Jx = f[name]["Jx"][()]
            assert Jx[-1] == pytest.approx(df.set_index("controller").loc[name, "Jx"], rel=1e-12)
            assert np.all(np.diff(Jx) >= 0)                 # a cost of squares never decreases
    # the paper's values are printed beside the measured ones
    assert "paper_Jx" in res.output and "82.25" in res.output


def test_a_set_run_titles_its_figures_with_every_change_in_full(tmp_path, monkeypatch):
    import drillctl.figures.run as figures

    titles, legends, save = {}, {}, figures.save_png

    def record(fig, path):
        titles[Path(path).name] = fig._suptitle.get_text()
        legends[Path(path).name] = [t.get_text() for ax in fig.axes if ax.get_legend()
                                    for t in ax.get_legend().get_texts()]
        return save(fig, path)

    monkeypatch.setattr(figures, "save_png", record)
    changes = ["friction.0.stages.1.t_start=0.5", "controllers.adaptive.N=200", "noise.variance=50",
               "controllers.lqg.W=6.5"]
    res = runner.invoke(app, ["run", str(ROOT / "scenarios" / "step_friction.yaml"), "--out", str(tmp_path / "o"),
                              "--no-progress", "--set", "duration=1.0"]
                        + [a for c in changes for a in ("--set", c)])
    assert res.exit_code == 0, res.output
    assert list(titles) == ["speeds.png", "phase_portrait.png", "cost_control.png", "errors.png"]
    for name, title in titles.items():
        assert "…" not in title and "changed by --set:" in title, title
        for item in ["duration=1.0", *changes]:
            assert item in title.replace("\n", " "), (name, item, title)
        if name != "phase_portrait.png":       # the switch as it was run, not as the description says
            assert "friction stage switch at t = 0.5 s" in legends[name], legends[name]


def test_run_set_override_and_controller_filter(tmp_path):
    scn = short_scenario(tmp_path)
    out = tmp_path / "o"
    res = runner.invoke(app, ["run", str(scn), "--out", str(out), "-c", "lqg", "--no-plots",
                              "--set", "controllers.lqg.reading=textbook", "--no-progress"])
    assert res.exit_code == 0, res.output
    with h5py.File(out / "traces.h5") as f:
        assert list(f.keys()) == ["lqg"]
        assert yaml.safe_load(f.attrs["scenario_yaml"])["controllers"][1]["reading"] == "textbook"


@pytest.mark.parametrize("args, what", [
    (["--set", "controllers.adaptive.n=x"], "controllers.0.n: Input should be a valid integer"),
    (["--set", "nosuch=1"], "nosuch: unknown key"),
    (["-c", "pid"], "no controller named pid"),
])
def test_bad_input_exits_2_without_traceback(tmp_path, args, what):
    scn = short_scenario(tmp_path)
    res = runner.invoke(app, ["run", str(scn), "--out", str(tmp_path / "x"), *args])
    assert res.exit_code == 2
    assert what in res.output
    assert not (tmp_path / "x").exists()                 # refused before anything is written
    assert "Traceback" not in res.output


def test_validate_and_schema(tmp_path):
    files = sorted((ROOT / "scenarios").glob("*.yaml"))
    res = runner.invoke(app, ["validate", *map(str, files)])
    assert res.exit_code == 0 and res.output.count(": ok, scenario (") == len(files) >= 5
    bad = tmp_path / "bad.yaml"
    bad.write_text("name: b\nduration: 1\nfriction: []\ncontrollers: []\nextra: 1\n")
    res = runner.invoke(app, ["validate", str(bad)])
    assert res.exit_code == 2 and "extra: unknown key" in res.output and "friction:" in res.output
    res = runner.invoke(app, ["schema"])
    assert res.exit_code == 0 and '"additionalProperties": false' in res.output


def test_schema_of_sweep_files_is_the_models_that_validate_them():
    """``drillctl schema sweep`` (issue #40): one schema per study kind, chosen by ``kind``, each
    with the keys its model validates and no others; every key of every shipped study file is one
    of its kind's properties, every required key is there."""
    import json

    import yaml

    from drillctl.studies.ar_prediction import ARPredictionSpec
    from drillctl.sweep.spec import SweepSpec
    from drillctl.sweep.spectrum import SpectrumSpec
    from drillctl.sweep.study import STUDY_KINDS

    res = runner.invoke(app, ["schema", "sweep"])
    assert res.exit_code == 0, res.output
    schema = json.loads(res.output)
    mapping = schema["discriminator"]["mapping"]
    assert schema["discriminator"]["propertyName"] == "kind" and set(mapping) == set(STUDY_KINDS)
    models = {"sweep": SweepSpec, "ar_prediction": ARPredictionSpec, "spectrum": SpectrumSpec}
    for kind, ref in mapping.items():
        d = schema["$defs"][ref.rsplit("/", 1)[1]]
        assert d["additionalProperties"] is False and set(d["properties"]) == set(models[kind].model_fields), kind
    shipped = sorted((ROOT / "scenarios" / "sweeps").glob("*.yaml"))
    assert len(shipped) >= 10
    for path in shipped:
        data = yaml.safe_load(path.read_text())
        d = schema["$defs"][mapping[data["kind"]].rsplit("/", 1)[1]]
        assert set(data) <= set(d["properties"]) and set(d.get("required", [])) <= set(data), path.name
    res = runner.invoke(app, ["schema", "swep"])
    assert res.exit_code == 2 and "did you mean 'sweep'" in res.output, res.output


def test_console_script_runs_as_a_process(tmp_path):
    """`drillctl` as installed: bad input gives exit 2 and one clean message on stderr."""
    exe = Path(sys.executable).with_name("drillctl")
    bad = tmp_path / "bad.yaml"
    bad.write_text("name: b\n")
    proc = subprocess.run([str(exe), "run", str(bad)], capture_output=True, text=True)
    assert proc.returncode == 2
    assert proc.stderr.startswith(f"{bad}: invalid scenario") and "Traceback" not in proc.stderr


def test_same_seed_same_bytes(tmp_path):
    """Same scenario and seed → identical result arrays and summary (controller timings aside)."""
    scn = short_scenario(tmp_path, noise={"variance": 50.0, "distribution": "uniform", "seed": 11})
    outs = []
    for k in range(2):
        out = tmp_path / f"r{k}"
        assert runner.invoke(app, ["run", str(scn), "--out", str(out), "--no-plots", "--no-progress"]).exit_code == 0
        outs.append(out)
    with h5py.File(outs[0] / "traces.h5") as a, h5py.File(outs[1] / "traces.h5") as b:
        for g in a:
            for d in a[g]:
                if d == "ctrl_ns":
                    continue
                va, vb = a[g][d][()], b[g][d][()]
                if va.dtype == object:                       # strings: compare the values
                    assert va.tolist() == vb.tolist(), (g, d)
                else:
                    assert va.tobytes() == vb.tobytes(), (g, d)
    sa, sb = (pd.read_csv(o / "summary.csv").drop(columns=["ctrl_us"]) for o in outs)
    pd.testing.assert_frame_equal(sa, sb)


def test_compare_overlays_runs(tmp_path):
    outs = []
    for g in (1.0, 200.0):
        scn = short_scenario(tmp_path, name=f"g{int(g)}",
                             noise={"variance": g, "distribution": "uniform", "seed": 1})
        out = tmp_path / f"g{int(g)}"
        assert runner.invoke(app, ["run", str(scn), "--out", str(out), "--no-plots", "--no-progress"]).exit_code == 0
        outs.append(str(out))
    res = runner.invoke(app, ["compare", *outs, "-c", "adaptive", "--out", str(tmp_path / "cmp")])
    assert res.exit_code == 0, res.output
    assert {p.name for p in (tmp_path / "cmp").iterdir()} == {"speeds.png", "phase_portrait.png",
                                                              "cost_control.png", "errors.png"}
    res = runner.invoke(app, ["compare", outs[0], str(tmp_path / "nowhere"), "--out", str(tmp_path / "c2")])
    assert res.exit_code == 2 and "no traces.h5" in res.output
    res = runner.invoke(app, ["compare", outs[0], "-c", "pid", "--out", str(tmp_path / "c3")])
    assert res.exit_code == 2 and "no controller named" in res.output


def test_every_controller_of_a_run_figure_has_a_colour_of_its_own():
    """The adaptive LQR and the LQG keep their colours; the others never take one of theirs (the
    plain LQR was drawn in the LQG's red)."""
    from drillctl.figures.run import _style

    names = ["adaptive", "lqg", "lqr", "pi_speed", "torque_feedback", "open_loop"]
    colours = [_style(i, n)["color"] for i, n in enumerate(names)]
    assert len(set(colours)) == len(colours), colours
