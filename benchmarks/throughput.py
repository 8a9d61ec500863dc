"""Points per second per core of a sweep point, the Python loop against the compiled path (issue #26).

A point is what a sweep's worker computes (``drillctl.sweep.point.compute_point`` without writing):
the scenario parsed, its problem built and each controller designed and run by
``run_controller`` (one BLAS thread). Here: an 8 s ``single_friction`` point (1600 samples) with
the controllers adaptive, lqg and lqr, once with ``compiled=False`` (the Python loop) and once on
the compiled path, in interleaved rounds in one process (one core); each figure is the median of
the rounds. The floor is an estimate of the arithmetic of one sample (flops) over the core's rate
on a large matrix product, against the measured time per sample (the point less its design).

    .venv/bin/python benchmarks/throughput.py [--rounds 7] [--points 5]

Prints a table and writes ``results/benchmarks/throughput.json``.
"""
from __future__ import annotations

import argparse
import json
import os
import platform
import statistics
import time
from pathlib import Path

import numpy as np
import yaml

ROOT = Path(__file__).resolve().parents[1]
CONTROLLERS = ("adaptive", "lqg", "lqr")


def point_data() -> dict:
    """The scenario of the point: single_friction (8 s) with a plain LQR beside its two."""
    data = yaml.safe_load((ROOT / "scenarios" / "single_friction.yaml").read_text())
    data["controllers"].append({"name": "lqr", "kind": "lqr"})
    return data


def one_point(data: dict, compiled: bool) -> list:
    """Parse, build, design and run every controller of the point; its traces."""
    from drillctl.run.scenario import run_controller
    from drillctl.scenario import parse_scenario

    scn = parse_scenario(data, "throughput")
    problem = scn.to_problem()
    return [run_controller(problem, c, compiled=compiled) for c in scn.build_controllers()
            if c.name in CONTROLLERS]


def design_s(data: dict) -> float:
    """Seconds to design the point's controllers (design_for + reset each), median of 5."""
    from threadpoolctl import threadpool_limits

    from drillctl.scenario import parse_scenario
    from drillctl.sim.simulate import design_for

    scn = parse_scenario(data, "throughput")
    problem = scn.to_problem()
    times = []
    with threadpool_limits(limits=1, user_api="blas"):
        for _ in range(5):
            t0 = time.perf_counter()
            for c in scn.build_controllers():
                if c.name in CONTROLLERS:
                    c.reset(design_for(problem))
            times.append(time.perf_counter() - t0)
    return statistics.median(times)


def sample_flops(nx: int = 9, m: int = 1, substeps: int = 5, iters: int = 4, window: int = 220, order: int = 3,
                 S: int = 300) -> dict[str, int]:
    """Flops of one sample (a multiply-add is 2), by part, for the Table 1 chain.

    Integration: per sub-step the two propagators E(h/2), E(h) of nx × (nx + 3p), p = 1 + m, on
    z = [x, w, w', w''], the speed rows of both at every fixed-point pass before the last, and
    Simpson's three εᵀQε. The adaptive LQR: Householder QR of [H y] ((N − n) × (n + 1), ≈ 2 m k²),
    the forecast over S (n multiply-adds a step) and its β dot. The LQG: A x̂, L (ε − x̂), K x̂."""
    nz = nx + 3 * (1 + m)
    integ = substeps * (2 * (2 * nx * nz) + (iters - 1) * 2 * (2 * m * nz) + 3 * 2 * (nx * nx + nx))
    rows, cols = window - order, order + 1
    ar = 2 * rows * cols * cols + 2 * order * S + 2 * S
    return {"integration": integ, "adaptive_law": ar + 2 * nx, "lqg_law": 3 * 2 * nx * nx, "lqr_law": 2 * nx}


def core_gflops() -> float:
    """The core's rate on a 600 × 600 matrix product with one BLAS thread [GFLOP/s]: a peak the
    kernel's small dependent sums cannot reach, so flops / rate is a floor, not a target."""
    from threadpoolctl import threadpool_limits

    a = np.random.default_rng(0).normal(size=(600, 600))
    with threadpool_limits(limits=1, user_api="blas"):
        a @ a
        t0 = time.perf_counter()
        for _ in range(5):
            a @ a
        dt = (time.perf_counter() - t0) / 5
    return 2 * 600 ** 3 / dt / 1e9


def measure(rounds: int, points: int) -> dict:
    from drillctl.run.scenario import warm_up_kernels

    warm_up_kernels()
    data = point_data()
    per = {False: [], True: []}
    for _ in range(rounds):
        for compiled in (False, True):
            one_point(data, compiled)                           # the round's own warm start
            t0 = time.perf_counter()
            for _ in range(points):
                traces = one_point(data, compiled)
            per[compiled].append((time.perf_counter() - t0) / points)
    ref, fast = one_point(data, False), one_point(data, True)
    same = all(np.array_equal(a.x, b.x) and np.array_equal(a.Jx, b.Jx) for a, b in zip(ref, fast))
    samples = sum(len(tr.t) for tr in traces)
    python_s, compiled_s, design = statistics.median(per[False]), statistics.median(per[True]), design_s(data)
    flops = sample_flops()
    mean_flops = flops["integration"] + (flops["adaptive_law"] + flops["lqg_law"] + flops["lqr_law"]) / 3
    rate = core_gflops()
    sample_s = (compiled_s - design) / samples
    return {
        "point": "single_friction, 8 s, controllers " + ", ".join(CONTROLLERS), "samples_per_point": samples,
        "python_s": python_s, "compiled_s": compiled_s, "python_points_per_s": 1 / python_s,
        "compiled_points_per_s": 1 / compiled_s, "ratio": python_s / compiled_s, "rounds_python_s": per[False],
        "rounds_compiled_s": per[True], "design_s": design, "compiled_us_per_sample": sample_s * 1e6,
        "python_us_per_sample": (python_s - design) / samples * 1e6, "flops_per_sample": flops,
        "mean_flops_per_sample": mean_flops, "core_gflops": rate, "floor_us_per_sample": mean_flops / rate / 1e3,
        "achieved_gflops": mean_flops / sample_s / 1e9, "same_numbers": same,
        "machine": {"cpu": _cpu(), "cpus": os.cpu_count(), "platform": platform.platform(),
                    "load_before": os.getloadavg()[0]},
    }


def _cpu() -> str:
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return platform.processor() or "unknown"


def table(res: dict) -> str:
    rows = [("Python loop (compiled=False)", f"{res['python_s'] * 1e3:.1f} ms", f"{res['python_points_per_s']:.1f}",
             f"{res['python_us_per_sample']:.1f}"),
            ("compiled path", f"{res['compiled_s'] * 1e3:.1f} ms", f"{res['compiled_points_per_s']:.1f}",
             f"{res['compiled_us_per_sample']:.1f}")]
    out = [f"{res['point']} ({res['samples_per_point']} samples), {res['machine']['cpu']}",
           f"{'path':30s} {'per point':>10s} {'points/s/core':>14s} {'µs/sample':>10s}"]
    out += [f"{a:30s} {b:>10s} {c:>14s} {d:>10s}" for a, b, c, d in rows]
    out += [f"ratio {res['ratio']:.2f}x (goal >= 4x); design of the three controllers {res['design_s'] * 1e3:.1f} ms "
            f"a point; the same numbers on both paths: {res['same_numbers']}",
            f"floor: {res['mean_flops_per_sample']:.0f} flops a sample (mean of the three laws) at the core's "
            f"{res['core_gflops']:.1f} GFLOP/s = {res['floor_us_per_sample']:.2f} µs, measured "
            f"{res['compiled_us_per_sample']:.1f} µs ({res['achieved_gflops']:.2f} GFLOP/s)"]
    return "\n".join(out)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--rounds", type=int, default=7)
    ap.add_argument("--points", type=int, default=5)
    ap.add_argument("--out", type=Path, default=ROOT / "results" / "benchmarks" / "throughput.json")
    args = ap.parse_args()
    res = measure(args.rounds, args.points)
    print(table(res))
    args.out.parent.mkdir(parents=True, exist_ok=True)
    args.out.write_text(json.dumps(res, indent=2) + "\n")
    print(f"wrote {args.out}")


if __name__ == "__main__":
    main()
