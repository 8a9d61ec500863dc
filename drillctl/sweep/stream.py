"""A sweep whose points keep only their summary rows (``store: summary``; issue #26): planned
as it runs, recorded in one journal, summarised in one Parquet file (:mod:`.store`).

The points are made one at a time as the workers need them (the plan of 10^5 points is never
held: its first point starts as soon as it is resolved), each resolved and validated like a
grid sweep's point (:func:`drillctl.sweep.plan.iter_points`) and skipped when the store holds
it computed with the same scenario and code. Each finished point is one line of the journal,
written by this process, so the sweep needs no folder per point and a killed sweep loses only
the points being computed.
"""
from __future__ import annotations

import hashlib
import os
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING, Iterator

from ..errors import POINT_FAILED, SweepError
from ..run import interrupts
from ..run.progress import progress_bar
from . import store
from .engines import check_engine, cpu_count, run_engine, sweep_folder
from .layout import canonical_json
from .plan import Point, Resolution, SweepPlan, iter_points, value_names
from .plan import plan_sweep as plan_grid
from .point import PointRecord, PointTask
from .study import Study

if TYPE_CHECKING:  # pragma: no cover
    import pandas as pd

__all__ = ["StreamPlan", "StreamResult", "plan_sweep", "plan_stream", "run_stream", "count_stream", "check_points"]


@dataclass(frozen=True)
class StreamPlan:
    """A summary-only sweep: its study, output folder, controllers, and what the store holds
    (point id -> (scenario hash, whether it failed))."""

    study: Study
    out_dir: Path
    controllers: tuple[str, ...]
    value_names: tuple[str, ...]
    n_points: int
    recorded: dict[str, tuple[str, bool]]
    #: sha256 of the base scenario (with the file's set and --set), the controllers and the code
    context: str = ""
    #: what the store holds that does not match its sha256 (:attr:`store.Store.damaged`): not recorded
    damaged: dict[str, str] = field(default_factory=dict)

    def points(self) -> Iterator[Point]:
        """Every point, made one at a time and not yet resolved (:class:`Resolution` keeps its
        :meth:`key` as its ``scenario_sha``); SweepError at a point with the values of an earlier one."""
        seen: set[str] = set()
        for p in iter_points(self.study, self.controllers, resolve=False, key=self.key):
            if p.point_id in seen:
                raise SweepError(f"{self.study.source}: point {p.index} resolves to the same scenario values as "
                                 f"an earlier one ({p.values})")
            seen.add(p.point_id)
            yield p

    def key(self, point_id: str) -> str:
        """What the store records a point computed with: the hash of the base scenario, the
        controllers and the code (:attr:`context`) and the point's id (its overrides), which
        together determine its resolved scenario; computed without resolving it."""
        return hashlib.sha256(f"{self.context}:{point_id}".encode()).hexdigest()[:32]

    def is_done(self, p: Point, retry_failed: bool = False) -> bool:
        hit = self.recorded.get(p.point_id)
        return hit is not None and hit[0] == p.scenario_sha and not (retry_failed and hit[1])


def plan_sweep(study: Study, out_dir: str | os.PathLike[str]) -> SweepPlan | StreamPlan:
    """The plan of any sweep: :func:`drillctl.sweep.plan.plan_sweep` for a grid sweep that writes
    a folder per point, :func:`plan_stream` for a summary-only one (``store: summary``, the
    default with ``sample:``), which is made as it runs. (``drillctl.sweep.plan_sweep``.)"""
    if study.sweep is not None and study.sweep.summary_only:
        return plan_stream(study, out_dir)
    return plan_grid(study, out_dir)


def plan_stream(study: Study, out_dir: str | os.PathLike[str]) -> StreamPlan:
    """The plan of a summary-only sweep: nothing is resolved yet, the store is read."""
    spec = study.sweep
    controllers = tuple(spec.controllers or [c.name for c in study.base.controllers])
    from ..io.provenance import code_fingerprint

    context = hashlib.sha256(canonical_json({"base": study.base_data, "controllers": controllers,
                                             "code": code_fingerprint()}).encode()).hexdigest()
    first = next(iter_points(study, controllers, resolve=False), None)
    if first is not None:                       # a path that does not resolve: the file's error, now
        Resolution(study, controllers)(first)
    held = store.read_store(Path(out_dir))
    return StreamPlan(study=study, out_dir=Path(out_dir), controllers=controllers, value_names=value_names(spec),
                      n_points=spec.n_points(), recorded=held.recorded(), context=context, damaged=held.damaged)


#: how many of its first points a dry run of a summary-only sweep resolves and validates (every
#: point is validated as it is about to run)
DRY_RUN_VALIDATED = 1000


@dataclass
class StreamCount:
    """What a summary-only sweep holds and will do (``--dry-run``): its points counted (done,
    to run, invalid by a derived value) and, of its first :data:`DRY_RUN_VALIDATED` points and
    of the corners of its box, how many the scenario validator rejects."""

    n_points: int = 0
    done: int = 0
    done_failed: int = 0
    to_run: int = 0
    invalid: int = 0
    validated: int = 0
    corners: int = 0
    corners_invalid: int = 0
    first_invalid: list[str] = field(default_factory=list)

    def _invalid(self, p: Point, where: str) -> None:
        if len(self.first_invalid) < 5:
            self.first_invalid.append(f"{where} ({p.values}): {p.error}")


def count_stream(plan: StreamPlan, retry_failed: bool = False) -> StreamCount:
    """Count the points of ``plan`` (made, not resolved: 10^5 in seconds), validate the first
    :data:`DRY_RUN_VALIDATED` of those to run and the corners of the box."""
    from .plan import corner_points

    c = StreamCount()
    resolve = Resolution(plan.study, plan.controllers)
    for p in plan.points():
        c.n_points += 1
        if not p.error and plan.is_done(p, retry_failed):
            c.done += 1
            c.done_failed += plan.recorded[p.point_id][1]
            continue
        if not p.error and c.validated < DRY_RUN_VALIDATED:
            c.validated += 1
            p = resolve(p)
        if p.error:
            c.invalid += 1
            c._invalid(p, f"point {p.index}")
        else:
            c.to_run += 1
    for p in corner_points(plan.study, plan.controllers):
        c.corners += 1
        if p.error:
            c.corners_invalid += 1
            c._invalid(p, "corner")
    return c


def check_points(plan: "SweepPlan | StreamPlan") -> tuple[int, int, list[str], str]:
    """(points, invalid points, why for the first five, what was validated) of any sweep's plan:
    every point of a grid sweep; the first points and the box's corners of a summary-only one."""
    if isinstance(plan, StreamPlan):
        c = count_stream(plan)
        checked = f"the first {c.validated} points" + (f" and the {c.corners} corners of the box" if c.corners else "")
        return c.n_points, c.invalid + c.corners_invalid, c.first_invalid, checked
    why = [f"point {p.index} ({', '.join(f'{k}={v}' for k, v in p.values.items())}): {p.error}"
           for p in plan.invalid[:5]]
    return plan.n_points, len(plan.invalid), why, "every point"


@dataclass
class StreamResult:
    """What a summary-only sweep produced: the whole table (read back from the store), the
    point ids computed by this call and skipped as finished, and the files written."""

    plan: StreamPlan
    summary: "pd.DataFrame"
    ran: list[str] = field(default_factory=list)
    skipped: list[str] = field(default_factory=list)
    files: list[Path] = field(default_factory=list)

    @property
    def n_failed_points(self) -> int:
        if self.summary.empty:
            return 0
        return int(self.summary.loc[self.summary["status"].isin(POINT_FAILED), "point_id"].nunique())

    @property
    def ok(self) -> bool:
        return self.n_failed_points == 0


def _invalid_rows(plan: StreamPlan, p: Point) -> list[dict]:
    return [{"controller": c, "status": "invalid", "message": p.error} for c in plan.controllers]


def _lead(plan: StreamPlan) -> list[str]:
    return ["point", "point_id", *plan.value_names, "seed", "controller", "Jx", "Eu"]


class _Recorder:
    """Appends each finished point to the journal, with its values, and moves the progress bar."""

    def __init__(self, plan: StreamPlan, journal: store.Journal, progress: bool):
        self.plan, self.journal = plan, journal
        self.points: dict[str, Point] = {}      # in flight: id -> point
        self.ran: list[str] = []
        self.skipped: list[str] = []
        self.index_of: dict[str, int] = {}      # every point seen: id -> index
        self.failed = 0
        self.bar = progress_bar(progress, total=plan.n_points, desc=plan.study.name, unit="pt")

    def record(self, p: Point, rows: list[dict], status: str) -> None:
        head = {**{n: p.values.get(n) for n in self.plan.value_names}, "seed": p.seed}
        self.journal.append(p.point_id, p.index, p.scenario_sha,
                            [{**head, **{k: v for k, v in r.items() if k != "scenario"}} for r in rows])
        self.failed += status in POINT_FAILED
        self.bar.set_postfix(failed=self.failed, refresh=False)
        self.bar.update(1)

    def tasks(self, retry_failed: bool) -> Iterator[PointTask]:
        """The points to compute, each resolved and validated as a worker is ready for it."""
        resolve = Resolution(self.plan.study, self.plan.controllers)
        for p in self.plan.points():
            self.index_of[p.point_id] = p.index
            if self.plan.is_done(p, retry_failed):
                self.skipped.append(p.point_id)
                self.bar.update(1)
                continue
            p = resolve(p)
            if p.error:
                self.record(p, _invalid_rows(self.plan, p), "invalid")
            else:
                self.points[p.point_id] = p
                yield PointTask.of(self.plan, p)

    def on_done(self, task: PointTask, rec: PointRecord | None, err: BaseException | None) -> None:
        p = self.points.pop(task.point_id)
        if rec is None:
            if isinstance(err, OSError):
                raise SweepError(f"cannot compute a point: {err}; the finished points are kept") from err
            rows = [{"controller": c, "status": "worker_error", "message": f"{type(err).__name__}: {err}"}
                    for c in self.plan.controllers]
            self.record(p, rows, "worker_error")
        else:
            self.record(p, rec.rows, rec.status)
        self.ran.append(p.point_id)


def run_stream(plan: StreamPlan, *, jobs: int | None = None, engine: str = "local", scheduler: str | None = None,
               retry_failed: bool = False, progress: bool = True, start_method: str | None = None) -> StreamResult:
    """Run the points the store does not hold, appending each to the journal as it finishes,
    then write summary.parquet (and summary.csv for a small sweep). On KeyboardInterrupt the
    summary of what is done is written and the interrupt propagates; after SIGKILL the next run
    finds every point the journal recorded."""
    check_engine(engine, scheduler, jobs)
    jobs = jobs or cpu_count()
    files: list[Path] = []
    with sweep_folder(plan, engine, scheduler, jobs) as (runner, out):
        rec = _Recorder(plan, store.Journal(out), progress)
        complete = False
        try:
            run_engine(runner, rec.tasks(retry_failed), os.path.abspath(out), jobs, rec.on_done,
                       start_method=start_method)
            interrupts.check()
            complete = True
        finally:
            rec.bar.close()
            rec.journal.close()
            try:                                # what is done, also when interrupted (without making
                # the points it did not reach: 10^6 of them took minutes)
                files = store.compact(out, rec.index_of, _lead(plan), plan.n_points, plan.controllers,
                                      reached_only=not complete)
            except OSError:
                if complete:
                    raise
    return StreamResult(plan=plan, summary=store.read_table(out), ran=rec.ran, skipped=rec.skipped, files=files)
