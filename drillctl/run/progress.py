"""Progress bars: tqdm's (hidden when stderr is not a terminal), or, when none is asked for, one
that shows nothing, without importing tqdm (~0.03 s). Standard library only."""
from __future__ import annotations

from typing import Any

__all__ = ["NoBar", "progress_bar"]


class NoBar:
    """The progress bar when none is shown: counts, and draws nothing."""

    n = 0

    def set_description(self, text: str) -> None:
        pass

    def set_postfix(self, **values: Any) -> None:
        pass

    def update(self, k: int = 1) -> None:
        self.n += k

    def close(self) -> None:
        pass


def progress_bar(show: bool, **options: Any):
    """A tqdm bar with ``options`` (shown only on a terminal, removed when closed), or a
    :class:`NoBar` when ``show`` is false."""
    if not show:
        return NoBar()
    from tqdm import tqdm

    return tqdm(**{"disable": None, "leave": False, "dynamic_ncols": True, **options})
