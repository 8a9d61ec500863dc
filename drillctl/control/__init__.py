"""Control design: what a controller implements and what it is designed from (numpy and scipy;
numba for the compiled redesign, imported on first use).

- :mod:`.contract` — ``Controller`` and ``Design``, the contract every controller implements
- :mod:`.lqr`, :mod:`.ar` — the Riccati recursions and the AR fit the controllers are built
  from; :mod:`.ar_kernel` — the adaptive controller's compiled redesign
- :mod:`.estimator` — the Kalman estimators (Algorithm 3; delay-aware); :mod:`.reduced` — the
  design model a measured set can see (modal truncation); :mod:`.memo` — designs computed once
"""
from .contract import Controller, Design

__all__ = ["Controller", "Design"]
