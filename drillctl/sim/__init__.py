"""The simulation: the problem, the one closed loop and the run's trace.

- :mod:`.simulate` — ``Problem``, ``ClosedLoop`` (the one sample step that simulate, the API and
  the Gymnasium environment drive), ``simulate``, ``Trace``
- :mod:`.truth` — what a run integrates, one class per plant kind: ``Lumped`` (the default),
  ``Refined``, ``Field``, ``BitRockDrilling``
- :mod:`.fastloop`, :mod:`.loop_kernel` — the same loop compiled, for the built-in laws;
  :mod:`.codes` — the codes they share
"""
from .simulate import ClosedLoop, NoiseSpec, Observation, Problem, Trace, design_for, simulate
from .truth import BitRockDrilling, Field, Lumped, Refined, Truth

__all__ = ["NoiseSpec", "Problem", "Trace", "simulate", "ClosedLoop", "Observation", "design_for",
           "Truth", "Lumped", "Refined", "Field", "BitRockDrilling"]
