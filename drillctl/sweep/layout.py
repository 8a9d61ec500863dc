"""Where a sweep writes a point, and how values are written into ids and files: what the
sweep's workers need of the plan, without the plan's own imports (pydantic, the scenario
schema), which a worker does not load (:mod:`drillctl.sweep.point`)."""
from __future__ import annotations

import json
from pathlib import Path
from typing import Any

__all__ = ["canonical_json", "point_dir", "POINT_FILES"]

#: the files of a finished point besides its point.json, which records their sha256
POINT_FILES = ("summary.csv", "traces.h5")


def canonical_json(obj: Any) -> str:
    """``obj`` as JSON with sorted keys and no spaces: what a point's id and hashes are made of."""
    return json.dumps(obj, sort_keys=True, separators=(",", ":"), default=str)


def point_dir(out_dir: Path, point_id: str) -> Path:
    """The folder of a point's files."""
    return out_dir / "points" / point_id
