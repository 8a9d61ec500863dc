"""The README's commands, run as written: every `drillctl ...` line of its ```sh blocks, in order,
in a copy of the repository's scenarios, with the installed command on the PATH (as after
`make run`); every `make <target>` line is checked to exist (`make -n`). Each must exit 0 and
print what the README says it does."""
from __future__ import annotations

import os
import re
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]

#: what the output of a README command must contain, by the command's start
EXPECT = {
    "drillctl run scenarios/single_friction.yaml --set": ["not shown: --set changed the scenario"],
    "drillctl run scenarios/single_friction.yaml --force": ["replaced the previous run"],
    "drillctl run scenarios/single_friction.yaml": ["paper_Jx", "wrote results/single_friction/traces.h5"],
    "drillctl validate": [": ok, scenario (", ": ok, sweep (", ": ok, ar_prediction study ("],
    "drillctl sweep scenarios/sweeps/fig19a_horizon.yaml": ["ran 60 points", "0 failed"],
    "drillctl sweep scenarios/sweeps/fig06_noise.yaml --dry-run": ["140 points", "to run: 140"],
    "drillctl report": ["| study | quantity | paper | measured | claim holds |"],
}


def readme_commands() -> list[str]:
    text = (ROOT / "README.md").read_text()
    out = []
    for block in re.findall(r"```sh\n(.*?)```", text, re.S):
        for line in block.replace("\\\n", " ").splitlines():
            cmd = line.split(" #")[0].strip()
            if cmd:
                out.append(re.sub(r"\s+", " ", cmd))
    return out


def test_the_readme_shows_commands():
    cmds = readme_commands()
    assert any(c.startswith("drillctl run") for c in cmds) and "make test" in cmds


@pytest.mark.slow
def test_the_readme_commands_work_as_written(tmp_path):
    for name in ("scenarios", "README.md", "Makefile", "pyproject.toml"):
        src = ROOT / name
        (shutil.copytree if src.is_dir() else shutil.copy)(src, tmp_path / name)
    env = {**os.environ, "PATH": f"{Path(sys.executable).parent}{os.pathsep}{os.environ.get('PATH', '')}"}
    ran = 0
    for cmd in readme_commands():
        if cmd.startswith("make "):
            res = subprocess.run(["make", "-n", *cmd.split()[1:]], cwd=tmp_path, capture_output=True, text=True)
            assert res.returncode == 0, f"{cmd}: no such target\n{res.stderr}"
            continue
        assert cmd.startswith("drillctl "), f"a README command this test does not know: {cmd}"
        res = subprocess.run(cmd + " --no-progress" * cmd.startswith(("drillctl run", "drillctl sweep")),
                             shell=True, cwd=tmp_path, env=env, capture_output=True, text=True, timeout=300)
        out = res.stdout + res.stderr
        assert res.returncode == 0, f"{cmd} exited {res.returncode}\n{out[-3000:]}"
        assert "Traceback" not in out, f"{cmd}\n{out[-3000:]}"
        key = max((k for k in EXPECT if cmd.startswith(k)), key=len, default=None)
        for fragment in EXPECT.get(key, []):
            assert fragment in out, f"{cmd}: {fragment!r} not in its output\n{out[-3000:]}"
        ran += 1
    assert ran >= 6
