"""Designs computed once per process for the same inputs (issue #38: nothing per sweep point
that is not the simulation).

The Riccati recursions and the DAREs of the designs depend on the plant's discretisation and
the weights only, which every point of a sweep over the friction space shares: a worker
computes them for its first point and hands out copies after that, the same numbers (each entry
is keyed by the exact bytes of its array arguments)."""
from __future__ import annotations

import functools
from collections import OrderedDict
from typing import Callable

import numpy as np

__all__ = ["same_inputs_once"]


def _key(value):
    if isinstance(value, np.ndarray):
        return ("a", value.dtype.str, value.shape, value.tobytes())
    if isinstance(value, (int, float, str, bool, type(None))):
        return ("v", type(value).__name__, value)
    return ("a",) + _key(np.asarray(value))[1:]


def _copy(result):
    if isinstance(result, np.ndarray):
        return result.copy()
    if isinstance(result, tuple):
        return tuple(_copy(r) for r in result)
    return result


def same_inputs_once(maxsize: int = 16) -> Callable:
    """Decorator: the function's result for arguments seen before (numbers, arrays), as copies
    (a caller may write into what it gets); the least recently used of ``maxsize`` goes.

    Parameters
    ----------
    maxsize : int, optional
        Most results kept.

    Returns
    -------
    callable
        The decorator; the wrapped function keeps its results in ``.cache``.
    """
    def wrap(fn: Callable) -> Callable:
        cache: OrderedDict = OrderedDict()

        @functools.wraps(fn)
        def call(*args):
            key = tuple(_key(a) for a in args)
            hit = cache.get(key)
            if hit is None:
                hit = cache[key] = fn(*args)
                if len(cache) > maxsize:
                    cache.popitem(last=False)
            else:
                cache.move_to_end(key)
            return _copy(hit)

        call.cache = cache
        return call
    return wrap
