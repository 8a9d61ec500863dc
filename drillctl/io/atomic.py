"""Write-then-rename: a file with the final name is either complete or absent.

Standard library only, so that every layer (results, figures, reports, the CLI) can use it
without importing h5py or matplotlib."""
from __future__ import annotations

import json
import os
import tempfile
from contextlib import contextmanager
from pathlib import Path
from typing import Iterator

__all__ = ["atomic_path", "write_text_atomic", "write_json_atomic", "read_json_object"]


def _fsync_path(path: Path) -> None:
    fd = os.open(path, os.O_RDONLY)
    try:
        os.fsync(fd)
    finally:
        os.close(fd)


def _fsync_dir(path: Path) -> None:
    try:                                   # not possible on every platform (e.g. Windows)
        _fsync_path(path)
    except OSError:
        pass


def _umask() -> int:
    mask = os.umask(0)
    os.umask(mask)
    return mask


@contextmanager
def atomic_path(path: str | os.PathLike[str]) -> Iterator[Path]:
    """Yield a temporary path in the directory of ``path``; when the block exits normally,
    fsync it and ``os.replace`` it onto ``path``. On any exception the temporary file is
    removed and ``path`` is left as it was (absent, or its previous complete version).

    The caller writes the temporary file and closes it inside the block.
    """
    path = Path(path)
    directory = path.parent if str(path.parent) else Path(".")
    fd, name = tempfile.mkstemp(prefix=f".{path.name}.", suffix=".tmp", dir=directory)
    os.close(fd)
    tmp = Path(name)
    try:
        os.chmod(tmp, 0o666 & ~_umask())   # mkstemp makes 0600; give the file ordinary permissions
        yield tmp
        _fsync_path(tmp)
        os.replace(tmp, path)
    except BaseException:
        tmp.unlink(missing_ok=True)
        raise
    _fsync_dir(directory)


def write_text_atomic(path: str | os.PathLike[str], text: str) -> Path:
    """Write ``text`` to ``path`` through :func:`atomic_path`: complete or unchanged."""
    with atomic_path(path) as tmp:
        Path(tmp).write_text(text)
    return Path(path)


def write_json_atomic(path: str | os.PathLike[str], obj: object) -> Path:
    """Write ``obj`` as indented JSON (non-JSON values by ``str``) through :func:`atomic_path`."""
    return write_text_atomic(path, json.dumps(obj, indent=2, sort_keys=False, default=str) + "\n")


def read_json_object(path: str | os.PathLike[str]) -> dict | None:
    """The JSON object (a dict) in the file ``path``, as :func:`write_json_atomic` wrote it; None
    when there is none to read: no such file, a folder, bytes that are not JSON or not UTF-8,
    or JSON of another type (a list, a number). A caller treats None as "not written by
    drillctl", and checks the type of each value it then uses."""
    try:
        obj = json.loads(Path(path).read_text())
    except (OSError, ValueError):
        return None
    return obj if isinstance(obj, dict) else None
