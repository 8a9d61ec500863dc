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
from drillctl.sim.simulate import ClosedLoop, design_for
from drillctl.sim.truth import BitRockDrilling, Field, Lumped, Refined

SCENARIOS = Path(__file__).resolve().parents[2] / "scenarios"


def _problem(name: str, *changes: str):
    return load_scenario(str(SCENARIOS / name), ["duration=0.05", *changes]).to_problem()


def test_a_lumped_problem_integrates_its_own_chain():
    pb = _problem("single_friction.yaml")
    t, (plant, frictions, Q, measure) = pb.truth, pb.integrated
    assert type(t) is Lumped and plant is pb.plant and frictions == pb.frictions and Q is pb.Q and measure is None
    assert t.compiled and not t.records_bit and t.string is None
    assert pb.integrated is pb.integrated                                 # built once
    assert isinstance(ClosedLoop(pb)._integ, HybridIntegrator)


def test_a_refined_problem_puts_the_bits_friction_on_the_last_node():
    pb = _problem("single_friction.yaml", "plant.kind=refined_chain", "plant.elements=4")
    t, (plant, frictions, Q, measure) = pb.truth, pb.integrated
    assert type(t) is Refined and plant.n_bodies == 13 and pb.plant.n_bodies == 4    # 3 segments × 4 + the bit
    assert [fr.body for fr in frictions] == [12] and frictions[0].laws == pb.frictions[0].laws
    assert Q.shape == (2 * 13 + 1,) * 2 and Q[0, 0] == pb.Q[0, 0] and t.elements == 4
    assert measure.size == pb.plant.n_states and t.compiled


def test_a_field_problem_integrates_the_string_and_measures_the_model_at_its_nodes():
    pb = _problem("field_well_b.yaml", "controllers=[{kind: lqr}]")
    t, (plant, frictions, Q, measure) = pb.truth, pb.integrated
    cells = t.string.string.cells
    assert type(t) is Field and [fr.body for fr in frictions] == [cells] and Q is pb.Q
    np.testing.assert_array_equal(measure, t.string.measure_index())
    assert plant.n_bodies == t.string.string.n_nodes and not t.compiled and not t.records_bit
    assert design_for(pb).field is t.string
    assert isinstance(ClosedLoop(pb)._integ, FieldIntegrator)


def test_a_bit_rock_problem_drills_with_its_own_integrator_and_records_the_bit():
    pb = _problem("bit_rock_rgd.yaml")
    t = pb.truth
    assert type(t) is BitRockDrilling and pb.integrated.plant is pb.plant and pb.integrated.measure is None
    assert t.bit_of(pb) is pb.frictions[0].laws[0] and not t.compiled and t.records_bit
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


def test_a_changed_problem_keeps_a_truth_that_agrees_with_it():
    """The truth holds only what its kind adds (here the refinement), so a problem changed by
    dataclasses.replace integrates its new frictions, on the refined chain's node of their body."""
    import dataclasses

    from drillctl.plant import FrictionLaw, FrictionSchedule

    pb = _problem("single_friction.yaml", "plant.kind=refined_chain", "plant.elements=4")
    law = FrictionLaw(T_C=10.0, T_B=20.0, c_v=0.01, f_T=0.0, phi_c=1e-4)
    changed = dataclasses.replace(pb, frictions=(FrictionSchedule.constant(3, law),))
    assert changed.truth is pb.truth
    assert changed.integrated.frictions[0].laws == (law,) and changed.integrated.frictions[0].body == 12
    assert pb.integrated.frictions[0].laws != (law,)


def test_a_changed_q_or_bit_reaches_what_is_integrated():
    """The refined chain is built from the problem's own plant and Q, and the drilling bit is the
    problem's own friction law: dataclasses.replace of either reaches the integration."""
    import dataclasses

    from drillctl.plant.bitrock import Hook

    pb = _problem("single_friction.yaml", "plant.kind=refined_chain", "plant.elements=3")
    heavier = dataclasses.replace(pb, Q=10.0 * pb.Q)
    np.testing.assert_allclose(heavier.integrated.Q, 10.0 * pb.integrated.Q, rtol=1e-15)
    br = _problem("bit_rock_rgd.yaml")
    bit = dataclasses.replace(br.frictions[0].laws[0], hook=Hook("load", wob=3000.0))
    changed = dataclasses.replace(br, frictions=(dataclasses.replace(br.frictions[0], laws=(bit,)),))
    assert ClosedLoop(changed)._integ.bit.hook.wob == 3000.0 and changed.truth.bit_of(changed) is bit


def test_a_truth_that_does_not_fit_the_frictions_is_refused():
    import dataclasses

    br, sf = _problem("bit_rock_rgd.yaml"), _problem("single_friction.yaml")
    with pytest.raises(ValueError, match="needs truth=BitRockDrilling"):
        ClosedLoop(dataclasses.replace(br, truth=Lumped()))
    with pytest.raises(ValueError, match="one friction whose one law is a BitRock"):
        ClosedLoop(dataclasses.replace(sf, truth=BitRockDrilling()))
    with pytest.raises(TypeError, match="truth must be"):
        dataclasses.replace(sf, truth=None)
    with pytest.raises(TypeError, match=r"Field\(string\) needs the string"):
        Field()
    field = _problem("field_well_b.yaml", "controllers=[{kind: lqr}]")
    with pytest.raises(ValueError, match="needs truth=BitRockDrilling"):
        ClosedLoop(dataclasses.replace(field, frictions=br.frictions))
    with pytest.raises(TypeError, match=r"Problem\(refined=...\) is gone: say truth=Refined"):
        dataclasses.replace(sf, refined=object())
