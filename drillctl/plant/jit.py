"""The one ``njit`` every compiled kernel is decorated with, and where numba keeps their code.

numba keys a cached function on the modification time and size of its own source file only
(``numba.core.caching``), so a kernel that inlines another module's function
(:func:`drillctl.sim.loop_kernel.run_samples` inlines :mod:`drillctl.plant.hybrid_kernel` and
:mod:`drillctl.plant.kernels`) would run stale machine code after an edit of, or a ``git pull``
into, only that other file. Every kernel is therefore cached in a folder named by a digest of
all the kernel sources (:data:`KERNEL_SOURCES`): a change to any of them gives a fresh folder,
and numba compiles again. The folder is numba's own ``CACHE_DIR`` mechanism, set only while a
kernel is decorated (numba's locator reads it then), so the importing process's own numba
functions keep their usual cache.
"""
from __future__ import annotations

import hashlib
import os
import shutil
from functools import lru_cache
from pathlib import Path

import numba

__all__ = ["njit", "cache_dir", "kernel_digest", "KERNEL_SOURCES"]

PACKAGE = Path(__file__).resolve().parents[1]
#: the compiled modules and the constants they inline, relative to the package
KERNEL_SOURCES = ("plant/jit.py", "plant/laws.py", "plant/kernel_codes.py", "plant/kernels.py",
                  "plant/hybrid_kernel.py", "plant/wave_kernel.py", "control/ar_kernel.py", "control/pi_law.py",
                  "control/record.py", "control/steps.py",
                  "sim/codes.py", "sim/loop_kernel.py")


def kernel_digest() -> str:
    """First 12 hex digits of the SHA-256 of the kernel sources, names and bytes.

    Returns
    -------
    str
        The digest that names the kernels' cache folder (:func:`cache_dir`).
    """
    h = hashlib.sha256()
    for name in KERNEL_SOURCES:
        h.update(name.encode() + b"\0" + (PACKAGE / name).read_bytes() + b"\0")
    return h.hexdigest()[:12]


def _writable(folder: Path) -> bool:
    try:
        folder.mkdir(parents=True, exist_ok=True)
    except OSError:
        return False
    return os.access(folder, os.W_OK)


@lru_cache(maxsize=1)
def cache_dir() -> Path:
    """``numba-<digest>`` in the first writable of: ``$NUMBA_CACHE_DIR/drillctl`` (when set), the
    package's ``__pycache__``, the user's cache (``$XDG_CACHE_HOME`` or ``~/.cache``)/drillctl.
    In the package's own ``__pycache__``, the folders of older digests are removed (an edited
    checkout does not pile up one compiled copy per edit).

    Returns
    -------
    pathlib.Path
        The folder numba caches the kernels' machine code in.
    """
    name = f"numba-{kernel_digest()}"
    user = Path(os.environ.get("XDG_CACHE_HOME") or Path.home() / ".cache") / "drillctl"
    bases = ([Path(os.environ["NUMBA_CACHE_DIR"]) / "drillctl"] if os.environ.get("NUMBA_CACHE_DIR") else []) \
        + [PACKAGE / "__pycache__", user]
    for base in bases:
        if _writable(base / name):
            if base == PACKAGE / "__pycache__":
                for old in base.glob("numba-*"):
                    if old.name != name:
                        shutil.rmtree(old, ignore_errors=True)
            return base / name
    return bases[-1] / name     # none writable: numba then falls back to its own locators


def njit(fn=None, **options):
    """``numba.njit(cache=True, **options)`` with the code cached in :func:`cache_dir`; used as
    ``@njit`` or ``@njit(fastmath=...)``.

    Parameters
    ----------
    fn : callable, optional
        The function to compile; None when used with options, as ``@njit(...)``.
    **options : dict
        Further keyword arguments of ``numba.njit``.

    Returns
    -------
    numba dispatcher or callable
        The compiled ``fn``, or (``fn`` None) a decorator that compiles its argument.
    """
    def decorate(f):
        before = numba.config.CACHE_DIR
        numba.config.CACHE_DIR = str(cache_dir())
        try:
            return numba.njit(cache=True, **options)(f)
        finally:
            numba.config.CACHE_DIR = before

    return decorate(fn) if fn is not None else decorate
