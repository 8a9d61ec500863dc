"""A study file as ``drillctl sweep`` reads it: one of the study kinds (the union below), its
base scenario, and the overrides applied to that base.

Each study kind owns its schema: ``kind: sweep`` is :class:`drillctl.sweep.spec.SweepSpec`,
``kind: ar_prediction`` (Fig 19b) is :class:`drillctl.studies.ar_prediction.ARPredictionSpec`,
``kind: spectrum`` (Figs 16-17) is :class:`drillctl.sweep.spectrum.SpectrumSpec`, which runs as
the sweep its ``to_sweep`` gives (:attr:`Study.sweep`). A new study kind adds its spec to
:data:`StudySpec` and its checks to :func:`_check_study`.
"""
from __future__ import annotations

import copy
import os
from dataclasses import dataclass, field
from pathlib import Path
from typing import Annotated, Any, Union

from pydantic import Field, ValidationError

from ..errors import ScenarioError, SweepError
from ..scenario import Scenario, parse_override, parse_scenario, read_scenario_data, read_yaml, set_field
from ..scenario.overrides import canonical_path
from ..scenario.yamlfile import StrictModel, format_errors
from ..studies.ar_prediction import ARPredictionSpec
from .spec import SweepSpec
from .spectrum import SpectrumSpec

__all__ = ["StudySpec", "Study", "load_study", "STUDY_KINDS", "SWEEP_SET"]

StudySpec = Annotated[Union[SweepSpec, ARPredictionSpec, SpectrumSpec], Field(discriminator="kind")]
#: the ``kind`` of every study file
STUDY_KINDS = ("sweep", "ar_prediction", "spectrum")


class _StudyFile(StrictModel):
    study: StudySpec


def study_json_schema() -> str:
    """The JSON Schema of a study file, one of ``kind: sweep``, ``ar_prediction`` or ``spectrum``
    by its ``kind`` (``drillctl schema sweep``): from the models that validate the files
    (:func:`load_study`) and write docs/scenarios.md. Checks that relate several keys (a plot's
    x is a value of the sweep, a field set once) are the models' own, not in the schema."""
    import json

    from pydantic import TypeAdapter

    schema = TypeAdapter(StudySpec).json_schema()
    return json.dumps({"title": "drillctl study file", **schema}, indent=2)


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
    sweep_set : the overrides of the study file's own fields (``--sweep-set``), path -> value, in
        order; already applied to ``spec``.
    sweep : the sweep that runs it (the spec itself for ``kind: sweep``; None for a study that
        is not a sweep).
    """

    spec: SweepSpec | ARPredictionSpec | SpectrumSpec
    source: Path
    name: str
    base_path: Path
    base_data: dict
    fixed: dict[str, Any]
    base: Scenario
    sweep: SweepSpec | None = None
    sweep_set: dict[str, Any] = field(default_factory=dict)

    @property
    def changes(self) -> dict[str, dict[str, Any]]:
        """What the command line changed, as a folder's sweep.json records it
        (:func:`drillctl.io.folder.check_sweep_folder`): ``--set`` (the base's overrides that are
        not the file's own ``set``) and ``--sweep-set``."""
        return {"--set": {k: v for k, v in self.fixed.items() if k not in self.spec.set},
                "--sweep-set": dict(self.sweep_set)}


def _is_scenario(data: dict) -> bool:
    """A mapping without a study ``kind`` whose keys are a scenario's (and not only the ones a
    study file shares with it: base, name, description)."""
    keys = set(data) - {"base", "name", "description"}
    return "kind" not in data and bool(keys) and keys <= set(Scenario.model_fields)


#: the option of ``drillctl sweep`` (and ``validate``) that overrides a field of the study file itself
SWEEP_SET = "--sweep-set"


def _sweep_overrides(data: dict, items: list[str], source: Path) -> tuple[dict, dict[str, Any]]:
    """The study file's mapping with the ``--sweep-set`` items applied, and those items, path ->
    value (a repeated path: the last wins, as for ``--set``). The result is validated as the
    file is.

    A path is one of the file's own (``sample.n=64``, ``replicates=3``, ``seed=7``; list items by
    index or name, ``grid.Ts.values=[0.004, 0.005]``), except that ``set.<field>`` is one entry of
    the file's ``set`` (``set.duration=2``: its fields are dotted) and that giving an axis
    ``values`` drops its ``range`` (and ``range`` its ``values``): an axis has one of the two.
    """
    data, applied = copy.deepcopy(data), {}
    for item in items:
        try:
            key, value = parse_override(item, SWEEP_SET)
            head, _, rest = key.partition(".")
            if head == "kind":
                raise ScenarioError(f"{SWEEP_SET} {item!r}: the kind of a study cannot be changed")
            if head == "set" and rest:
                if not isinstance(data.setdefault("set", {}), dict):
                    raise ScenarioError(f"{source}: {SWEEP_SET} {key}: the file's set is not a mapping")
                data["set"][rest] = value
            else:
                _refuse_new_mapping(data, key, source)
                set_field(data, key, value, str(source), label=SWEEP_SET)
                _drop_other_of_axis(data, key)
        except ScenarioError as err:
            raise SweepError(str(err)) from None
        applied[key] = value
    return data, applied


def _refuse_new_mapping(data: dict, key: str, source: Path) -> None:
    """ScenarioError unless every mapping on ``key``'s way is in the file: ``--sweep-set`` changes
    what the file has (``sample.n`` of a file without ``sample`` would make a new mapping, which
    then fails as "sample.parameters: Field required")."""
    keys = key.split(".")
    node: Any = data
    for depth, k in enumerate(keys[:-1]):
        if isinstance(node, dict) and node.get(k) is None:
            have = ".".join(keys[:depth]) or "the file"
            raise ScenarioError(f"{source}: {SWEEP_SET} {key}: {have} has no {k!r} to change (give it whole: "
                                f"{SWEEP_SET} {'.'.join(keys[:depth + 1])}={{...}})")
        if isinstance(node, list):
            return                              # set_field names a list item that is not there
        node = node[k]
        if not isinstance(node, (dict, list)):
            return                              # set_field says what it is


def _drop_other_of_axis(data: dict, key: str) -> None:
    """After ``key`` (``grid.Ts.values``) was set: drop the axis's ``range`` (or, for ``...range``,
    its ``values``), so that the axis keeps the one it was given."""
    *parent, last = canonical_path(data, key).split(".")
    other = {"values": "range", "range": "values"}.get(last)
    if other is None or parent[:1] not in (["grid"], ["zip"]):
        return
    node: Any = data
    for k in parent:
        node = node[int(k)] if isinstance(node, list) else node[k]
    if isinstance(node, dict):
        node.pop(other, None)


def _read_spec(source: Path, sweep_set: list[str] | None = None
               ) -> tuple[SweepSpec | ARPredictionSpec | SpectrumSpec, dict[str, Any]]:
    """The validated study file, with the ``--sweep-set`` items applied first, and those items."""
    try:
        data = read_yaml(source)
    except ScenarioError as err:
        raise SweepError(str(err)) from None
    if not isinstance(data, dict):
        raise SweepError(f"{source}: a sweep file must be a mapping of keys")
    if _is_scenario(data):
        raise SweepError(f"{source}: a scenario file (no kind: sweep, ar_prediction or spectrum at the top), "
                         f"not a study: run it with drillctl run {source}")
    data, applied = _sweep_overrides(data, list(sweep_set or []), source)
    try:
        return _StudyFile.model_validate({"study": data}).study, applied
    except ValidationError as err:
        tags = " or ".join(f"kind: {k}" for k in STUDY_KINDS)
        what = f"sweep file (with {SWEEP_SET} {', '.join(applied)})" if applied else "sweep file"
        raise SweepError(format_errors(str(source), err, what, drop=("study", *STUDY_KINDS),
                                       tags=tags, model=_StudyFile)) from None


def _file_paths(spec, base_data: dict, source: Path) -> dict[str, tuple[str, str]]:
    """Canonical path (:func:`canonical_path`: list items by index) -> (the key of the file that
    sets it, the path as written there), for every path the file sets: axes, derived values,
    the points' noise seeds, ``set``. One field spelled two ways (``controllers.0.n`` and
    ``controllers.adaptive.n``) is refused: one value would be silently dropped."""
    set_by = spec.set_by() if isinstance(spec, (SweepSpec, SpectrumSpec)) else {}
    set_by.update({k: f"set.{k}" for k in spec.set})
    out: dict[str, tuple[str, str]] = {}
    for path, key in set_by.items():
        try:
            canon = canonical_path(base_data, path, str(source), label=key)
        except ScenarioError as err:
            raise SweepError(str(err)) from None
        if canon in out:
            other_key, other = out[canon]
            raise SweepError(f"{source}: {key}: {path!r} is the same field as {other!r} of {other_key} "
                             f"({canon} of the base); a field may be set only once")
        out[canon] = (key, path)
    return out


def _fixed_overrides(spec, overrides: list[str] | None, base_data: dict, source: Path) -> dict[str, Any]:
    """The file's ``set`` followed by the ``--set`` items, path -> value. A ``--set`` of a field
    the file already sets (its ``set``, an axis, a derived value, the points' noise seeds), in
    any spelling, is an error: it would be ignored, or silently win over the file."""
    fixed: dict[str, Any] = dict(spec.set)
    set_by = _file_paths(spec, base_data, source)
    for item in overrides or []:
        try:
            key, value = parse_override(item)
            canon = canonical_path(base_data, key, str(source))
        except ScenarioError as err:
            raise SweepError(str(err)) from None
        head = key.split(".")[0]
        if head in type(spec).model_fields and head not in Scenario.model_fields:
            raise SweepError(f"--set {key}: {head!r} is a field of the sweep file, not of its base scenario "
                             f"(--set changes the base); use {SWEEP_SET} {item}")
        if canon in set_by:
            where, spelled = set_by[canon]
            why = (f"the points' noise seeds derive from the sweep's seed: change it ({SWEEP_SET} seed=N)"
                   if canon == "noise.seed" and isinstance(spec, (SweepSpec, SpectrumSpec))
                   else f"change it with {SWEEP_SET} set.{spelled}={item.split('=', 1)[1]}"
                   if where.startswith("set.") else "remove one of the two")
            also = f" (as {spelled!r})" if spelled != key else ""
            raise SweepError(f"--set {key}: this field is set by the sweep file's {where}{also}; {why}")
        fixed[key] = value                      # a repeated --set: the last wins, as for run
    return fixed


def _spectrum_problems(spec: SpectrumSpec, base_path: Path, base: Scenario) -> list[str]:
    out: list[str] = []
    names = [c.name for c in base.controllers]
    for i, c in enumerate(spec.controllers or []):
        if c not in names:
            out.append(f"controllers.{i}: no controller {c!r} in {base_path} (it has {names})")
    run = spec.controllers or names
    for i, c in enumerate(spec.ratio):
        if c not in run:
            out.append(f"ratio.{i}: {c!r} is not run by this study (it runs {run})")
    if spec.friction >= len(base.friction) or spec.stage >= len(base.friction[spec.friction].stages):
        out.append(f"friction/stage: {base_path} has no friction.{spec.friction}.stages.{spec.stage}")
    elif base.friction[spec.friction].stages[spec.stage].kind != "sinusoid":
        out.append(f"stage: friction.{spec.friction}.stages.{spec.stage} of {base_path} is not of kind sinusoid")
    n = len(base.plant.inertias)
    for i, fig in enumerate(spec.figures):
        if fig.body >= n:
            out.append(f"figures.{i}.body: body {fig.body} is not in the chain of {n} bodies")
    return out


def _base_problems(spec, base_path: Path, base: Scenario) -> list[str]:
    """Every ``key: problem`` of the study file against its base scenario: controllers it does
    not have, plots of columns its summary will not have, a spectrum's friction stage."""
    out: list[str] = []
    names = [c.name for c in base.controllers]
    if isinstance(spec, SpectrumSpec):
        out += _spectrum_problems(spec, base_path, base)
    elif isinstance(spec, SweepSpec):
        for i, c in enumerate(spec.controllers or []):
            if c not in names:
                out.append(f"controllers.{i}: no controller {c!r} in {base_path} (it has {names})")
        for i, p in enumerate(spec.plots):
            for j, c in enumerate(p.controllers or []):
                if c not in (spec.controllers or names):
                    out.append(f"plots.{i}.controllers.{j}: {c!r} is not run by this sweep")
        focus = spec.sample.focus if spec.sample is not None else None
        if focus is not None and focus not in (spec.controllers or names):
            out.append(f"sample.focus: {focus!r} is not run by this sweep (it runs {spec.controllers or names})")
        try:
            drilling = any(getattr(f, "kind", None) == "bit_rock" for f in base.friction)
            spec.check_plot_columns(len(base.plant.inertias), drilling)      # before any point runs
        except ValueError as err:
            out.append(str(err))
    elif spec.controller not in names:
        out.append(f"controller: no controller {spec.controller!r} in {base_path} (it has {names})")
    return out


def load_study(path: str | os.PathLike[str], overrides: list[str] | None = None,
               sweep_set: list[str] | None = None) -> Study:
    """Read and validate a sweep file and its base scenario.

    ``overrides`` are ``path=value`` strings (``--set``) applied to the base scenario after the
    file's ``set``; ``sweep_set`` are ``path=value`` strings (``--sweep-set``) applied to the
    study file itself before it is validated (``sample.n=64``). Raises :class:`SweepError`
    naming the file and the key path.
    """
    source = Path(path)
    spec, applied = _read_spec(source, sweep_set)
    base_path = Path(os.path.normpath(source.parent / spec.base))
    try:
        base_data = read_scenario_data(base_path)       # a scenario's own base: resolved
    except ScenarioError as err:
        raise SweepError(f"{source}: base: {err}") from None
    if not isinstance(base_data, dict):
        raise SweepError(f"{source}: base: {base_path} is not a scenario mapping")
    fixed = _fixed_overrides(spec, overrides, base_data, source)
    base_data = copy.deepcopy(base_data)
    try:
        for key, value in fixed.items():
            set_field(base_data, key, value, str(source), label="set" if key in spec.set else "--set")
        base = parse_scenario(base_data, f"{base_path} (base of {source})")
    except ScenarioError as err:
        raise SweepError(str(err)) from None
    problems = _base_problems(spec, base_path, base)
    if len(problems) == 1:
        raise SweepError(f"{source}: {problems[0]}")
    if problems:                                # every one, not only the first (issue #40)
        what = f"sweep file (with {SWEEP_SET} {', '.join(applied)})" if applied else "sweep file"
        raise SweepError("\n".join([f"{source}: invalid {what}", *(f"  {p}" for p in problems)]))
    sweep = spec if isinstance(spec, SweepSpec) else spec.to_sweep(base.Ts) if isinstance(spec, SpectrumSpec) else None
    return Study(spec=spec, source=source, name=spec.name or source.stem, base_path=base_path,
                 base_data=base_data, fixed=fixed, base=base, sweep=sweep, sweep_set=applied)
