"""Scenario files: schema validation, error messages, overrides, and what they build."""
from __future__ import annotations

import re
from pathlib import Path

import numpy as np
import pytest
import yaml

from drillctl.plant.friction import FrictionLaw
from drillctl.scenario import ScenarioError, apply_overrides, json_schema, load_scenario, parse_scenario
from drillctl.scenario.yamlfile import load_yaml_text
from drillctl.sim.simulate import NoiseSpec

SCENARIOS = Path(__file__).resolve().parents[2] / "scenarios"
SHIPPED = ["single_friction", "friction_noise_g1", "friction_noise_g200", "step_friction", "two_frictions"]


def base() -> dict:
    return yaml.safe_load((SCENARIOS / "single_friction.yaml").read_text())


@pytest.mark.parametrize("name", SHIPPED)
def test_shipped_scenarios_validate(name):
    scn = load_scenario(SCENARIOS / f"{name}.yaml")
    assert scn.name == name
    problem = scn.to_problem()
    assert problem.n_samples * problem.Ts == pytest.approx(scn.duration)
    assert {c.name for c in scn.build_controllers()} >= {"adaptive", "lqg"}


def test_paper_tables_in_scenarios():
    """The friction parameters are SPEC §6's Tables 2-4 and Table 3's two stages share T_F(ω_d)."""
    laws = load_scenario(SCENARIOS / "step_friction.yaml").to_problem().frictions[0].laws
    assert laws[0] == FrictionLaw(200.0, 210.0, 0.05, 0.001, 1e-4)
    assert laws[1] == FrictionLaw(45.0, 310.5518, 0.05, 0.001, 1e-4)
    assert laws[0].torque(10.0) == pytest.approx(laws[1].torque(10.0), rel=1e-6)
    two = load_scenario(SCENARIOS / "two_frictions.yaml").to_problem()
    assert [f.body for f in two.frictions] == [3, 2]
    assert two.frictions[1].laws[0] == FrictionLaw(100.0, 160.0, 0.05, 0.001, 1e-4)


def test_default_plant_is_table1_and_Q_is_46():
    scn = parse_scenario({k: v for k, v in base().items() if k != "plant"})
    p = scn.to_problem().plant
    assert p.inertias == (5.56e-2, 0.1, 0.1, 1.2114) and p.stiffness == (200.0,) * 3
    assert (p.R_DC, p.L, p.K_e, p.u_max) == (0.472, 7.85e-3, 4.9, 200.0)
    np.testing.assert_array_equal(np.diag(scn.Q()), [1.0] * 8 + [0.0])


@pytest.mark.parametrize("mutate, where, what", [
    (lambda d: d.update(colour="red"), "colour", "unknown key"),
    (lambda d: d["plant"].update(inertia=[1]), "plant.inertia", "unknown key"),
    (lambda d: d.update(duration="long"), "duration", "valid number"),
    (lambda d: d.update(Ts=-1), "Ts", "greater than 0"),
    (lambda d: d["controllers"][0].update(n=0), "controllers.0.n", "greater than or equal to 1"),
    (lambda d: d["controllers"][0].update(kind="pid"), "controllers.0.kind",
     "unknown kind 'pid'; the kinds: adaptive, lqg, lqr, open_loop, pi_speed, torque_feedback, python"),
    (lambda d: d["controllers"][0].update(kind="adaptiv"), "controllers.0.kind",
     "unknown kind 'adaptiv' (did you mean 'adaptive'?); the kinds: adaptive, lqg,"),
    (lambda d: d.update(sensors={"measured": "surfce"}), "sensors.measured",
     "'surfce' is not a named set (did you mean 'surface'?): give full, surface or surface_downhole, or a list of "
     "signals"),
    (lambda d: d["friction"][0]["stages"][0].update(kind="sinusiod"), "friction.0.stages.0.kind",
     "unknown kind 'sinusiod' (did you mean 'sinusoid'?); the kinds: stribeck, sinusoid"),
    (lambda d: d["friction"][0]["stages"][0].update(kind="Stribeck"), "friction.0.stages.0.kind",
     "unknown kind 'Stribeck' (did you mean 'stribeck'?)"),
    (lambda d: d["friction"][0]["stages"][0].update(T_b=1.0), "friction.0.stages.0.T_b",
     "unknown key (did you mean 'T_B'?)"),
    (lambda d: d["controllers"][1].update(reading="maybe"), "controllers.1.reading", "printed"),
    (lambda d: d["friction"][0].update(body=7), "friction.0.body", "not in the chain"),
    (lambda d: d["noise"].update(distribution="cauchy"), "noise.distribution", "uniform"),
    (lambda d: d.update(duration=8.0001), "duration", "whole number of samples"),
    (lambda d: d["controllers"][0].update(N_min=2), "controllers.0.N_min", "N_min"),
    (lambda d: d["cost"].update(Q_diag=[1, 2]), "cost.Q_diag", "2n+1"),
    (lambda d: d["friction"][0]["stages"].append({**d["friction"][0]["stages"][0], "t_start": 0.0}),
     "friction.0.stages.1.t_start", "increase strictly"),
])
def test_bad_scenarios_name_the_key(mutate, where, what):
    data = base()
    mutate(data)
    with pytest.raises(ScenarioError) as err:
        parse_scenario(data, "bad.yaml")
    msg = str(err.value)
    assert msg.startswith("bad.yaml: invalid scenario")
    assert f"  {where}: " in msg and what in msg, msg
    assert "list[str]" not in msg and "Input tag" not in msg, msg


def test_a_friction_on_the_bit_follows_the_design_models_bodies(tmp_path):
    """``body: bit`` is the last body of the chain the controllers model (issue #40): the field
    case with 5 design elements puts its friction on body 5 (before: "friction body 10 is not in
    the chain of 6 bodies"); the shipped file resolves to the scenario it was with body: 10, so
    its runs (and their hash) are unchanged; on the lumped chain of Table 1 the bit is body 3."""
    field = SCENARIOS / "field_well_b.yaml"
    five = load_scenario(field, ["plant.model_elements=5"])
    assert five.friction[0].body == 5 and five.plant.n_bodies == 6
    old = tmp_path / "field_well_b.yaml"
    old.write_text(re.sub(r"(?m)^  - body: bit\b", "  - body: 10", field.read_text()))
    assert "body: 10" in old.read_text()
    assert load_scenario(field).to_yaml() == load_scenario(old).to_yaml()
    data = base()
    data["friction"][0]["body"] = "bit"
    assert parse_scenario(data).friction[0].body == 3
    data["friction"][0]["body"] = "bt"
    with pytest.raises(ScenarioError, match=r"friction.0.body: 'bt' is not a body \(did you mean 'bit'\?\)"):
        parse_scenario(data, "bad.yaml")


def test_overrides_by_index_and_name():
    data = apply_overrides(base(), ["controllers.adaptive.n=2", "controllers.1.W=3.0", "noise.variance=1e2",
                                    "friction.0.stages.0.T_B=180", "controllers.adaptive.rho_max=.inf"])
    scn = parse_scenario(data)
    assert scn.controllers[0].n == 2 and scn.controllers[1].W == 3.0
    assert scn.noise.variance == 100.0 and scn.friction[0].stages[0].T_B == 180.0
    assert scn.controllers[0].rho_max == np.inf
    assert base()["controllers"][0]["n"] == 3            # the input is not modified


@pytest.mark.parametrize("item, what", [
    ("controllers.pid.n=2", "no list item 'pid'"),
    ("controllers.5.n=2", "no list item '5'"),
    ("duration.x=1", "is a float"),
    ("noise", "expected path.to.key=value"),
    ("a..b=1", "empty key"),
])
def test_bad_overrides(item, what):
    with pytest.raises(ScenarioError) as err:
        apply_overrides(base(), [item], "f.yaml")
    assert what in str(err.value)


def test_override_is_validated(tmp_path):
    path = tmp_path / "s.yaml"
    path.write_text(yaml.safe_dump(base()))
    with pytest.raises(ScenarioError, match=r"controllers\.0\.N: Input should be a valid integer"):
        load_scenario(path, ["controllers.adaptive.N=many"])


def test_yaml_errors(tmp_path):
    bad = tmp_path / "broken.yaml"
    bad.write_text("name: x\nduration: [1,\n")
    with pytest.raises(ScenarioError, match=r"broken.yaml: not valid YAML \(line"):
        load_scenario(bad)
    lst = tmp_path / "list.yaml"
    lst.write_text("- 1\n- 2\n")
    with pytest.raises(ScenarioError, match="must be a mapping"):
        load_scenario(lst)
    with pytest.raises(ScenarioError, match="cannot read"):
        load_scenario(tmp_path / "missing.yaml")


def test_resolved_yaml_round_trips():
    scn = load_scenario(SCENARIOS / "step_friction.yaml")
    again = parse_scenario(yaml.safe_load(scn.to_yaml()))
    assert again == scn


def test_schema_is_json_schema():
    import json
    s = json.loads(json_schema())
    assert s["additionalProperties"] is False
    assert {"duration", "friction", "controllers"} <= set(s["required"])


def _stage(data: dict) -> dict:
    return data["friction"][0]["stages"][0]


def test_a_pure_coulomb_law_is_not_warned_about():
    # T_B = T_C: no Stribeck drop on purpose (a pure Coulomb law plus viscous friction), not a
    # static torque below the Coulomb one
    data = base()
    _stage(data).update(T_C=60.0, T_B=60.0)
    assert parse_scenario(data).warnings() == []
    _stage(data).update(T_B=59.5)                        # just below: the warning, naming the stage
    warned = parse_scenario(data).warnings()
    assert len(warned) == 1 and warned[0].startswith("friction.0.stages.0: T_B = 59.5 < T_C = 60 N m"), warned


def test_the_seed_bound_is_the_largest_64_bit_signed_integer():
    # seeds are stored as int64 (HDF5 attributes, CSV columns): the largest is accepted, one
    # more is refused, naming the key
    largest = int(np.iinfo(np.int64).max)
    data = base()
    data["noise"]["seed"] = largest
    assert parse_scenario(data).noise.seed == largest
    data["noise"]["seed"] = largest + 1
    with pytest.raises(ScenarioError) as err:
        parse_scenario(data, "bad.yaml")
    assert "  noise.seed: " in str(err.value) and "less than or equal to" in str(err.value), str(err.value)


def test_the_noise_of_the_file_is_the_noise_of_the_problem():
    data = base()
    data["noise"] = {"variance": 200.0, "distribution": "gaussian", "seed": 12345}
    assert parse_scenario(data).to_problem().noise == NoiseSpec(200.0, "gaussian", 12345)


@pytest.mark.parametrize("text", ["010", "-010", "+010", "-00"])
def test_a_signed_number_with_a_leading_zero_is_refused_with_its_key_path(tmp_path, text):
    # -010 and +010 are as ambiguous as 010 (octal in YAML 1.1): refused, not read as ±10
    data = base()
    data["noise"]["seed"] = 0
    body = yaml.safe_dump(data, sort_keys=False).replace("seed: 0\n", f"seed: {text}\n")
    assert f"seed: {text}\n" in body
    bad = tmp_path / "zero.yaml"
    bad.write_text(body)
    with pytest.raises(ScenarioError) as err:
        load_scenario(bad)
    msg = str(err.value)
    lineno = body.splitlines().index(f"  seed: {text}") + 1
    assert f"zero.yaml: not valid YAML (line {lineno}, column 9): noise.seed: {text!r}: " in msg, msg
    assert "leading zero" in msg
    with pytest.raises(ScenarioError, match=rf"line 3, column 14\): a\.b\.1\.c: '{re.escape(text)}': .*leading zero"):
        load_yaml_text(f"x: 1\na:\n  b: [1, {{c: {text}}}]\n")


@pytest.mark.parametrize("text, value", [("-10", -10), ("+10", 10), ("0", 0), ("-0", 0), ("0.5", 0.5),
                                         ("-0.5", -0.5), ("0o10", 8), ("0x10", 16)])
def test_numbers_without_a_leading_zero_are_read(text, value):
    got = load_yaml_text(f"a:\n  b: [1, {text}]\n")
    assert got == {"a": {"b": [1, value]}} and type(got["a"]["b"][1]) is type(value)


def test_override_edges_are_read_as_written():
    """``--set`` splits at the first '=' (the value keeps the rest); a list index equal to the
    list's length (2 controllers: index 2) is no item; ``--add-controller`` keeps a given name and
    names a bare kind after itself; ``controllers.lqg.W`` and ``controllers.1.W`` are one field."""
    from drillctl.scenario.overrides import canonical_path, parse_controller_entry, parse_override

    assert parse_override("controllers.adaptive.name=a=b") == ("controllers.adaptive.name", "a=b")
    assert len(base()["controllers"]) == 2
    with pytest.raises(ScenarioError, match="no list item '2'"):
        apply_overrides(base(), ["controllers.2.n=2"], "f.yaml")
    assert parse_controller_entry("{kind: pi_speed, name: pi}") == {"kind": "pi_speed", "name": "pi"}
    assert parse_controller_entry("pi_speed") == {"kind": "pi_speed", "name": "pi_speed"}
    assert base()["controllers"][1]["name"] == "lqg"
    assert canonical_path(base(), "controllers.lqg.W") == canonical_path(base(), "controllers.1.W") == "controllers.1.W"


def test_a_duplicate_key_names_the_line_of_its_first_use():
    """Lines counted from 1, as an editor shows them: 'a' first on line 1, again on line 3."""
    with pytest.raises(ScenarioError, match=r"line 3, column 1\): a: duplicate key 'a' \(first on line 1\)"):
        load_yaml_text("a: 1\nb: 2\na: 3\n", "x.yaml")


@pytest.mark.parametrize("c_v, advice", [(10.0, "use substeps >= 11"), (1000.0, "it would take 1074 substeps, above "
                                                                               "the most (1000)")])
def test_the_sub_step_advice_is_one_the_schema_takes(c_v, advice):
    """The contraction bound h·(c_v|T_B − T_C| + f_T)/I ≤ 0.5 on the bit (I = 1.2114 kg m², Table 2's
    T_B − T_C = 130 N m, Ts = 5 ms) needs ceil(Ts·slope/(0.5 I)) sub-steps: 11 at c_v = 10, 1074 at
    c_v = 1000, which integrator.substeps (at most 1000) cannot take: then none is offered."""
    path = str(SCENARIOS / "single_friction.yaml")
    with pytest.raises(ScenarioError, match=re.escape(advice)):
        load_scenario(path, [f"friction.0.stages.0.c_v={c_v}"])
    if c_v == 10.0:
        load_scenario(path, [f"friction.0.stages.0.c_v={c_v}", "integrator.substeps=11"])
