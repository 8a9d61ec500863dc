"""Helpers of the fault-injection tests (tests/cli/test_faults.py): drillctl in a subprocess of its
own session, signalled at a chosen moment; what a results folder holds; which processes of a
session are still alive; a "full disk" for a child process."""
from __future__ import annotations

import json
import os
import re
import resource
import signal
import subprocess
import sys
import threading
import time
from pathlib import Path
from typing import Callable

import h5py
import pandas as pd
import psutil

DRILLCTL = Path(sys.executable).with_name("drillctl")
TIMEOUT = 120.0          # generous: the machine may be busy with other test runs
IMPORT_TRACE = "import time:"                 # the lines of Python's -X importtime
ENTRY_IMPORTED = re.compile(rb"\| +drillctl\.cli\n")  # ... the one for the entry point's package


# ---------------------------------------------------------------- a drillctl subprocess

#: the signals the tests send to a child (Ctrl-C, a hang-up, a polite kill)
SENT_SIGNALS = (signal.SIGINT, signal.SIGHUP, signal.SIGTERM)


def default_signals() -> None:
    """A ``preexec_fn``: the child starts with the default disposition of every signal the tests
    send, unblocked. A test run started in the background (``cmd &``, ``nohup``) has SIGINT and
    SIGHUP ignored, and an ignored disposition survives exec: the child would not see the
    Ctrl-C (Python installs its KeyboardInterrupt handler only where SIGINT is not ignored) and
    would run to the end. Every test that signals a child starts it with this."""
    for sig in SENT_SIGNALS:
        signal.signal(sig, signal.SIG_DFL)
    signal.pthread_sigmask(signal.SIG_UNBLOCK, SENT_SIGNALS)


def with_default_signals(preexec_fn: Callable[[], None] | None = None) -> Callable[[], None]:
    """:func:`default_signals`, then ``preexec_fn`` (if any)."""
    if preexec_fn is None:
        return default_signals

    def pre() -> None:
        default_signals()
        preexec_fn()
    return pre


class Cli:
    """``drillctl ARGS`` in its own session (so its process group can be signalled and cleaned
    up), with the default disposition of the signals tests send (:func:`default_signals`, then
    ``preexec_fn``), stdout and stderr collected by threads while it runs. Use as a context
    manager: on exit, whatever is left of its session is killed."""

    def __init__(self, args: list[str], cwd: Path, preexec_fn: Callable[[], None] | None = None,
                 module: bool = False, trace_imports: bool = False):
        self.args = [*((sys.executable, "-m", "drillctl") if module else (str(DRILLCTL),)), *map(str, args)]
        self.t0 = time.monotonic()
        # with ``trace_imports``, Python's own import trace (-X importtime) on stderr tells when
        # the entry point is reached (:meth:`entered`); :attr:`stderr` leaves its lines out
        self.trace_imports, self._entered = trace_imports, False
        env = {**os.environ, **({"PYTHONPROFILEIMPORTTIME": "1"} if trace_imports else {})}
        self.proc = subprocess.Popen(self.args, cwd=cwd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, env=env,
                                     start_new_session=True, preexec_fn=with_default_signals(preexec_fn))
        self.pid = self.proc.pid
        self._out: list[bytes] = []
        self._err: list[bytes] = []
        self._threads = [threading.Thread(target=self._pump, args=(s, buf), daemon=True)
                         for s, buf in ((self.proc.stdout, self._out), (self.proc.stderr, self._err))]
        for t in self._threads:
            t.start()
        self.signalled_at: float | None = None    # seconds after the start, None: not sent

    @staticmethod
    def _pump(stream, buf: list[bytes]) -> None:
        for chunk in iter(lambda: stream.read1(65536), b""):
            buf.append(chunk)

    @property
    def stdout(self) -> str:
        return b"".join(self._out).decode(errors="replace")

    @property
    def stderr(self) -> str:
        text = b"".join(self._err).decode(errors="replace")
        return "".join(line for line in text.splitlines(keepends=True) if not line.startswith(IMPORT_TRACE))

    def entered(self) -> bool:
        """Whether the interpreter has started, run ``site`` and is about to call the entry point:
        the import-trace line of :mod:`drillctl.cli` (written when that light package, which
        holds ``main``, is imported; the console script and ``python -m drillctl`` call it next).
        Needs ``trace_imports``; once seen, remembered (the trace grows to ~100 kB)."""
        if not self.trace_imports:
            raise ValueError("Cli.entered needs Cli(..., trace_imports=True)")
        self._entered = self._entered or ENTRY_IMPORTED.search(b"".join(self._err)) is not None
        return self._entered

    def wait_for(self, cond: Callable[[], bool], timeout: float = TIMEOUT) -> bool:
        """Poll ``cond`` (every ms) until it holds (True) or the process has exited (False)."""
        deadline = time.monotonic() + timeout
        while not cond():
            if self.proc.poll() is not None:
                return cond()
            if time.monotonic() > deadline:
                raise AssertionError(f"{self.args}: condition not reached within {timeout} s")
            time.sleep(0.001)
        return True

    def send(self, sig: int, group: bool = True) -> bool:
        """Send ``sig`` to the process group (or the process only); False if it had exited."""
        if self.proc.poll() is not None:
            return False
        try:
            (os.killpg if group else os.kill)(self.pid, sig)
        except ProcessLookupError:
            return False
        self.signalled_at = time.monotonic() - self.t0
        return True

    def finish(self, timeout: float = TIMEOUT) -> int:
        """Wait for the exit; the return code (negative: killed by that signal)."""
        try:
            rc = self.proc.wait(timeout=timeout)
        except subprocess.TimeoutExpired:
            raise AssertionError(f"{self.args} still running after {timeout} s\n{self.describe()}") from None
        for t in self._threads:
            t.join(timeout=10)
        return rc

    def describe(self) -> str:
        return (f"command: {' '.join(self.args)}\nreturn code: {self.proc.returncode}"
                f"{'' if self.signalled_at is None else f' (signalled {self.signalled_at:.3f} s after start)'}\n"
                f"--- stdout (tail) ---\n{self.stdout[-2500:]}\n--- stderr (tail) ---\n{self.stderr[-4000:]}")

    def __enter__(self) -> "Cli":
        return self

    def __exit__(self, *exc) -> None:
        kill_session(self.pid)
        if self.proc.poll() is None:
            self.proc.wait(timeout=30)
        for t in self._threads:
            t.join(timeout=10)
        for s in (self.proc.stdout, self.proc.stderr):
            s.close()


def run_cli(args: list[str], cwd: Path, preexec_fn: Callable[[], None] | None = None) -> Cli:
    """``drillctl ARGS`` to the end (its session cleaned up after)."""
    with Cli(args, cwd, preexec_fn) as c:
        c.finish()
    return c


# ---------------------------------------------------------------- processes

def _alive(p: psutil.Process) -> bool:
    try:
        return p.status() != psutil.STATUS_ZOMBIE
    except psutil.Error:
        return False


def session_processes(sid: int) -> list[psutil.Process]:
    """Live processes of session ``sid`` (the drillctl process started with
    start_new_session=True and everything it spawned; multiprocessing workers do not leave
    the session)."""
    out = []
    for p in psutil.process_iter():
        try:
            if p.pid != os.getpid() and os.getsid(p.pid) == sid and _alive(p):
                out.append(p)
        except (ProcessLookupError, PermissionError, psutil.Error):
            continue
    return out


def processes_mentioning(text: str) -> list[psutil.Process]:
    """Live processes (not this one) whose command line or working folder contains ``text``."""
    out = []
    for p in psutil.process_iter():
        try:
            if p.pid == os.getpid() or not _alive(p):
                continue
            if text in " ".join(p.cmdline()) or text in p.cwd():
                out.append(p)
        except psutil.Error:
            continue
    return out


def leftover_processes(sid: int, text: str, within: float) -> list[str]:
    """Processes of session ``sid`` or mentioning ``text`` still alive ``within`` seconds from
    now (polled; empty as soon as none is left), described for a failure message."""
    deadline = time.monotonic() + within
    while True:
        procs = {p.pid: p for p in [*session_processes(sid), *processes_mentioning(text)]}
        if not procs or time.monotonic() > deadline:
            break
        time.sleep(0.05)
    desc = []
    for p in procs.values():
        try:
            desc.append(f"pid {p.pid} ppid {p.ppid()} {p.status()}: {' '.join(p.cmdline())[:200]}")
        except psutil.Error:
            pass
    return desc


def kill_session(sid: int) -> None:
    """SIGKILL the process group ``sid`` and any other live process of that session."""
    try:
        os.killpg(sid, signal.SIGKILL)
    except (ProcessLookupError, PermissionError):
        pass
    for p in session_processes(sid):
        try:
            p.kill()
        except psutil.Error:
            pass


# ---------------------------------------------------------------- a full disk

def disk_full(limit: int) -> Callable[[], None]:
    """A ``preexec_fn``: files the child (and its children) write cannot grow past ``limit``
    bytes; a write beyond fails with EFBIG ("File too large") instead of killing it with
    SIGXFSZ. Tests run as root, and root writes into read-only folders, so a file-size
    limit is the honest way to make writes fail here."""
    def pre() -> None:
        signal.signal(signal.SIGXFSZ, signal.SIG_IGN)
        resource.setrlimit(resource.RLIMIT_FSIZE, (limit, limit))
    return pre


# ---------------------------------------------------------------- what a folder holds

def snapshot(folder: Path) -> dict[str, bytes] | None:
    """Every file under ``folder`` (relative path -> bytes); None when it does not exist."""
    if not folder.exists():
        return None
    return {str(p.relative_to(folder)): p.read_bytes() for p in sorted(folder.rglob("*")) if p.is_file()}


def leftovers(parent: Path, name: str) -> list[str]:
    """What a run of ``parent/name`` may leave beside it or in it when it is not cleaned up:
    staging and old folders, the lock, temporary files (anywhere under ``parent``)."""
    found = [*parent.glob(f".{name}.staging-*"), *parent.glob(f".{name}.old-*"),
             *parent.glob(f".{name}.lock"), *parent.rglob("*.tmp")]
    return sorted(str(p.relative_to(parent)) for p in found)


def controllers_in_h5(path: Path) -> list[str]:
    """The controller groups of a traces.h5 (raises when it cannot be read), each checked to
    hold its time, x and Jx arrays."""
    with h5py.File(path, "r") as h5:
        names = list(h5.keys())
        for g in names:
            n = len(h5[g]["time"][()])
            assert n > 0 and len(h5[g]["Jx"][()]) == n and h5[g]["x"].shape[0] == n, f"{path}:{g}"
    return names


def run_problems(folder: Path, controllers: list[str]) -> list[str]:
    """Why ``folder`` is not one complete run of ``controllers`` (empty: it is)."""
    if not folder.is_dir():
        return [f"{folder} does not exist"]
    probs = []
    try:
        listed = json.loads((folder / "run.json").read_text())["files"]
    except (OSError, ValueError, KeyError) as err:
        return [f"{folder}/run.json unreadable: {err!r}"]
    probs += [f"{folder}/{n} listed in run.json is missing" for n in listed if not (folder / n).is_file()]
    return probs + _traces_and_summary_problems(folder, controllers, "")


def _traces_and_summary_problems(d: Path, controllers, label: str) -> list[str]:
    """traces.h5 and summary.csv of ``d`` readable and holding exactly ``controllers``."""
    probs = []
    try:
        got = controllers_in_h5(d / "traces.h5")
        if sorted(got) != sorted(controllers):
            probs.append(f"{label}traces.h5 holds {got}, expected {controllers}")
    except Exception as err:                                  # noqa: BLE001 - reported
        probs.append(f"{label}traces.h5 unreadable: {err!r}")
    try:
        s = pd.read_csv(d / "summary.csv")
        if sorted(s["controller"]) != sorted(controllers):
            probs.append(f"{label}summary.csv rows {list(s['controller'])}, expected {controllers}")
    except Exception as err:                                  # noqa: BLE001 - reported
        probs.append(f"{label}summary.csv unreadable: {err!r}")
    return probs


def numbers(csv: Path, drop: tuple[str, ...]) -> pd.DataFrame:
    """A summary.csv without its timing columns."""
    df = pd.read_csv(csv, keep_default_na=False)
    return df.drop(columns=[c for c in drop if c in df.columns]).reset_index(drop=True)


def same_numbers(a: Path, b: Path, drop: tuple[str, ...]) -> str:
    """'' when the two summary.csv agree exactly apart from ``drop``; else the difference."""
    try:
        pd.testing.assert_frame_equal(numbers(a, drop), numbers(b, drop), check_exact=True)
    except AssertionError as err:
        return f"{a} differs from {b}: {err}"
    return ""


def sweep_point_problems(out: Path) -> list[str]:
    """Points of the sweep folder ``out`` that have point.json but no complete, readable
    summary.csv and traces.h5 of the controllers named in point.json."""
    probs = []
    for meta in sorted(out.glob("points/*/point.json")):
        d = meta.parent
        try:
            ctrls = json.loads(meta.read_text())["controllers"]
        except (OSError, ValueError, KeyError) as err:
            probs.append(f"{d.name}: point.json unreadable: {err!r}")
            continue
        probs += _traces_and_summary_problems(d, ctrls, f"{d.name}: ")
    return probs


def start_sweep_and_wait_for_a_point(path: Path, out: Path, cwd: Path, jobs: int) -> subprocess.Popen:
    """Start `drillctl sweep` in its own process group, with the default disposition of the
    signals a test sends (also when this test run was started in the background); return once
    a point has finished."""
    proc = subprocess.Popen([str(DRILLCTL), "sweep", str(path), "--out", str(out), "--jobs", str(jobs),
                             "--no-progress", "--no-plots"], cwd=cwd, start_new_session=True,
                            stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, preexec_fn=default_signals)
    deadline = time.monotonic() + 60
    while not list(out.glob("points/*/point.json")):
        if proc.poll() is not None:
            raise AssertionError(proc.stderr.read().decode())
        if time.monotonic() >= deadline:
            proc.kill()
            proc.wait(timeout=30)
            raise AssertionError("no point finished within 60 s")
        time.sleep(0.01)
    return proc
