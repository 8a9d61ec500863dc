"""The plant: what is integrated (numpy and scipy; numba for the compiled kernels, imported on
first use), no I/O, no knowledge of controllers, sensors or files.

- :mod:`.chain` — the lumped chain and its DC motor (4) (also as a labelled state-space model),
  the operating point (13), ZOH (22), the reference x_d(t)
- :mod:`.friction` — the friction law (1) and its time-switched stages; :mod:`.stages` — the
  laws and operating point in force at t
- :mod:`.integrator` — the hybrid exponential integrator (the reference); :mod:`.kernels`,
  :mod:`.hybrid_kernel` — its compiled sub-steps and event location; :mod:`.jit` — the one
  ``njit`` and the kernels' cache
- :mod:`.refined` — the refined chain (Section 4.7); :mod:`.distributed`, :mod:`.wave_kernel` —
  the distributed field string and its compiled solver
- :mod:`.bitrock`, :mod:`.bitrock_step` — the axial–torsional bit–rock interaction (RGD)
"""
from .chain import Discretisation, Plant, Reference, StateSpace, discretise, reference
from .friction import FrictionLaw, FrictionSchedule
from .stages import Stage, StageTable

__all__ = ["Plant", "StateSpace", "Reference", "Discretisation", "discretise", "reference", "FrictionLaw",
           "FrictionSchedule", "Stage", "StageTable"]
