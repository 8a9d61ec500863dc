"""Where a sweep writes a point, and how values are written into ids and files: what the
sweep's workers need of the plan, without the plan's own imports (pydantic, the scenario
schema), which a worker does not load (:mod:`drillctl.sweep.point`)."""
from __future__ import annotations

import json
from pathlib import Path
from typing import Any

__all__ = ["canonical_json", "point_dir", "POINT_FILES", "write_sweep_json"]

#: the files of a finished point besides its point.json, which records their sha256
POINT_FILES = ("summary.csv", "traces.h5")


def canonical_json(obj: Any) -> str:
    """``obj`` as JSON with sorted keys and no spaces: what a point's id and hashes are made of."""
    return json.dumps(obj, sort_keys=True, separators=(",", ":"), default=str)


def point_dir(out_dir: Path, point_id: str) -> Path:
    """The folder of a point's files."""
    return out_dir / "points" / point_id


def write_sweep_json(plan) -> Path:
    """<out>/sweep.json: the resolved sweep, for provenance (with the fingerprint of the code
    that runs it): ``fixed`` holds the base's overrides (the file's ``set`` and ``--set``),
    ``sweep_set`` the file's own (``--sweep-set``), ``spec`` the file as they left it."""
    from .. import __version__
    from ..io.atomic import write_json_atomic
    from ..io.provenance import code_fingerprint

    s = plan.study
    path = plan.out_dir / "sweep.json"
    plan.out_dir.mkdir(parents=True, exist_ok=True)
    write_json_atomic(path, {"name": s.name, "source": str(s.source), "base": str(s.base_path),
                             "fixed": s.fixed, "sweep_set": s.sweep_set, "controllers": list(plan.controllers),
                             "n_points": plan.n_points, "spec": s.spec.model_dump(mode="json"),
                             "code": code_fingerprint(), "drillctl_version": __version__})
    return path

