"""The ``drillctl`` executable: the helpers of ``drillctl run`` and the fork server of a local
sweep's workers (:mod:`drillctl.prefork`) are started first, before the command line framework
is imported (~0.05 s earlier on their way to numba and matplotlib), then
:func:`drillctl.cli.main` parses and runs the command, which takes them. Standard library only
until then."""
from __future__ import annotations

import sys

__all__ = ["main"]


def _early_helpers(argv: list[str]) -> None:
    """Start the helpers of ``drillctl run``, or the fork server of a local sweep's workers,
    when the command line names the command (not for --help); the command takes them, and
    stops those it does not need (a helper no command takes dies with this process)."""
    if argv[:1] not in (["run"], ["sweep"]) or any(a in ("--help", "-h") for a in argv):
        return
    from . import prefork

    if argv[0] == "run":
        prefork.start_run_helpers(figures="--no-plots" not in argv)
    elif _in_workers(argv[1:], prefork.cpu_count()):
        prefork.start_sweep_server()


def _in_workers(args: list[str], cpus: int) -> bool:
    """Whether ``drillctl sweep ARGS`` will compute in local worker processes, as far as the
    raw arguments tell (``cli.sweep`` decides; when unsure, yes): not with --dry-run,
    --engine dask or --jobs 1."""
    options = {"--jobs": "jobs", "-j": "jobs", "--engine": "engine"}
    given = {"jobs": str(cpus), "engine": "local"}
    for i, a in enumerate(args):
        name, eq, value = a.partition("=")
        if name in options:                                 # --jobs 2, --jobs=2
            given[options[name]] = value if eq else (args[i + 1] if i + 1 < len(args) else "")
        elif a.startswith("-j") and a[2:].isdigit():        # -j2
            given["jobs"] = a[2:]
    return "--dry-run" not in args and given["engine"] == "local" and given["jobs"] != "1"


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
