"""Objects that came through pickle, made anew (standard library only).

An instance that pickle makes gets its attributes through its ``__dict__``, which CPython 3.11
then keeps as a dict of its own; the attributes ``__init__`` sets on a new instance are kept
inline, and the interpreter reads those faster. Simulated in the process that unpickled them,
a problem and its controllers took ~2 % longer (1 % each: one process, interleaved;
docs/development.md). :func:`renewed` copies them into new instances, attribute by attribute:
what a sweep's worker (:class:`drillctl.sweep.point.BuiltScenario`) and ``drillctl run``'s
simulation helper (:func:`drillctl.runner.serve_simulations`) simulate.
"""
from __future__ import annotations

from typing import Any

__all__ = ["renewed"]


def _plain(cls: type) -> bool:
    """A class of ours whose instances ``object.__new__`` makes and whose attributes are all in
    their ``__dict__``: not a subclass of a built-in type or an Enum (a ``__new__`` of their
    own), no slots."""
    return (cls.__module__.startswith("drillctl.") and cls.__new__ is object.__new__
            and not any(vars(k).get("__slots__") for k in cls.__mro__))


def renewed(obj: Any, memo: dict[int, Any] | None = None) -> Any:
    """``obj`` with each drillctl object in it (and in its tuples, lists and dicts) copied into
    a new instance attribute by attribute; other objects (and drillctl objects that are not
    plain: :func:`_plain`) are kept as they are, as are sets, named tuples and bound methods (which
    then still refer to the objects as unpickled: none of ours holds one). An object met twice is
    copied once (shared objects stay shared)."""
    memo = {} if memo is None else memo
    if id(obj) in memo:
        return memo[id(obj)]
    cls = type(obj)
    if cls is list:                     # in the memo before its items: a cycle through it stays one
        new = memo[id(obj)] = []
        new.extend(renewed(x, memo) for x in obj)
        return new
    if cls is dict:
        new = memo[id(obj)] = {}
        new.update((k, renewed(v, memo)) for k, v in obj.items())
        return new
    if cls is tuple:
        new = tuple(renewed(x, memo) for x in obj)
    elif _plain(cls) and hasattr(obj, "__dict__"):
        new = memo[id(obj)] = cls.__new__(cls)
        for name, value in vars(obj).items():
            object.__setattr__(new, name, renewed(value, memo))
        return new
    else:
        return obj
    memo[id(obj)] = new
    return new
