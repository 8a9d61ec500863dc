"""A results folder that always holds one complete run.

``drillctl run`` never writes into its output folder directly. :class:`RunFolder` builds the run in
a staging folder beside it (``.<name>.staging-<pid>``, on the same file system) and, once every
file is written, swaps it in: the old folder is renamed aside, the staging folder renamed onto the
name, the old one removed. So at every moment ``<out>`` is either the previous complete run or
the new complete run, never a mix; a crash leaves at most a staging folder, which the next run
into the same place removes.

An existing run is replaced only with ``force``; a second command writing the same folder at the
same time is refused while the first holds the lock ``.<name>.lock`` beside the folder itself
(:meth:`FolderLock.of`: its path with every symlink resolved, so a symlink to the folder or a
path through one takes the same lock; it names the holder's pid and command; a lock whose
process is gone is taken over).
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
from .atomic import read_json_object
from .digest import seal_run

__all__ = ["RunFolder", "FolderLock", "check_writable_folder", "check_sweep_folder"]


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

    @classmethod
    def of(cls, folder: str | os.PathLike[str]) -> "FolderLock":
        """The lock of a results folder (existing or not): ``.<name>.lock`` beside the folder
        its path leads to, every symlink resolved, so each spelling of one folder (a symlink to
        it, a path through a symlinked parent, ``..``) takes the same lock."""
        real = Path(os.path.realpath(folder))
        return cls(real.parent / f".{real.name}.lock", str(folder))

    def _holder(self) -> dict | None:
        """The lock's {pid, host, command, since} as :meth:`acquire` wrote them, else None (a
        lock being written, damaged, a folder, or written by something else)."""
        try:
            holder = json.loads(self.path.read_text())
        except (OSError, ValueError):
            return None
        if not isinstance(holder, dict) or not all(isinstance(holder.get(k), str)
                                                   for k in ("host", "command", "since")):
            return None
        pid = holder.get("pid")
        return holder if isinstance(pid, int) and not isinstance(pid, bool) and 0 < pid < 1 << 31 else None

    def acquire(self) -> None:
        info = {"pid": os.getpid(), "host": socket.gethostname(), "command": " ".join(sys.argv),
                "since": time.strftime("%Y-%m-%dT%H:%M:%S%z")}
        for _ in range(3):
            try:
                fd = os.open(self.path, os.O_CREAT | os.O_EXCL | os.O_WRONLY, 0o644)
            except FileExistsError:
                holder = self._holder()
                try:
                    if holder and holder["host"] == info["host"] and not _alive(holder["pid"]):
                        self.path.unlink(missing_ok=True)           # its process is gone: stale
                        continue
                    if holder is None and time.time() - self.path.stat().st_mtime > 60:
                        self.path.unlink(missing_ok=True)           # unreadable and old: stale
                        continue
                except OSError as err:                              # a folder in the lock's place
                    raise InputError(f"cannot take the lock {self.path}: {err.strerror or err}; remove it "
                                     "if no drillctl writes there") from None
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


def _inside(a: Path, b: Path) -> bool:
    """Whether ``a`` is ``b`` or lies inside it (resolved paths)."""
    return a == b or b in a.parents


def _command_line_changes(meta: dict) -> dict:
    """What a sweep.json records of its command line: ``--set`` items (the base's overrides
    that are not the file's own ``set``) and ``--sweep-set`` items."""
    fixed, spec, sweep_set = meta.get("fixed"), meta.get("spec"), meta.get("sweep_set")
    own = spec.get("set") if isinstance(spec, dict) and isinstance(spec.get("set"), dict) else {}
    return {"--set": {k: v for k, v in fixed.items() if k not in own} if isinstance(fixed, dict) else fixed or {},
            "--sweep-set": sweep_set or {}}          # (an older sweep.json may lack either: none)


def _said(changes: dict) -> str:
    items = [f"{opt} {k}={v}" for opt, kv in changes.items() if kv
             for k, v in (kv.items() if isinstance(kv, dict) else [("?", kv)])]
    return " ".join(items) or "no --set or --sweep-set"


def check_sweep_folder(out: Path, name: str, label: str = "--out", changes: dict | None = None) -> None:
    """InputError when ``out`` holds what a sweep named ``name`` must not write over: a run
    (run.json at its top), another sweep (a sweep.json of another name), or, given this run's
    ``changes`` (``{"--set": {...}, "--sweep-set": {...}}``), the same sweep made with other
    command-line changes: a variant (``--sweep-set sample.n=64`` into the shipped atlas's
    folder) would drop that sweep's points from its summary. A sweep.json of the same name and
    changes is this sweep's folder, which the sweep resumes."""
    out = Path(out)
    if (out / "run.json").is_file():
        raise InputError(f"{label} {out}: refused: it holds a run of drillctl run (run.json), not a sweep; "
                         "nothing was changed; choose another folder")
    meta = out / "sweep.json"
    if not meta.is_file():
        return
    try:
        other = json.loads(meta.read_text()).get("name")
    except (OSError, ValueError, AttributeError):
        other = None
    if other != name:
        what = f"the sweep {other!r}" if isinstance(other, str) else "a sweep.json that cannot be read"
        raise InputError(f"{label} {out}: refused: it holds {what}, not {name!r} (its summary would be "
                         "overwritten); nothing was changed; choose another folder")
    meta = read_json_object(meta)
    if changes is not None and meta is not None:
        recorded = _command_line_changes(meta)
        if json.loads(json.dumps(recorded, default=str)) != json.loads(json.dumps(changes, default=str)):
            raise InputError(f"{label} {out}: refused: it holds the sweep {name!r} made with {_said(recorded)}, "
                             f"this one has {_said(changes)} (its points would be dropped from the summary); "
                             "nothing was changed; give this one a folder of its own with --out DIR")


class RunFolder:
    """Context manager: ``with RunFolder(out, force) as staging: write into staging;
    folder.commit()``. Without ``commit`` (an exception, Ctrl-C) the staging folder is removed
    and ``out`` is left as it was. Raises InputError (before any work) when ``out`` holds a run
    and ``force`` is false, when another process writes it, or when it cannot be written.

    ``force`` replaces only what drillctl wrote: a folder of a run's files (traces.h5,
    summary.csv, run.json, figures, and what its run.json lists), never a sweep's folder, a
    folder with any other file, one that holds an ``inputs`` path of the command (the scenario
    being run, a compared run) or one inside such an input (refused with or without ``force``)."""

    MARKERS = ("traces.h5", "summary.csv", "run.json")

    def __init__(self, out: str | os.PathLike[str], force: bool = False,
                 inputs: tuple[str | os.PathLike[str], ...] | list = ()):
        self.out = check_writable_folder(Path(out))
        self.force = force
        self.inputs = [Path(p) for p in inputs]
        self.name = self.out.name
        self.parent = self.out.parent
        self.staging = self.parent / f".{self.name}.staging-{os.getpid()}"
        self.lock = FolderLock.of(self.out)
        self.replaced = False

    def _holds_something(self) -> bool:
        return self.out.is_dir() and any(self.out.iterdir())

    def _refused(self) -> str | None:
        """Why ``out`` must not be replaced (None when it may)."""
        out = self.out.resolve()
        for p in self.inputs:
            q = Path(os.path.abspath(p)).resolve()
            if _inside(q, out):
                return f"it holds {p}, an input of this command"
            if _inside(out, q):
                return f"it lies inside {p}, an input of this command"
        if not self._holds_something():
            return None
        names = sorted(p.name for p in self.out.iterdir())
        if "sweep.json" in names or "points" in names:
            return "it holds a sweep (sweep.json, points/), not a run"
        listed = set(self.MARKERS)
        try:                              # the files a run.json says its command wrote
            meta = json.loads((self.out / "run.json").read_text())
            listed |= {str(n) for n in meta.get("files", [])} if isinstance(meta, dict) else set()
        except (OSError, ValueError, TypeError):
            pass
        foreign = [n for n in names if not ((n in listed or n.endswith(".png")) and (self.out / n).is_file())]
        if foreign:
            more = f" and {len(foreign) - 5} more" if len(foreign) > 5 else ""
            return f"it holds files that drillctl did not write ({', '.join(foreign[:5])}{more})"
        return None

    def __enter__(self) -> Path:
        why = self._refused()
        if why is not None:
            raise InputError(f"{self.out}: refused: {why}; nothing was deleted; --out DIR writes somewhere else")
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
        """Swap the staging folder in; returns ``out``. Its run.json (when it has one) first gets
        the sha256 of every other file (:func:`drillctl.io.digest.seal_run`), by which a report
        tells a run as written from one edited or damaged since."""
        seal_run(self.staging)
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
