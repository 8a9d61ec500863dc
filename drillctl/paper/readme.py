"""The README's paper-versus-measured tables (``drillctl report --readme``): the claims of
``scenarios/paper/claims.yaml`` judged as ``drillctl reproduce`` judges them (:func:`.claims.judge`:
the same evidence, criteria and verdicts as REPORT.md), on the folders ``make paper`` writes
(``results/<study>/``, the scenario studies) and ``make sweeps`` writes (``results/sweeps/<study>/``),
each vouched for as reproduce vouches for its own (:func:`.execute.look_study`: the shipped file,
no ``--set``, the current code)."""
from __future__ import annotations

from pathlib import Path

from .claims import judge
from .execute import StudyState, file_kind, look_study
from .markdown import Row, block_rows, render_markdown, row_key
from .table import StudyEntry, Table

__all__ = ["BEGIN", "END", "SWEEP_BEGIN", "SWEEP_END", "load_states", "is_run", "table_rows", "unvouched",
           "study_label", "markdown", "damaged_note"]

BEGIN, END = "<!-- paper-table:begin -->", "<!-- paper-table:end -->"
SWEEP_BEGIN, SWEEP_END = "<!-- sweep-table:begin -->", "<!-- sweep-table:end -->"


def _shipped(entry: StudyEntry, scenarios: Path) -> StudyEntry:
    """``entry`` with its file under ``scenarios`` in place of ``scenarios/`` (``--scenarios``)."""
    parts = Path(entry.file).parts
    if not parts or parts[0] != "scenarios":
        return entry
    return entry.model_copy(update={"file": str(Path(scenarios, *parts[1:]))})


def is_run(entry: StudyEntry) -> bool:
    """A scenario study (a ``drillctl run`` folder of ``make paper``), not a sweep or AR study."""
    return Path(entry.file).is_file() and file_kind(entry.file) == "scenario"


def load_states(table: Table, results: Path, sweeps: Path, scenarios: Path = Path("scenarios")
                ) -> dict[str, StudyState]:
    """Every study of ``table`` as its folder holds it — ``results/<id>/`` for a scenario study,
    ``sweeps/<id>/`` for the others — loaded when vouched for; nothing is run."""
    states = {}
    for sid, entry in table.studies.items():
        entry = _shipped(entry, scenarios)
        states[sid] = look_study(sid, entry, Path(results if is_run(entry) else sweeps) / sid)
    return states


def study_label(table: Table, sid: str, run: bool) -> str:
    """The first column: the section, and for a sweep the figures it draws ("4.6 (Fig 18a)",
    "4.5 (Figs 16–17)"); docs/studies.md sorts the rows by its first word."""
    section = table.studies[sid].section
    figs = [f.fig for f in table.figures if f.studies == [sid]]
    if run or not figs:
        return section
    return f"{section} (Fig {figs[0]})" if len(figs) == 1 else f"{section} (Figs {figs[0]}–{figs[-1]})"


def table_rows(table: Table, states: dict[str, StudyState], runs: bool, kept: str = "") -> list[Row | str]:
    """One row per claim of the scenario studies (``runs``) or of the sweeps whose studies all
    have vouched results, in the table's order: the quantity with its criterion, the paper's
    value, the measured cell, and the verdict of a claim with a criterion (empty for a number
    of the paper, unless it could not be measured). A claim without vouched results keeps its row
    of ``kept`` (the block already in the README), as a line left as it is, where it has one: a
    README's block changes only in the rows of the studies that have new results."""
    run = {sid: is_run(st.entry) for sid, st in states.items()}
    old = block_rows(kept)
    rows: list[Row | str] = []
    for c in table.claims:
        if not c.studies or all(run[s] for s in c.studies) != runs:
            continue
        label = study_label(table, c.studies[0], runs)
        if any(states[s].data is None for s in c.studies):
            line = old.get(row_key(Row(label, c.quantity, "", "", "")))
            if line is not None:
                rows.append(line)
            continue
        r = judge(c, table, states)
        holds = r.verdict if c.holds or r.verdict == "error" else ""
        rows.append(Row(label, c.quantity, c.paper, r.measured, holds))
    return rows


def damaged_note(states: dict[str, StudyState]) -> str:
    """Why a report refuses the studies whose files were changed after drillctl wrote them
    (:attr:`.execute.StudyState.damaged`), naming their folders; "" when there is none."""
    damaged = [st for st in states.values() if st.damaged]
    if not damaged:
        return ""
    return (f"refused {len(damaged)} result folder{'s' * (len(damaged) > 1)} whose files were changed after "
            f"drillctl wrote them ({', '.join(str(st.folder) for st in damaged)}); their rows are not "
            "judged; rerun them (make paper, drillctl sweep, or drillctl reproduce) to compute them again")


def unvouched(states: dict[str, StudyState], runs: bool) -> dict[str, str]:
    """The scenario studies (``runs``) or the other studies without vouched results, with why."""
    return {sid: st.status for sid, st in states.items() if is_run(st.entry) == runs and st.data is None}


def markdown(table: Table, states: dict[str, StudyState], runs: bool, kept: str = "") -> str | None:
    """The table of :func:`table_rows` (None when no study has vouched results, whatever ``kept``
    holds); the sweep table ends with a note naming the studies that have neither vouched results
    nor a row kept from ``kept``."""
    rows = table_rows(table, states, runs, kept)
    if not any(isinstance(r, Row) for r in rows):
        return None
    old = block_rows(kept)
    covered = {s for c in table.claims if c.studies for s in c.studies
               if any(states[x].data is None for x in c.studies)
               and row_key(Row(study_label(table, c.studies[0], runs), c.quantity, "", "", "")) in old}
    absent = [sid for sid in unvouched(states, runs) if sid not in covered]
    note = f"\nNo results yet for {', '.join(absent)} (`make sweeps`).\n" if absent and not runs else ""
    return render_markdown(rows) + note
