"""What :func:`drillctl.plant.kernels.advance_smooth` returns as its status: DONE (it reached the
end of the interval), EVENT (a node of the next sub-step left its friction mode: the caller
locates the event) or PARTIAL (less than a sub-step is left: the caller takes the short step).
Its own module, so that the integrator reads them without importing numba."""

DONE, EVENT, PARTIAL = 0, 1, 2
