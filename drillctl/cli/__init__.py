"""The ``drillctl`` command line: every command and the one table of exit codes.

- :mod:`.app` — the typer application, :func:`main` (the ``drillctl`` executable), and the
  commands over scenarios, sweeps and results: run, validate, schema, sweep, report, compare
- :mod:`.controllers` — check-controller and league, and what ``run`` prints when done
- :mod:`.reproduce` — ``drillctl reproduce`` (its pipeline: :mod:`drillctl.paper`)
- :mod:`.exits` — the exit codes every command returns
"""
from .app import app, main

__all__ = ["app", "main"]
