"""Whether numba's on-disk cache of :mod:`drillctl.core.kernels` is ready, without importing numba.

The first run after installation (or after kernels.py changed) compiles the kernels, about 5 s
on a 2-core machine; later processes load the cache (about 0.4 s). The CLI says "compiling"
when this returns False.
"""
from __future__ import annotations

from pathlib import Path

__all__ = ["kernels_cached", "ENTRY_KERNELS"]

#: the kernels the simulation calls directly (the others are compiled into them)
ENTRY_KERNELS = ("ar_forecast_term", "advance_smooth")


def kernels_cached() -> bool:
    """True when numba's index file of every entry kernel exists and is newer than kernels.py
    (numba invalidates an index older than its source)."""
    src = Path(__file__).with_name("kernels.py")
    cache = src.parent / "__pycache__"
    try:
        stamp = src.stat().st_mtime
        for name in ENTRY_KERNELS:
            index = list(cache.glob(f"kernels.{name}-*.nbi"))
            if not index or max(p.stat().st_mtime for p in index) < stamp:
                return False
    except OSError:
        return False
    return True
