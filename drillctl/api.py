"""A Python API for notebooks: load a scenario (with overrides), run it with any controllers, get
the traces as ``xarray.Dataset`` objects and the summary as a pandas DataFrame — read back from
the very files ``drillctl run`` writes (traces.h5, summary.csv), so the numbers are the CLI's.

    from drillctl import api

    scn = api.load("scenarios/single_friction.yaml", ["duration=2.0"])
    out = api.run(scn, extra=[{"kind": "python", "name": "my_pi",
                               "class": "examples.pi_antiwindup:PIAntiWindup"}])
    out.summary                        # one row per controller (the columns of summary.csv)
    out.row("my_pi")["Jx"]             # one controller's row, a pandas Series
    out.traces["my_pi"]["u"]           # an xarray.DataArray over time [V]

The traces need xarray and h5netcdf: ``pip install 'drillctl[api]'``.
"""
from __future__ import annotations

import tempfile
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Iterable, Mapping

import pandas as pd

from .scenario import Scenario, apply_overrides, load_scenario, parse_scenario

__all__ = ["load", "run", "with_controllers", "ApiRun"]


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


@dataclass
class ApiRun:
    """What :func:`run` produced.

    Attributes
    ----------
    scenario : the scenario that ran.
    out_dir : the run folder (traces.h5, summary.csv, run.json).
    summary : summary.csv as read back (one row per controller).
    traces : controller name -> its group of traces.h5 as an ``xarray.Dataset`` (loaded into
        memory; dims time, state, friction).
    """

    scenario: Scenario
    out_dir: Path
    summary: pd.DataFrame
    traces: dict[str, Any]

    def row(self, controller: str) -> pd.Series:
        """The summary row of ``controller``."""
        rows = self.summary[self.summary["controller"] == controller]
        if rows.empty:
            raise KeyError(f"no controller {controller!r} (have {list(self.summary['controller'])})")
        return rows.iloc[0]


def _open_traces(path: Path, names: list[str]) -> dict[str, Any]:
    try:
        import xarray as xr
    except ImportError as err:                      # pragma: no cover - depends on the install
        raise ImportError("drillctl.api returns xarray Datasets: pip install 'drillctl[api]' "
                          "(xarray and h5netcdf)") from err
    out = {}
    for name in names:
        with xr.open_dataset(path, group=name, engine="h5netcdf") as ds:
            out[name] = ds.load()
    return out


def run(scenario: Scenario | str | Path, overrides: Iterable[str] = (), *,
        controllers: list[Mapping[str, Any]] | None = None, extra: list[Mapping[str, Any]] = (),
        out: str | Path | None = None, plots: bool = False, force: bool = True) -> ApiRun:
    """Run ``scenario`` (a Scenario or a file, with ``overrides``) as ``drillctl run`` does, with
    its controllers replaced by ``controllers`` and/or ``extra`` appended (see
    :func:`with_controllers`), into ``out`` (default: a new temporary folder); returns the files
    read back. A controller that fails has status ``error``, ``diverged`` or ``non_finite`` in
    the summary and no trace group rows beyond what it ran (an empty group when it raised)."""
    from .runner import run_scenario

    overrides = list(overrides)
    if isinstance(scenario, (str, Path)):
        scn = load(scenario, overrides)
    else:
        scn = scenario
        if overrides:
            data = apply_overrides(scn.model_dump(mode="json", by_alias=True), overrides, f"<api: {scn.name}>")
            scn = parse_scenario(data, f"<api: {scn.name}>")
    if controllers is not None or extra:
        scn = with_controllers(scn, controllers, list(extra))
    out_dir = Path(out) if out is not None else Path(tempfile.mkdtemp(prefix=f"drillctl_{scn.name}_")) / scn.name
    result = run_scenario(scn, out_dir, plots=plots, progress=False, force=force, overrides=overrides)
    summary = pd.read_csv(out_dir / "summary.csv")
    return ApiRun(scn, out_dir, summary, _open_traces(out_dir / "traces.h5", list(result.traces)))
