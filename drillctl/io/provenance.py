"""How a result was made, recorded beside it (the way DVC and MLflow record runs): the command,
the overrides, a hash of the resolved scenario, drillctl's version and git commit, the versions
of the numerical libraries, and when. Standard library only."""
from __future__ import annotations

import hashlib
import platform
import subprocess
import sys
import time
from functools import lru_cache
from importlib import metadata
from pathlib import Path
from typing import Any

from .. import __version__

__all__ = ["record", "sha256_text", "code_version", "code_fingerprint", "package_root", "source_files"]

_LIBS = ("numpy", "scipy", "numba", "pydantic", "h5py")


def sha256_text(text: str) -> str:
    return hashlib.sha256(text.encode()).hexdigest()


@lru_cache(maxsize=1)
def code_version() -> dict[str, Any]:
    """drillctl's version, and its git commit (with a ``dirty`` flag) when it runs from a checkout."""
    out: dict[str, Any] = {"drillctl": __version__, "git_commit": None, "git_dirty": None}
    root = Path(__file__).resolve().parents[2]                 # the checkout: drillctl/io/ is two below
    if not (root / ".git").exists():
        return out
    try:
        commit = subprocess.run(["git", "-C", str(root), "rev-parse", "HEAD"], capture_output=True,
                                text=True, timeout=5)
        dirty = subprocess.run(["git", "-C", str(root), "status", "--porcelain", "--untracked-files=no",
                                "--", "drillctl"], capture_output=True, text=True, timeout=5)
    except (OSError, subprocess.SubprocessError):
        return out
    if commit.returncode == 0:
        out["git_commit"] = commit.stdout.strip()
        out["git_dirty"] = bool(dirty.stdout.strip()) if dirty.returncode == 0 else None
    return out


@lru_cache(maxsize=1)
def package_root() -> Path:
    """The drillctl package's folder (this module is in its ``io/``)."""
    return Path(__file__).resolve().parents[1]


def source_files() -> list[Path]:
    """Every Python source file of the package, sorted: what :func:`code_fingerprint` hashes."""
    return sorted(package_root().rglob("*.py"))


@lru_cache(maxsize=1)
def code_fingerprint() -> str:
    """sha256 of every Python source file of the drillctl package (paths and contents) and of
    the numerical libraries' versions: what computes a result. A sweep point computed by other
    code is computed again. Computed once per process (the code a process runs is what it
    imported): hashing the package costs ~5 ms, and a plan asks once per point. A long-lived
    process that reloads edited modules (a notebook) keeps the first fingerprint:
    ``code_fingerprint.cache_clear()`` after the reload."""
    root = package_root()
    h = hashlib.sha256()
    for path in source_files():
        h.update(str(path.relative_to(root)).encode() + b"\0" + path.read_bytes() + b"\0")
    h.update(repr(sorted(_versions().items())).encode())
    return h.hexdigest()[:16]


def _versions() -> dict[str, str | None]:
    return dict(_version_items())


@lru_cache(maxsize=1)
def _version_items() -> tuple[tuple[str, str | None], ...]:
    out: list[tuple[str, str | None]] = [("python", platform.python_version())]
    for lib in _LIBS:
        try:
            out.append((lib, metadata.version(lib)))
        except metadata.PackageNotFoundError:
            out.append((lib, None))
    return tuple(out)


def record(scenario_yaml: str, overrides: list[str] | tuple[str, ...] = (), **extra: Any) -> dict[str, Any]:
    """The provenance of a result made from the resolved scenario ``scenario_yaml`` with the
    ``--set`` ``overrides``; ``extra`` (seed, warnings, statuses, ...) is added as given."""
    return {"command": list(sys.argv), "overrides": list(overrides),
            "scenario_sha256": sha256_text(scenario_yaml), **code_version(),
            "code_fingerprint": code_fingerprint(),
            "versions": _versions(), "utc": time.strftime("%Y-%m-%dT%H:%M:%SZ", time.gmtime()), **extra}
