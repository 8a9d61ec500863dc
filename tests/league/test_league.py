"""The league table: every row is the summary ``drillctl run`` writes for that controller, the
marks point at each metric's minimum, and the README's block is what the league writes."""
from __future__ import annotations

import math
import re
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
import yaml

from drillctl.league.table import (
    BUILTIN_KINDS,
    FIELD,
    LEAGUE_BEGIN,
    LEAGUE_END,
    METRICS,
    SHIPPED,
    render_league,
    run_league,
)
from drillctl.run.scenario import run_scenario
from drillctl.scenario import load_scenario

ROOT = Path(__file__).resolve().parents[2]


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
    for col in ["Jx", "Eu", "ssi", "t_stuck", "i_peak", "u_peak", "t_settle", "ssi_cycles", "Jw", "tq_p2p", "E_drive",
                "steady", "status"]:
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
        key = grp.iloc[0]["rank_by"]
        assert star == [int(np.nanargmin(np.where(grp["status"] == "ok", grp[key], np.nan)))]


def _rows(text: str) -> list[list[str]]:
    return [[c.strip() for c in r.strip("|").split("|")] for r in text.splitlines()
            if r.startswith("| ") and not r.startswith("| scenario |")]


def _readme_block() -> str:
    text = (ROOT / "README.md").read_text()
    block = re.search(re.escape(LEAGUE_BEGIN) + r"\n(.*?)" + re.escape(LEAGUE_END), text, re.S)
    assert block, "README.md has no league-table block"
    return block.group(1)


@pytest.mark.slow      # ~10 s: the lab scenarios rerun (make test's time on 2 CPUs)
def test_readme_league_block_is_what_the_league_writes():
    """The README's table is generated (make league): rerun the shipped paper scenarios and
    compare their rows as printed, to the digit (a smooth, non-chaotic trajectory; independent
    checks agree to ~1e-6). The field cases' stick-slip is chaotic (one run's digits move with
    another CPU's last bits, issue #33), so their rows are ensemble statistics, mean ± 95 %
    half-width over the replicates their scenarios name, rerun and compared within those intervals
    by the slow tests below; here only their controllers, kinds and statuses, and that every metric
    they print carries its interval. field_surface and field_mud_pulse are field_well_b under rig
    sensing (issue #36): its controllers, then the industry ones tuned for the string. The bit–rock
    case's rows (one noiseless run, ~40 s) are rerun by a slow test too; here only its controllers
    and statuses."""
    block = _readme_block()
    lab = [s for s in SHIPPED if s not in FIELD + ("bit_rock_rgd",)]
    res = run_league([ROOT / "scenarios" / f"{s}.yaml" for s in lab], ["examples.pi_antiwindup:PIAntiWindup"])
    old, new = _rows(block), _rows(render_league(res.table))
    assert [r for r in old if r[0] not in FIELD + ("bit_rock_rgd",)] == new
    bit = [r for r in old if r[0] == "bit_rock_rgd"]                  # rerun by the slow test below
    assert [r[1].removesuffix(" ★") for r in bit] == ["adaptive", "lqg", "lqr", "pi_speed", "torque_feedback",
                                                     "open_loop", "PIAntiWindup"]
    assert all(r[-1] == "ok" and " ± " not in "".join(r) for r in bit)
    assert [r[0] for r in old if r[0] in FIELD] == [s for s in FIELD for r in old if r[0] == s]  # in order, whole
    well_b = ["adaptive", "lqg", "lqr", "pi_speed", "torque_feedback"]
    tuned = ["soft_speed", "soft_torque", "z_torque"]
    for scen, names in (("field_well_b", well_b), ("field_surface", well_b + tuned),
                        ("field_mud_pulse", well_b + tuned)):
        field = [r for r in old if r[0] == scen]
        assert [r[1].removesuffix(" ★") for r in field] == [*names, "open_loop", "PIAntiWindup"], scen
        assert all(r[-1] == "ok" for r in field), scen
        assert all(" ± " in c for r in field for c, col in zip(r[3:-1], METRICS) if c != "–"), field
        assert f"**{scen}**: ranked by Jw" in block and sum(r[1].endswith(" ★") for r in field) == 1, scen
    assert block.count("over 10 replicates") == len(FIELD)
    assert re.search(r"BLAS kernels `[^`]+`", block)


def _field_ensemble(tmp: Path, name: str = "field_well_b", **changes) -> dict:
    """A field case's league rows (every controller, the example user controller, its 10
    replicates) with ``changes`` made to its YAML, parsed as printed. A change is a function of the
    value the scenario has (its own or its ``base:``'s), written into the file; a ``base:`` is made
    absolute so that the copy resolves it."""
    from drillctl.league.table import parse_league

    data = yaml.safe_load((ROOT / "scenarios" / f"{name}.yaml").read_text())
    if "base" in data:
        data["base"] = str(ROOT / "scenarios" / data["base"])
    have = load_scenario(ROOT / "scenarios" / f"{name}.yaml").model_dump(mode="json", by_alias=True)
    for key, value in changes.items():
        node, now = data, have
        *path, last = key.split(".")
        for p in path:
            node, now = node.setdefault(p, {}), now[p]
        node[last] = value(now[last])
    path = tmp / f"{name}.yaml"
    path.write_text(yaml.safe_dump(data, sort_keys=False))
    res = run_league([path], ["examples.pi_antiwindup:PIAntiWindup"])
    return parse_league(render_league(res.table))


@pytest.mark.slow
def test_the_readme_field_rows_survive_one_ulp_and_not_a_1_percent_change_of_the_law(tmp_path):
    """What another CPU does to the field case, simulated: the set-point moved by one ulp
    (np.nextafter: every error, every controller's input moves in its last bit, and the chaotic
    runs then go their own way). Its ensemble agrees with the README's field rows within their
    intervals (:func:`ensembles_agree`). A real change, the side friction's μ 1 % higher, does not:
    it moves the settled controllers' start-up and the stick-slip far outside their intervals."""
    from drillctl.league.table import ensembles_agree, parse_league

    readme = {k: v for k, v in parse_league(_readme_block()).items() if k[0] == "field_well_b"}
    ulp = _field_ensemble(tmp_path, omega_d=lambda w: float(np.nextafter(w, np.inf)))
    assert ensembles_agree(readme, ulp, 10) == []
    law = _field_ensemble(tmp_path, **{"plant.side_friction.mu": lambda mu: 1.01 * mu})
    assert len(ensembles_agree(readme, law, 10)) > 0


@pytest.mark.slow
def test_the_readme_bit_rock_rows_are_what_the_league_writes():
    """The bit–rock case (scenarios/bit_rock_rgd.yaml, noiseless, one run) rerun: each printed
    number within one unit of its last printed digit of the README's (one ulp on ω_d moves the
    unrounded numbers by ≤ 9e-5 relative, below that unit; docs/controllers.md)."""
    from drillctl.league.table import _print_unit, parse_league

    readme = {k: v for k, v in parse_league(_readme_block()).items() if k[0] == "bit_rock_rgd"}
    res = run_league([ROOT / "scenarios" / "bit_rock_rgd.yaml"], ["examples.pi_antiwindup:PIAntiWindup"])
    new = parse_league(render_league(res.table))
    assert sorted(readme) == sorted(new) and len(readme) == 7
    for key, cols in readme.items():
        for col, (m0, _) in cols.items():
            m1 = new[key][col][0]
            if np.isnan(m0):
                assert np.isnan(m1), (key, col)
                continue
            assert abs(m1 - m0) <= 2 * (_print_unit(m0, 0.0) + _print_unit(m1, 0.0)), (key, col, m0, m1)


@pytest.mark.slow
@pytest.mark.parametrize("name", ["field_surface", "field_mud_pulse"])
def test_the_readme_rig_sensing_rows_survive_one_ulp(tmp_path, name):
    """The field league under rig sensing (issue #36), rerun with the set-point one ulp higher (what another
    CPU's last bits do): its ensemble agrees with the README's rows within their intervals. That the same
    comparison tells a real change of the law is shown on field_well_b above."""
    from drillctl.league.table import ensembles_agree, parse_league

    readme = {k: v for k, v in parse_league(_readme_block()).items() if k[0] == name}
    assert len(readme) == 10
    ulp = _field_ensemble(tmp_path, name, omega_d=lambda w: float(np.nextafter(w, np.inf)))
    assert ensembles_agree(readme, ulp, 10) == []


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


def _table(values: dict[str, list[float]], status=None) -> pd.DataFrame:
    """A one-scenario league table of two controllers whose every metric is ``values[c]``."""
    rows = []
    for j, (name, v) in enumerate(values.items()):
        row = {"scenario": "s", "controller": name, "kind": name, **{m: v[0] for m in METRICS}}
        row["status"] = (status or ["ok", "ok"])[j]
        rows.append(row)
    return pd.DataFrame(rows)


def test_an_ensemble_row_is_the_mean_with_its_t_interval_and_prints_to_its_second_digit():
    """Three replicates 1, 2, 3 of every metric: mean 2, half-width t_{0.975,2} · 1/√3 = 2.484;
    a replicate that failed makes the row's status its status; printed and parsed back, the
    row gives 2.0 ± 2.5."""
    from scipy.stats import t

    from drillctl.league.table import ensemble_rows, parse_league

    runs = [_table({"a": [x], "b": [10.0]}, ["ok", "ok" if x < 3 else "diverged"]) for x in (1.0, 2.0, 3.0)]
    row = ensemble_rows(runs).set_index("controller")
    half = t.ppf(0.975, 2) / math.sqrt(3)
    assert row.loc["a", "Jw"] == 2.0 and row.loc["a", "Jw_hi"] - 2.0 == pytest.approx(half, rel=1e-12)
    assert row.loc["b", "Jw_hi"] == row.loc["b", "Jw"] == 10.0 and row.loc["b", "status"] == "diverged"
    table = ensemble_rows(runs).assign(rank_by="Jw", u_unit="N m", rank=[1, 2])
    parsed = parse_league(render_league(table))
    assert parsed[("s", "a")]["Jw"] == (2.0, 2.5) and parsed[("s", "b")]["Jw"] == (10.0, 0.0)
    assert "u peak [N m]" in render_league(table)


def test_replicates_differ_only_by_their_seed_and_the_stated_noise():
    from drillctl.league.table import replicate_scenarios

    scn = load_scenario(ROOT / "scenarios" / "field_well_b.yaml")
    reps = replicate_scenarios(scn)
    assert len(reps) == scn.league.replicates == 10
    assert [r.noise.seed for r in reps] == list(range(10))
    assert all(r.noise.variance == scn.league.noise_variance == 1.0 for r in reps)
    strip = lambda s: {k: v for k, v in s.model_dump().items() if k != "noise"}
    assert all(strip(r) == strip(scn) for r in reps)
    lab = load_scenario(ROOT / "scenarios" / "single_friction.yaml")
    assert replicate_scenarios(lab) == [lab] and lab.league.rank_by == "Jx"


def test_two_ensembles_agree_within_their_intervals_and_not_beyond():
    """Printed means 100 ± 2 and 102.5 ± 2 over 10 replicates: the difference 2.5 is inside
    k √(2² + 2²) + the printed rounding, 2.73 (one cell: k = t_0.975,18 / t_0.975,9 = 0.93); 103
    and 110 are not."""
    from drillctl.league.table import ensembles_agree

    old = {("s", "a"): {"Jw": (100.0, 2.0)}}
    assert ensembles_agree(old, {("s", "a"): {"Jw": (102.5, 2.0)}}, 10) == []
    assert len(ensembles_agree(old, {("s", "a"): {"Jw": (103.0, 2.0)}}, 10)) == 1
    assert len(ensembles_agree(old, {("s", "a"): {"Jw": (110.0, 2.0)}}, 10)) == 1
    assert len(ensembles_agree(old, {("s", "b"): {"Jw": (100.0, 2.0)}}, 10)) == 2        # rows differ


def test_the_mud_pulse_case_parses_back_into_the_league_with_its_sensors():
    """The league rebuilds each scenario from its dump (the missing built-ins added, a seed per
    replicate). field_mud_pulse reads the bit's speed in mud-pulse words, which refuse a resolution
    beside them, and the full dump spells out the default resolution: the league refused the case
    (issue #36). Each replicate keeps the scenario's sensors, telemetry included, and its controllers;
    its bit-torque noise and its sensors' noise have seed r."""
    from drillctl.league.table import league_scenario, replicate_scenarios

    scn = load_scenario(ROOT / "scenarios" / "field_mud_pulse.yaml")
    entry = league_scenario(scn)
    assert [c.name for c in entry.controllers] == [c.name for c in scn.controllers] + ["open_loop"]
    reps = replicate_scenarios(entry)
    assert len(reps) == 10
    assert all(r.sensors == scn.sensors.model_copy(update={"seed": k}) for k, r in enumerate(reps))
    assert [r.noise.seed for r in reps] == list(range(10))
