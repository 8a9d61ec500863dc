"""Scenario files: YAML validated by a pydantic schema (:mod:`.models`), loaded with ``--set``
overrides (:mod:`.load`, :mod:`.overrides`), turned into core objects. Unknown keys and wrong
types are errors that name the file, the key path and the problem (:class:`ScenarioError`)."""
from ..errors import ScenarioError
from .load import json_schema, load_scenario, parse_scenario, scenario_errors
from .models import Scenario
from .overrides import apply_overrides, parse_override, set_field
from .yamlfile import read_yaml

__all__ = ["Scenario", "ScenarioError", "load_scenario", "parse_scenario", "apply_overrides",
           "parse_override", "set_field", "json_schema", "read_yaml", "scenario_errors"]
