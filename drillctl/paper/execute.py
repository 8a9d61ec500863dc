"""Run each study of the table into ``<out>/<study id>/`` and load what the report may use.

The folders follow drillctl's rules: a scenario study is a ``drillctl run`` folder (one
complete run, swapped in when done), a sweep a resumable ``drillctl sweep`` folder, an AR
study a run folder too. What a folder holds is *vouched for* (:func:`vouch_run`,
:func:`vouch_sweep`) before it is used: the shipped file, no ``--set``, the current code.

- a vouched folder is reused as it is; only while its files are those it recorded the sha256 of
  (a run in run.json, a sweep point in point.json): one edited or damaged since is computed again;
- a run of the shipped scenario without ``--set`` made by other code is stale: it is run again
  (as a sweep recomputes its stale points);
- anything else (a changed scenario, ``--set``, another file) is left alone and refused, with
  the reason, unless ``force`` replaces it.
"""
from __future__ import annotations

import dataclasses
import json
import os
import time
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Callable

from ..errors import InputError
from ..io.atomic import read_json_object
from ..io.digest import run_damage
from ..io.provenance import code_fingerprint, sha256_text
from ..scenario import read_yaml
from .table import StudyEntry

__all__ = ["StudyState", "run_study", "look_study", "vouch_run", "vouch_sweep", "quick_study", "file_kind",
           "DAMAGED"]

#: how a reason starts when a result's files are not those it recorded the sha256 of (edited or
#: damaged since drillctl wrote them): report refuses it (exit 2), reproduce computes it again
DAMAGED = "damaged: "


@dataclass
class StudyState:
    """A study after reproduce looked at it: ``data`` is set only when vouched for
    (:class:`.evidence.RunData`, or the summary DataFrame of a sweep or AR study)."""

    id: str
    entry: StudyEntry
    folder: Path
    available: bool = True
    data: Any = None
    refused: str = ""
    failed: str = ""
    #: what this reproduce computed ("" when it ran nothing: reused, or only looked at): the
    #: number of sweep points, "" for the one run of a scenario or AR study; and the wall time [s]
    ran: str | None = None
    seconds: float = 0.0

    @property
    def damaged(self) -> bool:
        """Refused because a file was changed after drillctl wrote it (:data:`DAMAGED`)."""
        return self.refused.startswith(DAMAGED)

    @property
    def status(self) -> str:
        if not self.available:
            return f"study not available yet ({self.entry.file} does not exist)"
        if self.refused:
            return f"refused: {self.refused}"
        return "no results" if self.data is None else "vouched: the shipped file, no --set, the current code"

    @property
    def log_line(self) -> str:
        """The line reproduce prints as the study finishes: ``study <id>: ran N points in T s``
        (a scenario or AR study: ``ran in T s``), ``reused (vouched)``, ``refused: why``, ..."""
        if not self.available or self.refused:
            what = self.status
        elif self.ran is not None:
            what = f"ran{' ' + self.ran if self.ran else ''} in {self.seconds:.1f} s"
        else:
            what = "reused (vouched)" if self.data is not None else "no results"
        return f"study {self.id}: {what}" + (f"; failed runs: {self.failed}" if self.failed else "")


def _meta(folder: Path) -> dict | None:
    return read_json_object(folder / "run.json")


def _norm(path: str | Path) -> str:
    return os.path.normpath(str(path))


def vouch_run(folder: Path, scenario_yaml: str, source: str | None = None) -> str:
    """Why the run in ``folder`` cannot stand for the shipped scenario resolving to
    ``scenario_yaml`` ("" if it can): run.json must exist, record no --set, hash the same
    resolved scenario, have run every controller of a scenario (no -c), come from the current
    code (and, for a study run, from ``source``)."""
    meta = _meta(folder)
    if meta is None:
        return "no run.json (not a complete run of drillctl)"
    if overrides := meta.get("overrides"):
        said = " ".join(map(str, overrides)) if isinstance(overrides, list) else repr(overrides)
        return f"run with --set {said}"
    if source is None and (left := _left_out(meta, scenario_yaml)):
        return left
    if meta.get("scenario_sha256") != sha256_text(scenario_yaml):
        return "its scenario differs from the shipped file as it is now"
    if source is not None and _norm(meta.get("source", "")) != _norm(source):
        return f"made from {meta.get('source')}, not {source}"
    if meta.get("code_fingerprint") != code_fingerprint():
        return f"made by other code (fingerprint {meta.get('code_fingerprint')}, now {code_fingerprint()})"
    damage = run_damage(folder, meta)
    return DAMAGED + damage if damage else ""


def _left_out(meta: dict, scenario_yaml: str) -> str:
    """"" when a scenario's run ran every one of its controllers (run.json's ``controllers``), else
    which ones it left out; "" when run.json does not say (another check judges that run)."""
    from ..scenario.yamlfile import load_yaml_text

    ran = meta.get("controllers")
    if not isinstance(ran, dict):
        return ""
    wanted = load_yaml_text(scenario_yaml).get("controllers") or []
    missing = [str(c.get("name")) for c in wanted if isinstance(c, dict) and c.get("name") not in ran]
    return f"run without {', '.join(missing)} (-c)" if missing else ""


def _stale_only(folder: Path, scenario_yaml: str, source: str | None = None) -> bool:
    """The folder is empty, or holds a run without --set that is this very scenario, or one of
    the same name made by other code (which may resolve the same file differently: a new
    schema default; for a study run, one made from the same ``source`` file by other code). The
    current code resolving it to another scenario means another file."""
    meta = _meta(folder)
    if meta is None:
        return not folder.exists()
    if meta.get("overrides") or (source is None and _left_out(meta, scenario_yaml)):
        return False
    same = meta.get("scenario_sha256") == sha256_text(scenario_yaml)
    other_code = meta.get("code_fingerprint") != code_fingerprint()
    if source is not None:
        return same or (other_code and _norm(meta.get("source", "")) == _norm(source))
    from ..scenario.yamlfile import load_yaml_text
    name = load_yaml_text(scenario_yaml).get("name")
    return same or (other_code and meta.get("scenario") == name)


def file_kind(path: str | Path) -> str:
    """"scenario", or the study kind of a file ``drillctl sweep`` runs."""
    from ..sweep.study import STUDY_KINDS

    data = read_yaml(path)
    kind = data.get("kind") if isinstance(data, dict) else None
    return kind if kind in STUDY_KINDS else "scenario"


def _run_data(folder: Path):
    from ..io.traces import load_traces
    from ..run.scenario import scenario_of
    from .evidence_runs import RunData

    scn = scenario_of(folder / "traces.h5")
    return RunData(traces=load_traces(folder / "traces.h5"), plant=scn.plant.build(), scenario=scn)


def _scenario_study(st: StudyState, force: bool) -> None:
    from ..run.scenario import run_scenario
    from ..scenario import load_scenario

    scn = load_scenario(st.entry.file)
    yaml_text = scn.to_yaml()
    why = vouch_run(st.folder, yaml_text)
    if why and (force or _stale_only(st.folder, yaml_text)):
        t0 = time.perf_counter()
        try:
            run_scenario(scn, st.folder, plots=True, progress=False, force=True)
        except InputError as err:
            st.refused = str(err)
            return
        st.ran, st.seconds = "", time.perf_counter() - t0
        why = vouch_run(st.folder, yaml_text)
    if why:
        st.refused = why + ("" if force else " (reproduce --force replaces it)")
        return
    st.data = _run_data(st.folder)
    bad = {k: v.status for k, v in st.data.traces.items() if v.status != "ok"}
    if bad:
        st.failed = ", ".join(f"{k}: {v}" for k, v in bad.items())


def quick_study(study, quick: dict[str, Any]):
    """``study`` made coarse for ``--quick``: a key naming one of its grid axes replaces that
    axis's values; any other key replaces that field of the study file (e.g. ``frequencies``
    of a spectrum study), validated as the file's own."""
    spec = study.spec
    axes = [a.name for a in getattr(spec, "grid", [])]
    fields = {k: v for k, v in quick.items() if k not in axes}
    unknown = sorted(set(fields) - set(type(spec).model_fields))
    if unknown:
        raise InputError(f"{study.source}: quick: {', '.join(unknown)} is neither a grid axis "
                         f"({', '.join(axes) or 'none'}) nor a field of a kind: {spec.kind} file")
    data = {**spec.model_dump(), **fields}
    if axes:
        data["grid"] = [{**a.model_dump(), "values": list(quick[a.name]), "range": None} if a.name in quick
                        else a.model_dump() for a in spec.grid]
        # a title that counts the shipped axis ("mean of 5 sensor seeds") says what --quick ran
        cut = ", ".join(f"{a.name} {len(quick[a.name])} of {a.count()} values" for a in spec.grid
                        if a.name in quick and len(quick[a.name]) != a.count())
        if cut and data.get("plots"):
            data["plots"] = [{**p, "title": f"{p['title']} [--quick: {cut}]"} if p.get("title") else p
                             for p in data["plots"]]
    try:
        new = type(spec).model_validate(data)
    except ValueError as err:
        raise InputError(f"{study.source}: quick: {err}") from None
    # the sweep that runs it: the spec itself, or what a study kind expands to (a spectrum's points)
    sweep = new if study.sweep is spec else new.to_sweep(study.base.Ts) if hasattr(new, "to_sweep") else None
    return dataclasses.replace(study, spec=new, sweep=sweep)


def _foreign_sweep(folder: Path, study) -> str:
    """Why the sweep in ``folder`` is another sweep than ``study`` ("" if none is there or it
    is this one): made from another file, or with --set or --sweep-set."""
    meta = read_json_object(folder / "sweep.json")
    if meta is None:
        return ""
    if _norm(meta.get("source", "")) != _norm(study.source):
        return f"swept from {meta.get('source')}, not {study.source}"
    if meta.get("fixed") != json.loads(json.dumps(study.fixed)):
        fixed = meta.get("fixed")
        extra = {k: v for k, v in fixed.items() if study.fixed.get(k) != v} if isinstance(fixed, dict) else {}
        return f"swept with --set {' '.join(f'{k}={v}' for k, v in extra.items()) or repr(fixed)}"
    if sweep_set := meta.get("sweep_set"):
        items = sweep_set.items() if isinstance(sweep_set, dict) else [("?", sweep_set)]
        return f"swept with --sweep-set {' '.join(f'{k}={v}' for k, v in items)}"
    return ""


def vouch_sweep(folder: Path, study) -> tuple[str, Any]:
    """(why the sweep folder cannot stand for ``study`` or "", its tidy summary built from the
    points the current code computed for the shipped file without --set)."""
    from ..sweep import collect_summary, plan_sweep

    meta = read_json_object(folder / "sweep.json")
    if meta is None:
        return "no sweep.json that can be read (not a drillctl sweep)", None
    foreign = _foreign_sweep(folder, study)
    if foreign:
        return foreign, None
    if meta.get("spec") != study.spec.model_dump(mode="json"):
        return "its sweep differs from the shipped file as it is now (or --quick was not the same)", None
    plan = plan_sweep(study, folder)
    if plan.damaged:
        more = f" (and {len(plan.damaged) - 1} more points)" if len(plan.damaged) > 1 else ""
        return DAMAGED + next(iter(plan.damaged.values())) + more, None
    missing = [p for p in plan.points if not p.error and p.point_id not in plan.done]
    if missing:
        return f"{len(missing)} of {len(plan.points)} points not computed by the current code", None
    return "", collect_summary(plan)


def _sweep_study(st: StudyState, quick: bool, jobs: int | None, engine: str, force: bool,
                 echo: Callable[[str], None]) -> None:
    from ..sweep import load_study, plan_sweep, run_sweep

    study = load_study(st.entry.file)
    if study.spec.kind == "ar_prediction":
        return _ar_study(st, study, force)
    if quick and st.entry.quick:
        study = quick_study(study, st.entry.quick)
    foreign = _foreign_sweep(st.folder, study)
    if foreign and not force:
        st.refused = foreign + " (reproduce --force replaces it)"
        return
    if foreign:                 # --force: the variant's sweep.json goes (its points' files are reused where they match)
        (st.folder / "sweep.json").unlink(missing_ok=True)
    why, _ = vouch_sweep(st.folder, study)
    if why:
        plan = plan_sweep(study, st.folder)
        todo = sum(1 for p in plan.points if not p.error and p.point_id not in plan.done)
        echo(f"study {st.id}: running {todo} of {len(plan.points)} points ({engine} engine)")
        t0 = time.perf_counter()
        res = run_sweep(plan, jobs=jobs, engine=engine, progress=False, plots=True)
        st.ran, st.seconds = f"{len(res.ran)} point{'s' * (len(res.ran) != 1)}", time.perf_counter() - t0
        if res.skipped:
            st.ran += f" ({len(res.skipped)} reused)"
        why, _ = vouch_sweep(st.folder, study)
    if why:
        st.refused = why
        return
    st.data = vouch_sweep(st.folder, study)[1]


def _ar_study(st: StudyState, study, force: bool) -> None:
    import pandas as pd

    from ..studies.ar_prediction import run_ar_prediction

    yaml_text = study.base.to_yaml()
    why = vouch_run(st.folder, yaml_text, str(study.source))
    if why and (force or _stale_only(st.folder, yaml_text, str(study.source))):
        t0 = time.perf_counter()
        run_ar_prediction(study, st.folder, plots=True)
        st.ran, st.seconds = "", time.perf_counter() - t0
        why = vouch_run(st.folder, yaml_text, str(study.source))
    if why:
        st.refused = why + ("" if force else " (reproduce --force replaces it)")
        return
    st.data = pd.read_csv(st.folder / "summary.csv", converters={"status": str, "message": str})


def run_study(sid: str, entry: StudyEntry, out: Path, *, run: bool = True, quick: bool = False,
              jobs: int | None = None, engine: str = "local", force: bool = False,
              echo: Callable[[str], None] = lambda s: None) -> StudyState:
    """Bring ``<out>/<sid>`` up to date (unless ``run`` is false: only look) and vouch for it;
    ``echo`` gets a line before a sweep's points are computed."""
    if not run:                            # look only: reuse what is vouched, run nothing
        return look_study(sid, entry, Path(out) / sid, quick)
    st = StudyState(sid, entry, Path(out) / sid)
    if not Path(entry.file).is_file():
        st.available = False
        return st
    kind = file_kind(entry.file)
    if kind == "scenario":
        _scenario_study(st, force)
    else:
        _sweep_study(st, quick, jobs, engine, force, echo)
    return st


def look_study(sid: str, entry: StudyEntry, folder: Path, quick: bool = False) -> StudyState:
    """Study ``sid`` as ``folder`` holds it, running nothing: its results loaded when vouched
    for, else the reason (``drillctl report`` reads the folders of ``make paper`` and ``make
    sweeps`` so)."""
    st = StudyState(sid, entry, Path(folder))
    if not Path(entry.file).is_file():
        st.available = False
        return st
    if not st.folder.exists():
        return st
    return _look(st, file_kind(entry.file), quick)


def _look(st: StudyState, kind: str, quick: bool) -> StudyState:
    from ..scenario import load_scenario
    from ..sweep import load_study

    if kind == "scenario":
        why = vouch_run(st.folder, load_scenario(st.entry.file).to_yaml())
        st.refused, st.data = (why, None) if why else ("", _run_data(st.folder))
        return st
    study = load_study(st.entry.file)
    if study.spec.kind == "ar_prediction":
        why = vouch_run(st.folder, study.base.to_yaml(), str(study.source))
        if not why:
            import pandas as pd
            st.data = pd.read_csv(st.folder / "summary.csv", converters={"status": str, "message": str})
        st.refused = why
        return st
    if quick and st.entry.quick:
        study = quick_study(study, st.entry.quick)
    st.refused, st.data = vouch_sweep(st.folder, study)
    return st
