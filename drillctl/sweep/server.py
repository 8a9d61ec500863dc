"""What the fork server of a local sweep imports before it forks the sweep's workers
(:func:`drillctl.prefork.start_sweep_server`; multiprocessing's ``forkserver`` imports the
modules it is told to preload): importing this module ties the server to the sweep that started
it and loads the compiled kernels, once, so that every worker forked from the server starts
warm (the server also preloads what a worker runs, :data:`drillctl.prefork.SWEEP_SERVER`).

Not for import anywhere else: it warms up numba (~0.4 s) as a side effect.
"""
from __future__ import annotations

import os

from ..prefork import die_with_parent

#: the server's pid: each worker ties itself to it (:func:`drillctl.sweep.engines._init_served`)
PID = os.getpid()

die_with_parent(os.getppid())           # the sweep that spawned the server; its workers die with the server

try:
    from ..runner import warm_up_kernels

    warm_up_kernels()
except Exception:                       # the worker that meets the same error reports it, as its point's failure
    pass
