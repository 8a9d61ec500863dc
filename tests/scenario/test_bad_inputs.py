"""Bad input fails cleanly: every case of tests/scenario/bad_inputs/cases.yaml (its header describes the
keys) is run through the CLI in a subprocess and must exit with the expected code, print the
expected fragments and no traceback, and leave the paths it names absent."""
from __future__ import annotations

import os
import re
import resource
import shutil
import signal
import subprocess
import sys
from pathlib import Path

import pytest
import yaml

HERE = Path(__file__).resolve().parent
ROOT = HERE.parents[1]
CASES = yaml.safe_load((HERE / "bad_inputs" / "cases.yaml").read_text(encoding="utf-8"))
BASE = ROOT / "scenarios" / "single_friction.yaml"
TIMEOUT = 60                        # [s] per case; every case must finish in seconds
MEMORY = 4 << 30                    # [bytes] address-space limit: a runaway allocation fails fast
INPUTS = ("scenario", "sweep", "raw_hex")
ALLOWED = {"id", "what", "command", "args", "setup", "skip_if_root", "exit", "message", "must_not",
           "absent", "base", "dry_run", *INPUTS}
REPEAT = re.compile(r"\{\{repeat (\d+) ([^}]+)\}\}")


def _text(text: str) -> str:
    return REPEAT.sub(lambda m: m.group(2) * int(m.group(1)), text)


def _tmp(value: str, tmp: Path) -> str:
    return value.replace("{tmp}", str(tmp))


def _limit_memory() -> None:
    resource.setrlimit(resource.RLIMIT_AS, (MEMORY, MEMORY))


def _write_input(case: dict, tmp: Path) -> Path:
    if "raw_hex" in case:
        path = tmp / "case.yaml"
        path.write_bytes(bytes.fromhex(case["raw_hex"]))
    elif "scenario" in case:
        path = tmp / "case.yaml"
        path.write_text(_text(case["scenario"]), encoding="utf-8")
    else:
        path = tmp / "sweep.yaml"
        path.write_text(_text(case["sweep"]), encoding="utf-8")
        if "base" in case:
            (tmp / "base.yaml").write_text(_text(case["base"]), encoding="utf-8")
        else:
            shutil.copy(BASE, tmp / "base.yaml")
    return path


def _setup(actions: list[dict], tmp: Path) -> None:
    for action in actions:
        (verb, rel), = action.items()
        path = tmp / rel
        if verb == "touch":
            path.touch()
        elif verb == "mkdir":
            path.mkdir(parents=True)
        elif verb == "mkdir_readonly":
            path.mkdir(parents=True)
            path.chmod(0o555)
        else:
            raise ValueError(f"unknown setup action {verb!r}")


def _command(case: dict, path: Path, tmp: Path) -> list[str]:
    args = [_tmp(str(a), tmp) for a in case.get("args", [])]
    target = [] if any(a.endswith(".yaml") for a in args) else [str(path)]
    extra = []
    if case["command"] == "run":
        extra = ["--no-progress", "--no-plots"]
    elif case["command"] == "sweep" and case.get("dry_run", True):
        extra = ["--dry-run"]
    return [sys.executable, "-m", "drillctl", case["command"], *target, *args, *extra]


def run_case(case: dict, tmp: Path) -> tuple[int, str]:
    """(exit code, stdout + stderr with ``tmp`` written {tmp}) of the case's command run in ``tmp``."""
    path = _write_input(case, tmp)
    _setup(case.get("setup", []), tmp)
    env = {k: v for k, v in os.environ.items() if k != "PYTHONPATH"}
    env.update(COLUMNS="250", NO_COLOR="1", TERM="dumb")
    proc = subprocess.Popen(_command(case, path, tmp), cwd=tmp, env=env, stdout=subprocess.PIPE,
                            stderr=subprocess.STDOUT, start_new_session=True, preexec_fn=_limit_memory)
    try:
        out, _ = proc.communicate(timeout=TIMEOUT)
    except subprocess.TimeoutExpired:
        os.killpg(proc.pid, signal.SIGKILL)             # the CLI and any workers it started
        out, _ = proc.communicate()
        pytest.fail(f"no answer within {TIMEOUT} s; output so far:\n{out.decode(errors='replace')[-2000:]}")
    # the folder's name holds the test id: fragments must not match it
    return proc.returncode, out.decode("utf-8", errors="replace").replace(str(tmp), "{tmp}")


@pytest.mark.parametrize("case", CASES, ids=[c["id"] for c in CASES])
def test_bad_input(case, tmp_path):
    if case.get("skip_if_root") and os.geteuid() == 0:
        pytest.skip("root can write into a mode-0555 folder (out-sysfs covers this for root)")
    code, out = run_case(case, tmp_path)
    shown = f"{case['what']}\n--- output (exit {code}) ---\n{out[-3000:]}"
    assert code == case["exit"], shown
    low = out.lower()
    missing = [f for f in case["message"] if str(f).lower() not in low]
    assert not missing, f"missing {missing}: {shown}"
    present = [f for f in ["Traceback", *case.get("must_not", [])] if str(f).lower() in low]
    assert not present, f"must not print {present}: {shown}"
    left = [p for p in (_tmp(a, tmp_path) for a in case.get("absent", [])) if os.path.lexists(p)]
    assert not left, f"must not exist afterwards: {left}: {shown}"


def test_corpus_is_well_formed():
    ids = [c["id"] for c in CASES]
    assert len(CASES) >= 60
    assert len(ids) == len(set(ids)), sorted({i for i in ids if ids.count(i) > 1})
    for c in CASES:
        assert set(c) <= ALLOWED, (c["id"], set(c) - ALLOWED)
        assert sum(k in c for k in INPUTS) == 1, c["id"]
        assert c["command"] in ("run", "validate", "sweep"), c["id"]
        assert isinstance(c["exit"], int) and c["message"] and c["what"], c["id"]
        assert "base" not in c or "sweep" in c, c["id"]


def _fifo(tmp: Path) -> Path:
    path = tmp / "fifo.yaml"
    os.mkfifo(path)
    return path


@pytest.mark.parametrize("make", [lambda tmp: Path("/dev/zero"), _fifo], ids=["dev-zero", "fifo"])
@pytest.mark.parametrize("command", ["validate", "run"])
def test_not_a_regular_file(make, command, tmp_path):
    """/dev/zero (endless) and a FIFO with no writer (blocks on open) as a scenario: exit 2 at
    once naming the file, not a hang or a traceback."""
    path = make(tmp_path)
    env = {k: v for k, v in os.environ.items() if k != "PYTHONPATH"}
    env.update(COLUMNS="250", NO_COLOR="1", TERM="dumb")
    extra = ["--no-progress", "--no-plots"] if command == "run" else []
    try:
        proc = subprocess.run([sys.executable, "-m", "drillctl", command, str(path), *extra], cwd=tmp_path,
                              env=env, capture_output=True, text=True, timeout=30, preexec_fn=_limit_memory)
    except subprocess.TimeoutExpired:
        pytest.fail(f"{command} {path}: no answer within 30 s")
    out = proc.stdout + proc.stderr
    assert proc.returncode == 2, out
    assert str(path) in out and "not a regular file" in out, out
    assert "Traceback" not in out, out
