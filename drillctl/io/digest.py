"""What a result's files hold when drillctl wrote them, and whether they still do.

Each run records in its ``run.json`` (key ``sha256``) and each sweep point in its ``point.json``
the sha256 of every file it wrote beside it. A result is trusted only while its files match:
a sweep recomputes a point whose files differ, ``drillctl report`` refuses a run or a point
that was edited or damaged (naming the file), ``drillctl reproduce`` recomputes it. Standard
library only.
"""
from __future__ import annotations

import hashlib
import json
import os
from functools import lru_cache
from pathlib import Path
from typing import Iterable, Mapping

from .atomic import write_json_atomic

__all__ = ["file_sha256", "digests", "mismatch", "seal_run", "run_damage"]

_CHUNK = 1 << 20


@lru_cache(maxsize=4096)
def _sha256_of(path: str, size: int, mtime_ns: int, ino: int) -> str:
    h = hashlib.sha256()
    with open(path, "rb") as fh:
        while chunk := fh.read(_CHUNK):
            h.update(chunk)
    return h.hexdigest()


def file_sha256(path: str | os.PathLike[str]) -> str:
    """The sha256 of the file's bytes (hex); remembered while its size, mtime and inode stay
    the same, so that a sweep's plan and summary do not read each point twice."""
    st = os.stat(path)
    return _sha256_of(os.path.abspath(path), st.st_size, st.st_mtime_ns, st.st_ino)


def digests(folder: str | os.PathLike[str], names: Iterable[str]) -> dict[str, str]:
    """``{name: sha256}`` of the files ``names`` of ``folder``, in sorted order."""
    return {n: file_sha256(Path(folder) / n) for n in sorted(names)}


def mismatch(folder: str | os.PathLike[str], recorded: object, record: str) -> str:
    """Why the files of ``folder`` are not those ``recorded`` (``{name: sha256}`` as the file
    ``record`` holds it) or "" when every one matches: the first file that is missing, is not a
    file, or whose bytes differ (edited or damaged after drillctl wrote it), named by its path."""
    folder = Path(folder)
    if not isinstance(recorded, Mapping) or not recorded:
        return f"{folder / record} records no sha256 of its files (written by an older drillctl)"
    for name, sha in sorted(recorded.items()):
        path = folder / str(name)
        if not path.is_file():
            return f"{path} is missing (its sha256 is in {record})"
        try:
            now = file_sha256(path)
        except OSError as err:
            return f"{path} cannot be read: {err.strerror or err}"
        if now != sha:
            size = path.stat().st_size
            return (f"{path} was changed after drillctl wrote it ({size} bytes, its sha256 differs "
                    f"from the one in {record}): edited or damaged")
    return ""


def seal_run(folder: str | os.PathLike[str]) -> None:
    """Add to ``folder/run.json`` (when there is one, as a dict) the sha256 of every other file
    of the folder, under ``sha256``; a no-op for a folder without run.json. Called on a staging
    folder just before it is swapped in (:meth:`drillctl.io.folder.RunFolder.commit`)."""
    folder = Path(folder)
    meta_path = folder / "run.json"
    try:
        meta = json.loads(meta_path.read_text())
    except (OSError, ValueError):
        return
    if not isinstance(meta, dict):
        return
    names = [p.name for p in folder.iterdir() if p.is_file() and p.name != "run.json"]
    meta["sha256"] = digests(folder, names)
    write_json_atomic(meta_path, meta)


def run_damage(folder: str | os.PathLike[str], meta: Mapping | None = None) -> str:
    """Why the run in ``folder`` is not as drillctl wrote it ("" when it is): its run.json
    names a file whose bytes no longer match (:func:`mismatch`). ``meta``: run.json as read,
    else it is read here."""
    folder = Path(folder)
    if meta is None:
        try:
            meta = json.loads((folder / "run.json").read_text())
        except (OSError, ValueError):
            return f"{folder / 'run.json'} cannot be read"
    if not isinstance(meta, Mapping):
        return f"{folder / 'run.json'} is not a JSON object"
    return mismatch(folder, meta.get("sha256"), "run.json")
