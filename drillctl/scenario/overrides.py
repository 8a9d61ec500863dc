"""``--set path.to.key=value``: overriding any field of a scenario (or of a sweep's base);
``--add-controller ENTRY``: one more controller entry."""
from __future__ import annotations

import copy
from typing import Any

from ..errors import ScenarioError
from .yamlfile import load_yaml_text

__all__ = ["parse_override", "apply_overrides", "set_field", "canonical_path", "parse_controller_entry",
           "ADD_CONTROLLER"]

#: the option of ``drillctl run`` that adds a controller (how the run records the change)
ADD_CONTROLLER = "--add-controller"


def parse_override(item: str, label: str = "--set") -> tuple[str, Any]:
    """``path.to.key=value`` → (path, value), the value read as YAML by the same reader as the
    files (``1e-3``, ``[1, 2]``, ``true``, ``.inf``); ScenarioError for a malformed item, naming
    ``label`` (the option that gave it: ``--set`` or ``--sweep-set``)."""
    if "=" not in item:
        raise ScenarioError(f"{label} {item!r}: expected path.to.key=value")
    path, raw = item.split("=", 1)
    path = path.strip()
    if not all(path.split(".")):
        raise ScenarioError(f"{label} {item!r}: empty key in path {path!r}")
    try:
        return path, load_yaml_text(raw, f"{label} {item!r}")
    except ScenarioError as err:
        raise ScenarioError(f"{label} {item!r}: value is not valid YAML ({str(err).split(': ', 1)[-1]})") from None


def parse_controller_entry(item: str) -> dict:
    """``--add-controller`` ``ITEM``: a controller entry as a YAML flow mapping, written as in a
    scenario file (``{kind: pi_speed, name: pi, Kp: 3}``), or just its kind (``pi_speed``);
    ScenarioError for anything else. The entry is validated with the scenario."""
    label = f"{ADD_CONTROLLER} {item!r}"
    try:
        entry = load_yaml_text(item, label)
    except ScenarioError as err:
        raise ScenarioError(f"{label}: not valid YAML ({str(err).split(': ', 1)[-1]})") from None
    if isinstance(entry, str) and entry:
        entry = {"kind": entry}
    if not isinstance(entry, dict):
        raise ScenarioError(f"{label}: expected a controller entry as a YAML mapping, e.g. "
                            "'{kind: pi_speed, name: pi}', or a kind")
    if isinstance(entry.get("kind"), str) and "name" not in entry:
        entry = {**entry, "name": entry["kind"]}    # every kind's default name: so --set can name it
    return entry


def apply_overrides(data: dict, overrides: list[str], source: str = "<scenario>") -> dict:
    """Apply ``path.to.key=value`` overrides (:func:`parse_override`) to a copy of ``data``.
    List items are addressed by index or, for lists of named items, by name
    (``controllers.adaptive.n=2``). Missing intermediate mappings are created; the result is
    validated by the caller like any scenario."""
    data = copy.deepcopy(data)
    for item in overrides:
        path, value = parse_override(item)
        set_field(data, path, value, source)
    return data


def set_field(data: Any, path: str, value: Any, source: str = "<scenario>", label: str = "--set") -> None:
    """Set the dotted ``path`` of ``data`` to ``value`` in place (no YAML parsing of the value);
    list items by index or by name as in :func:`apply_overrides`. Raises ScenarioError naming
    ``source``, ``label`` (what set the path, e.g. ``--set`` or a sweep file's key) and the part
    of the path that does not resolve."""
    keys = path.split(".")
    if not all(keys):
        raise ScenarioError(f"{source}: {label}: empty key in path {path!r}")
    node: Any = data
    for depth, key in enumerate(keys):
        last = depth == len(keys) - 1
        where = ".".join(keys[:depth + 1])
        if isinstance(node, list):
            _refuse_negative(key, where, source, label)
            idx = _list_index(node, key)
            if idx is None:
                raise ScenarioError(f"{source}: {label} {where}: no list item {key!r} "
                                    f"(use an index 0..{len(node) - 1} or an item's name)")
            if last:
                node[idx] = value
            else:
                node = node[idx]
        elif isinstance(node, dict):
            if last:
                node[key] = value
            else:
                if key not in node or node[key] is None:
                    node[key] = {}
                node = node[key]
        else:
            raise ScenarioError(f"{source}: {label} {where}: {'.'.join(keys[:depth])} is a "
                                f"{type(node).__name__}, not a mapping or list")


def canonical_path(data: Any, path: str, source: str = "<scenario>", label: str = "--set") -> str:
    """The canonical spelling of the dotted ``path`` in ``data``: every list item addressed by
    its index (``controllers.adaptive.n`` and ``controllers.0.n`` are both ``controllers.0.n``
    when ``adaptive`` is the first controller), so that two spellings of one field compare
    equal. The part of the path that does not resolve is kept as written (setting it reports
    it); a negative list index is refused (ScenarioError naming ``source``, ``label`` and the key)."""
    keys = path.split(".")
    node: Any = data
    for depth, key in enumerate(keys):
        if isinstance(node, list):
            _refuse_negative(key, ".".join(keys[:depth + 1]), source, label)
            idx = _list_index(node, key)
            if idx is None:
                break
            keys[depth] = str(idx)
            node = node[idx]
        elif isinstance(node, dict) and key in node:
            node = node[key]
        else:
            break
    return ".".join(keys)


def _refuse_negative(key: str, where: str, source: str, label: str) -> None:
    if key.startswith("-") and key[1:].isascii() and key[1:].isdigit():
        raise ScenarioError(f"{source}: {label} {where}: negative list index {key} (use an index from 0, "
                            "or an item's name)")


def _list_index(node: list, key: str) -> int | None:
    if key.isascii() and key.isdigit():
        i = int(key)
        return i if i < len(node) else None
    for i, item in enumerate(node):
        if isinstance(item, dict) and item.get("name") == key:
            return i
    return None
