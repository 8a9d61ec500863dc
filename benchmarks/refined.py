"""Section 4.7's plant grows to 3m + 1 bodies: the cost of one simulated second against m.

The Section 4.1 scenario with the `segments` reading, the LQG controller (its cost does not grow
with m: it runs on the 4-body model), 2 s simulated per repeat; the ratio is against m = 1 (the
4-body model) measured in the same run.
"""
from __future__ import annotations

import time

ELEMENTS = (1, 2, 3, 5, 11, 30)


def bench_refined(quick: bool) -> dict:
    from drillctl.run.scenario import run_controller
    from drillctl.scenario import load_scenario

    repeats = 1 if quick else 3
    out = {}
    for m in ELEMENTS:
        scn = load_scenario("scenarios/single_friction.yaml", ["duration=2.0", "plant.kind=refined_chain",
                                                               f"plant.elements={m}"])
        problem = scn.to_problem()
        walls = []
        for _ in range(repeats + 1):                    # the first run warms the propagator caches
            ctrl = next(c for c in scn.build_controllers() if c.name == "lqg")
            t0 = time.perf_counter()
            tr = run_controller(problem, ctrl)
            walls.append(time.perf_counter() - t0)
        walls = sorted(walls[1:])
        out[str(m)] = {"bodies": problem.integrated.plant.n_bodies, "s_per_sim_s": walls[len(walls) // 2] / 2.0,
                       "status": tr.status}
    base = out["1"]["s_per_sim_s"]
    for v in out.values():
        v["ratio"] = v["s_per_sim_s"] / base
    return out


def render_refined(res: dict, row) -> None:
    r = res.get("refined")
    if r:
        for m, v in r.items():
            row(f"4.7 refined, m = {m} ({v['bodies']} bodies) [s/sim s]", f"{v['s_per_sim_s']:.3f}",
                f"{r['1']['s_per_sim_s']:.3f} m=1", f"{v['ratio']:.1f}x", "LQG, 4.1 case, segments")
