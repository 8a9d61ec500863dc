"""``drillctl reproduce``: every study of the table into ``<out>/<study>/``, the figures the
report draws into ``<out>/figures/``, the claims judged, compared with the expected values of
``results/reference/``, and ``<out>/REPORT.md`` + ``<out>/REPORT.html``."""
from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path
from typing import Callable

from ..errors import InputError
from .claims import ClaimResult, compare_reference, judge, reference_path, write_reference
from .execute import StudyState, run_study
from .report import FigureRow, write_reports
from .table import CLAIMS_FILE, Table, load_table

__all__ = ["Outcome", "reproduce", "default_out", "REFERENCE_DIR"]

REFERENCE_DIR = Path("results/reference")


def default_out(quick: bool) -> Path:
    """results/reproduction (results/reproduction-quick with --quick: other grids, other folders)."""
    return Path("results") / ("reproduction-quick" if quick else "reproduction")


@dataclass
class Outcome:
    """What reproduce made: the studies, the claims' rows, the figures, the differences from
    the expected values, the report files."""

    states: dict[str, StudyState]
    results: list[ClaimResult]
    figures: list[FigureRow]
    drift: list[str]
    reference: Path
    files: list[Path] = field(default_factory=list)

    @property
    def refused(self) -> list[StudyState]:
        return [s for s in self.states.values() if s.refused]


def _figures(table: Table, states: dict[str, StudyState], out: Path) -> list[FigureRow]:
    """Each figure's file (relative to ``out``), drawing the ``make:`` ones into out/figures/
    (rebuilt whole: one complete set, swapped in)."""
    from ..io.folder import RunFolder
    from .derived import draw

    rows: list[FigureRow] = []
    todo = []
    for f in table.figures:
        bad = [states[s] for s in f.studies if s not in states or states[s].data is None]
        if bad:
            s = bad[0]
            rows.append(FigureRow(f, "", f"no figure: {s.id}: {s.status}" if s.id in states else f"{s.id}: not run"))
        elif f.make:
            rows.append(FigureRow(f, f"figures/fig{f.fig.zfill(2)}.png"))
            todo.append(f)
        else:
            path = out / f.studies[0] / f.file
            rows.append(FigureRow(f, f"{f.studies[0]}/{f.file}" if path.is_file() else "",
                                  "" if path.is_file() else f"no figure: {path} was not written"))
    if todo:
        folder = RunFolder(out / "figures", force=True)
        with folder as staging:
            for f in todo:
                draw(f, [states[s].data for s in f.studies], staging)
            folder.commit()
    return rows


def reproduce(out: Path | None = None, *, quick: bool = False, jobs: int | None = None, engine: str = "local",
              force: bool = False, only: list[str] | None = None, update_reference: bool = False,
              table_path: Path = CLAIMS_FILE, reference_dir: Path = REFERENCE_DIR,
              echo: Callable[[str], None] = lambda s: None) -> Outcome:
    """Run (or reuse) every study, or those in ``only`` (the others are only looked at), then
    judge the claims and write the reports. ``update_reference`` writes the expected values
    instead of comparing with them (all studies only). InputError for bad input."""
    from ..io.folder import FolderLock, check_writable_folder

    table = load_table(table_path)
    unknown = sorted(set(only or []) - set(table.studies))
    if unknown:
        raise InputError(f"--study {', '.join(unknown)}: not a study of {table_path} "
                         f"({', '.join(table.studies)})")
    if update_reference and only:
        raise InputError("--update-reference writes the expected values of every study: drop --study")
    out = Path(out or default_out(quick))             # as given (relative paths stay relative)
    check_writable_folder(out)
    out.mkdir(parents=True, exist_ok=True)
    lock = FolderLock.of(out)
    lock.acquire()                          # one reproduce writes a folder at a time
    try:
        states = {}
        for sid, entry in table.studies.items():
            states[sid] = run_study(sid, entry, out, run=only is None or sid in only, quick=quick,
                                    jobs=jobs, engine=engine, force=force, echo=echo)
            echo(states[sid].log_line)
        figures = _figures(table, states, out)
        results = [judge(c, table, states) for c in table.claims]
        ref = reference_path(reference_dir, quick)
        if update_reference:
            write_reference(ref, results)
            drift: list[str] = []
        else:
            drift = compare_reference(ref, results, table)
        outcome = Outcome(states, results, figures, drift, ref)
        outcome.files = write_reports(out, quick, list(states.values()), results, figures, str(ref), drift,
                                      table.defaults.agree)
    finally:
        lock.release()
    return outcome
