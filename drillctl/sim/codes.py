"""The codes the compiled loop (:func:`drillctl.sim.loop_kernel.run_samples`) and its callers
share, in a module without numba, so that the controllers name their law without loading it.

- how ``run_samples`` stopped: at the end of the run, with a sample whose interval
  ``ClosedLoop.advance`` integrates, or paused for a progress report;
- the control laws the compiled loop runs, and the adaptive LQR's warm-ups (as
  ``AdaptiveLQR.warmup``).
"""

LOOP_END, LOOP_HAND_BACK, LOOP_PAUSE = 0, 1, 2
LAW_OPEN_LOOP, LAW_LQR, LAW_ADAPTIVE, LAW_LQG, LAW_PI, LAW_TORQUE_FEEDBACK = 0, 1, 2, 3, 4, 5
WARMUP_CODES = {"lqr": 0, "open_loop": 1, "hold": 2}
