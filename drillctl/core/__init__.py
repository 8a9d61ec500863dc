"""Numerical core: numpy/scipy only, no I/O."""
