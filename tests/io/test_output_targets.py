"""What --out/--force must never replace, second part (issue #23): the files a scenario's
``base:`` chain reads are inputs as the scenario itself is, and a folder whose name only starts
like an input's (``out`` and ``out2``, ``a/b`` and ``a/bc``) is not mistaken for holding it."""
from __future__ import annotations

import shutil
from pathlib import Path

import pytest
import yaml
from typer.testing import CliRunner

from drillctl.cli import app
from drillctl.io.folder import _inside
from drillctl.scenario.inherit import scenario_files

ROOT = Path(__file__).resolve().parents[2]


def _cli(*args: str):
    return CliRunner().invoke(app, [*args])


def _tree(d: Path) -> dict[str, bytes]:
    return {str(p.relative_to(d)): p.read_bytes() for p in sorted(d.rglob("*")) if p.is_file()}


def _base(path: Path) -> Path:
    data = yaml.safe_load((ROOT / "scenarios" / "step_friction.yaml").read_text())
    data.update(duration=0.3)
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(yaml.safe_dump(data))
    return path


def _variation(path: Path, base: str, name: str) -> Path:
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(f"base: {base}\nname: {name}\n")
    return path


def test_the_files_of_a_base_chain_are_the_scenarios_files(tmp_path):
    root = _base(tmp_path / "lib" / "root.yaml")
    mid = _variation(tmp_path / "lib" / "deeper" / "mid.yaml", "../root.yaml", "mid")
    top = _variation(tmp_path / "top.yaml", "lib/deeper/mid.yaml", "top")
    assert [p.resolve() for p in scenario_files(top)] == [top.resolve(), mid.resolve(), root.resolve()]
    assert scenario_files(root) == [root]


@pytest.mark.parametrize("force", [False, True])
def test_run_out_refuses_the_folder_of_a_base_file(tmp_path, force):
    """--out the folder that holds the variation's base (or its base's base): refused naming
    the base, with or without --force (without it the answer used to suggest --force)."""
    _base(tmp_path / "shared" / "root.yaml")
    _variation(tmp_path / "shared" / "mid.yaml", "root.yaml", "mid")
    top = _variation(tmp_path / "work" / "top.yaml", "../shared/mid.yaml", "top")
    before = _tree(tmp_path)
    res = _cli("run", str(top), "--out", str(tmp_path / "shared"), *(["--force"] if force else []),
               "--no-plots", "--no-progress")
    assert res.exit_code == 2, res.output
    assert "refused: it holds" in res.output and "an input of this command" in res.output, res.output
    assert "--force replaces it" not in res.output
    assert _tree(tmp_path) == before


def test_a_prefix_of_a_name_is_not_containment(tmp_path):
    """``out`` does not hold ``out2/s.yaml``, ``a/b`` does not hold ``a/bc/s.yaml``: a run into
    them (with --force over a previous run) goes ahead; the scenario is untouched."""
    for out, scn in (("out", "out2/s.yaml"), ("a/b", "a/bc/s.yaml")):
        path = _base(tmp_path / scn)
        text = path.read_bytes()
        first = _cli("run", str(path), "--out", str(tmp_path / out), "-c", "lqg", "--no-plots", "--no-progress",
                     "--quiet")
        assert first.exit_code == 0, first.output
        again = _cli("run", str(path), "--out", str(tmp_path / out), "-c", "lqg", "--force", "--no-plots",
                     "--no-progress", "--quiet")
        assert again.exit_code == 0, again.output
        assert path.read_bytes() == text and (tmp_path / out / "traces.h5").is_file()
    assert not _inside(Path("/x/out2/s.yaml"), Path("/x/out")) and not _inside(Path("/x/a/bc"), Path("/x/a/b"))
    assert _inside(Path("/x/a/b/c"), Path("/x/a/b")) and _inside(Path("/x/a"), Path("/x/a"))


def test_compare_out_beside_an_input_of_a_longer_name(tmp_path):
    """compare a b --out a_figs: ``a_figs`` starts like ``a`` but is another folder."""
    scn = _base(tmp_path / "s.yaml")
    for name in ("a", "b"):
        assert _cli("run", str(scn), "--out", str(tmp_path / name), "-c", "lqg", "--no-plots", "--no-progress",
                    "--quiet").exit_code == 0
    shutil.copytree(tmp_path / "a", tmp_path / "ab")            # a folder whose name starts as a's
    before = _tree(tmp_path / "a")
    res = _cli("compare", str(tmp_path / "a"), str(tmp_path / "b"), "--out", str(tmp_path / "a_figs"))
    assert res.exit_code == 0, res.output
    assert _tree(tmp_path / "a") == before and any((tmp_path / "a_figs").glob("*.png"))
