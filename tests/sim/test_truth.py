"""What a run integrates (drillctl.sim.truth): the truth of each plant kind, read off the
problem's own parts (its plant, refinement, string or bit), no run needed."""
from __future__ import annotations

from pathlib import Path

import numpy as np

from drillctl.scenario import load_scenario
from drillctl.sim.truth import BitRockDrilling, Field, Lumped, Refined, truth_of

SCENARIOS = Path(__file__).resolve().parents[2] / "scenarios"


def problem_of(name: str, *extra: str):
    return load_scenario(SCENARIOS / f"{name}.yaml", list(extra)).to_problem()


def test_the_lumped_chain_is_integrated_as_it_is_and_compiled():
    p = problem_of("single_friction")
    t = truth_of(p)
    assert type(t) is Lumped
    assert t.plant is p.plant and t.frictions == p.frictions and t.Q is p.Q and t.measure is None
    assert t.compiled and not t.records_bit


def test_a_refined_problem_integrates_its_refined_chain_measured_at_the_model_bodies():
    p = problem_of("single_friction", "plant.kind=refined_chain", "plant.elements=3")
    r, t = p.refined, truth_of(p)
    assert type(t) is Refined
    assert t.plant is r.plant and t.Q is r.Q
    np.testing.assert_array_equal(t.measure, r.measure)
    assert [fr.body for fr in t.frictions] == [r.node_of_body[fr.body] for fr in p.frictions]
    assert t.compiled and not t.records_bit


def test_the_field_string_is_measured_at_its_nodes_and_not_compiled():
    p = problem_of("field_surface")
    t = truth_of(p)
    assert type(t) is Field and t.string is p.distributed
    np.testing.assert_array_equal(t.measure, p.distributed.measure_index())
    assert all(fr.body == p.distributed.string.cells for fr in t.frictions)
    assert not t.compiled and not t.records_bit


def test_the_bit_rock_law_records_the_bit_and_is_not_compiled():
    p = problem_of("bit_rock_rgd")
    t = truth_of(p)
    assert type(t) is BitRockDrilling and t.bit is p.bit_rock and t.measure is None
    assert not t.compiled and t.records_bit
