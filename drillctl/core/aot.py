"""The compiled kernels a process uses: built ahead of time, or numba's just-in-time compilation.

:mod:`.kernels` is compiled by numba when first called (about 5 s once after installation,
then cached); loading that cache still costs every process ~0.3 s of CPU (importing numba and
its implementations). :func:`build` (``drillctl compile``; ``make install`` runs it) compiles the
same functions ahead of time (numba.pycc, for this machine's CPU, as the JIT does) into an
extension module in ``core/__pycache__``, which a process loads in under a millisecond without
importing numba. :func:`kernel` returns the ahead-of-time function when a current build is
there and numba's otherwise: both compile the same source with the same LLVM for the same CPU,
and give the same bits (``tests/test_aot.py`` runs every shipped scenario both ways).

A build is current when its *stamp* matches: the sources it was compiled from (kernels.py, the
constants it reads, this file, which holds the signatures), the numba and llvmlite it was
compiled with and the numpy whose headers it includes, numba's settings in the environment
(``NUMBA_OPT``, ``NUMBA_CPU_NAME``, ...) and the CPU (model and features). A stale or missing
build is ignored (numba's JIT serves) until ``drillctl compile`` runs again.
``DRILLCTL_NO_AOT=1`` ignores it too, and so does ``NUMBA_DISABLE_JIT=1`` (which runs the
kernels' Python code).
Standard library only, but for :func:`build`.
"""
from __future__ import annotations

import hashlib
import importlib.machinery
import importlib.util
import os
import platform
import tempfile
from functools import lru_cache
from pathlib import Path
from types import ModuleType
from typing import Any, Callable

__all__ = ["kernel", "which", "current_path", "build", "load", "verify", "refuse", "stamp", "picklable", "unpickled",
           "is_set", "ENTRY_KERNELS", "AOT", "JIT"]

#: the kernels the simulation calls (the others are compiled into them)
ENTRY_KERNELS = ("ar_forecast_term", "advance_smooth")
#: what :func:`which` says
AOT, JIT = "ahead-of-time", "numba-jit"

_HERE = Path(__file__).resolve().parent
#: what the compiled code depends on besides the compiler: the kernels and what they import
_SOURCES = ("kernels.py", "kernel_codes.py", "ar.py", "aot.py")


#: the lines of /proc/cpuinfo that name the CPU's model and instructions (x86, then ARM)
_CPU_KEYS = (b"vendor_id", b"model name", b"flags", b"CPU implementer", b"CPU architecture",
             b"CPU variant", b"CPU part", b"Features")


def _cpu() -> bytes:
    """The CPU's model and features, of its first core (the build targets its instructions)."""
    out = [f"{platform.machine()} {platform.processor()}".encode()]
    try:
        with open("/proc/cpuinfo", "rb") as fh:
            for line in fh:
                if not line.strip() and len(out) > 1:      # the end of the first core
                    break
                if line.split(b":")[0].strip() in _CPU_KEYS:
                    out.append(line)
    except OSError:                               # not Linux: the machine's name only
        pass
    return b"".join(out)


def _numba_settings() -> bytes:
    """numba's settings from the environment (NUMBA_OPT, NUMBA_CPU_NAME, ...: they change what it
    compiles), but where its cache lives."""
    return repr(sorted((k, v) for k, v in os.environ.items()
                       if k.startswith("NUMBA_") and k != "NUMBA_CACHE_DIR")).encode()


def _library_versions() -> bytes:
    """The version files of the compilers and of numpy (whose headers the build includes)."""
    out = []
    for lib, file in (("numba", "_version.py"), ("llvmlite", "_version.py"), ("numpy", "version.py")):
        spec = importlib.util.find_spec(lib)
        if spec is None or spec.origin is None:
            raise ImportError(lib)
        out.append(Path(spec.origin).with_name(file).read_bytes())
    return b"\0".join(out)


@lru_cache(maxsize=1)
def stamp() -> str | None:
    """What a current build was made from, hashed: ``<sources>_<environment>`` (the sources it
    compiles; the libraries, numba's settings and the CPU); None when numba is not installed."""
    src, env = hashlib.sha256(), hashlib.sha256()
    try:
        for name in _SOURCES:
            src.update(name.encode() + b"\0" + (_HERE / name).read_bytes() + b"\0")
        env.update(_library_versions() + b"\0" + _numba_settings() + b"\0" + _cpu())
    except (OSError, ImportError):
        return None
    return f"{src.hexdigest()[:12]}_{env.hexdigest()[:12]}"


def _module_name(st: str) -> str:
    return f"_kernels_{st}"


def _folder() -> Path:
    return _HERE / "__pycache__"


_refused: set[Path] = set()


def is_set(var: str) -> bool:
    """Whether the environment variable ``var`` is set to something but empty or 0."""
    return os.environ.get(var, "0") not in ("", "0")


def current_path() -> Path | None:
    """The current build's file, when there is one (and neither ``DRILLCTL_NO_AOT`` nor
    ``NUMBA_DISABLE_JIT``, which asks for the kernels' Python code, is set, and this process
    did not :func:`refuse` it)."""
    st = stamp()
    if st is None or is_set("DRILLCTL_NO_AOT") or is_set("NUMBA_DISABLE_JIT"):
        return None
    path = _folder() / (_module_name(st) + importlib.machinery.EXTENSION_SUFFIXES[0])
    return path if path.is_file() and path not in _refused else None


def refuse(path: Path) -> None:
    """This process does not use the build ``path`` (it was found damaged): numba's JIT serves.
    Only before the kernels were first handed out."""
    _refused.add(path)
    _load.cache_clear()


def load(path: Path) -> ModuleType | None:
    """The build in ``path`` as a module (None when it cannot be loaded or lacks a kernel)."""
    spec = importlib.util.spec_from_file_location(path.name.partition(".")[0], path)
    try:
        module = importlib.util.module_from_spec(spec)
        spec.loader.exec_module(module)
    except (ImportError, OSError):               # unreadable: numba's JIT serves
        return None
    return module if all(hasattr(module, n) for n in ENTRY_KERNELS) else None


_LOADS = ("import importlib.util as u, sys; s = u.spec_from_file_location(sys.argv[2], sys.argv[1]); "
          "m = u.module_from_spec(s); s.loader.exec_module(m); sys.exit(any(not hasattr(m, n) for n in sys.argv[3:]))")


def verify(path: Path) -> bool:
    """Whether the build in ``path`` loads and holds the kernels, tried in a process of its own
    (a damaged file crashes the process that loads it: a bus error, not an exception)."""
    import subprocess
    import sys

    try:
        res = subprocess.run([sys.executable, "-c", _LOADS, str(path), path.name.partition(".")[0], *ENTRY_KERNELS],
                             capture_output=True, timeout=120)
    except (OSError, subprocess.SubprocessError):
        return False
    return res.returncode == 0


@lru_cache(maxsize=1)
def _load() -> ModuleType | None:
    path = current_path()
    return None if path is None else load(path)


def which() -> str:
    """Which compiled kernels this process uses: :data:`AOT` or :data:`JIT`."""
    return AOT if _load() is not None else JIT


def kernel(name: str) -> Callable[..., Any]:
    """The entry kernel ``name`` (one of :data:`ENTRY_KERNELS`): the ahead-of-time build's when
    it is current, else numba's (compiled on its first call, or loaded from numba's cache)."""
    module = _load()
    if module is not None:
        return getattr(module, name)
    from . import kernels

    return getattr(kernels, name)


class _ByName(str):
    """An entry kernel in a pickled object's state: fetched again by name where it is unpickled
    (a build's function belongs to a module loaded from a path, which pickle cannot name; the
    other process may use the other kind of kernels)."""


def picklable(state: dict[str, Any]) -> dict[str, Any]:
    """An object's ``__dict__`` for ``__getstate__``: the entry kernels in it by name."""
    return {k: _ByName(v.__name__) if getattr(v, "__name__", None) in ENTRY_KERNELS and v is kernel(v.__name__)
            else v for k, v in state.items()}


def unpickled(state: dict[str, Any]) -> dict[str, Any]:
    """The inverse of :func:`picklable`, for ``__setstate__``: the kernels of this process."""
    return {k: kernel(v) if isinstance(v, _ByName) else v for k, v in state.items()}


def _signatures() -> dict[str, Any]:
    """The one specialisation of each entry kernel that the simulation calls (the JIT compiles
    exactly these: ``tests/test_aot.py``); C-contiguous arrays, float64 and int64."""
    from numba import types as T

    f8, i8 = T.float64, T.int64
    v, m, iv = T.Array(f8, 1, "C"), T.Array(f8, 2, "C"), T.Array(i8, 1, "C")
    return {"ar_forecast_term": f8(m, i8, i8, f8, f8, m, iv, m, v),
            "advance_smooth": T.Tuple((v, f8, f8, i8))(v, f8, f8, f8, m, m, iv, iv, m, f8, v, v, v, m, i8, f8)}


def build(folder: Path | None = None) -> Path:
    """Compile the entry kernels ahead of time into ``folder`` (default: where :func:`kernel`
    looks) and return the file, placed whole once it loads; this environment's builds of other
    sources there are removed (other Pythons', numbas' and CPUs' are kept). Needs numba and a C
    compiler; raises ``RuntimeError`` with the reason when it cannot build."""
    st = stamp()
    if st is None:
        raise RuntimeError("numba is not installed")
    if is_set("NUMBA_DISABLE_JIT"):
        raise RuntimeError("NUMBA_DISABLE_JIT is set: numba compiles nothing")
    folder = Path(folder) if folder is not None else _folder()
    suffix = importlib.machinery.EXTENSION_SUFFIXES[0]
    target = folder / (_module_name(st) + suffix)
    try:
        folder.mkdir(parents=True, exist_ok=True)
        _remove_stale_tmp(folder)
        with tempfile.TemporaryDirectory(dir=folder, prefix=_TMP_PREFIX) as tmp:
            built = _compile(_module_name(st), Path(tmp))
            with open(built, "rb") as fh:
                os.fsync(fh.fileno())
            if not verify(built):
                raise RuntimeError(f"numba.pycc's build {built.name} does not load")
            os.replace(built, target)                               # whole, or not at all
        for old in folder.glob(f"_kernels_*_{st.partition('_')[2]}{suffix}"):
            if old != target:
                old.unlink(missing_ok=True)
    except OSError as err:
        raise RuntimeError(f"cannot write into {folder}: {err}") from err
    return target


_TMP_PREFIX = ".aot-"


def _remove_stale_tmp(folder: Path, hours: float = 1.0) -> None:
    """Remove the working folders of builds killed more than ``hours`` ago (a build running now
    keeps its own)."""
    import shutil
    import time

    for old in folder.glob(_TMP_PREFIX + "*"):
        try:
            if time.time() - old.stat().st_mtime > 3600 * hours:
                shutil.rmtree(old, ignore_errors=True)
        except OSError:
            pass


def _compile(name: str, tmp: Path) -> Path:
    """numba.pycc's build of the entry kernels as the module ``name``, in ``tmp`` (its own
    temporary files too: numba.pycc leaves some behind)."""
    saved, tempfile.tempdir = tempfile.tempdir, str(tmp)
    try:
        return _compile_in(name, tmp)
    finally:
        tempfile.tempdir = saved


def _compile_in(name: str, tmp: Path) -> Path:
    import warnings

    from . import kernels

    with warnings.catch_warnings():
        warnings.simplefilter("ignore")           # numba.pycc is marked for deprecation
        from numba.pycc import CC

        try:
            cc = CC(name)                         # checks the C compiler
            cc.target_cpu = "host"                # what numba's JIT compiles for
            cc.verbose = False
            cc.output_dir = str(tmp)
            for entry, sig in _signatures().items():
                dispatcher = getattr(kernels, entry)
                extra = {k: v for k, v in dispatcher.targetoptions.items()
                         if (k, v) not in (("nopython", True), ("boundscheck", None))}
                if extra:                         # fastmath, error_model, ...: pycc would drop them
                    raise RuntimeError(f"{entry} has options numba.pycc does not apply: {extra}")
                cc.export(entry, sig)(dispatcher.py_func)
            cc.compile()
        except RuntimeError:
            raise
        except Exception as err:                  # no C compiler, or numba cannot build here
            raise RuntimeError(f"{type(err).__name__}: {err}") from err
    built = [p for p in tmp.iterdir() if p.name.startswith(name + ".") and p.is_file()]
    if len(built) != 1:
        raise RuntimeError(f"numba.pycc wrote {sorted(p.name for p in tmp.iterdir())}")
    return built[0]
