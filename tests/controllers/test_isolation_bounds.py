"""What the isolation of a user's controller process really bounds (drillctl.controllers.isolated,
issue #39 item 6), on classes defined here (a forked child has them): a process the user's code
starts ends with the controller's, when it is closed and when drillctl's process is gone; a
reply whose length is forged (no body behind it) ends at ``step_timeout``, not never; what the
child prints reaches the console with its terminal control characters escaped by the relay
itself, whatever stream the relaying process has (a sweep worker's is not the CLI's)."""
from __future__ import annotations

import os
import subprocess
import sys
import textwrap
import time
from pathlib import Path

import numpy as np
import pytest

import drillctl.controllers.isolated as isolated
from drillctl.controllers import Controller
from drillctl.controllers.isolated import ControllerProcessError, IsolatedController
from drillctl.plant import FrictionLaw, FrictionSchedule, Plant
from drillctl.sim.simulate import Problem, design_for

ROOT = Path(__file__).resolve().parents[2]


class Spawner(Controller):
    """Starts ``sleep 60`` at its first step and writes the new process's pid to ``path``."""

    def __init__(self, name, path=""):
        super().__init__(name)
        self.path = path

    def _reset_impl(self, design):
        pass

    def _step_impl(self, eps, f, u_d):
        pid = subprocess.Popen(["sleep", "60"]).pid
        Path(self.path).write_text(str(pid))
        return u_d


class Painter(Controller):
    """Prints a screen clear, a carriage return and a right-to-left override at each step."""

    def _reset_impl(self, design):
        pass

    def _step_impl(self, eps, f, u_d):
        print("paint \x1b[2J\r over \u202e here", flush=True)
        return u_d


@pytest.fixture(scope="module")
def design():
    return _design()


def _gone(pid: int, within: float = 5.0) -> bool:
    """Whether process ``pid`` has ended (no longer there, or a zombie) within ``within`` [s]."""
    deadline = time.monotonic() + within
    while time.monotonic() < deadline:
        try:
            state = Path(f"/proc/{pid}/stat").read_text().rpartition(")")[2].split()[0]
        except (FileNotFoundError, ProcessLookupError):
            return True
        if state in ("Z", "X"):
            return True
        time.sleep(0.05)
    return False


def _step(c: IsolatedController) -> float:
    return c.step(np.zeros(9), np.zeros(1), 1.0)


def test_a_process_the_users_code_starts_ends_when_the_controller_is_closed(design, tmp_path):
    c = IsolatedController("spawn", Spawner, {"path": str(tmp_path / "pid")}, step_timeout=5.0)
    try:
        c.reset(design)
        _step(c)
        pid = int((tmp_path / "pid").read_text())
        assert not _gone(pid, within=0.2)                    # it runs while the controller does
    finally:
        c.close()
    assert _gone(pid), f"the grandchild {pid} outlived the controller's process"


def test_a_process_the_users_code_starts_ends_when_drillctl_is_gone(tmp_path):
    """drillctl's process ends without closing anything (``os._exit``): its child notices and
    kills its group, the process the user's code started (in its constructor) with it."""
    (tmp_path / "spawner.py").write_text(textwrap.dedent('''
        import subprocess
        from pathlib import Path

        class AtInit:
            def __init__(self, name, path):
                Path(path).write_text(str(subprocess.Popen(["sleep", "60"]).pid))
    '''))
    script = textwrap.dedent(f'''
        import os
        from spawner import AtInit
        from drillctl.controllers.isolated import RemoteInstance
        r = RemoteInstance(AtInit, "spawn", {{"path": {str(tmp_path / "pid")!r}}})
        print(r._child.proc.pid, flush=True)
        os._exit(0)
    ''')
    out = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True, timeout=60, cwd=tmp_path,
                         env={**os.environ, "PYTHONPATH": str(tmp_path)})
    assert out.returncode == 0, out.stderr
    child, grandchild = int(out.stdout.split()[-1]), int((tmp_path / "pid").read_text())
    assert _gone(child) and _gone(grandchild), "the controller's process or what it started outlived drillctl"


def _design():
    law = FrictionLaw(T_C=60.0, T_B=190.0, c_v=0.05, f_T=0.001, phi_c=1e-4)
    return design_for(Problem(Plant(), (FrictionSchedule.constant(3, law),), omega_d=10.0, Ts=0.005,
                              duration=0.05, Q=np.eye(9), R=1.0))


def test_a_forged_reply_length_ends_at_the_step_limit(design, monkeypatch):
    """The child's reply to a step says 1000 bytes follow and sends none: drillctl ends it at
    step_timeout (0.3 s), where a read of the whole reply waited for ever."""
    def forged(fd, u, info):
        os.write(fd, isolated._LEN.pack(1000))
        time.sleep(60)

    monkeypatch.setattr(isolated, "_send_output", forged)        # the forked child has it
    c = IsolatedController("forged", Painter, step_timeout=0.3)
    try:
        c.reset(design)
        t0 = time.monotonic()
        with pytest.raises(ControllerProcessError, match=r"ran past step_timeout = 0.3 s at step 1: its process "
                                                         r"was killed"):
            _step(c)
        assert time.monotonic() - t0 < 2.0
    finally:
        c.close()


def test_a_reply_longer_than_the_cap_is_refused_at_once(design, monkeypatch):
    def forged(fd, u, info):
        os.write(fd, isolated._LEN.pack(isolated.REPLY_CAP + 1) + b"U")
        time.sleep(60)

    monkeypatch.setattr(isolated, "_send_output", forged)
    c = IsolatedController("huge", Painter, step_timeout=30.0)
    try:
        c.reset(design)
        t0 = time.monotonic()
        with pytest.raises(ControllerProcessError, match=rf"sent a reply of {isolated.REPLY_CAP + 1} bytes at step 1"):
            _step(c)
        assert time.monotonic() - t0 < 5.0
    finally:
        c.close()


def test_a_reply_that_does_not_decode_is_the_controllers_error(design, monkeypatch):
    """A step's reply of the right length whose body is no pickle: the controller's error (its
    process killed), not an UnpicklingError out of drillctl's reading."""
    def garbage(fd, u, info):
        os.write(fd, isolated._LEN.pack(4) + b"Pnot")

    monkeypatch.setattr(isolated, "_send_output", garbage)
    c = IsolatedController("garbage", Painter, step_timeout=30.0)
    try:
        c.reset(design)
        with pytest.raises(ControllerProcessError, match=r"sent a reply drillctl cannot read at step 1 "
                                                         r"\(UnpicklingError\): its process was killed"):
            _step(c)
    finally:
        c.close()


def test_the_relay_escapes_terminal_control_characters_on_any_stream(design, capsys):
    """sys.stderr here is pytest's capture, not the CLI's SafeStream (as in a sweep worker): the
    ESC, the carriage return and U+202E are shown as escapes all the same, the text kept."""
    c = IsolatedController("paint", Painter)
    try:
        c.reset(design)
        _step(c)
    finally:
        c.close()
    err = capsys.readouterr().err
    assert "paint \\x1b[2J\\r over \\u202e here\n" in err, repr(err)
    assert "\x1b" not in err and "\r" not in err and "\u202e" not in err


PAINTER = '''
from drillctl.controllers import Controller


class Painter(Controller):
    def _reset_impl(self, design):
        self.k = 0

    def _step_impl(self, eps, f, u_d):
        self.k += 1
        if self.k == 1:
            print("paint \\x1b[2J\\r over \\u202e here", flush=True)
        return u_d
'''


@pytest.mark.slow                              # ~9 s: a pool of two workers started on 2 CPUs
def test_a_sweep_on_two_workers_shows_the_users_escapes_not_their_effect(tmp_path):
    """``sweep --jobs 2``: the points run in worker processes, whose streams are no SafeStream;
    what the user's code prints reaches the command's stderr escaped all the same."""
    import yaml
    from faultlib import run_cli

    (tmp_path / "painter.py").write_text(PAINTER)
    data = yaml.safe_load((ROOT / "scenarios" / "single_friction.yaml").read_text())
    data.update(name="paint", duration=0.05, paper={},
                controllers=[{"name": "p", "kind": "python", "class": "painter:Painter"}])
    (tmp_path / "s.yaml").write_text(yaml.safe_dump(data, sort_keys=False))
    sweep = {"kind": "sweep", "name": "paint", "base": str(tmp_path / "s.yaml"), "controllers": ["p"],
             "grid": [{"name": "w", "path": "omega_d", "values": [8.0, 10.0]}]}
    (tmp_path / "sw.yaml").write_text(yaml.safe_dump(sweep, sort_keys=False))
    cli = run_cli(["sweep", str(tmp_path / "sw.yaml"), "--out", str(tmp_path / "sw"), "--jobs", "2", "--no-plots",
                   "--no-progress"], tmp_path)
    assert cli.proc.returncode == 0, cli.describe()
    assert cli.stderr.count("paint \\x1b[2J\\r over \\u202e here") == 2, cli.describe()
    assert "\x1b" not in cli.stderr and "\u202e" not in cli.stderr and "\r" not in cli.stderr, cli.describe()
