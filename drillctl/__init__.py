"""drillctl: adaptive LQR vs LQG control of stick-slip in a drill string (Wasilewski et al. 2019)."""
import os as _os

__version__ = "0.1.0"

# Every matrix drillctl factors is at most a few dozen rows, where a multi-threaded BLAS only
# costs: on a busy machine OpenBLAS's thread hand-offs turn an 18×18 expm from ~50 µs into
# ~8 ms. Sweeps parallelise over processes instead. This takes effect when drillctl is
# imported before numpy (the CLI and its worker processes); an explicit setting wins.
for _var in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS"):
    _os.environ.setdefault(_var, "1")
