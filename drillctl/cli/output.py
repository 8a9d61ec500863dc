"""What the CLI prints: every line through :class:`SafeStream`, which escapes the terminal control
characters of user text (a scenario's description, a controller's name, a file name, a key of a
YAML file echoed in an error; :func:`drillctl.text.terminal_safe`), so that an ESC sequence or a
carriage return in them is shown, not executed by the terminal; and what a sweep prints: its plan
(points, done, to run, the points computed again because their files changed) and its result
(exit 1 when a point failed)."""
from __future__ import annotations

from pathlib import Path
from typing import TextIO

import typer

from ..text import terminal_safe
from .exits import EXIT_FAILED

__all__ = ["terminal_safe", "SafeStream", "print_plan", "print_result", "print_failures"]


class SafeStream:
    """A text stream (``sys.stdout``, ``sys.stderr``) that writes :func:`terminal_safe` of what it
    is given; everything else (``isatty``, ``fileno``, ``flush``, ``buffer``) is the stream's.
    A carriage return that *starts* a write passes: the progress bar redraws its line so, and
    at the start of a line it moves nothing."""

    def __init__(self, stream: TextIO):
        self._stream = stream

    def write(self, s: str) -> int:
        if not isinstance(s, str):             # as the stream itself answers bytes
            return self._stream.write(s)
        head = "\r" if s.startswith("\r") else ""
        self._stream.write(head + terminal_safe(s[len(head):]))
        return len(s)

    def writelines(self, lines) -> None:
        for line in lines:
            self.write(line)

    def __getattr__(self, name: str):
        return getattr(self._stream, name)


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


def print_any_plan(plan, out_dir: Path, count: bool, retry_failed: bool) -> None:
    """:func:`print_plan` of a grid sweep, :func:`print_stream_plan` of a summary-only one."""
    from ..sweep.stream import StreamPlan

    if isinstance(plan, StreamPlan):
        print_stream_plan(plan, out_dir, count, retry_failed)
    else:
        print_plan(plan, plan.to_run(retry_failed), out_dir)


def print_stream_plan(plan, out_dir: Path, count: bool, retry_failed: bool) -> None:
    """What a summary-only sweep will do; with ``count`` (--dry-run) what the store holds is
    counted and the box's corners and points drawn inside it are validated, without making every
    point (:func:`drillctl.sweep.stream.count_stream` says what is exact)."""
    spec = plan.study.sweep
    parts = [f"{a.name} ({len(a.points())})" for a in spec.grid]
    parts += ["zip(" + ", ".join(a.name for a in z.axes) + f") ({len(z.axes[0].points())})" for z in spec.zip]
    if spec.sample is not None:
        parts.append(f"{spec.sample.method} sample of {', '.join(p.name for p in spec.sample.parameters)} "
                     f"({spec.sample.n})")
    typer.echo(f"{plan.study.name}: {plan.n_points} points [{' x '.join(parts)}], controllers "
               f"{', '.join(plan.controllers)}, base {plan.study.base_path}; summary only "
               f"(journal.jsonl, summary.parquet)")
    for why in list(plan.damaged.values())[:5]:       # rows that do not match their sha256
        typer.echo(f"  to run again: {why}", err=True)
    if len(plan.damaged) > 5:
        typer.echo(f"  ... and {len(plan.damaged) - 5} more points to run again", err=True)
    if not count:
        typer.echo(f"  in the store already: {len(plan.recorded)} points (those of this file's points computed by "
                   f"this code are skipped)  -> {out_dir}")
        return
    from ..sweep.stream import checked_text, count_stream

    c = count_stream(plan, retry_failed)
    verified = (f"; {c.verified} of them made again from this file: "
                + (f"{c.foreign} are not its points, so each was checked" if c.foreign else "all are its points")
                if c.verified else "")
    typer.echo(f"  done: {c.done} ({c.done_failed} failed){verified}; to run: {c.to_run}  -> {out_dir}")
    typer.echo(f"  checked (a dry run does not make every point): {checked_text(c)}; invalid: {c.invalid} of "
               f"those; each point is validated again before it runs (an invalid one is recorded, not run)")
    for why in c.first_invalid:
        typer.echo(f"  invalid: {why}", err=True)


def print_failures(summary, value_names) -> None:
    """The first ten points that did not finish ok, on stderr."""
    bad = summary[summary["status"] != "ok"].drop_duplicates("point_id")
    for _, row in bad.head(10).iterrows():
        vals = ", ".join(f"{n}={row[n]}" for n in value_names)
        typer.echo(f"point {row['point']} ({vals}): {row['status']}: {str(row['message'])[:200]}", err=True)
    if len(bad) > 10:
        typer.echo(f"... and {len(bad) - 10} more (see the summary)", err=True)
