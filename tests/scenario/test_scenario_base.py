"""Scenarios that build on each other (``base:``), and the messages of the scenario files' edges:
did-you-mean on an unknown key, a scenario given to ``drillctl sweep``, the N_min check with N."""
from __future__ import annotations

import copy
from pathlib import Path

import pytest
import yaml
from typer.testing import CliRunner

from drillctl.cli import app
from drillctl.scenario import ScenarioError, load_scenario, parse_scenario
from drillctl.scenario.inherit import merge_scenario
from drillctl.sweep import load_study

ROOT = Path(__file__).resolve().parents[2]
SCENARIOS = ROOT / "scenarios"
runner = CliRunner()


def _write(path: Path, data: dict) -> Path:
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(yaml.safe_dump(data, sort_keys=False))
    return path


def _full(name: str) -> dict:
    return yaml.safe_load((SCENARIOS / name).read_text())


def test_a_variation_is_its_base_with_its_keys_merged_over_it(tmp_path):
    """Mappings merged (child wins), controllers merged by name (the keys given change, new names
    appended), other lists replaced, paper and description not inherited, base: gone from the
    resolved scenario."""
    _write(tmp_path / "base" / "b.yaml", _full("single_friction.yaml"))
    child = _write(tmp_path / "child.yaml", {
        "base": "base/b.yaml", "name": "child", "noise": {"variance": 4.0},
        "friction": [{"body": 2, "stages": [{"kind": "sinusoid", "amplitude": 1.0, "frequency": 2.0}]}],
        "controllers": [{"name": "adaptive", "n": 2}, {"name": "lqg", "kind": "lqr"}, {"kind": "pi_speed"}]})
    scn = load_scenario(child)
    want = _full("single_friction.yaml")
    want.update(name="child", paper={}, description="", friction=[{"body": 2, "stages": [
        {"kind": "sinusoid", "amplitude": 1.0, "frequency": 2.0}]}])
    want["noise"]["variance"] = 4.0
    want["controllers"] = [{**want["controllers"][0], "n": 2}, {"name": "lqg", "kind": "lqr"}, {"kind": "pi_speed"}]
    assert scn.to_yaml() == parse_scenario(want).to_yaml()
    assert "base" not in yaml.safe_load(scn.to_yaml())



BASE = {"name": "b", "duration": 9.0, "paper": {"adaptive": {"Jx": 1.0}},
        "noise": {"variance": 0.0, "law": {"kind": "uniform", "seed": 4}},
        "friction": [{"body": 3}, {"body": 2}],
        "controllers": [{"name": "first", "kind": "lqr", "horizon": 1.0, "cond_max": 2.0},
                        {"name": "second", "kind": "lqg", "V": 1.0},
                        {"kind": "adaptive", "n": 3}]}


def test_controllers_are_merged_by_name_whatever_their_order():
    """The child lists its controllers in another order than the base: each entry updates the
    base's entry of its name (``kind`` when it has none), a new name is appended, the base's
    order is kept; mappings merge key by key, other lists are replaced, paper is not inherited."""
    base = copy.deepcopy(BASE)
    child = {"base": "b.yaml", "name": "c", "noise": {"law": {"seed": 5}}, "friction": [{"body": 1}],
             "controllers": [{"kind": "adaptive", "N": 100}, {"name": "second", "V": 2.0},
                             {"name": "new", "kind": "pi"}, {"name": "first", "horizon": 3.0}]}
    assert merge_scenario(base, child) == {
        "name": "c", "duration": 9.0, "noise": {"variance": 0.0, "law": {"kind": "uniform", "seed": 5}},
        "friction": [{"body": 1}],
        "controllers": [{"name": "first", "kind": "lqr", "horizon": 3.0, "cond_max": 2.0},
                        {"name": "second", "kind": "lqg", "V": 2.0},
                        {"kind": "adaptive", "n": 3, "N": 100},
                        {"name": "new", "kind": "pi"}]}
    assert base == BASE                                                 # the base is not changed
    # an entry of another kind replaces the base's entry of its name: lqr's keys would not fit an lqg
    out = merge_scenario(base, {"name": "c", "controllers": [{"name": "first", "kind": "lqg", "V": 1.5}]})
    assert out["controllers"][0] == {"name": "first", "kind": "lqg", "V": 1.5} and out["controllers"][1:] == \
        BASE["controllers"][1:]

def test_the_shipped_variations_resolve_to_the_scenarios_they_were_written_out_as():
    """friction_noise_g1/g200 and guard_cond/guard_rho are written with base:; their resolved YAML
    (what traces.h5 stores and the reproduce pipeline vouches by) is that of the full files."""
    single, two = _full("single_friction.yaml"), _full("two_frictions.yaml")
    for name, base, changes in [
            ("friction_noise_g1", single, {"noise": {"variance": 1.0, "distribution": "uniform", "seed": 20190202},
                                           "paper": {"adaptive": {"Jx": 91.3}}}),
            ("friction_noise_g200", single, {"noise": {"variance": 200.0, "distribution": "uniform",
                                                       "seed": 20190202}, "paper": {"adaptive": {"Jx": 101.3}}}),
            ("guard_cond", single, {"paper": {}}),
            ("guard_rho", two, {"paper": {}})]:
        raw = _full(f"{name}.yaml")
        assert "base" in raw, name
        full = {**base, **{k: v for k, v in raw.items() if k not in ("base", "controllers")}, **changes}
        if name.startswith("guard"):
            full["controllers"] = [{**base["controllers"][0], "cond_max": 1.0e8, "rho_max": 1.0},
                                   base["controllers"][1]]
        assert load_scenario(SCENARIOS / f"{name}.yaml").to_yaml() == parse_scenario(full).to_yaml(), name


def test_base_is_relative_to_the_file_and_chains(tmp_path):
    _write(tmp_path / "a" / "one.yaml", _full("single_friction.yaml"))
    _write(tmp_path / "a" / "two.yaml", {"base": "one.yaml", "name": "two", "duration": 2.0})
    three = _write(tmp_path / "b" / "three.yaml", {"base": "../a/two.yaml", "name": "three", "Ts": 0.01})
    scn = load_scenario(three)
    assert (scn.name, scn.duration, scn.Ts, scn.paper) == ("three", 2.0, 0.01, {})


def test_a_cycle_is_refused_naming_the_chain(tmp_path):
    _write(tmp_path / "a.yaml", {"base": "b.yaml", "name": "a"})
    _write(tmp_path / "b.yaml", {"base": "a.yaml", "name": "b"})
    res = runner.invoke(app, ["validate", str(tmp_path / "a.yaml")])
    assert res.exit_code == 2, res.output
    assert "base: a cycle:" in res.output and "a.yaml -> " in res.output and "b.yaml -> " in res.output


def _chain(tmp_path: Path, n: int) -> Path:
    """f0.yaml -> f1.yaml -> ... -> f{n-1}.yaml, the last a full scenario: n files in all."""
    for i in range(n - 1):
        (tmp_path / f"f{i}.yaml").write_text(f"base: f{i + 1}.yaml\nname: f{i}\n")
    _write(tmp_path / f"f{n - 1}.yaml", _full("single_friction.yaml"))
    return tmp_path / "f0.yaml"


def test_a_chain_of_1200_bases_is_refused_in_one_line_naming_the_first_file(tmp_path):
    """It blamed a valid file with a 16 kB message (every file's name added; issue #39)."""
    from drillctl.scenario.inherit import MAX_BASE_CHAIN

    res = runner.invoke(app, ["validate", str(_chain(tmp_path, 1200))])
    assert res.exit_code == 2, res.output[:2000]
    first = str((tmp_path / "f0.yaml").resolve())
    assert res.output.startswith(f"{first}: base: a chain of more than {MAX_BASE_CHAIN} files ({first} -> "), \
        res.output[:2000]
    assert f"f{MAX_BASE_CHAIN}.yaml); write a shorter one" in res.output                # the first one too many
    assert len(res.output) < 800 and res.output.count("\n") <= 2, res.output[:2000]


def test_a_chain_of_as_many_bases_as_allowed_is_read(tmp_path):
    from drillctl.scenario.inherit import MAX_BASE_CHAIN

    assert load_scenario(_chain(tmp_path, MAX_BASE_CHAIN)).name == "f0"
    (tmp_path / "more").mkdir()
    res = runner.invoke(app, ["validate", str(_chain(tmp_path / "more", MAX_BASE_CHAIN + 1))])
    assert res.exit_code == 2 and f"more than {MAX_BASE_CHAIN} files" in res.output, res.output


@pytest.mark.parametrize("data, what", [
    ({"base": "nowhere.yaml", "name": "x"}, "base: "),
    ({"base": 3, "name": "x"}, "base: expected the path of a scenario file"),
    ({"base": "s.yaml"}, "name: a scenario with base: needs its own name"),
    ({"base": "sweep.yaml", "name": "x"}, "is a study file (kind: sweep); a base must be a scenario"),
])
def test_a_bad_base_exits_2_naming_the_key(tmp_path, data, what):
    _write(tmp_path / "s.yaml", _full("single_friction.yaml"))
    _write(tmp_path / "sweep.yaml", {"kind": "sweep", "base": "s.yaml"})
    res = runner.invoke(app, ["validate", str(_write(tmp_path / "c.yaml", data))])
    assert res.exit_code == 2 and what in res.output, res.output


def test_a_sweep_resolves_its_base_scenarios_own_base(tmp_path):
    _write(tmp_path / "s.yaml", _full("single_friction.yaml"))
    _write(tmp_path / "v.yaml", {"base": "s.yaml", "name": "v", "duration": 1.0})
    sweep = _write(tmp_path / "sw.yaml", {"kind": "sweep", "base": "v.yaml",
                                          "grid": [{"name": "g", "path": "noise.variance", "values": [0.0, 1.0]}]})
    study = load_study(sweep)
    assert study.base.duration == 1.0 and "base" not in study.base_data


@pytest.mark.parametrize("args, what", [
    (["validate", "{s}", "--set", "noise.varience=3"], "noise.varience: unknown key (did you mean 'variance'?)"),
    (["validate", "{bad}"], "controllers.0.N_mn: unknown key (did you mean 'N_min'?)"),
    (["validate", "{sweep}"], "grid.0.pathh: unknown key (did you mean 'path'?)"),
    (["validate", "{axis}"], "unknown key noise.varience) (did you mean 'variance'?)"),
    (["run", "{s}", "--set", "plant.inertia=[1, 2]"], "plant.inertia: unknown key (did you mean 'inertias'?)"),
])
def test_an_unknown_key_names_the_closest_one(tmp_path, args, what):
    s = _write(tmp_path / "s.yaml", _full("single_friction.yaml"))
    bad = _full("single_friction.yaml")
    bad["controllers"][0]["N_mn"] = 40
    paths = {"s": s, "bad": _write(tmp_path / "bad.yaml", bad),
             "sweep": _write(tmp_path / "sweep.yaml", {"kind": "sweep", "base": "s.yaml",
                                                       "grid": [{"name": "g", "pathh": "x", "values": [1]}]}),
             "axis": _write(tmp_path / "axis.yaml", {"kind": "sweep", "base": "s.yaml", "grid": [
                 {"name": "g", "path": "noise.varience", "values": [1.0]}]})}
    res = runner.invoke(app, [a.format(**paths) for a in args])
    assert res.exit_code == 2 and what in res.output, res.output


def test_sweep_of_a_scenario_file_says_use_run():
    for name in ("step_friction", "friction_noise_g200"):       # a full scenario and one with base:
        res = runner.invoke(app, ["sweep", str(SCENARIOS / f"{name}.yaml"), "--dry-run"])
        assert res.exit_code == 2, res.output
        assert "a scenario file" in res.output and f"drillctl run {SCENARIOS / name}.yaml" in res.output
        assert "discriminator" not in res.output
    res = runner.invoke(app, ["run", str(SCENARIOS / "sweeps" / "fig06_noise.yaml")])
    assert res.exit_code == 2 and "use drillctl sweep" not in res.output and "drillctl sweep" in res.output


def test_the_window_check_prints_n_and_N():
    with pytest.raises(ScenarioError, match=r"N_min = 300 must satisfy n < N_min <= N \(n = 3, N = 220\)"):
        load_scenario(SCENARIOS / "single_friction.yaml", ["controllers.adaptive.N_min=300"])
