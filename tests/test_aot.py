"""The kernels compiled ahead of time (:mod:`drillctl.core.aot`, ``drillctl compile``): a build
gives the bits numba's JIT gives on every shipped scenario, it is built for exactly the one
specialisation the simulation calls, a build that no longer matches its sources, compiler or
CPU is not used, and a run records which kernels computed it."""
from __future__ import annotations

import importlib.machinery
import json
import os
import shutil
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from drillctl.core import aot, kernels
from drillctl.core.simulate import simulate
from drillctl.scenario import load_scenario

ROOT = Path(__file__).resolve().parents[1]
SCENARIOS = sorted((ROOT / "scenarios").glob("*.yaml"))
TRACE_ARRAYS = ("t", "x", "eps", "u", "f", "Jx", "Eu", "modes")


def _can_build() -> bool:
    """A C compiler and Python's headers: what numba.pycc needs (with both, a build that fails
    is a failure of drillctl's)."""
    import sysconfig

    compiler = any(shutil.which(c) for c in (os.environ.get("CC", "cc"), "cc", "gcc", "clang"))
    return compiler and (Path(sysconfig.get_paths()["include"]) / "Python.h").is_file()


needs_compiler = pytest.mark.skipif(not _can_build(), reason="no C compiler or no Python headers: numba.pycc cannot build")


_BUILD = """
import sys
from pathlib import Path
from drillctl.core import aot
aot._HERE = Path(sys.argv[1])
print(aot.build(Path(sys.argv[1]) / "__pycache__"))
"""


@pytest.fixture(scope="module")
def built(tmp_path_factory):
    """A copy of the kernels' sources in a folder of its own (the layout of ``drillctl/core``)
    and a build beside it, made by another process with a $TMPDIR of its own; in the build's
    folder beforehand: the working folder of a build killed two hours ago and of one running
    now, a build of other sources for this environment and one for another environment.
    Returns (folder, build, $TMPDIR, those four)."""
    import time

    here, tmp = tmp_path_factory.mktemp("core"), tmp_path_factory.mktemp("tmpdir")
    for name in set(aot._SOURCES) | set(_compiled_from()):
        shutil.copy(aot._HERE / name, here / name)
    cache = here / "__pycache__"
    cache.mkdir()
    _, env = _stamp_of(here).split("_")
    suffix = importlib.machinery.EXTENSION_SUFFIXES[0]
    before = {"killed": cache / ".aot-killed", "running": cache / ".aot-running",
              "stale": cache / f"_kernels_000000000000_{env}{suffix}", "other": cache / f"_kernels_000000000000_{'1' * 12}{suffix}"}
    for name, p in before.items():
        p.mkdir() if name in ("killed", "running") else p.write_bytes(b"")
    os.utime(before["killed"], (time.time() - 7200,) * 2)
    res = subprocess.run([sys.executable, "-c", _BUILD, str(here)], capture_output=True, text=True, timeout=300,
                         env={**os.environ, "TMPDIR": str(tmp)})
    assert res.returncode == 0, res.stderr
    return here, Path(res.stdout.strip().splitlines()[-1]), tmp, before


def _stamp_of(folder: Path) -> str:
    saved = aot._HERE
    aot._HERE = folder
    aot.stamp.cache_clear()
    try:
        return aot.stamp()
    finally:
        aot._HERE = saved
        aot.stamp.cache_clear()


@needs_compiler
def test_a_build_leaves_only_itself_and_what_is_not_its_own(built):
    """The build is placed whole and loads; numba.pycc's temporary files went into the build's
    own working folder ($TMPDIR is empty); a killed build's working folder is removed, a running
    one's kept; this environment's build of other sources is removed, another environment's kept."""
    here, path, tmp, before = built
    assert path.parent == here / "__pycache__" and aot.verify(path)
    assert list(tmp.iterdir()) == []
    assert not before["killed"].exists() and before["running"].exists()
    assert not before["stale"].exists() and before["other"].exists()
    truncated = here / "truncated" / path.name
    truncated.parent.mkdir()
    truncated.write_bytes(path.read_bytes()[:1000])
    assert not aot.verify(truncated)                        # it would crash a process that loads it


@pytest.fixture
def in_folder(built, monkeypatch):
    """``aot`` looks for its sources and builds in the fixture's folder."""
    here = built[0]
    monkeypatch.setattr(aot, "_HERE", here)
    monkeypatch.delenv("DRILLCTL_NO_AOT", raising=False)
    aot.stamp.cache_clear(), aot._load.cache_clear()
    yield here
    aot.stamp.cache_clear(), aot._load.cache_clear()


def _traces(scenario: Path, module) -> dict:
    """Every controller's trace of ``scenario`` with the kernels of ``module`` (None: numba's)."""
    scn = load_scenario(scenario)
    problem = scn.to_problem()
    saved = aot._load
    aot._load = lambda: module                              # what aot.kernel() hands out
    try:
        return {c.name: simulate(problem, c) for c in scn.build_controllers()}
    finally:
        aot._load = saved


@needs_compiler
def test_a_build_gives_the_bits_of_numbas_jit_on_every_shipped_scenario(built):
    """Each shipped scenario (AR fits with both guards, stick-slip events, two frictions, a
    sinusoid, noise), each controller: every array of the trace equal to the bit; and the JIT
    compiled no specialisation but the one the build exports (an argument of another type or
    layout would have compiled another and would not match the build)."""
    module = aot.load(built[1])
    assert module is not None
    before = {n: set(getattr(kernels, n).nopython_signatures) for n in aot.ENTRY_KERNELS}
    compared = 0
    for scenario in SCENARIOS:
        jit, ahead = _traces(scenario, None), _traces(scenario, module)
        assert jit.keys() == ahead.keys()
        for name in jit:
            assert jit[name].status == ahead[name].status == "ok", (scenario.name, name)
            for arr in TRACE_ARRAYS:
                np.testing.assert_array_equal(getattr(jit[name], arr), getattr(ahead[name], arr),
                                              err_msg=f"{scenario.name} {name} {arr}")
            compared += 1
    assert compared >= 2 * len(SCENARIOS)
    signatures = aot._signatures()
    for n in aot.ENTRY_KERNELS:
        new = set(getattr(kernels, n).nopython_signatures) - before[n]
        assert new <= {signatures[n]}, (n, new)
        assert signatures[n] in getattr(kernels, n).nopython_signatures, n


def _compiled_from() -> list[str]:
    """kernels.py, the core modules it imports (their constants are compiled in) and aot.py
    (the signatures), read from the source."""
    import ast

    tree = ast.parse((aot._HERE / "kernels.py").read_text())
    imported = [f"{node.module}.py" for node in ast.walk(tree)
                if isinstance(node, ast.ImportFrom) and node.level == 1 and node.module]
    return ["kernels.py", "aot.py", *imported]


@needs_compiler
def test_the_build_is_used_only_while_its_sources_compiler_and_cpu_are_the_same(in_folder, monkeypatch):
    path = aot.current_path()
    assert path is not None and path.parent == in_folder / "__pycache__"
    assert aot.which() == aot.AOT and aot.kernel("advance_smooth") is not kernels.advance_smooth

    with monkeypatch.context() as m:
        m.setenv("DRILLCTL_NO_AOT", "1")
        assert aot.current_path() is None
    with monkeypatch.context() as m:
        m.setenv("NUMBA_DISABLE_JIT", "1")                  # the kernels' Python code, asked for
        assert aot.current_path() is None
    with monkeypatch.context() as m:
        m.setattr(aot, "_cpu", lambda: b"model name : another CPU\nflags : sse2\n")
        aot.stamp.cache_clear()
        assert aot.current_path() is None
    with monkeypatch.context() as m:
        m.setenv("NUMBA_OPT", "0")                          # numba would compile other code
        aot.stamp.cache_clear()
        assert aot.current_path() is None
        m.setenv("NUMBA_CACHE_DIR", "/elsewhere")           # where its cache lives changes nothing
        m.delenv("NUMBA_OPT")
        aot.stamp.cache_clear()
        assert aot.current_path() == path
    aot.stamp.cache_clear()
    assert aot.current_path() == path

    for source in _compiled_from():                         # any of them changed: not current
        original = (in_folder / source).read_bytes()
        (in_folder / source).write_bytes(original + b"\n# changed\n")
        aot.stamp.cache_clear(), aot._load.cache_clear()
        assert aot.current_path() is None, source
        assert aot.which() == aot.JIT and aot.kernel("advance_smooth") is kernels.advance_smooth
        (in_folder / source).write_bytes(original)
    aot.stamp.cache_clear()
    assert aot.current_path() == path


def test_a_build_that_cannot_compile_says_why(tmp_path, monkeypatch):
    """No C compiler (CC points at a program that fails), or a folder that cannot be written:
    RuntimeError with the reason, nothing left in the folder."""
    monkeypatch.setenv("CC", "/bin/false")
    with pytest.raises(RuntimeError):
        aot.build(tmp_path / "b")
    assert not any((tmp_path / "b").iterdir())
    (tmp_path / "a file").write_text("")                    # a folder that cannot be made
    with pytest.raises(RuntimeError, match="cannot write into"):
        aot.build(tmp_path / "a file")


@pytest.mark.skipif(aot.current_path() is None, reason="no current build (make install runs drillctl compile)")
def test_a_run_records_which_kernels_computed_it_and_both_give_the_same_files(tmp_path):
    """``drillctl run`` with the installed build and with DRILLCTL_NO_AOT=1: run.json says
    ahead-of-time and numba-jit, and the traces and summaries (but the timings) are equal."""
    from test_prefork import _same_run

    def run(out: str, **env) -> dict:
        res = subprocess.run([sys.executable, "-m", "drillctl", "run", str(ROOT / "scenarios" / "single_friction.yaml"),
                              "--out", str(tmp_path / out), "--quiet", "--no-progress", "--set", "duration=2.0"],
                             env={**os.environ, **env}, capture_output=True, text=True, timeout=300)
        assert res.returncode == 0, res.stderr
        return json.loads((tmp_path / out / "run.json").read_text())

    assert run("ahead")["kernels"] == aot.AOT
    assert run("jit", DRILLCTL_NO_AOT="1")["kernels"] == aot.JIT
    _same_run(tmp_path / "ahead", tmp_path / "jit")


def test_compile_check_says_whether_a_build_is_current():
    """``--check`` names the installed build (exit 0) when there is one, and says none (exit 1)
    where a build is not to be used."""
    def check(**env):
        return subprocess.run([sys.executable, "-m", "drillctl", "compile", "--check"], capture_output=True,
                              text=True, timeout=60, env={**os.environ, **env})

    res = check()
    assert res.returncode == (0 if aot.current_path() else 1), res.stdout + res.stderr
    assert ("ahead-of-time kernels: " + str(aot.current_path() or "none current")) in res.stdout
    off = check(DRILLCTL_NO_AOT="1")
    assert off.returncode == 1 and "none current (runs use numba-jit)" in off.stdout, off.stdout + off.stderr


def test_the_kernels_recorded_are_those_of_the_process_that_simulated(tmp_path, monkeypatch):
    """A trace carries the kernels of the process that computed it, and a sweep point's
    point.json says those, not the kernels of the process that writes it (with Dask, the client)."""
    from drillctl.sweep import load_study, plan_sweep
    from drillctl.sweep.point import PointTask, compute_point, write_point

    assert simulate(load_scenario(SCENARIOS[0], ["duration=0.1"]).to_problem(),
                    load_scenario(SCENARIOS[0]).build_controllers()[0]).kernels == aot.which()
    sweep = tmp_path / "s.yaml"
    sweep.write_text(json.dumps({"kind": "sweep", "name": "k", "base": str(ROOT / "scenarios" / "single_friction.yaml"),
                                 "controllers": ["lqg"], "set": {"duration": 0.2},
                                 "grid": [{"name": "g", "path": "noise.variance", "values": [0.0]}]}))
    plan = plan_sweep(load_study(sweep), tmp_path / "out")
    task = PointTask.of(plan, plan.points[0])
    saved = aot._load
    monkeypatch.setattr(aot, "_load", lambda: None)        # computed with numba's JIT ...
    outcome = compute_point(task)
    monkeypatch.setattr(aot, "_load", saved)               # ... written where the build is used
    write_point(tmp_path / "out", task, outcome)
    meta = json.loads(next((tmp_path / "out").rglob("point.json")).read_text())
    assert meta["kernels"] == aot.JIT


def test_a_used_controller_and_a_running_environment_pickle_and_go_on_alike():
    """The kernels are pickled by name (a build's functions cannot be pickled; numba's could):
    an adaptive controller after a run, and the Gymnasium environment half-way through an
    episode, come back from pickle with this process's kernels and go on exactly as the
    originals do."""
    import pickle

    pytest.importorskip("gymnasium")
    from drillctl.gym_env import DrillStringEnv

    scn = load_scenario(ROOT / "scenarios" / "single_friction.yaml", ["duration=0.6"])
    problem = scn.to_problem()
    ctrl = next(c for c in scn.build_controllers() if c.name == "adaptive")
    first = simulate(problem, ctrl)
    again = pickle.loads(pickle.dumps(ctrl))
    assert again._ar_forecast_term is aot.kernel("ar_forecast_term")
    np.testing.assert_array_equal(simulate(problem, again).u, first.u)

    env = DrillStringEnv(ROOT / "scenarios" / "single_friction.yaml", ["duration=0.6"])
    env.reset(seed=1)
    u = np.array([60.0])
    for _ in range(30):
        env.step(u)
    copy = pickle.loads(pickle.dumps(env))
    assert copy.integ._advance_smooth is aot.kernel("advance_smooth")
    for _ in range(30):
        a, b = env.step(u), copy.step(u)
        np.testing.assert_array_equal(a[0], b[0])
        assert a[1:4] == b[1:4]


_UNPICKLE = """
import pickle, sys
import numpy as np
from drillctl.core import aot
from drillctl.core.simulate import simulate
from drillctl.scenario import load_scenario
ctrl = pickle.loads(sys.stdin.buffer.read())
problem = load_scenario(sys.argv[1], ["duration=0.6"]).to_problem()
print(ctrl._ar_forecast_term is aot.kernel("ar_forecast_term"), aot.which())
np.save(sys.stdout.buffer, simulate(problem, ctrl).u)
"""


def test_a_controller_pickled_here_simulates_alike_in_a_process_with_the_other_kernels():
    import io
    import pickle

    path = ROOT / "scenarios" / "single_friction.yaml"
    scn = load_scenario(path, ["duration=0.6"])
    ctrl = next(c for c in scn.build_controllers() if c.name == "adaptive")
    u = simulate(scn.to_problem(), ctrl).u
    other = {"DRILLCTL_NO_AOT": "1"} if aot.which() == aot.AOT else {}
    res = subprocess.run([sys.executable, "-c", _UNPICKLE, str(path)], input=pickle.dumps(ctrl), capture_output=True,
                         timeout=300, env={**os.environ, **other})
    assert res.returncode == 0, res.stderr.decode()
    head, _, data = res.stdout.partition(b"\n")
    assert head.decode().split() == ["True", aot.JIT]
    np.testing.assert_array_equal(np.load(io.BytesIO(data)), u)


@pytest.mark.skipif(aot.current_path() is None, reason="no current build (make install runs drillctl compile)")
@pytest.mark.skipif(not sys.platform.startswith("linux"), reason="the helpers are forked on Linux only")
def test_a_run_and_a_sweep_with_a_damaged_build_say_so_and_use_numbas_jit(tmp_path):
    """A copy of the package whose build is cut short (a damaged file crashes the process that
    loads it: the run's simulation helper, the sweep's workers die of a bus error): the run and
    a two-worker sweep still end well, on numba's JIT in their own process, say which file to
    rebuild, and run.json and each point.json say numba-jit."""
    pkg = tmp_path / "pkg"
    shutil.copytree(ROOT / "drillctl", pkg / "drillctl")
    build = pkg / "drillctl" / "core" / "__pycache__" / aot.current_path().name
    build.write_bytes(build.read_bytes()[:1000])
    sweep = tmp_path / "s.yaml"
    sweep.write_text(json.dumps({"kind": "sweep", "name": "d", "base": str(ROOT / "scenarios" / "single_friction.yaml"),
                                 "controllers": ["lqg"], "set": {"duration": 0.3},
                                 "grid": [{"name": "g", "path": "noise.variance", "values": [0.0, 1.0, 2.0]}]}))
    for args in (["run", str(ROOT / "scenarios" / "single_friction.yaml"), "--set", "duration=1.0", "--out", "run"],
                 ["sweep", str(sweep), "--jobs", "2", "--no-plots", "--out", "sweep"]):
        res = subprocess.run([sys.executable, "-m", "drillctl", *args, "--quiet", "--no-progress"], cwd=tmp_path,
                             env={**os.environ, "PYTHONPATH": str(pkg)}, capture_output=True, text=True, timeout=300)
        assert res.returncode == 0, res.stderr
        assert f"the ahead-of-time kernels {build} do not load" in res.stderr
    assert json.loads((tmp_path / "run" / "run.json").read_text())["kernels"] == aot.JIT
    points = list((tmp_path / "sweep").rglob("point.json"))
    assert len(points) == 3 and all(json.loads(p.read_text())["kernels"] == aot.JIT for p in points)
