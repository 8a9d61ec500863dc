"""The helpers `drillctl run` forks before its imports (:mod:`drillctl.prefork`): the simulation
helper (numba, the simulations) and the figure helper (matplotlib, the figures). What must hold:
a run gives the same files with them as without them (DRILLCTL_NO_PREFORK=1, everything in one
process), the run's own process then never imports numba, pandas or matplotlib, a user's
controller stays in the process that imported it, and a helper that dies is replaced by the run
itself. Also: whether the compiled kernels are cached is read without importing numba; and the
fork server of a local sweep (its workers write what one process writes, the sweep's process
loads no kernels, a worker whose server is gone exits, nothing of multiprocessing is left)."""
from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import h5py
import numpy as np
import pandas as pd
import pytest

ROOT = Path(__file__).resolve().parents[1]
TIMING = ["ctrl_us"]

# runs `drillctl run` in this process (single-threaded: the helpers are forked), then prints
# which heavy modules the run's own process imported
_IN_PROCESS = """
import json, sys
from drillctl import prefork
if len(sys.argv) > 2:
    prefork.SIMULATOR = sys.argv[2]
from drillctl.cli import app
try:
    app(["run", sys.argv[1], "--out", "out", "--no-progress", "--quiet", "--force"], standalone_mode=False)
except SystemExit as err:
    assert not err.code, err.code
print(json.dumps({m: m in sys.modules for m in ("numba", "pandas", "matplotlib", "scipy.linalg")}))
"""


def _env(prefork: bool) -> dict:
    env = {k: v for k, v in os.environ.items() if k not in ("PYTHONPATH", "DRILLCTL_NO_PREFORK")}
    if not prefork:
        env["DRILLCTL_NO_PREFORK"] = "1"
    return env


def _run_here(tmp: Path, scenario: Path, prefork: bool = True, simulator: str | None = None) -> dict:
    tmp.mkdir(parents=True, exist_ok=True)
    args = [sys.executable, "-c", _IN_PROCESS, str(scenario)] + ([simulator] if simulator else [])
    res = subprocess.run(args, cwd=tmp, env=_env(prefork), capture_output=True, text=True, timeout=180)
    assert res.returncode == 0, res.stdout + res.stderr
    return json.loads(res.stdout.strip().splitlines()[-1])


def _scenario(tmp: Path, controllers: list | None = None) -> Path:
    import yaml

    data = yaml.safe_load((ROOT / "scenarios" / "step_friction.yaml").read_text())
    data["duration"] = 3.0
    if controllers is not None:
        data["controllers"] = controllers
        data.pop("paper", None)
    path = tmp / "scenario.yaml"
    path.write_text(yaml.safe_dump(data, sort_keys=False))
    return path


def _same_run(a: Path, b: Path) -> None:
    """The two runs' summaries (but the timings), every dataset of traces.h5 and the figures
    are equal, bit for bit."""
    sa, sb = pd.read_csv(a / "summary.csv"), pd.read_csv(b / "summary.csv")
    assert (a / "summary.csv").read_text().splitlines()[0] == (b / "summary.csv").read_text().splitlines()[0]
    pd.testing.assert_frame_equal(sa.drop(columns=TIMING), sb.drop(columns=TIMING), check_exact=True)
    with h5py.File(a / "traces.h5") as fa, h5py.File(b / "traces.h5") as fb:
        names = _datasets(fa)
        assert names and sorted(names) == sorted(_datasets(fb))
        for n in names:
            if not n.endswith("ctrl_ns"):                   # the time of each control call
                np.testing.assert_array_equal(fa[n][()], fb[n][()], err_msg=n)
    for png in ("cost_control.png", "errors.png"):
        assert (a / png).read_bytes() == (b / png).read_bytes(), png


def _datasets(f) -> list[str]:
    out: list[str] = []
    f.visit(lambda n: out.append(n) if isinstance(f[n], h5py.Dataset) else None)
    return out


@pytest.mark.skipif(not sys.platform.startswith("linux"), reason="the helpers are forked on Linux only")
def test_a_run_with_its_helpers_writes_what_a_run_in_one_process_writes(tmp_path):
    """Step friction, adaptive and LQG: the same numbers, traces and PNG bytes as with
    everything in one process; and the run's own process imported neither numba, pandas nor
    matplotlib (in one process it did)."""
    scn = _scenario(tmp_path)
    helped = _run_here(tmp_path / "helped", scn)
    alone = _run_here(tmp_path / "alone", scn, prefork=False)
    assert helped == {"numba": False, "pandas": False, "matplotlib": False, "scipy.linalg": False}
    assert alone["scipy.linalg"] and alone["matplotlib"]        # simulated and drawn here
    _same_run(tmp_path / "helped" / "out", tmp_path / "alone" / "out")


@pytest.mark.skipif(not sys.platform.startswith("linux"), reason="the helpers are forked on Linux only")
def test_a_user_controller_is_simulated_in_the_process_that_imported_it(tmp_path):
    scn = _scenario(tmp_path, [{"name": "adaptive", "kind": "adaptive"},
                               {"name": "my_pi", "kind": "python", "class": "examples.pi_antiwindup:PIAntiWindup"}])
    (tmp_path / "helped").mkdir()
    (tmp_path / "helped" / "examples").symlink_to(ROOT / "examples")     # importable from the run's folder
    (tmp_path / "alone").mkdir()
    (tmp_path / "alone" / "examples").symlink_to(ROOT / "examples")
    helped = _run_here(tmp_path / "helped", scn)
    _run_here(tmp_path / "alone", scn, prefork=False)
    assert helped["scipy.linalg"] and not helped["matplotlib"]   # simulated here, drawn by the helper
    _same_run(tmp_path / "helped" / "out", tmp_path / "alone" / "out")


@pytest.mark.skipif(not sys.platform.startswith("linux"), reason="the helpers are forked on Linux only")
def test_a_simulation_helper_that_dies_is_replaced_by_the_run(tmp_path):
    """A simulation helper that exits at once (its target raises): the run simulates in its own
    process and writes the same run."""
    scn = _scenario(tmp_path)
    died = _run_here(tmp_path / "died", scn, simulator="os:_exit")
    _run_here(tmp_path / "alone", scn, prefork=False)
    assert died["scipy.linalg"] and not died["matplotlib"]
    _same_run(tmp_path / "died" / "out", tmp_path / "alone" / "out")


def test_kernels_cached_reads_numbas_index_without_importing_numba():
    from drillctl.core import jitcache
    from drillctl.runner import warm_up_kernels

    warm_up_kernels()                                   # the cache exists (compiled if need be)
    code = "import sys; from drillctl.core.jitcache import kernels_cached as k; print(k(), 'numba' in sys.modules)"
    res = subprocess.run([sys.executable, "-c", code], cwd=ROOT, env=_env(True), capture_output=True, text=True,
                         timeout=60)
    assert res.stdout.split() == ["True", "False"], res.stdout + res.stderr
    src = Path(jitcache.__file__).with_name("kernels.py")
    indexes = sorted((src.parent / "__pycache__").glob("kernels.advance_smooth-*.nbi"))   # stale ones too
    from importlib import metadata

    version = metadata.version("numba")

    def ok(source: bytes, version: str) -> bool:
        return any(jitcache._stamp_ok(i, src, source, version) for i in indexes)

    assert ok(src.read_bytes(), version)
    assert not ok(src.read_bytes() + b"\n# changed", version)
    assert not ok(src.read_bytes(), version + ".other")


# runs `drillctl sweep` in this process (as the executable does), then prints which heavy modules
# the sweep's own process imported (without figures it needs no pandas either: its summary.csv is
# built from rows, drillctl/sweep/summary.py)
_SWEEP_IN_PROCESS = """
import json, sys
from drillctl.cli import app
try:
    app(["sweep", sys.argv[1], "--out", "out", "--jobs", sys.argv[2], "--no-progress", "--no-plots", "--quiet"],
        standalone_mode=False)
except SystemExit as err:
    assert not err.code, err.code
print(json.dumps({m: m in sys.modules for m in ("numba", "scipy.linalg", "pandas", "matplotlib", "tqdm")}))
"""
SWEEP_TIMING = ["ctrl_us", "wall_s"]


def _sweep_here(tmp: Path, sweep: Path, jobs: int, prefork: bool = True) -> tuple[dict, str]:
    tmp.mkdir(parents=True, exist_ok=True)
    res = subprocess.run([sys.executable, "-c", _SWEEP_IN_PROCESS, str(sweep), str(jobs)], cwd=tmp,
                         env=_env(prefork), capture_output=True, text=True, timeout=300)
    assert res.returncode == 0, res.stdout + res.stderr
    return json.loads(res.stdout.strip().splitlines()[-1]), res.stderr


@pytest.mark.skipif(not sys.platform.startswith("linux"), reason="the fork server is used on Linux only")
def test_a_sweep_of_workers_forked_from_the_fork_server_writes_what_one_process_writes(tmp_path):
    """Six points, two workers forked from the sweep's fork server: the same summary (but the
    timings) and the same traces of every point as the whole sweep in one process; the sweep's
    own process loaded no kernels (numba, scipy), and nothing (multiprocessing's resource
    tracker reporting leaked semaphores, a traceback) was printed. Neither process imported
    pandas or matplotlib (no figures), nor tqdm (no progress bar)."""
    import yaml

    sweep = tmp_path / "s.yaml"
    sweep.write_text(yaml.safe_dump({
        "kind": "sweep", "name": "served", "base": str(ROOT / "scenarios" / "step_friction.yaml"), "seed": 3,
        "controllers": ["adaptive", "lqg"], "set": {"duration": 1.0},
        "grid": [{"name": "g", "path": "noise.variance", "values": [0.0, 1.0, 5.0, 20.0, 50.0, 100.0]}]}))
    served, err = _sweep_here(tmp_path / "served", sweep, jobs=2)
    alone, _ = _sweep_here(tmp_path / "alone", sweep, jobs=1, prefork=False)
    assert served == {"numba": False, "scipy.linalg": False, "pandas": False, "matplotlib": False, "tqdm": False}
    assert alone["scipy.linalg"] and not (alone["pandas"] or alone["matplotlib"] or alone["tqdm"])
    assert err == "", err
    a, b = tmp_path / "served" / "out", tmp_path / "alone" / "out"
    sa, sb = pd.read_csv(a / "summary.csv"), pd.read_csv(b / "summary.csv")
    assert len(sa) == 12 and (sa["status"] == "ok").all()
    pd.testing.assert_frame_equal(sa.drop(columns=SWEEP_TIMING), sb.drop(columns=SWEEP_TIMING), check_exact=True)
    points = sorted(p.parent.name for p in b.glob("points/*/traces.h5"))
    assert len(points) == 6 and sorted(p.parent.name for p in a.glob("points/*/traces.h5")) == points
    for pid in points:
        with h5py.File(a / "points" / pid / "traces.h5") as fa, h5py.File(b / "points" / pid / "traces.h5") as fb:
            names = _datasets(fa)
            assert names and sorted(names) == sorted(_datasets(fb))
            for n in names:
                if not n.endswith("ctrl_ns"):
                    np.testing.assert_array_equal(fa[n][()], fb[n][()], err_msg=f"{pid}: {n}")


@pytest.mark.parametrize("args, cpus, expected", [
    (["s.yaml"], 2, True), (["s.yaml"], 1, False), (["s.yaml", "--jobs", "1"], 2, False),
    (["s.yaml", "-j", "1"], 2, False), (["s.yaml", "-j1"], 2, False), (["s.yaml", "--jobs=1"], 2, False),
    (["s.yaml", "--jobs", "3"], 1, True), (["s.yaml", "-j2"], 1, True), (["s.yaml", "--engine", "dask"], 2, False),
    (["s.yaml", "--engine=dask"], 2, False), (["s.yaml", "--engine", "local"], 2, True),
    (["s.yaml", "--dry-run"], 2, False), (["s.yaml", "--set", "duration=1", "-o", "x"], 2, True)])
def test_the_executable_starts_the_fork_server_only_for_sweeps_in_local_workers(args, cpus, expected):
    # the option semantics of `drillctl sweep --help`: --jobs defaults to all CPUs, 1 runs in-process
    from drillctl.entry import _in_workers

    assert _in_workers(args, cpus) is expected


@pytest.mark.skipif(not sys.platform.startswith("linux"), reason="the fork server is used on Linux only")
def test_the_drillctl_executable_leaves_nothing_of_multiprocessing_behind_after_a_sweep(tmp_path):
    # the executable leaves with os._exit, which skips multiprocessing's exit work: its temporary
    # folder (the fork server's socket in $TMPDIR/pymp-*) was left behind by every sweep
    import yaml

    sweep = tmp_path / "s.yaml"
    sweep.write_text(yaml.safe_dump({
        "kind": "sweep", "name": "tidy", "base": str(ROOT / "scenarios" / "single_friction.yaml"),
        "controllers": ["lqg"], "set": {"duration": 0.5},
        "grid": [{"name": "g", "path": "noise.variance", "values": [0.0, 1.0, 2.0]}]}))
    tmpdir = tmp_path / "tmp"
    tmpdir.mkdir()
    res = subprocess.run([str(Path(sys.executable).with_name("drillctl")), "sweep", str(sweep), "--out", "out",
                          "--jobs", "2", "--no-progress", "--no-plots", "--quiet"], cwd=tmp_path,
                         env={**_env(True), "TMPDIR": str(tmpdir)}, capture_output=True, text=True, timeout=300)
    assert res.returncode == 0 and res.stderr == "", res.stdout + res.stderr
    assert len(list((tmp_path / "out" / "points").glob("*/point.json"))) == 3
    assert not list(tmpdir.iterdir())


# a fork server that is gone by the time its worker starts (the sweep died while the worker was
# being forked): prints the worker's pid; the worker writes "waiting" if it outlives the check
_ORPHAN = """
import os, sys, time
from drillctl.sweep import server          # records this process as the server
pid = os.fork()
if pid == 0:                               # the worker: starts once the server is gone
    while os.getppid() == server.PID:
        time.sleep(0.01)
    from drillctl.sweep.engines import _init_served
    _init_served()
    open(sys.argv[1], "w").write("waiting")
    time.sleep(15)
    os._exit(0)
print(pid, flush=True)
os._exit(0)
"""


@pytest.mark.skipif(not sys.platform.startswith("linux"), reason="the fork server is used on Linux only")
def test_a_worker_whose_fork_server_is_already_gone_exits_at_once(tmp_path):
    flag = tmp_path / "outlived"
    res = subprocess.run([sys.executable, "-c", _ORPHAN, str(flag)], cwd=tmp_path, env=_env(True),
                         capture_output=True, text=True, timeout=120)
    assert res.returncode == 0, res.stderr
    worker = int(res.stdout.split()[0])
    deadline = time.monotonic() + 10
    while time.monotonic() < deadline and _alive(worker):
        time.sleep(0.05)
    alive = _alive(worker)
    if alive:
        os.kill(worker, signal.SIGKILL)
    assert not alive and not flag.exists()


def _alive(pid: int) -> bool:
    try:
        with open(f"/proc/{pid}/stat") as fh:
            return fh.read().rsplit(")", 1)[1].split()[0] != "Z"
    except FileNotFoundError:
        return False


@pytest.mark.skipif(not sys.platform.startswith("linux"), reason="the fork server is used on Linux only")
def test_the_fork_server_and_the_resource_tracker_ignore_ctrl_c_and_a_hang_up():
    # Ctrl-C is the sweep's to handle; a terminal's hang-up killed the tracker with the sweep, and
    # the pool's named semaphores stayed in /dev/shm (the server dies with the sweep regardless)
    code = """
import signal
from multiprocessing import forkserver, resource_tracker
from drillctl import prefork
prefork.start_sweep_server()
assert signal.getsignal(signal.SIGINT) is signal.default_int_handler     # this process's own, restored
for pid in (forkserver._forkserver._forkserver_pid, resource_tracker._resource_tracker._pid):
    status = open(f"/proc/{pid}/status").read()
    print(int(status.split("SigIgn:")[1].split()[0], 16))
"""
    res = subprocess.run([sys.executable, "-c", code], env=_env(True), capture_output=True, text=True, timeout=120)
    assert res.returncode == 0, res.stderr
    masks = [int(m) for m in res.stdout.split()]
    assert len(masks) == 2
    for mask in masks:
        assert mask >> (signal.SIGINT - 1) & 1 and mask >> (signal.SIGHUP - 1) & 1, bin(mask)
