"""Run a scenario: simulate every controller, write traces, summary and figures.

:func:`run_controller` is the one way drillctl runs a controller on a problem (``run``, the
sweep points and the reports use it): a controller that raises is recorded as that run's
failure, never as a crash of drillctl.
"""
from __future__ import annotations

import traceback
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Callable

import numpy as np
import pandas as pd

from . import __version__
from .core.contract import Controller
from .core.simulate import Problem, Trace, simulate
from .scenario import Scenario

__all__ = ["RunResult", "run_scenario", "run_controller", "root_attrs"]


def run_controller(problem: Problem, controller: Controller,
                   progress: Callable[[int], None] | None = None) -> Trace:
    """:func:`drillctl.core.simulate.simulate`, with failures recorded in the trace's status:
    ``error`` when the controller (or the integrator) raised, with the exception and the last
    frames of its traceback as message; ``non_finite`` when the run ended with a non-finite
    Jx or Eu; ``diverged`` as set by ``simulate``. KeyboardInterrupt propagates."""
    try:
        tr = simulate(problem, controller, progress=progress)
    except Exception as err:                                 # recorded; the other runs go on
        return Trace.empty(problem.plant.n_states, len(problem.frictions), "error",
                           f"{type(err).__name__}: {err}\n{traceback.format_exc(limit=3)}")
    if tr.status == "ok" and not (np.isfinite(tr.Jx[-1]) and np.isfinite(tr.Eu[-1])):
        tr.status, tr.message = "non_finite", f"Jx = {tr.Jx[-1]}, Eu = {tr.Eu[-1]} at t = {tr.t[-1]:.4f} s"
    return tr


def root_attrs(scn: Scenario, **extra: Any) -> dict[str, Any]:
    """The root attributes of a traces.h5 written for ``scn`` (plus ``extra``)."""
    return {"scenario": scn.name, "scenario_yaml": scn.to_yaml(), "drillctl_version": __version__,
            "seed": scn.noise.seed, **extra}


@dataclass
class RunResult:
    """What a run produced.

    Attributes
    ----------
    out_dir : folder holding traces.h5, summary.csv and the figures.
    summary : one row per controller (see drillctl.io.summary).
    traces : the trace of each controller, by name.
    files : every file written.
    """

    out_dir: Path
    summary: pd.DataFrame
    traces: dict[str, Trace]
    files: list[Path]

    @property
    def ok(self) -> bool:
        return bool((self.summary["status"] == "ok").all())


def run_scenario(scn: Scenario, out_dir: Path, *, plots: bool = True, progress: bool = True,
                 only: list[str] | None = None) -> RunResult:
    """Simulate each controller of ``scn`` (or those named in ``only``) and write
    ``traces.h5``, ``summary.csv`` and the figures into ``out_dir``.

    Every controller sees the same friction-noise sequence (a fresh Generator seeded with
    ``noise.seed`` per run). The traces file is rewritten atomically after each controller,
    so a crash loses at most the run in progress. A controller that raises is recorded with
    status ``error`` and the others still run.
    """
    from tqdm import tqdm

    from .io.summary import summary_table, write_summary
    from .io.traces import write_traces

    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    problem = scn.to_problem()
    controllers = scn.build_controllers()
    if only:
        unknown = set(only) - {c.name for c in controllers}
        if unknown:
            raise ValueError(f"no controller named {sorted(unknown)} in {scn.name}")
        controllers = [c for c in controllers if c.name in only]
    attrs = root_attrs(scn)
    traces: dict[str, Trace] = {}
    h5 = out_dir / "traces.h5"
    K = problem.n_samples
    bar = tqdm(total=K * len(controllers), disable=None if progress else True, unit="step", leave=False,
               dynamic_ncols=True)
    try:
        for ctrl in controllers:
            bar.set_description(f"{scn.name}: {ctrl.name}")
            start = bar.n
            trace = run_controller(problem, ctrl, progress=lambda k: bar.update(start + k - bar.n))
            bar.update(start + K - bar.n)
            traces[ctrl.name] = trace
            write_traces(h5, traces, problem.plant, problem.friction_bodies, attrs)
    finally:
        bar.close()
    summary = summary_table(scn.name, traces, problem.plant, scn.paper)
    csv = out_dir / "summary.csv"
    write_summary(csv, summary)
    files = [h5, csv]
    if plots:
        from .figures.run import plot_run
        ok = {k: v for k, v in traces.items() if v.t.size}
        if ok:
            files += plot_run(ok, problem.plant, out_dir, scn.description or scn.name)
    return RunResult(out_dir=out_dir, summary=summary, traces=traces, files=files)
