"""The ``check-controller`` and ``league`` commands (registered on the CLI by :func:`register`;
their work is done by :mod:`drillctl.league.checker` and :mod:`drillctl.league.table`), and what ``run``
prints when it is done (:func:`print_run`)."""
from __future__ import annotations

from pathlib import Path
from typing import List, Optional

import typer

from ..errors import InputError
from .exits import EXIT_BAD_INPUT, EXIT_FAILED

__all__ = ["register", "print_run"]



#: what ``run`` prints of the summary, per plant: the paper's numbers on the lumped chain with its
#: stick-slip severity over whole cycles and its time stuck; a driller's on a distributed string
#: (bit-speed error cost, SSI over whole cycles, time stuck, surface-torque swing, drive energy,
#: whether the bit ends steady) instead of ``converged``, which asks every node to stop moving
RUN_COLUMNS = {
    "chain": ("controller", "Jx", "paper_Jx", "Eu", "paper_Eu", "converged", "ssi_cycles", "t_stuck", "ctrl_us",
              "status"),
    "distributed": ("controller", "Jx", "Eu", "Jw", "ssi_cycles", "t_stuck", "tq_p2p", "E_drive", "steady",
                    "ctrl_us", "status"),
}


def _format_table(rows, plant: str = "chain") -> str:
    from ..io.rows import columns, to_string

    cols = [c for c in RUN_COLUMNS[plant] if c in columns(rows)]
    return to_string(rows, cols, float_format=lambda v: f"{v:.6g}", na_rep="-")


def print_run(result, scn, set_: List[str], quiet: bool) -> None:
    """What a run did; exit 1 when a controller failed. ``set_``: the changes of the scenario
    (--set items, ``--add-controller ENTRY`` items)."""
    if not quiet:
        how = "--add-controller" if set_ and all(c.startswith("--add-controller") for c in set_) else "--set"
        how = "--set and --add-controller" if how == "--set" and any(c.startswith("--") for c in set_) else how
        typer.echo(f"{scn.name}: {scn.description}{f' [changed by {how}]' if set_ else ''}")
        typer.echo(_format_table(result.rows, "distributed" if scn.plant.kind == "distributed" else "chain"))
        if set_ and scn.paper:
            typer.echo(f"(the paper's values are not shown: {how} changed the scenario they refer to)")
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
    from ..scenario.yamlfile import load_yaml_text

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


_STEP_HELP = ("The most one call into {what} may take [s] (it runs in a process of its own, killed past it) "
              "[default: as for a kind: python entry, 10]")
_RUN_HELP = "The most all calls of {what} may take together [s] [default: as for a kind: python entry, 600]"


def _limits(step_timeout: Optional[float], run_timeout: Optional[float]) -> dict:
    """The time limits given (the others keep their defaults); exit 2 for one that is not > 0."""
    given = {k: v for k, v in (("step_timeout", step_timeout), ("run_timeout", run_timeout)) if v is not None}
    for key, v in given.items():
        if not v > 0 or v != v or v == float("inf"):
            typer.echo(f"--{key.replace('_', '-')} {v:g}: must be a finite number of seconds > 0", err=True)
            raise typer.Exit(EXIT_BAD_INPUT)
    return given


def _user_entry(item: str) -> tuple[str, dict]:
    """``pkg.mod:Class`` or ``pkg.mod:Class{Kp: 3, Ki: 5}`` (a YAML flow mapping of keyword
    arguments) -> (class path, params); exit 2 on a malformed item."""
    from ..scenario.yamlfile import load_yaml_text

    path, brace, rest = item.partition("{")
    if not brace:
        return item.strip(), {}
    try:
        params = load_yaml_text(brace + rest, f"-c {item!r}")
    except InputError as err:
        typer.echo(str(err), err=True)
        raise typer.Exit(EXIT_BAD_INPUT)
    if not isinstance(params, dict) or not all(isinstance(k, str) and k.isidentifier() for k in params):
        typer.echo(f"-c {item!r}: expected package.module:ClassName{{KEY: VALUE, ...}} with each KEY a Python name",
                   err=True)
        raise typer.Exit(EXIT_BAD_INPUT)
    return path.strip(), params


def check_controller(target: str = typer.Argument(..., metavar="CLASS",
                                                  help="package.module:ClassName (the current folder is on sys.path)."),
                     param: List[str] = typer.Option([], "--param", "-p", metavar="KEY=VALUE",
                                                     help="Keyword argument of the class (VALUE read as YAML). "
                                                          "Repeatable."),
                     seed: int = typer.Option(0, "--seed", min=0, help="Seed of the generator of the test inputs."),
                     step_timeout: Optional[float] = typer.Option(None, "--step-timeout", metavar="S",
                                                                  help=_STEP_HELP.format(what="the class")),
                     run_timeout: Optional[float] = typer.Option(None, "--run-timeout", metavar="S",
                                                                 help=_RUN_HELP.format(what="one instance"))):
    """Check a controller class against the contract: it builds, resets, returns one finite float
    within ±u_max, its info() matches info_fields, it leaves its inputs alone, is deterministic,
    forgets everything on reset, takes less than Ts per call, and a 0.5 s closed-loop run ends ok.

    Each instance runs in a process of its own: an exit of its code (sys.exit, os._exit, a
    signal, a crash) or a call past --step-timeout fails the rule it happened in.

    Exit code 0 when every rule passes, 1 when one fails (the report names it), 2 when CLASS cannot
    be imported, its signature does not take a --param or a time limit is not > 0. The built-ins
    are drillctl.controllers:AdaptiveLQR, LQG, FiniteHorizonLQR, OpenLoop, PISpeed and TorqueFeedback.
    """
    from ..league.checker import check_controller as check

    params = _params(param)
    try:
        report = check(target, params, seed=seed, **_limits(step_timeout, run_timeout))
    except ValueError as err:
        typer.echo(f"{target}: {err}", err=True)
        raise typer.Exit(EXIT_BAD_INPUT)
    typer.echo(report.format())
    if not report.ok:
        raise typer.Exit(EXIT_FAILED)


def league(scenarios: Optional[List[Path]] = typer.Argument(None, metavar="[SCENARIO...]",
                                                            help="Scenario files [default: the nine shipped, "
                                                                 "Sections 4.1-4.4, field_well_b and it under "
                                                                 "rig sensing, field_surface and "
                                                                 "field_mud_pulse, and bit_rock_rgd]."),
           controller: List[str] = typer.Option([], "--controller", "-c", metavar="CLASS[{PARAMS}]",
                                                help="Also run this user controller: package.module:ClassName, "
                                                     "imported from the current folder, with keyword arguments "
                                                     "as a YAML mapping after it: 'mypkg.ctrl:Mine{Kp: 3, Ki: 5}'. "
                                                     "Repeatable."),
           out: Path = typer.Option(Path("results/league"), "--out", "-o", metavar="DIR",
                                    help="Folder for league.csv, league.md and league.png."),
           readme: Optional[Path] = typer.Option(None, "--readme", metavar="FILE",
                                                 help="Rewrite the league-table block of this README."),
           plots: bool = typer.Option(True, "--plots/--no-plots", help="Write league.png."),
           quiet: bool = typer.Option(False, "--quiet", "-q", help="Print nothing on success."),
           step_timeout: Optional[float] = typer.Option(None, "--step-timeout", metavar="S",
                                                        help=_STEP_HELP.format(what="a -c controller")),
           run_timeout: Optional[float] = typer.Option(None, "--run-timeout", metavar="S",
                                                       help=_RUN_HELP.format(what="one run of a -c controller"))):
    """Run every scenario with every built-in controller (adaptive, lqg, lqr, open_loop, pi_speed,
    torque_feedback) and the user controllers named; write the table (rows scenario x controller,
    columns Jx, Eu, the bit-speed error cost Jw, stick-slip severity over 2 s and over two periods
    of the string's first mode, time stuck, surface-torque swing, drive energy, peak current and
    u (in the scenario's unit), settling time; the best per scenario in bold, a star on the best by
    the metric the scenario ranks by, its league.rank_by) as CSV and Markdown, and a figure. A
    scenario with league.replicates above 1 is run that many times with its own noise seeds and
    its rows are the means with their 95 % intervals.

    A scenario keeps its own controllers' parameters; the built-ins it lacks run with their
    defaults. The default scenarios are those of the repository that holds drillctl, wherever the
    command runs (run it from the folder that holds your package). A -c controller runs in a
    process of its own: an exit of its code or a call past --step-timeout is that run's error.
    Exit code 0 when every run ended ok, 1 when one failed (the table says which), 2 for bad
    input (a class whose signature does not take the parameters given included).
    """
    from ..league.table import run_league, shipped_scenarios

    users = [_user_entry(c) for c in controller]
    say = None if quiet else (lambda msg: typer.echo(f"  running {msg}", err=True))
    try:
        files = list(scenarios or shipped_scenarios())
        result = run_league(files, users, out, plots=plots, readme=readme, progress=say,
                            limits=_limits(step_timeout, run_timeout))
    except (InputError, ValueError) as err:
        typer.echo(str(err), err=True)
        raise typer.Exit(EXIT_BAD_INPUT)
    if not quiet:
        from ..league.table import render_league

        typer.echo(render_league(result.table))
        typer.echo(f"wrote {', '.join(str(p) for p in result.files)}"
                   + (f"; {readme}: league table updated" if readme else ""))
    bad = result.table[result.table["status"] != "ok"]
    for _, row in bad.iterrows():
        typer.echo(f"{row['scenario']}: {row['controller']}: {row['status']}: {row['message']}", err=True)
    if len(bad):
        raise typer.Exit(EXIT_FAILED)


def register(app: typer.Typer) -> None:
    """Add the commands of this module to ``app``."""
    app.command("check-controller")(check_controller)
    app.command("league")(league)
