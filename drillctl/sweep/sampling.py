"""Quasi-random samples of a sweep's parameters (``sample:`` of a sweep file; issue #26).

A sweep may draw its points from a box of parameters instead of (or besides) a grid: each
parameter is a scenario field with a range, linear or logarithmic, or a list of values to choose
from. ``scipy.stats.qmc`` gives ``n`` points of the unit cube, a scrambled Sobol' sequence or a
Latin hypercube, seeded by the file's ``seed`` (the same file gives the same points, on any
machine and with any number of workers); coordinate j of a point is mapped to parameter j:

- a range: ``low + u (high − low)``, or ``low (high/low)^u`` with ``scale: log``;
- values: the ``floor(u k)``-th of the k values (each with probability 1/k).

The sample is one factor of the sweep's points, like a ``zip`` group: with grid axes as well,
every sample meets every grid value. The values are rounded to 12 significant digits, as a
range's are, so that the ids of points do not depend on the last bit of a platform.
"""
from __future__ import annotations

import math
import re
from typing import Annotated, Any, Literal

import numpy as np
from pydantic import Field, model_validator

from ..scenario.yamlfile import IDENTIFIER, StrictModel

__all__ = ["ParameterSpec", "SampleSpec", "SampledColumn", "MAX_SAMPLES", "unit_sample"]

#: the most samples a sweep file may draw (the sweep's own max_points also applies)
MAX_SAMPLES = 1_000_000


class ParameterSpec(StrictModel):
    """One sampled quantity: ``low``..``high`` (``scale``: linear or log), or one of ``values``."""

    name: str = Field(..., pattern=IDENTIFIER, description="column name and expression variable")
    path: str | None = Field(None, min_length=1, description="dotted scenario field it sets")
    low: float | None = Field(None, allow_inf_nan=False, description="lower end of the range")
    high: float | None = Field(None, allow_inf_nan=False, description="upper end of the range")
    scale: Literal["linear", "log"] = Field("linear", description="log: uniform in log(value) (low > 0)")
    values: list[Any] | None = Field(None, min_length=1, description="choices, each drawn with probability 1/k")
    labels: list[str] | None = Field(None, description="a name for each of values: the column holds the name "
                                                       "(a value may then be a list or a mapping)")
    why: str = Field("", max_length=2000, description="the reasoning for the range (kept in sweep.json)")

    @model_validator(mode="after")
    def _source(self):
        if self.values is not None and (self.low is not None or self.high is not None):
            raise ValueError("give either low and high, or values, not both")
        if (self.values is None) == (self.low is None or self.high is None):
            raise ValueError("give either low and high, or values")
        if self.values is None:
            if not self.low < self.high:
                raise ValueError(f"low {self.low} must be < high {self.high}")
            if self.scale == "log" and self.low <= 0:
                raise ValueError(f"scale: log needs low > 0, got {self.low}")
        elif any(v == w for i, v in enumerate(self.values) for w in self.values[:i]):
            raise ValueError("values must be unique (a repeated one is drawn twice as often)")
        elif self.labels is None and not all(isinstance(v, (bool, int, float, str)) for v in self.values):
            raise ValueError("a list or mapping among values needs labels: a name for each value, which the "
                             "summary's column holds")
        elif self.labels is None and len({bool if isinstance(v, bool) else str if isinstance(v, str) else float
                                          for v in self.values}) > 1:
            raise ValueError("values of mixed types (numbers, strings, booleans) need labels: a summary's "
                             "column holds one type")
        if self.labels is not None and (self.values is None or len(self.labels) != len(self.values)
                                        or len(set(self.labels)) != len(self.labels)):
            raise ValueError("labels: give one unique name for each of values")
        return self

    @property
    def unit(self) -> str:
        """The parameter's unit as its ``why`` states it, by the convention of the shipped files:
        the first ``[...]`` (``"Coulomb torque [N m]: ..."`` -> ``"N m"``); "" when it states none."""
        m = re.search(r"\[([^\[\]]+)\]", self.why)
        return m.group(1) if m else ""

    def value_for(self, column_value: Any) -> Any:
        """What the parameter sets in the scenario for the value its column holds."""
        return self.values[self.labels.index(column_value)] if self.labels is not None else column_value

    def at(self, u: np.ndarray) -> list[Any]:
        """The parameter's values at unit coordinates ``u`` (in [0, 1))."""
        return list(SampledColumn(self, u))


class SampledColumn:
    """One parameter's values at the unit coordinates ``u``, each made when it is asked for: the
    range is mapped for all of them at once (numpy), the rounding to 12 digits (a string format,
    the slow part: 10^6 of them take seconds) and the choice are done one value at a time."""

    def __init__(self, param: ParameterSpec, u: np.ndarray):
        self.param, self.u = param, np.asarray(u, dtype=float)
        if param.values is not None:
            self.shown = param.labels if param.labels is not None else param.values
        elif param.scale == "log":
            self.raw = param.low * (param.high / param.low) ** self.u
        else:
            self.raw = param.low + self.u * (param.high - param.low)

    def __len__(self) -> int:
        return self.u.size

    def __getitem__(self, i: int) -> Any:
        if self.param.values is not None:
            k = len(self.shown)
            return self.shown[min(int(self.u[i] * k), k - 1)]
        return float(f"{self.raw[i]:.12g}")


class SampleSpec(StrictModel):
    """``n`` quasi-random points of the box of ``parameters``."""

    method: Literal["sobol", "lhs"] = Field("sobol", description="scrambled Sobol' sequence or Latin hypercube")
    n: Annotated[int, Field(ge=1, le=MAX_SAMPLES)] = Field(..., description="number of samples")
    parameters: list[ParameterSpec] = Field(..., min_length=1, description="the sampled quantities, one "
                                                                           "coordinate of the unit cube each")
    focus: str | None = Field(None, description="the controller whose wins the atlas maps (default: the first run)")

    @model_validator(mode="after")
    def _unique(self):
        names = [p.name for p in self.parameters]
        for i, n in enumerate(names):
            if n in names[:i]:
                raise ValueError(f"parameters.{i}.name: {n!r} is repeated")
        if all(p.values is not None for p in self.parameters):
            raise ValueError("parameters: every one is a choice, so samples would repeat points; sweep choices "
                             "with grid axes, and sample ranges")
        return self

    def columns(self, seed: int) -> list[SampledColumn]:
        """The sampled values, one column per parameter (n values each, made when asked for)."""
        u = unit_sample(self.method, len(self.parameters), self.n, seed)
        return [SampledColumn(p, u[:, j]) for j, p in enumerate(self.parameters)]


def unit_sample(method: str, d: int, n: int, seed: int) -> np.ndarray:
    """``n`` points of the unit cube [0, 1)^d, shape (n, d): the first n of a scrambled Sobol'
    sequence of 2^ceil(log2 n) points (its balance needs a power of 2; a prefix keeps the
    low discrepancy), or a Latin hypercube of n points; seeded by ``seed``.

    Examples
    --------
    A Latin hypercube has one point in each of the n strata of every coordinate:

    >>> u = unit_sample("lhs", 2, 8, seed=1)
    >>> sorted(np.floor(u[:, 0] * 8).astype(int).tolist()) == list(range(8))
    True
    """
    from scipy.stats import qmc

    rng = np.random.default_rng(seed)
    if method == "lhs":
        return qmc.LatinHypercube(d=d, rng=rng).random(n)
    m = max(0, math.ceil(math.log2(n)))
    return qmc.Sobol(d=d, scramble=True, rng=rng).random_base2(m)[:n]
