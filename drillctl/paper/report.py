"""REPORT.md and a self-contained REPORT.html (figures inline): the studies and what was made
of each, one row per number and claim (paper, measured, deviation, verdict), the comparison
with the expected values, then every figure beside the paper's caption. Nothing in them
depends on when they were made (the time lives in each run.json), so the same results give
the same bytes."""
from __future__ import annotations

import base64
import html
from pathlib import Path

from ..io.atomic import write_text_atomic
from .claims import ClaimResult
from .execute import StudyState
from .markdown import _cell
from .table import FigureEntry

__all__ = ["FigureRow", "write_reports"]


class FigureRow:
    """A figure of the paper and the file that shows it here ("" with ``why`` when none)."""

    def __init__(self, fig: FigureEntry, path: str, why: str = ""):
        self.fig, self.path, self.why = fig, path, why


def _title(quick: bool) -> str:
    return ("Reproduction of Wasilewski et al. (2019), Section 4" + (" — quick (coarse grids)" if quick else ""))


def _lead(quick: bool, reference: str, drift: list[str]) -> list[str]:
    out = ["Written by `drillctl reproduce" + (" --quick" if quick else "") + "` from the studies of "
           "`scenarios/paper/claims.yaml`; only results whose run.json / sweep.json say they are the "
           "shipped file, with no `--set`, made by the current code are read (anything else is refused, "
           "with the reason)."]
    if quick:
        out.append("`--quick` runs the sweeps on the coarser grids of `quick:` in claims.yaml: its numbers "
                   "are held against `results/reference/reproduce-quick.json`, not against the full study.")
    out.append(f"Expected values: `{reference}` — " + ("every verdict and number as expected." if not drift else
               f"{len(drift)} difference(s), listed at the end of the table."))
    return out


def _study_rows(states: list[StudyState]) -> list[list[str]]:
    return [[s.id, s.entry.section, f"`{s.entry.file}`", f"`{s.id}/`",
             s.status + (f"; failed runs: {s.failed}" if s.failed else "")]
            for s in states]


def _claim_rows(results: list[ClaimResult]) -> list[list[str]]:
    return [[r.section, r.claim.id, r.claim.quantity, r.claim.paper, r.measured, r.deviation, r.verdict]
            for r in results]


def _md_table(head: list[str], rows: list[list[str]]) -> list[str]:
    out = ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    return out + ["| " + " | ".join(_cell(c) for c in row) + " |" for row in rows]


_STUDY_HEAD = ["study", "section", "file", "folder", "results"]
_CLAIM_HEAD = ["section", "claim", "quantity", "paper", "measured", "deviation", "verdict"]


def _markdown(quick, states, results, figures, reference, drift, agree) -> str:
    out = [f"# {_title(quick)}", "", *_lead(quick, reference, drift), "", "## Studies", ""]
    out += _md_table(_STUDY_HEAD, _study_rows(states))
    out += ["", "## Numbers and claims", "",
            "Deviation: measured / paper − 1 for each number the paper gives. Verdict: yes / partly / no "
            f"for a claim (its criterion is in the quantity); agrees / differs for a number (within {agree:.0%}).", ""]
    out += _md_table(_CLAIM_HEAD, _claim_rows(results))
    if drift:
        out += ["", "### Differences from the expected values", ""] + [f"- {_cell(d)}" for d in drift]
    out += ["", "## Figures", ""]
    for f in figures:
        out += [f"### Fig {f.fig.fig}", ""]
        out += [f"![Fig {f.fig.fig}]({f.path})" if f.path else f"*{f.why}*", "",
                f"> Paper, Fig. {f.fig.fig}: {f.fig.caption}", ""]
    return "\n".join(out).rstrip() + "\n"


def _html_table(head: list[str], rows: list[list[str]]) -> str:
    h = "".join(f"<th>{html.escape(c)}</th>" for c in head)
    body = "".join("<tr>" + "".join(f"<td>{html.escape(c)}</td>" for c in r) + "</tr>\n" for r in rows)
    return f"<table>\n<tr>{h}</tr>\n{body}</table>\n"


_CSS = ("body{font-family:sans-serif;max-width:1100px;margin:2em auto;line-height:1.4}"
        "table{border-collapse:collapse;font-size:13px}td,th{border:1px solid #ccc;padding:3px 6px;"
        "vertical-align:top;text-align:left}figure{margin:1.5em 0}img{max-width:100%}"
        "figcaption{font-size:13px;color:#333}")


def _html(out_dir: Path, quick, states, results, figures, reference, drift) -> str:
    parts = [f"<!DOCTYPE html>\n<html><head><meta charset=\"utf-8\"><title>{html.escape(_title(quick))}</title>"
             f"<style>{_CSS}</style></head><body>\n<h1>{html.escape(_title(quick))}</h1>\n"]
    parts += [f"<p>{html.escape(p)}</p>\n" for p in _lead(quick, reference, drift)]
    parts += ["<h2>Studies</h2>\n", _html_table(_STUDY_HEAD, _study_rows(states)),
              "<h2>Numbers and claims</h2>\n", _html_table(_CLAIM_HEAD, _claim_rows(results))]
    if drift:
        parts += ["<h3>Differences from the expected values</h3>\n<ul>"] + \
                 [f"<li>{html.escape(d)}</li>" for d in drift] + ["</ul>\n"]
    parts.append("<h2>Figures</h2>\n")
    for f in figures:
        if f.path:
            data = base64.b64encode((out_dir / f.path).read_bytes()).decode()
            img = f"<img alt=\"Fig {html.escape(f.fig.fig)}\" src=\"data:image/png;base64,{data}\">"
        else:
            img = f"<p><em>{html.escape(f.why)}</em></p>"
        parts.append(f"<figure><h3>Fig {html.escape(f.fig.fig)}</h3>{img}<figcaption>Paper, Fig. "
                     f"{html.escape(f.fig.fig)}: {html.escape(f.fig.caption)}</figcaption></figure>\n")
    parts.append("</body></html>\n")
    return "".join(parts)


def write_reports(out_dir: Path, quick: bool, states: list[StudyState], results: list[ClaimResult],
                  figures: list[FigureRow], reference: str, drift: list[str], agree: float) -> list[Path]:
    """Write ``out_dir/REPORT.md`` and ``out_dir/REPORT.html`` (atomically); their paths."""
    md, page = Path(out_dir) / "REPORT.md", Path(out_dir) / "REPORT.html"
    write_text_atomic(md, _markdown(quick, states, results, figures, reference, drift, agree))
    write_text_atomic(page, _html(Path(out_dir), quick, states, results, figures, reference, drift))
    return [md, page]
