"""The ``drillctl`` typer application and its entry point :func:`main`; the commands over
scenarios, sweeps and results (run, validate, schema, sweep, report, compare). check-controller
and league are in :mod:`.controllers`, reproduce in :mod:`.reproduce`."""
from __future__ import annotations

import sys
from pathlib import Path
from typing import List, Optional

import typer

from .. import __version__
from ..errors import InputError
from ..io.atomic import write_text_atomic
from ..run import interrupts
from . import readme_blocks
from .controllers import register as register_controller_commands
from .exits import EXIT_BAD_INPUT, EXIT_FAILED, EXIT_INTERRUPTED, leave
from .output import SafeStream, print_any_plan, print_result
from .reproduce import reproduce

app = typer.Typer(add_completion=False, no_args_is_help=True, pretty_exceptions_enable=False, rich_markup_mode=None,
                  help="Simulate a DC-motor-driven drill string under adaptive LQR and LQG control "
                       "(Wasilewski et al. 2019): run scenarios, sweep parameters, write HDF5/CSV/PNG.")


_SET_HELP = ("Override a field: path.to.key=value (value read as YAML). List items by index or name, "
             "e.g. --set controllers.adaptive.n=2 --set noise.variance=200. Repeatable.")
_SWEEP_SET_HELP = ("Override a field of the sweep file itself (not of its base): sample.n=64, grid.Ts.values=[0.004], "
                   "replicates=3, seed=7, set.duration=2; validated as the file is, kept in sweep.json. Repeatable.")

_DRY_RUN_HELP = ("Print how many points there are, are done and will run; run nothing. A grid sweep's points are "
                 "each made and validated; a summary-only sweep (a sample) is counted without making every point: "
                 "exact counts of its points and of the store's, and validation of points drawn inside the box and "
                 "of its corners (each point is validated again before it runs).")


def _fail(message: str) -> None:
    typer.echo(message, err=True)
    raise typer.Exit(EXIT_BAD_INPUT)


def _version(value: bool):
    if value:
        typer.echo(f"drillctl {__version__}")
        raise typer.Exit()


@app.callback()
def _root(version: bool = typer.Option(False, "--version", callback=_version, is_eager=True,
                                      help="Print the version and exit.")):
    pass


@app.command()
def run(scenario: Path = typer.Argument(..., metavar="SCENARIO", help="Scenario YAML file."),
        out: Optional[Path] = typer.Option(None, "--out", "-o", metavar="DIR",
                                           help="Output folder [default: results/<scenario name>]."),
        set_: List[str] = typer.Option([], "--set", "-s", metavar="PATH=VALUE", help=_SET_HELP),
        add_controller: List[str] = typer.Option(
            [], "--add-controller", metavar="ENTRY",
            help="Add a controller: its entry as in a scenario file, a YAML mapping, or just its kind, "
                 "e.g. --add-controller '{kind: pi_speed, name: pi, Kp: 3}' or --add-controller lqr. "
                 "Added before --set applies (which may name it). Repeatable."),
        controller: List[str] = typer.Option([], "--controller", "-c", metavar="NAME",
                                             help="Run only this controller (by name). Repeatable."),
        force: bool = typer.Option(False, "--force", "-f",
                                   help="Replace the run the output folder holds (else exit 2)."),
        plots: bool = typer.Option(True, "--plots/--no-plots", help="Write the PNG figures."),
        progress: bool = typer.Option(True, "--progress/--no-progress", help="Show a progress bar."),
        quiet: bool = typer.Option(False, "--quiet", "-q", help="Print nothing on success.")):
    """Run every controller of SCENARIO; write traces.h5, summary.csv, figures and run.json.

    The output folder always holds one complete run: the new one is built beside it and swapped in
    when done. A run changed by --set or --add-controller records the changes in run.json and shows
    none of the paper's values. Exit code 0 when every controller ran, 1 when one failed or
    diverged, 2 for bad input (an existing run without --force included), 130 when interrupted (the
    folder keeps its previous run).
    """
    interrupts.install()
    try:
        from ..run.scenario import run_scenario
        from ..scenario import load_scenario
        from ..scenario.inherit import scenario_files
        from ..scenario.overrides import ADD_CONTROLLER

        try:
            scn = load_scenario(scenario, set_, add_controller)
        except InputError as err:
            _fail(str(err))
        for w in scn.warnings():
            typer.echo(f"warning: {scenario}: {w}", err=True)
        out_dir = out or Path("results") / scn.name
        _say_if_compiling(quiet)
        # the changes as run.json records them: the --set items, then each added entry
        changes = [*set_, *(f"{ADD_CONTROLLER} {a}" for a in add_controller)]
        try:
            result = run_scenario(scn, out_dir, plots=plots, progress=progress, only=controller or None,
                                  force=force, overrides=changes, inputs=scenario_files(scenario))
        except InputError as err:
            _fail(f"{scenario}: {err}")
    except KeyboardInterrupt:
        typer.echo(f"\ninterrupted: nothing written; {out or 'the output folder'} is as it was", err=True)
        raise typer.Exit(EXIT_INTERRUPTED)
    from .controllers import print_run
    print_run(result, scn, changes, quiet)


def _say_if_compiling(quiet: bool) -> None:
    from ..run.scenario import kernels_cached

    if not quiet and not kernels_cached():
        typer.echo("compiling the numerical kernels (once after installation; the next runs load them) ...", err=True)


@app.command()
def validate(files: List[Path] = typer.Argument(..., metavar="FILE...", help="Scenario or sweep YAML file(s)."),
             set_: List[str] = typer.Option([], "--set", "-s", metavar="PATH=VALUE", help=_SET_HELP),
             sweep_set: List[str] = typer.Option([], "--sweep-set", metavar="PATH=VALUE", help=_SWEEP_SET_HELP)):
    """Check scenario and sweep files without running them (exit 2 if one is invalid).

    A sweep file (kind: sweep, ar_prediction or spectrum) is checked with its base scenario
    and every point it expands to (a point the scenario validator would reject fails the check);
    warnings are printed but do not fail it.
    """
    from ..scenario import load_scenario, read_yaml

    bad = 0
    for path in files:
        try:
            data = read_yaml(path)
            if isinstance(data, dict) and "kind" in data:         # a scenario has no kind: a study, or a typo of one
                typer.echo(_validate_study(path, set_, sweep_set))
                continue
            if sweep_set:
                raise InputError(f"{path}: --sweep-set changes a sweep file's own fields; this is a scenario "
                                 "(use --set)")
            scn = load_scenario(path, set_)
        except InputError as err:
            typer.echo(str(err), err=True)
            bad += 1
            continue
        for w in scn.warnings():
            typer.echo(f"warning: {path}: {w}", err=True)
        typer.echo(f"{path}: ok, scenario ({scn.name}, {len(scn.controllers)} controllers, "
                   f"{scn.duration:g} s at Ts = {scn.Ts:g} s)")
    if bad:
        raise typer.Exit(EXIT_BAD_INPUT)


def _validate_study(path: Path, set_: List[str], sweep_set: List[str]) -> str:
    from ..sweep import load_study, plan_sweep
    from ..sweep.run import default_out_dir
    from ..sweep.stream import check_points

    study = load_study(path, set_, sweep_set)
    if study.spec.kind == "ar_prediction":
        return f"{path}: ok, ar_prediction study ({study.name}, base {study.base_path})"
    n, bad, why, checked = check_points(plan_sweep(study, default_out_dir(study)))
    if bad:
        lines = [f"{path}: {bad} of {n} points would be rejected by the scenario validator (the sweep would "
                 f"exit 1; validated: {checked}):"]
        lines += [f"  {w}" for w in why] + ([f"  ... and {bad - len(why)} more"] if bad > len(why) else [])
        raise InputError("\n".join(lines))
    what = "sweep" if study.spec.kind == "sweep" else f"{study.spec.kind} study"
    return f"{path}: ok, {what} ({study.name}, {n} points, validated: {checked}; base {study.base_path})"


@app.command()
def report(results: Path = typer.Option(Path("results"), "--results", metavar="DIR",
                                        help="Folder holding the runs of the scenario studies, "
                                             "DIR/<study>/ (make paper)."),
           readme: Optional[Path] = typer.Option(None, "--readme", metavar="FILE",
                                                 help="Rewrite the README's blocks: the paper table, and the sweep "
                                                      "table, choices and atlas headline when vouched for."),
           out: Optional[Path] = typer.Option(None, "--out", metavar="FILE",
                                              help="Write the 4.1-4.4 table here (default: RESULTS/paper_table.md)."),
           choices: bool = typer.Option(False, "--choices",
                                        help="Also rerun the choices the paper leaves open (about a minute) "
                                             "and tabulate how they move Jx."),
           scenarios: Path = typer.Option(Path("scenarios"), "--scenarios", metavar="DIR",
                                          help="Folder of the shipped scenarios; the claims are DIR/paper/claims.yaml "
                                               "(where DIR has none: scenarios/paper/claims.yaml)."),
           sweeps: Path = typer.Option(Path("results/sweeps"), "--sweeps", metavar="DIR",
                                       help="Folder holding the sweeps and studies, DIR/<study>/ (make sweeps)."),
           sweep_table: Optional[bool] = typer.Option(
               None, "--sweep-table/--no-sweep-table",
               help="Also judge the claims of Sections 4.2 and 4.5-4.7 on the sweeps' results, into "
                    "SWEEPS/claims_table.md and, with --readme, its sweep-table block "
                    "(default: on when SWEEPS exists).")):
    """Tabulate the claims of scenarios/paper/claims.yaml beside the measured numbers: Sections
    4.1-4.4 from the runs, 4.2 and 4.5-4.7 from the sweeps.

    Judges each claim as `drillctl reproduce` does (the same evidence, criterion and verdict), on
    the runs that `drillctl run` wrote for the five shipped scenarios (`make paper`) and the
    studies that `drillctl sweep` wrote (`make sweeps`); only results of the shipped files, with no
    --set, made by the current code are used (the others are named with the reason). Studies
    without such results are skipped with a note and their block is left as it is; without the
    runs only the sweep table is written (exit 2 when there is nothing to tabulate).
    """
    from ..paper.markdown import readme_text
    from ..paper.readme import BEGIN, END, SWEEP_BEGIN, SWEEP_END, damaged_note, load_states, markdown, unvouched
    from ..paper.table import claims_file, load_table

    try:                 # before any work: a README that cannot be rewritten is bad input
        readme_text(readme, [(BEGIN, END), (SWEEP_BEGIN, SWEEP_END)]) if readme is not None else None
        claims = load_table(claims_file(scenarios))
        states = load_states(claims, results, sweeps, scenarios)
    except InputError as err:
        _fail(str(err))
    missing = unvouched(states, runs=True)
    for sid, why in missing.items():
        typer.echo(f"{results / sid}: not used for the paper table: {why} (make paper reruns it)", err=True)
    do_sweeps = sweeps.is_dir() if sweep_table is None else sweep_table
    if missing and not do_sweeps:
        _fail(f"no vouched runs of {', '.join(missing)} under {results}/ (run them first: make paper)")
    if missing:
        typer.echo(f"Section 4.1-4.4 table skipped: no vouched runs of {', '.join(missing)} under {results}/ "
                   "(make paper)", err=True)
    else:
        table = markdown(claims, states, runs=True)
        write_text_atomic(out or results / "paper_table.md", table)
        typer.echo(table)
        if readme is not None:
            readme_blocks.update(readme, claims, states, True, BEGIN, END, "")
    if choices:
        from ..paper.choices import CHOICES_BEGIN, CHOICES_END, choice_table

        ctable = choice_table(scenarios, progress=True)
        results.mkdir(parents=True, exist_ok=True)
        write_text_atomic(results / "choices_table.md", ctable)
        typer.echo(ctable)
        if readme is not None:
            readme_blocks.update_block(readme, ctable, CHOICES_BEGIN, CHOICES_END, "choices ")
    if do_sweeps:
        atlas = readme is not None and readme_blocks.atlas_block(readme, sweeps, scenarios)
        readme_blocks.sweep_report(claims, states, sweeps, readme, bool(missing) and not choices and not atlas)
    if damaged_note(states):        # their rows were kept as they were; never judged on what was changed
        _fail(damaged_note(states))


@app.command()
def compare(runs: List[Path] = typer.Argument(..., metavar="DIR...",
                                              help="Result folders written by `drillctl run` (each with traces.h5)."),
            out: Path = typer.Option(..., "--out", "-o", metavar="DIR", help="Folder for the figures."),
            controller: List[str] = typer.Option([], "--controller", "-c", metavar="NAME",
                                                 help="Only these controllers (by name). Repeatable."),
            title: str = typer.Option("", "--title", metavar="TEXT", help="Figure title."),
            force: bool = typer.Option(False, "--force", "-f", help="Replace what the output folder holds.")):
    """Overlay the traces of several runs in one set of figures (a run's four, five with sensors),
    as Figs 8-9 (g = 1 vs g = 200).

    Each curve is labelled by what differs between the runs' scenarios, when one or two fields do
    (e.g. "g = 200 N²m²" for the noise variance, else "path = value"; a controller's own
    parameters only on its curves), else by its folder name (nothing but the name differs, or
    more than two fields); every run must use the same chain of bodies. The folder is written
    like a run's: complete or not at all, --force to replace.
    """
    from ..figures.run import plot_run
    from ..io.traces import check_traces, load_traces
    from ..run.scenario import scenario_of

    scenarios = []
    for folder in runs:
        if not (folder / "traces.h5").is_file():
            _fail(f"{folder}: no traces.h5 (run `drillctl run` into it first)")
        try:                                 # damaged or no run: exit 2 naming the file, before any work
            check_traces(folder / "traces.h5")
            scenarios.append(scenario_of(folder / "traces.h5"))
            plant = scenarios[-1].plant.build()
            check_traces(folder / "traces.h5", n_states=plant.n_states)     # its states are its plant's
        except (InputError, ValueError) as err:
            _fail(str(err))
    plants = [s.plant.build() for s in scenarios]
    for folder, p in zip(runs, plants):
        if p.n_bodies != plants[0].n_bodies:
            _fail(f"{folder}: {p.n_bodies} bodies, the first run has {plants[0].n_bodies}")
    folders = [r.name for r in runs]
    labels: dict[str, list[str]] = {}                  # controller -> a label per run
    merged = {}
    for i, folder in enumerate(runs):
        for name, tr in load_traces(folder / "traces.h5").items():
            if not controller or name in controller:
                label = labels.setdefault(name, _run_labels(scenarios, folders, name))[i]
                merged[f"{name}, {label}" if len(runs) > 1 else name] = tr
    if not merged:
        _fail(f"no controller named {', '.join(controller)} in these runs" if controller
              else "these traces.h5 hold no controller's run")
    breaks = sorted({t for s in scenarios for t in s.to_problem().stages().breaks})
    from ..io.folder import RunFolder

    try:
        folder = RunFolder(out, force, inputs=runs)
        with folder as staging:
            names = [p.name for p in plot_run(merged, plants[0], staging,
                                              title or " vs ".join(_run_labels(scenarios, folders)),
                                              stage_starts=breaks)]
            folder.commit()
    except InputError as err:
        _fail(str(err))
    typer.echo(f"wrote {', '.join(str(out / n) for n in names)}")


#: how a differing scenario field is written in a legend: path -> (symbol, unit)
_LEGEND_NAMES = {"noise.variance": ("g", "N²m²"), "Ts": ("Ts", "s"), "duration": ("T", "s"),
                 "omega_d": ("ω_d", "rad/s"), "noise.seed": ("seed", "")}


def _run_labels(scenarios, folders: list[str], controller: str | None = None) -> list[str]:
    """A legend label per run: the scenario fields that differ between the runs (at most two;
    with ``controller``, no other controller's parameters), else the folder names."""
    def flat(obj, prefix=""):
        if isinstance(obj, dict):
            for k, v in obj.items():
                yield from flat(v, f"{prefix}{k}.")
        elif isinstance(obj, list) and obj and all(isinstance(v, dict) for v in obj):
            for i, v in enumerate(obj):
                yield from flat(v, f"{prefix}{v.get('name', i)}.")
        else:
            yield prefix[:-1], obj

    dumps = [dict(flat(s.model_dump(mode="json"))) for s in scenarios]
    keys = sorted({k for d in dumps for k in d} - {"name", "description"})
    keys = [k for k in keys if not k.startswith("paper.") and len({repr(d.get(k)) for d in dumps}) > 1
            and (controller is None or not k.startswith("controllers.") or k.startswith(f"controllers.{controller}."))]
    if not keys or len(keys) > 2:
        return folders

    def one(d, k):
        sym, unit = _LEGEND_NAMES.get(k, (k, ""))
        return f"{sym} = {d.get(k):g}{' ' + unit if unit else ''}" if isinstance(d.get(k), (int, float)) \
            else f"{sym} = {d.get(k)}"

    return [", ".join(one(d, k) for k in keys) for d in dumps]


@app.command()
def schema(of: str = typer.Argument("scenario", metavar="[scenario|sweep]",
                                    help="scenario: a scenario file; sweep: a study file (kind: sweep, "
                                         "ar_prediction or spectrum).")):
    """Print the JSON Schema of scenario files, or of sweep and study files (docs/scenarios.md
    describes both, with the checks that relate several keys)."""
    from ..scenario import json_schema
    from ..scenario.yamlfile import did_you_mean

    if of not in ("scenario", "sweep"):
        _fail(f"schema: unknown file kind {of!r}{did_you_mean(of, ['scenario', 'sweep'])}; give scenario or sweep")
    if of == "sweep":
        from ..sweep.study import study_json_schema

        typer.echo(study_json_schema())
    else:
        typer.echo(json_schema())



@app.command()
def sweep(file: Path = typer.Argument(..., metavar="FILE",
                                      help="Sweep YAML file (kind: sweep, ar_prediction or spectrum)."),
          out: Optional[Path] = typer.Option(None, "--out", "-o", metavar="DIR",
                                             help="Output folder [default: results/sweeps/<sweep name>]."),
          jobs: Optional[int] = typer.Option(None, "--jobs", "-j", min=1, metavar="N",
                                             help="Parallel workers [default: all CPUs]; 1 runs in-process."),
          engine: str = typer.Option("local", "--engine", metavar="local|dask",
                                     help="local: processes on this machine; dask: a dask.distributed cluster."),
          scheduler: Optional[str] = typer.Option(
              None, "--scheduler", metavar="ADDRESS", help="Dask scheduler address (tcp://host:8786) for --engine dask "
                                        "[default: start a LocalCluster of --jobs workers]."),
          set_: List[str] = typer.Option([], "--set", "-s", metavar="PATH=VALUE",
                                         help="Override a field of the base scenario for every point "
                                              "(path.to.key=value, as for run). Repeatable."),
          sweep_set: List[str] = typer.Option([], "--sweep-set", metavar="PATH=VALUE", help=_SWEEP_SET_HELP),
          dry_run: bool = typer.Option(False, "--dry-run", help=_DRY_RUN_HELP),
          retry_failed: bool = typer.Option(False, "--retry-failed",
                                            help="Also rerun the points recorded as failed."),
          plots: bool = typer.Option(True, "--plots/--no-plots", help="Write the figures."),
          progress: bool = typer.Option(True, "--progress/--no-progress",
                                        help="Show a progress bar (only on a terminal)."),
          quiet: bool = typer.Option(False, "--quiet", "-q", help="Print nothing on success.")):
    """Run every point of the sweep FILE in parallel; finished points are kept and skipped on a rerun.

    Writes <out>/summary.csv (one row per point x controller), points/<id>/{traces.h5,summary.csv}
    and the figures named in the file; a summary-only sweep (store: summary, the default with a
    sample:) writes journal.jsonl as it runs, then summary.parquet (and summary.csv up to 20 000
    points) and, with a sample, the atlas (wins.csv, binned.csv, outcomes.csv, sensitivity.csv,
    headline.md, atlas_<rival>.png). Exit code 0 when every point ran, 1 when a point failed
    (diverged, raised, NaN, rejected by the scenario validator), 2 for bad input, 130 when
    interrupted (rerun the same command to resume).
    """
    interrupts.install()
    try:
        from ..sweep import default_out_dir, load_study, plan_sweep, run_sweep
        from ..sweep.run import check_engine

        check_engine(engine, scheduler, jobs)
        study = load_study(file, set_, sweep_set)
        out_dir = out or default_out_dir(study)
        if study.spec.kind == "ar_prediction":
            _ar_prediction(study, out_dir, dry_run, plots, quiet)
            return
        plan = plan_sweep(study, out_dir)
    except InputError as err:
        _fail(str(err))
    except KeyboardInterrupt:
        typer.echo("\ninterrupted before any point ran", err=True)
        raise typer.Exit(EXIT_INTERRUPTED)
    if dry_run or not quiet:
        try:                                    # a dry run resolves points: the file's errors show there
            if dry_run:                         # and refuses the folder the run would refuse
                from ..io.folder import check_sweep_folder

                check_sweep_folder(out_dir, study.name, changes=study.changes)
            print_any_plan(plan, out_dir, dry_run, retry_failed)
        except InputError as err:
            _fail(str(err))
    if dry_run:
        return
    try:
        result = run_sweep(plan, jobs=jobs, engine=engine, scheduler=scheduler, retry_failed=retry_failed,
                           progress=progress, plots=plots)
    except InputError as err:
        _fail(str(err))
    except KeyboardInterrupt:
        typer.echo(f"\ninterrupted: finished points are kept in {out_dir}; run the same command to resume",
                   err=True)
        raise typer.Exit(EXIT_INTERRUPTED)
    print_result(result, quiet)


def _ar_prediction(study, out_dir: Path, dry_run: bool, plots: bool, quiet: bool) -> None:
    from ..studies.ar_prediction import run_ar_prediction

    spec = study.spec
    if dry_run or not quiet:
        typer.echo(f"{study.name}: AR prediction, orders {spec.orders}, windows "
                   f"{', '.join(f'{w.name} [{w.t_start:g}, {w.t_end:g}] s' for w in spec.windows)}, "
                   f"signal: {spec.controller} run of {study.base_path}")
    if dry_run:
        typer.echo(f"  1 run of {study.base.duration:g} s will run -> {out_dir}")
        return
    try:
        res, summary, files = run_ar_prediction(study, out_dir, plots=plots)
    except InputError as err:
        _fail(str(err))
    except KeyboardInterrupt:
        typer.echo(f"\ninterrupted: nothing written; {out_dir} is as it was", err=True)
        raise typer.Exit(EXIT_INTERRUPTED)
    if res is None:
        typer.echo(f"the {spec.controller} run failed: {summary['message'].iloc[0]}", err=True)
        raise typer.Exit(EXIT_FAILED)
    if not quiet:
        cols = ["window", "t_start", "t_end", "N", "n", "order_fitted", "rms", "rms_first", "rel_rms",
                "rel_rms_first", "signal_rms"]
        typer.echo(summary[cols].to_string(index=False, float_format=lambda v: f"{v:.4g}"))
        typer.echo(f"wrote {', '.join(str(p) for p in files)}")


# drillctl reproduce, check-controller and league: their own modules of this package
app.command(name="reproduce")(reproduce)
register_controller_commands(app)


def main() -> None:
    """Run one command; the ``drillctl`` executable is :func:`drillctl.cli.main`, which routes
    Ctrl-C through :mod:`drillctl.run.interrupts` and sets one BLAS thread before it imports this
    module.

    When the command is done, every result file is complete, closed and renamed: the process
    then ignores Ctrl-C, so that a late one cannot turn a finished command into a signal death.

    What the command prints goes through :class:`.output.SafeStream`: the terminal control
    characters of user text are shown escaped (``\\x1b``, ``\\r``), never executed."""
    import os
    import signal

    # user text (names, descriptions, file names, keys echoed from YAML) is shown, never executed
    sys.stdout, sys.stderr = SafeStream(sys.stdout), SafeStream(sys.stderr)
    code: int | str | None = 0
    try:
        app()
    except SystemExit as err:
        code = err.code
        if code == EXIT_INTERRUPTED and isinstance(getattr(err.__context__, "__cause__", None), KeyboardInterrupt):
            # a Ctrl-C no command caught (while typer parses the command line, or in a command
            # without its own handler): typer exits 130 silently; say what happened
            print("interrupted", file=sys.stderr)
    except BaseException:
        if not interrupts.requested():
            raise
        # a Ctrl-C that surfaced as another exception (in an import, a KeyboardInterrupt inside a
        # class body's __set_name__ becomes a RuntimeError): an interruption all the same
        print("\ninterrupted", file=sys.stderr)
        code = EXIT_INTERRUPTED
    signal.signal(signal.SIGINT, signal.SIG_IGN)     # done: a late Ctrl-C changes nothing now
    if isinstance(code, str):
        print(code, file=sys.stderr)
        code = 1
    try:
        sys.stdout.flush()
    except OSError:                     # a closed pipe (`drillctl ... | head`): nothing more to say
        os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())
    leave(code or 0)

