"""The ``drillctl`` executable: for ``drillctl run`` the helpers (:mod:`drillctl.prefork`) are
forked first, before the command line framework is imported (~0.05 s earlier on their way to
numba and matplotlib), then :func:`drillctl.cli.main` parses and runs the command, which takes
them. Standard library only until then."""
from __future__ import annotations

import sys

__all__ = ["main"]


def _early_helpers(argv: list[str]) -> None:
    """Start the helpers of ``drillctl run`` when the command line names it (not for --help);
    ``run`` takes them, and stops those it does not need (a helper no command takes dies with
    this process)."""
    if argv[:1] != ["run"] or any(a in ("--help", "-h") for a in argv):
        return
    from . import prefork

    prefork.start_run_helpers(figures="--no-plots" not in argv)


def main() -> None:
    import os

    from . import interrupts

    interrupts.install()
    try:
        _early_helpers(sys.argv[1:])
        from .cli import main as cli_main
    except BaseException:               # Ctrl-C while the command line is imported: no traceback
        if not interrupts.requested():
            raise
        print("\ninterrupted", file=sys.stderr)
        os._exit(130)
    cli_main()
