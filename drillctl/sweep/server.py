"""What the fork server of a local sweep imports before it forks the sweep's workers
(:func:`drillctl.prefork.start_sweep_server`; multiprocessing's ``forkserver`` imports the
modules it is told to preload): importing this module ties the server to the sweep that started
it, imports what a worker runs and loads the compiled kernels, once, so that every worker forked
from the server starts warm.

Not for import anywhere else: it warms up numba (~0.4 s) as a side effect.
"""
from __future__ import annotations

import os

from ..prefork import die_with_parent

die_with_parent(os.getppid())           # the sweep that spawned the server; its workers die with the server

try:
    from ..runner import warm_up_kernels
    from . import engines, point  # noqa: F401  (what the workers run)

    warm_up_kernels()
except Exception:                       # the worker that meets the same error reports it, as its point's failure
    pass
