"""Terminal control characters in user text are shown escaped, never executed (issue #23, item 5):
a scenario's description, a controller's name, a file name or a key echoed from a YAML file that
holds an ESC sequence, a carriage return or a bidirectional override is printed as its Python
escape (``\\x1b``, ``\\r``, ``\\u202e``) by every command (:class:`drillctl.cli.output.SafeStream`)."""
from __future__ import annotations

import os
import pty
import subprocess
import sys
from pathlib import Path

import pytest
import yaml

from drillctl.cli.output import SafeStream, terminal_safe

ROOT = Path(__file__).resolve().parents[2]
ENV = {**{k: v for k, v in os.environ.items() if k != "PYTHONPATH"}, "COLUMNS": "200"}


@pytest.mark.parametrize("text, shown", [
    ("adaptive", "adaptive"),
    ("a\x1b[2Jb", "a\\x1b[2Jb"),                        # CSI: clear the screen
    ("t\x1b]0;title\x07", "t\\x1b]0;title\\x07"),       # OSC: set the window title
    ("ok\rFAKE", "ok\\rFAKE"),                          # carriage return: overwrite the line
    ("tab\tand\nnewline", "tab\tand\nnewline"),        # kept
    ("\x00\x7f\x85\x9b", "\\x00\\x7f\\x85\\x9b"),       # NUL, DEL, C1 (NEL, CSI)
    ("gpj\u202eexe.yaml", "gpj\\u202eexe.yaml"),        # right-to-left override
    ("Jx ε φ̇ — ≈", "Jx ε φ̇ — ≈"),                       # printable Unicode is left alone
])
def test_terminal_safe_escapes_the_control_characters_only(text, shown):
    assert terminal_safe(text) == shown


def test_safe_stream_lets_a_progress_bar_redraw_its_line():
    class Sink:
        def __init__(self):
            self.out = []

        def write(self, s):
            self.out.append(s)

        def isatty(self):
            return True

    sink = Sink()
    stream = SafeStream(sink)
    assert stream.write("\rbar 50%\r") == 9 and stream.isatty()
    stream.write("name\x1b[31m\n")
    assert sink.out == ["\rbar 50%\\r", "name\\x1b[31m\n"]


def _evil_scenario(tmp_path: Path) -> Path:
    data = yaml.safe_load((ROOT / "scenarios" / "step_friction.yaml").read_text())
    data.pop("paper", None)
    data.update(duration=0.2, description="desc \x1b]0;pwned\x07 and \r FAKE \u202e")
    data["controllers"][1]["name"] = "lqg\x1b]0;x\x07\rZ"
    path = tmp_path / "evil.yaml"
    path.write_text(yaml.safe_dump(data))
    return path


def test_run_prints_the_description_and_controller_names_escaped(tmp_path):
    path = _evil_scenario(tmp_path)
    proc = subprocess.run([sys.executable, "-m", "drillctl", "run", str(path), "--out", str(tmp_path / "out"),
                           "--no-plots", "--no-progress"], cwd=tmp_path, env=ENV, capture_output=True, timeout=120)
    out = proc.stdout + proc.stderr
    assert proc.returncode == 0, out.decode(errors="replace")
    assert b"\x1b" not in out and b"\r" not in out and "\u202e".encode() not in out
    text = out.decode()
    assert "desc \\x1b]0;pwned\\x07 and \\r FAKE \\u202e" in text
    assert "lqg\\x1b]0;x\\x07\\rZ" in text


def _on_a_terminal(args: list[str], cwd: Path) -> tuple[int, bytes]:
    """Exit code and output of ``args`` run on a pseudo-terminal (where click strips nothing)."""
    master, slave = pty.openpty()
    proc = subprocess.Popen(args, cwd=cwd, env=ENV, stdin=slave, stdout=slave, stderr=slave, close_fds=True)
    os.close(slave)
    out = b""
    while True:
        try:
            chunk = os.read(master, 65536)
        except OSError:                  # the child closed the terminal
            break
        if not chunk:
            break
        out += chunk
    os.close(master)
    return proc.wait(timeout=60), out


def test_error_messages_echo_file_names_and_yaml_keys_escaped_on_a_terminal(tmp_path):
    evil = "f\x1b[31mile\r.yaml"
    code, out = _on_a_terminal([sys.executable, "-m", "drillctl", "validate", evil], tmp_path)
    assert code == 2 and b"\x1b" not in out and b"f\\x1b[31mile\\r.yaml: cannot read" in out, out
    data = yaml.safe_load((ROOT / "scenarios" / "single_friction.yaml").read_text())
    data["bogus\x1b[5m\u202e"] = 1
    (tmp_path / "key.yaml").write_text(yaml.safe_dump(data))
    code, out = _on_a_terminal([sys.executable, "-m", "drillctl", "validate", "key.yaml"], tmp_path)
    assert code == 2 and b"\x1b" not in out and b"bogus\\x1b[5m\\u202e: unknown key" in out, out
