"""The atlas at scale (issue #26): a dry run of a 10^5-point plan, and an atlas end to end.

- ``--dry-run-points N`` (default 100 000): ``drillctl sweep --dry-run`` of the shipped atlas with
  its sample raised to N points, as a process (start-up included); the median of ``--rounds``.
- ``--throughput``: points per second per core of an 8 s single_friction point (adaptive, lqg,
  lqr), the Python loop against the compiled path in one run (:mod:`throughput`, beside this
  file), and the code before issue #26 (``--old``, a git revision checked out into a scratch
  worktree) against this code, each point computed as a sweep's worker does, in interleaved
  processes (their numba caches warmed first).
- ``--atlas``: the shipped atlas (scenarios/sweeps/atlas.yaml, or ``--n`` samples of it) end to end
  into a scratch folder with ``--jobs`` workers, as a process: its wall time, points per second,
  the disk it leaves per point (the folder's bytes over its points), and the sweep process's own
  memory (its VmRSS read from /proc every second, and its peak VmHWM: the workers are other
  processes) at each tenth of the run, to show that it does not grow with the points done.

    .venv/bin/python benchmarks/atlas.py [--dry-run-points 100000] [--throughput] [--atlas] [--n 10000]
        [--jobs 2] [--readme README.md]

Prints a table, writes ``results/benchmarks/atlas.json`` and, with ``--readme``, the README's
scale-bench block (the rows measured in this run).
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


POINT_SNIPPET = """
import json, statistics, sys, time, yaml
from drillctl.run.scenario import run_controller, warm_up_kernels
from drillctl.scenario import parse_scenario
data = yaml.safe_load(open(sys.argv[1]))
data["controllers"].append({"name": "lqr", "kind": "lqr"})
def point():
    scn = parse_scenario(data, "bench")
    problem = scn.to_problem()
    return [run_controller(problem, c) for c in scn.build_controllers()]
warm_up_kernels(); point()
times = []
for _ in range(int(sys.argv[2])):
    t0 = time.perf_counter()
    for _ in range(int(sys.argv[3])):
        point()
    times.append((time.perf_counter() - t0) / int(sys.argv[3]))
print(json.dumps(statistics.median(times)))
"""


def old_against_new(rev: str, rounds: int = 3, points: int = 5) -> dict:
    """Seconds a point with the code at ``rev`` and with this code, medians of interleaved processes."""
    scenario = str(ROOT / "scenarios" / "single_friction.yaml")
    with tempfile.TemporaryDirectory() as tmp:
        old = Path(tmp) / "old"
        subprocess.run(["git", "-C", str(ROOT), "worktree", "add", "--detach", str(old), rev], check=True,
                       capture_output=True)
        try:
            per: dict[str, list[float]] = {"old": [], "new": []}
            for _ in range(rounds):
                for name, tree in (("old", old), ("new", ROOT)):
                    out = subprocess.run([sys.executable, "-c", POINT_SNIPPET, scenario, "3", str(points)],
                                         check=True, capture_output=True, text=True,
                                         env={**os.environ, "PYTHONPATH": str(tree)}, cwd=str(tree))
                    per[name].append(json.loads(out.stdout.strip().splitlines()[-1]))
        finally:
            subprocess.run(["git", "-C", str(ROOT), "worktree", "remove", "--force", str(old)], capture_output=True)
    o, n = statistics.median(per["old"]), statistics.median(per["new"])
    return {"rev": rev, "old_s": o, "new_s": n, "old_points_per_s": 1 / o, "new_points_per_s": 1 / n,
            "ratio": o / n, "rounds": per}


FIRST_TASK_SNIPPET = """
import json, pathlib, sys, tempfile, time
t0 = time.perf_counter()
from drillctl.sweep import load_study, plan_sweep, store
from drillctl.sweep.stream import _Recorder
study = load_study(sys.argv[1])
t1 = time.perf_counter()
out = pathlib.Path(tempfile.mkdtemp())
plan = plan_sweep(study, out)
next(_Recorder(plan, store.Journal(out), False).tasks(False))
print(json.dumps({"import_s": t1 - t0, "plan_to_first_task_s": time.perf_counter() - t1}))
"""


def first_task(n: int, rounds: int) -> dict:
    """Seconds from the loaded study to the first point handed to a worker, of an n-point atlas
    (the median of ``rounds`` processes; importing drillctl apart)."""
    with tempfile.TemporaryDirectory() as tmp:
        f = atlas_file(Path(tmp), n)
        runs = [json.loads(subprocess.run([sys.executable, "-c", FIRST_TASK_SNIPPET, str(f)], check=True,
                                          capture_output=True, text=True).stdout) for _ in range(rounds)]
    return {"points": n, "median_s": statistics.median(r["plan_to_first_task_s"] for r in runs),
            "import_s": statistics.median(r["import_s"] for r in runs)}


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


def atlas_run(n: int | None, jobs: int, into: Path | None = None) -> dict:
    """The atlas end to end, into ``into`` (it must not exist: a resume measures nothing) or a
    scratch folder."""
    if into is not None and into.exists():
        raise SystemExit(f"{into} exists: the run would resume, not run; remove it first")
    with tempfile.TemporaryDirectory() as tmp:
        f, out = atlas_file(Path(tmp), n), into or Path(tmp) / "out"
        if into is not None and n is None:       # the shipped file itself: its results are the shipped run's
            f = ATLAS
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
    ap.add_argument("--atlas-out", type=Path, default=None,
                    help="run the atlas into this new folder (results/sweeps/atlas: the shipped run) "
                         "[default: scratch]")
    ap.add_argument("--throughput", action="store_true", help="also points/s/core, Python loop vs compiled")
    ap.add_argument("--old", default="32e65a9", help="the code before issue #26 to compare with [32e65a9]")
    ap.add_argument("--readme", type=Path, default=None, help="write the README's scale-bench block")
    ap.add_argument("--readme-only", action="store_true", help="only write --readme's block from --out's JSON")
    ap.add_argument("--out", type=Path, default=ROOT / "results" / "benchmarks" / "atlas.json")
    args = ap.parse_args()
    if args.readme_only:                        # the block from the JSON an earlier run wrote
        from drillctl.paper.markdown import update_block

        update_block(args.readme, readme_block(json.loads(args.out.read_text())), BEGIN, END)
        print(f"{args.readme}: scale-bench block written from {args.out}")
        return
    res = {"machine": {"cpu": platform.processor() or platform.machine(), "cpus": os.cpu_count(),
                       "python": platform.python_version()}}
    res["dry_run"] = dry_run(args.dry_run_points, args.rounds)
    res["first_task"] = first_task(args.dry_run_points, args.rounds)
    print(f"first point of {args.dry_run_points} handed to a worker {res['first_task']['median_s']:.2f} s after "
          f"the study is loaded")
    print(f"dry run of {args.dry_run_points} points: {res['dry_run']['median_s']:.2f} s (median of {args.rounds})")
    if args.atlas:
        a = res["atlas"] = atlas_run(args.n, args.jobs, args.atlas_out)
        print(f"atlas of {a['points']} points, {a['jobs']} workers: {a['wall_s'] / 60:.1f} min, "
              f"{a['points_per_s_per_core']:.2f} points/s/core, {a['disk_per_point_bytes']:.0f} B a point on disk "
              f"(summary.parquet {a['parquet_per_point_bytes']:.0f} B), the sweep process's peak "
              f"{a['sweep_process_peak_mib']:.0f} MiB; RSS by tenth of the run: "
              f"{', '.join(str(t['rss_mib']) for t in a['rss_by_tenth'])} MiB")
    if args.throughput:
        sys.path.insert(0, str(Path(__file__).parent))
        from throughput import measure

        t = res["throughput"] = measure(rounds=5, points=3)
        print(f"points/s/core, 8 s single_friction point: Python loop {t['python_points_per_s']:.1f}, compiled "
              f"{t['compiled_points_per_s']:.1f}: {t['ratio']:.2f}x")
        o = res["old_against_new"] = old_against_new(args.old)
        print(f"points/s/core, the code at {args.old} {o['old_points_per_s']:.1f}, this code "
              f"{o['new_points_per_s']:.1f}: {o['ratio']:.2f}x")
    args.out.parent.mkdir(parents=True, exist_ok=True)
    args.out.write_text(json.dumps(res, indent=2))
    print(f"wrote {args.out}")
    if args.readme is not None:
        from drillctl.paper.markdown import update_block

        update_block(args.readme, readme_block(res), BEGIN, END)
        print(f"{args.readme}: scale-bench block written")


BEGIN, END = "<!-- scale-bench:begin -->", "<!-- scale-bench:end -->"


def readme_block(res: dict) -> str:
    """The README's rows of this run: what was measured, against the issue's goals."""
    m = res["machine"]
    rows = [f"Measured by `benchmarks/atlas.py` on {time.strftime('%Y-%m-%d')} ({m['cpus']} CPUs, {m['cpu']}):", "",
            "| what | measured | goal |", "|---|---|---|"]
    if "throughput" in res:
        t = res["throughput"]
        rows.append(f"| points/s/core, 8 s single_friction point (adaptive, lqg, lqr), this code | Python loop "
                    f"{t['python_points_per_s']:.1f}, compiled {t['compiled_points_per_s']:.1f}: "
                    f"**{t['ratio']:.2f}x** | ≥ 4x |")
        o = res["old_against_new"]
        rows.append(f"| points/s/core, the same point, the code before issue #26 ({o['rev']}) against this code | "
                    f"{o['old_points_per_s']:.1f} → {o['new_points_per_s']:.1f}: **{o['ratio']:.2f}x** | ≥ 4x |")
        rows.append(f"| one sample on the compiled path against its flops floor | "
                    f"{t['compiled_us_per_sample']:.1f} µs, "
                    f"floor {t['floor_us_per_sample']:.2f} µs ({t['mean_flops_per_sample']:.0f} flops at "
                    f"{t['core_gflops']:.1f} GFLOP/s) | |")
    if "atlas" in res:
        a = res["atlas"]
        rows.append(f"| atlas of {a['points']} points end to end, {a['jobs']} workers | "
                    f"{a['wall_s'] / 60:.1f} min ({a['points_per_s_per_core']:.2f} points/s/core) | ≤ 15 min |")
        rows.append(f"| its disk a point (no traces) | {a['disk_per_point_bytes']:.0f} B (summary.parquet "
                    f"{a['parquet_per_point_bytes']:.0f} B) | ≤ 2 KB |")
        tenths = ", ".join(f"{t['rss_mib']:.0f}" for t in a["rss_by_tenth"])
        rows.append(f"| the sweep process's memory | RSS at each tenth of the run {tenths} MiB; peak "
                    f"{a['sweep_process_peak_mib']:.0f} MiB at the end (the atlas's tables from the summary) | "
                    "bounded |")
    if "first_task" in res:
        ft = res["first_task"]
        rows.append(f"| the first point of a {ft['points']}-point atlas handed to a worker, from the loaded "
                    f"study | {ft['median_s']:.2f} s (drillctl's imports {ft['import_s']:.2f} s) | < 1 s |")
    d = res["dry_run"]
    loaded = res.get("dry_run_under_load")
    also = f" ({loaded['median_s']:.1f} s beside the atlas's run, under load)" if loaded else ""
    rows.append(f"| `--dry-run` of a {d['points']}-point atlas (process) | {d['median_s']:.1f} s{also} | < 10 s |")
    return "\n".join(rows) + "\n"


if __name__ == "__main__":
    main()
