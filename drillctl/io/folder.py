"""A results folder that always holds one complete run.

``drillctl run`` never writes into its output folder directly. :class:`RunFolder` builds the run in
a staging folder beside it (``.<name>.staging-<pid>``, on the same file system) and, once every
file is written, swaps it in: the old folder is renamed aside, the staging folder renamed onto the
name, the old one removed. So at every moment ``<out>`` is either the previous complete run or
the new complete run, never a mix; a crash leaves at most a staging folder, which the next run
into the same place removes.

An existing run is replaced only with ``force``; a second command writing the same folder at the
same time is refused while the first holds the lock ``.<name>.lock`` (it names the holder's pid
and command; a lock whose process is gone is taken over).
"""
from __future__ import annotations

import json
import os
import shutil
import socket
import sys
import time
from pathlib import Path

from ..errors import InputError

__all__ = ["RunFolder", "FolderLock", "check_writable_folder"]


def _alive(pid: int) -> bool:
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except PermissionError:          # exists, owned by someone else
        return True
    return True


class FolderLock:
    """An exclusive lock file: created with O_EXCL, holding {pid, host, command, since}."""

    def __init__(self, path: Path, what: str):
        self.path, self.what = Path(path), what
        self.held = False

    def _holder(self) -> dict | None:
        try:
            return json.loads(self.path.read_text())
        except (OSError, ValueError):
            return None

    def acquire(self) -> None:
        info = {"pid": os.getpid(), "host": socket.gethostname(), "command": " ".join(sys.argv),
                "since": time.strftime("%Y-%m-%dT%H:%M:%S%z")}
        for _ in range(3):
            try:
                fd = os.open(self.path, os.O_CREAT | os.O_EXCL | os.O_WRONLY, 0o644)
            except FileExistsError:
                holder = self._holder()
                if holder and holder.get("host") == info["host"] and not _alive(int(holder.get("pid", 0))):
                    self.path.unlink(missing_ok=True)           # its process is gone: stale
                    continue
                if holder is None and time.time() - self.path.stat().st_mtime > 60:
                    self.path.unlink(missing_ok=True)           # unreadable and old: stale
                    continue
                who = (f"pid {holder['pid']} on {holder['host']} ({holder['command']}, since {holder['since']})"
                       if holder else "another process")
                raise InputError(f"{self.what} is being written by {who}; wait for it, or remove "
                                 f"{self.path} if that process is gone") from None
            except OSError as err:
                raise InputError(f"cannot write in {self.path.parent}: {err.strerror or err}") from None
            with os.fdopen(fd, "w") as fh:
                json.dump(info, fh)
            self.held = True
            return
        raise InputError(f"cannot take the lock {self.path}")

    def release(self) -> None:
        if self.held:
            self.path.unlink(missing_ok=True)
            self.held = False


def check_writable_folder(out: Path, label: str = "--out") -> Path:
    """``out`` as an absolute path, or InputError when it cannot be a results folder: an
    existing file, a path under a file, the current folder or one above it."""
    out = Path(os.path.abspath(out))
    for p in [out, *out.parents]:
        if p.exists() and not p.is_dir():
            raise InputError(f"{label} {out}: {p} exists and is not a folder")
    cwd = Path.cwd().resolve()
    if out.exists() and (out.resolve() == cwd or out.resolve() in cwd.parents):
        raise InputError(f"{label} {out}: the current folder (or one above it) cannot be replaced; "
                         "choose a folder of its own")
    return out


class RunFolder:
    """Context manager: ``with RunFolder(out, force) as staging: write into staging;
    folder.commit()``. Without ``commit`` (an exception, Ctrl-C) the staging folder is removed
    and ``out`` is left as it was. Raises InputError (before any work) when ``out`` holds a run
    and ``force`` is false, when another process writes it, or when it cannot be written."""

    MARKERS = ("traces.h5", "summary.csv", "run.json")

    def __init__(self, out: str | os.PathLike[str], force: bool = False):
        self.out = check_writable_folder(Path(out))
        self.force = force
        self.name = self.out.name
        self.parent = self.out.parent
        self.staging = self.parent / f".{self.name}.staging-{os.getpid()}"
        self.lock = FolderLock(self.parent / f".{self.name}.lock", str(self.out))
        self.replaced = False

    def _holds_something(self) -> bool:
        return self.out.is_dir() and any(self.out.iterdir())

    def __enter__(self) -> Path:
        if self._holds_something() and not self.force:
            what = ("a run" if any((self.out / m).exists() for m in self.MARKERS) else "files")
            raise InputError(f"{self.out} already holds {what}; --force replaces it, "
                             "--out DIR writes somewhere else")
        try:
            self.parent.mkdir(parents=True, exist_ok=True)
        except OSError as err:
            raise InputError(f"cannot create {self.parent}: {err.strerror or err}") from None
        self.lock.acquire()
        try:
            self._remove_leftovers()
            self.staging.mkdir()
        except OSError as err:
            self.lock.release()
            raise InputError(f"cannot write in {self.parent}: {err.strerror or err}") from None
        return self.staging

    def _remove_leftovers(self) -> None:
        """Staging and old folders that a killed run left beside ``out`` (we hold the lock, so
        no live run of this folder owns them)."""
        for pattern in (f".{self.name}.staging-*", f".{self.name}.old-*"):
            for p in self.parent.glob(pattern):
                shutil.rmtree(p, ignore_errors=True)

    def commit(self) -> Path:
        """Swap the staging folder in; returns ``out``."""
        old = self.parent / f".{self.name}.old-{os.getpid()}"
        if self.out.exists():
            os.replace(self.out, old)
            self.replaced = True
        os.replace(self.staging, self.out)
        try:                                   # make the renames durable
            fd = os.open(self.parent, os.O_RDONLY)
            try:
                os.fsync(fd)
            finally:
                os.close(fd)
        except OSError:
            pass
        shutil.rmtree(old, ignore_errors=True)
        return self.out

    def __exit__(self, exc_type, exc, tb) -> None:
        shutil.rmtree(self.staging, ignore_errors=True)
        self.lock.release()
        if isinstance(exc, OSError) and not isinstance(exc, InputError):
            # the disk is full, the folder became unwritable, ...: the user's environment, not a
            # bug; the folder is as it was
            raise InputError(f"cannot write the results into {self.parent}: {exc.strerror or exc}"
                             f"{f' ({exc.filename})' if exc.filename else ''}; {self.out} is as it was") from None
