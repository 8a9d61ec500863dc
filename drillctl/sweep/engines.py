"""Where sweep points are computed: in this process, in local worker processes, or on Dask.

Each engine calls ``on_done(task, record, error)`` once per point as it finishes: ``record``
when the point was written, ``error`` when its worker failed (the point is then not written,
and a rerun tries it again). KeyboardInterrupt propagates after the workers are stopped.
"""
from __future__ import annotations

import os
import signal
import threading
from contextlib import contextmanager
from pathlib import Path
from typing import Callable, Iterable, Iterator

from ..errors import SweepError
from ..run import interrupts
from .point import PointRecord, PointTask, compute_point, remove_partial, run_point, write_point

__all__ = ["ENGINES", "check_engine", "sweep_folder", "OnDone", "DaskEngine", "run_engine", "cpu_count",
           "start_methods", "PRELOAD", "compute_on_worker"]

ENGINES = ("local", "dask")
OnDone = Callable[[PointTask, "PointRecord | None", "BaseException | None"], None]

#: what the fork server imports once, before it forks the workers: what a worker runs (the
#: scenario schema, the core, h5py's writers) and numba with the kernels' module
PRELOAD = ["drillctl.sweep.point", "drillctl.io.traces", "drillctl.plant.kernels"]


def check_engine(engine: str, scheduler: str | None, jobs: int | None) -> None:
    """SweepError for an engine, scheduler or job count that cannot be used (before any work)."""
    if engine not in ENGINES:
        raise SweepError(f"--engine {engine!r}: choose one of {', '.join(ENGINES)}")
    if scheduler is not None and engine != "dask":
        raise SweepError("--scheduler needs --engine dask")
    if jobs is not None and jobs < 1:
        raise SweepError(f"--jobs {jobs}: need at least 1")


def cpu_count() -> int:
    """The CPUs this process may run on."""
    return len(os.sched_getaffinity(0)) if hasattr(os, "sched_getaffinity") else (os.cpu_count() or 1)


def start_methods() -> tuple[str, ...]:
    """The multiprocessing start methods a local sweep can use here, the default first:
    ``forkserver`` where the platform has it, else ``spawn`` (never ``fork``: the sweep's
    process may hold threads)."""
    import multiprocessing as mp

    return tuple(m for m in ("forkserver", "spawn") if m in mp.get_all_start_methods())


def _run_serial(tasks: Iterable[PointTask], out_dir: str, on_done: OnDone) -> None:
    for t in tasks:
        try:
            rec = run_point(t, out_dir)
        except Exception as err:                # as a pool worker's failure; Ctrl-C propagates
            interrupts.check()
            on_done(t, None, err)
        else:
            on_done(t, rec, None)


def _init_worker() -> None:
    """Worker initializer. Ctrl-C reaches the whole process group; the sweep's process handles
    it and stops the workers, so they do not each print a KeyboardInterrupt traceback. A worker
    ends itself (SIGTERM) when the sweep's process is gone, killed before it could stop its
    workers (:func:`multiprocessing.parent_process`). Then a short warm-up run loads the
    compiled kernels, so that no timed controller call pays for it."""
    import multiprocessing as mp

    signal.signal(signal.SIGINT, signal.SIG_IGN)
    parent = mp.parent_process()
    if parent is not None:
        def orphaned() -> None:
            parent.join()
            os.kill(os.getpid(), signal.SIGTERM)

        threading.Thread(target=orphaned, daemon=True, name="drillctl-parent-watch").start()
    from ..run.scenario import warm_up_kernels

    warm_up_kernels()


def _pool(jobs: int, start_method: str | None):
    """``jobs`` worker processes, started with ``start_method`` (default: the first of
    :func:`start_methods`); the fork server imports :data:`PRELOAD` once for all of them."""
    import multiprocessing as mp
    from concurrent.futures import ProcessPoolExecutor

    method = start_method or start_methods()[0]
    ctx = mp.get_context(method)
    if method == "forkserver":
        ctx.set_forkserver_preload(PRELOAD)
    return ProcessPoolExecutor(max_workers=jobs, mp_context=ctx, initializer=_init_worker)


def _run_processes(tasks: Iterable[PointTask], out_dir: str, jobs: int, on_done: OnDone,
                   start_method: str | None = None) -> None:
    """Run the points in a pool of ``jobs`` processes, each of which computes and writes its
    points and sends back only the records. The pool holds one point per worker at a time:
    the others wait here, as data, so that Ctrl-C or a worker's death has only the points
    being computed to clean up.

    When a worker dies, the pool stops its other workers too: of the points they were
    computing, those whose point.json is there were written to the end and are left as
    finished (the summary reads them from disk), the others are reported failed with the pool's
    error (a rerun tries them again), and this process computes the rest. On Ctrl-C (or any
    exception) the workers are stopped and the points they had begun are cleaned up (their
    finished files are written by rename: complete or absent)."""
    import multiprocessing as mp
    from concurrent.futures import FIRST_COMPLETED, wait
    from concurrent.futures.process import BrokenProcessPool

    from .plan import point_dir

    todo = _Lookahead(tasks)                             # made as they are needed (a streamed plan)
    if not todo:
        return
    before = set(mp.active_children())
    ex = _pool(jobs, start_method)
    running: dict = {}                                   # future -> task
    broken: BaseException | None = None
    try:
        while (todo or running) and broken is None:
            while todo and len(running) < jobs:
                with interrupts.held():                  # a worker being started is not cut in two
                    fut = ex.submit(run_point, todo.peek(), out_dir)
                running[fut] = todo.pop()
            done, _ = wait(running, return_when=FIRST_COMPLETED)
            for fut in done:
                try:
                    rec = fut.result()
                except BrokenProcessPool as err:         # a worker died: the pool is gone
                    broken = err
                    continue
                except Exception as err:                 # the point's own failure
                    on_done(running.pop(fut), None, err)
                else:
                    on_done(running.pop(fut), rec, None)
    except BaseException:                                # interrupted, or on_done failed
        _stop(ex, before)
        remove_partial(Path(out_dir), [t.point_id for t in running.values()])
        raise
    if broken is None:
        ex.shutdown(wait=True)
        return
    _stop(ex, before)
    lost = [t for t in running.values() if not (point_dir(Path(out_dir), t.point_id) / "point.json").exists()]
    remove_partial(Path(out_dir), [t.point_id for t in lost])
    for task in lost:
        on_done(task, None, broken)
    _run_serial(todo.rest(), out_dir, on_done)


class _Lookahead:
    """The tasks of an iterable one at a time, with the next one at hand (``peek``) before it
    is taken (``pop``): a task is taken only once a worker has it."""

    _END = object()

    def __init__(self, tasks: Iterable[PointTask]):
        self._it = iter(tasks)
        self._next = next(self._it, self._END)

    def __bool__(self) -> bool:
        return self._next is not self._END

    def peek(self) -> PointTask:
        return self._next

    def pop(self) -> PointTask:
        task, self._next = self._next, next(self._it, self._END)
        return task

    def rest(self) -> Iterator[PointTask]:
        while self:
            yield self.pop()


def _stop(ex, before: set) -> None:
    """Drop the points not yet begun and stop the workers that run the others
    (ProcessPoolExecutor stops no running call: its workers are this process's children that
    were not there before it, :func:`multiprocessing.active_children`)."""
    import multiprocessing as mp

    ex.shutdown(wait=False, cancel_futures=True)
    for proc in set(mp.active_children()) - before:
        proc.terminate()
    ex.shutdown(wait=True)


#: what a Dask worker's import failure tells the user to do (each worker imports the module
#: itself: drillctl uploads nothing to the workers)
WORKER_PATH_FIX = "start the workers with that package's folder on their PYTHONPATH"


def _user_modules(scenario: dict) -> list[str]:
    """The modules of the scenario's ``kind: python`` controllers (``package.module`` of the class)."""
    ctrls = scenario.get("controllers") if isinstance(scenario, dict) else None
    return [str(c.get("class", c.get("class_", ""))).partition(":")[0] for c in ctrls or []
            if isinstance(c, dict) and c.get("kind") == "python"]


def _unimportable(modules: list[str]) -> tuple[str, BaseException] | None:
    """The first module that this process cannot import (as :func:`drillctl.controllers.user.import_class`
    does: its current folder first on sys.path), with the ImportError."""
    import importlib
    import sys

    cwd = os.getcwd()
    added = cwd not in sys.path
    if added:
        sys.path.insert(0, cwd)
    try:
        for module in modules:
            try:
                importlib.import_module(module)
            except ImportError as err:
                return module, err
            except KeyboardInterrupt:
                raise
            except BaseException:   # it imports but raises (sys.exit included): the point's own error says so
                continue
    finally:
        if added:
            sys.path.remove(cwd)
    return None


def compute_on_worker(task: PointTask):
    """:func:`compute_point` as a Dask worker runs it: a point that fails because a user's
    controller module cannot be imported on this worker fails naming the worker, the module, the
    worker's folder and the fix (the module is importable where the sweep was planned)."""
    try:
        return compute_point(task)
    except Exception as err:
        missing = _unimportable(_user_modules(task.scenario))
        if missing is None:
            raise
        from distributed import get_worker

        try:
            where = f"worker {get_worker().address}"
        except ValueError:          # pragma: no cover - not on a worker
            where = "this process"
        module, why = missing
        raise SweepError(f"{where}: cannot import {module!r} ({why}): {WORKER_PATH_FIX} "
                         f"(PYTHONPATH=/path/to/project dask worker ...; this worker's folder: {os.getcwd()})") from err


#: [s] the most a connection to a Dask scheduler may take, handshake included
DASK_CONNECT_TIMEOUT = 30.0
#: [s] after connecting: the most fetching a finished point's outcome, or closing the
#: connection, may take
DASK_OP_TIMEOUT = 60.0
#: [s] how long points may wait with no Dask worker to compute them (the workers died, or none
#: was started) before the sweep gives up; the finished points are kept
DASK_NO_WORKER_TIMEOUT = 120.0
#: points submitted ahead per Dask worker (the rest of a streamed plan waits as data, unmade)
DASK_WINDOW = 4
#: [s] how often the sweep looks at the scheduler while it waits for the next point
_DASK_POLL = 2.0


def _connect(client_cls, scheduler: str):
    """``Client(scheduler)`` within :data:`DASK_CONNECT_TIMEOUT` seconds, or TimeoutError: Dask's
    own ``timeout`` bounds the TCP connect, not the handshake, so a listener that accepts the
    connection and never answers would hang the sweep for good. The attempt runs in a daemon
    thread, which a process that gives up does not wait for."""
    import threading

    done = threading.Event()
    result: dict = {}

    def attempt() -> None:
        try:
            result["client"] = client_cls(scheduler, timeout="20s")
        except BaseException as err:   # noqa: BLE001 - handed to the caller
            result["error"] = err
        done.set()

    threading.Thread(target=attempt, name="drillctl-dask-connect", daemon=True).start()
    if not done.wait(DASK_CONNECT_TIMEOUT):
        raise TimeoutError(f"no answer within {DASK_CONNECT_TIMEOUT:g} s (is it a Dask scheduler?)")
    if "error" in result:
        raise result["error"]
    return result["client"]


class DaskEngine:
    """A connection to a Dask cluster: the scheduler at ``scheduler``, or a LocalCluster of
    ``jobs`` workers. Connecting happens here, before anything is written, so an address that
    is wrong (or not a Dask scheduler) is an InputError that leaves no file behind."""

    def __init__(self, scheduler: str | None, jobs: int):
        try:
            from distributed import Client, LocalCluster
        except ImportError:  # pragma: no cover - depends on the install
            raise SweepError("--engine dask needs dask.distributed: pip install 'drillctl[dask]'") from None
        self.cluster, self.scheduler = None, scheduler
        if scheduler is None:
            self.cluster = LocalCluster(n_workers=jobs, threads_per_worker=1, processes=True,
                                        dashboard_address=None)
            self.client = Client(self.cluster)
            return
        try:
            self.client = _connect(Client, scheduler)
        except Exception as err:         # refused, timed out, or something that is not Dask
            interrupts.check()
            raise SweepError(f"--scheduler {scheduler}: cannot connect to a Dask scheduler there "
                             f"({type(err).__name__}: {str(err)[:200]})") from None

    def run(self, tasks: Iterable[PointTask], out_dir: str, on_done: OnDone) -> None:
        """The workers compute (they need no disk shared with this process) and return the
        outcomes; this process writes each point as it arrives. At most :data:`DASK_WINDOW`
        points per worker (counted every few seconds) are submitted ahead, so a streamed plan is
        read as it is needed."""
        import time

        todo = _Lookahead(tasks)
        pending: dict = {}                      # future -> task
        window = {"size": 0, "at": -1e9}        # workers come and go (batch jobs start late)

        def fill() -> None:
            if time.monotonic() - window["at"] > _DASK_POLL:
                window["size"] = DASK_WINDOW * max(1, len(self.client.nthreads()))   # every worker
                window["at"] = time.monotonic()
            while todo and len(pending) < window["size"]:
                fut = self.client.submit(compute_on_worker, todo.peek(), pure=False)
                pending[fut] = todo.pop()

        try:
            fill()
            for fut in self._completed(pending):
                task = pending.pop(fut)
                try:
                    rec = write_point(out_dir, task, fut.result(timeout=DASK_OP_TIMEOUT))
                except ImportError as err:      # the worker could not even load drillctl's function
                    interrupts.check()
                    on_done(task, None, SweepError(
                        f"a Dask worker cannot import {err.name or err} ({type(err).__name__}: {err}): install "
                        f"drillctl (the same version) in the workers' environment, and for a user's controller "
                        f"{WORKER_PATH_FIX}"))
                except Exception as err:
                    interrupts.check()
                    on_done(task, None, err)
                else:
                    on_done(task, rec, None)
                fut.release()
                fill()
        except BaseException:
            self.client.cancel(list(pending))
            raise

    def _completed(self, pending: dict):
        """The futures of ``pending`` as they finish (the caller removes each and may add more),
        like ``distributed.as_completed``, but never waiting for good: SweepError when the
        connection to the scheduler is lost, or when no worker has been there for
        :data:`DASK_NO_WORKER_TIMEOUT` seconds."""
        import time

        from distributed import wait

        since = None
        while pending:
            try:
                done, _ = wait(list(pending), timeout=_DASK_POLL, return_when="FIRST_COMPLETED")
            except TimeoutError:
                done = set()
            yield from [f for f in done if f in pending]
            if done or not pending:
                since = None
                continue
            interrupts.check()
            if self.client.status != "running":
                raise SweepError(f"lost the connection to the Dask scheduler {self.address} "
                                 f"({self.client.status}); the finished points are kept, rerun to resume")
            if self.client.scheduler_info().get("workers"):
                since = None
            elif since is None:
                since = time.monotonic()
            elif time.monotonic() - since > DASK_NO_WORKER_TIMEOUT:
                raise SweepError(f"no Dask worker at {self.address} for {DASK_NO_WORKER_TIMEOUT:g} s, "
                                 f"{len(pending)} points waiting; start workers (dask worker "
                                 f"{self.address}) and rerun: the finished points are kept")

    @property
    def address(self) -> str:
        return self.scheduler or "the LocalCluster"

    def close(self) -> None:
        """Close the connection (and the LocalCluster), each within :data:`DASK_OP_TIMEOUT`."""
        try:
            self.client.close(timeout=DASK_OP_TIMEOUT)
        except Exception:               # noqa: BLE001 - closing: nothing more to do with it
            pass
        if self.cluster is not None:
            self.cluster.close(timeout=DASK_OP_TIMEOUT)


def run_engine(engine: str | DaskEngine, tasks: Iterable[PointTask], out_dir: str, jobs: int,
               on_done: OnDone, *, start_method: str | None = None) -> None:
    """Compute and write ``tasks`` (a list, or an iterable read as workers need them) in
    ``jobs`` processes: ``local`` (this process when ``jobs`` is 1, else worker processes
    started with ``start_method``: see :func:`start_methods`) or on a connected :class:`DaskEngine`."""
    if isinstance(tasks, list):
        if not tasks:
            return
        jobs = min(jobs, len(tasks))
    if isinstance(engine, DaskEngine):
        engine.run(tasks, out_dir, on_done)
    elif jobs == 1:
        _run_serial(tasks, out_dir, on_done)
    else:
        _run_processes(tasks, out_dir, jobs, on_done, start_method)


def _remove_leftovers(out: Path) -> None:
    """Temporary files of writers that were killed (we hold the folder's lock: no live writer
    owns them); every finished file is written by rename, so it is complete or absent."""
    import shutil

    for tmp in [*out.glob(".*.tmp"), *out.glob("points/*/.*.tmp")]:
        if tmp.is_dir() and not tmp.is_symlink():       # a point queue an earlier drillctl left
            shutil.rmtree(tmp, ignore_errors=True)
        else:
            tmp.unlink(missing_ok=True)


def cannot_write(out, err: OSError):
    """The SweepError (exit 2) of a file of the sweep's folder ``out`` that cannot be written
    (a full disk, a folder where a file belongs), naming the file: the finished points are on disk."""
    from ..errors import SweepError

    name = err.filename2 or err.filename         # os.replace(tmp, name): the file it was to become
    return SweepError(f"cannot write into {out}: {err.strerror or err}{f' ({name})' if name else ''}; "
                      "the finished points are kept, rerun the same command once it can be written")


@contextmanager
def sweep_folder(plan, engine: str, scheduler: str | None, jobs: int, connect: bool = True) -> Iterator[tuple]:
    """The sweep's output folder, ready to be written, and its engine: (engine or connected
    :class:`~drillctl.sweep.engines.DaskEngine`, folder). Checked writable and the sweep's own
    before anything (Dask connected first, when ``connect``: a wrong address leaves no file),
    created, locked (one sweep writes a folder at a time), rid of killed writers' temporary
    files, and given its sweep.json; on the way out the Dask connection is closed and the lock
    released. An OSError of the folder's files (not Dask's) becomes SweepError (exit 2)."""
    from ..errors import SweepError
    from ..io.folder import FolderLock, check_sweep_folder, check_writable_folder
    from .layout import write_sweep_json

    out = check_writable_folder(plan.out_dir)
    # a variant of the sweep (--set, --sweep-set) never writes into the sweep's folder, nor the reverse
    check_sweep_folder(out, plan.study.name, changes=plan.study.changes)
    runner = DaskEngine(scheduler, jobs) if engine == "dask" and connect else engine
    lock = FolderLock.of(out)
    try:
        try:
            out.mkdir(parents=True, exist_ok=True)
        except OSError as err:
            raise SweepError(f"cannot create {out}: {err.strerror or err}") from None
        lock.acquire()
        _remove_leftovers(out)
        write_sweep_json(plan)
        yield runner, out
    except (ConnectionError, TimeoutError):     # Dask's, a closed pipe: not the folder's
        raise
    except OSError as err:                      # a file of the folder that cannot be written (a full
        # disk, a folder where a file belongs): the user's environment; every finished point is on disk
        raise cannot_write(out, err) from None
    finally:
        if isinstance(runner, DaskEngine):
            runner.close()
        lock.release()
