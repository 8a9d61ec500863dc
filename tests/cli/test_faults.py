"""Fault injection: `drillctl run` and `drillctl sweep` in subprocesses, interrupted (SIGINT to the
process group, as a terminal's Ctrl-C), killed (SIGKILL), run twice at once, and writing to a full
disk. What must hold every time: a results folder holds one complete run (the previous one or the
new one, never a mix), no half-written file is left under a final name, no worker outlives its
sweep, and the next run cleans up and gives the same numbers as an uninterrupted one.

Every moment is a seeded-random delay after an anchor that is polled for (the start, the staging
folder, a file in it, a line of output, the first finished sweep point), so each test interrupts
the same phase of the work on every run.
"""
from __future__ import annotations

import os
import shutil
import signal
import time
from contextlib import ExitStack
from dataclasses import dataclass
from pathlib import Path
from typing import Callable

import numpy as np
import pandas as pd
import pytest
import yaml
from faultlib import (
    TIMEOUT,
    Cli,
    disk_full,
    kill_session,
    leftover_processes,
    leftovers,
    numbers,
    run_cli,
    run_problems,
    same_numbers,
    snapshot,
    start_sweep_and_wait_for_a_point,
    sweep_point_problems,
)

ROOT = Path(__file__).resolve().parents[2]
CONTROLLERS = ["adaptive", "lqg"]
RUN_TIMING = ("ctrl_us",)
SWEEP_TIMING = ("ctrl_us", "wall_s")
SEED = 20261214


@dataclass(frozen=True)
class Moment:
    """Signal ``delay`` seconds after ``anchor`` is reached: ``start`` (the process started),
    ``entry`` (the interpreter has started and imported drillctl, whose entry point comes next),
    ``staging`` (its staging folder exists), ``staging/<file>`` (that file is complete in the
    staging folder), ``stdout:<text>`` (the output shows that text)."""

    label: str
    anchor: str
    delay: float
    previous: bool = False       # D holds a previous complete run before this one


_rng = np.random.default_rng(SEED)
# `run` of two_frictions for 6 s on this 2-core machine (measured): start-up (imports) until
# ~0.45 s; the staging folder at ~0.6 s; then the first simulate call loads the numba cache
# (~0.24 s, interleaved with the first steps), the simulations (~0.08 s) and traces.h5; then
# cost_control.png (~0.35 s) and errors.png (~0.2 s); the swap at ~1.5 s; the summary is
# printed and the interpreter exits at ~1.7 s.
RUN_SIGINT = [
    Moment("startup", "entry", float(_rng.uniform(0.0, 0.30))),
    Moment("numba-cache-load", "staging", float(_rng.uniform(0.0, 0.20)), previous=True),
    Moment("simulation", "staging", float(_rng.uniform(0.20, 0.30))),
    Moment("figure-cost-control", "staging/summary.csv", float(_rng.uniform(0.0, 0.15)), previous=True),
    # the first figure is released as the second one starts (~0.01-0.06 s after it is saved)
    Moment("figure-switch", "staging/cost_control.png", float(_rng.uniform(0.015, 0.045))),
    Moment("figure-errors", "staging/cost_control.png", float(_rng.uniform(0.08, 0.15)), previous=True),
    Moment("after-it-wrote-everything", "stdout:wrote ", float(_rng.uniform(0.0, 0.03)), previous=True),
]
RUN_SIGKILL = [
    Moment("numba-cache-load", "staging", float(_rng.uniform(0.0, 0.20))),
    Moment("after-traces", "staging/traces.h5", float(_rng.uniform(0.0, 0.05))),
    Moment("figure-cost-control", "staging/summary.csv", float(_rng.uniform(0.0, 0.25))),
    Moment("figure-errors", "staging/cost_control.png", float(_rng.uniform(0.0, 0.10))),
]
# `sweep` of N_POINTS points of 0.5 s (~0.035 s each; so many that the computing phase is long
# enough to hit): the first point is done ~0.8 s after the start, the last ~1.2 s (--jobs 1) /
# ~0.65 s (--jobs 2: both workers, forked from the fork server, start at once) later; the delays
# run from the first finished point and stay inside the computing phase (or the test says so)
N_POINTS = 36
N_SMALL = 4          # the full-disk sweep: its first points
SWEEP_SIGINT = [(jobs, float(d)) for jobs, lo, hi in ((1, 0.0, 0.8), (2, 0.3, 0.6))
                for d in _rng.uniform(lo, hi, size=2)]
SWEEP_SIGKILL = [float(d) for d in _rng.uniform(0.3, 0.6, size=2)]
SWEEP_DONE = Moment("after-it-finished", f"stdout:ran {N_POINTS} points", float(_rng.uniform(0.0, 0.03)))


# ---------------------------------------------------------------- fixtures

@dataclass(frozen=True)
class Refs:
    scenario: Path      # two_frictions, 6 s
    new: Path           # an uninterrupted run of it
    old: Path           # a complete run of the 4 s variant: "the previous run" of a folder
    sweep: Path         # a sweep file of N_POINTS points
    sweep_ref: Path     # an uninterrupted run of it (--jobs 1)
    sweep_small: Path   # its first N_SMALL points


@pytest.fixture(scope="module")
def refs(tmp_path_factory) -> Refs:
    d = tmp_path_factory.mktemp("refs")
    scn = yaml.safe_load((ROOT / "scenarios" / "two_frictions.yaml").read_text())
    scn["duration"] = 6.0
    scenario = d / "tf.yaml"
    scenario.write_text(yaml.safe_dump(scn, sort_keys=False))
    base = yaml.safe_load((ROOT / "scenarios" / "single_friction.yaml").read_text())
    base["duration"] = 0.5
    (d / "base.yaml").write_text(yaml.safe_dump(base, sort_keys=False))
    sweeps = []
    for name, n in (("sweep.yaml", N_POINTS), ("sweep_small.yaml", N_SMALL)):
        sweeps.append(d / name)       # the same seed and first values: the same first points
        sweeps[-1].write_text(yaml.safe_dump({
            "kind": "sweep", "name": "faults", "base": str(d / "base.yaml"), "seed": 7,
            "grid": [{"name": "g", "path": "noise.variance", "values": [5.0 * k for k in range(n)]}]}))
    sweep = sweeps[0]
    jobs = [["run", scenario, "--out", d / "new"],
            ["run", scenario, "--out", d / "old", "--set", "duration=4"],
            ["sweep", sweep, "--out", d / "sweep_ref", "--jobs", "1"]]
    with ExitStack() as stack:                                           # at once: 2 CPUs
        clis = [stack.enter_context(Cli([*args, "--no-progress"], d)) for args in jobs]
        for c in clis:
            assert c.finish() == 0, c.describe()
    return Refs(scenario, d / "new", d / "old", sweep, d / "sweep_ref", sweeps[1])


# ---------------------------------------------------------------- helpers

def _anchor(anchor: str, cli: Cli, out: Path):
    staging = out.parent / f".{out.name}.staging-{cli.pid}"
    if anchor == "start":
        return lambda: True
    if anchor == "entry":
        return cli.entered
    if anchor == "staging":
        return staging.exists
    if anchor.startswith("staging/"):
        return (staging / anchor.split("/", 1)[1]).exists
    if anchor.startswith("stdout:"):
        text = anchor.split(":", 1)[1]
        return lambda: text in cli.stdout
    raise ValueError(anchor)


def _inode(path: Path) -> int | None:
    try:
        return path.stat().st_ino
    except FileNotFoundError:
        return None


def _signal_at(cli: Cli, m: Moment, out: Path, sig: int, swap_note: bool = True) -> tuple[str, bool]:
    """Wait for the moment and send ``sig`` to the group. Returns a note (when it was sent, or
    why not) and whether the new run had been swapped in (``out`` is another folder than
    before) just before the signal was sent."""
    ino = _inode(out)
    name = signal.Signals(sig).name
    if not cli.wait_for(_anchor(m.anchor, cli, out)):
        return f"note: exited before {m.anchor!r}; {name} not sent", True
    time.sleep(m.delay)
    now = _inode(out)
    swapped = now is not None and now != ino
    if not cli.send(sig):
        return f"note: exited before the signal; {name} not sent", True
    note = f"{name} sent {cli.signalled_at:.3f} s after the start"
    if swap_note:
        note += ", after the new run was swapped in" if swapped else ", before the new run was swapped in"
    return note, swapped


def _state(out: Path, before: dict | None, refs: Refs) -> str:
    """What ``out`` holds: absent / the previous run / a complete new run / something else."""
    now = snapshot(out)
    if now is None:
        return "absent"
    if now == before:
        return "the previous run (byte for byte)"
    probs = run_problems(out, CONTROLLERS)
    if not probs and not same_numbers(out / "summary.csv", refs.new / "summary.csv", RUN_TIMING):
        return "a complete new run"
    return f"neither the previous nor a complete new run: {sorted(now)}; {probs}"


def _no_traceback(cli: Cli) -> list[str]:
    out = cli.stdout + cli.stderr
    return ((["a Python traceback reached the user"] if "Traceback (most recent call last)" in out else [])
            + (["multiprocessing's resource tracker warned the user"] if "resource_tracker" in out else []))


# ---------------------------------------------------------------- drillctl run: Ctrl-C

def _in_make_test(values: list, keep: Callable) -> list:
    """pytest params of ``values``, those ``keep`` does not take marked slow: `make test`
    interrupts each kind of work at a few moments, `make test-slow` at all of them."""
    return [pytest.param(*(v if isinstance(v, tuple) else (v,)), marks=() if keep(v) else pytest.mark.slow)
            for v in values]


@pytest.mark.parametrize("m", _in_make_test(RUN_SIGINT, lambda m: m.label in ("startup", "simulation",
                                                                              "after-it-wrote-everything")),
                         ids=[m.label for m in RUN_SIGINT])
def test_run_ctrl_c_leaves_the_previous_run_or_none(m: Moment, refs, tmp_path):
    out = tmp_path / "D"
    if m.previous:
        shutil.copytree(refs.old, out)
    before = snapshot(out)
    with Cli(["run", refs.scenario, "--out", out, "--force", "--no-progress"], tmp_path,
             trace_imports=m.anchor == "entry") as c:
        note, swapped = _signal_at(c, m, out, signal.SIGINT)
        rc = c.finish()
    problems = []
    state = _state(out, before, refs)
    if rc == 1:
        problems.append("exit 1 (a controller failed) after Ctrl-C")
    elif rc == -signal.SIGINT:
        problems.append("killed by SIGINT (return code -2): the interrupt was not handled by drillctl")
    elif rc not in (0, 130):
        problems.append(f"exit {rc}, expected 130 (or 0 if it had finished)")
    if rc == 130:
        if "interrupted" not in c.stdout + c.stderr:
            problems.append("exit 130 but the output does not say 'interrupted'")
        if state != ("absent" if before is None else "the previous run (byte for byte)"):
            problems.append(f"exit 130 but {out.name} is {state}")
    elif rc == 0 and state != "a complete new run":
        problems.append(f"exit 0 but {out.name} is {state}")
    elif rc == 0 and not swapped:
        problems.append("exit 0: the Ctrl-C came before the new run was complete and was ignored "
                        "(the run went on and finished)")
    elif state not in ("absent", "the previous run (byte for byte)", "a complete new run"):
        problems.append(f"{out.name} is {state}")
    problems += _no_traceback(c)
    if left := leftovers(tmp_path, out.name):
        problems.append(f"left behind: {left}")
    assert not problems, "\n".join([f"moment {m}", note, f"{out.name} afterwards: {state}", *problems,
                                    c.describe()])


@pytest.mark.parametrize("delay", _in_make_test([0.010, 0.050, 0.100], lambda d: d == 0.050),
                         ids=["10ms", "50ms", "100ms"])
@pytest.mark.parametrize("module", [False, True], ids=["drillctl", "python-m-drillctl"])
def test_ctrl_c_while_the_command_loads_is_interrupted_130(module: bool, delay: float, refs, tmp_path):
    """A Ctrl-C 10, 50 and 100 ms after the entry point is called (the console script and
    ``python -m drillctl``): the command's modules (typer, numpy, scipy, numba, ...) are still
    being imported, so before the fix this was a KeyboardInterrupt traceback and death by SIGINT.
    What runs before the entry point (the interpreter's start-up and ``site``) is out of any
    program's reach (docs/usage.md): the moment is counted from the entry point."""
    out = tmp_path / "D"
    with Cli(["run", refs.scenario, "--out", out, "--no-progress"], tmp_path, module=module, trace_imports=True) as c:
        assert c.wait_for(c.entered), c.describe()
        time.sleep(delay)
        assert c.send(signal.SIGINT, group=False), c.describe()
        rc = c.finish()
    assert rc == 130, c.describe()
    assert c.stderr.strip() == "interrupted", c.describe()
    assert c.stdout == "", c.describe()
    assert not out.exists() and not leftovers(tmp_path, out.name), c.describe()


# ---------------------------------------------------------------- drillctl run: SIGKILL

@pytest.mark.slow
def test_run_sigkill_during_force_rerun_keeps_the_previous_run_and_next_run_cleans_up(refs, tmp_path):
    out = tmp_path / "D"
    shutil.copytree(refs.old, out)
    before = snapshot(out)
    problems, notes = [], []
    args = ["run", refs.scenario, "--out", out, "--force", "--no-progress"]
    for m in RUN_SIGKILL:
        with Cli(args, tmp_path) as c:
            notes.append(_signal_at(c, m, out, signal.SIGKILL)[0])
            rc = c.finish()
            staging = out.parent / f".{out.name}.staging-{c.pid}"
            state = _state(out, before, refs)
            if rc == -signal.SIGKILL and staging.exists():      # killed before the swap
                if state != "the previous run (byte for byte)":
                    problems.append(f"{m.label}: killed before the swap, but {out.name} is {state}")
            elif state == "a complete new run":                 # killed (or done) after the swap
                notes.append(f"{m.label}: rc {rc}, the swap had happened; {out.name} is the new run")
                before = snapshot(out)
            else:
                problems.append(f"{m.label}: rc {rc}, staging {'present' if staging.exists() else 'gone'}, "
                                f"{out.name} is {state}\n{c.describe()}")
    notes.append(f"left by the kills: {leftovers(tmp_path, out.name)}")
    with Cli(args, tmp_path) as c:
        rc = c.finish()
    if rc != 0:
        problems.append(f"the rerun exited {rc}\n{c.describe()}")
    problems += [f"after the rerun: {p}" for p in run_problems(out, CONTROLLERS)]
    if diff := same_numbers(out / "summary.csv", refs.new / "summary.csv", RUN_TIMING):
        problems.append(diff)
    if left := leftovers(tmp_path, out.name):
        problems.append(f"the rerun left: {left}")
    assert not problems, "\n".join([*notes, *problems])


# ---------------------------------------------------------------- drillctl run: one writer at a time

def test_run_into_a_finished_run_without_force_exits_2_and_changes_nothing(refs, tmp_path):
    out = tmp_path / "D"
    shutil.copytree(refs.old, out)
    before = snapshot(out)
    c = run_cli(["run", refs.scenario, "--out", out, "--no-progress"], tmp_path)
    assert c.proc.returncode == 2, c.describe()
    assert "--force" in c.stderr, c.describe()
    assert snapshot(out) == before
    assert not leftovers(tmp_path, out.name)
    assert not _no_traceback(c), c.describe()


def test_two_concurrent_runs_into_one_folder_one_is_refused(refs, tmp_path):
    out = tmp_path / "D"
    args = ["run", refs.scenario, "--out", out, "--no-progress"]
    with Cli([*args, "--set", "duration=15"], tmp_path) as first:
        staging = out.parent / f".{out.name}.staging-{first.pid}"
        in_simulation = lambda: staging.exists() and not (staging / "traces.h5").exists()  # noqa: E731
        assert first.wait_for(in_simulation), first.describe()
        second = run_cli(args, tmp_path)
        first_still_writing = staging.exists()
        rc1 = first.finish()
    assert first_still_writing, "test premise: the first run finished before the second was refused"
    assert second.proc.returncode == 2, second.describe()
    assert "being written by" in second.stderr, second.describe()
    assert f"pid {first.pid}" in second.stderr, second.describe()
    assert rc1 == 0, first.describe()
    assert not run_problems(out, CONTROLLERS)
    assert not leftovers(tmp_path, out.name)


# ---------------------------------------------------------------- drillctl run: a full disk

@pytest.mark.parametrize("previous", [False, pytest.param(True, marks=pytest.mark.slow)],     # ~10 s: slow
                         ids=["first-run", "over-a-previous-run"])
def test_run_on_a_full_disk_fails_cleanly_and_a_rerun_succeeds(previous, refs, tmp_path):
    out = tmp_path / "D"
    if previous:
        shutil.copytree(refs.old, out)
    before = snapshot(out)
    args = ["run", refs.scenario, "--out", out, "--force", "--no-progress"]
    # traces.h5 of this run is ~600 kB, the figures ~90 kB: writing traces.h5 hits the limit
    c = run_cli(args, tmp_path, preexec_fn=disk_full(100_000))
    problems = []
    if c.proc.returncode == 0:
        problems.append("exit 0 although traces.h5 could not be written")
    elif c.proc.returncode < 0:
        problems.append(f"killed by signal {-c.proc.returncode} ({signal.Signals(-c.proc.returncode).name})")
    problems += _no_traceback(c)
    if snapshot(out) != before:
        problems.append(f"{out.name} changed: {_state(out, before, refs)}")
    if left := leftovers(tmp_path, out.name):
        problems.append(f"left behind: {left}")
    again = run_cli(args, tmp_path)
    if again.proc.returncode != 0:
        problems.append(f"the rerun without the limit exited {again.proc.returncode}\n{again.describe()}")
    else:
        problems += [f"after the rerun: {p}" for p in run_problems(out, CONTROLLERS)]
        if diff := same_numbers(out / "summary.csv", refs.new / "summary.csv", RUN_TIMING):
            problems.append(diff)
    if left := leftovers(tmp_path, out.name):
        problems.append(f"the rerun left: {left}")
    assert not problems, "\n".join([*problems, "--- the run on the full disk ---", c.describe()])


# ---------------------------------------------------------------- drillctl sweep

def _sweep_rerun_problems(refs: Refs, out: Path, cwd: Path, jobs: int) -> list[str]:
    """Rerun the sweep into ``out``: exit 0, the numbers of the uninterrupted sweep, nothing
    left behind."""
    c = run_cli(["sweep", refs.sweep, "--out", out, "--jobs", str(jobs), "--no-progress"], cwd)
    if c.proc.returncode != 0:
        return [f"the rerun exited {c.proc.returncode}\n{c.describe()}"]
    probs = [f"after the rerun: {p}" for p in sweep_point_problems(out)]
    if diff := same_numbers(out / "summary.csv", refs.sweep_ref / "summary.csv", SWEEP_TIMING):
        probs.append(diff)
    if left := leftovers(out.parent, out.name):
        probs.append(f"the rerun left: {left}")
    return probs


@pytest.mark.parametrize("jobs, delay", _in_make_test(SWEEP_SIGINT, lambda v: v == next(w for w in SWEEP_SIGINT
                                                                                       if w[0] == 2)),
                         ids=[f"jobs{j}-{d:.2f}s" for j, d in SWEEP_SIGINT])
def test_sweep_ctrl_c_keeps_complete_points_stops_workers_and_resumes(jobs, delay, refs, tmp_path):
    out = tmp_path / "out"
    proc = start_sweep_and_wait_for_a_point(refs.sweep, out, tmp_path, jobs)
    try:
        time.sleep(delay)
        sent = proc.poll() is None
        if sent:
            os.killpg(proc.pid, signal.SIGINT)           # Ctrl-C: the whole process group
        _, err = proc.communicate(timeout=TIMEOUT)
        err = err.decode(errors="replace")
        survivors = leftover_processes(proc.pid, str(tmp_path), within=5.0)
    finally:
        kill_session(proc.pid)
        if proc.poll() is None:
            proc.wait(timeout=30)
    rc = proc.returncode
    problems = []
    if rc not in (0, 130):
        problems.append(f"exit {rc}, expected 130 (or 0 if it had finished)")
    if rc == 130 and "interrupted" not in err:
        problems.append("exit 130 but stderr does not say 'interrupted'")
    if "Traceback (most recent call last)" in err:
        problems.append("a Python traceback reached the user")
    problems += sweep_point_problems(out)
    if tmp := sorted(str(p.relative_to(out)) for p in out.rglob("*.tmp")):
        problems.append(f"temporary files left: {tmp}")
    if survivors:
        problems.append(f"processes alive 5 s after the sweep exited: {survivors}")
    done = len(list(out.glob("points/*/point.json")))
    problems += _sweep_rerun_problems(refs, out, tmp_path, jobs)
    assert not problems, "\n".join([f"--jobs {jobs}, SIGINT {delay:.3f} s after the first point "
                                    f"({'sent' if sent else 'not sent: it had finished'}); rc {rc}; "
                                    f"{done}/{N_POINTS} points finished", *problems, f"stderr:\n{err[-3000:]}"])


@pytest.mark.slow
def test_sweep_ctrl_c_after_it_finished_exits_0_or_130(refs, tmp_path):
    # the moment `run` is tested at last ("after-it-wrote-everything"), for a sweep: every point
    # and the summary are written and reported, the interpreter is exiting
    out = tmp_path / "out"
    with Cli(["sweep", refs.sweep, "--out", out, "--jobs", "2", "--no-progress"], tmp_path) as c:
        note, _ = _signal_at(c, SWEEP_DONE, out, signal.SIGINT, swap_note=False)
        rc = c.finish()
        survivors = leftover_processes(c.pid, str(tmp_path), within=5.0)
    problems = []
    if rc == -signal.SIGINT:
        problems.append("killed by SIGINT (return code -2): the interrupt was not handled by drillctl")
    elif rc not in (0, 130):
        problems.append(f"exit {rc}, expected 0 (it had finished) or 130")
    problems += _no_traceback(c)
    if survivors:
        problems.append(f"processes alive 5 s after the sweep exited: {survivors}")
    if diff := same_numbers(out / "summary.csv", refs.sweep_ref / "summary.csv", SWEEP_TIMING):
        problems.append(diff)
    if left := leftovers(tmp_path, out.name):
        problems.append(f"left behind: {left}")
    assert not problems, "\n".join([note, *problems, c.describe()])


@pytest.mark.slow
@pytest.mark.parametrize("delay", SWEEP_SIGKILL, ids=[f"{d:.2f}s" for d in SWEEP_SIGKILL])
def test_sweep_sigkill_of_the_parent_takes_its_workers_down_and_resumes(delay, refs, tmp_path):
    out = tmp_path / "out"
    proc = start_sweep_and_wait_for_a_point(refs.sweep, out, tmp_path, jobs=2)
    try:
        time.sleep(delay)
        assert proc.poll() is None, "test premise: the sweep finished before the kill"
        os.kill(proc.pid, signal.SIGKILL)                 # the parent only, not its group
        proc.wait(timeout=TIMEOUT)
        survivors = leftover_processes(proc.pid, str(tmp_path), within=10.0)
    finally:
        kill_session(proc.pid)
        if proc.poll() is None:
            proc.wait(timeout=30)
    problems = []
    if survivors:
        problems.append(f"workers alive 10 s after their parent was killed: {survivors}")
    problems += sweep_point_problems(out)
    done = len(list(out.glob("points/*/point.json")))
    problems += _sweep_rerun_problems(refs, out, tmp_path, jobs=2)
    assert not problems, "\n".join([f"parent SIGKILLed {delay:.3f} s after the first point; "
                                    f"{done}/{N_POINTS} points finished", *problems])


@pytest.mark.slow
@pytest.mark.parametrize("jobs", [1, 2])
def test_sweep_on_a_full_disk_fails_cleanly_and_a_rerun_succeeds(jobs, refs, tmp_path):
    out = tmp_path / "out"
    args = ["sweep", refs.sweep_small, "--out", out, "--jobs", str(jobs), "--no-progress"]
    # each point's traces.h5 is ~76 kB; its summary.csv, point.json and the sweep's summary.csv
    # and sweep.json are a few kB: every point fails to write its traces
    with Cli(args, tmp_path, preexec_fn=disk_full(50_000)) as c:
        rc = c.finish()
        survivors = leftover_processes(c.pid, str(tmp_path), within=5.0)
    problems = []
    if rc == 0:
        problems.append("exit 0 although no point could be written")
    elif rc < 0:
        problems.append(f"killed by signal {-rc} ({signal.Signals(-rc).name})")
    problems += _no_traceback(c)
    if "Exception ignored" in c.stderr:
        problems.append("'Exception ignored in ...' messages reached the user")
    problems += sweep_point_problems(out)
    if written := list(out.glob("points/*/point.json")):
        problems.append(f"{len(written)} points written as finished although traces.h5 cannot be written")
    if tmp := sorted(str(p.relative_to(out)) for p in out.rglob("*.tmp")):
        problems.append(f"temporary files left: {tmp}")
    if survivors:
        problems.append(f"processes alive after the sweep exited: {survivors}")
    again = run_cli(args, tmp_path)
    if again.proc.returncode != 0:
        problems.append(f"the rerun without the limit exited {again.proc.returncode}\n{again.describe()}")
    else:
        problems += [f"after the rerun: {p}" for p in sweep_point_problems(out)]
        try:
            pd.testing.assert_frame_equal(numbers(out / "summary.csv", SWEEP_TIMING),
                                          numbers(refs.sweep_ref / "summary.csv", SWEEP_TIMING)
                                          .iloc[:N_SMALL * len(CONTROLLERS)], check_exact=True)
        except AssertionError as err:
            problems.append(f"the rerun's summary.csv differs from the uninterrupted sweep's: {err}")
    if left := leftovers(tmp_path, out.name):
        problems.append(f"the rerun left: {left}")
    assert not problems, "\n".join([*problems, "--- the sweep on the full disk ---", c.describe()])


# ---------------------------------------------------------------- drillctl sweep: a worker dies

_KILLER = '''
import os, signal, sys, time
sys.path.insert(0, {root!r})
from examples.pi_antiwindup import PIAntiWindup


class Killer(PIAntiWindup):
    """Kills the sweep worker that runs it (as a crash or the OOM killer would); slow in the
    sweep's own process. It runs in a process of its own (issue #23), whose parent is the
    process that runs the point: a worker, unless that is the sweep's process (the session's
    leader: the test starts drillctl in a session of its own)."""

    def _reset_impl(self, design):
        if os.getppid() != os.getsid(0):
            os.kill(os.getppid(), signal.SIGKILL)
            time.sleep(10)
        time.sleep(0.3)
        super()._reset_impl(design)
'''


@pytest.mark.slow
def test_sweep_worker_that_dies_is_reported_and_its_point_rerun(tmp_path):
    """Workers that die in a point: the points they took (the first, and the second when the
    other worker took one before the pool stopped it: with the fork server both workers start
    at once) are `worker_error` and not written, exit 1, no traceback; the sweep's own process
    computes every other point once the pool is broken, with the numbers of a one-process sweep;
    a rerun with one process computes the missing points only."""
    (tmp_path / "killer.py").write_text(_KILLER.format(root=str(ROOT)))
    base = yaml.safe_load((ROOT / "scenarios" / "single_friction.yaml").read_text())
    base.update(name="killer_base", duration=0.2,
                controllers=[{"name": "killer", "kind": "python", "class": "killer:Killer"}])
    base.pop("paper", None)
    (tmp_path / "base.yaml").write_text(yaml.safe_dump(base, sort_keys=False))
    sweep = {"kind": "sweep", "name": "killer", "base": "base.yaml", "controllers": ["killer"],
             "grid": [{"name": "g", "path": "noise.variance", "values": [1.0, 2.0, 3.0, 4.0, 5.0, 6.0]}]}
    (tmp_path / "s.yaml").write_text(yaml.safe_dump(sweep, sort_keys=False))
    c = run_cli(["sweep", "s.yaml", "--out", "out", "--jobs", "2", "--no-progress", "--no-plots"], tmp_path)
    assert c.proc.returncode == 1, c.describe()
    assert "Traceback" not in c.stderr, c.describe()
    s = pd.read_csv(tmp_path / "out" / "summary.csv", keep_default_na=False)
    lost = [p for p, status in zip(s.point, s.status) if status != "ok"]
    assert lost in ([0], [0, 1]), c.describe()                  # each worker takes one point and dies
    assert dict(zip(s.point, s.status)) == {i: "worker_error" if i in lost else "ok" for i in range(6)}
    assert sweep_point_problems(tmp_path / "out") == []
    assert not any((tmp_path / "out" / "points" / s.point_id[i] / "point.json").exists() for i in lost)
    assert leftovers(tmp_path, "out") == []              # no temporary file or point queue left
    one = run_cli(["sweep", "s.yaml", "--out", "one", "--jobs", "1", "--no-progress", "--no-plots"], tmp_path)
    assert one.proc.returncode == 0, one.describe()
    again = run_cli(["sweep", "s.yaml", "--out", "out", "--jobs", "1", "--no-progress", "--no-plots"], tmp_path)
    assert again.proc.returncode == 0 and f"ran {len(lost)} point" in again.stdout, again.describe()
    pd.testing.assert_frame_equal(numbers(tmp_path / "out" / "summary.csv", SWEEP_TIMING),
                                  numbers(tmp_path / "one" / "summary.csv", SWEEP_TIMING), check_exact=True)
