"""drillctl performance benchmarks (issue #4) — ``make bench``.

Prints a table and writes ``results/benchmarks/latest.json``. Every figure is the median over
repeats (controller calls, sample intervals, whole runs, processes); every speed-up is the ratio
against a baseline measured in this same run on this machine:

- controller step (AR fit + gain + control): the shipped path (``AdaptiveLQR(path="fast")``, the
  compiled kernel) vs the plain augmented Riccati recursion with the SVD ``fit_ar``
  (``path="augmented"``), and vs the numpy structured path (``path="structured"``); the paper's
  ≈ 259 µs per call on its authors' PC is quoted beside them;
- plant integration per sample interval: the compiled sub-steps vs the Python sub-steps
  (``HybridIntegrator(fast=False)``), replaying the controls of a single_friction run;
- accuracy: Jx of every shipped scenario at its substeps vs 16× as many (and the fast paths vs
  the reference paths);
- one whole single_friction run per controller in-process, fast vs reference paths;
- what a user waits for (:mod:`latency`): ``drillctl run`` with figures against the LSODA reference
  model (:mod:`reference_model`), ``--no-plots`` against the import floor of what it needs, a
  failing ``validate`` (a test_bad_inputs subprocess), and ``sweep --dry-run`` of 10^5 and 10^7 points;
- sweep throughput with 1 and 2 workers (``drillctl sweep --jobs N``), end to end and at steady
  state;
- ``make paper`` (and ``make sweeps``, every sweep) as processes, in a scratch copy of the tree
  (``make paper`` rewrites README.md);
- the numba JIT cost of a first start (an empty cache) vs a warm start.

Usage: ``python benchmarks/run.py [--quick] [--skip-paper] [--skip-sweep] [--skip-sweeps]
[--sweeps-jobs1] [--out PATH]``.
"""
from __future__ import annotations

import argparse
import json
import os
import platform
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np
from jit import bench_jit  # benchmarks/jit.py
from latency import bench_latency  # benchmarks/latency.py
from latency import targets as latency_targets
from refined import bench_refined  # benchmarks/refined.py
from table import render  # benchmarks/table.py, beside this script

ROOT = Path(__file__).resolve().parents[1]
BIN = Path(sys.executable).parent
DRILLCTL = str(BIN / "drillctl")
SCENARIOS = ("single_friction", "friction_noise_g1", "friction_noise_g200", "step_friction", "two_frictions")
PAPER_CALL_US = 259.0       # Section 3: one control call on the authors' PC
TARGETS = {"controller_us": 20.0, "controller_ratio": 100.0, "run_s": 0.25, "run_acc": 1e-4,
           "sweep_ratio": 1.6, "paper_s": 300.0}


def with_path(ctrl, path: str):
    """The same adaptive controller on another implementation path; other controllers as they are."""
    from drillctl.controllers import AdaptiveLQR
    if not isinstance(ctrl, AdaptiveLQR):
        return ctrl
    return AdaptiveLQR(ctrl.name, n=ctrl.n, N=ctrl.N, N_min=ctrl.N_min, horizon=ctrl.horizon,
                       cond_max=ctrl.cond_max, rho_max=ctrl.rho_max, warmup=ctrl.warmup, path=path)


def load(name: str):
    from drillctl.scenario import load_scenario
    return load_scenario(ROOT / "scenarios" / f"{name}.yaml")


def med(xs) -> float:
    return float(np.median(np.asarray(xs, dtype=float)))


def loadavg() -> float:
    try:
        return round(os.getloadavg()[0], 2)
    except OSError:
        return float("nan")


def timed_process(cmd: list[str], repeats: int, cwd: Path = ROOT, env: dict | None = None) -> list[float]:
    walls = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        res = subprocess.run(cmd, cwd=cwd, env=env, capture_output=True, text=True)
        walls.append(time.perf_counter() - t0)
        if res.returncode != 0:
            raise RuntimeError(f"{' '.join(cmd)} failed ({res.returncode}):\n{res.stderr[-2000:]}")
    return walls


# ---- controller step -------------------------------------------------------------------------

def bench_controller(quick: bool) -> dict:
    from drillctl.controllers import AdaptiveLQR
    from drillctl.sim.simulate import design_for, simulate

    problem = load("single_friction").to_problem()
    design = design_for(problem)
    tr = simulate(problem, AdaptiveLQR("adaptive"))           # the measurements to replay (and warm-up)
    u_d = problem.stages().at(0.0).ref.u_d
    n_aug = 25 if quick else 80

    def replay(path: str, n_samples: int):
        c = AdaptiveLQR("adaptive", path=path)
        c.reset(design)
        ns, us = [], []
        clock = time.perf_counter_ns
        for k in range(n_samples):
            t0 = clock()
            u = c.step(tr.eps[k], tr.f[k], u_d)
            ns.append(clock() - t0)
            us.append(u)
        return np.array(ns) / 1e3, np.array(us), c.N_min

    t_fast, u_fast, N_min = replay("fast", len(tr.t))
    t_struct, u_struct, _ = replay("structured", len(tr.t))
    t_aug, u_aug, _ = replay("augmented", N_min - 1 + n_aug)
    ar = slice(N_min - 1, None)                                 # calls with the AR model active
    same = slice(N_min - 1, N_min - 1 + n_aug)                  # the calls the augmented path timed
    fast_all, fast_same = med(t_fast[ar]), med(t_fast[same])
    rel = lambda a, b: float(np.max(np.abs(a - b) / np.maximum(1.0, np.abs(b))))
    return {
        "fast_us": fast_all, "structured_us": med(t_struct[ar]), "augmented_us": med(t_aug[same]),
        "fast_us_same_calls": fast_same, "structured_us_same_calls": med(t_struct[same]),
        "calls_fast": int(len(t_fast[ar])), "calls_augmented": n_aug,
        "ratio_augmented_over_fast": med(t_aug[same]) / fast_same,
        "ratio_structured_over_fast": med(t_struct[ar]) / fast_all,
        "paper_us": PAPER_CALL_US,
        "max_rel_du_fast_vs_structured": rel(u_fast, u_struct),
        "max_rel_du_fast_vs_augmented": rel(u_fast[same], u_aug[same]),
    }


# ---- plant integration ------------------------------------------------------------------------

def bench_integrator() -> dict:
    from drillctl.controllers import AdaptiveLQR
    from drillctl.plant.integrator import HybridIntegrator
    from drillctl.sim.simulate import simulate

    problem = load("single_friction").to_problem()
    tr = simulate(problem, AdaptiveLQR("adaptive"))
    stage = problem.stages().at(0.0)
    laws, r = stage.laws, stage.ref
    out = {}
    for fast in (True, False):
        integ = HybridIntegrator(problem.plant, problem.friction_bodies, problem.Ts, problem.substeps,
                                 problem.Q, fast=fast)
        st = integ.initial_state(np.zeros(problem.plant.n_states), laws)
        noise = np.zeros(len(laws))
        ns, J = [], 0.0
        clock = time.perf_counter_ns
        for k in range(len(tr.t) - 1):
            t0 = clock()
            st, dJ = integ.advance(st, tr.t[k], tr.t[k + 1], tr.u[k], noise, laws, r.x0, r.v)
            ns.append(clock() - t0)
            J += dJ
        key = "fast" if fast else "python"
        out[f"{key}_us"] = med(np.array(ns) / 1e3)
        out[f"{key}_Jx"] = J
        out[f"{key}_events"] = st.events
    out["ratio_python_over_fast"] = out["python_us"] / out["fast_us"]
    out["rel_dJx_fast_vs_python"] = abs(out["fast_Jx"] - out["python_Jx"]) / out["python_Jx"]
    out["substeps"] = problem.substeps
    return out


def bench_accuracy(quick: bool) -> dict:
    """Jx of each shipped scenario and controller: shipped substeps vs ×16, and the fast paths
    (compiled integrator, fast controller) vs the reference paths at the shipped substeps."""
    import dataclasses

    from drillctl.controllers import AdaptiveLQR
    from drillctl.sim.simulate import simulate

    rows = []
    for name in SCENARIOS:
        scn = load(name)
        problem = scn.to_problem()
        tight = dataclasses.replace(problem, substeps=16 * problem.substeps)
        for ctrl in scn.build_controllers():
            t0 = time.perf_counter()
            tr = simulate(problem, ctrl)
            wall = time.perf_counter() - t0
            tr16 = simulate(tight, ctrl)
            row = {"scenario": name, "controller": ctrl.name, "Jx": float(tr.Jx[-1]),
                   "Jx_x16": float(tr16.Jx[-1]), "substeps": problem.substeps,
                   "rel_err": abs(tr.Jx[-1] - tr16.Jx[-1]) / abs(tr16.Jx[-1]), "wall_s": wall,
                   "status": tr.status, "events": int(tr.events)}
            if not quick:
                ref_integ = simulate(problem, ctrl, fast_integrator=False)
                row["rel_dJx_python_integrator"] = abs(tr.Jx[-1] - ref_integ.Jx[-1]) / abs(ref_integ.Jx[-1])
                if isinstance(ctrl, AdaptiveLQR):
                    ref_ctrl = simulate(problem, with_path(ctrl, "structured"))
                    row["rel_dJx_structured_controller"] = abs(tr.Jx[-1] - ref_ctrl.Jx[-1]) / abs(ref_ctrl.Jx[-1])
            rows.append(row)
    return {"rows": rows, "max_rel_err": max(r["rel_err"] for r in rows)}


# ---- whole runs ---------------------------------------------------------------------------------

def bench_whole_run(quick: bool) -> dict:
    from drillctl.sim.simulate import simulate

    scn = load("single_friction")
    problem = scn.to_problem()
    reps, reps_ref = (3, 1) if quick else (7, 3)
    out = {}
    for ctrl in scn.build_controllers():
        def run(fast: bool, ctrl=ctrl):
            """One run: shipped paths, or the reference paths (structured controller, Python
            integrator sub-steps)."""
            c = with_path(ctrl, "fast" if fast else "structured")
            t0 = time.perf_counter()
            simulate(problem, c, fast_integrator=fast)
            return time.perf_counter() - t0
        fast = med([run(True) for _ in range(reps)])
        ref = med([run(False) for _ in range(reps_ref)])
        out[ctrl.name] = {"fast_s": fast, "reference_s": ref, "ratio": ref / fast}
    return out


def bench_cli(quick: bool) -> dict:
    """Start-up, --help and validate as processes (``drillctl run`` against the reference model
    and its import floor: :mod:`latency`)."""
    reps = 1 if quick else 5
    start = timed_process([DRILLCTL, "--version"], reps)
    helps = timed_process([DRILLCTL, "--help"], reps)
    val = timed_process([DRILLCTL, "validate", "scenarios/single_friction.yaml"], reps)
    return {"version_s": med(start), "help_s": med(helps), "validate_s": med(val)}


# ---- sweep throughput ------------------------------------------------------------------------

SWEEP_YAML = """kind: sweep
name: bench_sweep
description: "benchmark: single_friction, adaptive and LQG, noise variance varied"
base: {base}
seed: 1
controllers: [adaptive, lqg]
grid:
  - {{name: g, path: noise.variance, values: {values}}}
"""


def _warm_worker(_: int) -> int:
    """Import the sweep machinery, load the compiled kernels, then hold the worker a moment so
    that each warm-up task lands on a different worker."""
    import dataclasses

    import drillctl.sweep  # noqa: F401
    from drillctl.scenario import load_scenario
    from drillctl.sim.simulate import simulate

    scn = load_scenario(ROOT / "scenarios" / "single_friction.yaml")
    p = dataclasses.replace(scn.to_problem(), duration=0.3)
    for c in scn.build_controllers():
        simulate(p, c)
    time.sleep(1.0)
    return os.getpid()


def _pool_throughput(file: Path, out_dir: Path, jobs: int) -> float:
    """Points/s of drillctl.sweep.compute_point over the sweep's points in a pool of ``jobs``
    spawned workers that are already started and warm (the steady state of a long sweep; the
    outcomes travel back to this process, the files are not written)."""
    import multiprocessing as mp
    from concurrent.futures import ProcessPoolExecutor

    from drillctl.sweep import PointTask, compute_point, load_study, plan_sweep

    study = load_study(file)
    plan = plan_sweep(study, out_dir)
    tasks = [PointTask.of(plan, p) for p in plan.to_run()]
    with ProcessPoolExecutor(max_workers=jobs, mp_context=mp.get_context("spawn")) as ex:
        pids = set(ex.map(_warm_worker, range(jobs)))
        t0 = time.perf_counter()
        outs = list(ex.map(compute_point, tasks))
        wall = time.perf_counter() - t0
    assert len(pids) == jobs and all(o.traces for o in outs)
    return len(tasks) / wall


def _spin(seconds: float) -> float:
    """A fixed amount of pure-Python work; returns its wall time."""
    t0 = time.perf_counter()
    s = 0
    for i in range(int(seconds * 1.5e7)):
        s += i
    return time.perf_counter() - t0


def _machine_parallel_ratio() -> float:
    """Throughput of two concurrent CPU-bound processes over one: what this machine gives two
    workers right now (other load on a shared machine lowers it below 2)."""
    import multiprocessing as mp
    from concurrent.futures import ProcessPoolExecutor

    with ProcessPoolExecutor(max_workers=2, mp_context=mp.get_context("spawn")) as ex:
        list(ex.map(time.sleep, [0.2, 0.2]))                    # both workers started
        one = ex.submit(_spin, 0.5).result()
        t0 = time.perf_counter()
        list(ex.map(_spin, [0.5, 0.5]))
        two = time.perf_counter() - t0
    return 2 * one / two


def bench_sweep(quick: bool) -> dict:
    """Points/s with 1 and 2 workers, measured in interleaved pairs (so slow drifts of the
    machine's load hit both alike); each ratio is of the pair measured together."""
    n, n_steady = (8, 8) if quick else (32, 64)
    reps = 1 if quick else 3
    out = {"points": n, "points_steady": n_steady, "controllers_per_point": 2, "repeats": reps,
           "what": "single_friction (8 s), adaptive + lqg per point, noise.variance varied"}
    e2e = {1: [], 2: []}
    steady = {1: [], 2: []}
    machine = []
    with tempfile.TemporaryDirectory() as tmp:
        files = {}
        for size in {n, n_steady}:
            files[size] = Path(tmp) / f"bench_sweep_{size}.yaml"
            files[size].write_text(SWEEP_YAML.format(base=ROOT / "scenarios" / "single_friction.yaml",
                                                     values=[round(0.5 + i, 3) for i in range(size)]))
        for r in range(reps):
            machine.append(_machine_parallel_ratio())
            for jobs in (1, 2):
                o = Path(tmp) / f"out_{jobs}_{r}"
                e2e[jobs] += timed_process([DRILLCTL, "sweep", str(files[n]), "--jobs", str(jobs), "--out",
                                            str(o), "--no-plots", "--no-progress", "--quiet"], 1)
                steady[jobs].append(_pool_throughput(files[n_steady], Path(tmp) / f"pool_{jobs}_{r}", jobs))
    for jobs in (1, 2):
        out[f"jobs{jobs}"] = {"drillctl_sweep_wall_s": med(e2e[jobs]), "points_per_s_end_to_end": n / med(e2e[jobs]),
                              "points_per_s_steady": med(steady[jobs]), "steady_each": steady[jobs],
                              "drillctl_sweep_each_s": e2e[jobs]}
    out["ratio_end_to_end"] = med([a / b for a, b in zip(e2e[1], e2e[2])])
    out["ratio_steady"] = med([b / a for a, b in zip(steady[1], steady[2])])
    out["machine_two_process_ratio"] = med(machine)
    out["machine_each"] = machine
    return out


# ---- make paper ------------------------------------------------------------------------------

def bench_paper(with_sweeps: bool, sweeps_jobs1: bool = False) -> dict:
    """``make paper`` (and ``make sweeps``) in a scratch copy (Makefile, pyproject.toml,
    README.md, scenarios/, scripts/, docs/ and a link to the venv): they write results/ and
    rewrite README.md and docs/ there, not in the tree."""
    venv = Path(sys.prefix)
    out = {}
    with tempfile.TemporaryDirectory() as tmp:
        tmp = Path(tmp)
        for f in ("Makefile", "pyproject.toml", "README.md"):
            if (ROOT / f).exists():
                shutil.copy2(ROOT / f, tmp / f)
        for d in ("scenarios", "scripts", "docs"):
            if (ROOT / d).is_dir():
                shutil.copytree(ROOT / d, tmp / d)
        (tmp / ".venv").symlink_to(venv)
        # -o: never reinstall the venv from inside the benchmark
        out["wall_s"] = timed_process(["make", "-s", "-o", ".venv/.installed", "paper"], 1, cwd=tmp)[0]
        if with_sweeps:
            out["sweeps_wall_s"] = timed_process(["make", "-s", "-o", ".venv/.installed", "sweeps", "JOBS=2"],
                                                 1, cwd=tmp)[0]
            if sweeps_jobs1:                 # the same studies again, one worker, from scratch
                shutil.rmtree(tmp / "results" / "sweeps", ignore_errors=True)
                out["sweeps_jobs1_wall_s"] = timed_process(["make", "-s", "-o", ".venv/.installed", "sweeps",
                                                            "JOBS=1"], 1, cwd=tmp)[0]
                out["sweeps_ratio_jobs2"] = out["sweeps_jobs1_wall_s"] / out["sweeps_wall_s"]
    return out


# ---- JIT ---------------------------------------------------------------------------------------

def machine() -> dict:
    """The machine and library versions a run was measured on."""
    import numba
    import scipy

    return {"cpus": os.cpu_count(), "platform": platform.platform(), "python": platform.python_version(),
            "numpy": np.__version__, "scipy": scipy.__version__, "numba": numba.__version__,
            "blas_threads": os.environ.get("OPENBLAS_NUM_THREADS"), "load_before": loadavg()}


def targets(res: dict) -> dict[str, bool]:
    """Whether each target of the performance issue is met in this run."""
    c, w, a = res["controller"], res["whole_run"], res["accuracy"]
    out = {
        "controller_step_le_20us": c["fast_us"] <= TARGETS["controller_us"],
        "controller_ge_100x_augmented": c["ratio_augmented_over_fast"] >= TARGETS["controller_ratio"],
        "single_friction_run_le_0.25s": all(v["fast_s"] <= TARGETS["run_s"] for v in w.values()),
        "single_friction_Jx_within_1e-4_of_x16": all(r["rel_err"] <= TARGETS["run_acc"] for r in a["rows"]
                                                     if r["scenario"] == "single_friction"),
    }
    if "latency" in res:
        out.update(latency_targets(res["latency"]))
    if "sweep" in res:
        out["sweep_2_workers_ge_1.6x_end_to_end"] = res["sweep"]["ratio_end_to_end"] >= TARGETS["sweep_ratio"]
    if "paper" in res:
        out["make_paper_le_5min"] = res["paper"]["wall_s"] <= TARGETS["paper_s"]
    return out


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--quick", action="store_true", help="fewer repeats (a smoke run)")
    ap.add_argument("--skip-paper", action="store_true", help="do not time make paper")
    ap.add_argument("--skip-sweep", action="store_true", help="do not time the sweep throughput")
    ap.add_argument("--skip-sweeps", action="store_true", help="do not time make sweeps (Figs 6, 18, 19)")
    ap.add_argument("--skip-reproduce", action="store_true", help="do not time make reproduce")
    ap.add_argument("--sweeps-jobs1", action="store_true",
                    help="also time make sweeps with JOBS=1 (the 2-worker baseline on the real studies; +1-2 min)")
    ap.add_argument("--out", type=Path, default=ROOT / "results" / "benchmarks" / "latest.json")
    ap.add_argument("--readme", type=Path, default=None,
                    help="rewrite the bench-table block of this README with the table of this run")
    args = ap.parse_args(argv)

    res: dict = {"machine": machine(), "started": time.strftime("%Y-%m-%dT%H:%M:%S"),
                 "quick": args.quick, "loadavg": {}}
    sections = [("controller", lambda: bench_controller(args.quick)), ("integrator", bench_integrator),
                ("whole_run", lambda: bench_whole_run(args.quick)), ("accuracy", lambda: bench_accuracy(args.quick)),
                ("cli", lambda: bench_cli(args.quick)), ("latency", lambda: bench_latency(args.quick)),
                ("jit", bench_jit),
                ("refined", lambda: bench_refined(args.quick))]
    if not args.skip_sweep:
        sections.append(("sweep", lambda: bench_sweep(args.quick)))
    if not args.skip_paper:
        sections.append(("paper", lambda: bench_paper(not args.skip_sweeps, args.sweeps_jobs1)))
    if not args.skip_reproduce:
        from reproduce import bench_reproduce
        sections.append(("reproduce", bench_reproduce))
    for name, fn in sections:
        t0 = time.perf_counter()
        print(f"[bench] {name} ...", file=sys.stderr, flush=True)
        res[name] = fn()
        res["loadavg"][name] = loadavg()
        print(f"[bench] {name}: {time.perf_counter() - t0:.1f} s", file=sys.stderr, flush=True)
    res["load_after"] = loadavg()
    res["targets"] = targets(res)
    table = render(res, PAPER_CALL_US)
    print(table)
    res["table"] = table
    args.out.parent.mkdir(parents=True, exist_ok=True)
    tmp = args.out.with_suffix(".json.tmp")
    tmp.write_text(json.dumps(res, indent=2, default=float))
    os.replace(tmp, args.out)
    print(f"wrote {args.out}")
    if args.readme is not None:
        from drillctl.paper.markdown import update_block

        block = (f"Measured by `make bench` on {res['started'][:10]} "
                 f"({'quick run' if args.quick else 'full run'}):\n\n```\n{table}\n```\n")
        changed = update_block(args.readme, block, "<!-- bench-table:begin -->", "<!-- bench-table:end -->")
        print(f"{args.readme}: {'updated' if changed else 'already up to date'}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
