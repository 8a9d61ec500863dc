"""The schema of a sweep file (``kind: sweep``): axes, zipped axes, derived values, figures.

A sweep file names a base scenario, the axes to vary (any dotted scenario field), values derived
from them by safe arithmetic (:mod:`drillctl.studies.expr`), the controllers to run and the
figures to draw. Every point is a scenario: the base with the point's overrides, validated like
any scenario file (:mod:`.plan`).
"""
from __future__ import annotations

import math
import re
from typing import Annotated, Any, Literal, Union

import numpy as np
from pydantic import Field, field_validator, model_validator

from ..analysis.metrics import BIT_METRICS, numeric_metric_names
from ..scenario.models import MAX_DESCRIPTION, MAX_SEED
from ..scenario.yamlfile import FILE_NAME, IDENTIFIER, StrictModel
from ..studies.expr import FUNCTIONS, Expr, ExprError
from .sampling import SampleSpec

#: the most points a sweep may have unless its file raises ``max_points``
MAX_POINTS = 100_000

__all__ = ["MAX_POINTS", "RangeSpec", "AxisSpec", "ZipSpec", "DerivedSpec", "PlotSpec", "SweepSpec", "RESERVED",
           "metric_columns"]

_NAME = IDENTIFIER


def metric_columns(n_bodies: int, drilling: bool = False) -> tuple[str, ...]:
    """The numeric result columns of a sweep's summary.csv on a chain of ``n_bodies`` bodies (what
    a plot's ``y`` may name): each run's metrics (:func:`drillctl.analysis.metrics.numeric_metric_names`),
    a drilling bit's (:data:`~drillctl.analysis.metrics.BIT_METRICS`) when ``drilling``, and the
    point's wall time ``wall_s`` [s]."""
    return (*numeric_metric_names(n_bodies), *(BIT_METRICS if drilling else ()), "wall_s")


#: columns of summary.csv that no axis or derived value may take as its name (the peak-to-peak
#: columns ``p2p_body<i>`` depend on the chain and are refused by their pattern)
RESERVED = frozenset({"point", "point_id", "seed", "controller", "scenario", "scenario_sha", "converged", "steady",
                      "status", "message",
                      *(c for c in metric_columns(2, drilling=True) if not c.startswith("p2p_body"))})
Scalar = Union[bool, int, float, str]


class RangeSpec(StrictModel):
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

    def count(self) -> int:
        """How many values :meth:`values` gives, without making them."""
        if self.num is not None:
            return self.num
        return int(math.floor((self.stop - self.start) / self.step + 1e-9)) + 1

    def values(self) -> list[int] | list[float]:
        if self.num is not None:
            raw = np.linspace(self.start, self.stop, self.num)
        else:
            k = int(math.floor((self.stop - self.start) / self.step + 1e-9))
            raw = self.start + self.step * np.arange(k + 1)
            if float(self.start).is_integer() and float(self.step).is_integer():
                return [int(round(v)) for v in raw]           # an integer range gives integers
        return [float(f"{v:.12g}") for v in raw]


class AxisSpec(StrictModel):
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

    def count(self) -> int:
        """How many values the axis takes, without making them."""
        return len(self.values) if self.values is not None else self.range.count()


class ZipSpec(StrictModel):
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


class DerivedSpec(StrictModel):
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


class PlotSpec(StrictModel):
    """A figure of the sweep: ``y`` against ``x``, one line per ``hue`` value (and per
    controller when several run and ``hue`` is not ``controller``). Rows of the other axes
    (e.g. replicates) are averaged, with their spread as error bars. Failed points are drawn
    as red crosses on the x axis; finished but not converged runs as open markers."""

    kind: Literal["line"]
    x: str
    y: str = Field("Jx", pattern=_NAME)         # one of metric_columns(n), checked by load_study
    hue: str | None = None
    hue_unit: str = Field("", max_length=40, description="unit of the hue values in the legend ('Ts = 0.005 s')")
    controllers: list[str] | None = None
    file: str = Field(..., pattern=FILE_NAME[:-1] + r"\.png$")
    title: str = ""
    xlabel: str | None = None
    ylabel: str | None = None
    xscale: Literal["linear", "log"] = "linear"
    yscale: Literal["linear", "log"] = "linear"
    errorbars: Literal["sd", "sem", "ci95", "none"] = Field(
        "sd", description="spread of the averaged rows: standard deviation, standard error of the mean, the "
                          "95 % Student-t confidence interval of the mean, none")
    mark_unsettled: bool = Field(True, description="open markers on runs that did not settle "
                                                   "(meaningless with noise: the errors never stop moving)")


class SweepSpec(StrictModel):
    """A parameter sweep: the cartesian product of ``grid`` axes and ``zip`` groups."""

    kind: Literal["sweep"]
    name: str | None = Field(None, pattern=FILE_NAME, description="default: the file's stem")
    description: str = Field("", max_length=MAX_DESCRIPTION)
    base: str = Field(..., min_length=1, description="base scenario, relative to the sweep file")
    seed: Annotated[int, Field(ge=0, le=MAX_SEED)] = Field(0, description="the points' noise seeds derive from it")
    controllers: list[str] | None = Field(None, min_length=1, description="default: all of the base's")
    set: dict[str, Any] = Field(default_factory=dict, description="dotted field -> value for every point")
    grid: list[AxisSpec] = Field(default_factory=list)
    zip: list[ZipSpec] = Field(default_factory=list)
    derived: list[DerivedSpec] = Field(default_factory=list)
    plots: list[PlotSpec] = Field(default_factory=list)
    sample: SampleSpec | None = Field(
        None, description="quasi-random points of a box of parameters (drillctl.sweep.sampling): a factor of the "
                          "sweep's points like a zip group")
    store: Literal["points", "summary"] | None = Field(
        None, description="points: a folder per point with its traces; summary: only each point's summary rows, "
                          "appended to one journal and written to summary.parquet (default: summary with sample, "
                          "else points)")
    replicates: Annotated[int, Field(ge=1, le=100_000)] = Field(
        1, description="runs of each point, each with its own noise seed (every controller of a replicate on "
                       "the same noise): read as a last grid axis {name: replicate, range: 0..k-1}, and the sweep "
                       "writes stats.csv (mean and 95 % t interval per point and controller) and paired.csv "
                       "(paired differences, win rates)")
    max_points: Annotated[int, Field(ge=1)] = Field(
        MAX_POINTS, description=f"the most points this sweep may have (default {MAX_POINTS}): the product of the "
                                "grid axes' lengths and the zip groups' lengths, checked before any point is made; "
                                "raise it here to run a larger sweep")

    @model_validator(mode="before")
    @classmethod
    def _replicates(cls, data: Any) -> Any:
        """``replicates: k`` (k > 1) as the last grid axis ``replicate`` = 0..k−1; what is stored
        (sweep.json) is that axis with ``replicates: 1``, which reads back the same."""
        if not (isinstance(data, dict) and isinstance(data.get("replicates"), int) and data["replicates"] > 1):
            return data
        grid = list(data.get("grid") or [])
        if any(isinstance(a, dict) and a.get("name") == "replicate" for a in grid):
            raise ValueError("replicates: a grid axis is already named replicate")
        k = data["replicates"]
        return {**data, "replicates": 1, "grid": [*grid, {"name": "replicate", "range": {"start": 0, "stop": k - 1,
                                                                                          "step": 1}}]}

    def axes(self) -> list[AxisSpec]:
        """The grid and zip axes and the sampled parameters (each has a name and a path)."""
        return list(self.grid) + [a for z in self.zip for a in z.axes] + list(self.sample.parameters if self.sample
                                                                           else [])

    @property
    def summary_only(self) -> bool:
        """Whether a point keeps only its summary rows (``store: summary``, the default with ``sample``)."""
        return (self.store or ("summary" if self.sample else "points")) == "summary"

    def _keys(self) -> list[tuple[str, str, str | None]]:
        """(key in this file, value name, scenario path) of every axis and derived value."""
        out = [(f"grid.{i}", a.name, a.path) for i, a in enumerate(self.grid)]
        out += [(f"zip.{i}.axes.{j}", a.name, a.path) for i, z in enumerate(self.zip) for j, a in enumerate(z.axes)]
        if self.sample:
            out += [(f"sample.parameters.{i}", p.name, p.path) for i, p in enumerate(self.sample.parameters)]
        return out + [(f"derived.{i}", d.name, d.path) for i, d in enumerate(self.derived)]

    def n_points(self) -> int:
        """The number of points: the product of the grid axes' and the zip groups' lengths,
        counted without enumerating them."""
        return math.prod([a.count() for a in self.grid] + [z.axes[0].count() for z in self.zip]
                         + ([self.sample.n] if self.sample else []))

    def set_by(self) -> dict[str, str]:
        """Scenario path -> the key of this file that sets it for every point (axes, derived
        values, the derived noise seed)."""
        where = {path: f"{key}.path" for key, _, path in self._keys() if path}
        where["noise.seed"] = "seed"
        return where

    @model_validator(mode="after")
    def _names(self):
        if not self.grid and not self.zip and not self.sample:
            raise ValueError("a sweep needs at least one axis in grid or zip, or a sample")
        n = self.n_points()
        if n > self.max_points:                     # before any axis is expanded: 10^7 points would hang
            sizes = " x ".join(str(a.count()) for a in self.grid) or "1"
            zips = "".join(f" x {z.axes[0].count()} (zip.{i})" for i, z in enumerate(self.zip))
            zips += f" x {self.sample.n} (sample)" if self.sample else ""
            raise ValueError(f"max_points: {n} points ({sizes}{zips}) exceed the cap of {self.max_points}; "
                             f"set max_points: {n} in the sweep file to run them")
        problems: list[str] = []                    # every problem of the file, not only the first
        for i, a in enumerate(self.grid):
            vals = [repr(v) for v in a.points()]
            if len(set(vals)) != len(vals):
                problems.append(f"grid.{i}.values: values of axis {a.name} must be unique (a repeated one "
                                "is the same point)")
        keyed = self._keys()                        # (key of this file, value name, scenario path)
        names = [n for _, n, _ in keyed]
        for key, n, _ in keyed:
            if n in RESERVED or n in FUNCTIONS or re.fullmatch(r"p2p_body[0-9]+", n):
                problems.append(f"{key}.name: {n!r} cannot name a value (reserved: "
                                f"{', '.join(sorted(RESERVED | set(FUNCTIONS)))})")
        for j, (key, n, _) in enumerate(keyed):
            if n in names[:j]:
                problems.append(f"{key}.name: value names must be unique, {n!r} is repeated")
        paths = [(key + ".path", p) for key, _, p in keyed if p] + [(f"set.{p}", p) for p in self.set]
        seen: dict[str, str] = {}
        for key, p in paths:
            if p == "noise.seed":
                problems.append(f"{key}: noise.seed is derived from the sweep's seed; use a value without "
                                "a path (e.g. a replicate axis) to vary it")
            if p in seen:
                problems.append(f"{key}: {p!r} is set by {seen[p]} already; a field may be set only once")
            seen[p] = key
        known = {a.name for a in self.axes()}
        for i, d in enumerate(self.derived):
            missing = sorted(d.compiled().names - known)
            if missing:
                problems.append(f"derived.{i}.expr: unknown name(s) {missing} in {d.name}; "
                                f"known here: {sorted(known)}")
            known.add(d.name)
        numeric = {d.name for d in self.derived} | {
            a.name for a in self.axes() if all(isinstance(v, (int, float)) for v in
                                               (a.points() if isinstance(a, AxisSpec)
                                                else a.labels or a.values or [0.0]))}
        for i, p in enumerate(self.plots):
            if p.x not in numeric:
                why = "takes non-numeric values" if p.x in known else "is not a value of the sweep"
                problems.append(f"plots.{i}.x: {p.x!r} {why}; x must be a numeric value of the sweep "
                                f"({', '.join(sorted(numeric)) or 'none here'})")
            if p.hue is not None and p.hue not in known and p.hue != "controller":
                problems.append(f"plots.{i}.hue: {p.hue!r} is neither a value of the sweep nor 'controller'")
        if problems:
            raise ValueError("\n".join(problems))
        return self

    def check_plot_columns(self, n_bodies: int, drilling: bool = False) -> None:
        """Raise ValueError naming ``plots.<i>.y`` when a plot's ``y`` is not a numeric result
        column of the summary this sweep writes on a chain of ``n_bodies`` bodies (``drilling``:
        under the bit–rock law)."""
        columns = metric_columns(n_bodies, drilling)
        for i, p in enumerate(self.plots):
            if p.y not in columns:
                raise ValueError(f"plots.{i}.y: {p.y!r} is not a numeric column of this sweep's summary.csv "
                                 f"({n_bodies} bodies: {', '.join(columns)})")

