"""A Python API for notebooks: load a scenario (with overrides), run it with any controllers —
entries as in a scenario file or controller objects — and get the summary as a pandas DataFrame
and each run's traces as an ``xarray.Dataset``, in memory; files only when ``out=`` is given.

    from drillctl import api
    from drillctl.controllers import LQG

    scn = api.load("scenarios/single_friction.yaml", ["duration=2.0"])
    out = api.run(scn, controllers=[LQG("lqg", W=10.0), {"kind": "adaptive"}],
                  extra=[{"kind": "python", "name": "my_pi", "class": "examples.pi_antiwindup:PIAntiWindup"}])
    out.summary                        # one row per controller (the rows of summary.csv)
    out.row("my_pi")["Jx"]             # one controller's row, a pandas Series
    out.traces["my_pi"]["u"]           # an xarray.DataArray over time [V]
    out.to_pandas("lqg")               # one row per sample: t, u, Jx, Eu, x_phi0, ..., f_body3
    out.controllers["lqg"].L           # the designed Kalman gain (after the run)
    api.run(scn, out="results/mine")   # drillctl run's files as well: traces.h5, summary.csv, run.json

The traces as Datasets need xarray (``pip install 'drillctl[api]'``); :func:`to_control` needs
python-control (``pip install control``).
"""
from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property
from pathlib import Path
from typing import Any, Iterable, Mapping, Sequence, Union

import pandas as pd

from .control.contract import Controller
from .plant.chain import StateSpace
from .scenario import Scenario, apply_overrides, load_scenario, parse_scenario
from .sim.simulate import Trace, design_for

__all__ = ["load", "run", "with_controllers", "to_control", "ApiRun"]

#: what ``controllers`` and ``extra`` take: a scenario-file entry or a controller object
Entry = Union[Mapping[str, Any], Controller]


def load(path: str | Path, overrides: Iterable[str] = ()) -> Scenario:
    """The scenario file ``path`` with ``--set``-style ``overrides`` (``"noise.variance=200"``)."""
    return load_scenario(path, list(overrides))


def with_controllers(scn: Scenario, controllers: list[Mapping[str, Any]] | None = None,
                     extra: list[Mapping[str, Any]] = ()) -> Scenario:
    """``scn`` with its controllers replaced by ``controllers`` (entries as in a scenario file,
    e.g. ``{"kind": "lqr"}`` or ``{"kind": "python", "name": "mine", "class": "pkg.mod:Cls"}``)
    and/or ``extra`` entries appended; validated like a file (ScenarioError names the key). The
    paper's values are kept for the controllers that still run."""
    data = scn.model_dump(mode="json", by_alias=True)
    if controllers is not None:
        data["controllers"] = [dict(c) for c in controllers]
    data["controllers"] = data["controllers"] + [dict(c) for c in extra]
    names = {c.get("name", c.get("kind")) for c in data["controllers"]}
    data["paper"] = {k: v for k, v in data.get("paper", {}).items() if k in names}   # of those that run
    return parse_scenario(data, f"<api: {scn.name}>")


def to_control(model: StateSpace):
    """``model`` (e.g. :meth:`drillctl.plant.chain.Plant.ss`) as a python-control ``StateSpace``:
    ``control.ss(A, B, C, D, states=..., inputs=..., outputs=...)``. Needs python-control.

    Examples
    --------
    >>> from drillctl.plant.chain import Plant
    >>> plant = to_control(Plant().ss(friction_bodies=(3,)))
    >>> plant.input_labels, plant.nstates
    (['u', 'T_F3'], 9)
    >>> plant.sample(0.005, method="zoh").dt
    0.005
    """
    try:
        import control
    except ImportError as err:                      # pragma: no cover - depends on the install
        raise ImportError("drillctl.api.to_control needs python-control: pip install control") from err
    return control.ss(model.A, model.B, model.C, model.D, states=list(model.states),
                      inputs=list(model.inputs), outputs=list(model.outputs))


@dataclass
class ApiRun:
    """What :func:`run` produced.

    Attributes
    ----------
    scenario : the scenario that ran; its controllers are the dict entries (unchanged when
        every controller was given as an object).
    summary : one row per controller, the rows summary.csv holds
        (:func:`drillctl.io.summary.summary_rows`).
    runs : controller name -> its :class:`~drillctl.sim.simulate.Trace` (numpy arrays).
    controllers : controller name -> the controller object, designed for the scenario (its
        gains, e.g. ``LQG.K``, ``LQG.L``, are set): the object that ran, or with ``out=`` one
        built from the same entry and given the same design.
    friction_bodies : the body of each friction torque (the ``friction`` coordinate).
    out_dir : the run folder (traces.h5, summary.csv, run.json) when ``out=`` was given, else None.
    traces : controller name -> its run as an ``xarray.Dataset`` (dims time, state, friction),
        laid out as its group of traces.h5 (:meth:`to_xarray`; built on first use).
    """

    scenario: Scenario
    summary: pd.DataFrame
    runs: dict[str, Trace]
    controllers: dict[str, Controller]
    friction_bodies: tuple[int, ...]
    out_dir: Path | None = None

    @cached_property
    def _torque_drive(self) -> bool:
        """Whether the runs' ``u`` is a torque drive's command [N m] (a field string's top drive)."""
        return self.scenario.plant.build().drive_lag > 0

    def row(self, controller: str) -> pd.Series:
        """The summary row of ``controller``."""
        rows = self.summary[self.summary["controller"] == controller]
        if rows.empty:
            raise KeyError(f"no controller {controller!r} (have {list(self.summary['controller'])})")
        return rows.iloc[0]

    def _run(self, controller: str) -> Trace:
        if controller not in self.runs:
            raise KeyError(f"no controller {controller!r} (have {list(self.runs)})")
        return self.runs[controller]

    def to_xarray(self, controller: str):
        """The run of ``controller`` as an ``xarray.Dataset``, the same variables, dimensions
        and attributes as its group of traces.h5 (:func:`drillctl.io.frames.trace_dataset`)."""
        from .io.frames import trace_dataset

        return trace_dataset(self._run(controller), self.friction_bodies, controller, self._torque_drive)

    def to_pandas(self, controller: str) -> pd.DataFrame:
        """The run of ``controller`` as a DataFrame, one row per sample: t [s], u [V], Jx, Eu
        [J], x_<state>, eps_<state>, f_body<b> [N m], ...; with sensors also y_<signal> (the measured
        outputs by name), x_hat_<state> (the estimate the controller acted on) and f_true_body<b>
        (the disturbance read off the plant; f_body<b> is the measured one)
        (:func:`drillctl.io.frames.trace_frame`)."""
        from .io.frames import trace_frame

        return trace_frame(self._run(controller), self.friction_bodies, self._torque_drive)

    @cached_property
    def traces(self) -> dict[str, Any]:
        """Controller name -> :meth:`to_xarray` of its run (needs xarray)."""
        try:
            import xarray  # noqa: F401
        except ImportError as err:                  # pragma: no cover - depends on the install
            raise ImportError("ApiRun.traces are xarray Datasets: pip install 'drillctl[api]'") from err
        return {name: self.to_xarray(name) for name in self.runs}


def _scenario(scenario: Scenario | str | Path, overrides: list[str]) -> Scenario:
    if isinstance(scenario, (str, Path)):
        return load(scenario, overrides)
    if overrides:
        data = apply_overrides(scenario.model_dump(mode="json", by_alias=True), overrides, f"<api: {scenario.name}>")
        return parse_scenario(data, f"<api: {scenario.name}>")
    return scenario


def _check_entries(entries: Sequence[Any], where: str) -> None:
    for i, e in enumerate(entries):
        if not isinstance(e, (Mapping, Controller)):
            raise TypeError(f"{where}[{i}]: a scenario entry (dict) or a drillctl.control.contract.Controller, "
                            f"not {type(e).__name__}")


def _controllers(scn: Scenario, controllers: Sequence[Entry] | None,
                 extra: Sequence[Entry]) -> tuple[Scenario, list[Controller]]:
    """(the scenario with the dict entries as its controllers, every controller in order: the
    scenario's own or ``controllers``, then ``extra``). The dict entries are validated as a
    scenario file's (a ScenarioError's ``controllers.<i>`` counts the dict entries only)."""
    entries = list(controllers) if controllers is not None else None
    extra = list(extra)
    _check_entries(entries or [], "controllers")
    _check_entries(extra, "extra")
    if entries is None and not extra:
        return scn, scn.build_controllers()
    if entries is None:
        entries = [c.model_dump(mode="json", by_alias=True) for c in scn.controllers]
    entries += extra
    dicts = [e for e in entries if isinstance(e, Mapping)]
    if dicts:
        scn = with_controllers(scn, dicts)
    built = iter(scn.build_controllers() if dicts else ())
    out = [e if isinstance(e, Controller) else next(built) for e in entries]
    names = [c.name for c in out]
    for j, name in enumerate(names):
        if name in names[:j]:
            raise ValueError(f"controller name {name!r} is used twice; controller names must be unique")
    return scn, out


def run(scenario: Scenario | str | Path, overrides: Iterable[str] = (), *,
        controllers: Sequence[Entry] | None = None, extra: Sequence[Entry] = (),
        out: str | Path | None = None, plots: bool = False, force: bool = True) -> ApiRun:
    """Run ``scenario`` (a Scenario or a file, with ``overrides``) as ``drillctl run`` does and
    return the results in memory.

    Parameters
    ----------
    scenario : a :class:`~drillctl.scenario.Scenario` or the path of a scenario file.
    overrides : ``--set``-style items (``"duration=2.0"``); with any, the summary carries no
        ``paper_*`` columns (the paper's values refer to the shipped scenario), as the CLI's.
    controllers : replaces the scenario's controllers; each entry a dict as in a scenario file
        (``{"kind": "lqr"}``, ``{"kind": "python", "name": ..., "class": "pkg.mod:Cls"}``) or a
        controller object (a :class:`drillctl.control.contract.Controller`, e.g. ``LQG("lqg")``).
    extra : entries of the same two sorts, appended.
    out : a folder: the run is also written there (traces.h5, summary.csv, run.json and, with
        ``plots``, the figures) by :func:`drillctl.run.scenario.run_scenario`, as ``drillctl run
        --out`` writes it. Only dict entries can be written (the files record the scenario that
        rebuilds them). Default None: nothing is written.
    plots : draw the figures into ``out`` (needs ``out``).
    force : replace a run already in ``out`` (the default, unlike ``drillctl run``; False refuses it).

    Returns
    -------
    ApiRun
        ``summary`` (the rows of summary.csv), ``runs`` (the traces), ``traces`` (as xarray
        Datasets), ``controllers`` (the designed objects), ``out_dir``. Every controller sees
        the same friction-noise sequence; one that fails has status ``error``, ``diverged`` or
        ``non_finite`` in the summary and a trace only as far as it ran (empty when it raised).
    """
    from .io.summary import summary_rows
    from .run.scenario import run_scenario, simulate_all

    overrides = list(overrides)
    given = _scenario(scenario, overrides)
    scn, ctrls = _controllers(given, controllers, extra)
    problem = scn.to_problem()
    if out is not None:
        if any(isinstance(e, Controller) for e in [*(controllers or []), *extra]):
            raise ValueError("out= writes drillctl run's files, which record the scenario that rebuilds each "
                             "controller: give the controllers as scenario entries (dicts), or run without out= "
                             "and save ApiRun.summary / ApiRun.traces yourself")
        result = run_scenario(scn, Path(out), plots=plots, progress=False, force=force, overrides=overrides)
        design = design_for(problem)
        for c in ctrls:                 # run_scenario ran its own copies: these get the same design
            c.reset(design)
        return ApiRun(scn, pd.DataFrame(result.rows), dict(result.traces), {c.name: c for c in ctrls},
                      problem.friction_bodies, result.out_dir)
    if plots:
        raise ValueError("plots= draws figure files: give out= as well")
    traces = simulate_all(scn.name, problem, ctrls, progress=False)   # each: a fresh noise Generator
    # the paper's values by name, for objects too (as run_scenario: none once --set changed the scenario)
    paper = {} if overrides else {k: v for k, v in given.paper.items() if k in traces}
    rows = summary_rows(scn.name, traces, problem.plant, paper)
    return ApiRun(scn, pd.DataFrame(rows), traces, {c.name: c for c in ctrls}, problem.friction_bodies)
