"""What every YAML input file of drillctl shares (scenarios and study files): reading YAML with
a message that names the file and the line, the strict pydantic base model, and validation
errors reported as ``file: key.path: problem``."""
from __future__ import annotations

from pathlib import Path
from typing import Any, Iterable

import yaml
from pydantic import BaseModel, ConfigDict, ValidationError

from ..errors import ScenarioError

__all__ = ["StrictModel", "read_yaml", "format_errors", "IDENTIFIER", "FILE_NAME"]


class StrictModel(BaseModel):
    """Base of every file schema: unknown keys are errors, validated objects are frozen."""

    model_config = ConfigDict(extra="forbid", frozen=True)


def read_yaml(path: str | Path) -> Any:
    """The YAML document in ``path`` (safe loader); ScenarioError naming the file (and line)."""
    path = Path(path)
    try:
        text = path.read_text()
    except OSError as err:
        raise ScenarioError(f"{path}: cannot read: {err.strerror or err}") from None
    try:
        return yaml.safe_load(text)
    except yaml.YAMLError as err:
        mark = getattr(err, "problem_mark", None)
        where = f" (line {mark.line + 1}, column {mark.column + 1})" if mark else ""
        raise ScenarioError(f"{path}: not valid YAML{where}: {getattr(err, 'problem', err)}") from None


def format_errors(source: str, err: ValidationError, what: str = "scenario", *,
                  drop: Iterable[str] = (), tags: str = "") -> str:
    """One line per error: ``  key.path: problem``, under ``source: invalid <what>``.

    ``drop`` are leading path components to leave out (a wrapper's field, a union's
    discriminator tag); ``tags`` names the valid ``kind`` values for a bad discriminator."""
    drop = set(drop)
    lines = [f"{source}: invalid {what}"]
    for e in err.errors():
        loc = [str(p) for p in e["loc"]]
        while loc and loc[0] in drop:
            loc = loc[1:]
        msg = "unknown key" if e["type"] == "extra_forbidden" else e["msg"]
        if tags and e["type"] in ("union_tag_invalid", "union_tag_not_found"):
            loc, msg = ["kind"], f"{msg} ({tags})"
        lines.append(f"  {'.'.join(loc) or '(top level)'}: {msg}")
    return "\n".join(lines)


#: a name that is also a column or a variable: a letter, then letters, digits, underscores
IDENTIFIER = r"^[A-Za-z][A-Za-z0-9_]*$"
#: a name that becomes a file or folder name
FILE_NAME = r"^[A-Za-z0-9_.-]+$"
