"""The CLI's edges met in a researcher's day (issue #24): a user controller's params checked
against its class's signature by validate, its constructor's error without an empty traceback
block, the league from the folder that holds the user's package (with params), and
``run --add-controller``."""
from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

import yaml
from typer.testing import CliRunner

from drillctl.cli import app
from drillctl.controllers.user import UserController

ROOT = Path(__file__).resolve().parents[2]
SINGLE = ROOT / "scenarios" / "single_friction.yaml"
EXAMPLE = "examples.pi_antiwindup:PIAntiWindup"
runner = CliRunner()


def _cli(*args: str, cwd: Path = ROOT) -> subprocess.CompletedProcess:
    env = {k: v for k, v in os.environ.items() if k != "PYTHONPATH"}
    return subprocess.run([sys.executable, "-m", "drillctl", *args], cwd=cwd, env=env, capture_output=True,
                          text=True, timeout=300)


def _user_package(tmp: Path) -> Path:
    """tmp/work/mypkg/mod.py holding the example's class: the folder a user runs drillctl from."""
    pkg = tmp / "work" / "mypkg"
    pkg.mkdir(parents=True)
    (pkg / "__init__.py").write_text("")
    (pkg / "mod.py").write_text((ROOT / "examples" / "pi_antiwindup.py").read_text())
    return pkg.parent


def test_validate_checks_a_user_class_params_against_its_signature():
    res = _cli("validate", "examples/byo_single_friction.yaml", "--set", "controllers.my_pi.params.Kpp=3")
    assert res.returncode == 2, res.stdout + res.stderr
    assert "controllers.4.params: my_pi:" in res.stderr and "unexpected keyword argument 'Kpp'" in res.stderr
    assert "it takes Kp, Ki, Tt" in res.stderr and "did you mean 'Kp'?" in res.stderr
    res = _cli("run", "examples/byo_single_friction.yaml", "--set", "controllers.my_pi.params.Kpp=3", "-o",
               "/nonexistent/never")
    assert res.returncode == 2 and "Kpp" in res.stderr and "Traceback" not in res.stderr  # nothing ran
    ok = _cli("validate", "examples/byo_single_friction.yaml", "--set", "controllers.my_pi.params.Kp=3")
    assert ok.returncode == 0, ok.stderr


def test_a_constructor_call_that_fails_before_user_code_shows_no_empty_block():
    class Strict:
        def __init__(self, name, Kp=1.0):
            self.name = name

        def reset(self, design): ...

        def step(self, eps, f, u_d): return 0.0

    def boom(name):
        raise ValueError("boom")

    class Raises(Strict):
        def __init__(self, name):
            boom(name)

    try:
        UserController("x", Strict, {"Kpp": 3})._reset_impl(None)
    except RuntimeError as err:
        msg = str(err)
    assert "the constructor raised TypeError" in msg and "Kpp" in msg and "user code" not in msg, msg
    try:
        UserController("y", Raises)._reset_impl(None)
    except RuntimeError as err:
        msg = str(err)
    assert "user code (most recent call last):\n" in msg and "in boom" in msg, msg


def test_league_from_the_folder_of_the_users_package(tmp_path):
    """From the user's folder: the default scenarios are the repository's, the class is imported from
    the folder, and -c 'Class{...}' gives it params (checked against its signature before any run)."""
    work = _user_package(tmp_path)
    res = _cli("league", "-c", "mypkg.mod:PIAntiWindup{Kpp: 3}", "--no-plots", "-q", "-o", "lg", cwd=work)
    assert res.returncode == 2, res.stdout + res.stderr
    assert "league(single_friction)" in res.stderr and "did you mean 'Kp'?" in res.stderr, res.stderr
    assert "cannot read" not in res.stderr


def test_league_cli_hands_the_repository_scenarios_and_the_params_to_the_league(tmp_path, monkeypatch):
    import drillctl.league.table as table

    seen = {}

    def fake(files, users, out, **kw):
        seen.update(files=files, users=users)
        raise ValueError("stop here")

    monkeypatch.setattr(table, "run_league", fake)
    monkeypatch.chdir(_user_package(tmp_path))
    res = runner.invoke(app, ["league", "-c", "mypkg.mod:PIAntiWindup{Kp: 3.0, Ki: 4}", "-c", "a.b:C"])
    assert res.exit_code == 2 and "stop here" in res.output
    assert seen["files"] == [ROOT / "scenarios" / f"{s}.yaml" for s in table.SHIPPED]
    assert seen["users"] == [("mypkg.mod:PIAntiWindup", {"Kp": 3.0, "Ki": 4}), ("a.b:C", {})]
    res = runner.invoke(app, ["league", "-c", "mypkg.mod:PIAntiWindup{Kp 3"])
    assert res.exit_code == 2 and "-c 'mypkg.mod:PIAntiWindup{Kp 3'" in res.output


def _short(tmp: Path) -> Path:
    path = tmp / "short.yaml"
    path.write_text(yaml.safe_dump({"base": str(SINGLE), "name": "short", "duration": 0.5}))
    return path


def test_run_add_controller_adds_an_entry_and_drops_the_paper_columns(tmp_path):
    out = tmp_path / "r"
    res = runner.invoke(app, ["run", str(_short(tmp_path)), "-o", str(out), "--no-plots", "--no-progress",
                              "--add-controller", "{kind: pi_speed, name: pi}", "--add-controller", "lqr",
                              "--set", "controllers.lqr.horizon=1.0"])
    assert res.exit_code == 0, res.output
    rows = (out / "summary.csv").read_text().splitlines()
    assert "paper_Jx" not in rows[0] and [r.split(",")[1] for r in rows[1:]] == ["adaptive", "lqg", "pi", "lqr"]
    meta = json.loads((out / "run.json").read_text())
    assert meta["overrides"] == ["controllers.lqr.horizon=1.0", "--add-controller {kind: pi_speed, name: pi}",
                                 "--add-controller lqr"]
    assert "[changed by --set and --add-controller]" in res.output


def test_run_add_controller_alone_drops_the_paper_values_too(tmp_path):
    out = tmp_path / "r"
    res = runner.invoke(app, ["run", str(SINGLE), "-o", str(out), "--no-plots", "--no-progress", "-c", "lqr",
                              "--set", "duration=0.5", "--add-controller", "lqr"])
    assert res.exit_code == 0, res.output
    res = runner.invoke(app, ["run", str(SINGLE), "-o", str(tmp_path / "r2"), "--no-plots", "--no-progress",
                              "-c", "pi_speed", "--add-controller", "pi_speed", "--set", "duration=0.5"])
    assert "paper_Jx" not in (tmp_path / "r2" / "summary.csv").read_text()


def test_run_add_controller_errors_name_the_option_and_the_key_path(tmp_path):
    scn = str(_short(tmp_path))
    for entry, what in [("{kind: pi_speed, Kpp: 3}", "controllers.2.Kpp: unknown key (did you mean 'Kp'?)"),
                        ("{kind: pid}", "controllers.2.kind:"),
                        ("[1, 2]", "expected a controller entry as a YAML mapping"),
                        ("{kind: lqg}", "controllers.2.name: 'lqg' is taken by controllers.1")]:
        res = runner.invoke(app, ["run", scn, "-o", str(tmp_path / "x"), "--add-controller", entry])
        assert res.exit_code == 2 and what in res.output, (entry, res.output)
        assert not (tmp_path / "x").exists()


def test_a_league_of_one_scenario_given_twice_or_two_of_one_name_is_refused_before_any_run(tmp_path):
    """`league s.yaml s.yaml` ran every controller twice, then failed on the table ('cannot
    reindex on an axis with duplicate labels'): a league row is known by its scenario's name."""
    twin = tmp_path / "twin.yaml"
    twin.write_text(SINGLE.read_text())                     # another file, the same name
    res = runner.invoke(app, ["league", str(SINGLE), str(SINGLE), "--out", str(tmp_path / "l")])
    assert res.exit_code == 2 and f"{SINGLE}: given twice" in res.output, res.output
    res = runner.invoke(app, ["league", str(SINGLE), str(twin), "--out", str(tmp_path / "l")])
    assert res.exit_code == 2 and f"{twin}: its name 'single_friction' is that of {SINGLE}" in res.output
    assert "running" not in res.output and not (tmp_path / "l").exists()


# ---------------------------------------------------------------- papercuts of a fresh clone (issue #40)

def test_a_misspelt_kind_names_the_closest_not_pydantic_internals(tmp_path):
    res = runner.invoke(app, ["run", str(SINGLE), "--add-controller", "lqrr", "-o", str(tmp_path / "o")])
    assert res.exit_code == 2
    assert "controllers.2.kind: unknown kind 'lqrr' (did you mean 'lqr'?); the kinds: adaptive," in res.output
    assert "Input tag" not in res.output
    study = tmp_path / "s.yaml"
    study.write_text(f"kind: swep\nname: s\nbase: {SINGLE}\n")
    res = runner.invoke(app, ["validate", str(study)])
    assert res.exit_code == 2
    assert "kind: unknown kind 'swep' (did you mean 'sweep'?); the kinds: sweep, ar_prediction, spectrum" in res.output


def test_check_controller_refuses_a_misspelt_param_as_bad_input():
    res = _cli("check-controller", EXAMPLE, "--param", "Kpp=5")
    assert res.returncode == 2, res.stdout + res.stderr
    assert "got an unexpected keyword argument 'Kpp' (it takes Kp, Ki, Tt); did you mean 'Kp'?" in res.stderr
    assert "TypeError" not in res.stdout + res.stderr


def test_the_report_help_names_every_block_it_rewrites():
    text = " ".join(runner.invoke(app, ["report", "--help"]).output.split())
    assert "atlas headline" in text and "choices" in text


def test_the_league_help_counts_its_default_scenarios():
    from drillctl.league.table import shipped_scenarios

    words = {5: "five", 6: "six", 7: "seven", 8: "eight", 9: "nine"}
    text = " ".join(runner.invoke(app, ["league", "--help"]).output.split())
    assert f"the {words[len(shipped_scenarios())]} shipped" in text
