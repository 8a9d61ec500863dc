"""Where sweep points are computed: in this process, in local worker processes, or on Dask.

Each engine calls ``on_done(task, record, error)`` once per point as it finishes: ``record``
when the point was written, ``error`` when its worker failed (the point is then not written,
and a rerun tries it again). KeyboardInterrupt propagates after the workers are stopped.
"""
from __future__ import annotations

import os
import signal
import struct
import sys
from pathlib import Path
from typing import Any, Callable

from .. import interrupts, prefork
from ..prefork import cpu_count
from ..errors import SweepError
from .point import PointRecord, PointTask, compute_point, remove_partial, run_point, write_point

__all__ = ["ENGINES", "OnDone", "DaskEngine", "run_engine", "cpu_count"]

ENGINES = ("local", "dask")
OnDone = Callable[[PointTask, "PointRecord | None", "BaseException | None"], None]


def _run_serial(tasks: list[PointTask], out_dir: str, on_done: OnDone) -> None:
    for t in tasks:
        try:
            rec = run_point(t, out_dir)
        except Exception as err:                # as a pool worker's failure; Ctrl-C propagates
            interrupts.check()
            on_done(t, None, err)
        else:
            on_done(t, rec, None)


def _init_worker(parent: int) -> None:
    """Worker initializer. Ctrl-C reaches the whole process group; the parent handles it and
    stops the workers, so they do not each print a KeyboardInterrupt traceback.

    A worker also exits without tearing down its modules (a few tenths of a second with numba,
    scipy and h5py loaded, which the end of the sweep would wait for): when it has returned a
    point, the point's files are complete, closed and renamed, so there is nothing left to
    clean up. Exit handlers registered after this one still run (they run first); those
    registered before it, while drillctl was imported (logging's, ...), are skipped: a worker
    has nothing for them to flush."""
    import atexit

    signal.signal(signal.SIGINT, signal.SIG_IGN)
    atexit.register(_exit_now)
    _die_with_parent(parent)


def _die_with_parent(parent: int) -> None:
    """A worker must not outlive the sweep that started it (killed with SIGKILL, it cannot stop
    its workers): :func:`drillctl.prefork.die_with_parent`."""
    prefork.die_with_parent(parent)


def _init_served() -> None:
    """Initializer of a worker forked from the sweep's fork server
    (:func:`drillctl.prefork.start_sweep_server`), which loaded the kernels already: as
    :func:`_init_worker`, tied to the server (which dies with the sweep:
    :mod:`drillctl.sweep.server`); then a short warm-up run, so that the pages the fork shares
    with the server are this worker's own before a controller is timed (milliseconds).

    Tied to the pid the server recorded, not to getppid(): if the server is gone already (the
    sweep died while this worker was forked), getppid() is 1 and the check that the parent is
    still there could never fail, leaving this worker waiting for work for ever."""
    from ..runner import warm_up_kernels
    from . import server

    _init_worker(server.PID)
    warm_up_kernels()


def _exit_now() -> None:
    for stream in (sys.stdout, sys.stderr):
        try:
            stream.flush()
        except Exception:               # closed or replaced
            pass
    os._exit(0)


#: a task is handed out with its scenario built (PointTask.prebuilt) when that pickles to at most
#: this many bytes (~3 KB for the paper's chain); a refined chain's problem is megabytes a point,
#: which the worker builds from the scenario's data (~1 KB) instead
BUILT_MAX_BYTES = 64 * 1024


def _task_pickle(task: PointTask) -> bytes:
    import pickle

    built = task.prebuilt()
    if built is not task:
        data = pickle.dumps(built, protocol=pickle.HIGHEST_PROTOCOL)
        if len(data) <= BUILT_MAX_BYTES:
            return data
    return pickle.dumps(task, protocol=pickle.HIGHEST_PROTOCOL)


class _Queue:
    """The points of a local sweep in one list that the processes take from both ends: the
    workers from the front, this process (when it computes too) from the back, each claim made
    under a lock on a small file that holds the two ends. So a worker takes its next point the
    moment it is free, with no word from this process, and the processes finish within one point
    of each other. The points themselves are pickled one after the other in a file beside it
    (each built first: :func:`_task_pickle`), with their offsets: a worker reads only those it
    takes. All live in the sweep's folder (which the sweep holds locked) in
    ``.queue-<pid>.tmp/``: removed at the end, and by the next sweep of the folder when this one
    was killed."""

    def __init__(self, tasks: list[PointTask], out_dir: str):
        import numpy as np

        self.dir = os.path.join(out_dir, f".queue-{os.getpid()}.tmp")
        self.ends = os.path.join(self.dir, "ends")
        self.tasks_file = os.path.join(self.dir, "tasks")
        try:
            os.makedirs(self.dir, exist_ok=True)
            offsets = [0]
            with open(self.tasks_file, "wb") as fh:
                for t in tasks:
                    offsets.append(offsets[-1] + fh.write(_task_pickle(t)))
            np.asarray(offsets, dtype="<i8").tofile(self.tasks_file + ".offsets")
            with open(self.ends, "wb") as fh:
                fh.write(struct.pack("<qq", 0, len(tasks)))
        except BaseException as err:
            self.close()
            if isinstance(err, OSError):                # as a point that cannot be written: the sweep stops
                raise SweepError(f"cannot write into {out_dir}: {err.strerror or err}; rerun the same "
                                 "command when there is room") from None
            raise

    @staticmethod
    def take(ends: str, front: bool) -> int | None:
        """The index of the next point from the front (or the back), or None when none is left."""
        import fcntl

        fd = os.open(ends, os.O_RDWR)
        try:
            fcntl.flock(fd, fcntl.LOCK_EX)
            lo, hi = struct.unpack("<qq", os.pread(fd, 16, 0))
            if lo >= hi:
                return None
            if front:
                index, lo = lo, lo + 1
            else:
                index = hi = hi - 1
            os.pwrite(fd, struct.pack("<qq", lo, hi), 0)
            return index
        finally:
            os.close(fd)                                # releases the lock

    def front(self) -> int:
        """How many points the workers have taken."""
        with open(self.ends, "rb") as fh:
            return struct.unpack("<qq", fh.read(16))[0]

    def close(self) -> None:
        import shutil

        shutil.rmtree(self.dir, ignore_errors=True)


_worker_offsets: dict[str, Any] = {}        # in a worker: where each point of its sweep is, by file


def _read_task(tasks_file: str, index: int) -> PointTask:
    import pickle

    import numpy as np

    offsets = _worker_offsets.get(tasks_file)
    if offsets is None:
        offsets = _worker_offsets[tasks_file] = np.fromfile(tasks_file + ".offsets", dtype="<i8")
    with open(tasks_file, "rb") as fh:
        fh.seek(int(offsets[index]))
        return pickle.loads(fh.read(int(offsets[index + 1] - offsets[index])))


def _run_next(ends: str, tasks_file: str, out_dir: str):
    """A worker's call: take the next point from the front of the queue and run it. Returns
    None when none is left, else ``(index, record, None)`` or ``(index, None, error)``."""
    index = _Queue.take(ends, front=True)
    if index is None:
        return None
    try:
        return index, run_point(_read_task(tasks_file, index), out_dir), None
    except Exception as err:                            # the caller reports it as this point's failure
        return index, None, err


def _check_the_build(broke: bool) -> None:
    """When the pool broke: a damaged build of the kernels may have killed the workers (see
    :func:`drillctl.runner.refuse_a_damaged_build`)."""
    if broke:
        from ..runner import refuse_a_damaged_build

        refuse_a_damaged_build()


def _run_processes(tasks: list[PointTask], out_dir: str, jobs: int, on_done: OnDone) -> None:
    """Run the points in ``jobs`` processes, one pool for the whole sweep. Each worker computes
    and writes its points and sends back only the records. On Linux, when ``drillctl sweep``
    started the fork server (:func:`drillctl.prefork.start_sweep_server`): ``jobs`` workers
    forked from it, warm, and this process only hands out the points (it loads no kernels).
    Else this process and ``jobs - 1`` spawned workers: this process computes while the
    workers start up.

    The points wait in a :class:`_Queue`: the pool gets one call per point, each of which takes
    the next point from the front when a worker runs it (so a call waiting in the pool holds no
    point); this process takes points from the back (with spawned workers) and runs them
    in-process. So no worker waits for this process. When a worker dies, the pool stops its
    other workers too: the points they had taken and not finished are reported with the pool's
    error (a rerun tries them again), and this process computes the rest."""
    import contextlib
    import queue

    points = _Queue(tasks, out_dir)                     # first: a sweep that cannot write it starts no pool
    ex = _pool(jobs, served := prefork.sweep_server())
    finished: queue.SimpleQueue = queue.SimpleQueue()   # pool futures, as they complete
    outstanding: set = set()                            # pool calls not yet reported
    reported: set[int] = set()                          # indices the workers reported
    pool_error: list[BaseException] = []

    def report(fut) -> None:
        outstanding.discard(fut)
        try:
            got = fut.result()
        except Exception as err:                        # the pool broke (a worker died, ...)
            pool_error.append(err)
            return
        if got is not None:
            index, rec, err = got
            reported.add(index)
            on_done(tasks[index], rec, err)

    def drain(block: bool) -> None:
        with contextlib.suppress(queue.Empty):
            fut = finished.get(block=block)
            while True:
                report(fut)
                fut = finished.get_nowait()

    def run_from_back() -> None:
        while (index := _Queue.take(points.ends, front=False)) is not None:
            drain(block=False)
            _run_serial([tasks[index]], out_dir, on_done)

    try:
        try:
            with interrupts.held():                     # the first calls start the workers: see _pool
                for _ in tasks:
                    fut = ex.submit(_run_next, points.ends, points.tasks_file, out_dir)
                    outstanding.add(fut)
                    fut.add_done_callback(finished.put)
        except Exception as err:                        # the pool broke already: this process does the rest
            pool_error.append(err)
        if not served:
            run_from_back()
        while outstanding:
            drain(block=True)
        _check_the_build(broke=bool(pool_error))
        run_from_back()                                 # what is left when the pool broke
        if lost := sorted(set(range(points.front())) - reported):
            _report_lost([tasks[i] for i in lost], ex, out_dir, on_done,
                         pool_error[0] if pool_error else RuntimeError("the worker stopped"))
    except BaseException:                               # interrupted, or on_done failed
        # the workers first: once they are stopped, none takes another point
        _stop_pool(ex, lambda: [tasks[i].point_id for i in set(range(points.front())) - reported], out_dir)
        raise
    finally:
        points.close()
    ex.shutdown(wait=True)      # all written; the workers exit at once (_exit_now): see _pool


def _pool(jobs: int, served: bool):
    """The workers of a sweep of ``jobs`` processes: ``jobs`` forked from the fork server the
    command started (``served``), else ``jobs - 1`` spawned now (never a fork of this process,
    which may hold threads by now). They are started by the first calls submitted, under
    :func:`drillctl.interrupts.held`: a worker whose start a Ctrl-C cut in two was not yet known
    to the pool, which could not stop it (it printed a traceback on finding the pool's queues
    removed); so Ctrl-C waits until they are started (with the fork server, until it has loaded
    the kernels: ~0.2 s; ~5 s while it compiles after installation). Shut down with
    ``wait=True`` (or :func:`drillctl.prefork.terminate_executor`): that releases the pool's
    named semaphores, which multiprocessing's resource tracker would else report leaked when
    this process leaves with os._exit."""
    import multiprocessing as mp
    from concurrent.futures import ProcessPoolExecutor

    if served:
        return ProcessPoolExecutor(max_workers=jobs, mp_context=mp.get_context("forkserver"),
                                   initializer=_init_served)
    return ProcessPoolExecutor(max_workers=jobs - 1, mp_context=mp.get_context("spawn"),
                               initializer=_init_worker, initargs=(os.getpid(),))


def _report_lost(lost: list[PointTask], ex, out_dir: str, on_done: OnDone, err: BaseException) -> None:
    """The points the workers had taken and not reported, when the pool broke (a worker died:
    ProcessPoolExecutor then stops the others too). Once every worker is gone, a point that was
    written to the end (its point.json is there) is left as finished (the summary reads it from
    disk); the others are cleaned up and reported failed with ``err`` (a rerun computes them)."""
    from .plan import point_dir

    prefork.terminate_executor(ex)
    failed = [t for t in lost if not (point_dir(Path(out_dir), t.point_id) / "point.json").exists()]
    remove_partial(Path(out_dir), [t.point_id for t in failed])
    for t in failed:
        on_done(t, None, err)


def _stop_pool(ex, unfinished: Callable[[], list[str]], out_dir: str) -> None:
    """Drop the queued points and stop the running ones; ProcessPoolExecutor has no public way
    to stop a running call. A point this process was writing is cleaned up by atomic_path;
    those the stopped workers had taken (``unfinished()``, asked once they are stopped) here."""
    prefork.terminate_executor(ex)
    remove_partial(Path(out_dir), unfinished())


class DaskEngine:
    """A connection to a Dask cluster: the scheduler at ``scheduler``, or a LocalCluster of
    ``jobs`` workers. Connecting happens here, before anything is written, so an address that
    is wrong (or not a Dask scheduler) is an InputError that leaves no file behind."""

    def __init__(self, scheduler: str | None, jobs: int):
        try:
            from distributed import Client, LocalCluster
        except ImportError:  # pragma: no cover - depends on the install
            raise SweepError("--engine dask needs dask.distributed: pip install 'drillctl[dask]'") from None
        self.cluster = None
        if scheduler is None:
            self.cluster = LocalCluster(n_workers=jobs, threads_per_worker=1, processes=True,
                                        dashboard_address=None)
            self.client = Client(self.cluster)
            return
        try:
            self.client = Client(scheduler, timeout="20s")
        except Exception as err:         # refused, timed out, or something that is not Dask
            interrupts.check()
            raise SweepError(f"--scheduler {scheduler}: cannot connect to a Dask scheduler there "
                             f"({type(err).__name__}: {str(err)[:200]})") from None

    def run(self, tasks: list[PointTask], out_dir: str, on_done: OnDone) -> None:
        """The workers compute (they need no disk shared with this process) and return the
        outcomes; this process writes each point as it arrives."""
        from distributed import as_completed

        futures = []
        try:
            futures = self.client.map(compute_point, tasks, pure=False)
            by_key = {f.key: t for f, t in zip(futures, tasks)}
            for fut in as_completed(futures):
                task = by_key[fut.key]
                try:
                    rec = write_point(out_dir, task, fut.result())
                except Exception as err:
                    interrupts.check()
                    on_done(task, None, err)
                else:
                    on_done(task, rec, None)
                fut.release()
        except BaseException:
            self.client.cancel(futures)
            raise

    def close(self) -> None:
        self.client.close()
        if self.cluster is not None:
            self.cluster.close()


def run_engine(engine: str | DaskEngine, tasks: list[PointTask], out_dir: str, jobs: int,
               on_done: OnDone) -> None:
    """Compute and write ``tasks`` in ``jobs`` processes: ``local`` (this process and local
    workers) or on a connected :class:`DaskEngine`."""
    if not tasks:
        return
    if isinstance(engine, DaskEngine):
        engine.run(tasks, out_dir, on_done)
    elif jobs == 1 or len(tasks) == 1:
        _run_serial(tasks, out_dir, on_done)
    else:
        _run_processes(tasks, out_dir, min(jobs, len(tasks)), on_done)

