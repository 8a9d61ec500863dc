"""Numerical core: numpy/scipy only (and numba for the compiled kernels in ``kernels``), no I/O."""
