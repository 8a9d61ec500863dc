"""The ``drillctl`` command line: every command and the one table of exit codes.

- :mod:`.commands` — the typer application :data:`app`, the commands over scenarios, sweeps and
  results: run, validate, schema, sweep, report, compare; :func:`.commands.main` runs one command
- :mod:`.controllers` — check-controller and league, and what ``run`` prints when done
- :mod:`.reproduce` — ``drillctl reproduce`` (its pipeline: :mod:`drillctl.paper`)
- :mod:`.exits` — the exit codes every command returns

This module imports nothing but the standard library: :func:`main`, the ``drillctl``
executable's entry point (and ``python -m drillctl``'s), routes Ctrl-C before typer, numpy and
the rest are imported, so that a Ctrl-C while they load (a few tenths of a second, longer on a
busy machine) is "interrupted" and exit 130 like any other. :data:`app` is imported on first use.
"""
from __future__ import annotations

__all__ = ["app", "main"]


def main() -> None:
    """The ``drillctl`` command.

    Its first instructions, before any import beyond the standard library's:

    - SIGINT goes through :mod:`drillctl.run.interrupts` (a flag, and KeyboardInterrupt); a
      Ctrl-C while the command's modules are imported prints "interrupted" and exits 130,
      with no traceback and nothing written;
    - one BLAS thread unless the environment says otherwise: every matrix drillctl factors is
      at most a few dozen rows, where a multi-threaded BLAS only costs (on a busy machine
      OpenBLAS's thread hand-offs turn an 18×18 expm from ~50 µs into ~8 ms; sweeps parallelise
      over processes instead), for the command and the sweep workers it starts. Set in the
      command's own process before numpy is imported, so importing drillctl changes nothing.

    What a Ctrl-C cannot reach is what runs before this function: the interpreter's own
    start-up and its ``site`` import (docs/usage.md, "Ctrl-C"). SIGTERM and SIGHUP keep their
    default action (the process ends; a run's staging folder is never renamed into place)."""
    import os
    import sys

    from ..run import interrupts
    from .exits import EXIT_INTERRUPTED

    interrupts.install()
    for var in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS"):
        os.environ.setdefault(var, "1")
    try:
        from .commands import main as run_command
    except BaseException:
        if not interrupts.requested():
            raise
        # a KeyboardInterrupt, or what an import made of it (a RuntimeError from a class
        # body's __set_name__): nothing has run, nothing was written
        interrupts.finished()
        print("interrupted", file=sys.stderr)
        sys.exit(EXIT_INTERRUPTED)
    run_command()


def __getattr__(name: str):
    if name == "app":     # the typer application, imported on first use
        from .commands import app
        return app
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
