"""The compiled kernels' costs at the start of a process: numba's JIT (compiling into an empty
cache, loading the cache) and the build ahead of time (``drillctl compile``, loading it), each
in fresh processes.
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
from drillctl.core.simulate import simulate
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
        env = dict(os.environ, NUMBA_CACHE_DIR=cache, DRILLCTL_NO_AOT="1")
        res = []
        for _ in range(3):
            r = subprocess.run([sys.executable, "-c", script], env=env, capture_output=True, text=True, cwd=ROOT)
            if r.returncode:
                raise RuntimeError(r.stderr)
            res.append([float(v) for v in r.stdout.split()])
    cold, warm = res[0], res[1:]
    first_warm = statistics.median([w[1] for w in warm])
    again = statistics.median([w[2] for w in res])
    t_imp = subprocess.run([sys.executable, "-X", "importtime", "-c", "import drillctl.core.kernels"],
                           capture_output=True, text=True, cwd=ROOT).stderr
    numba_us = [int(line.split("|")[1]) for line in t_imp.splitlines()
                if line.count("|") == 2 and line.split("|")[2].strip() == "numba"]
    return {"first_runs_cold_cache_s": cold[1], "first_runs_warm_cache_s": first_warm,
            "same_runs_again_s": again, "jit_compile_s": cold[1] - again,
            "cache_load_s": first_warm - again, "numba_import_s": (numba_us[0] / 1e6) if numba_us else None,
            **bench_aot_build()}


def bench_aot_build() -> dict:
    """``drillctl compile``'s work in a fresh process (into a folder of its own), and loading
    what it built in another; NaN where this machine cannot build (no C compiler)."""
    code = ("import sys, time; from pathlib import Path; from drillctl.core import aot; t = time.perf_counter(); "
            "p = aot.build(Path(sys.argv[1])); print(time.perf_counter() - t, p)")
    load = ("import sys, time; from pathlib import Path; from drillctl.core import aot; t = time.perf_counter(); "
            "m = aot.load(Path(sys.argv[1])); print(time.perf_counter() - t, m is not None)")
    with tempfile.TemporaryDirectory() as folder:
        r = subprocess.run([sys.executable, "-c", code, folder], capture_output=True, text=True, cwd=ROOT)
        if r.returncode:
            return {"aot_build_s": float("nan"), "aot_load_s": float("nan")}
        build_s, path = r.stdout.split()
        loads = [subprocess.run([sys.executable, "-c", load, path], capture_output=True, text=True, cwd=ROOT)
                 for _ in range(3)]
    return {"aot_build_s": float(build_s), "aot_load_s": statistics.median([float(x.stdout.split()[0]) for x in loads])}
