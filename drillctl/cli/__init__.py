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

    Its first instructions, before any import beyond the standard library's, all inside one
    ``try``:

    - SIGINT goes through :mod:`drillctl.run.interrupts` (a flag, and KeyboardInterrupt); a
      Ctrl-C while the command's modules are imported — or while that module itself is, under
      Python's default handler — prints "interrupted" and exits 130, with no traceback and
      nothing written;
    - one BLAS thread unless the environment says otherwise: every matrix drillctl factors is
      at most a few dozen rows, where a multi-threaded BLAS only costs (on a busy machine
      OpenBLAS's thread hand-offs turn an 18×18 expm from ~50 µs into ~8 ms; sweeps parallelise
      over processes instead), for the command and the sweep workers it starts. Set in the
      command's own process before numpy is imported, so importing drillctl changes nothing.

    What a Ctrl-C cannot reach is what runs before this function: the interpreter's own
    start-up and its ``site`` import (docs/usage.md, "Ctrl-C"). SIGTERM and SIGHUP keep their
    default action (the process ends; a run's staging folder is never renamed into place)."""
    try:
        import os

        from ..run import interrupts

        interrupts.install()
        for var in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS"):
            os.environ.setdefault(var, "1")
        from .commands import main as run_command
    except BaseException as exc:
        # Python's own KeyboardInterrupt until install() ran (a Ctrl-C while its imports load),
        # drillctl's after it, or what an import made of it (a RuntimeError from a class body's
        # __set_name__, seen by the flag): nothing has run, nothing was written
        if not isinstance(exc, KeyboardInterrupt) and not _interrupt_requested():
            raise
        _interrupted()
    run_command()


def _interrupt_requested() -> bool:
    import sys

    interrupts = sys.modules.get("drillctl.run.interrupts")     # absent if its import was cut short
    return interrupts is not None and interrupts.requested()


def _interrupted() -> None:
    """Exit 130 saying "interrupted" (a second Ctrl-C now changes nothing; :func:`.exits.leave`
    says why it is not a plain ``sys.exit``)."""
    import _signal
    import sys

    _signal.signal(_signal.SIGINT, _signal.SIG_IGN)
    from .exits import EXIT_INTERRUPTED, leave

    print("interrupted", file=sys.stderr)
    leave(EXIT_INTERRUPTED)


def __getattr__(name: str):
    if name == "app":     # the typer application, imported on first use
        from .commands import app
        return app
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
