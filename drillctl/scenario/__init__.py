"""Scenario files: YAML validated by a pydantic schema (:mod:`.models`), loaded with ``--set``
overrides (:mod:`.load`, :mod:`.overrides`), built on another by ``base:`` (:mod:`.inherit`),
turned into core objects. Unknown keys and wrong types are errors that name the file, the key
path and the problem (:class:`ScenarioError`)."""
from ..errors import ScenarioError
from .inherit import read_scenario_data
from .load import json_schema, load_scenario, parse_scenario, scenario_errors
from .models import Scenario
from .overrides import apply_overrides, canonical_path, parse_override, set_field
from .yamlfile import read_yaml

__all__ = ["Scenario", "ScenarioError", "load_scenario", "parse_scenario", "apply_overrides",
           "parse_override", "set_field", "canonical_path", "json_schema", "read_yaml", "scenario_errors",
           "read_scenario_data"]
