"""Any valid scenario runs: Hypothesis builds scenarios within the schema's bounds (friction
parameters and stages, set-point, noise, controller kinds and their parameters), 0.5 s long,
and every controller must end ``ok`` or ``diverged`` — never ``error`` (an exception inside the
core, recorded by run_controller) — with finite, non-decreasing Jx and Eu when ``ok``."""
from __future__ import annotations

import re

import numpy as np
from hypothesis import HealthCheck, example, given, settings
from hypothesis import strategies as st

from drillctl.errors import ScenarioError
from drillctl.run.scenario import run_controller
from drillctl.scenario import parse_scenario

TS = 0.005
DURATION = 0.5          # [s], 100 samples
BODIES = 4              # the Table 1 chain (the plant's default)


def floats(lo: float, hi: float):
    return st.floats(lo, hi, allow_nan=False, allow_infinity=False)


@st.composite
def stage(draw, t_start: float) -> dict:
    return {"t_start": t_start, "kind": "stribeck", "T_C": draw(floats(0.0, 300.0)),
            "T_B": draw(floats(0.0, 400.0)), "c_v": draw(floats(0.0, 1.0)),
            "f_T": draw(floats(0.0, 0.1)), "phi_c": draw(floats(1e-5, 1e-2))}


@st.composite
def friction(draw, body: int) -> dict:
    switch = draw(st.none() | st.integers(1, round(DURATION / TS) - 1))   # a switch at a sample
    starts = [0.0] if switch is None else [0.0, switch * TS]
    return {"body": body, "stages": [draw(stage(t)) for t in starts]}


@st.composite
def adaptive(draw) -> dict:
    n = draw(st.integers(1, 6))
    N = draw(st.integers(n + 1, 300))
    return {"name": "adaptive", "kind": "adaptive", "n": n, "N": N, "N_min": draw(st.integers(n + 1, N)),
            "horizon": draw(floats(0.05, 3.0)), "warmup": draw(st.sampled_from(["lqr", "open_loop", "hold"]))}


@st.composite
def lqg(draw) -> dict:
    return {"name": "lqg", "kind": "lqg", "V": draw(floats(0.01, 100.0)), "W": draw(floats(0.01, 100.0)),
            "reading": draw(st.sampled_from(["printed", "textbook"]))}


@st.composite
def lqr(draw) -> dict:
    return {"name": "lqr", "kind": "lqr", "horizon": draw(floats(0.05, 3.0))}


CONTROLLERS = {"adaptive": adaptive(), "lqg": lqg(), "lqr": lqr(),
               "open_loop": st.just({"name": "open_loop", "kind": "open_loop"})}


@st.composite
def scenarios(draw) -> dict:
    bodies = draw(st.lists(st.integers(0, BODIES - 1), min_size=1, max_size=2, unique=True))
    kinds = draw(st.lists(st.sampled_from(sorted(CONTROLLERS)), min_size=1, max_size=3, unique=True))
    return {"name": "property", "duration": DURATION, "Ts": TS, "omega_d": draw(floats(-25.0, 25.0)),
            "friction": [draw(friction(b)) for b in bodies],
            "noise": {"variance": draw(floats(0.0, 500.0)),
                      "distribution": draw(st.sampled_from(["uniform", "gaussian"])),
                      "seed": draw(st.integers(0, 2**32))},
            "controllers": [draw(CONTROLLERS[k]) for k in kinds]}


def table2(body: int, c_v: float, omega_d: float, kind: str) -> dict:
    """Table 2 friction with another Stribeck steepness, on another body: a run Hypothesis found
    raising OverflowError in FrictionLaw.slip_branch (kept as explicit examples). The cause was
    a sub-step too long for the slope of the friction law (the collocation did not converge):
    such scenarios are now refused with the sub-steps that would do, and run with them."""
    law = {"t_start": 0.0, "kind": "stribeck", "T_C": 60.0, "T_B": 190.0, "c_v": c_v, "f_T": 0.001,
           "phi_c": 1e-4}
    return {"name": "found", "duration": DURATION, "Ts": TS, "omega_d": omega_d,
            "friction": [{"body": body, "stages": [law]}], "controllers": [{"name": kind, "kind": kind}]}


@settings(max_examples=25, deadline=None, database=None, suppress_health_check=[HealthCheck.too_slow])
@given(scenarios())
@example(table2(body=0, c_v=1.0, omega_d=1.0, kind="lqg"))
@example(table2(body=1, c_v=2.0, omega_d=10.0, kind="open_loop"))
def test_every_valid_scenario_runs(data):
    try:
        scn = parse_scenario(data, "<hypothesis>")
    except ScenarioError as err:           # the one bound that depends on the friction law's slope
        if re.search(r"integrator\.substeps: .*above the most \(\d+\)", str(err)):
            return                          # no sub-step count will do: refused, as it should be
        need = re.search(r"integrator\.substeps: .*use substeps >= (\d+)", str(err))
        assert need, str(err)
        scn = parse_scenario({**data, "integrator": {"substeps": int(need.group(1))}}, "<hypothesis>")
    problem = scn.to_problem()
    for ctrl in scn.build_controllers():
        tr = run_controller(problem, ctrl)
        assert tr.status in ("ok", "diverged"), f"{ctrl.name}: {tr.status}: {tr.message}\n{scn.to_yaml()}"
        if tr.status == "ok":
            for name, v in (("Jx", tr.Jx), ("Eu", tr.Eu)):
                assert np.all(np.isfinite(v)), f"{ctrl.name}: {name} not finite\n{scn.to_yaml()}"
                assert np.all(np.diff(v) >= 0), f"{ctrl.name}: {name} decreases\n{scn.to_yaml()}"
