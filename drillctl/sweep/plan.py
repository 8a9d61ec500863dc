"""Planning a sweep: expand the axes into points, resolve and validate each point's scenario,
and find the points already finished in the output folder.

``point_id`` is a hash of the point's resolved overrides (the file's ``set``, the command's
``--set``, the axis and derived values, the derived noise seed), so rerunning a sweep finds
the points it already finished and skips them; a point whose base scenario changed since
(``point.json`` keeps a hash of the whole resolved scenario) is run again, and so is one whose
files are not those its ``point.json`` records the sha256 of (edited or damaged since).

Every point's noise seed is derived from the sweep's ``seed`` and the point's values with
``numpy.random.SeedSequence``, so results depend neither on the number of workers nor on the
order in which they finish.
"""
from __future__ import annotations

import copy
import hashlib
import itertools
import json
import math
import os
import pickle
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import TYPE_CHECKING, Any, Callable, Iterator

import numpy as np
from pydantic import ValidationError

from ..errors import ScenarioError, SweepError
from ..io.digest import mismatch
from ..io.provenance import code_fingerprint
from ..scenario import Scenario, scenario_errors, set_field
from ..studies.expr import ExprError, ExprLimitError
from .layout import POINT_FILES, canonical_json, point_dir
from .spec import SweepSpec

if TYPE_CHECKING:  # pragma: no cover - a worker imports this module without the study kinds (pandas)
    from .study import Study

__all__ = ["Point", "SweepPlan", "plan_sweep", "iter_points", "value_names", "Resolution", "corner_points",
           "points_at", "inside_points", "n_corners",
           "point_seed", "point_dir", "read_point_meta", "point_damage", "canonical_json"]


def _sha(obj: Any) -> str:
    return hashlib.sha256(canonical_json(obj).encode()).hexdigest()


def point_seed(sweep_seed: int, key: Any) -> int:
    """The noise seed of a point: ``SeedSequence([sweep_seed, *words of sha256(key)])``'s first
    32-bit word. It depends only on the sweep's seed and the point's values."""
    digest = hashlib.sha256(canonical_json(key).encode()).digest()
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
    scenario_sha : hash of ``scenario``, the controllers run and the code that computes them
        (:func:`drillctl.io.provenance.code_fingerprint`): a point finished with another base
        scenario or by other code is run again.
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
    #: point id -> why its files are not those its point.json records (edited or damaged since
    #: they were written): such a point is not done, and is computed again
    damaged: dict[str, str] = field(default_factory=dict)

    @property
    def n_points(self) -> int:
        return len(self.points)

    @property
    def invalid(self) -> list[Point]:
        return [p for p in self.points if p.error]

    def to_run(self, retry_failed: bool = False) -> list[Point]:
        skip = self.done - (self.done_failed if retry_failed else frozenset())
        return [p for p in self.points if not p.error and p.point_id not in skip]


class _Columns:
    """Values walked together, as a sequence of dicts made when asked for (a sample of 10^5
    points is kept as its columns, not as 10^5 dicts)."""

    def __init__(self, names: list[str], columns: list):
        self.names, self.columns = names, columns

    def __len__(self) -> int:
        return len(self.columns[0])

    def __getitem__(self, i: int) -> dict[str, Any]:
        return {n: c[i] for n, c in zip(self.names, self.columns)}


def _factors(spec: SweepSpec) -> list[_Columns]:
    """The factors of the points, the first slowest: the grid axes, the zip groups, the sample."""
    factors = [_Columns([a.name], [a.points()]) for a in spec.grid]
    factors += [_Columns([a.name for a in z.axes], [a.points() for a in z.axes]) for z in spec.zip]
    if spec.sample is not None:
        factors.append(_Columns([p.name for p in spec.sample.parameters], spec.sample.columns(spec.seed)))
    return factors


def _expand(spec: SweepSpec) -> Iterator[dict[str, Any]]:
    """The points' values, the first factor slowest: the grid axes, the zip groups, the sample."""
    factors = _factors(spec)
    for idx in itertools.product(*[range(len(f)) for f in factors]):
        values: dict[str, Any] = {}
        for f, i in zip(factors, idx):
            values.update(f[i])
        yield values


def _unknown_key_locs(err: ValidationError) -> list[str]:
    """The key paths of the unknown keys, as --set takes them: without the union tags pydantic puts
    in a location (a controller's or a friction entry's after its index, the plant's after plant)."""
    from ..scenario.friction_spec import FRICTION_KINDS
    from ..scenario.models import CONTROLLER_KINDS

    def tag(loc: tuple, j: int) -> bool:
        before = loc[j - 1] if j else None
        return ((isinstance(before, int) and loc[j] in (*CONTROLLER_KINDS, *FRICTION_KINDS))
                or (before == "plant" and loc[j] in ("chain", "distributed")))

    return [".".join(str(p) for j, p in enumerate(e["loc"]) if not tag(e["loc"], j))
            for e in err.errors() if e["type"] == "extra_forbidden"]


def _derive(values: dict[str, Any], derived) -> str:
    """Add the derived values to ``values`` in place; the error of the first that fails ("" if none)."""
    for i, (d, expr) in enumerate(derived):
        try:
            v = expr.evaluate(values)
        except ExprLimitError as err:   # a bound on its cost: the file's fault, not the point's
            raise SweepError(f"derived.{i} ({d.name}): {err} (at {values})") from None
        except ExprError as err:
            return f"derived.{i} ({d.name}): {err}"
        # 12 significant digits, as range values: 0.1 * 3 reads 0.3, and ids do not
        # depend on the last bit of a platform's arithmetic
        values[d.name] = float(f"{v:.12g}") if isinstance(v, float) else v
    return ""


def _copy(data: dict) -> dict:
    """A deep copy of scenario data (YAML's dicts, lists and scalars): pickle's round trip,
    ~6x faster than copy.deepcopy, which was half of a plan's time."""
    return pickle.loads(pickle.dumps(data, pickle.HIGHEST_PROTOCOL))


class _Resolver:
    """Sets a point's overrides on the base scenario and validates the result. A path that
    does not resolve, or names an unknown key, is an error of the file (:class:`SweepError`,
    checked once per path); a value the validator rejects makes only that point invalid."""

    def __init__(self, study: Study, where_of: dict[str, str]):
        self.study, self.where_of, self.src = study, where_of, str(study.source)
        self.checked: set[str] = set()

    def _set(self, data: dict, path: str, value: Any) -> None:
        try:
            set_field(data, path, value, self.src, label=self.where_of[path])
        except ScenarioError as err:
            raise SweepError(f"{err} (in {self.study.base_path})") from None

    def _check_path(self, path: str, value: Any) -> None:
        probe = copy.deepcopy(self.study.base_data)
        self._set(probe, path, value)
        try:
            Scenario.model_validate(probe)
        except ValidationError as err:
            bad = _unknown_key_locs(err)
            if bad:
                from ..scenario.yamlfile import did_you_mean, keys_at

                loc = next(e["loc"] for e in err.errors() if e["type"] == "extra_forbidden")
                hint = did_you_mean(loc[-1], keys_at(Scenario, loc[:-1]) or ())
                raise SweepError(f"{self.src}: {self.where_of[path]}: {path!r} is not a scenario field "
                                 f"(unknown key {bad[0]}){hint}") from None

    def resolve(self, overrides: dict[str, Any]) -> tuple[dict | None, str]:
        """(the point's scenario data, "") or (None, why the validator rejected it)."""
        data = _copy(self.study.base_data)
        for path, value in overrides.items():
            if isinstance(value, (dict, list)):  # a choice's value: later paths set into it, a copy
                value = _copy(value)
            self._set(data, path, value)
            if path not in self.checked:        # unknown keys are the file's fault, not the value's
                self.checked.add(path)
                self._check_path(path, value)
        try:
            Scenario.model_validate(data)
        except ValidationError as err:
            return None, "rejected by the scenario validator: " + "; ".join(
                line.strip() for line in scenario_errors("", err).splitlines()[1:])
        return data, ""


def _items(spec: SweepSpec) -> list[tuple[str, str | None, Any]]:
    """(name, path, what the path is set to for a column value, or None: the value itself) of
    every axis, sampled parameter and derived value."""
    return [(a.name, a.path, getattr(a, "value_for", None) if getattr(a, "labels", None) else None)
            for a in [*spec.axes(), *spec.derived]]


def _make_point(index: int, values: dict[str, Any], study: Study, derived, items: list,
                key: Callable[[str], str] | None = None) -> Point:
    """The point's values (the derived ones added), overrides, seed and id; not yet resolved
    (its ``scenario_sha`` is ``key(point_id)``, or empty)."""
    spec = study.sweep
    error = _derive(values, derived)
    overrides: dict[str, Any] = {}              # path -> value, set on the base scenario
    free: dict[str, Any] = {}                   # values without a path (still part of the id)
    for name, path, value_for in items:
        if name in values:
            if path:
                overrides[path] = value_for(values[name]) if value_for else values[name]
            else:
                free[name] = values[name]
    seed = point_seed(spec.seed, {"fixed": study.fixed, "overrides": overrides, "free": free})
    overrides["noise.seed"] = seed
    point_id = _sha({"fixed": study.fixed, "overrides": overrides, "free": free})[:16]
    return Point(index=index, values=dict(values), overrides=overrides, seed=seed,
                 point_id=point_id, scenario=None, scenario_sha=key(point_id) if key else "", error=error)


class Resolution:
    """Resolves and validates points of one study (:func:`iter_points` made them unresolved)."""

    def __init__(self, study: Study, controllers: tuple[str, ...]):
        self.resolver, self.controllers = _Resolver(study, study.sweep.set_by()), controllers

    def __call__(self, p: Point) -> Point:
        """``p`` with its scenario and, unless it has one already (a summary-only sweep's key),
        its hash (of the scenario, the controllers and the code); or with the error that makes
        it invalid."""
        if p.error:
            return p
        scenario, error = self.resolver.resolve(p.overrides)
        sha = p.scenario_sha or (_sha({"scenario": scenario, "controllers": self.controllers,
                                       "code": code_fingerprint()}) if scenario else "")
        return replace(p, scenario=scenario, scenario_sha=sha, error=error)


def value_names(spec: SweepSpec) -> tuple[str, ...]:
    """The names of a point's values: the axes (and sampled parameters), then the derived values."""
    return tuple([a.name for a in spec.axes()] + [d.name for d in spec.derived])


def iter_points(study: Study, controllers: tuple[str, ...], resolve: bool = True,
                key: Callable[[str], str] | None = None) -> Iterator[Point]:
    """The sweep's points in order, each made (values, overrides, seed, id) only when it is
    asked for, and resolved and validated (:class:`Resolution`) unless ``resolve`` is False
    (its ``scenario_sha`` is then ``key(point_id)``)."""
    spec = study.sweep
    derived = [(d, d.compiled()) for d in spec.derived]
    items = _items(spec)
    resolution = Resolution(study, controllers) if resolve else None
    for i, values in enumerate(_expand(spec)):
        p = _make_point(i, values, study, derived, items, key)
        yield resolution(p) if resolution else p


def points_at(study: Study, indices, key: Callable[[str], str] | None = None) -> Iterator[Point]:
    """The points at positions ``indices`` of the sweep's order (as :func:`iter_points` makes
    them, not resolved; its ``scenario_sha`` is ``key(point_id)``), each made without the others.
    An index beyond the last point is skipped."""
    spec = study.sweep
    factors = _factors(spec)
    sizes = [len(f) for f in factors]
    n = math.prod(sizes)
    derived = [(d, d.compiled()) for d in spec.derived]
    items = _items(spec)
    for index in indices:
        if not 0 <= index < n:
            continue
        values: dict[str, Any] = {}
        rest = index
        for f, size in zip(reversed(factors), reversed(sizes)):   # the last factor fastest
            rest, i = divmod(rest, size)
            values.update(f[i])
        yield _make_point(index, {k: values[k] for f in factors for k in f.names}, study, derived, items, key)


def inside_points(study: Study, controllers: tuple[str, ...], n: int, seed: int) -> Iterator[Point]:
    """``n`` points drawn at random inside the box of the sweep's axes, resolved and validated:
    each grid and zip axis at one of its values, each sampled parameter anywhere in its range (or
    at one of its values), uniformly (in log(value) with ``scale: log``), rounded as the sample's
    values are; drawn by ``numpy.random.default_rng(seed)``. They are points of the box, not of
    the file's sample: the sample itself is not computed (a dry run's check of a large sample)."""
    from .sampling import SampledColumn

    spec = study.sweep
    rng = np.random.default_rng(seed)
    columns: dict[str, Any] = {}
    for a in spec.grid:
        vals = a.points()
        columns[a.name] = [vals[i] for i in rng.integers(0, len(vals), n)]
    for z in spec.zip:
        picks = rng.integers(0, len(z.axes[0].points()), n)
        for a in z.axes:
            vals = a.points()
            columns[a.name] = [vals[i] for i in picks]
    if spec.sample is not None:
        for p in spec.sample.parameters:
            columns[p.name] = SampledColumn(p, rng.random(n))
    derived = [(d, d.compiled()) for d in spec.derived]
    items = _items(spec)
    resolution = Resolution(study, controllers)
    for i in range(n):
        yield resolution(_make_point(-1, {k: col[i] for k, col in columns.items()}, study, derived, items))


def n_corners(study: Study) -> int:
    """How many corners the box of a sampled sweep has (:func:`corner_points`; 0 without a sample)."""
    spec = study.sweep
    if spec.sample is None:
        return 0
    return math.prod(len(p.labels or p.values or (p.low, p.high)) for p in spec.sample.parameters)


def corner_points(study: Study, controllers: tuple[str, ...], most: int | None = None,
                  seed: int = 0) -> Iterator[Point]:
    """The corners of a sampled sweep's box, resolved and validated: each parameter at its low
    and high end (or each of its values), the grid and zip axes at their first values; none
    without a sample. With more than ``most`` corners, ``most`` of them drawn at random
    (``numpy.random.default_rng(seed)``, without repeats)."""
    spec = study.sweep
    if spec.sample is None:
        return
    ends = [p.labels or p.values or [p.low, p.high] for p in spec.sample.parameters]
    total = n_corners(study)
    if most is None or total <= most:
        combos: Iterator = itertools.product(*ends)
    else:
        picks = sorted(int(k) for k in np.random.default_rng(seed).choice(total, size=most, replace=False))
        combos = (_corner(ends, k) for k in picks)
    first = {a.name: a.points()[0] for a in spec.grid}
    first.update({a.name: a.points()[0] for z in spec.zip for a in z.axes})
    derived = [(d, d.compiled()) for d in spec.derived]
    items = _items(spec)
    resolution = Resolution(study, controllers)
    names = [p.name for p in spec.sample.parameters]
    for combo in combos:
        yield resolution(_make_point(-1, {**first, **dict(zip(names, combo))}, study, derived, items))


def _corner(ends: list, k: int) -> tuple:
    """The ``k``-th corner in :func:`itertools.product` order of ``ends``."""
    out = []
    for e in reversed(ends):
        k, i = divmod(k, len(e))
        out.append(e[i])
    return tuple(reversed(out))


def plan_sweep(study: Study, out_dir: str | os.PathLike[str]) -> SweepPlan:
    """Expand the axes, evaluate the derived values, resolve and validate every point's
    scenario, and look in ``out_dir`` for the points already finished.

    A path that does not resolve in the base scenario (or names an unknown key) is an error
    of the file (:class:`SweepError`); a value the scenario validator rejects, or a derived
    value that cannot be computed, makes only that point invalid.

    The planner of a grid sweep; ``drillctl.sweep.plan_sweep`` (:func:`drillctl.sweep.stream.plan_sweep`)
    gives a summary-only sweep's plan instead.
    """
    spec = study.sweep
    if spec is None:
        raise SweepError(f"{study.source}: a kind: {study.spec.kind} study is not a sweep")
    controllers = tuple(spec.controllers or [c.name for c in study.base.controllers])
    points = list(iter_points(study, controllers))
    seen: dict[str, int] = {}
    for p in points:
        if p.point_id in seen:
            raise SweepError(f"{study.source}: points {seen[p.point_id]} and {p.index} resolve to the "
                             f"same scenario values {p.values}")
        seen[p.point_id] = p.index
    out_dir = Path(out_dir)
    done, failed, damaged = set(), set(), {}
    for p in points:
        meta = read_point_meta(out_dir, p)
        if meta is not None:
            done.add(p.point_id)
            if meta.get("status") != "ok":
                failed.add(p.point_id)
        elif why := point_damage(out_dir, p):
            damaged[p.point_id] = why
    return SweepPlan(study=study, points=points, controllers=controllers, out_dir=out_dir,
                     done=frozenset(done), done_failed=frozenset(failed), value_names=value_names(spec),
                     damaged=damaged)


def _point_json(out_dir: Path, p: Point) -> dict | None:
    """point.json of point ``p`` computed with its scenario (by the current code), else None."""
    if p.error:
        return None
    try:
        meta = json.loads((point_dir(out_dir, p.point_id) / "point.json").read_text())
    except (OSError, ValueError):
        return None
    return meta if isinstance(meta, dict) and meta.get("scenario_sha") == p.scenario_sha else None


def point_damage(out_dir: Path, p: Point) -> str:
    """Why point ``p``, finished with its scenario, does not hold the files its point.json
    records (one missing, or edited or damaged since: its sha256 differs), naming the file;
    "" when it holds them, or when it is not such a point."""
    meta = _point_json(out_dir, p)
    return "" if meta is None else _damage(out_dir, p, meta)


def _damage(out_dir: Path, p: Point, meta: dict) -> str:
    d = point_dir(out_dir, p.point_id)
    recorded = meta.get("sha256")
    if not isinstance(recorded, dict) or set(recorded) != set(POINT_FILES):
        return mismatch(d, {}, "point.json")
    return mismatch(d, recorded, "point.json")


def read_point_meta(out_dir: Path, p: Point) -> dict | None:
    """point.json of a finished point with the same scenario whose files are those it records
    (:func:`point_damage`), else None."""
    meta = _point_json(out_dir, p)
    if meta is None or _damage(out_dir, p, meta):
        return None
    return meta

