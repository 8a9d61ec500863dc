"""User code cannot fake success or hang the tool (issue #23): a ``kind: python`` controller whose
code exits (``os._exit`` in its constructor or at step 11, ``sys.exit(3)``, SIGKILL of itself),
sleeps past its ``step_timeout``, or floods its output, in ``run``, ``sweep`` (1 and 2 workers),
``check-controller`` and ``league``: the exact exit code, a message naming the controller, the
other controllers' results intact (equal to a run without it), no lock or staging folder left,
no process of the command left, and the flood capped."""
from __future__ import annotations

import json
import signal
import textwrap
from pathlib import Path

import pandas as pd
import pytest
import yaml
from faultlib import Cli, leftover_processes, leftovers, run_cli

ROOT = Path(__file__).resolve().parents[2]
BASE = ROOT / "scenarios" / "single_friction.yaml"
CAP = 64 * 1024                       # drillctl.controllers.isolated.OUTPUT_CAP

HOSTILE = textwrap.dedent('''
    """Controllers whose code misbehaves at step ``at`` (or in the constructor)."""
    import os
    import signal
    import sys
    import time

    from drillctl.controllers import Controller


    class NotAnException(BaseException):
        """Raised by a user's code: no Exception, as SystemExit and KeyboardInterrupt are not."""


    class Hostile(Controller):
        info_fields = {"k": ()}

        def __init__(self, name, how="none", at=11):
            super().__init__(name)
            self.how, self.at = how, at
            if how == "exit_init":
                os._exit(0)
            if how == "base_init":
                raise NotAnException("in the constructor")

        def _reset_impl(self, design):
            self.n, self.k = design.disc.A_d.shape[0] // 2, 0

        def _step_impl(self, eps, f, u_d):
            self.k += 1
            if self.k == self.at:
                if self.how == "os_exit":
                    os._exit(0)
                if self.how == "sys_exit":
                    sys.exit(3)
                if self.how == "sigkill":
                    os.kill(os.getpid(), signal.SIGKILL)
                if self.how == "sleep":
                    print("sleeping", flush=True)
                    time.sleep(20)
                if self.how == "keyboard_interrupt":
                    raise KeyboardInterrupt("raised by the code, not Ctrl-C")
                if self.how == "generator_exit":
                    raise GeneratorExit
            if self.how == "flood":
                print("flood " * 2000)
            return u_d - 2.0 * float(eps[self.n])

        def info(self):
            return {"k": float(self.k)}
''')

#: how -> what the message says after "controller 'x' "
EXITS = {"exit_init": "exited with code 0 in its constructor",
         "os_exit": "exited with code 0 at step 11",
         "sys_exit": "exited with code 3 at step 11",
         "sigkill": "was killed by signal 9 (SIGKILL) at step 11",
         "sleep": "ran past step_timeout = 1 s at step 11: its process was killed"}
STEP_TIMEOUT = 1.0
TIMING = ("ctrl_us", "wall_s", "message")


@pytest.fixture
def proj(tmp_path) -> Path:
    (tmp_path / "hostile.py").write_text(HOSTILE)
    return tmp_path


def _entry(name: str, how: str) -> dict:
    return {"name": name, "kind": "python", "class": "hostile:Hostile", "params": {"how": how},
            "step_timeout": STEP_TIMEOUT}


def _scenario(proj: Path, how: str | None, name: str = "iso.yaml") -> Path:
    data = yaml.safe_load(BASE.read_text())
    ctrls = [{"name": "lqr", "kind": "lqr"}] + ([_entry("x", how)] if how else []) + [_entry("good", "none")]
    data.update(name="iso", duration=0.2, controllers=ctrls, paper={})
    path = proj / name
    path.write_text(yaml.safe_dump(data, sort_keys=False))
    return path


def _others_intact(got: pd.DataFrame, ref: pd.DataFrame) -> None:
    """The rows of lqr and good equal those of a run without x, bit for bit (timings aside)."""
    cols = [c for c in ref.columns if c in got.columns and c not in TIMING + ("scenario", "controller")]
    for name in ("lqr", "good"):
        a, b = got.set_index("controller").loc[name, cols], ref.set_index("controller").loc[name, cols]
        assert a["status"] == "ok"
        pd.testing.assert_series_equal(a, b, check_names=False)


def _no_leftovers(cli, proj: Path, out: str) -> None:
    assert leftovers(proj, out) == []
    assert list(proj.rglob(".*.staging-*")) == [] and list(proj.rglob("*.lock")) == []
    assert leftover_processes(cli.pid, str(proj), within=10) == []


@pytest.fixture(scope="module")
def ref(tmp_path_factory) -> pd.DataFrame:
    """The summary of lqr and good run without x."""
    proj = tmp_path_factory.mktemp("ref")
    (proj / "hostile.py").write_text(HOSTILE)
    cli = run_cli(["run", str(_scenario(proj, None)), "--out", str(proj / "ref"), "--no-plots", "--no-progress"], proj)
    assert cli.proc.returncode == 0, cli.describe()
    return pd.read_csv(proj / "ref" / "summary.csv")


# ---------------------------------------------------------------- run

@pytest.mark.parametrize("how", [pytest.param(h, marks=() if h in ("sigkill", "sleep") else pytest.mark.slow)
                                 for h in sorted(EXITS)])                  # the default run: a kill and a hang
def test_run_a_controller_that_exits_or_hangs_is_its_error_exit_1(proj, ref, how):
    cli = run_cli(["run", str(_scenario(proj, how)), "--out", str(proj / "out"), "--no-plots", "--no-progress"],
                  proj)
    assert cli.proc.returncode == 1, cli.describe()
    assert f"x: error: ControllerProcessError: controllers.1 (x, hostile.Hostile): controller 'x' {EXITS[how]}" \
        in cli.stderr, cli.describe()
    got = pd.read_csv(proj / "out" / "summary.csv")
    assert list(got["controller"]) == ["lqr", "x", "good"]
    assert got.set_index("controller").loc["x", "status"] == "error"
    _others_intact(got, ref)
    assert json.loads((proj / "out" / "run.json").read_text())["controllers"]["x"] == "error"
    _no_leftovers(cli, proj, "out")


def test_run_a_controller_that_raises_what_is_no_exception_is_its_error_exit_1(proj, ref):
    """KeyboardInterrupt and GeneratorExit raised at a step and a BaseException of the user's own
    in the constructor: each that controller's error, named, with the others' results intact."""
    path = _scenario(proj, "keyboard_interrupt")
    data = yaml.safe_load(path.read_text())
    data["controllers"][2:2] = [_entry("y", "generator_exit"), _entry("z", "base_init")]
    path.write_text(yaml.safe_dump(data, sort_keys=False))
    cli = run_cli(["run", str(path), "--out", str(proj / "out"), "--no-plots", "--no-progress"], proj)
    assert cli.proc.returncode == 1, cli.describe()
    for name, i, what in (("x", 1, "step raised KeyboardInterrupt: raised by the code, not Ctrl-C"),
                          ("y", 2, "step raised GeneratorExit"),
                          ("z", 3, "the constructor raised NotAnException: in the constructor")):
        assert f"{name}: error: UserCodeError: controllers.{i} ({name}, hostile.Hostile): {what}" in cli.stderr, \
            cli.describe()
    got = pd.read_csv(proj / "out" / "summary.csv")
    assert list(got["controller"]) == ["lqr", "x", "y", "z", "good"]
    assert list(got.set_index("controller").loc[["x", "y", "z"], "status"]) == ["error"] * 3
    _others_intact(got, ref)
    _no_leftovers(cli, proj, "out")


@pytest.mark.parametrize("top, what, every_command", [("import sys\nsys.exit(0)", "SystemExit: 0", True),
                                                      ("raise SystemExit(3)", "SystemExit: 3", False),
                                                      ("raise GeneratorExit('at the top')", "GeneratorExit: at the top",
                                                       False)])
def test_a_module_that_exits_at_import_is_bad_input_not_the_commands_exit(proj, top, what, every_command):
    """sys.exit(0) at the top of the class's module made validate and run exit 0 with nothing
    written (SystemExit is no Exception): now validate (and run and check-controller) exit 2
    naming the key and what the module raised."""
    (proj / "quits.py").write_text(top + "\n")
    path = _scenario(proj, "none")
    path.write_text(path.read_text().replace("class: hostile:Hostile", "class: quits:Q", 1))
    message = f"controllers.1.class: cannot import module 'quits': {what}"
    runs = [["validate", str(path)]]
    if every_command:
        runs += [["run", str(path), "--out", str(proj / "out"), "--no-plots"], ["check-controller", "quits:Q"]]
    for args in runs:
        cli = run_cli(args, proj)
        assert cli.proc.returncode == 2 and message.partition(": ")[2] in cli.stderr, cli.describe()
        assert args[0] == "check-controller" or message in cli.stderr, cli.describe()
    assert not (proj / "out").exists()


def test_run_a_controller_that_floods_its_output_is_capped(proj, ref):
    cli = run_cli(["run", str(_scenario(proj, "flood")), "--out", str(proj / "out"), "--no-plots", "--no-progress"],
                  proj)
    assert cli.proc.returncode == 0, cli.describe()
    assert cli.stderr.count("flood") <= CAP // 6 + 1 and len(cli.stderr) < CAP + 4096
    assert "[controllers.1 (x, hostile.Hostile): its output was cut: " in cli.stderr
    assert f"bytes printed, the first {CAP} shown" in cli.stderr
    got = pd.read_csv(proj / "out" / "summary.csv")
    assert list(got["status"]) == ["ok"] * 3
    _others_intact(got, ref)
    _no_leftovers(cli, proj, "out")


def test_a_time_limit_must_be_positive(proj):
    path = _scenario(proj, "none")
    text = path.read_text().replace("step_timeout: 1.0", "step_timeout: 0.0", 1)
    path.write_text(text)
    cli = run_cli(["validate", str(path)], proj)
    assert cli.proc.returncode == 2, cli.describe()
    assert "controllers.1.step_timeout: Input should be greater than 0" in cli.stderr, cli.describe()
    cli = run_cli(["run", str(path), "--set", "controllers.1.step_timeout=1", "--set",
                   "controllers.x.run_timeout=-1", "--no-plots"], proj)
    assert cli.proc.returncode == 2, cli.describe()
    assert "controllers.1.run_timeout: Input should be greater than 0" in cli.stderr, cli.describe()
    assert not (proj / "results").exists()


def test_the_whole_run_is_limited_too(proj):
    """run_timeout bounds all calls of a run together: a controller slow at every step ends there."""
    path = _scenario(proj, "none")
    cli = run_cli(["run", str(path), "--out", str(proj / "out"), "--no-plots", "--no-progress",
                   "--set", "controllers.x.run_timeout=1e-6"], proj)
    assert cli.proc.returncode == 1, cli.describe()
    assert "controller 'x' ran past run_timeout = 1e-06 s (all its calls in this run)" in cli.stderr
    _no_leftovers(cli, proj, "out")


def test_ctrl_c_while_a_controller_hangs_stops_the_run_and_its_process(proj):
    """Ctrl-C (to the process group, as a terminal sends it) while the user's code sleeps: exit 130
    at once (not after the time limit), the folder as it was, no process left. The child ignores
    Ctrl-C; drillctl kills it."""
    path = _scenario(proj, "sleep")
    path.write_text(path.read_text().replace("step_timeout: 1.0", "step_timeout: 60.0", 1))
    with Cli(["run", str(path), "--out", str(proj / "out"), "--no-plots", "--no-progress"], proj) as cli:
        assert cli.wait_for(lambda: "sleeping" in cli.stderr), cli.describe()
        cli.send(signal.SIGINT)
        assert cli.finish(timeout=30) == 130, cli.describe()
        _no_leftovers(cli, proj, "out")            # before the session is cleaned up
    assert cli.signalled_at < 30 and not (proj / "out").exists()


# ---------------------------------------------------------------- sweep

@pytest.mark.slow
@pytest.mark.parametrize("jobs", [1, 2])
def test_a_sweep_point_whose_controller_exits_or_hangs_fails_and_the_sweep_goes_on(proj, ref, jobs):
    hows = ["none", *sorted(EXITS), "flood"]
    sweep = {"kind": "sweep", "name": "iso", "base": str(_scenario(proj, "none")), "controllers": ["lqr", "x", "good"],
             "grid": [{"name": "how", "path": "controllers.x.params.how", "values": hows}]}
    (proj / "sw.yaml").write_text(yaml.safe_dump(sweep, sort_keys=False))
    cli = run_cli(["sweep", str(proj / "sw.yaml"), "--out", str(proj / "sw"), "--jobs", str(jobs), "--no-plots",
                   "--no-progress"], proj)
    assert cli.proc.returncode == 1, cli.describe()
    got = pd.read_csv(proj / "sw" / "summary.csv")
    assert sorted(got["how"].unique()) == sorted(hows)
    for how, rows in got.groupby("how"):
        x = rows.set_index("controller").loc["x"]
        if how in EXITS:
            assert x["status"] == "error" and f"controller 'x' {EXITS[how]}" in x["message"], x["message"]
        else:
            assert x["status"] == "ok", x["message"]
        _others_intact(rows, ref)
    points = [json.loads(p.read_text()) for p in (proj / "sw").glob("points/*/point.json")]
    assert sorted(p["status"] for p in points) == ["error"] * len(EXITS) + ["ok"] * 2
    assert "its output was cut" in cli.stderr
    _no_leftovers(cli, proj, "sw")


# ---------------------------------------------------------------- check-controller

@pytest.mark.parametrize("how, rule", [("exit_init", "construct"), ("os_exit", "step_returns_float"),
                                       ("sys_exit", "step_returns_float"), ("sigkill", "step_returns_float"),
                                       ("sleep", "step_returns_float")])
def test_check_controller_reports_an_exit_or_a_hang_as_the_rules_failure(proj, how, rule):
    cli = run_cli(["check-controller", "hostile:Hostile", "--param", f"how={how}", "--step-timeout", "1"], proj)
    assert cli.proc.returncode == 1, cli.describe()
    assert f"FAIL  {rule}: hostile:Hostile: controller 'check' {EXITS[how]}" in cli.stdout, cli.describe()
    assert cli.stdout.splitlines()[-1] == f"failed: {rule}"
    assert leftover_processes(cli.pid, str(proj), within=10) == []


def test_check_controller_passes_a_flood_and_caps_it(proj):
    cli = run_cli(["check-controller", "hostile:Hostile", "--param", "how=flood"], proj)
    assert cli.proc.returncode == 0, cli.describe()
    assert cli.stdout.splitlines()[-1] == "ok"
    assert "[hostile:Hostile: its output was cut: " in cli.stderr
    assert len(cli.stderr) < 12 * (CAP + 4096)           # at most the cap per instance (one per rule)


def test_check_controller_refuses_a_limit_that_is_not_positive(proj):
    cli = run_cli(["check-controller", "hostile:Hostile", "--step-timeout", "0"], proj)
    assert cli.proc.returncode == 2 and "--step-timeout 0: must be a finite number of seconds > 0" in cli.stderr


# ---------------------------------------------------------------- league

@pytest.mark.slow
def test_league_user_controllers_that_exit_or_hang_are_their_rows_errors(proj):
    hows = sorted(EXITS)
    args = ["league", str(_scenario(proj, None)), "--out", str(proj / "lg"), "--no-plots", "--step-timeout", "1"]
    for how in ["none", *hows, "flood"]:
        args += ["-c", f"hostile:Hostile{{how: {how}}}"]
    cli = run_cli(args, proj)
    assert cli.proc.returncode == 1, cli.describe()
    table = pd.read_csv(proj / "lg" / "league.csv").set_index("controller")
    names = ["Hostile", *[f"Hostile{'_' * (i + 1)}" for i in range(len(hows) + 1)]]
    assert table.loc[names[0], "status"] == "ok" and table.loc[names[-1], "status"] == "ok"
    for name, how in zip(names[1:], hows):
        assert table.loc[name, "status"] == "error"
        assert f"controller {name!r} {EXITS[how]}" in table.loc[name, "message"], table.loc[name, "message"]
        assert f"iso: {name}: error: " in cli.stderr
    assert (table.drop(index=names)["status"] == "ok").all()         # the built-ins and the scenario's own
    assert "its output was cut" in cli.stderr
    assert leftover_processes(cli.pid, str(proj), within=10) == []


# ---------------------------------------------------------------- the same numbers

def test_a_well_behaved_class_gives_the_numbers_it_gives_in_process(proj, monkeypatch):
    """In its own process and in drillctl's, the same class gives the same trace, to the bit:
    the state, the voltage, Jx, Eu and the info arrays (only ctrl_ns, the timing, differs)."""
    import numpy as np

    from drillctl.controllers.isolated import IsolatedController
    from drillctl.controllers.user import UserController
    from drillctl.run.scenario import run_controller
    from drillctl.scenario import load_scenario

    monkeypatch.chdir(proj)
    monkeypatch.syspath_prepend(str(proj))
    scn = load_scenario(_scenario(proj, None), ["noise.variance=50.0", "duration=0.5"])
    problem = scn.to_problem()
    isolated = scn.build_controllers()[1]
    assert isinstance(isolated, IsolatedController)
    a = run_controller(problem, isolated)
    b = run_controller(problem, UserController("good", isolated.cls, {"how": "none"}, "controllers.1"))
    assert a.status == b.status == "ok"
    for key in ("t", "x", "eps", "u", "f", "Jx", "Eu"):
        np.testing.assert_array_equal(getattr(a, key), getattr(b, key), err_msg=key)
    np.testing.assert_array_equal(a.info["k"], b.info["k"])
    assert isolated._child is None                       # its process ended with the run
