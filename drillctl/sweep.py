"""Parameter sweeps over scenario fields (the studies of Figs 6, 18, 19), run locally or on Dask.

A sweep file names a base scenario, the axes to vary (any dotted scenario field), values derived
from them by safe arithmetic (:mod:`drillctl.studies.expr`), the controllers to run and the
figures to draw. Every point is a scenario: the base with the point's overrides, validated like
any scenario file. Layout of the output folder::

    <out>/sweep.json                       the resolved sweep (for provenance)
    <out>/summary.csv                      one row per point x controller
    <out>/points/<point_id>/traces.h5      the traces of the point's runs
    <out>/points/<point_id>/summary.csv    its summary rows
    <out>/points/<point_id>/point.json     written last: the point is finished
    <out>/<figure>.png                     the figures named in the file

``point_id`` is a hash of the point's resolved overrides (the file's ``set``, the command's
``--set``, the axis and derived values, the derived noise seed), so rerunning a sweep finds
the points it already finished and skips them; a point whose base scenario changed since
(``point.json`` keeps a hash of the whole resolved scenario) is run again.

Every point's noise seed is derived from the sweep's ``seed`` and the point's values with
``numpy.random.SeedSequence``, so results depend neither on the number of workers nor on the
order in which they finish.

With the local engine each process writes the points it computes (``--jobs N``: this process
and N - 1 spawned workers, which send back only the summary rows); with Dask the workers
return the traces and this process writes them.
"""
from __future__ import annotations

import copy
import hashlib
import itertools
import json
import math
import os
import signal
import sys
import time
import traceback
from dataclasses import dataclass, field
from pathlib import Path
from typing import Annotated, Any, Callable, Iterable, Literal, Union

import numpy as np
import pandas as pd
import yaml
from pydantic import BaseModel, ConfigDict, Field, ValidationError, field_validator, model_validator

from . import __version__
from .core.simulate import Trace, simulate
from .scenario import (Scenario, ScenarioError, _format_errors, parse_scenario, read_yaml,
                       set_field)
from .studies.expr import FUNCTIONS, Expr, ExprError

__all__ = ["SweepSpec", "ARPredictionSpec", "Study", "SweepError", "Point", "PointTask",
           "PointOutcome", "PointRecord", "SweepPlan", "SweepResult", "load_study", "plan_sweep",
           "compute_point", "write_point", "run_point", "run_sweep", "collect_summary",
           "point_seed", "ENGINES", "FAILED"]

ENGINES = ("local", "dask")
#: statuses that make the sweep's exit code 1
FAILED = ("error", "diverged", "non_finite", "invalid", "worker_error")
_NAME = r"^[A-Za-z][A-Za-z0-9_]*$"
#: columns of summary.csv that no axis or derived value may take as its name
RESERVED = frozenset({"point", "point_id", "seed", "controller", "scenario", "Jx", "Eu", "t_end",
                      "converged", "ctrl_us", "events", "status", "message", "wall_s"})
_METRIC = r"^(Jx|Eu|t_end|ctrl_us|wall_s|p2p_body[0-9]+)$"


class SweepError(Exception):
    """A sweep file that cannot be used; ``str()`` names the file and the key."""


class _Model(BaseModel):
    model_config = ConfigDict(extra="forbid", frozen=True)


Scalar = Union[bool, int, float, str]


# ---- schema -------------------------------------------------------------------------------
class RangeSpec(_Model):
    """Evenly spaced values from ``start`` to ``stop`` (both included): either every ``step``
    (the last value is the largest start + k·step ≤ stop, within 1e-9 of a step) or ``num``
    values. Values are rounded to 12 significant digits so that 0.1 + 0.2 reads 0.3; an
    integer start and step give integers."""

    start: float = Field(..., allow_inf_nan=False)
    stop: float = Field(..., allow_inf_nan=False)
    step: Annotated[float, Field(gt=0, allow_inf_nan=False)] | None = None
    num: Annotated[int, Field(ge=1, le=100_000)] | None = None

    @model_validator(mode="after")
    def _one_of(self):
        if (self.step is None) == (self.num is None):
            raise ValueError("give exactly one of step and num")
        if self.stop < self.start:
            raise ValueError(f"stop {self.stop} < start {self.start}")
        if self.step is not None and (self.stop - self.start) / self.step > 100_000:
            raise ValueError("more than 100000 values")
        return self

    def values(self) -> list[int] | list[float]:
        if self.num is not None:
            raw = np.linspace(self.start, self.stop, self.num)
        else:
            k = int(math.floor((self.stop - self.start) / self.step + 1e-9))
            raw = self.start + self.step * np.arange(k + 1)
            if float(self.start).is_integer() and float(self.step).is_integer():
                return [int(round(v)) for v in raw]           # an integer range gives integers
        return [float(f"{v:.12g}") for v in raw]


class AxisSpec(_Model):
    """One swept quantity. ``path`` is the dotted scenario field it sets (list items by index
    or name, as ``--set``); without a path it is a named value only, for derived values or
    replicates (a different value gives a different noise seed)."""

    name: str = Field(..., pattern=_NAME, description="column name and expression variable")
    path: str | None = Field(None, min_length=1, description="dotted scenario field, e.g. controllers.adaptive.N")
    values: list[Scalar] | None = Field(None, min_length=1)
    range: RangeSpec | None = None

    @model_validator(mode="after")
    def _source(self):
        if (self.values is None) == (self.range is None):
            raise ValueError("give exactly one of values and range")
        return self

    def points(self) -> list[Scalar]:
        return list(self.values) if self.values is not None else self.range.values()


class ZipSpec(_Model):
    """Axes walked together: the i-th point takes the i-th value of each (equal lengths)."""

    axes: list[AxisSpec] = Field(..., min_length=1)

    @model_validator(mode="after")
    def _lengths(self):
        cols = [a.points() for a in self.axes]
        lengths = [len(c) for c in cols]
        if len(set(lengths)) != 1:
            raise ValueError(f"zipped axes need equal lengths, got {dict(zip((a.name for a in self.axes), lengths))}")
        rows = [repr(r) for r in zip(*cols)]
        if len(set(rows)) != len(rows):
            raise ValueError("the zipped value tuples must be unique (a repeated one is the same point)")
        return self


class DerivedSpec(_Model):
    """A value computed from the point's axis values and the derived values before it, with
    numbers, + - * / // % **, round, min, max, int, float, abs, floor, ceil."""

    name: str = Field(..., pattern=_NAME)
    path: str | None = Field(None, min_length=1, description="dotted scenario field it sets")
    expr: str = Field(..., description="e.g. round(T_N / Ts)")

    @field_validator("expr")
    @classmethod
    def _parse(cls, v: str) -> str:
        try:
            Expr(v)
        except ExprError as err:
            raise ValueError(str(err)) from None
        return v

    def compiled(self) -> Expr:
        return Expr(self.expr)


class PlotSpec(_Model):
    """A figure of the sweep: ``y`` against ``x``, one line per ``hue`` value (and per
    controller when several run and ``hue`` is not ``controller``). Rows of the other axes
    (e.g. replicates) are averaged, with their spread as error bars. Failed points are drawn
    as red crosses on the x axis; finished but not converged runs as open markers."""

    kind: Literal["line"]
    x: str
    y: str = Field("Jx", pattern=_METRIC)
    hue: str | None = None
    controllers: list[str] | None = None
    file: str = Field(..., pattern=r"^[A-Za-z0-9_.-]+\.png$")
    title: str = ""
    xlabel: str | None = None
    ylabel: str | None = None
    xscale: Literal["linear", "log"] = "linear"
    yscale: Literal["linear", "log"] = "linear"
    errorbars: Literal["sd", "sem", "none"] = Field(
        "sd", description="spread of the averaged rows: standard deviation, standard error of the mean, none")
    mark_unsettled: bool = Field(True, description="open markers on runs that did not settle "
                                                   "(meaningless with noise: the errors never stop moving)")


class SweepSpec(_Model):
    """A parameter sweep: the cartesian product of ``grid`` axes and ``zip`` groups."""

    kind: Literal["sweep"]
    name: str | None = Field(None, pattern=r"^[A-Za-z0-9_.-]+$", description="default: the file's stem")
    description: str = ""
    base: str = Field(..., min_length=1, description="base scenario, relative to the sweep file")
    seed: Annotated[int, Field(ge=0)] = Field(0, description="the points' noise seeds derive from it")
    controllers: list[str] | None = Field(None, min_length=1, description="default: all of the base's")
    set: dict[str, Any] = Field(default_factory=dict, description="dotted field -> value for every point")
    grid: list[AxisSpec] = Field(default_factory=list)
    zip: list[ZipSpec] = Field(default_factory=list)
    derived: list[DerivedSpec] = Field(default_factory=list)
    plots: list[PlotSpec] = Field(default_factory=list)

    def axes(self) -> list[AxisSpec]:
        return list(self.grid) + [a for z in self.zip for a in z.axes]

    @model_validator(mode="after")
    def _names(self):
        if not self.grid and not self.zip:
            raise ValueError("a sweep needs at least one axis in grid or zip")
        for a in self.grid:
            vals = [repr(v) for v in a.points()]
            if len(set(vals)) != len(vals):
                raise ValueError(f"grid axis {a.name}: values must be unique (a repeated one is the same point)")
        names = [a.name for a in self.axes()] + [d.name for d in self.derived]
        for n in names:
            if n in RESERVED or n in FUNCTIONS:
                raise ValueError(f"{n!r} cannot name a value (reserved: {', '.join(sorted(RESERVED | set(FUNCTIONS)))})")
        dup = sorted({n for n in names if names.count(n) > 1})
        if dup:
            raise ValueError(f"value names must be unique, repeated: {dup}")
        paths = [p for p in [a.path for a in self.axes()] + [d.path for d in self.derived] + list(self.set) if p]
        dup = sorted({p for p in paths if paths.count(p) > 1})
        if dup:
            raise ValueError(f"a field may be set only once, repeated: {dup}")
        if "noise.seed" in paths:
            raise ValueError("noise.seed is derived from the sweep's seed; use a value without a path "
                             "(e.g. a replicate axis) to vary it")
        known = {a.name for a in self.axes()}
        for i, d in enumerate(self.derived):
            missing = sorted(d.compiled().names - known)
            if missing:
                raise ValueError(f"derived.{i} ({d.name}): unknown name(s) {missing}; "
                                 f"known here: {sorted(known)}")
            known.add(d.name)
        for i, p in enumerate(self.plots):
            for key in ("x", "hue"):
                v = getattr(p, key)
                if v is not None and v not in known and v != "controller":
                    raise ValueError(f"plots.{i}.{key}: {v!r} is neither a value of the sweep nor 'controller'")
        return self


class ARWindowSpec(_Model):
    """One forecast: fit on the N samples ending at ``t_start``, free-run to ``t_end``."""

    name: str = Field(..., pattern=_NAME)
    t_start: Annotated[float, Field(gt=0, allow_inf_nan=False)] = Field(..., description="[s]")
    t_end: Annotated[float, Field(gt=0, allow_inf_nan=False)] = Field(..., description="[s]")
    N: Annotated[int, Field(ge=2)] | None = Field(None, description="window [samples]; default the study's N")

    @model_validator(mode="after")
    def _order(self):
        if self.t_end <= self.t_start:
            raise ValueError(f"t_end {self.t_end} must exceed t_start {self.t_start}")
        return self


class ARPredictionSpec(_Model):
    """Fig 19b: AR(n) forecasts of a run's measured friction signal."""

    kind: Literal["ar_prediction"]
    name: str | None = Field(None, pattern=r"^[A-Za-z0-9_.-]+$")
    description: str = ""
    base: str = Field(..., min_length=1, description="scenario whose run gives the signal")
    controller: str = Field("adaptive", description="the run whose trace.f is the measurement")
    friction: Annotated[int, Field(ge=0)] = Field(0, description="which friction torque of the trace")
    set: dict[str, Any] = Field(default_factory=dict)
    orders: list[Annotated[int, Field(ge=1, le=20)]] = Field(..., min_length=1)
    N: Annotated[int, Field(ge=2)] = Field(220, description="fit window [samples]")
    cond_max: float = Field(math.inf, gt=0, description="order guard on cond(H); .inf = none")
    rho_max: float = Field(math.inf, gt=0, description="order guard on rho(G); .inf = none")
    first_span: Annotated[float, Field(gt=0)] = Field(0.5, description="the short error span [s]")
    windows: list[ARWindowSpec] = Field(..., min_length=1)
    file: str = Field("fig19b.png", pattern=r"^[A-Za-z0-9_.-]+\.png$")
    title: str = ""

    @model_validator(mode="after")
    def _unique(self):
        names = [w.name for w in self.windows]
        if len(set(names)) != len(names):
            raise ValueError(f"window names must be unique, got {names}")
        for i, w in enumerate(self.windows):
            if min(self.orders) + 1 > (w.N or self.N):
                raise ValueError(f"windows.{i}: N must be at least n + 1 for every order")
        return self


StudySpec = Annotated[Union[SweepSpec, ARPredictionSpec], Field(discriminator="kind")]


class _StudyFile(_Model):
    study: StudySpec


@dataclass(frozen=True)
class Study:
    """A loaded sweep file: its spec, where it came from, and its base scenario.

    Attributes
    ----------
    spec : the validated file.
    source : the file's path.
    name : the spec's name, or the file's stem.
    base_path : the base scenario's path.
    base_data : the base scenario as read, with the file's ``set`` and the ``--set`` overrides.
    fixed : the overrides applied to the base, path -> value, in order (part of every point id).
    base : the validated base scenario.
    """

    spec: SweepSpec | ARPredictionSpec
    source: Path
    name: str
    base_path: Path
    base_data: dict
    fixed: dict[str, Any]
    base: Scenario


def _sweep_errors(source: Path, err: ValidationError) -> str:
    lines = [f"{source}: invalid sweep file"]
    for e in err.errors():
        loc = [str(p) for p in e["loc"]][1:]              # drop the wrapper's "study"
        if loc and loc[0] in ("sweep", "ar_prediction"):  # and the discriminator's tag
            loc = loc[1:]
        msg = "unknown key" if e["type"] == "extra_forbidden" else e["msg"]
        if e["type"] == "union_tag_invalid" or e["type"] == "union_tag_not_found":
            loc, msg = ["kind"], f"{msg} (kind: sweep or kind: ar_prediction)"
        lines.append(f"  {'.'.join(loc) or '(top level)'}: {msg}")
    return "\n".join(lines)


def load_study(path: str | os.PathLike[str], overrides: list[str] | None = None) -> Study:
    """Read and validate a sweep file and its base scenario.

    ``overrides`` are ``path=value`` strings (``--set``) applied to the base scenario after the
    file's ``set``. Raises :class:`SweepError` naming the file and the key path.
    """
    source = Path(path)
    try:
        data = read_yaml(source)
    except ScenarioError as err:
        raise SweepError(str(err)) from None
    if not isinstance(data, dict):
        raise SweepError(f"{source}: a sweep file must be a mapping of keys")
    try:
        spec = _StudyFile.model_validate({"study": data}).study
    except ValidationError as err:
        raise SweepError(_sweep_errors(source, err)) from None
    base_path = Path(os.path.normpath(source.parent / spec.base))
    try:
        base_data = read_yaml(base_path)
    except ScenarioError as err:
        raise SweepError(f"{source}: base: {err}") from None
    if not isinstance(base_data, dict):
        raise SweepError(f"{source}: base: {base_path} is not a scenario mapping")
    fixed: dict[str, Any] = dict(spec.set)
    for item in overrides or []:
        if "=" not in item:
            raise SweepError(f"--set {item!r}: expected path.to.key=value")
        key, raw = item.split("=", 1)
        try:
            fixed[key.strip()] = yaml.safe_load(raw)
        except yaml.YAMLError:
            raise SweepError(f"--set {item!r}: value is not valid YAML") from None
    base_data = copy.deepcopy(base_data)
    for key, value in fixed.items():
        try:
            set_field(base_data, key, value, str(source), label="set" if key in spec.set else "--set")
        except ScenarioError as err:
            raise SweepError(str(err)) from None
    try:
        base = parse_scenario(base_data, f"{base_path} (base of {source})")
    except ScenarioError as err:
        raise SweepError(str(err)) from None
    names = [c.name for c in base.controllers]
    if isinstance(spec, SweepSpec):
        for i, c in enumerate(spec.controllers or []):
            if c not in names:
                raise SweepError(f"{source}: controllers.{i}: no controller {c!r} in {base_path} "
                                 f"(it has {names})")
        for i, p in enumerate(spec.plots):
            for j, c in enumerate(p.controllers or []):
                if c not in (spec.controllers or names):
                    raise SweepError(f"{source}: plots.{i}.controllers.{j}: {c!r} is not run by this sweep")
    elif spec.controller not in names:
        raise SweepError(f"{source}: controller: no controller {spec.controller!r} in {base_path} "
                         f"(it has {names})")
    return Study(spec=spec, source=source, name=spec.name or source.stem, base_path=base_path,
                 base_data=base_data, fixed=fixed, base=base)


# ---- planning -----------------------------------------------------------------------------
def _canonical(obj: Any) -> str:
    return json.dumps(obj, sort_keys=True, separators=(",", ":"), default=str)


def _sha(obj: Any) -> str:
    return hashlib.sha256(_canonical(obj).encode()).hexdigest()


def point_seed(sweep_seed: int, key: Any) -> int:
    """The noise seed of a point: ``SeedSequence([sweep_seed, *words of sha256(key)])``'s first
    32-bit word. It depends only on the sweep's seed and the point's values."""
    digest = hashlib.sha256(_canonical(key).encode()).digest()
    words = np.frombuffer(digest, dtype=np.uint32).tolist()
    return int(np.random.SeedSequence([int(sweep_seed)] + words).generate_state(1)[0])


@dataclass(frozen=True)
class Point:
    """One point of a sweep.

    Attributes
    ----------
    index : position in the sweep's order (grid axes in order, the first slowest).
    values : the axis and derived values by name (the point's columns in summary.csv).
    overrides : dotted field -> value set on the base scenario, with the derived noise.seed.
    seed : the point's noise seed.
    point_id : stable hash of the resolved overrides (and the values without a path).
    scenario : the resolved scenario data; None when the point is invalid.
    scenario_sha : hash of ``scenario`` and the controllers run (detects a changed base).
    error : why the point is invalid (a derived value failed, or the scenario validator
        rejected it); empty otherwise.
    """

    index: int
    values: dict[str, Any]
    overrides: dict[str, Any]
    seed: int
    point_id: str
    scenario: dict | None
    scenario_sha: str
    error: str = ""


@dataclass(frozen=True)
class SweepPlan:
    """The points of a sweep and which of them are already finished in ``out_dir``."""

    study: Study
    points: list[Point]
    controllers: tuple[str, ...]
    out_dir: Path
    done: frozenset[str]            # point ids finished with a matching scenario
    done_failed: frozenset[str]     # ... of which recorded as failed
    value_names: tuple[str, ...]

    @property
    def invalid(self) -> list[Point]:
        return [p for p in self.points if p.error]

    def to_run(self, retry_failed: bool = False) -> list[Point]:
        skip = self.done - (self.done_failed if retry_failed else frozenset())
        return [p for p in self.points if not p.error and p.point_id not in skip]


def _expand(spec: SweepSpec) -> Iterable[dict[str, Any]]:
    factors: list[list[dict[str, Any]]] = [[{a.name: v} for v in a.points()] for a in spec.grid]
    for z in spec.zip:
        cols = [a.points() for a in z.axes]
        factors.append([{a.name: c[i] for a, c in zip(z.axes, cols)} for i in range(len(cols[0]))])
    for combo in itertools.product(*factors):
        values: dict[str, Any] = {}
        for part in combo:
            values.update(part)
        yield values


def _unknown_key_locs(err: ValidationError) -> list[str]:
    return [".".join(str(p) for p in e["loc"]) for e in err.errors() if e["type"] == "extra_forbidden"]


def plan_sweep(study: Study, out_dir: str | os.PathLike[str]) -> SweepPlan:
    """Expand the axes, evaluate the derived values, resolve and validate every point's
    scenario, and look in ``out_dir`` for the points already finished.

    A path that does not resolve in the base scenario (or names an unknown key) is an error
    of the file (:class:`SweepError`); a value the scenario validator rejects, or a derived
    value that cannot be computed, makes only that point invalid.
    """
    spec = study.spec
    assert isinstance(spec, SweepSpec)
    src = str(study.source)
    controllers = tuple(spec.controllers or [c.name for c in study.base.controllers])
    where_of: dict[str, str] = {}               # scenario path -> the sweep-file key that sets it
    for i, a in enumerate(spec.grid):
        if a.path:
            where_of[a.path] = f"grid.{i}.path"
    for i, z in enumerate(spec.zip):
        for j, a in enumerate(z.axes):
            if a.path:
                where_of[a.path] = f"zip.{i}.axes.{j}.path"
    for i, d in enumerate(spec.derived):
        if d.path:
            where_of[d.path] = f"derived.{i}.path"
    where_of["noise.seed"] = "seed"
    axes = spec.axes()
    derived = [(d, d.compiled()) for d in spec.derived]
    points: list[Point] = []
    paths_checked: set[str] = set()
    for index, values in enumerate(_expand(spec)):
        error = ""
        for i, (d, expr) in enumerate(derived):
            try:
                v = expr.evaluate(values)
                # 12 significant digits, as range values: 0.1 * 3 reads 0.3, and ids do not
                # depend on the last bit of a platform's arithmetic
                values[d.name] = float(f"{v:.12g}") if isinstance(v, float) else v
            except ExprError as err:
                error = f"derived.{i} ({d.name}): {err}"
                break
        overrides: dict[str, Any] = {}              # path -> value, set on the base scenario
        free: dict[str, Any] = {}                   # values without a path (still part of the id)
        for item in [*axes, *(d for d, _ in derived)]:
            if item.name in values:
                if item.path:
                    overrides[item.path] = values[item.name]
                else:
                    free[item.name] = values[item.name]
        key = {"fixed": study.fixed, "overrides": overrides, "free": free}
        seed = point_seed(spec.seed, key)
        overrides["noise.seed"] = seed
        point_id = _sha({"fixed": study.fixed, "overrides": overrides, "free": free})[:16]
        scenario: dict | None = None
        if not error:
            data = copy.deepcopy(study.base_data)
            for path, value in overrides.items():
                where = where_of[path]
                try:
                    set_field(data, path, value, src, label=where)
                except ScenarioError as err:
                    raise SweepError(f"{err} (in {study.base_path})") from None
                if path not in paths_checked:        # unknown keys are the file's fault, not the value's
                    paths_checked.add(path)
                    probe = copy.deepcopy(study.base_data)
                    set_field(probe, path, value, src, label=where)
                    try:
                        Scenario.model_validate(probe)
                    except ValidationError as err:
                        bad = _unknown_key_locs(err)
                        if bad:
                            raise SweepError(f"{src}: {where}: {path!r} is not a scenario field "
                                             f"(unknown key {bad[0]})") from None
            try:
                Scenario.model_validate(data)
                scenario = data
            except ValidationError as err:
                error = "rejected by the scenario validator: " + "; ".join(
                    line.strip() for line in _format_errors("", err).splitlines()[1:])
        sha = _sha({"scenario": scenario, "controllers": controllers}) if scenario else ""
        points.append(Point(index=index, values=dict(values), overrides=overrides, seed=seed,
                            point_id=point_id, scenario=scenario, scenario_sha=sha, error=error))
    seen: dict[str, int] = {}
    for p in points:
        if p.point_id in seen:
            raise SweepError(f"{src}: points {seen[p.point_id]} and {p.index} resolve to the same "
                             f"scenario values {p.values}")
        seen[p.point_id] = p.index
    out_dir = Path(out_dir)
    done, failed = set(), set()
    for p in points:
        meta = _read_point_meta(out_dir, p)
        if meta is not None:
            done.add(p.point_id)
            if meta.get("status") != "ok":
                failed.add(p.point_id)
    names = tuple([a.name for a in axes] + [d.name for d in spec.derived])
    return SweepPlan(study=study, points=points, controllers=controllers, out_dir=out_dir,
                     done=frozenset(done), done_failed=frozenset(failed), value_names=names)


def _point_dir(out_dir: Path, point_id: str) -> Path:
    return out_dir / "points" / point_id


def _read_point_meta(out_dir: Path, p: Point) -> dict | None:
    """point.json of a finished point with the same scenario, else None."""
    if p.error:
        return None
    d = _point_dir(out_dir, p.point_id)
    try:
        meta = json.loads((d / "point.json").read_text())
    except (OSError, ValueError):
        return None
    if meta.get("scenario_sha") != p.scenario_sha:
        return None
    if not all((d / f).is_file() for f in ("summary.csv", "traces.h5")):
        return None
    return meta


# ---- computing one point ------------------------------------------------------------------
@dataclass(frozen=True)
class PointTask:
    """What a worker needs for one point (picklable). The fields after ``source`` only go into
    the point's point.json (:func:`write_point`); :func:`compute_point` needs the first five."""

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

    @classmethod
    def of(cls, plan: SweepPlan, p: Point) -> "PointTask":
        return cls(p.point_id, p.index, p.scenario, plan.controllers, str(plan.study.source),
                   plan.study.name, p.values, p.overrides, p.seed, p.scenario_sha)


@dataclass
class PointOutcome:
    """The runs of one point, by controller, and the wall time of the point [s]; with the
    parsed scenario and its problem, so that writing the point need not parse it again."""

    point_id: str
    traces: dict[str, Trace]
    wall_s: float
    scenario: Scenario | None = field(default=None, repr=False)
    problem: Any = field(default=None, repr=False)


@dataclass
class PointRecord:
    """A point as written: its status and message (the first controller that did not finish
    ok) and its summary rows, as in its summary.csv. This is all the sweep's parent keeps."""

    point_id: str
    status: str
    message: str
    rows: pd.DataFrame
    wall_s: float


def _failed_trace(nx: int, m: int, status: str, message: str) -> Trace:
    z = np.zeros(0)
    return Trace(t=z, x=np.zeros((0, nx)), eps=np.zeros((0, nx)), u=z, f=np.zeros((0, m)), Jx=z,
                 Eu=z, ctrl_ns=np.zeros(0, dtype=np.int64), info={}, events=0, status=status,
                 message=message)


def compute_point(task: PointTask) -> PointOutcome:
    """Simulate each controller of the point (no file I/O). A controller that raises is
    recorded with status ``error``; one whose run ends with a non-finite Jx or Eu with status
    ``non_finite``; one whose state or control went non-finite is ``diverged``
    (:func:`drillctl.core.simulate.simulate`). KeyboardInterrupt propagates."""
    t0 = time.perf_counter()
    scn = parse_scenario(task.scenario, f"{task.source} point {task.index}")
    problem = scn.to_problem()
    traces: dict[str, Trace] = {}
    for ctrl in scn.build_controllers():
        if ctrl.name not in task.controllers:
            continue
        try:
            tr = simulate(problem, ctrl)
        except Exception as err:                                 # recorded; the sweep goes on
            tr = _failed_trace(problem.plant.n_states, len(problem.frictions), "error",
                               f"{type(err).__name__}: {err}\n{traceback.format_exc(limit=3)}")
        if tr.status == "ok" and not (np.isfinite(tr.Jx[-1]) and np.isfinite(tr.Eu[-1])):
            tr.status, tr.message = "non_finite", f"Jx = {tr.Jx[-1]}, Eu = {tr.Eu[-1]} at t = {tr.t[-1]:.4f} s"
        traces[ctrl.name] = tr
    return PointOutcome(task.point_id, traces, time.perf_counter() - t0, scn, problem)


# ---- writing -------------------------------------------------------------------------------
def _write_json(path: Path, obj: Any) -> None:
    from .io._atomic import atomic_path
    with atomic_path(path) as tmp:
        tmp.write_text(json.dumps(obj, indent=2, sort_keys=False, default=str) + "\n")


def write_point(out_dir: str | os.PathLike[str], task: PointTask, outcome: PointOutcome) -> PointRecord:
    """Write the point's traces.h5, summary.csv and (last) point.json under
    ``out_dir/points/<point_id>``, each atomically. Runs where the point was computed (a local
    worker) or, with Dask, on the client."""
    from .io.summary import summary_table, write_summary
    from .io.traces import write_traces

    d = _point_dir(Path(out_dir), task.point_id)
    d.mkdir(parents=True, exist_ok=True)
    scn, problem = outcome.scenario, outcome.problem
    if scn is None:
        scn = parse_scenario(task.scenario, f"{task.source} point {task.index}")
    if problem is None:
        problem = scn.to_problem()
    root = {"scenario": scn.name, "scenario_yaml": scn.to_yaml(), "drillctl_version": __version__,
            "seed": task.seed, "sweep": task.sweep, "point_id": task.point_id,
            "point_values": _canonical(task.values)}
    write_traces(d / "traces.h5", outcome.traces, problem.plant, problem.friction_bodies, root)
    df = summary_table(scn.name, outcome.traces, problem.plant)
    df["message"] = [outcome.traces[c].message.splitlines()[0] if outcome.traces[c].message else ""
                     for c in df["controller"]]
    df["wall_s"] = outcome.wall_s
    write_summary(d / "summary.csv", df)
    bad = [(tr.status, f"{name}: {tr.message.splitlines()[0] if tr.message else tr.status}")
           for name, tr in outcome.traces.items() if tr.status != "ok"]
    status, message = bad[0] if bad else ("ok", "")
    _write_json(d / "point.json", {
        "point_id": task.point_id, "index": task.index, "values": task.values,
        "overrides": task.overrides, "seed": task.seed, "controllers": list(task.controllers),
        "scenario_sha": task.scenario_sha, "status": status, "message": message,
        "wall_s": outcome.wall_s, "drillctl_version": __version__,
        "finished": time.strftime("%Y-%m-%dT%H:%M:%S%z")})
    return PointRecord(task.point_id, status, message, df, outcome.wall_s)


def run_point(task: PointTask, out_dir: str) -> PointRecord:
    """Compute and write one point: what a local worker runs (the parent gets the record
    only, not the traces)."""
    return write_point(out_dir, task, compute_point(task))


def _remove_partial(out_dir: Path, point_ids: Iterable[str]) -> None:
    """Remove the temporary files that stopped workers left in these points' folders (the
    finished files are written by rename, so they are complete or absent)."""
    for pid in point_ids:
        d = _point_dir(out_dir, pid)
        if d.is_dir():
            for tmp in d.glob(".*.tmp"):
                tmp.unlink(missing_ok=True)


def collect_summary(plan: SweepPlan, extra: dict[str, pd.DataFrame] | None = None) -> pd.DataFrame:
    """The tidy table of the sweep: one row per point x controller, in point order, with the
    point's values as columns. Invalid points get one row per controller with status
    ``invalid``; points not finished (interrupted) have no rows unless in ``extra`` (point id
    -> its rows, e.g. those just computed, which are then not read back from disk)."""
    frames = []
    names = list(plan.value_names)
    for p in plan.points:
        if p.error:
            df = pd.DataFrame({"controller": list(plan.controllers), "status": "invalid",
                               "message": p.error})
        elif extra and p.point_id in extra:
            df = extra[p.point_id]
        else:
            path = _point_dir(plan.out_dir, p.point_id) / "summary.csv"
            if _read_point_meta(plan.out_dir, p) is None:
                continue
            df = pd.read_csv(path, converters={"status": str, "message": str})
        df = df.drop(columns=[c for c in ("scenario",) if c in df.columns]).copy()
        head = {"point": p.index, "point_id": p.point_id}
        head.update({n: p.values.get(n) for n in names})
        head["seed"] = p.seed
        for i, (k, v) in enumerate(head.items()):
            df.insert(i, k, [v] * len(df))
        frames.append(df)
    if not frames:
        return pd.DataFrame(columns=["point", "point_id", *names, "seed", "controller", "Jx", "Eu",
                                     "status", "message"])
    out = pd.concat(frames, ignore_index=True)
    if "message" in out.columns:
        out["message"] = ["" if isinstance(m, float) and math.isnan(m) else str(m) for m in out["message"]]
    lead = ["point", "point_id", *names, "seed", "controller", "Jx", "Eu"]
    tail = ["status", "message"]
    cols = [c for c in lead if c in out.columns]
    cols += [c for c in out.columns if c not in cols and c not in tail] + [c for c in tail if c in out.columns]
    return out[cols]


# ---- engines -------------------------------------------------------------------------------
OnDone = Callable[[PointTask, "PointRecord | None", "BaseException | None"], None]


def _run_serial(tasks: list[PointTask], out_dir: str, on_done: OnDone) -> None:
    for t in tasks:
        try:
            rec = run_point(t, out_dir)
        except Exception as err:                # as a pool worker's failure; Ctrl-C propagates
            on_done(t, None, err)
        else:
            on_done(t, rec, None)


def _init_worker() -> None:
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


def _exit_now() -> None:
    for stream in (sys.stdout, sys.stderr):
        try:
            stream.flush()
        except Exception:               # closed or replaced
            pass
    os._exit(0)


def _run_processes(tasks: list[PointTask], out_dir: str, jobs: int, on_done: OnDone) -> None:
    """Run the points in ``jobs`` processes: this one and ``jobs - 1`` spawned workers (one
    pool for the whole sweep). Each computes and writes its points; the workers send back
    only the records.

    All points are queued in the pool, which feeds its workers from the front; this process
    takes points from the back, each one it can still cancel in the pool (one not yet handed
    to a worker), and runs it in-process. So no worker waits for this process, and this
    process, which has already imported drillctl, computes while the workers start up."""
    import concurrent.futures.process as cf_process
    import multiprocessing as mp
    import queue
    from concurrent.futures import ProcessPoolExecutor

    # spawn: the same behaviour on every platform, and no fork of a process holding threads
    ex = ProcessPoolExecutor(max_workers=jobs - 1, mp_context=mp.get_context("spawn"),
                             initializer=_init_worker)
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
            if not fut.cancel():                        # running (or done) in the pool
                continue
            try:
                rec = run_point(t, out_dir)
            except Exception as err:                    # as a worker's failure; Ctrl-C propagates
                on_done(t, None, err)
            else:
                on_done(t, rec, None)
        while outstanding:
            drain(block=True)
    except BaseException:
        # interrupted (or on_done failed): drop the queued points and stop the running ones;
        # ProcessPoolExecutor has no public way to stop a running call. A point this process
        # was writing is cleaned up by atomic_path; those of the stopped workers below.
        unfinished = [t.point_id for f, t in futures.items() if not f.done()]
        procs = list((getattr(ex, "_processes", None) or {}).values())
        ex.shutdown(wait=False, cancel_futures=True)
        for proc in procs:
            proc.terminate()
        for proc in procs:
            proc.join(timeout=10)
        _remove_partial(Path(out_dir), unfinished)
        raise
    ex.shutdown(wait=False)     # all written: the workers exit while the summary and figures are made


def _run_dask(tasks: list[PointTask], out_dir: str, scheduler: str | None, jobs: int,
              on_done: OnDone) -> None:
    """The workers compute (they need no disk shared with this process) and return the
    outcomes; this process writes each point as it arrives."""
    try:
        from distributed import Client, LocalCluster, as_completed
    except ImportError:  # pragma: no cover - depends on the install
        raise SweepError("--engine dask needs dask.distributed: pip install 'drillctl[dask]'") from None
    cluster = None
    if scheduler is None:
        cluster = LocalCluster(n_workers=jobs, threads_per_worker=1, processes=True,
                               dashboard_address=None)
        client = Client(cluster)
    else:
        try:
            client = Client(scheduler, timeout="20s")
        except (OSError, TimeoutError, ValueError) as err:
            raise SweepError(f"--scheduler {scheduler}: cannot connect: {err}") from None
    futures = []
    try:
        futures = client.map(compute_point, tasks, pure=False)
        by_key = {f.key: t for f, t in zip(futures, tasks)}
        for fut in as_completed(futures):
            task = by_key[fut.key]
            try:
                rec = write_point(out_dir, task, fut.result())
            except Exception as err:
                on_done(task, None, err)
            else:
                on_done(task, rec, None)
            fut.release()
    except BaseException:
        client.cancel(futures)
        raise
    finally:
        client.close()
        if cluster is not None:
            cluster.close()


# ---- the sweep -----------------------------------------------------------------------------
@dataclass
class SweepResult:
    """What a sweep produced.

    Attributes
    ----------
    plan : the plan it ran.
    summary : the tidy table (see :func:`collect_summary`).
    ran : point ids computed by this call.
    skipped : point ids already finished before it.
    files : summary.csv and the figures written.
    """

    plan: SweepPlan
    summary: pd.DataFrame
    ran: list[str] = field(default_factory=list)
    skipped: list[str] = field(default_factory=list)
    files: list[Path] = field(default_factory=list)

    @property
    def n_failed_points(self) -> int:
        bad = self.summary[self.summary["status"].isin(FAILED)]
        return int(bad["point_id"].nunique())

    @property
    def ok(self) -> bool:
        return not self.summary["status"].isin(FAILED).any()


def default_out_dir(study: Study) -> Path:
    return Path("results") / "sweeps" / study.name


def write_sweep_json(plan: SweepPlan) -> Path:
    s = plan.study
    path = plan.out_dir / "sweep.json"
    plan.out_dir.mkdir(parents=True, exist_ok=True)
    _write_json(path, {"name": s.name, "source": str(s.source), "base": str(s.base_path),
                       "fixed": s.fixed, "controllers": list(plan.controllers),
                       "n_points": len(plan.points), "spec": s.spec.model_dump(mode="json"),
                       "drillctl_version": __version__})
    return path


def run_sweep(plan: SweepPlan, *, jobs: int | None = None, engine: str = "local",
              scheduler: str | None = None, retry_failed: bool = False, progress: bool = True,
              plots: bool = True) -> SweepResult:
    """Run the unfinished points of ``plan`` and write the summary and figures.

    Parameters
    ----------
    jobs : processes computing points (``local``: this one and ``jobs - 1`` spawned workers,
        one pool for the whole sweep) or LocalCluster workers (``dask`` without a scheduler);
        default: the CPUs this process may use. 1 runs in this process only.
    engine : ``local`` (concurrent.futures processes) or ``dask`` (dask.distributed).
    scheduler : address of a running Dask scheduler, e.g. ``tcp://10.0.0.5:8786``; with the
        dask engine and no address a LocalCluster of ``jobs`` workers is started.
    retry_failed : also rerun points recorded as failed.

    Each point is written as soon as it is computed, by the process that computed it (with
    ``local``; with Dask by this process, so the workers need no disk shared with it), and only
    its summary rows are kept here. On KeyboardInterrupt the finished points are kept, the
    summary of what is done is written and the interrupt propagates.
    """
    from tqdm import tqdm

    from .io.summary import write_summary

    if engine not in ENGINES:
        raise SweepError(f"--engine {engine!r}: choose one of {', '.join(ENGINES)}")
    if scheduler is not None and engine != "dask":
        raise SweepError("--scheduler needs --engine dask")
    jobs = jobs or _cpu_count()
    if jobs < 1:
        raise SweepError(f"--jobs {jobs}: need at least 1")
    write_sweep_json(plan)
    todo = plan.to_run(retry_failed)
    by_id = {p.point_id: p for p in todo}
    tasks = [PointTask.of(plan, p) for p in todo]
    out_dir = os.path.abspath(plan.out_dir)             # the workers' cwd need not be ours
    result = SweepResult(plan=plan, summary=pd.DataFrame(),
                         skipped=[p.point_id for p in plan.points
                                  if not p.error and p.point_id in plan.done and p.point_id not in by_id])
    rows: dict[str, pd.DataFrame] = {}  # point id -> its summary rows (new points, worker errors)
    failed = sum(1 for p in plan.points
                 if p.error or (p.point_id in plan.done_failed and p.point_id not in by_id))
    bar = tqdm(total=len(tasks), desc=plan.study.name, unit="pt", disable=None if progress else True,
               dynamic_ncols=True, leave=False)
    bar.set_postfix(failed=failed)

    def on_done(task: PointTask, rec: PointRecord | None, err: BaseException | None) -> None:
        nonlocal failed
        p = by_id[task.point_id]
        if rec is not None:        # written (by the worker, or here for Dask)
            status = rec.status
            rows[p.point_id] = rec.rows
        else:                      # not written: a rerun tries the point again
            status = "worker_error"
            rows[p.point_id] = pd.DataFrame(
                {"controller": list(plan.controllers), "status": status,
                 "message": f"{type(err).__name__}: {err}"})
        result.ran.append(p.point_id)
        failed += status != "ok"
        bar.set_postfix(failed=failed)
        bar.update(1)

    try:
        if not tasks:
            pass
        elif engine == "dask":
            _run_dask(tasks, out_dir, scheduler, jobs, on_done)
        elif jobs == 1 or len(tasks) == 1:
            _run_serial(tasks, out_dir, on_done)
        else:
            _run_processes(tasks, out_dir, min(jobs, len(tasks)), on_done)
    finally:
        bar.close()
        result.summary = collect_summary(plan, rows)
        write_summary(plan.out_dir / "summary.csv", result.summary)
        result.files.append(plan.out_dir / "summary.csv")
    if plots and isinstance(plan.study.spec, SweepSpec):
        from .studies.figures import plot_sweep
        for ps in plan.study.spec.plots:
            result.files.append(plot_sweep(result.summary, ps, plan.out_dir / ps.file,
                                           ps.title or plan.study.spec.description or plan.study.name))
    return result


def _cpu_count() -> int:
    try:
        return len(os.sched_getaffinity(0))
    except AttributeError:  # pragma: no cover - not Linux
        return os.cpu_count() or 1
