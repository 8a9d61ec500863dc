"""Parameter sweeps over scenario fields (the studies of Figs 6, 18, 19), run locally or on Dask.

The parts, in the order a sweep uses them:

- :mod:`.spec` — the schema of a ``kind: sweep`` file; :mod:`.study` — the study kinds
  ``drillctl sweep`` accepts and :func:`load_study`
- :mod:`.plan` — points, their ids and seeds, what is already done; :mod:`.sampling` — a
  sweep's quasi-random sample
- :mod:`.stream` — a summary-only sweep, planned as it runs, into :mod:`.store` (journal,
  Parquet); :mod:`.atlas` — where a controller wins
- :mod:`.point` — compute one point and write it
- :mod:`.engines` — in-process, local worker processes, Dask
- :mod:`.run` — :func:`run_sweep`: run the plan, write the summary and the figures
"""
from __future__ import annotations

import importlib

#: each public name and the submodule it comes from, imported on first use: a worker that
#: unpickles a point task imports :mod:`.point` without the rest (pandas comes with :mod:`.run`)
_WHERE = {"FAILED": ("..errors", "POINT_FAILED"), "SweepError": ("..errors", "SweepError"),
          "ARPredictionSpec": ("..studies.ar_prediction", "ARPredictionSpec"), "ENGINES": (".engines", "ENGINES"),
          **{n: (".plan", n) for n in ("Point", "SweepPlan", "point_seed")},
          "plan_sweep": (".stream", "plan_sweep"), "StreamPlan": (".stream", "StreamPlan"),
          **{n: (".point", n) for n in ("PointOutcome", "PointRecord", "PointTask", "compute_point",
                                        "run_point", "write_point")},
          **{n: (".run", n) for n in ("SweepResult", "default_out_dir", "run_sweep")},
          "collect_summary": (".summary", "collect_summary"),
          **{n: (".spec", n) for n in ("AxisSpec", "DerivedSpec", "PlotSpec", "RangeSpec", "SweepSpec", "ZipSpec")},
          **{n: (".study", n) for n in ("Study", "StudySpec", "load_study")}}

__all__ = ["SweepSpec", "RangeSpec", "AxisSpec", "ZipSpec", "DerivedSpec", "PlotSpec", "ARPredictionSpec",
           "Study", "StudySpec", "SweepError", "Point", "PointTask", "PointOutcome", "PointRecord",
           "SweepPlan", "SweepResult", "load_study", "plan_sweep", "compute_point", "write_point",
           "run_point", "run_sweep", "collect_summary", "point_seed", "default_out_dir", "ENGINES",
           "FAILED"]


def __getattr__(name: str):
    if name not in _WHERE:
        raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
    module, attr = _WHERE[name]
    value = getattr(importlib.import_module(module, __name__), attr)
    globals()[name] = value
    return value


def __dir__() -> list[str]:
    return sorted(set(globals()) | set(__all__))
