"""One sweep point: compute its runs (no I/O, what a Dask worker does) and write its files.

Layout of a point's folder::

    <out>/points/<point_id>/traces.h5      the traces of the point's runs
    <out>/points/<point_id>/summary.csv    its summary rows
    <out>/points/<point_id>/point.json     written last: the point is finished, with the sha256
                                           of the two files above (``sha256``)
"""
from __future__ import annotations

import os
import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING, Any, Iterable

from .. import __version__
from ..io.atomic import write_json_atomic
from ..io.digest import digests
from ..io.provenance import code_fingerprint, code_version
from ..run.scenario import root_attrs, run_controller
from ..scenario import Scenario, parse_scenario
from ..sim.simulate import Problem, Trace
from .layout import POINT_FILES, canonical_json, point_dir

if TYPE_CHECKING:  # pragma: no cover
    from .plan import Point, SweepPlan

__all__ = ["PointTask", "PointOutcome", "PointRecord", "compute_point", "write_point", "point_rows",
           "run_point", "remove_partial"]


@dataclass(frozen=True)
class PointTask:
    """What a worker needs for one point (picklable): the point's scenario as data, which the
    worker validates and builds. The fields from ``sweep`` to ``analysis`` only go into the
    point's files (:func:`write_point`)."""

    point_id: str
    index: int
    scenario: dict
    controllers: tuple[str, ...]
    source: str
    sweep: str = ""
    values: dict = field(default_factory=dict)
    overrides: dict = field(default_factory=dict)
    seed: int | None = None
    scenario_sha: str = ""
    analysis: dict = field(default_factory=dict)
    #: keep only the summary rows: no folder, no traces (``store: summary``)
    summary_only: bool = False

    @classmethod
    def of(cls, plan: SweepPlan, p: Point) -> "PointTask":
        analysis = {}
        if plan.study.spec.kind == "spectrum":      # steady-state amplitudes on the window
            analysis = {"kind": "spectrum", "frequency": p.values["frequency"], "t_from": p.values["t_measure"]}
        sweep = plan.study.sweep
        return cls(p.point_id, p.index, p.scenario, plan.controllers, str(plan.study.source),
                   plan.study.name, p.values, p.overrides, p.seed, p.scenario_sha, analysis,
                   summary_only=bool(sweep and sweep.summary_only))


@dataclass
class PointOutcome:
    """The runs of one point, by controller, and the wall time of the point [s]; with the
    validated scenario and its problem, so that writing the point need not build them again
    (never the controllers: user code need not pickle, and an outcome may travel back from a
    Dask worker)."""

    point_id: str
    traces: dict[str, Trace]
    wall_s: float
    scenario: Scenario | None = field(default=None, repr=False)
    problem: Problem | None = field(default=None, repr=False)


@dataclass
class PointRecord:
    """A point as written: its status and message (the first controller that did not finish
    ok) and its summary rows (a dict each), as in its summary.csv. This is all the sweep's
    parent keeps."""

    point_id: str
    status: str
    message: str
    rows: list[dict[str, Any]]
    wall_s: float


def compute_point(task: PointTask) -> PointOutcome:
    """Simulate each controller of the point (no file I/O), each by
    :func:`drillctl.run.scenario.run_controller`: a controller that raises is recorded with status
    ``error``, a non-finite Jx or Eu as ``non_finite``, a run whose state or control went
    non-finite as ``diverged``. KeyboardInterrupt propagates."""
    t0 = time.perf_counter()
    scn = _scenario(task)
    problem = scn.to_problem()
    traces = {ctrl.name: run_controller(problem, ctrl)
              for ctrl in scn.build_controllers() if ctrl.name in task.controllers}
    return PointOutcome(task.point_id, traces, time.perf_counter() - t0, scn, problem)


def _scenario(task: PointTask) -> Scenario:
    return parse_scenario(task.scenario, f"{task.source} point {task.index}")


def point_rows(task: PointTask, outcome: PointOutcome) -> list[dict[str, Any]]:
    """The point's summary rows, a dict per controller: its runs' metrics, the spectrum's
    amplitudes for a spectrum study, the first line of each run's message and the point's wall time."""
    from ..io.summary import summary_rows

    scn = _scenario(task) if outcome.scenario is None else outcome.scenario
    problem = scn.to_problem() if outcome.problem is None else outcome.problem
    rows = summary_rows(scn.name, outcome.traces, problem.plant)
    if task.analysis.get("kind") == "spectrum":
        from ..studies.spectrum import amplitude_columns

        for row in rows:
            row.update(amplitude_columns(outcome.traces[row["controller"]], problem.plant,
                                         task.analysis["frequency"], task.analysis["t_from"]))
    for row in rows:
        msg = outcome.traces[row["controller"]].message
        row["message"] = msg.splitlines()[0] if msg else ""
        row["wall_s"] = outcome.wall_s
    return rows


def _status(outcome: PointOutcome) -> tuple[str, str]:
    """The point's status and message: those of its first run that did not end ok."""
    bad = [(tr.status, f"{name}: {tr.message.splitlines()[0] if tr.message else tr.status}")
           for name, tr in outcome.traces.items() if tr.status != "ok"]
    return bad[0] if bad else ("ok", "")


def write_point(out_dir: str | os.PathLike[str], task: PointTask, outcome: PointOutcome) -> PointRecord:
    """Write the point's traces.h5, summary.csv and (last) point.json under
    ``out_dir/points/<point_id>``, each atomically; a ``summary_only`` point writes nothing (its
    record's rows go to the sweep's journal). Runs where the point was computed (a local worker)
    or, with Dask, on the client."""
    from ..io.rows import write_csv
    from ..io.traces import write_traces

    rows = point_rows(task, outcome)
    status, message = _status(outcome)
    if task.summary_only:
        return PointRecord(task.point_id, status, message, rows, outcome.wall_s)
    d = point_dir(Path(out_dir), task.point_id)
    if not d.is_dir() and (d.exists() or d.is_symlink()):    # a file (or a link to none) in the
        d.unlink()                                           # point's place: it is computed anew
    d.mkdir(parents=True, exist_ok=True)
    scn = _scenario(task) if outcome.scenario is None else outcome.scenario
    problem = scn.to_problem() if outcome.problem is None else outcome.problem
    root = root_attrs(scn, sweep=task.sweep, point_id=task.point_id, point_values=canonical_json(task.values))
    write_traces(d / "traces.h5", outcome.traces, problem.plant, problem.friction_bodies, root)
    write_csv(d / "summary.csv", rows)
    write_json_atomic(d / "point.json", {
        "point_id": task.point_id, "index": task.index, "values": task.values,
        "overrides": task.overrides, "seed": task.seed, "controllers": list(task.controllers),
        "scenario_sha": task.scenario_sha, "code": code_fingerprint(), **code_version(),
        "status": status, "message": message, "sha256": digests(d, POINT_FILES),
        "wall_s": outcome.wall_s, "drillctl_version": __version__,
        "finished": time.strftime("%Y-%m-%dT%H:%M:%S%z")})
    return PointRecord(task.point_id, status, message, rows, outcome.wall_s)


def run_point(task: PointTask, out_dir: str) -> PointRecord:
    """Compute and write one point: what a local worker runs (the parent gets the record
    only, not the traces)."""
    return write_point(out_dir, task, compute_point(task))


def remove_partial(out_dir: Path, point_ids: Iterable[str]) -> None:
    """Remove the temporary files that stopped workers left in these points' folders (the
    finished files are written by rename, so they are complete or absent)."""
    for pid in point_ids:
        d = point_dir(out_dir, pid)
        if d.is_dir():
            for tmp in d.glob(".*.tmp"):
                tmp.unlink(missing_ok=True)

