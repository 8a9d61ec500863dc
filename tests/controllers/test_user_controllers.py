"""Bring-your-own controllers: ``kind: python`` in a scenario, the contract checker, and user
errors reported as that controller's failure (exit 1), never as a crash of drillctl."""
from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
import yaml

from drillctl.controllers.user import RESERVED_INFO
from drillctl.io import traces as traces_mod
from drillctl.league.checker import RULES, assert_controller, check_controller
from drillctl.scenario import load_scenario
from drillctl.sim.simulate import simulate

ROOT = Path(__file__).resolve().parents[2]
BASE = ROOT / "scenarios" / "single_friction.yaml"
BUILTINS = ["AdaptiveLQR", "LQG", "FiniteHorizonLQR", "OpenLoop", "PISpeed", "TorqueFeedback"]
EXAMPLE = "examples.pi_antiwindup:PIAntiWindup"
BROKEN = {"Raises": "step_returns_float", "ReturnsNaN": "step_returns_float",
          "ReturnsList": "step_returns_float", "KeepsState": "reset_forgets_state",
          "Unsaturated": "saturation", "WrongInfo": "info_matches_fields", "Unseeded": "deterministic"}


@pytest.fixture(autouse=True)
def _repo_root(monkeypatch):
    monkeypatch.chdir(ROOT)                 # examples/ is importable from the repository root


@pytest.mark.parametrize("target", [f"drillctl.controllers:{c}" for c in BUILTINS] + [EXAMPLE])
def test_checker_passes_the_builtins_and_the_example(target):
    report = assert_controller(target)
    assert [r.rule for r in report.results] == list(RULES)


@pytest.mark.parametrize("name, rule", sorted(BROKEN.items()))
def test_checker_fails_a_broken_controller_naming_the_rule(name, rule):
    report = check_controller(f"examples.broken_controllers:{name}")
    assert not report.ok and report.failed[0] == rule, report.format()
    assert f"FAIL  {rule}" in report.format()


def test_reserved_info_names_are_those_of_the_trace_file():
    """RESERVED_INFO (controllers layer) lists what io.traces refuses as an info key."""
    reserved = set(traces_mod._CORE) | set(traces_mod.SCALES) | set(traces_mod.GROUP_ATTRS) | {"state_label"}
    assert set(RESERVED_INFO) == reserved


def _scenario(tmp: Path, controllers: list[dict], duration: float = 1.0) -> Path:
    data = yaml.safe_load(BASE.read_text())
    data.update(name="byo", duration=duration, controllers=controllers, paper={})
    path = tmp / "byo.yaml"
    path.write_text(yaml.safe_dump(data, sort_keys=False))
    return path


def _cli(*args: str) -> subprocess.CompletedProcess:
    env = {k: v for k, v in os.environ.items() if k != "PYTHONPATH"}
    return subprocess.run([sys.executable, "-m", "drillctl", *args], cwd=ROOT, env=env, capture_output=True,
                          text=True, timeout=120)


def test_cli_runs_a_user_controller_beside_the_builtins_and_survives_broken_ones(tmp_path):
    """Broken user controllers end ``error`` with a message naming their key path, exit 1; the
    built-ins' and the example's numbers equal those of a run without the broken ones."""
    good = [{"name": "adaptive", "kind": "adaptive"}, {"name": "lqr", "kind": "lqr"},
            {"name": "my_pi", "kind": "python", "class": EXAMPLE, "params": {"Kp": 3.0}}]
    bad = [{"name": n.lower(), "kind": "python", "class": f"examples.broken_controllers:{n}"}
           for n in ("Raises", "ReturnsNaN", "ReturnsList")]
    res = _cli("run", str(_scenario(tmp_path, good[:1] + bad + good[1:])), "--out", str(tmp_path / "mixed"),
               "--no-plots", "--no-progress")
    assert res.returncode == 1, res.stdout + res.stderr
    err = res.stderr
    assert "controllers.1 (raises, examples.broken_controllers.Raises): step raised RuntimeError" in err
    assert 'broken_controllers.py", line' in err and "user code (most recent call last)" in err
    assert "controllers.2 (returnsnan" in err and "returned nan" in err
    assert "controllers.3 (returnslist" in err and "returned list" in err
    assert "Traceback" not in err
    mixed = pd.read_csv(tmp_path / "mixed" / "summary.csv").set_index("controller")
    assert list(mixed.loc[["raises", "returnsnan", "returnslist"], "status"]) == ["error"] * 3
    scn = load_scenario(_scenario(tmp_path, good))
    problem = scn.to_problem()
    for ctrl in scn.build_controllers():                       # an independent in-process run of each
        tr = simulate(problem, ctrl)
        assert mixed.loc[ctrl.name, "status"] == "ok"
        assert mixed.loc[ctrl.name, "Jx"] == pytest.approx(tr.Jx[-1], rel=1e-15, abs=0)


def test_user_controller_info_is_written_to_the_traces(tmp_path):
    import h5py

    path = _scenario(tmp_path, [{"name": "my_pi", "kind": "python", "class": EXAMPLE}], duration=0.5)
    res = _cli("run", str(path), "--out", str(tmp_path / "r"), "--no-plots", "--no-progress")
    assert res.returncode == 0, res.stderr
    with h5py.File(tmp_path / "r" / "traces.h5") as f:
        integral = f["my_pi/integral"][()]
        # after the first step: Ts Ki e_0 with e_0 = ω_d = 10 rad/s (u_d + Kp e_0 ≈ 69 V, unsaturated)
        assert integral.shape == (101,) and integral[0] == pytest.approx(0.005 * 5.0 * 10.0, rel=1e-12)


@pytest.mark.slow
def test_check_controller_cli_exit_codes():
    ok = _cli("check-controller", EXAMPLE)
    assert ok.returncode == 0 and "ok" in ok.stdout.splitlines()[-1], ok.stdout + ok.stderr
    bad = _cli("check-controller", "examples.broken_controllers:KeepsState")
    assert bad.returncode == 1 and "FAIL  reset_forgets_state" in bad.stdout
    missing = _cli("check-controller", "examples.no_such_module:X")
    assert missing.returncode == 2 and "cannot import module" in missing.stderr
    param = _cli("check-controller", EXAMPLE, "--param", "Tt=0")
    assert param.returncode == 1 and "FAIL  construct" in param.stdout and "Tt must be > 0" in param.stdout


def test_validate_names_the_key_of_a_class_that_cannot_be_imported(tmp_path):
    path = _scenario(tmp_path, [{"kind": "adaptive"}, {"name": "x", "kind": "python", "class": "examples:Nope"}])
    res = _cli("validate", str(path))
    assert res.returncode == 2 and "controllers.1.class" in res.stderr and "no attribute 'Nope'" in res.stderr


def test_the_scenario_round_trips_the_class_key():
    """The stored scenario (traces.h5's scenario_yaml) writes ``class:``, not the field's name."""
    scn = load_scenario(BASE, ["paper={}",
                               "controllers.lqg={name: mine, kind: python, "
                               "class: 'examples.pi_antiwindup:PIAntiWindup'}"])
    text = scn.to_yaml()
    assert "class: examples.pi_antiwindup:PIAntiWindup" in text and "class_" not in text
    assert load_scenario(BASE).model_validate(yaml.safe_load(text)).to_yaml() == text


def test_user_wrapper_gives_the_same_run_as_the_class_itself():
    """Wrapped (kind: python) and unwrapped, the same class gives the same trace bit for bit."""
    from examples.pi_antiwindup import PIAntiWindup

    scn = load_scenario(BASE, ["duration=1.0", "paper={}",
                               "controllers.lqg={name: mine, kind: python, "
                               "class: 'examples.pi_antiwindup:PIAntiWindup'}"])
    problem = scn.to_problem()
    wrapped = simulate(problem, scn.build_controllers()[1])
    direct = simulate(problem, PIAntiWindup("mine"))
    np.testing.assert_array_equal(wrapped.u, direct.u)
    np.testing.assert_array_equal(wrapped.info["integral"], direct.info["integral"])


def test_the_example_scenario_validates():
    res = _cli("validate", "examples/byo_single_friction.yaml")
    assert res.returncode == 0 and "ok, scenario (byo_single_friction, 5 controllers" in res.stdout, res.stderr
