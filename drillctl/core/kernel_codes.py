"""What :func:`drillctl.core.kernels.advance_smooth` returns as its status: DONE (it reached the
end of the interval), EVENT (a node of the next sub-step left its friction mode: the Python path
locates the event) or PARTIAL (less than a sub-step is left: the caller takes the short step).
Its own module, so that the integrator reads them without importing numba."""

DONE, EVENT, PARTIAL = 0, 1, 2

#: how :func:`drillctl.core.loop_kernel.run_samples` stopped: at the end of the run, with a sample
#: whose interval ClosedLoop.advance integrates, or paused for a progress report
LOOP_END, LOOP_HAND_BACK, LOOP_PAUSE = 0, 1, 2
#: the control laws the compiled loop runs, and the adaptive LQR's warm-ups (as ``AdaptiveLQR.warmup``)
LAW_OPEN_LOOP, LAW_LQR, LAW_ADAPTIVE, LAW_LQG, LAW_PI, LAW_TORQUE_FEEDBACK = 0, 1, 2, 3, 4, 5
WARMUP_CODES = {"lqr": 0, "open_loop": 1, "hold": 2}
