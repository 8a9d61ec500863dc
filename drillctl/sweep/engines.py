"""Where sweep points are computed: in this process, in local worker processes, or on Dask.

Each engine calls ``on_done(task, record, error)`` once per point as it finishes: ``record``
when the point was written, ``error`` when its worker failed (the point is then not written,
and a rerun tries it again). KeyboardInterrupt propagates after the workers are stopped.
"""
from __future__ import annotations

import os
import signal
import sys
from pathlib import Path
from typing import Any, Callable

from .. import interrupts, prefork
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


def _init_prestarted(parent: int) -> None:
    """Initializer of a worker forked at the start of ``drillctl sweep``, before the command's
    own imports (:func:`drillctl.prefork.start_pool`): as :func:`_init_worker`, then import
    the sweep machinery and load the compiled kernels, on its own CPU while the command reads
    the sweep file and plans, so that it is ready when the first point is handed out."""
    _init_worker(parent)
    from ..runner import warm_up_kernels

    warm_up_kernels()


def _exit_now() -> None:
    for stream in (sys.stdout, sys.stderr):
        try:
            stream.flush()
        except Exception:               # closed or replaced
            pass
    os._exit(0)


def _run_processes(tasks: list[PointTask], out_dir: str, jobs: int, on_done: OnDone) -> None:
    """Run the points in ``jobs`` processes: this one and ``jobs - 1`` workers (one pool for the
    whole sweep: on Linux the one ``drillctl sweep`` forked before its imports, whose workers
    import and load the kernels while this process plans; else spawned now). Each computes
    and writes its points; the workers send back only the records.

    All points are queued in the pool, which feeds its workers from the front; this process
    takes points from the back, each one it can still cancel in the pool (one not yet handed
    to a worker), and runs it in-process. So no worker waits for this process, and this
    process, which has already imported drillctl, computes while the workers start up."""
    import concurrent.futures.process as cf_process
    import multiprocessing as mp
    import queue
    from concurrent.futures import ProcessPoolExecutor

    # the pool the command forked before its imports (Linux), else spawn: the same behaviour on
    # every platform, and no fork of a process holding threads
    ex = prefork.take_pool() or ProcessPoolExecutor(max_workers=jobs - 1, mp_context=mp.get_context("spawn"),
                                                    initializer=_init_worker, initargs=(os.getpid(),))
    finished: queue.SimpleQueue = queue.SimpleQueue()   # pool futures, as they complete
    futures: dict[Any, PointTask] = {}
    outstanding: set = set()                            # pool futures not yet reported

    def report(fut) -> None:
        outstanding.discard(fut)
        if fut.cancelled():                             # taken by this process
            return
        try:
            rec = fut.result()
        except Exception as err:                        # the worker failed (died, raised writing, ...)
            on_done(futures[fut], None, err)
        else:
            on_done(futures[fut], rec, None)

    def drain(block: bool) -> None:
        try:
            fut = finished.get(block=block)
            while True:
                report(fut)
                fut = finished.get_nowait()
        except queue.Empty:
            pass

    try:
        # the pool hands out calls ahead (to each worker one, and EXTRA_QUEUED_CALLS more) even
        # before its workers have started; let those be no-ops, so that no point waits for a
        # worker still starting while this process could take it
        for _ in range(jobs - 1 + getattr(cf_process, "EXTRA_QUEUED_CALLS", 1)):
            ex.submit(int)
        for t in tasks:
            fut = ex.submit(run_point, t, out_dir)
            futures[fut] = t
            outstanding.add(fut)
            fut.add_done_callback(finished.put)
        for fut, t in reversed(list(futures.items())):
            drain(block=False)
            if fut.cancel():                            # not yet handed to a worker: take it here
                _run_serial([t], out_dir, on_done)
        while outstanding:
            drain(block=True)
    except BaseException:                               # interrupted, or on_done failed
        _stop_pool(ex, [t.point_id for f, t in futures.items() if not f.done()], out_dir)
        raise
    ex.shutdown(wait=False)     # all written: the workers exit while the summary and figures are made


def _stop_pool(ex, unfinished: list[str], out_dir: str) -> None:
    """Drop the queued points and stop the running ones; ProcessPoolExecutor has no public way
    to stop a running call. A point this process was writing is cleaned up by atomic_path;
    those of the stopped workers here."""
    prefork.terminate_executor(ex)
    remove_partial(Path(out_dir), unfinished)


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


def cpu_count() -> int:
    """The CPUs this process may use."""
    try:
        return len(os.sched_getaffinity(0))
    except AttributeError:  # pragma: no cover - not Linux
        return os.cpu_count() or 1
