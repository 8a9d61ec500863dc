"""Each claim of the table judged on the vouched studies, and compared with the expected
values committed in ``results/reference/`` (what CI holds the code to)."""
from __future__ import annotations

import json
import math
from dataclasses import dataclass, field
from pathlib import Path

from ..io.atomic import write_text_atomic
from .criteria import render, verdict
from .evidence_runs import evidence
from .execute import StudyState
from .table import ClaimEntry, Table

__all__ = ["ClaimResult", "judge", "reference_path", "compare_reference", "write_reference"]


@dataclass
class ClaimResult:
    """A row of the report: the claim, the numbers measured for it, the cells."""

    claim: ClaimEntry
    section: str
    measured: str
    deviation: str
    verdict: str
    values: dict[str, float] = field(default_factory=dict)


def _deviation(claim: ClaimEntry, values: dict[str, float]) -> tuple[str, list[float]]:
    devs = [values[k] / p - 1 if p else math.nan for k, p in claim.paper_values.items()]
    return " / ".join("n/a" if not math.isfinite(d) else f"{100 * d:+.1f} %" for d in devs), devs


def _unmeasured(claim: ClaimEntry, states: dict[str, StudyState]) -> tuple[str, str] | None:
    for sid in claim.studies:
        st = states.get(sid)
        if st is None:
            return "not run (not selected by --study)", "not run"
        if not st.available:
            return f"study not available yet ({st.entry.file} does not exist)", "not available"
        if st.refused:
            return f"refused ({sid}/): {st.refused}", "refused"
        if st.data is None:
            return f"no results in {st.folder}", "not run"
    if claim.note:
        return claim.note, "not measured"
    if evidence(claim.evidence) is None:
        return f"not measured yet: no evidence function {claim.evidence!r} (drillctl/paper/evidence_runs.py)", \
            "not measured"
    return None


def judge(claim: ClaimEntry, table: Table, states: dict[str, StudyState]) -> ClaimResult:
    section = table.studies[claim.studies[0]].section if claim.studies else claim.id.split()[0]
    gone = _unmeasured(claim, states)
    if gone:
        return ClaimResult(claim, section, gone[0], "", gone[1])
    try:
        values = evidence(claim.evidence)({s: states[s].data for s in claim.studies}, claim.params)
        measured = render(claim.measured, values)
    except Exception as err:        # a claim the results cannot measure is a row, not a crash
        return ClaimResult(claim, section, f"cannot measure: {type(err).__name__}: {err}", "", "error")
    dev, devs = _deviation(claim, values)
    if claim.holds:
        v = verdict(claim.holds.yes, claim.holds.partly, values)
    elif devs:
        v = "agrees" if all(abs(d) <= table.defaults.agree for d in devs) else "differs"
    else:
        v = ""
    keep = {k: float(values[k]) for k in claim.names() if k in values}
    return ClaimResult(claim, section, measured, dev, v, keep)


def reference_path(root: Path, quick: bool) -> Path:
    return Path(root) / f"reproduce{'-quick' if quick else ''}.json"


def _as_json(x: float):
    return x if math.isfinite(x) else repr(x)


def write_reference(path: Path, results: list[ClaimResult]) -> None:
    """The expected verdicts and numbers, one claim per block, sorted (a readable diff)."""
    data = {r.claim.id: {"verdict": r.verdict, "values": {k: _as_json(v) for k, v in sorted(r.values.items())}}
            for r in results}
    path.parent.mkdir(parents=True, exist_ok=True)
    write_text_atomic(path, json.dumps(data, indent=1, sort_keys=True, ensure_ascii=False) + "\n")


def _close(a: float, b: float, tol: float) -> bool:
    if math.isnan(a) or math.isnan(b):
        return math.isnan(a) and math.isnan(b)
    if math.isinf(a) or math.isinf(b):
        return a == b
    return abs(a - b) <= tol * max(abs(a), abs(b)) + 1e-9


def compare_reference(path: Path, results: list[ClaimResult], table: Table) -> list[str]:
    """One line per claim whose verdict changed or whose number drifted beyond its tolerance
    from the expected values in ``path`` (claims not run by this call are not compared)."""
    try:
        ref = json.loads(Path(path).read_text())
    except FileNotFoundError:
        return [f"no expected values at {path} (write them: drillctl reproduce"
                f"{' --quick' if 'quick' in Path(path).name else ''} --update-reference)"]
    except (OSError, ValueError) as err:        # a folder, bytes that are not JSON: damaged
        return [f"{path}: cannot be read as JSON ({err}): damaged (--update-reference writes it anew)"]
    if not isinstance(ref, dict):
        return [f"{path}: not a JSON object of claims: damaged (--update-reference writes it anew)"]
    out = []
    for r in results:
        if r.verdict == "not run":
            continue
        cid = r.claim.id
        if cid not in ref:
            out.append(f"claim {cid!r}: not in {path}")
            continue
        entry = ref[cid]
        if not isinstance(entry, dict) or not isinstance(entry.get("values"), dict):
            out.append(f"claim {cid!r}: its entry in {path} is not {{verdict, values}}: damaged")
            continue
        if entry.get("verdict") != r.verdict:
            was = entry.get("verdict") or "(a number)"
            out.append(f"claim {cid!r}: verdict {was!s} -> {r.verdict or '(a number)'} ({r.measured})")
        tol = r.claim.tol or table.defaults.tol
        for k, v in r.values.items():
            try:
                want = float(entry["values"].get(k, "nan"))
            except (TypeError, ValueError):
                out.append(f"claim {cid!r}: {k} in {path} is {entry['values'][k]!r}, not a number: damaged")
                continue
            if not _close(v, want, tol):
                rel = abs(v - want) / abs(want) if want else math.inf
                out.append(f"claim {cid!r}: {k} = {v:.10g}, expected {want:.10g} (drift {100 * rel:.3g} %, "
                           f"tolerance {100 * tol:.3g} %)")
    return out
