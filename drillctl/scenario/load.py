"""Loading a scenario: read the YAML, apply ``--set`` overrides, validate."""
from __future__ import annotations

import json
from pathlib import Path
from typing import Any

from pydantic import ValidationError

from ..errors import ScenarioError
from .models import Scenario
from .overrides import apply_overrides
from .yamlfile import format_errors, read_yaml

__all__ = ["parse_scenario", "load_scenario", "json_schema", "scenario_errors"]


def scenario_errors(source: str, err: ValidationError) -> str:
    """A scenario's validation errors as ``source: invalid scenario`` and one line per key path."""
    from .models import CONTROLLER_KINDS, STAGE_KINDS

    return format_errors(source, err, "scenario", union_tags=(*CONTROLLER_KINDS, *STAGE_KINDS))


def _check_mapping(data: Any, source: str) -> None:
    """ScenarioError unless ``data`` is a mapping (an empty file and a study file say so)."""
    if data is None:
        raise ScenarioError(f"{source}: the file is empty (a scenario is a mapping of keys)")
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


def load_scenario(path: str | Path, overrides: list[str] | None = None) -> Scenario:
    """Read, override and validate a scenario file."""
    data = read_yaml(path)
    _check_mapping(data, str(path))
    if overrides:
        data = apply_overrides(data, overrides, str(path))
    return parse_scenario(data, str(path))


def json_schema() -> str:
    """The JSON Schema of a scenario file."""
    return json.dumps(Scenario.model_json_schema(), indent=2)
