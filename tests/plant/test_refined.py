"""Section 4.7: the refined string against independent properties — m = 1 is the 4-body model
to round-off, the refined chain keeps the total inertia and compliance, its torsional
frequencies converge as m grows, and the model the controller sees is the 4-body one."""
from __future__ import annotations

import numpy as np
import pytest
from scipy.linalg import eigh

from drillctl.errors import ScenarioError
from drillctl.plant.chain import Plant
from drillctl.plant.refined import refine
from drillctl.run.scenario import run_controller
from drillctl.scenario import load_scenario

Q9 = np.diag([1.0] * 8 + [0.0])


def _freqs(plant: Plant, k: int = 3) -> np.ndarray:
    """The first k non-zero torsional frequencies [rad/s] of the free chain (M, K)."""
    M, _, K = plant.chain_matrices()
    w2 = eigh(K, M, eigvals_only=True)
    return np.sqrt(np.clip(w2[1:k + 1], 0, None))


@pytest.mark.parametrize("reading", ["segments", "shaft"])
def test_one_element_is_the_model(reading):
    base = load_scenario("scenarios/single_friction.yaml")
    one = load_scenario("scenarios/single_friction.yaml",
                        ["plant.kind=refined_chain", "plant.elements=1", f"plant.reading={reading}"])
    for c0, c1 in zip(base.build_controllers(), one.build_controllers()):
        a, b = run_controller(base.to_problem(), c0), run_controller(one.to_problem(), c1)
        assert np.allclose(a.x, b.x, rtol=0, atol=1e-12)
        assert a.Jx[-1] == pytest.approx(b.Jx[-1], rel=1e-12)


@pytest.mark.parametrize("reading", ["segments", "shaft"])
@pytest.mark.parametrize("m", [2, 5, 11])
def test_totals_are_kept(reading, m):
    model = Plant()
    r = refine(model, m, reading, Q9)
    assert sum(r.plant.inertias) == pytest.approx(sum(model.inertias), rel=1e-13)
    assert sum(1 / k for k in r.plant.stiffness) == pytest.approx(sum(1 / k for k in model.stiffness), rel=1e-13)
    assert r.plant.inertias[0] == model.inertias[0] and r.plant.inertias[-1] == model.inertias[-1]
    # the measured nodes sit at 1/3 and 2/3 of the compliance between I0 and I3
    comp = np.concatenate([[0.0], np.cumsum([1 / k for k in r.plant.stiffness])])
    at = comp[list(r.node_of_body)] / comp[-1]
    assert at == pytest.approx([0.0, 1 / 3, 2 / 3, 1.0], abs=1e-12)


@pytest.mark.parametrize("reading", ["segments", "shaft"])
def test_torsional_frequencies_converge(reading):
    model = Plant()
    w = {m: _freqs(refine(model, m, reading, Q9).plant) for m in (4, 8, 16, 32)}
    d1 = np.abs(w[8] - w[4]).max()
    d2 = np.abs(w[16] - w[8]).max()
    d3 = np.abs(w[32] - w[16]).max()
    assert d2 < 0.5 * d1 and d3 < 0.5 * d2           # Cauchy: the differences shrink geometrically
    assert np.abs(w[32] - w[16]).max() < 0.02 * w[32].max()


def test_interior_weights():
    r = refine(Plant(), 3, "segments", Q9)
    q = np.diag(r.Q)
    N = r.plant.n_bodies
    assert N == 10
    assert q[0] == 1 and q[N - 1] == 1 and q[2 * N] == 0
    assert q[1:N - 1] == pytest.approx([1 / 3] * (N - 2))       # 3m - 1 = 8 interior nodes, 1/m each
    rn = refine(Plant(), 3, "segments", Q9, "normalised")
    assert np.diag(rn.Q)[1:N - 1].sum() == pytest.approx(2.0)  # the model's interior total


def test_the_controller_sees_the_model_state():
    scn = load_scenario("scenarios/single_friction.yaml", ["plant.kind=refined_chain", "plant.elements=4",
                                                            "duration=0.5"])
    pb = scn.to_problem()
    assert pb.plant.n_bodies == 4 and pb.integrated.plant.n_bodies == 13
    tr = run_controller(pb, scn.build_controllers()[1])
    assert tr.x.shape[1] == 9 and tr.status == "ok"
    # the recorded φ̇3 is the bit's, the last node of the refined string (friction acts there)
    assert tr.x[-1, 7] > 0.0


def test_refined_fields_need_the_refined_kind():
    with pytest.raises(ScenarioError, match="plant.elements: .*refined_chain"):
        load_scenario("scenarios/single_friction.yaml", ["plant.elements=3"])
    with pytest.raises(ScenarioError, match="uniform shaft"):
        load_scenario("scenarios/single_friction.yaml", ["plant.kind=refined_chain", "plant.elements=2",
                                                          "plant.stiffness=[200, 300, 200]"])


def test_a_refined_string_gives_the_clis_bits_in_any_process(tmp_path):
    """The same refined-string scenario run by ``drillctl run`` (one BLAS thread) and here (a
    test process whose BLAS may use every CPU): Jx and Eu equal to the bit. The large matrices
    of a refined string are factored in another order by a multi-threaded LAPACK."""
    import subprocess
    import sys
    from pathlib import Path

    import h5py

    root = Path(__file__).resolve().parents[2]
    sets = ["duration=0.6", "plant.kind=refined_chain", "plant.elements=40"]
    cli = subprocess.run([sys.executable, "-m", "drillctl", "run", "scenarios/single_friction.yaml", "-c", "lqg",
                          *sum((["--set", s] for s in sets), []), "--out", str(tmp_path / "r"), "--no-plots",
                          "--no-progress", "--quiet"], cwd=root, capture_output=True, text=True, timeout=300)
    assert cli.returncode == 0, cli.stderr
    scn = load_scenario(root / "scenarios" / "single_friction.yaml", sets)
    here = run_controller(scn.to_problem(), [c for c in scn.build_controllers() if c.name == "lqg"][0])
    with h5py.File(tmp_path / "r" / "traces.h5") as f:
        np.testing.assert_array_equal(here.Jx, f["lqg"]["Jx"][()])
        np.testing.assert_array_equal(here.Eu, f["lqg"]["Eu"][()])
