"""The exit codes of every drillctl command (docs/usage.md lists them per command)."""

from __future__ import annotations

from typing import NoReturn

__all__ = ["EXIT_OK", "EXIT_FAILED", "EXIT_BAD_INPUT", "EXIT_INTERRUPTED", "leave"]

#: everything asked for ran and was written
EXIT_OK = 0
#: a run, sweep point, claim or check failed; the others were still run and written
EXIT_FAILED = 1
#: bad input (a file, an option, an existing result without --force): nothing was run
EXIT_BAD_INPUT = 2
#: interrupted (Ctrl-C: 128 + SIGINT); what was finished is kept, a rerun goes on
EXIT_INTERRUPTED = 130


def leave(code: int) -> NoReturn:
    """End the command with ``code``: ``sys.exit``, except for an interruption.

    A KeyboardInterrupt that passed through an ``exec`` of source text (dataclasses and
    namedtuple build their methods so, in the imports a command makes) sets CPython's
    "unhandled KeyboardInterrupt" flag even when it is caught, and at exit the interpreter then
    kills itself with SIGINT: the parent sees -2, not the 130 drillctl promises. So an
    interrupted command runs the exit handlers (atexit: multiprocessing's, weakref finalisers)
    and flushes its output itself, and ends with ``os._exit``."""
    import sys

    if code != EXIT_INTERRUPTED:
        sys.exit(code)
    import atexit
    import os

    atexit._run_exitfuncs()
    for stream in (sys.stdout, sys.stderr):
        try:
            stream.flush()
        except (OSError, ValueError):     # a closed pipe or stream: nothing more to say
            pass
    os._exit(code)
