"""What the CLI prints of a sweep: its plan (points, done, to run, and the points computed again
because their files changed) and its result (exit 1 when a point failed)."""
from __future__ import annotations

from pathlib import Path

import typer

from .exits import EXIT_FAILED

__all__ = ["print_plan", "print_result", "print_failures"]


def print_result(result, quiet: bool) -> None:
    """What a sweep did; exit 1 when a point failed."""
    n_bad = result.n_failed_points
    if not quiet:
        typer.echo(f"ran {len(result.ran)} points, skipped {len(result.skipped)} finished, "
                   f"{n_bad} failed; wrote {', '.join(str(p) for p in result.files)}")
    if n_bad:
        print_failures(result.summary, result.plan.value_names)
        raise typer.Exit(EXIT_FAILED)


def print_plan(plan, todo: list, out_dir: Path) -> None:
    """What a sweep will do: its points and axes, what is done, what will run."""
    spec = plan.study.sweep
    axes = " x ".join(f"{a.name} ({len(a.points())})" for a in spec.grid)
    zips = " x ".join("zip(" + ", ".join(a.name for a in z.axes) + f") ({len(z.axes[0].points())})"
                      for z in spec.zip)
    derived = ", ".join(d.name for d in spec.derived)
    typer.echo(f"{plan.study.name}: {len(plan.points)} points [{' x '.join(s for s in (axes, zips) if s)}"
               f"{'; derived ' + derived if derived else ''}], controllers {', '.join(plan.controllers)}, "
               f"base {plan.study.base_path}")
    typer.echo(f"  done: {len(plan.done)} ({len(plan.done_failed)} failed), invalid: {len(plan.invalid)}, "
               f"to run: {len(todo)}  -> {out_dir}")
    for why in list(plan.damaged.values())[:5]:       # computed again, with the reason
        typer.echo(f"  to run again: {why}", err=True)
    if len(plan.damaged) > 5:
        typer.echo(f"  ... and {len(plan.damaged) - 5} more points to run again", err=True)


def print_failures(summary, value_names) -> None:
    """The first ten points that did not finish ok, on stderr."""
    bad = summary[summary["status"] != "ok"].drop_duplicates("point_id")
    for _, row in bad.head(10).iterrows():
        vals = ", ".join(f"{n}={row[n]}" for n in value_names)
        typer.echo(f"point {row['point']} ({vals}): {row['status']}: {str(row['message'])[:200]}", err=True)
    if len(bad) > 10:
        typer.echo(f"... and {len(bad) - 10} more (see summary.csv)", err=True)
