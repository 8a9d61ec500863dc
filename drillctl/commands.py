"""The ``check-controller``, ``league`` and ``compile`` commands (registered on the CLI by :func:`register`;
their work is done by :mod:`drillctl.checker`, :mod:`drillctl.league` and :mod:`drillctl.core.aot`), and what ``run``
prints when it is done (:func:`print_run`)."""
from __future__ import annotations

from pathlib import Path
from typing import List, Optional

import typer

from .errors import InputError

__all__ = ["register", "print_run"]

EXIT_FAILED, EXIT_BAD_INPUT, EXIT_INTERRUPTED = 1, 2, 130


def _format_table(rows) -> str:
    from .io.rows import columns, to_string

    cols = [c for c in ("controller", "Jx", "paper_Jx", "Eu", "paper_Eu", "converged", "ctrl_us", "status")
            if c in columns(rows)]
    return to_string(rows, cols, float_format=lambda v: f"{v:.6g}", na_rep="-")


def print_run(result, scn, set_: List[str], quiet: bool) -> None:
    """What a run did; exit 1 when a controller failed."""
    if not quiet:
        typer.echo(f"{scn.name}: {scn.description}{' [changed by --set]' if set_ else ''}")
        typer.echo(_format_table(result.rows))
        if set_ and scn.paper:
            typer.echo("(the paper's values are not shown: --set changed the scenario they refer to)")
        typer.echo(f"{'replaced the previous run: ' if result.replaced else ''}wrote "
                   f"{', '.join(str(p) for p in result.files)}")
    for name, tr in result.traces.items():
        if tr.status != "ok":
            # the message up to the traceback of drillctl's own frames (a user controller's error
            # carries the frames of the user's code before it)
            shown = tr.message.split("\nTraceback (most recent call last):")[0] if tr.message else ""
            typer.echo(f"{name}: {tr.status}: {shown}", err=True)
    if not result.ok:
        raise typer.Exit(EXIT_FAILED)


def _params(items: List[str]) -> dict:
    """KEY=VALUE items (VALUE read as YAML) -> a mapping; exit 2 on a malformed item."""
    from .scenario.yamlfile import load_yaml_text

    out = {}
    for item in items:
        key, sep, value = item.partition("=")
        if not sep or not key.isidentifier():
            typer.echo(f"--param {item!r}: expected KEY=VALUE with KEY a Python name", err=True)
            raise typer.Exit(EXIT_BAD_INPUT)
        try:
            out[key] = load_yaml_text(value, f"--param {key}")
        except InputError as err:
            typer.echo(str(err), err=True)
            raise typer.Exit(EXIT_BAD_INPUT)
    return out


def check_controller(target: str = typer.Argument(..., metavar="CLASS",
                                                  help="package.module:ClassName (the current folder is on sys.path)."),
                     param: List[str] = typer.Option([], "--param", "-p", metavar="KEY=VALUE",
                                                     help="Keyword argument of the class (VALUE read as YAML). Repeatable."),
                     seed: int = typer.Option(0, "--seed", min=0, help="Seed of the generator of the test inputs.")):
    """Check a controller class against the contract: it builds, resets, returns one finite float
    within ±u_max, its info() matches info_fields, it leaves its inputs alone, is deterministic,
    forgets everything on reset, takes less than Ts per call, and a 0.5 s closed-loop run ends ok.

    Exit code 0 when every rule passes, 1 when one fails (the report names it), 2 when CLASS cannot
    be imported. The built-ins are drillctl.controllers:AdaptiveLQR, LQG, FiniteHorizonLQR,
    OpenLoop, PISpeed and TorqueFeedback.
    """
    from .checker import check_controller as check

    params = _params(param)
    try:
        report = check(target, params, seed=seed)
    except ValueError as err:
        typer.echo(f"{target}: {err}", err=True)
        raise typer.Exit(EXIT_BAD_INPUT)
    typer.echo(report.format())
    if not report.ok:
        raise typer.Exit(EXIT_FAILED)


def league(scenarios: Optional[List[Path]] = typer.Argument(None, metavar="[SCENARIO...]",
                                                            help="Scenario files [default: the five of Sections 4.1-4.4]."),
           controller: List[str] = typer.Option([], "--controller", "-c", metavar="CLASS",
                                                help="Also run this user controller (package.module:ClassName). Repeatable."),
           out: Path = typer.Option(Path("results/league"), "--out", "-o", metavar="DIR",
                                    help="Folder for league.csv, league.md and league.png."),
           readme: Optional[Path] = typer.Option(None, "--readme", metavar="FILE",
                                                 help="Rewrite the league-table block of this README."),
           plots: bool = typer.Option(True, "--plots/--no-plots", help="Write league.png."),
           quiet: bool = typer.Option(False, "--quiet", "-q", help="Print nothing on success.")):
    """Run every scenario with every built-in controller (adaptive, lqg, lqr, open_loop, pi_speed,
    torque_feedback) and the user controllers named; write the table (rows scenario x controller,
    columns Jx, Eu, stick-slip severity, time stuck, peak current and voltage, settling time; the
    best per scenario in bold) as CSV and Markdown, and a figure.

    A scenario keeps its own controllers' parameters; the built-ins it lacks run with their
    defaults. Exit code 0 when every run ended ok, 1 when one failed (the table says which),
    2 for bad input.
    """
    from .league import SHIPPED, run_league

    files = list(scenarios or [Path("scenarios") / f"{s}.yaml" for s in SHIPPED])
    say = None if quiet else (lambda msg: typer.echo(f"  running {msg}", err=True))
    try:
        result = run_league(files, controller, out, plots=plots, readme=readme, progress=say)
    except (InputError, ValueError) as err:
        typer.echo(str(err), err=True)
        raise typer.Exit(EXIT_BAD_INPUT)
    if not quiet:
        from .league import render_league

        typer.echo(render_league(result.table))
        typer.echo(f"wrote {', '.join(str(p) for p in result.files)}"
                   + (f"; {readme}: league table updated" if readme else ""))
    bad = result.table[result.table["status"] != "ok"]
    for _, row in bad.iterrows():
        typer.echo(f"{row['scenario']}: {row['controller']}: {row['status']}: {row['message']}", err=True)
    if len(bad):
        raise typer.Exit(EXIT_FAILED)


def compile_kernels(force: bool = typer.Option(False, "--force", "-f", help="Compile again even when the build is current."),
                    check: bool = typer.Option(False, "--check", help="Only say whether a current build is there (exit 1 if not)."),
                    quiet: bool = typer.Option(False, "--quiet", "-q", help="Print nothing but errors.")):
    """Compile the simulation kernels ahead of time for this machine's CPU (numba.pycc; a C
    compiler is needed): every later run, sweep worker and test then starts without importing
    numba (~0.3 s of CPU less a process), with the same numbers to the bit. Without a build,
    numba compiles the kernels on first use and loads its cache in each process. The build is
    ignored once kernels.py, numba or the CPU change; run this again then. Exit 1 when it cannot
    build (runs still work)."""
    from .core import aot

    path = aot.current_path()
    if check or (path is not None and not force):
        ok = path is not None and aot.verify(path)
        if check or ok:
            if path is None:
                typer.echo("ahead-of-time kernels: none current (runs use numba-jit)")
            elif not ok:
                typer.echo(f"ahead-of-time kernels: {path} is damaged (it does not load, and a run that "
                           "loads it crashes): run `drillctl compile`")
            elif not quiet:
                typer.echo(f"ahead-of-time kernels: {path}")
            raise typer.Exit(0 if ok else EXIT_FAILED)
        typer.echo(f"{path} does not load: compiling again", err=True)
    if aot.is_set("NUMBA_DISABLE_JIT"):
        typer.echo("NUMBA_DISABLE_JIT is set: nothing is compiled (runs use the kernels' Python code)", err=True)
        raise typer.Exit(EXIT_FAILED)
    _compile(quiet)


def _compile(quiet: bool) -> None:
    import time

    from .core import aot

    if not quiet:
        typer.echo("compiling the numerical kernels ahead of time (about 5 s) ...", err=True)
    start = time.perf_counter()
    try:
        path = aot.build()
    except RuntimeError as err:
        typer.echo(f"cannot compile ahead of time: {err}\nruns use numba's JIT (and its cache) instead", err=True)
        raise typer.Exit(EXIT_FAILED)
    except KeyboardInterrupt:
        typer.echo("\ninterrupted: nothing changed (a build that was there is kept)", err=True)
        raise typer.Exit(EXIT_INTERRUPTED)
    if not quiet:
        typer.echo(f"compiled in {time.perf_counter() - start:.1f} s: {path}")


def register(app: typer.Typer) -> None:
    """Add the commands of this module to ``app``."""
    app.command("check-controller")(check_controller)
    app.command("league")(league)
    app.command("compile")(compile_kernels)
