"""The compiled kernels' costs at the start of a process: numba's JIT compiling into an empty
cache, and loading the cache, each in fresh processes.
"""
from __future__ import annotations

import os
import statistics
import subprocess
import sys
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


JIT_SCRIPT = """
import time
t0 = time.perf_counter()
import drillctl
from drillctl.scenario import load_scenario
from drillctl.sim.simulate import simulate
import dataclasses
scn = load_scenario({path!r})
p = dataclasses.replace(scn.to_problem(), duration=0.5)
t1 = time.perf_counter()
for c in scn.build_controllers():
    simulate(p, c)
t2 = time.perf_counter()
for c in scn.build_controllers():
    simulate(p, c)
t3 = time.perf_counter()
print(t1 - t0, t2 - t1, t3 - t2)
"""


def bench_jit() -> dict:
    """A fresh process that runs 0.5 s of single_friction per controller twice: with an empty
    numba cache (first start after install: compile) and again (the cache is loaded)."""
    script = JIT_SCRIPT.format(path=str(ROOT / "scenarios" / "single_friction.yaml"))
    with tempfile.TemporaryDirectory() as cache:
        env = dict(os.environ, NUMBA_CACHE_DIR=cache)
        res = []
        for _ in range(3):
            r = subprocess.run([sys.executable, "-c", script], env=env, capture_output=True, text=True, cwd=ROOT)
            if r.returncode:
                raise RuntimeError(r.stderr)
            res.append([float(v) for v in r.stdout.split()])
    cold, warm = res[0], res[1:]
    first_warm = statistics.median([w[1] for w in warm])
    again = statistics.median([w[2] for w in res])
    t_imp = subprocess.run([sys.executable, "-X", "importtime", "-c", "import drillctl.plant.kernels"],
                           capture_output=True, text=True, cwd=ROOT).stderr
    numba_us = [int(line.split("|")[1]) for line in t_imp.splitlines()
                if line.count("|") == 2 and line.split("|")[2].strip() == "numba"]
    return {"first_runs_cold_cache_s": cold[1], "first_runs_warm_cache_s": first_warm,
            "same_runs_again_s": again, "jit_compile_s": cold[1] - again,
            "cache_load_s": first_warm - again, "numba_import_s": (numba_us[0] / 1e6) if numba_us else None}
