"""``base:`` in a scenario file: a scenario written as a variation of another.

The path is relative to the file that names it, as a sweep file's ``base:``
(:func:`drillctl.sweep.study.load_study`). The base is read (and its own ``base:`` resolved)
first; the file's keys are then merged over it:

- mappings are merged key by key, recursively; the file's value wins;
- lists of named items (``controllers``, whose ``name`` defaults to the ``kind``) are merged by
  name: an entry with a name the base has updates that entry (only the keys it gives change;
  an entry of another ``kind`` replaces it), new names are appended in order;
- every other list (``friction``, ``stages``, ``inertias``, ...) and every value is replaced;
- ``paper:`` is not inherited: the paper's values belong to the scenario that states them, and
  a variation is another scenario (write its own ``paper:`` when the paper has numbers for it);
  nor is ``description:``, for the same reason: it titles the figures, and "Paper 4.1" over a
  run with other noise would be false (without its own, a variation is titled by its name);
- the file must give its own ``name:`` (the results folder ``results/<name>``).

The result is the scenario without ``base:``: what is validated, run, stored as the resolved
YAML of traces.h5 and hashed by a sweep, the same as had the file been written out in full.
A cycle (a.yaml -> b.yaml -> a.yaml) is refused with the chain, and so is a chain of more than
:data:`MAX_BASE_CHAIN` files (with a message of one line, naming the first file and the last).
"""
from __future__ import annotations

import copy
import os
from pathlib import Path
from typing import Any

from ..errors import ScenarioError
from .yamlfile import read_yaml

__all__ = ["read_scenario_data", "merge_scenario", "scenario_files", "NOT_INHERITED", "MAX_BASE_CHAIN"]

#: the most files one scenario may be read from (itself, its base, that one's base, ...)
MAX_BASE_CHAIN = 32

#: top-level keys a variation does not take from its base
NOT_INHERITED = ("paper", "description")
#: lists merged by item name, and the key that names an item when ``name`` is absent
_NAMED_LISTS = {"controllers": "kind"}
_STUDY_KINDS = ("sweep", "ar_prediction", "spectrum")


class _ChainTooLong(ScenarioError):
    """A chain of bases past :data:`MAX_BASE_CHAIN`: passed up as it is (each file of the chain
    would add its name to the message)."""


def _item_name(item: Any, fallback: str | None) -> str | None:
    if not isinstance(item, dict):
        return None
    name = item.get("name", item.get(fallback) if fallback else None)
    return name if isinstance(name, str) else None


def _merge_named(base: list, child: list, fallback: str | None) -> list:
    out = copy.deepcopy(base)
    index = {_item_name(item, fallback): i for i, item in enumerate(out)}
    for item in child:
        name = _item_name(item, fallback)
        i = index.get(name) if name is not None else None
        if i is None:
            index[name] = len(out)
            out.append(copy.deepcopy(item))
        elif isinstance(item, dict) and "kind" in item and item["kind"] != out[i].get("kind"):
            out[i] = copy.deepcopy(item)                # another kind: its keys would not fit
        else:
            out[i] = _merge(out[i], item)
    return out


def _merge(base: Any, child: Any, key: str | None = None) -> Any:
    if isinstance(base, dict) and isinstance(child, dict):
        out = copy.deepcopy(base)
        for k, v in child.items():
            out[k] = _merge(base[k], v, k) if k in base else copy.deepcopy(v)
        return out
    fallback = _NAMED_LISTS.get(key or "")
    if isinstance(base, list) and isinstance(child, list) and key in _NAMED_LISTS \
            and all(_item_name(x, fallback) is not None for x in [*base, *child]):
        return _merge_named(base, child, fallback)
    return copy.deepcopy(child)


def merge_scenario(base: dict, child: dict) -> dict:
    """``child``'s keys over ``base`` by the rules of this module (``child`` without ``base:``)."""
    kept = {k: v for k, v in base.items() if k not in NOT_INHERITED}
    return _merge(kept, {k: v for k, v in child.items() if k != "base"})


def read_scenario_data(path: str | Path, _chain: tuple[Path, ...] = ()) -> Any:
    """The scenario in ``path`` as a mapping, its ``base:`` (if any) resolved and merged; other
    data (not a mapping, a study file) is returned as read, for the caller to refuse. Raises
    ScenarioError naming the file and ``base`` for a base that cannot be read or a cycle."""
    data = read_yaml(path)
    if not isinstance(data, dict) or "base" not in data or data.get("kind") in _STUDY_KINDS:
        return data
    source = str(path)
    ref = data["base"]
    if not isinstance(ref, str) or not ref.strip():
        raise ScenarioError(f"{source}: base: expected the path of a scenario file, relative to this file, "
                            f"got {ref!r}")
    if "name" not in data:
        raise ScenarioError(f"{source}: name: a scenario with base: needs its own name "
                            "(else it would write into its base's results folder)")
    here = Path(path).resolve()
    chain = (*_chain, here) if not _chain else _chain
    base_path = Path(os.path.normpath(Path(path).parent / ref))
    if base_path.resolve() in chain:
        names = " -> ".join(str(p) for p in (*chain, base_path.resolve()))
        raise ScenarioError(f"{source}: base: a cycle: {names}")
    if len(chain) >= MAX_BASE_CHAIN:
        raise _ChainTooLong(f"{chain[0]}: base: a chain of more than {MAX_BASE_CHAIN} files ({chain[0]} -> "
                            f"{chain[1]} -> ... -> {here} -> {base_path}); write a shorter one")
    try:
        base = read_scenario_data(base_path, (*chain, base_path.resolve()))
    except _ChainTooLong:
        raise
    except ScenarioError as err:
        raise ScenarioError(f"{source}: base: {err}") from None
    if not isinstance(base, dict) or base.get("kind") in _STUDY_KINDS:
        what = f"a study file (kind: {base['kind']})" if isinstance(base, dict) else "not a scenario mapping"
        raise ScenarioError(f"{source}: base: {base_path} is {what}; a base must be a scenario")
    return merge_scenario(base, data)


def scenario_files(path: str | Path) -> list[Path]:
    """The files a scenario is read from: ``path``, its ``base:``, that one's ``base:``, ...
    (the inputs a command's ``--out``/``--force`` must never replace). Call it on a file
    :func:`read_scenario_data` has read: a base that cannot be read ends the list."""
    files: list[Path] = []
    here = Path(path)
    while here.resolve() not in {f.resolve() for f in files}:
        files.append(here)
        try:
            data = read_yaml(here)
        except ScenarioError:
            break
        ref = data.get("base") if isinstance(data, dict) and data.get("kind") not in _STUDY_KINDS else None
        if not isinstance(ref, str) or not ref.strip():
            break
        here = Path(os.path.normpath(here.parent / ref))
    return files
