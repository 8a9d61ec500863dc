"""Ctrl-C that is never mistaken for a result.

A SIGINT that arrives while a compiled (numba) kernel runs does not always surface as
KeyboardInterrupt: the kernel returns into the interpreter with the interrupt pending, and the
caller sees ``SystemError: ... returned a result with an exception set`` — an ordinary exception,
which a run would record as a controller's failure. :func:`install` replaces the SIGINT handler
with one that also sets a flag; the code that records failures asks :func:`check` first, which
raises KeyboardInterrupt when an interrupt arrived, whatever exception it became. Standard
library only.
"""
from __future__ import annotations

import signal
import sys
import threading
from collections.abc import Iterator
from contextlib import contextmanager

__all__ = ["install", "requested", "check", "finished", "held"]

_flag = threading.Event()


def _handler(signum, frame):
    _flag.set()
    raise KeyboardInterrupt


def _unraisable(hook):
    def quiet(info):
        # Ctrl-C that arrived inside a finaliser or weakref callback: Python would print it as
        # "Exception ignored in ..."; the flag holds it, and the next check raises it for real
        if info.exc_type is KeyboardInterrupt:
            _flag.set()
            return
        hook(info)
    quiet.drillctl = True
    return quiet


def install() -> None:
    """Route SIGINT through the flag (main thread only; elsewhere a no-op). Idempotent."""
    if threading.current_thread() is not threading.main_thread():
        return
    if not getattr(sys.unraisablehook, "drillctl", False):
        sys.unraisablehook = _unraisable(sys.unraisablehook)
    if signal.getsignal(signal.SIGINT) in (signal.SIG_IGN, _handler):
        return                       # a worker (or a background job) that ignores Ctrl-C keeps ignoring it
    signal.signal(signal.SIGINT, _handler)


def requested() -> bool:
    """Whether an interrupt arrived since :func:`install`."""
    return _flag.is_set()


def _after(signum, frame):
    _flag.set()


def finished() -> None:
    """The result is complete: from here on Ctrl-C only sets the flag (raising would turn a
    finished command into a traceback at interpreter shutdown). Not SIG_IGN: an ignored SIGINT
    is inherited by every process started afterwards. A no-op unless :func:`install` ran."""
    if threading.current_thread() is threading.main_thread() and signal.getsignal(signal.SIGINT) is _handler:
        signal.signal(signal.SIGINT, _after)


def check() -> None:
    """Raise KeyboardInterrupt if an interrupt arrived (call before recording a failure)."""
    if _flag.is_set():
        raise KeyboardInterrupt


@contextmanager
def held() -> Iterator[None]:
    """Ctrl-C held back while a step that must not be cut in two runs (a sweep's pool starting
    its workers), then handled on leaving as it would have been: by drillctl's handler (the
    flag, KeyboardInterrupt), or as KeyboardInterrupt under Python's default. Held at the
    handler, not by blocking the signal: another thread (tqdm's monitor) may be the one that
    receives it. Main thread only (elsewhere Python runs no signal handler: a no-op)."""
    if threading.current_thread() is not threading.main_thread():
        yield
        return
    got: list[int] = []
    previous = signal.signal(signal.SIGINT, lambda signum, frame: got.append(signum))
    try:
        yield
    finally:
        signal.signal(signal.SIGINT, previous)
        if got and callable(previous):
            previous(signal.SIGINT, None)
        elif got and previous == signal.SIG_DFL:
            raise KeyboardInterrupt
