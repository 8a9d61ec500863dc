"""Deprecated: the numerical core now lives in the domain packages :mod:`drillctl.plant`,
:mod:`drillctl.sensing`, :mod:`drillctl.control`, :mod:`drillctl.sim` and
:mod:`drillctl.analysis` (docs/development.md draws them). This module re-exports the names it
had, and its old submodules (``drillctl.core.plant`` is :mod:`drillctl.plant.chain`, ...), for
one release, with a DeprecationWarning; it will then be removed."""
from __future__ import annotations

import importlib
import sys
import warnings

#: old submodule -> its new home
MOVED = {
    "plant": "drillctl.plant.chain", "friction": "drillctl.plant.friction", "stages": "drillctl.plant.stages",
    "integrator": "drillctl.plant.integrator", "refined": "drillctl.plant.refined",
    "distributed": "drillctl.plant.distributed", "wave_kernel": "drillctl.plant.wave_kernel",
    "kernels": "drillctl.plant.kernels", "hybrid_kernel": "drillctl.plant.hybrid_kernel",
    "kernel_codes": "drillctl.plant.kernel_codes", "bitrock": "drillctl.plant.bitrock",
    "bitrock_step": "drillctl.plant.bitrock_step", "sensors": "drillctl.sensing.sensors",
    "contract": "drillctl.control.contract", "lqr": "drillctl.control.lqr", "ar": "drillctl.control.ar",
    "estimator": "drillctl.control.estimator", "memo": "drillctl.control.memo",
    "reduced": "drillctl.control.reduced", "simulate": "drillctl.sim.simulate",
    "fastloop": "drillctl.sim.fastloop", "loop_kernel": "drillctl.sim.loop_kernel",
    "metrics": "drillctl.analysis.metrics", "stats": "drillctl.analysis.stats",
}
#: the names ``from drillctl.core import ...`` gave, and the package that has them now
PUBLIC = {
    "Controller": "drillctl.control", "Design": "drillctl.control",
    "FrictionLaw": "drillctl.plant", "FrictionSchedule": "drillctl.plant", "Plant": "drillctl.plant",
    "StateSpace": "drillctl.plant", "Reference": "drillctl.plant", "Discretisation": "drillctl.plant",
    "discretise": "drillctl.plant", "reference": "drillctl.plant", "Stage": "drillctl.plant",
    "StageTable": "drillctl.plant", "NoiseSpec": "drillctl.sim", "Problem": "drillctl.sim",
    "Trace": "drillctl.sim", "simulate": "drillctl.sim", "ClosedLoop": "drillctl.sim",
    "Observation": "drillctl.sim", "design_for": "drillctl.sim", "converged": "drillctl.analysis",
    "peak_to_peak": "drillctl.analysis", "settling_time": "drillctl.analysis",
    "summary_metrics": "drillctl.analysis",
}
__all__ = sorted(PUBLIC)

warnings.warn("drillctl.core is deprecated: import from drillctl.plant, drillctl.sensing, drillctl.control, "
              "drillctl.sim or drillctl.analysis (see docs/development.md)", DeprecationWarning, stacklevel=2)

for _old, _new in MOVED.items():     # `import drillctl.core.plant` and `from drillctl.core.plant import Plant`
    sys.modules[f"{__name__}.{_old}"] = importlib.import_module(_new)


def __getattr__(name: str):
    if name in PUBLIC:
        return getattr(importlib.import_module(PUBLIC[name]), name)
    if name in MOVED:
        return sys.modules[f"{__name__}.{name}"]
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
