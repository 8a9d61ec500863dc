"""What every layer above the core shares: the errors that mean "bad input" (exit code 2) and
the run statuses that count as failures."""
from __future__ import annotations

__all__ = ["InputError", "ScenarioError", "SweepError", "RUN_FAILED", "POINT_FAILED"]


class InputError(Exception):
    """Input that cannot be used; ``str()`` is a message for the user naming the file and key."""


class ScenarioError(InputError):
    """A scenario that cannot be loaded."""


class SweepError(InputError):
    """A sweep or study file that cannot be used."""


#: statuses of a controller's run that are failures (``ok`` is the only success)
RUN_FAILED = ("error", "diverged", "non_finite")
#: statuses of a sweep point's row that are failures: a run's, or the point's own
#: (``invalid``: rejected by the scenario validator; ``worker_error``: its worker died)
POINT_FAILED = RUN_FAILED + ("invalid", "worker_error")
