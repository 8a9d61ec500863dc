"""Whether numba's on-disk cache of :mod:`drillctl.core.kernels` is ready, without importing numba.

The first run after installation (or after kernels.py changed) compiles the kernels, about 5 s
on a 2-core machine; later processes load the cache (about 0.4 s). The CLI says "compiling"
when this returns False and no ahead-of-time build (:mod:`.aot`) is current.
"""
from __future__ import annotations

import hashlib
import os
import pickle
from importlib import metadata
from pathlib import Path

from .aot import ENTRY_KERNELS

__all__ = ["kernels_cached", "ENTRY_KERNELS"]


class _Stub:
    """What a numba object of the index reads as: anything, built from anything."""

    def __init__(self, *args, **kwargs):
        pass

    def __setstate__(self, state):
        pass


class _StampReader(pickle.Unpickler):
    """Reads an index without importing numba (~0.13 s): its numba objects (the compiled
    overloads, after the stamp) come out as :class:`_Stub`."""

    def find_class(self, module, name):
        if module.partition(".")[0] in ("builtins", "copyreg", "collections", "_codecs"):
            return super().find_class(module, name)
        return _Stub


def _stamp_ok(index: Path, src: Path, source: bytes, version: str) -> bool:
    """Whether numba would accept the index file ``index`` for ``src``: the same numba version
    and the same source stamp (numba 0.68: sha256 of the source; older: mtime and size)."""
    try:
        with open(index, "rb") as fh:
            if pickle.load(fh) != version:
                return False
            stamp = _StampReader(fh).load()[0]
    except Exception:                   # unreadable, or not the index numba writes: not cached
        return False
    if isinstance(stamp, bytes):
        return stamp == hashlib.sha256(source).digest()
    st = os.stat(src)
    return tuple(stamp) == (st.st_mtime, st.st_size)


def kernels_cached() -> bool:
    """True when numba's cache index of every entry kernel matches kernels.py as it is now."""
    src = Path(__file__).with_name("kernels.py")
    try:
        source, version = src.read_bytes(), metadata.version("numba")
    except (OSError, metadata.PackageNotFoundError):
        return False
    cache = src.parent / "__pycache__"
    return all(any(_stamp_ok(p, src, source, version) for p in cache.glob(f"kernels.{name}-*.nbi"))
               for name in ENTRY_KERNELS)
