"""The ``drillctl reproduce`` command (registered by :mod:`drillctl.cli`). Importing this module
imports typer only: the pipeline is imported when the command runs, so ``drillctl --help``
stays fast."""
from __future__ import annotations

from pathlib import Path
from typing import List, Optional

import typer

from .exits import EXIT_BAD_INPUT, EXIT_FAILED, EXIT_INTERRUPTED

__all__ = ["reproduce"]


def reproduce(quick: bool = typer.Option(False, "--quick",
                                         help="Coarser sweep grids (claims.yaml quick:): the CI run."),
              out: Optional[Path] = typer.Option(None, "--out", "-o", metavar="DIR",
                                                 help="Folder [default: results/reproduction, "
                                                      "results/reproduction-quick with --quick]."),
              jobs: Optional[int] = typer.Option(None, "--jobs", "-j", min=1, metavar="N",
                                                 help="Parallel workers of the sweeps [default: all CPUs]."),
              engine: str = typer.Option("local", "--engine", metavar="local|dask", help="Engine of the sweeps."),
              study: List[str] = typer.Option([], "--study", metavar="ID",
                                              help="Run only this study (the others are read if vouched for). "
                                                   "Repeatable."),
              force: bool = typer.Option(False, "--force", "-f",
                                         help="Replace what a study folder holds that is not the shipped study."),
              update_reference: bool = typer.Option(False, "--update-reference",
                                                    help="Write the expected values into results/reference/ "
                                                         "instead of comparing.")):
    """Run every study of the paper (scenarios/paper/claims.yaml) and write REPORT.md and REPORT.html.

    Each study goes into <out>/<study>/ as drillctl run / sweep write it (reused when it holds the
    shipped study made by the current code). The report reads only results of the shipped file with
    no --set made by the current code and refuses anything else, with the reason. Exit code 0 when
    every verdict and number is as in results/reference/ (within each claim's tolerance), 1 when one
    differs (named) or a study was refused, 2 for bad input, 130 when interrupted.
    """
    from ..errors import InputError
    from ..paper.pipeline import reproduce as run_all
    from ..run import interrupts

    interrupts.install()
    try:
        outcome = run_all(out, quick=quick, jobs=jobs, engine=engine, force=force, only=study or None,
                          update_reference=update_reference, echo=typer.echo)
    except InputError as err:
        typer.echo(str(err), err=True)
        raise typer.Exit(EXIT_BAD_INPUT)
    except KeyboardInterrupt:
        typer.echo("\ninterrupted: finished runs and sweep points are kept; rerun the same command", err=True)
        raise typer.Exit(EXIT_INTERRUPTED)
    typer.echo(f"wrote {', '.join(str(p) for p in outcome.files)}"
               + (f"; expected values written to {outcome.reference}" if update_reference else ""))
    for s in outcome.refused:
        typer.echo(f"refused {s.folder}: {s.refused}", err=True)
    for line in outcome.drift:
        typer.echo(line, err=True)
    if outcome.drift or outcome.refused:
        raise typer.Exit(EXIT_FAILED)
