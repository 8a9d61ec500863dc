"""Helper processes started at the start of a command, before its heavy imports, so that their
own start-up (importing matplotlib, loading numba's cache) runs on another CPU while this
process parses its input: ``drillctl run`` forks a simulation helper (it simulates the
controllers) and a figure helper (it draws the figures); ``drillctl sweep`` starts the fork
server its workers are forked from (:func:`start_sweep_server`).

Linux only: elsewhere nothing is started and the callers do the work themselves. A helper is
forked while this process holds no Python thread and little memory (the command line and numpy,
which every helper needs: no numba, pandas or matplotlib yet; the threads OpenBLAS may hold are
stopped across the fork by OpenBLAS itself). It ignores Ctrl-C (the command handles it and
stops the helper, as it stops sweep workers) and dies with this process (PR_SET_PDEATHSIG),
also when this process is killed. A helper that was started but is not used is stopped by
:func:`stop_all`. Standard library only (numpy is imported by name).
"""
from __future__ import annotations

import importlib
import os
import signal
import sys
from contextlib import contextmanager
from typing import Any, Iterator

__all__ = ["terminate_executor", "can_fork", "die_with_parent", "Helper", "start", "take", "stop_all", "started",
           "start_run_helpers", "start_sweep_server", "sweep_server", "finish_multiprocessing", "cpu_count",
           "FIGURES", "SIMULATOR", "SWEEP_SERVER", "HELPER_NICE"]

# what the commands start, named (not imported: this module sits below them)
FIGURES = "drillctl.figures.background:serve"          # draws a run's figures
SIMULATOR = "drillctl.runner:serve_simulations"         # simulates a run's controllers
# what a sweep's fork server imports: its own start (drillctl.sweep.server), what its workers run
SWEEP_SERVER = ("drillctl.sweep.server", "drillctl.sweep.engines")

#: the niceness of the ``drillctl run`` helper on the shorter path to the end, for good (an
#: unprivileged process cannot lower it again; what it forks inherits it): the three processes
#: need more CPU than 2 CPUs give while they start, and the one on the longer path should get it
#: first. With numba's JIT (~0.3 s of CPU to load) that is the simulation, so the figure helper
#: runs at this niceness; with kernels built ahead of time (:mod:`drillctl.core.aot`) it is the
#: figure helper's matplotlib (~0.4 s of CPU), so the simulation helper does. Measured by hand,
#: interleaved on 2 CPUs, both ways round for both kinds of kernels (docs/development.md); 5, 10
#: and 19 alike.
HELPER_NICE = 10

_helpers: dict[str, "Helper"] = {}
_server: dict[str, bool] = {}          # "started": the sweep's fork server was started for this command


def can_fork() -> bool:
    """Whether helpers are forked here: on Linux, from a process that runs no other thread
    (a fork copies only the calling thread, and a lock another one held stays locked in the
    child); ``DRILLCTL_NO_PREFORK=1`` turns it off."""
    import threading

    return (sys.platform.startswith("linux") and hasattr(os, "fork") and threading.active_count() == 1
            and not os.environ.get("DRILLCTL_NO_PREFORK"))


def die_with_parent(parent: int) -> None:
    """This process gets SIGTERM when ``parent`` dies (Linux: PR_SET_PDEATHSIG); elsewhere a
    daemon thread polls the parent's pid."""
    try:
        import ctypes

        libc = ctypes.CDLL(None, use_errno=True)
        if libc.prctl(1, signal.SIGTERM, 0, 0, 0) == 0:      # PR_SET_PDEATHSIG = 1
            if os.getppid() != parent:                        # it died before prctl
                os._exit(1)
            return
    except (OSError, AttributeError):  # pragma: no cover - not Linux
        pass
    import threading
    import time

    def watch() -> None:  # pragma: no cover - not Linux
        while os.getppid() == parent:
            time.sleep(1.0)
        os._exit(1)

    threading.Thread(target=watch, daemon=True).start()


def _call(target: str, *args: Any) -> Any:
    """Call ``"package.module:function"`` (imported here, in the helper, by name: this module
    sits below everything it starts)."""
    mod, _, fn = target.partition(":")
    return getattr(importlib.import_module(mod), fn)(*args)


class Helper:
    """A forked child that runs ``target(conn)`` (``"module:function"``) and exits; ``conn`` is
    its end of a pipe to this process (:meth:`send`, :meth:`recv`)."""

    def __init__(self, target: str):
        from multiprocessing.connection import Pipe

        here, there = Pipe()
        parent = os.getpid()
        pid = os.fork()
        if pid == 0:                                         # the helper
            code = 1
            try:
                here.close()
                signal.signal(signal.SIGINT, signal.SIG_IGN)
                die_with_parent(parent)
                _call(target, there)
                code = 0
            except BaseException:                            # it reports its own failures
                pass
            finally:
                os._exit(code)                               # nothing of the parent's to flush or run
        there.close()
        self.pid: int | None = pid
        self.conn = here

    def send(self, obj: Any) -> bool:
        """Send ``obj``; False when the helper is gone or ``obj`` cannot be pickled (then
        nothing was sent)."""
        import pickle

        try:
            self.conn.send(obj)
            return True
        except (OSError, ValueError, pickle.PicklingError, TypeError, AttributeError):
            return False

    def recv(self) -> Any:
        """The helper's next message (EOFError when it is gone)."""
        return self.conn.recv()

    def close(self) -> None:
        """Stop the helper (SIGTERM) and wait until it has exited (with whatever it started)."""
        if self.pid is None:
            return
        pid, self.pid = self.pid, None
        try:
            os.kill(pid, signal.SIGTERM)
        except ProcessLookupError:
            pass
        while True:
            try:
                os.waitpid(pid, 0)
                break
            except ChildProcessError:
                break
            except InterruptedError:  # pragma: no cover - retried by Python itself
                continue
        self.conn.close()


def start(name: str, target: str) -> None:
    """Fork the helper ``name`` running ``target`` (nothing where :func:`can_fork` is false)."""
    if can_fork() and name not in _helpers:
        _helpers[name] = Helper(target)


def take(name: str) -> Helper | None:
    """The helper ``name`` started for this command (the caller closes it), or None."""
    return _helpers.pop(name, None)


def start_sweep_server() -> None:
    """Start the fork server of a local sweep's workers (multiprocessing's ``forkserver``,
    :func:`sweep_server`) now, so that it imports numba and loads the compiled kernels on
    another CPU while this process reads the sweep file and plans: the workers are forked from
    it, warm, and this process, which only hands out the points, loads no kernels at all (one
    load for the whole sweep instead of one per process). The server is a fresh interpreter
    (spawned; started, like the other helpers, only from a process that runs no other thread:
    it dies when the thread that started it ends), with Ctrl-C ignored (the sweep stops its
    workers itself) and tied to this process (it imports :data:`SWEEP_SERVER`, the first of
    which makes it die with this process; its workers die with it). Nothing on platforms
    without fork or with ``DRILLCTL_NO_PREFORK=1``; started once per process."""
    if _server or not can_fork():
        return
    import multiprocessing as mp
    from multiprocessing import forkserver

    mp.set_forkserver_preload(list(SWEEP_SERVER))
    # inherited by the server, its workers and multiprocessing's resource tracker: Ctrl-C is the
    # sweep's to handle; and when a terminal's hang-up kills the sweep, the server and the workers
    # die with it (PR_SET_PDEATHSIG) while the tracker lives on to remove the pool's named
    # semaphores (killed by the hang-up too, it left them in /dev/shm)
    previous = {sig: signal.signal(sig, signal.SIG_IGN) for sig in (signal.SIGINT, signal.SIGHUP)}
    try:
        forkserver.ensure_running()
    finally:
        for sig, handler in previous.items():
            signal.signal(sig, handler)
    _server["started"] = True


def sweep_server() -> bool:
    """Whether the workers of this command's local sweep are forked from the fork server
    (:func:`start_sweep_server` was called for it): then they use the ``forkserver``
    multiprocessing context."""
    return bool(_server)


def stop_all() -> None:
    """Stop every helper started but not taken; forget the sweep's fork server (which lives on,
    idle, until this process exits, and serves the next sweep of this process)."""
    while _helpers:
        _helpers.popitem()[1].close()
    _server.clear()


def terminate_executor(ex) -> None:
    """Drop the queued calls of the ProcessPoolExecutor ``ex`` and stop its workers, running
    calls included (the executor has no public way to stop a running call); return once its
    thread has let go of its queues, whose named semaphores (spawn and forkserver workers) are
    then released, not reported leaked by multiprocessing's resource tracker when this process
    leaves with os._exit."""
    procs = list((getattr(ex, "_processes", None) or {}).values())
    manager = getattr(ex, "_executor_manager_thread", None)
    ex.shutdown(wait=False, cancel_futures=True)
    for proc in procs:
        proc.terminate()
    for proc in procs:
        proc.join(timeout=10)
    if manager is not None:
        manager.join(timeout=10)


def finish_multiprocessing() -> None:
    """What multiprocessing does when an interpreter exits normally and ``os._exit`` (which the
    command leaves with) skips: run its exit finalizers, which remove its temporary folder (the
    sweep's fork server listens on a socket in ``$TMPDIR/pymp-*``, which each sweep left behind)
    and release what its queues still hold. Nothing when multiprocessing was never imported."""
    util = sys.modules.get("multiprocessing.util")
    if util is not None:
        util._run_finalizers()          # what multiprocessing's own atexit hook runs first


def cpu_count() -> int:
    """The CPUs this process may use (a local sweep's default number of processes)."""
    return len(os.sched_getaffinity(0)) if hasattr(os, "sched_getaffinity") else (os.cpu_count() or 1)


def _numpy_then_fork() -> bool:
    """Whether helpers are forked here (:func:`can_fork`); if so numpy, which each of them
    imports, is imported first (~0.05 s), once for all."""
    if not can_fork():
        return False
    importlib.import_module("numpy")
    return True


def start_run_helpers(figures: bool) -> None:
    """The helpers of ``drillctl run``: the simulation helper and (``figures``) the figure helper."""
    if _numpy_then_fork():
        start("simulator", SIMULATOR)
        if figures:
            start("figures", FIGURES)


@contextmanager
def started(run: bool = False, figures: bool = False, sweep: bool = False) -> Iterator[None]:
    """Start the helpers of ``drillctl run`` (``run``; the figure helper only with ``figures``)
    or the fork server of a local sweep's workers (``sweep``) now (those the executable started
    already are kept); on leaving, stop whatever the command did not take."""
    if run:
        start_run_helpers(figures)
    if sweep:
        start_sweep_server()
    try:
        yield
    finally:
        stop_all()
