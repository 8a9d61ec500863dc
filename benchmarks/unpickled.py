"""What pickling costs a simulation (:mod:`drillctl.pickled`): single_friction's controllers
simulated, in this process, with the problem and controllers as built, as unpickled, and as
unpickled and then made anew (:func:`drillctl.pickled.renewed`, what a sweep's worker and
``drillctl run``'s simulation helper simulate); interleaved rounds, ratios to "as built"
measured in the same rounds.
"""
from __future__ import annotations

import pickle
import statistics
import time

KINDS = ("built", "unpickled", "renewed")


def _objects(scn, kind: str):
    from drillctl.pickled import renewed

    objs = (scn.to_problem(), scn.build_controllers())
    if kind != "built":
        objs = pickle.loads(pickle.dumps(objs, protocol=pickle.HIGHEST_PROTOCOL))
    return renewed(objs) if kind == "renewed" else objs


def bench_unpickled(quick: bool) -> dict:
    from drillctl.runner import run_controller, warm_up_kernels
    from drillctl.scenario import load_scenario

    warm_up_kernels()
    scn = load_scenario("scenarios/single_friction.yaml")
    walls: dict[str, list[float]] = {k: [] for k in KINDS}
    for r in range(3 if quick else 10):
        for kind in KINDS[r % 3:] + KINDS[:r % 3]:        # each kind first in turn
            problem, controllers = _objects(scn, kind)
            t0 = time.perf_counter()
            for c in controllers:
                run_controller(problem, c)
            walls[kind].append(time.perf_counter() - t0)
    out = {k: {"wall_s": statistics.median(v), "each_s": v} for k, v in walls.items()}
    for k in KINDS:
        out[k]["ratio"] = statistics.median(a / b for a, b in zip(walls[k], walls["built"]))
    return out


def render_unpickled(res: dict, row) -> None:
    r = res.get("unpickled")
    if r:
        for k in KINDS[1:]:
            row(f"simulating {k} objects [s]", f"{r[k]['wall_s']:.4f}", f"{r['built']['wall_s']:.4f} built",
                f"{r[k]['ratio']:.3f}x", "single_friction, both controllers, one process, interleaved")
