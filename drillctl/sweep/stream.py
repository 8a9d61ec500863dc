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
from .plan import Point, Resolution, SweepPlan, inside_points, iter_points, value_names
from .plan import plan_sweep as plan_grid
from .point import PointRecord, PointTask
from .study import Study

if TYPE_CHECKING:  # pragma: no cover
    import pandas as pd

__all__ = ["StreamPlan", "StreamResult", "plan_sweep", "plan_stream", "run_stream", "count_stream", "check_points",
           "checked_text"]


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
    #: point id -> its index when the store recorded it (of each point in ``recorded``)
    recorded_at: dict[str, int] = field(default_factory=dict)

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
    # a path that does not resolve: the file's error, now (a point of the box: the sample, which
    # needs scipy.stats, is made when the points are)
    next(inside_points(study, controllers, 1, spec.seed), None)
    out = Path(out_dir)
    # no store yet (nothing to read, and no pandas to import): nothing recorded
    held = store.read_store(out) if any(os.path.lexists(out / f) for f in (store.JOURNAL, store.PARQUET)) else None
    if held is None:
        return StreamPlan(study=study, out_dir=out, controllers=controllers, value_names=value_names(spec),
                          n_points=spec.n_points(), recorded={}, context=context)
    at = {} if held.table.empty else held.table.groupby("point_id", sort=False)["point"].first().to_dict()
    return StreamPlan(study=study, out_dir=Path(out_dir), controllers=controllers, value_names=value_names(spec),
                      n_points=spec.n_points(), recorded=held.recorded(), context=context, damaged=held.damaged,
                      recorded_at={k: int(v) for k, v in at.items()})


#: how many points a dry run of a summary-only sweep draws inside the box of its axes and
#: validates (besides the box's corners); every point is validated as it is about to run
DRY_RUN_INSIDE = 256
#: how many of the store's points a dry run makes again from the file, to check they are its points
DRY_RUN_VERIFIED = 256
#: the most corners of the box a dry run validates (drawn at random among them when it has more)
DRY_RUN_CORNERS = 256


@dataclass
class StreamCount:
    """What a summary-only sweep holds and will do (``--dry-run``), found without making every
    point (10^5 of them took 20 s; the sample alone needs scipy.stats, ~1 s to import):

    - ``n_points``: exact, from the axes' lengths and the sample's size;
    - ``done``, ``done_failed``: the store's points computed with this base scenario, these
      controllers and this code (their key says so, :meth:`StreamPlan.key`), exact; of those,
      ``verified`` were made again from the file at their index and ``foreign`` of them are not
      its points (then every stored point is checked: ``done`` is exact again);
    - ``to_run``: the points not done (each is validated as it is about to run: one the scenario
      validator refuses is recorded invalid instead);
    - ``inside``, ``inside_invalid``: points drawn at random inside the box
      (:func:`drillctl.sweep.plan.inside_points`) and how many of them are invalid; ``corners``,
      ``corners_invalid``: the same of the box's corners (:func:`drillctl.sweep.plan.corner_points`;
      :data:`DRY_RUN_CORNERS` of its ``corners_of`` drawn at random when it has more).
    """

    n_points: int = 0
    done: int = 0
    done_failed: int = 0
    to_run: int = 0
    verified: int = 0
    foreign: int = 0
    inside: int = 0
    inside_invalid: int = 0
    corners: int = 0
    corners_of: int = 0
    corners_invalid: int = 0
    first_invalid: list[str] = field(default_factory=list)

    @property
    def invalid(self) -> int:
        """Invalid points among those checked (inside the box and its corners)."""
        return self.inside_invalid + self.corners_invalid

    def _invalid(self, p: Point, where: str) -> None:
        if len(self.first_invalid) < 5:
            self.first_invalid.append(f"{where} ({p.values}): {p.error}")


def _done(plan: StreamPlan, retry_failed: bool, c: StreamCount) -> dict[str, bool]:
    """The store's points done for ``plan`` (id -> failed): computed with its base, controllers
    and code, and, checked on up to :data:`DRY_RUN_VERIFIED` of them (all of them when one is
    not), points of its file at their index."""
    from .plan import points_at

    keyed = {pid: failed for pid, (sha, failed) in plan.recorded.items()
             if sha == plan.key(pid) and not (retry_failed and failed)}
    if not keyed:
        return keyed
    ids = sorted(keyed, key=lambda pid: plan.recorded_at.get(pid, -1))
    step = max(1, len(ids) // DRY_RUN_VERIFIED)
    sample = ids[::step][:DRY_RUN_VERIFIED]

    def mine(pids):
        made = {p.index: p.point_id for p in points_at(plan.study, [plan.recorded_at.get(pid, -1) for pid in pids])}
        return {pid for pid in pids if made.get(plan.recorded_at.get(pid, -1)) == pid}

    ok = mine(sample)
    c.verified, c.foreign = len(sample), len(sample) - len(ok)
    if c.foreign:                                # another file's points: check each of them
        ok = mine(ids)
    return {pid: keyed[pid] for pid in (ok if c.foreign else ids)}


def count_stream(plan: StreamPlan, retry_failed: bool = False, inside: int = DRY_RUN_INSIDE) -> StreamCount:
    """Count what a summary-only sweep holds and will do (:class:`StreamCount`) without making
    every point: validate the box's corners and ``inside`` points drawn at random inside it."""
    from .plan import corner_points, inside_points, n_corners

    c = StreamCount(n_points=plan.n_points)
    done = _done(plan, retry_failed, c)
    c.done, c.done_failed = len(done), sum(done.values())
    c.to_run = c.n_points - c.done
    for p in inside_points(plan.study, plan.controllers, min(inside, plan.n_points), plan.study.sweep.seed):
        c.inside += 1
        if p.error:
            c.inside_invalid += 1
            c._invalid(p, "inside the box")
    c.corners_of = n_corners(plan.study)
    for p in corner_points(plan.study, plan.controllers, DRY_RUN_CORNERS, plan.study.sweep.seed):
        c.corners += 1
        if p.error:
            c.corners_invalid += 1
            c._invalid(p, "corner")
    return c


def checked_text(c: StreamCount) -> str:
    """What a dry run (and ``validate``) of a summary-only sweep checked, in words."""
    parts = [f"{c.inside} points drawn inside the box ({c.inside_invalid} invalid)"]
    if c.corners:
        which = f"{c.corners} of its {c.corners_of} corners drawn at random" if c.corners < c.corners_of \
            else f"its {c.corners} corners"
        parts.append(f"{which} ({c.corners_invalid} invalid)")
    return " and ".join(parts)


def check_points(plan: "SweepPlan | StreamPlan") -> tuple[int, int, list[str], str]:
    """(points, invalid points, why for the first five, what was validated) of any sweep's plan:
    every point of a grid sweep; points inside the box and its corners of a summary-only one."""
    if isinstance(plan, StreamPlan):
        c = count_stream(plan)
        return c.n_points, c.invalid, c.first_invalid, checked_text(c)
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
