"""What a run integrates (drillctl/sim/truth.py), one class per plant kind, on the shipped
scenarios: the lumped chain itself; the refined chain of Section 4.7 with the bit's friction on
its last node; the field string with the friction on its bit cell and the model measured at its
nodes; the bit–rock law with its own integrator. Only the lumped and refined chains run on the
compiled loop, only the bit–rock plant records the bit."""
from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from drillctl.plant.bitrock_step import BitRockIntegrator
from drillctl.plant.distributed import FieldIntegrator
from drillctl.plant.integrator import HybridIntegrator
from drillctl.scenario import load_scenario
from drillctl.sim.simulate import ClosedLoop
from drillctl.sim.truth import BitRockDrilling, Field, Lumped, Refined

SCENARIOS = Path(__file__).resolve().parents[2] / "scenarios"


def _problem(name: str, *changes: str):
    return load_scenario(str(SCENARIOS / name), ["duration=0.05", *changes]).to_problem()


def test_a_lumped_problem_integrates_its_own_chain():
    pb = _problem("single_friction.yaml")
    t = pb.truth
    assert type(t) is Lumped and t.plant is pb.plant and t.frictions == pb.frictions and t.measure is None
    assert t.compiled and not t.records_bit and t is pb.truth            # built once
    assert isinstance(ClosedLoop(pb)._integ, HybridIntegrator)


def test_a_refined_problem_puts_the_bits_friction_on_the_last_node():
    pb = _problem("single_friction.yaml", "plant.kind=refined_chain", "plant.elements=4")
    t = pb.truth
    assert type(t) is Refined and t.plant.n_bodies == 13 and pb.plant.n_bodies == 4    # 3 segments × 4 + the bit
    assert [fr.body for fr in t.frictions] == [12] and t.frictions[0].laws == pb.frictions[0].laws
    assert t.Q is pb.refined.Q and t.Q.shape == (2 * 13 + 1,) * 2
    assert t.measure.size == pb.plant.n_states and t.compiled


def test_a_field_problem_integrates_the_string_and_measures_the_model_at_its_nodes():
    pb = _problem("field_well_b.yaml", "controllers=[{kind: lqr}]")
    t = pb.truth
    cells = pb.distributed.string.cells
    assert type(t) is Field and [fr.body for fr in t.frictions] == [cells]
    np.testing.assert_array_equal(t.measure, pb.distributed.measure_index())
    assert not t.compiled and not t.records_bit
    assert isinstance(ClosedLoop(pb)._integ, FieldIntegrator)


def test_a_bit_rock_problem_drills_with_its_own_integrator_and_records_the_bit():
    pb = _problem("bit_rock_rgd.yaml")
    t = pb.truth
    assert type(t) is BitRockDrilling and t.bit is pb.bit_rock and t.plant is pb.plant
    assert not t.compiled and t.records_bit
    assert isinstance(ClosedLoop(pb)._integ, BitRockIntegrator)


@pytest.mark.parametrize("name", ["field_well_b.yaml", "bit_rock_rgd.yaml"])
def test_a_plant_the_compiled_loop_cannot_integrate_runs_on_the_python_loop(name):
    from drillctl.controllers import FiniteHorizonLQR
    from drillctl.sim.fastloop import compiled_law_of
    from drillctl.sim.simulate import design_for

    pb = _problem(name, "controllers=[{kind: lqr}]")
    c = FiniteHorizonLQR("lqr")
    c.reset(design_for(pb))
    assert compiled_law_of(pb, c) is None
    lumped = _problem("single_friction.yaml")
    c.reset(design_for(lumped))
    assert compiled_law_of(lumped, c) is c._law
