"""µs per compiled sample of each law against its flops floor (issue #38 item 3).

For the adaptive LQR, the LQG and the PI speed loop: the compiled loop's time per sample of an 8 s
run, (simulate − the controller's design) / samples, the median of ``--rounds`` (one BLAS thread,
one core), on two points: single_friction (the paper's 4.1: one friction event in the run) and
the first sample of the shipped atlas that sticks and slips (atlas_base with its friction, tens of
events a run: the events' Padé exponentials and regula falsi count). The floor is the
arithmetic of one sample (:func:`throughput.sample_flops`: the integration's sub-steps and the
law; the PI's law is a handful of flops) over the core's rate on a large matrix product
(:func:`throughput.core_gflops`): a floor the kernel's small dependent sums cannot reach.

    .venv/bin/python benchmarks/per_sample.py [--rounds 5] [--out results/benchmarks/per_sample.json]
"""
from __future__ import annotations

import argparse
import json
import os
import statistics
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(Path(__file__).parent))

LAWS = (("adaptive", "adaptive_law"), ("lqg", "lqg_law"), ("pi_speed", "pi_law"))
#: the atlas point: atlas_base with the frictions of a sample that sticks and slips under every law
STICK_SLIP = ["duration=8.0", "friction.0.stages.0.T_B=330.0", "friction.0.stages.0.T_C=40.0",
              "friction.0.stages.1.T_B=330.0", "friction.0.stages.1.T_C=40.0"]


def problems():
    from drillctl.scenario import load_scenario

    yield "single_friction", load_scenario(ROOT / "scenarios" / "single_friction.yaml", ["duration=8.0"])
    yield "atlas stick-slip", load_scenario(ROOT / "scenarios" / "atlas_base.yaml", STICK_SLIP)


def controller(kind: str):
    from drillctl.controllers import LQG, AdaptiveLQR
    from drillctl.controllers.industry import PISpeed

    return {"adaptive": lambda: AdaptiveLQR("adaptive"), "lqg": lambda: LQG("lqg"),
            "pi_speed": lambda: PISpeed("pi_speed")}[kind]()


def measure(rounds: int) -> dict:
    from threadpoolctl import threadpool_limits
    from throughput import core_gflops, sample_flops

    from drillctl.run.scenario import warm_up_kernels
    from drillctl.sim.simulate import design_for, simulate

    warm_up_kernels()
    flops = sample_flops()
    flops["pi_law"] = 12
    rate = core_gflops()
    out = {"core_gflops": rate, "load_before": os.getloadavg()[0], "points": {}}
    with threadpool_limits(limits=1, user_api="blas"):
        for name, scn in problems():
            problem = scn.to_problem()
            rows = {}
            for kind, law in LAWS:
                simulate(problem, controller(kind))                     # warm (and the tables)
                runs, designs, events = [], [], 0
                for _ in range(rounds):
                    c = controller(kind)
                    t0 = time.perf_counter()
                    c.reset(design_for(problem))
                    t1 = time.perf_counter()
                    tr = simulate(problem, c)
                    t2 = time.perf_counter()
                    runs.append(t2 - t0)
                    designs.append(t1 - t0)
                    events = tr.events
                design = statistics.median(designs)                     # simulate designs again
                us = (statistics.median(runs) - 2 * design) / len(tr.t) * 1e6
                f = flops["integration"] + flops[law]
                rows[kind] = {"us_per_sample": us, "events": events, "flops": f, "floor_us": f / rate / 1e3,
                              "over_floor": us / (f / rate / 1e3)}
            out["points"][name] = rows
    out["load_after"] = os.getloadavg()[0]
    return out


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--rounds", type=int, default=5)
    ap.add_argument("--out", type=Path, default=ROOT / "results" / "benchmarks" / "per_sample.json")
    args = ap.parse_args()
    res = measure(args.rounds)
    print(f"core {res['core_gflops']:.1f} GFLOP/s, load average {res['load_before']:.1f} -> {res['load_after']:.1f}")
    print(f"{'point':18s} {'law':10s} {'events':>6s} {'µs/sample':>10s} {'floor µs':>9s} {'x floor':>8s}")
    for name, rows in res["points"].items():
        for kind, r in rows.items():
            print(f"{name:18s} {kind:10s} {r['events']:6d} {r['us_per_sample']:10.2f} {r['floor_us']:9.2f} "
                  f"{r['over_floor']:8.1f}")
    args.out.parent.mkdir(parents=True, exist_ok=True)
    args.out.write_text(json.dumps(res, indent=2) + "\n")
    print(f"wrote {args.out}")


if __name__ == "__main__":
    main()
