"""What a run or an ensemble of runs shows (numpy and scipy only).

- :mod:`.metrics` — Jx, Eu and the figures of merit of a run (lab and field)
- :mod:`.stats` — the intervals and tests of ensembles and sweeps
"""
from .metrics import converged, peak_to_peak, settling_time, summary_metrics

__all__ = ["converged", "peak_to_peak", "settling_time", "summary_metrics"]
