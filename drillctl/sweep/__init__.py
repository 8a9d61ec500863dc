"""Parameter sweeps over scenario fields (the studies of Figs 6, 18, 19), run locally or on Dask.

The parts, in the order a sweep uses them:

- :mod:`.spec` — the schema of a ``kind: sweep`` file; :mod:`.study` — the study kinds
  ``drillctl sweep`` accepts and :func:`load_study`
- :mod:`.plan` — points, their ids and seeds, what is already done
- :mod:`.point` — compute one point and write it
- :mod:`.engines` — in-process, local worker processes, Dask
- :mod:`.run` — :func:`run_sweep`: run the plan, write the summary and the figures
"""
from ..errors import POINT_FAILED as FAILED
from ..errors import SweepError
from ..studies.ar_prediction import ARPredictionSpec
from .engines import ENGINES
from .plan import Point, SweepPlan, plan_sweep, point_seed
from .point import PointOutcome, PointRecord, PointTask, compute_point, run_point, write_point
from .run import SweepResult, collect_summary, default_out_dir, run_sweep
from .spec import AxisSpec, DerivedSpec, PlotSpec, RangeSpec, SweepSpec, ZipSpec
from .study import Study, StudySpec, load_study

__all__ = ["SweepSpec", "RangeSpec", "AxisSpec", "ZipSpec", "DerivedSpec", "PlotSpec", "ARPredictionSpec",
           "Study", "StudySpec", "SweepError", "Point", "PointTask", "PointOutcome", "PointRecord",
           "SweepPlan", "SweepResult", "load_study", "plan_sweep", "compute_point", "write_point",
           "run_point", "run_sweep", "collect_summary", "point_seed", "default_out_dir", "ENGINES",
           "FAILED"]
