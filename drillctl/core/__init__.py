"""The numerical core: numpy and scipy only (numba for the compiled kernels of :mod:`.kernels`,
imported on first use), no I/O, no knowledge of files, schemas or the controllers above it.

- :mod:`.plant` — the chain and its DC motor (4) (also as a labelled state-space model), the
  operating point (13), ZOH (22)
- :mod:`.friction` — the friction law (1) and its time-switched stages; :mod:`.stages` — the
  laws and operating point in force at t
- :mod:`.integrator` — the hybrid exponential integrator; :mod:`.kernels` — its compiled loops
  and the adaptive controller's
- :mod:`.lqr`, :mod:`.ar` — Riccati recursions and the AR fit the controllers are built from
- :mod:`.contract` — what a controller implements; :mod:`.simulate` — the one closed loop
  (``ClosedLoop``) and ``simulate``, which drives it
- :mod:`.metrics` — Jx, Eu and the figures of merit of a run
"""
from .contract import Controller, Design
from .friction import FrictionLaw, FrictionSchedule
from .metrics import converged, peak_to_peak, settling_time, summary_metrics
from .plant import Discretisation, Plant, Reference, StateSpace, discretise, reference
from .simulate import ClosedLoop, NoiseSpec, Observation, Problem, Trace, design_for, simulate
from .stages import Stage, StageTable

__all__ = ["Controller", "Design", "FrictionLaw", "FrictionSchedule", "Plant", "StateSpace", "Reference",
           "Discretisation", "discretise", "reference", "NoiseSpec", "Problem", "Trace", "simulate",
           "ClosedLoop", "Observation", "design_for", "Stage", "StageTable", "converged", "peak_to_peak",
           "settling_time", "summary_metrics"]
