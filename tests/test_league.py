"""The league table: every row is the summary ``drillctl run`` writes for that controller, the
marks point at each metric's minimum, and the README's block is what the league writes."""
from __future__ import annotations

import re
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
import yaml

from drillctl.league.table import (
    BUILTIN_KINDS,
    LEAGUE_BEGIN,
    LEAGUE_END,
    METRICS,
    SHIPPED,
    render_league,
    run_league,
)
from drillctl.run.scenario import run_scenario
from drillctl.scenario import load_scenario

ROOT = Path(__file__).resolve().parents[1]


@pytest.fixture(autouse=True)
def _repo_root(monkeypatch):
    monkeypatch.chdir(ROOT)


def _short(tmp: Path, name: str, duration: float) -> Path:
    data = yaml.safe_load((ROOT / "scenarios" / f"{name}.yaml").read_text())
    data.update(duration=duration, paper={})
    path = tmp / f"{name}.yaml"
    path.write_text(yaml.safe_dump(data, sort_keys=False))
    return path


def test_league_rows_are_the_runs_summaries(tmp_path):
    """Each row equals the summary.csv of a `drillctl run` of a scenario holding all the
    controllers (the scenario's own with its parameters, then the missing built-ins, then the user's)."""
    path = _short(tmp_path, "step_friction", 1.5)
    readme = tmp_path / "README.md"
    readme.write_text(f"intro\n{LEAGUE_BEGIN}\nold\n{LEAGUE_END}\nend\n")
    res = run_league([path], ["examples.pi_antiwindup:PIAntiWindup"], tmp_path / "league", readme=readme)
    table = res.table
    assert list(table["controller"]) == ["adaptive", "lqg", *BUILTIN_KINDS[2:], "PIAntiWindup"]
    scn = load_scenario(path, ["controllers=" + yaml.safe_dump(
        [{"kind": "adaptive"}, {"kind": "lqg"}] + [{"kind": k} for k in BUILTIN_KINDS[2:]]
        + [{"kind": "python", "name": "PIAntiWindup", "class": "examples.pi_antiwindup:PIAntiWindup"}],
        default_flow_style=True).strip()])
    ref = run_scenario(scn, tmp_path / "run", plots=False, progress=False).summary.set_index("controller")
    got = table.set_index("controller")
    for col in ["Jx", "Eu", "ssi", "t_stuck", "i_peak", "u_peak", "t_settle", "status"]:
        pd.testing.assert_series_equal(got[col], ref[col], check_names=False)
    assert {p.name for p in res.files} == {"league.csv", "league.md", "league.png"}
    text = readme.read_text()
    assert text.startswith("intro\n") and text.endswith("end\n") and "old" not in text
    assert render_league(table) in text


def test_the_marks_are_each_columns_minimum(tmp_path):
    res = run_league([_short(tmp_path, "single_friction", 1.0), _short(tmp_path, "two_frictions", 1.0)])
    md = render_league(res.table)
    heads = list(METRICS)
    for scen, grp in res.table.groupby("scenario"):
        rows = [line for line in md.splitlines() if line.startswith(f"| {scen} |")]
        assert len(rows) == len(grp)
        for j, col in enumerate(heads):
            cells = [r.split(" | ")[3 + j] for r in rows]
            bold = [i for i, c in enumerate(cells) if c.startswith("**")]
            ok = grp["status"].to_numpy() == "ok"
            values = grp[col].to_numpy(dtype=float)
            best = np.nanmin(np.where(ok, values, np.nan)) if np.isfinite(values[ok]).any() else np.nan
            assert bold == [i for i in range(len(grp)) if ok[i] and values[i] == best], (scen, col)
        star = [i for i, r in enumerate(rows) if "★" in r]
        assert star == [int(np.nanargmin(np.where(grp["status"] == "ok", grp["Jx"], np.nan)))]


def _rows(text: str) -> list[list[str]]:
    return [[c.strip() for c in r.strip("|").split("|")] for r in text.splitlines()
            if r.startswith("| ") and not r.startswith("| scenario |")]


def test_readme_league_block_is_what_the_league_writes():
    """The README's table is generated (make league): rerun the shipped league and compare what
    does not depend on the CPU. The lab-chain rows (a smooth, non-chaotic trajectory; independent
    checks agree to ~1e-6) are compared as printed, to the digit. The field case's stick-slip is
    chaotic: another CPU's last bits move its digits (adaptive Jx 13 005 against 12 985 on two
    machines with the same BLAS kernel name, issue #33), so its rows are compared by their
    controllers, kinds and statuses only, and the block says so."""
    text = (ROOT / "README.md").read_text()
    block = re.search(re.escape(LEAGUE_BEGIN) + r"\n(.*?)" + re.escape(LEAGUE_END), text, re.S)
    assert block, "README.md has no league-table block"
    res = run_league([ROOT / "scenarios" / f"{s}.yaml" for s in SHIPPED],
                     ["examples.pi_antiwindup:PIAntiWindup"])
    old, new = _rows(block.group(1)), _rows(render_league(res.table))
    assert [r for r in old if r[0] != "field_well_b"] == [r for r in new if r[0] != "field_well_b"]
    identity = lambda rows: [(r[0], r[1].removesuffix(" ★"), r[2], r[-1]) for r in rows if r[0] == "field_well_b"]
    assert identity(old) and identity(old) == identity(new)
    assert "chaotic" in block.group(1) and re.search(r"BLAS kernels `[^`]+`", block.group(1))


def test_league_refuses_an_out_that_is_a_file_or_a_readme_without_the_block_before_any_work(tmp_path):
    """league --out onto a file ran every controller and then raised FileExistsError (issue #23);
    now both are refused at once, exit 2 naming the path, and nothing runs."""
    from typer.testing import CliRunner

    from drillctl.cli import app

    a_file = tmp_path / "taken.txt"
    a_file.write_text("mine\n")
    no_block = tmp_path / "README.md"
    no_block.write_text("# no league here\n")
    scenario = str(ROOT / "scenarios" / "single_friction.yaml")
    for args, named in ((["--out", str(a_file)], "taken.txt"), (["--readme", str(no_block)], "README.md")):
        res = CliRunner().invoke(app, ["league", scenario, *args, "--no-plots"])
        assert res.exit_code == 2 and named in res.output and "Traceback" not in res.output, res.output
        assert "running" not in res.output
    assert a_file.read_text() == "mine\n"
