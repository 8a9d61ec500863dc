"""Running a planned sweep: compute the unfinished points, then write the tidy summary and the
figures. Layout of the output folder::

    <out>/sweep.json                       the resolved sweep (for provenance)
    <out>/summary.csv                      one row per point x controller
    <out>/points/<point_id>/...            each point's files (:mod:`.point`)
    <out>/<figure>.png                     the figures named in the file
"""
from __future__ import annotations

import errno
import os
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING

from ..io.rows import Rows
from ..run import interrupts
from ..run.progress import progress_bar
from .engines import cannot_write, check_engine, cpu_count, run_engine, sweep_folder
from .layout import write_sweep_json
from .plan import SweepPlan
from .point import PointRecord, PointTask
from .spec import SweepSpec
from .spectrum import SpectrumSpec, write_spectrum
from .stream import StreamPlan, StreamResult, run_stream
from .study import Study
from .summary import collect_summary, failed_points, summary_frame, summary_rows, write_summary_csv

if TYPE_CHECKING:  # pragma: no cover
    import pandas as pd

__all__ = ["SweepResult", "run_sweep", "collect_summary", "default_out_dir", "write_sweep_json",
           "check_engine"]


@dataclass
class SweepResult:
    """What a sweep produced.

    Attributes
    ----------
    plan : the plan it ran.
    rows : the tidy table (summary.csv) as rows, a dict each
        (:func:`drillctl.sweep.summary.summary_rows`).
    summary : the same table as a DataFrame, made when first asked for (pandas is not imported
        before: a sweep without figures never imports it).
    ran : point ids computed by this call.
    skipped : point ids already finished before it.
    files : summary.csv and the figures written.
    """

    plan: SweepPlan
    rows: Rows = field(default_factory=list)
    ran: list[str] = field(default_factory=list)
    skipped: list[str] = field(default_factory=list)
    files: list[Path] = field(default_factory=list)
    _summary: "pd.DataFrame | None" = field(default=None, repr=False)

    @property
    def summary(self) -> "pd.DataFrame":
        if self._summary is None:
            self._summary = summary_frame(self.plan, self.rows)
        return self._summary

    @property
    def n_failed_points(self) -> int:
        return failed_points(self.rows)

    @property
    def ok(self) -> bool:
        return self.n_failed_points == 0


def default_out_dir(study: Study) -> Path:
    """results/sweeps/<study name>; for a variant (``--set``, ``--sweep-set``)
    results/sweeps/<study name>-<8 hex digits of its changes>: the same changes find their folder
    again, and never the sweep's own (which :func:`drillctl.io.folder.check_sweep_folder` refuses them)."""
    import json

    from ..io.provenance import sha256_text

    if not any(study.changes.values()):
        return Path("results") / "sweeps" / study.name
    tag = sha256_text(json.dumps(study.changes, sort_keys=True, default=str))[:8]
    return Path("results") / "sweeps" / f"{study.name}-{tag}"




#: errors of the disk or folder, not of a point: the sweep stops instead of recording each point
_CANNOT_WRITE = {errno.ENOSPC, errno.EFBIG, errno.EDQUOT, errno.EROFS, errno.EACCES, errno.EISDIR, errno.ENOTDIR}


class _Progress:
    """The progress bar of a sweep and the summary rows of the points this call computed."""

    def __init__(self, plan: SweepPlan, todo: list, progress: bool):
        self.plan = plan
        self.by_id = {p.point_id: p for p in todo}
        self.rows: dict[str, Rows] = {}         # point id -> its rows (new points, worker errors)
        self.ran: list[str] = []
        self.failed = sum(1 for p in plan.points
                          if p.error or (p.point_id in plan.done_failed and p.point_id not in self.by_id))
        self.bar = progress_bar(progress, total=len(todo), desc=plan.study.name, unit="pt")
        self.bar.set_postfix(failed=self.failed)

    def on_done(self, task: PointTask, rec: PointRecord | None, err: BaseException | None) -> None:
        if isinstance(err, OSError) and err.errno in _CANNOT_WRITE:
            # the user's environment (a full disk, a folder where the point's file belongs): stop the
            # sweep, naming the file (finished points are kept)
            raise cannot_write(self.plan.out_dir, err)
        p = self.by_id[task.point_id]
        if rec is not None:        # written (by the worker, or here for Dask)
            status = rec.status
            self.rows[p.point_id] = rec.rows
        else:                      # not written: a rerun tries the point again
            status = "worker_error"
            self.rows[p.point_id] = [{"controller": c, "status": status, "message": f"{type(err).__name__}: {err}"}
                                     for c in self.plan.controllers]
        self.ran.append(p.point_id)
        self.failed += status != "ok"
        self.bar.set_postfix(failed=self.failed)
        self.bar.update(1)


def _run(plan: SweepPlan, tasks: list[PointTask], todo: list, engine, jobs: int,
         progress: bool, start_method: str | None) -> SweepResult:
    """Run the tasks and write the summary (also when interrupted: of what is done)."""
    state = _Progress(plan, todo, progress)
    result = SweepResult(plan=plan, ran=state.ran,
                         skipped=[p.point_id for p in plan.points
                                  if not p.error and p.point_id in plan.done and p.point_id not in state.by_id])

    def summarise() -> None:
        state.bar.close()
        rows = summary_rows(plan, state.rows, read_back=False)   # no pandas when every row is at hand
        result.rows = summary_rows(plan, state.rows) if rows is None else rows
        write_summary_csv(plan.out_dir / "summary.csv", plan, result.rows)
        result.files.append(plan.out_dir / "summary.csv")

    try:   # the workers' cwd need not be ours
        run_engine(engine, tasks, os.path.abspath(plan.out_dir), jobs, state.on_done, start_method=start_method)
        interrupts.check()              # Ctrl-C swallowed by a callback still counts
    except BaseException:
        try:                            # the summary of what is done, if it can be written
            summarise()
        except OSError:                 # (a full disk): the points are the record
            pass
        raise
    summarise()
    return result


def run_sweep(plan: SweepPlan | StreamPlan, *, jobs: int | None = None, engine: str = "local",
              scheduler: str | None = None, retry_failed: bool = False, progress: bool = True,
              plots: bool = True, start_method: str | None = None) -> SweepResult | StreamResult:
    """Run the unfinished points of ``plan`` and write the summary and figures.

    Parameters
    ----------
    jobs : processes computing points (``local``: ``jobs`` worker processes, one pool for the
        whole sweep) or LocalCluster workers (``dask`` without a scheduler); default: the CPUs
        this process may use. 1 runs in this process only.
    engine : ``local`` (concurrent.futures processes) or ``dask`` (dask.distributed).
    scheduler : address of a running Dask scheduler, e.g. ``tcp://10.0.0.5:8786``; with the
        dask engine and no address a LocalCluster of ``jobs`` workers is started.
    retry_failed : also rerun points recorded as failed.
    start_method : how local workers are started: ``forkserver`` (the default where the
        platform has it) or ``spawn`` (:func:`drillctl.sweep.engines.start_methods`).

    A summary-only sweep (:class:`drillctl.sweep.stream.StreamPlan`) runs by
    :func:`drillctl.sweep.stream.run_stream`: its points' rows go to one journal and
    summary.parquet, not to a folder each.

    Each point is written as soon as it is computed, by the process that computed it (with
    ``local``; with Dask by this process, so the workers need no disk shared with it), and only
    its summary rows are kept here. On KeyboardInterrupt the finished points are kept, the
    summary of what is done is written and the interrupt propagates. One sweep writes a folder
    at a time (a second one gets an InputError naming the first); temporary files that killed
    writers left are removed first.
    """
    if isinstance(plan, StreamPlan):
        result = run_stream(plan, jobs=jobs, engine=engine, scheduler=scheduler, retry_failed=retry_failed,
                            progress=progress, start_method=start_method)
        result.files += _write_outputs(plan, result, plots)
        interrupts.finished()
        return result
    check_engine(engine, scheduler, jobs)
    jobs = jobs or cpu_count()
    todo = plan.to_run(retry_failed)
    tasks = [PointTask.of(plan, p) for p in todo]
    with sweep_folder(plan, engine, scheduler, jobs, connect=bool(tasks)) as (runner, _):
        result = _run(plan, tasks, todo, runner, jobs, progress, start_method)
    result.files += _write_outputs(plan, result, plots)
    interrupts.finished()
    return result


def _write_outputs(plan, result: SweepResult | StreamResult, plots: bool) -> list[Path]:
    """:func:`write_outputs`, a file that cannot be written (a folder in atlas.json's place, a
    full disk) being a SweepError naming it (exit 2): the points are kept."""
    try:
        return write_outputs(plan, result, plots)
    except OSError as err:
        raise cannot_write(plan.out_dir, err) from None


def write_outputs(plan, result: SweepResult | StreamResult, plots: bool) -> list[Path]:
    """What a sweep writes from its summary (``result.summary``, made only if one is needed):
    the replicates' statistics, the atlas of a sampled sweep, the figures named in the file, a
    spectrum's tables."""
    spec, out = plan.study.spec, plan.out_dir
    files: list[Path] = []
    if isinstance(spec, SweepSpec) and any(a.name == "replicate" for a in spec.axes()):
        from .stats import write_replicate_stats  # (a DataFrame only when there are replicates)

        files += write_replicate_stats(result.summary, [a.name for a in spec.axes()], list(plan.controllers), out)
    if isinstance(spec, SweepSpec) and spec.sample is not None and not result.summary.empty:
        from .atlas import write_atlas

        files += write_atlas(result.summary, spec, list(plan.controllers), out, plots)
    if plots and isinstance(spec, SweepSpec):
        from ..figures.sweep import plot_sweep
        for ps in spec.plots:
            files.append(plot_sweep(result.summary, ps, out / ps.file,
                                    ps.title or spec.description or plan.study.name))
    if isinstance(spec, SpectrumSpec) and not result.summary.empty:
        files += write_spectrum(result.summary, spec, out, spec.description or plan.study.name, plots)
    return files
