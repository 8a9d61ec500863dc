"""How the compiled loop (:func:`drillctl.sim.loop_kernel.run_samples`) stopped, in a module
without numba: at the end of the run, with a sample whose interval ``ClosedLoop.advance``
integrates, or paused for a progress report. The control laws' codes are the laws' own
(:mod:`drillctl.control.record`)."""

LOOP_END, LOOP_HAND_BACK, LOOP_PAUSE = 0, 1, 2
