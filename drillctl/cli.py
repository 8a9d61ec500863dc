"""The ``drillctl`` command line."""
from __future__ import annotations

from pathlib import Path
from typing import List, Optional

import typer

from . import __version__
from .scenario import ScenarioError, json_schema, load_scenario

app = typer.Typer(add_completion=False, no_args_is_help=True, pretty_exceptions_enable=False,
                  help="Simulate a DC-motor-driven drill string under adaptive LQR and LQG control "
                       "(Wasilewski et al. 2019): run scenarios, sweep parameters, write HDF5/CSV/PNG.")

EXIT_BAD_INPUT = 2
EXIT_RUN_FAILED = 1

_SET_HELP = ("Override a field: path.to.key=value (value read as YAML). List items by index or name, "
             "e.g. --set controllers.adaptive.n=2 --set noise.variance=200. Repeatable.")


def _fail(message: str) -> None:
    typer.echo(message, err=True)
    raise typer.Exit(EXIT_BAD_INPUT)


def _version(value: bool):
    if value:
        typer.echo(f"drillctl {__version__}")
        raise typer.Exit()


@app.callback()
def main(version: bool = typer.Option(False, "--version", callback=_version, is_eager=True,
                                      help="Print the version and exit.")):
    pass


def _format_table(summary) -> str:
    cols = ["controller", "Jx", "paper_Jx", "Eu", "paper_Eu", "converged", "ctrl_us", "status"]
    df = summary[[c for c in cols if c in summary.columns]].copy()
    return df.to_string(index=False, float_format=lambda v: f"{v:.6g}", na_rep="-")


@app.command()
def run(scenario: Path = typer.Argument(..., help="Scenario YAML file."),
        out: Optional[Path] = typer.Option(None, "--out", "-o",
                                           help="Output folder [default: results/<scenario name>]."),
        set_: List[str] = typer.Option([], "--set", "-s", help=_SET_HELP),
        controller: List[str] = typer.Option([], "--controller", "-c",
                                             help="Run only this controller (by name). Repeatable."),
        plots: bool = typer.Option(True, "--plots/--no-plots", help="Write the PNG figures."),
        progress: bool = typer.Option(True, "--progress/--no-progress", help="Show a progress bar."),
        quiet: bool = typer.Option(False, "--quiet", "-q", help="Print nothing on success.")):
    """Run every controller of SCENARIO; write traces.h5, summary.csv and figures.

    Exit code 0 when every controller ran, 1 when one failed or diverged, 2 for bad input.
    """
    from .runner import run_scenario

    try:
        scn = load_scenario(scenario, set_)
    except ScenarioError as err:
        _fail(str(err))
    out_dir = out or Path("results") / scn.name
    try:
        result = run_scenario(scn, out_dir, plots=plots, progress=progress, only=controller or None)
    except ValueError as err:
        _fail(f"{scenario}: {err}")
    if not quiet:
        typer.echo(f"{scn.name}: {scn.description}")
        typer.echo(_format_table(result.summary))
        typer.echo(f"wrote {', '.join(str(p) for p in result.files)}")
    for name, tr in result.traces.items():
        if tr.status != "ok":
            typer.echo(f"{name}: {tr.status}: {tr.message.splitlines()[0] if tr.message else ''}", err=True)
    if not result.ok:
        raise typer.Exit(EXIT_RUN_FAILED)


@app.command()
def validate(scenario: List[Path] = typer.Argument(..., help="Scenario YAML file(s)."),
             set_: List[str] = typer.Option([], "--set", "-s", help=_SET_HELP)):
    """Check scenario files against the schema without running them (exit 2 if one is invalid)."""
    bad = 0
    for path in scenario:
        try:
            scn = load_scenario(path, set_)
        except ScenarioError as err:
            typer.echo(str(err), err=True)
            bad += 1
            continue
        typer.echo(f"{path}: ok ({scn.name}, {len(scn.controllers)} controllers, "
                   f"{scn.duration:g} s at Ts = {scn.Ts:g} s)")
    if bad:
        raise typer.Exit(EXIT_BAD_INPUT)


@app.command()
def report(results: Path = typer.Option(Path("results"), "--results", help="Folder holding results/<scenario>/traces.h5."),
           readme: Optional[Path] = typer.Option(None, "--readme",
                                                 help="Rewrite the paper-table block of this README."),
           out: Optional[Path] = typer.Option(None, "--out", help="Write the table here [default: RESULTS/paper_table.md]."),
           choices: bool = typer.Option(False, "--choices",
                                        help="Also rerun the choices the paper leaves open (about a minute) "
                                             "and tabulate how they move Jx."),
           scenarios: Path = typer.Option(Path("scenarios"), "--scenarios", help="Folder of the shipped scenarios.")):
    """Tabulate Sections 4.1-4.4: the paper's numbers beside the measured ones.

    Reads the traces that `drillctl run` wrote for the five shipped scenarios (`make paper` runs them).
    """
    from .report import SCENARIOS, load_runs, paper_rows, render_markdown, update_readme

    runs = load_runs(results)
    missing = [s for s in SCENARIOS if s not in runs]
    if missing:
        _fail(f"no traces for {', '.join(missing)} under {results}/ (run them first: make paper)")
    table = render_markdown(paper_rows(runs))
    target = out or results / "paper_table.md"
    target.write_text(table)
    typer.echo(table)
    if readme is not None:
        try:
            changed = update_readme(readme, table)
        except ValueError as err:
            _fail(str(err))
        typer.echo(f"{readme}: {'updated' if changed else 'already up to date'}")
    if choices:
        from .report import CHOICES_BEGIN, CHOICES_END, choice_table, update_block

        ctable = choice_table(scenarios, progress=True)
        (results / "choices_table.md").write_text(ctable)
        typer.echo(ctable)
        if readme is not None:
            changed = update_block(readme, ctable, CHOICES_BEGIN, CHOICES_END)
            typer.echo(f"{readme}: choices {'updated' if changed else 'already up to date'}")


@app.command()
def schema():
    """Print the JSON Schema of scenario files."""
    typer.echo(json_schema())


if __name__ == "__main__":  # pragma: no cover
    app()
