"""The shipped atlas's first N samples end to end, the code at an older revision against this code,
in one run (issue #38): points/s/core of each, their ratio, and whether the two summary.parquet
files carry the same numbers.

The older revision is checked out into a scratch git worktree; each side runs
``drillctl sweep scenarios/sweeps/atlas.yaml --sweep-set sample.n=N`` as a process with its own
code on PYTHONPATH (its numba cache warmed first by a 2-point run), the sides interleaved over
``--rounds``. The summaries are compared row by row (point, controller): every column as it is,
and the largest |ΔJx| / |Jx|. The load average of the machine is printed beside each run (the
numbers are only comparable within one run of this script).

    .venv/bin/python benchmarks/atlas_speedup.py [--old 060ffc1] [--n 1024] [--jobs 2] [--rounds 1]
        [--spec scenarios/sweeps/atlas.yaml] [--out results/benchmarks/atlas_speedup.json]
"""
from __future__ import annotations

import argparse
import json
import os
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


def sweep(tree: Path, spec: str, n: int, jobs: int, out: Path) -> float:
    """Wall seconds of ``drillctl sweep`` of ``spec`` (relative to ``tree``) with n samples."""
    t0 = time.perf_counter()
    subprocess.run([sys.executable, "-m", "drillctl", "sweep", spec, "--sweep-set", f"sample.n={n}",
                    "--jobs", str(jobs), "--out", str(out), "--no-plots", "--no-progress", "--quiet"],
                   check=True, cwd=str(tree), env={**os.environ, "PYTHONPATH": str(tree)})
    return time.perf_counter() - t0


def compare(a: Path, b: Path) -> dict:
    """How the summary.parquet of ``b`` differs from that of ``a`` (the reference)."""
    import numpy as np
    import pandas as pd

    da, db = pd.read_parquet(a / "summary.parquet"), pd.read_parquet(b / "summary.parquet")
    keys = [c for c in ("point", "point_id", "id", "controller") if c in da.columns]
    da, db = da.sort_values(keys).reset_index(drop=True), db.sort_values(keys).reset_index(drop=True)
    # timing, and the hashes that include the code (scenario_sha, row_sha256): they differ by design
    timing = {"wall_s", "ctrl_us", "ctrl_us_mean", "ctrl_us_max", "elapsed_s", "scenario_sha", "row_sha256"}
    cols = [c for c in da.columns if c not in timing and not c.endswith("_us") and not c.endswith("_s_wall")]
    differ = {}
    for c in cols:
        if c not in db.columns:
            differ[c] = "missing"
            continue
        x, y = da[c].to_numpy(), db[c].to_numpy()
        same = (x == y) | (pd.isna(x) & pd.isna(y)) if x.dtype.kind in "fc" else (x == y)
        if not np.all(same):
            differ[c] = int((~same).sum())
    rel = np.zeros(0)
    if "Jx" in da.columns:
        ja, jb = da["Jx"].to_numpy(float), db["Jx"].to_numpy(float)
        fin = np.isfinite(ja) & np.isfinite(jb)
        rel = np.abs(ja[fin] - jb[fin]) / np.maximum(np.abs(ja[fin]), 1e-300)
    q = {f"q{p}": float(np.percentile(rel, p)) for p in (50, 90, 99)} if rel.size else {}
    return {"rows": len(da), "rows_b": len(db), "key": keys, "columns_compared": len(cols),
            "differing_columns": differ, "max_rel_dJx": float(rel.max()) if rel.size else 0.0,
            "rel_dJx_quantiles": q, "rows_over_1e-12": int((rel > 1e-12).sum()),
            "identical": not differ and len(da) == len(db)}


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--old", default="060ffc1", help="the revision to compare with [060ffc1]")
    ap.add_argument("--n", type=int, default=1024)
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--rounds", type=int, default=1)
    ap.add_argument("--spec", default="scenarios/sweeps/atlas.yaml")
    ap.add_argument("--old-tree", type=Path, default=None,
                    help="an existing checkout of --old to use (its numba cache kept) instead of a scratch worktree")
    ap.add_argument("--out", type=Path, default=ROOT / "results" / "benchmarks" / "atlas_speedup.json")
    args = ap.parse_args()
    with tempfile.TemporaryDirectory() as tmp:
        old = args.old_tree or Path(tmp) / "old"
        if args.old_tree is None:
            subprocess.run(["git", "-C", str(ROOT), "worktree", "add", "--detach", str(old), args.old], check=True,
                           capture_output=True)
        try:
            for name, tree in (("old", old), ("new", ROOT)):          # numba caches, not timed
                sweep(tree, args.spec, 2, 1, Path(tmp) / f"warm_{name}")
            walls: dict[str, list[float]] = {"old": [], "new": []}
            loads = []
            for r in range(args.rounds):
                for name, tree in (("old", old), ("new", ROOT)):
                    before = os.getloadavg()[0]
                    walls[name].append(sweep(tree, args.spec, args.n, args.jobs, Path(tmp) / f"{name}{r}"))
                    loads.append({"side": name, "round": r, "load_before": before, "load_after": os.getloadavg()[0]})
                    print(f"round {r} {name}: {walls[name][-1]:.1f} s, load average {before:.1f} -> "
                          f"{loads[-1]['load_after']:.1f}", flush=True)
            same = compare(Path(tmp) / "old0", Path(tmp) / "new0")
        finally:
            if args.old_tree is None:
                subprocess.run(["git", "-C", str(ROOT), "worktree", "remove", "--force", str(old)],
                               capture_output=True)
    o, n = statistics.median(walls["old"]), statistics.median(walls["new"])
    res = {"old": args.old, "points": args.n, "jobs": args.jobs, "cpus": os.cpu_count(), "walls_s": walls,
           "old_points_per_s_per_core": args.n / o / args.jobs, "new_points_per_s_per_core": args.n / n / args.jobs,
           "ratio": o / n, "loads": loads, "summary": same}
    print(f"atlas, first {args.n} samples, {args.jobs} workers: the code at {args.old} "
          f"{res['old_points_per_s_per_core']:.2f} points/s/core, this code {res['new_points_per_s_per_core']:.2f}: "
          f"{res['ratio']:.2f}x")
    print(f"summary.parquet: {same['rows']} rows, identical: {same['identical']}, differing columns "
          f"{same['differing_columns']}, max |dJx|/|Jx| {same['max_rel_dJx']:.2e} (quantiles "
          f"{same['rel_dJx_quantiles']}; {same['rows_over_1e-12']} rows over 1e-12)")
    args.out.parent.mkdir(parents=True, exist_ok=True)
    args.out.write_text(json.dumps(res, indent=2))
    print(f"wrote {args.out}")


if __name__ == "__main__":
    main()
