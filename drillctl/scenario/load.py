"""Loading a scenario: read the YAML (its ``base:`` resolved, :mod:`.inherit`), apply ``--set``
overrides, validate."""
from __future__ import annotations

import json
from pathlib import Path
from typing import Any

from pydantic import ValidationError

from ..errors import ScenarioError
from .inherit import read_scenario_data
from .models import Scenario
from .overrides import ADD_CONTROLLER, apply_overrides, parse_controller_entry
from .yamlfile import format_errors

__all__ = ["parse_scenario", "load_scenario", "json_schema", "scenario_errors"]


def scenario_errors(source: str, err: ValidationError) -> str:
    """A scenario's validation errors as ``source: invalid scenario`` and one line per key path."""
    from .models import CONTROLLER_KINDS, FRICTION_KINDS, STAGE_KINDS

    return format_errors(source, err, "scenario", union_tags=(*CONTROLLER_KINDS, *STAGE_KINDS, *FRICTION_KINDS),
                         model=Scenario,
                         field_tags={"plant": ("chain", "distributed")})


def _check_mapping(data: Any, source: str) -> None:
    """ScenarioError unless ``data`` is a mapping (an empty file and a study file say so)."""
    if data is None:
        raise ScenarioError(f"{source}: the file is empty: it holds no YAML document (nothing, or only "
                            "comments and markers); a scenario is a mapping of keys")
    if not isinstance(data, dict):
        raise ScenarioError(f"{source}: a scenario must be a mapping of keys, got {type(data).__name__}")
    if data.get("kind") in ("sweep", "ar_prediction", "spectrum"):
        raise ScenarioError(f"{source}: a study file (kind: {data['kind']}), not a scenario: run it with "
                            f"drillctl sweep {source}")


def parse_scenario(data: Any, source: str = "<scenario>") -> Scenario:
    """Validate a mapping as a scenario; raises ScenarioError naming ``source`` and the key."""
    _check_mapping(data, source)
    try:
        return Scenario.model_validate(data)
    except ValidationError as err:
        raise ScenarioError(scenario_errors(source, err)) from None


def _add_controllers(data: dict, items: list[str], source: str) -> dict:
    """A copy of ``data`` with one entry appended to ``controllers`` per ``--add-controller``
    item, each validated alone first (errors name the option and the entry's key path)."""
    from pydantic import TypeAdapter

    from .models import CONTROLLER_KINDS, ControllerSpec

    data = dict(data)
    controllers = list(data.get("controllers") or [])
    for item in items:
        entry = parse_controller_entry(item)
        try:
            TypeAdapter(ControllerSpec).validate_python(entry)
        except ValidationError as err:
            raise ScenarioError(format_errors(f"{source}: {ADD_CONTROLLER} {item!r}", err, "controller entry",
                                              drop=CONTROLLER_KINDS, model=ControllerSpec,
                                              prefix=f"controllers.{len(controllers)}")) from None
        controllers.append(entry)
    data["controllers"] = controllers
    return data


def load_scenario(path: str | Path, overrides: list[str] | None = None,
                  add_controllers: list[str] | None = None) -> Scenario:
    """Read a scenario file (and its ``base:``), add the ``add_controllers`` entries
    (``--add-controller``: a YAML mapping or a kind each), apply the ``overrides`` (``--set``,
    which may address an added controller by name) and validate it."""
    data = read_scenario_data(path)
    _check_mapping(data, str(path))
    if add_controllers:
        data = _add_controllers(data, add_controllers, str(path))
    if overrides:
        data = apply_overrides(data, overrides, str(path))
    return parse_scenario(data, str(path))


def json_schema() -> str:
    """The JSON Schema of a scenario file."""
    return json.dumps(Scenario.model_json_schema(), indent=2)
