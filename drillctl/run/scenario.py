"""Run a scenario: simulate every controller, write traces, summary and figures.

:func:`run_controller` is the one way drillctl runs a controller on a problem (``run``, the
sweep points and the reports use it): a controller that raises is recorded as that run's
failure, never as a crash of drillctl.
"""
from __future__ import annotations

import json
import traceback
from dataclasses import dataclass
from functools import cached_property, lru_cache
from pathlib import Path
from typing import TYPE_CHECKING, Any, Callable

import numpy as np

from .. import __version__
from ..control.contract import Controller
from ..errors import InputError
from ..sim.simulate import Problem, Trace, simulate
from . import interrupts
from .progress import progress_bar

if TYPE_CHECKING:  # pragma: no cover
    import pandas as pd

    from ..scenario import Scenario

__all__ = ["RunResult", "run_scenario", "run_controller", "root_attrs", "traces_root", "scenario_of",
           "warm_up_kernels", "kernels_cached", "simulate_all"]


def warm_up_kernels() -> None:
    """Compile (the first time) or load from numba's cache the compiled kernels, by a 0.3 s run
    on each path (the Python loop, through the AR forecast and slipping sub-steps, and the
    compiled loop), so that no timed controller call of a real run pays for it. Milliseconds
    once the cache is there."""
    from ..controllers import AdaptiveLQR
    from ..plant.chain import Plant
    from ..plant.friction import FrictionLaw, FrictionSchedule

    law = FrictionLaw(T_C=60.0, T_B=190.0, c_v=0.05, f_T=0.001, phi_c=1e-4)     # Table 2
    problem = Problem(plant=Plant(), frictions=(FrictionSchedule.constant(3, law),), omega_d=10.0,
                      Ts=0.005, duration=0.3, Q=np.diag([1.0] * 8 + [0.0]), R=1e-4)
    for compiled in (False, True):
        simulate(problem, AdaptiveLQR("warm-up", n=2, N=20, N_min=10), compiled=compiled)


def kernels_cached() -> bool:
    """Whether numba's on-disk cache holds the entry kernels (numba writes an index
    ``<module>.<name>-<line>.py*.nbi`` for each, in :func:`drillctl.plant.jit.cache_dir`, a
    folder named by the digest of the kernel sources): when not, the first run compiles them
    (tens of seconds on 2 CPUs)."""
    from ..plant.jit import cache_dir

    entries = ("ar_kernel.ar_forecast_term", "kernels.advance_smooth", "hybrid_kernel.segment",
               "loop_kernel.run_samples")
    return all(any(cache_dir().glob(f"*/{name}-*.nbi")) for name in entries)


@lru_cache(maxsize=1)
def _blas_pools():
    """threadpoolctl's controller of the BLAS libraries numpy and scipy load, found once per
    process: the search reads every loaded library (2 ms a run once numba is loaded, where the
    run itself is 10-30 ms), and the two are loaded once scipy.linalg is imported, here first."""
    import scipy.linalg  # noqa: F401  (loads scipy's BLAS, which the designs and the kernels use)
    from threadpoolctl import ThreadpoolController

    return ThreadpoolController()


def run_controller(problem: Problem, controller: Controller,
                   progress: Callable[[int], None] | None = None, *, compiled: bool = True) -> Trace:
    """:func:`drillctl.sim.simulate.simulate`, with failures recorded in the trace's status:
    ``error`` when the controller (or the integrator) raised, with the exception and the last
    frames of its traceback as message (for a user's class run in its own process, also when that
    process ended or ran past a time limit: :mod:`drillctl.controllers.isolated`, which is closed
    when the run is over); ``non_finite`` when the run ended with a non-finite Jx or Eu;
    ``diverged`` as set by ``simulate``. KeyboardInterrupt propagates.

    The run is computed with one BLAS thread (``threadpoolctl``; the caller's setting is back
    afterwards): a multi-threaded LAPACK factors the large matrices of a refined string in
    another order, and the same scenario and seed would give other bits (1e-14) in a notebook
    than in ``drillctl run`` or a sweep's worker. ``compiled=False`` keeps a built-in controller
    on the Python loop, which times each call (``ctrl_ns``)."""
    from ..controllers.isolated import IsolatedController

    try:
        with _blas_pools().limit(limits=1, user_api="blas"):
            tr = simulate(problem, controller, progress=progress, compiled=compiled)
    except Exception as err:                                 # recorded; the other runs go on
        interrupts.check()            # unless it was Ctrl-C inside a compiled kernel
        return Trace.empty(problem.plant.n_states, len(problem.frictions), "error",
                           f"{type(err).__name__}: {err}\n{traceback.format_exc(limit=3)}")
    finally:
        if isinstance(controller, IsolatedController):     # a user's class: its process ends with the run
            controller.close()
    interrupts.check()
    if tr.status == "ok" and not (np.isfinite(tr.Jx[-1]) and np.isfinite(tr.Eu[-1])):
        tr.status, tr.message = "non_finite", f"Jx = {tr.Jx[-1]}, Eu = {tr.Eu[-1]} at t = {tr.t[-1]:.4f} s"
    return tr


def scenario_of(traces_path: str | Path) -> Scenario:
    """The resolved scenario a traces.h5 was written for (its ``scenario_yaml`` attribute)."""
    import h5py

    from ..scenario import parse_scenario
    from ..scenario.yamlfile import load_yaml_text

    with h5py.File(traces_path, "r") as f:
        text = f.attrs.get("scenario_yaml")
    if not isinstance(text, str):           # an int, bytes, an array: written by something else
        raise InputError(f"{traces_path}: not a traces.h5 written by drillctl (no scenario_yaml text attribute)")
    return parse_scenario(load_yaml_text(text, str(traces_path)), str(traces_path))


def root_attrs(scn: Scenario, **extra: Any) -> dict[str, Any]:
    """The root attributes of a traces.h5 written for ``scn`` (plus ``extra``)."""
    return traces_root(scn.name, scn.to_yaml(), scn.noise.seed, **extra)


def traces_root(name: str, scenario_yaml: str, seed: int | None, **extra: Any) -> dict[str, Any]:
    """The root attributes of a traces.h5: the scenario's name, YAML and noise seed (plus ``extra``)."""
    return {"scenario": name, "scenario_yaml": scenario_yaml, "drillctl_version": __version__, "seed": seed,
            **extra}


@dataclass
class RunResult:
    """What a run produced.

    Attributes
    ----------
    out_dir : folder holding traces.h5, summary.csv and the figures.
    rows : one dict per controller, the rows of summary.csv (see drillctl.io.summary).
    traces : the trace of each controller, by name.
    files : every file written.
    replaced : whether the folder held a run that this one replaced (``force``).
    """

    out_dir: Path
    rows: list[dict[str, Any]]
    traces: dict[str, Trace]
    files: list[Path]
    replaced: bool = False

    @cached_property
    def summary(self) -> "pd.DataFrame":
        """The rows as a DataFrame (pandas is imported on first use: the CLI does not need it)."""
        import pandas as pd

        return pd.DataFrame(self.rows)

    @property
    def ok(self) -> bool:
        return all(row["status"] == "ok" for row in self.rows)


def _select(scn: Scenario, only: list[str] | None) -> list[Controller]:
    controllers = scn.build_controllers()
    if only:
        unknown = set(only) - {c.name for c in controllers}
        if unknown:
            raise InputError(f"no controller named {', '.join(sorted(unknown))} in {scn.name} "
                             f"(it has {', '.join(c.name for c in controllers)})")
        controllers = [c for c in controllers if c.name in only]
    return controllers


def simulate_all(name: str, problem: Problem, controllers: list[Controller],
                 progress: bool) -> dict[str, Trace]:
    """Every controller's trace on ``problem``, one after the other (each one's ``ctrl_us`` timed
    alone), behind one progress bar; the kernels are loaded (or compiled) first, so that no
    timed controller call pays for it."""
    warm_up_kernels()
    traces: dict[str, Trace] = {}
    K = problem.n_samples
    bar = progress_bar(progress, total=K * len(controllers), unit="step")
    try:
        for ctrl in controllers:
            bar.set_description(f"{name}: {ctrl.name}")
            start = bar.n
            traces[ctrl.name] = run_controller(problem, ctrl,
                                               progress=lambda k, start=start: bar.update(start + k - bar.n))
            bar.update(start + K - bar.n)
    finally:
        bar.close()
    return traces


def run_scenario(scn: Scenario, out_dir: Path, *, plots: bool = True, progress: bool = True,
                 only: list[str] | None = None, force: bool = False,
                 overrides: list[str] | tuple[str, ...] = (), inputs: tuple | list = ()) -> RunResult:
    """Simulate each controller of ``scn`` (or those named in ``only``) and write
    ``traces.h5``, ``summary.csv``, the figures and (last) ``run.json`` into ``out_dir``.

    Every controller sees the same friction-noise sequence (a fresh Generator seeded with
    ``noise.seed`` per run). A controller that raises is recorded with status ``error`` and the
    others still run. The folder is built beside ``out_dir`` and swapped in when complete
    (:class:`drillctl.io.folder.RunFolder`): ``out_dir`` always holds one complete run, the
    previous one until this one is done. A folder that holds a run is replaced only with
    ``force``, and never one that holds ``inputs`` (the scenario file). ``overrides`` (the
    ``--set`` items) are recorded in run.json; with any, the summary carries no ``paper_*``
    columns (the paper's values refer to the shipped scenario).

    Raises InputError before any simulation for an unknown name in ``only``, an existing run
    without ``force``, a folder another process writes, or one that cannot be written.
    """
    from ..io.folder import RunFolder

    controllers = _select(scn, only)
    problem = scn.to_problem()
    title = scn.description or scn.name
    if overrides:
        # the paper's values refer to the shipped scenario: the run that was changed keeps none,
        # also in the scenario it stores; its figures list the changes in full under the title
        scn = scn.model_copy(update={"paper": {}})
    folder = RunFolder(out_dir, force, inputs)
    with folder as staging:
        names, rows, traces = _run_into(staging, scn, problem, controllers, title, overrides, plots, progress)
        interrupts.check()          # Ctrl-C swallowed by a callback (e.g. matplotlib's) still counts
        folder.commit()
        interrupts.finished()
    out_dir = Path(out_dir)                         # as given (relative paths stay relative)
    files = [out_dir / n for n in names + ["run.json"]]
    return RunResult(out_dir=out_dir, rows=rows, traces=traces, files=files, replaced=folder.replaced)


def _run_into(staging: Path, scn: Scenario, problem: Problem, controllers: list[Controller], title: str,
              overrides, plots: bool, progress: bool):
    """Simulate and write every file of the run into ``staging``; returns (file names but
    run.json, summary rows, traces)."""
    from ..io.atomic import write_json_atomic
    from ..io.provenance import record
    from ..io.rows import write_csv
    from ..io.summary import summary_rows
    from ..io.traces import write_traces

    traces = simulate_all(scn.name, problem, controllers, progress)
    attrs = root_attrs(scn)
    prov = record(attrs["scenario_yaml"], overrides, scenario=scn.name, seed=scn.noise.seed,
                  warnings=scn.warnings(), controllers={k: v.status for k, v in traces.items()},
                  paper_comparison=("omitted: the scenario was changed by --set" if overrides
                                    else "shown" if scn.paper else "none"))
    write_traces(staging / "traces.h5", traces, problem.plant, problem.friction_bodies,
                 {**attrs, "provenance": json.dumps(prov)})
    rows = summary_rows(scn.name, traces, problem.plant, scn.paper)
    write_csv(staging / "summary.csv", rows)
    names = ["traces.h5", "summary.csv"]
    ok = {k: v for k, v in traces.items() if v.t.size}
    if plots and ok:
        from ..figures.run import plot_run

        names += [f.name for f in plot_run(ok, problem.plant, staging, title, stage_starts=problem.stages().breaks,
                                           changes=overrides)]
        if problem.truth.records_bit:                   # a bit-rock run: its speed, WOB and ROP
            from ..figures.bitrock import plot_bit

            names += [f.name for f in plot_bit(ok, problem.plant, staging, title,
                                               problem.truth.bit_of(problem).steady(problem.omega_d), problem.omega_d)]
    write_json_atomic(staging / "run.json", {**prov, "files": names + ["run.json"]})
    return names, rows, traces
