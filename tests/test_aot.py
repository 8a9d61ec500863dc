"""The kernels compiled ahead of time (:mod:`drillctl.core.aot`, ``drillctl compile``): a build
gives the bits numba's JIT gives on every shipped scenario, it is built for exactly the one
specialisation the simulation calls, a build that no longer matches its sources, compiler or
CPU is not used, and a run records which kernels computed it."""
from __future__ import annotations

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


@pytest.fixture(scope="module")
def built(tmp_path_factory):
    """A copy of the kernels' sources in a folder of its own, with a build beside it (the
    layout of ``drillctl/core``); ``aot`` reads that folder while the fixture is used."""
    here = tmp_path_factory.mktemp("core")
    for name in set(aot._SOURCES) | set(_compiled_from()):
        shutil.copy(aot._HERE / name, here / name)
    path = aot.build(here / "__pycache__")
    return here, path


@pytest.fixture
def in_folder(built, monkeypatch):
    """``aot`` looks for its sources and builds in the fixture's folder."""
    here, _ = built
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
    res = subprocess.run([sys.executable, "-m", "drillctl", "compile", "--check"], capture_output=True, text=True,
                         timeout=60)
    assert res.returncode == (0 if aot.current_path() else 1), res.stdout + res.stderr
    assert ("ahead-of-time kernels: " + str(aot.current_path() or "none current")) in res.stdout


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
