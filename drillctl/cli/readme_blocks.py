"""The README's generated blocks as ``drillctl report`` writes them: the runs' and the sweeps'
claims tables, the choices table and the atlas headline, each between its markers and only from
vouched results (:mod:`drillctl.paper.markdown` edits a block, :mod:`drillctl.paper.readme`
renders it)."""
from __future__ import annotations

from pathlib import Path
from typing import Optional

import typer

from ..errors import InputError
from ..io.atomic import write_text_atomic
from .exits import EXIT_BAD_INPUT

__all__ = ["update", "update_block", "atlas_block", "sweep_report"]


def update(readme: Path, claims, states, runs: bool, begin: str, end: str, what: str) -> None:
    """The README's block of the runs' (``runs``) or the sweeps' claims: the rows of the studies
    with vouched results judged anew, the others' rows kept as the block has them."""
    from ..paper.markdown import read_block
    from ..paper.readme import markdown

    table = markdown(claims, states, runs, kept=read_block(readme, begin, end))
    if table is not None:
        update_block(readme, table, begin, end, what)


def update_block(readme: Path, table: str, begin: str, end: str, what: str) -> None:
    from ..paper.markdown import update_block

    try:
        changed = update_block(readme, table, begin, end)
    except (ValueError, InputError) as err:
        typer.echo(str(err), err=True)
        raise typer.Exit(EXIT_BAD_INPUT) from None
    typer.echo(f"{readme}: {what}{'updated' if changed else 'already up to date'}")


def atlas_block(readme: Path, sweeps: Path, scenarios: Path) -> bool:
    """The README's atlas block: the headline of the shipped atlas's run, when it is vouched for
    (the shipped file, every point, the current code); else the block is kept, and why is said.
    Whether it was written."""
    from ..sweep.atlas import ATLAS_BEGIN, ATLAS_END, vouched_headline

    if ATLAS_BEGIN not in readme.read_text():
        return False
    text, why = vouched_headline(sweeps / "atlas", scenarios / "sweeps" / "atlas.yaml")
    if text is None:
        typer.echo(f"{sweeps / 'atlas'}: not used for the atlas block: {why}", err=True)
        return False
    update_block(readme, text + "\n", ATLAS_BEGIN, ATLAS_END, "atlas ")
    return True


def sweep_report(claims, states, sweeps: Path, readme: Optional[Path], nothing_else: bool) -> None:
    """The claims table of Sections 4.2 and 4.5-4.7 (``drillctl report``)."""
    from ..paper.readme import SWEEP_BEGIN, SWEEP_END, markdown, unvouched

    for sid, why in unvouched(states, runs=False).items():
        typer.echo(f"{sweeps / sid}: not used for the sweep table: {why} (make sweeps)", err=True)
    table = markdown(claims, states, runs=False)
    if table is None:
        typer.echo(f"sweep table skipped: no vouched sweep results under {sweeps}/ (make sweeps)", err=True)
        if nothing_else:
            raise typer.Exit(EXIT_BAD_INPUT)
        return
    write_text_atomic(sweeps / "claims_table.md", table)
    typer.echo(table)
    if readme is not None:
        update(readme, claims, states, False, SWEEP_BEGIN, SWEEP_END, "sweep table ")
