"""The atlas at scale (issue #26): a dry run of a 10^5-point plan, and an atlas end to end.

- ``--dry-run-points N`` (default 100 000): ``drillctl sweep --dry-run`` of the shipped atlas with
  its sample raised to N points, as a process (start-up included); the median of ``--rounds``.
- ``--atlas``: the shipped atlas (scenarios/sweeps/atlas.yaml, or ``--n`` samples of it) end to end
  into a scratch folder with ``--jobs`` workers, as a process: its wall time, points per second,
  the disk it leaves per point (the folder's bytes over its points), and the sweep process's own
  memory (its VmRSS read from /proc every second, and its peak VmHWM: the workers are other
  processes) at each tenth of the run, to show that it does not grow with the points done.

    .venv/bin/python benchmarks/atlas.py [--dry-run-points 100000] [--atlas] [--n 10000] [--jobs 2]

Prints a table and writes ``results/benchmarks/atlas.json``.
"""
from __future__ import annotations

import argparse
import json
import os
import platform
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import yaml

ROOT = Path(__file__).resolve().parents[1]
ATLAS = ROOT / "scenarios" / "sweeps" / "atlas.yaml"
DRILLCTL = [sys.executable, "-m", "drillctl"]


def atlas_file(folder: Path, n: int | None) -> Path:
    """The shipped atlas with ``n`` samples (its own when None), its base made absolute."""
    spec = yaml.safe_load(ATLAS.read_text())
    spec["base"] = str((ATLAS.parent / spec["base"]).resolve())
    if n is not None:
        spec["sample"]["n"] = n
        spec["max_points"] = max(n, spec.get("max_points", 0))
    path = folder / "atlas.yaml"
    path.write_text(yaml.safe_dump(spec, sort_keys=False))
    return path


def dry_run(n: int, rounds: int) -> dict:
    with tempfile.TemporaryDirectory() as tmp:
        f = atlas_file(Path(tmp), n)
        times = []
        for _ in range(rounds):
            t0 = time.perf_counter()
            subprocess.run([*DRILLCTL, "sweep", str(f), "--dry-run", "--out", str(Path(tmp) / "out")],
                           check=True, capture_output=True)
            times.append(time.perf_counter() - t0)
    return {"points": n, "rounds": rounds, "median_s": statistics.median(times), "times_s": times}


def _kib(pid: int, key: str) -> int | None:
    try:
        for line in Path(f"/proc/{pid}/status").read_text().splitlines():
            if line.startswith(key + ":"):
                return int(line.split()[1])
    except OSError:
        return None
    return None


def _lines(path: Path) -> int:
    try:
        with open(path, "rb") as fh:
            return sum(chunk.count(b"\n") for chunk in iter(lambda: fh.read(1 << 20), b""))
    except OSError:
        return 0


def atlas_run(n: int | None, jobs: int) -> dict:
    with tempfile.TemporaryDirectory() as tmp:
        f, out = atlas_file(Path(tmp), n), Path(tmp) / "out"
        points = yaml.safe_load(f.read_text())["sample"]["n"]
        t0 = time.perf_counter()
        proc = subprocess.Popen([*DRILLCTL, "sweep", str(f), "--out", str(out), "--jobs", str(jobs),
                                 "--no-progress", "--quiet"])
        samples, peak = [], 0
        while proc.poll() is None:
            rss, hwm = _kib(proc.pid, "VmRSS"), _kib(proc.pid, "VmHWM")
            peak = max(peak, hwm or 0)
            if rss is not None:
                samples.append((time.perf_counter() - t0, _lines(out / "journal.jsonl"), rss))
            time.sleep(1.0)
        wall = time.perf_counter() - t0
        disk = sum(p.stat().st_size for p in out.rglob("*") if p.is_file())
        parquet = (out / "summary.parquet").stat().st_size if (out / "summary.parquet").exists() else 0
    tenths = []
    for k in range(1, 11):
        at = [s for s in samples if s[1] >= k * points / 10]
        if at:
            tenths.append({"done": at[0][1], "t_s": round(at[0][0], 1), "rss_mib": round(at[0][2] / 1024, 1)})
    return {"points": points, "jobs": jobs, "exit": proc.returncode, "wall_s": wall, "points_per_s": points / wall,
            "points_per_s_per_core": points / wall / jobs, "disk_bytes": disk, "disk_per_point_bytes": disk / points,
            "parquet_per_point_bytes": parquet / points, "sweep_process_peak_mib": peak / 1024,
            "rss_by_tenth": tenths}


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--dry-run-points", type=int, default=100_000)
    ap.add_argument("--rounds", type=int, default=3)
    ap.add_argument("--atlas", action="store_true", help="also run the atlas end to end (minutes)")
    ap.add_argument("--n", type=int, default=None, help="samples of the atlas run [default: the file's]")
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--out", type=Path, default=ROOT / "results" / "benchmarks" / "atlas.json")
    args = ap.parse_args()
    res = {"machine": {"cpu": platform.processor() or platform.machine(), "cpus": os.cpu_count(),
                       "python": platform.python_version()}}
    res["dry_run"] = dry_run(args.dry_run_points, args.rounds)
    print(f"dry run of {args.dry_run_points} points: {res['dry_run']['median_s']:.2f} s (median of {args.rounds})")
    if args.atlas:
        a = res["atlas"] = atlas_run(args.n, args.jobs)
        print(f"atlas of {a['points']} points, {a['jobs']} workers: {a['wall_s'] / 60:.1f} min, "
              f"{a['points_per_s_per_core']:.2f} points/s/core, {a['disk_per_point_bytes']:.0f} B a point on disk "
              f"(summary.parquet {a['parquet_per_point_bytes']:.0f} B), the sweep process's peak "
              f"{a['sweep_process_peak_mib']:.0f} MiB; RSS by tenth of the run: "
              f"{', '.join(str(t['rss_mib']) for t in a['rss_by_tenth'])} MiB")
    args.out.parent.mkdir(parents=True, exist_ok=True)
    args.out.write_text(json.dumps(res, indent=2))
    print(f"wrote {args.out}")


if __name__ == "__main__":
    main()
