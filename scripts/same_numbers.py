#!/usr/bin/env python3
"""Prove that a refactor changed no number.

Runs every shipped scenario (and, unless --quick, every sweep) twice with the same interpreter:
once with the code of a reference git revision (checked out in a temporary detached worktree)
and once with the current working tree. Then every CSV file the jobs wrote is compared cell by
cell as text; only the timing columns (ctrl_us, wall_s) are left out. Exit 0 when everything is
identical, 1 when a number (or a file, column, row count or exit code) differs, 2 on errors.

  scripts/same_numbers.py --ref HEAD --quick        # scenarios only, against the last commit
  scripts/same_numbers.py --keep /tmp/cmp           # keep <DIR>/ref and <DIR>/current
  scripts/same_numbers.py --compare-only A B        # just compare two existing output folders
"""
from __future__ import annotations

import argparse
import contextlib
import os
import shutil
import signal
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import pandas as pd

REPO = Path(__file__).resolve().parent.parent
TIMING = ("ctrl_us", "wall_s")      # columns that measure time, not numbers of the model
SHOW = 5                            # differing rows shown per column
CRASH = 3                           # our exit code for a traceback (Python itself would exit 1)
LAUNCH = f"""import sys, traceback
sys.argv = ['drillctl', *sys.argv[1:]]
try:
    from drillctl.cli import main            # the drillctl executable's entry point
    main()
except Exception:
    traceback.print_exc()
    sys.exit({CRASH})
"""


def die(message: str) -> None:
    print(f"error: {message}", file=sys.stderr)
    sys.exit(2)


def git(*args: str) -> str:
    res = subprocess.run(["git", *args], cwd=REPO, capture_output=True, text=True)
    if res.returncode != 0:
        die(f"git {' '.join(args)} failed:\n{res.stderr}")
    return res.stdout.strip()


def default_ref() -> str:
    res = subprocess.run(["git", "rev-parse", "--verify", "--quiet", "origin/main"], cwd=REPO,
                         capture_output=True)
    return "origin/main" if res.returncode == 0 else "HEAD"


def parse_args(argv=None) -> argparse.Namespace:
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--ref", default=None, help="git revision to compare against (default: origin/main "
                   "if it exists, else HEAD)")
    p.add_argument("--jobs", type=int, default=2, choices=range(1, 257), metavar="N",
                   help="workers per sweep (default 2)")
    p.add_argument("--keep", type=Path, metavar="DIR",
                   help="write the outputs to DIR/ref and DIR/current and keep them")
    p.add_argument("--quick", action="store_true", help="only the scenarios, no sweeps")
    p.add_argument("--compare-only", nargs=2, type=Path, metavar=("A", "B"),
                   help="run nothing: compare the CSV files of two existing output folders "
                   "(A as the reference, B as the current side)")
    # hidden: a revision (in a second worktree) instead of the working tree as the current side
    p.add_argument("--current", metavar="REV", help=argparse.SUPPRESS)
    args = p.parse_args(argv)
    args.ref = args.ref or default_ref()
    return args


def code_env(root: Path) -> dict:
    return {**os.environ, "PYTHONPATH": str(root)}


def check_import(side: str, root: Path) -> None:
    """Abort unless `import drillctl` with this side's PYTHONPATH and cwd loads it from ``root``."""
    res = subprocess.run([sys.executable, "-c", "import drillctl; print(drillctl.__file__)"], cwd=root,
                         env=code_env(root), capture_output=True, text=True)
    if res.returncode != 0:
        die(f"{side}: cannot import drillctl from {root}:\n{res.stderr}")
    path = Path(res.stdout.strip()).resolve()
    print(f"{side}: drillctl from {path}")
    if not path.is_relative_to(root.resolve()):
        die(f"{side}: drillctl was imported from {path}, not from under {root}")


def find_jobs(cur: Path, ref: Path, quick: bool, jobs: int) -> list[tuple[str, list[str]]]:
    """(label, drillctl arguments without --out) for every scenario (and sweep) on both sides."""
    kinds = [("scenarios", "run", [])]
    if not quick:
        kinds.append(("scenarios/sweeps", "sweep", ["--jobs", str(jobs)]))
    found = []
    for folder, command, extra in kinds:
        names_cur = {p.name for p in (cur / folder).glob("*.yaml")}
        names_ref = {p.name for p in (ref / folder).glob("*.yaml")}
        for name in sorted(names_cur ^ names_ref):
            print(f"warning: {folder}/{name} exists only in the {'current' if name in names_cur else 'ref'} "
                  f"tree: skipped", file=sys.stderr)
        for name in sorted(names_cur & names_ref):
            label = f"{folder}/{name}".removeprefix("scenarios/").removesuffix(".yaml")
            found.append((label, [command, f"{folder}/{name}", *extra,
                                  "--no-plots", "--no-progress", "--quiet"]))
    return found


def stop(proc: subprocess.Popen) -> None:
    """Ctrl-C the job and its workers as a terminal would; kill what is left after 30 s."""
    try:
        with contextlib.suppress(ProcessLookupError):
            os.killpg(proc.pid, signal.SIGINT)
        proc.communicate(timeout=30)
    except subprocess.TimeoutExpired:
        pass
    finally:
        with contextlib.suppress(ProcessLookupError):
            os.killpg(proc.pid, signal.SIGKILL)
        proc.wait()


def run_job(root: Path, args: list[str], out: Path) -> int:
    """Run drillctl with the code under ``root``; exit codes 0 and 1 are results, others errors."""
    cmd = [sys.executable, "-c", LAUNCH, *args[:2], "--out", str(out), *args[2:]]
    # its own process group, so that a Ctrl-C reaches it (and a sweep's workers) only through stop()
    proc = subprocess.Popen(cmd, cwd=root, env=code_env(root), stdout=subprocess.PIPE,
                            stderr=subprocess.PIPE, text=True, start_new_session=True)
    try:
        _, err = proc.communicate()
    except BaseException:
        stop(proc)
        raise
    if proc.returncode not in (0, 1):
        die(f"exit code {proc.returncode} (cwd {root}, PYTHONPATH={root}) from\n  drillctl "
            f"{' '.join(cmd[3:])}\n{err}")
    return proc.returncode


def run_side(side: str, root: Path, out: Path, jobs: list) -> dict[str, int]:
    """Run all jobs of one side, one after the other, into out/<label>: {label: exit code}."""
    t0 = time.monotonic()
    codes = {label: run_job(root, args, out / label) for label, args in jobs}
    print(f"{side}: {len(jobs)} jobs in {time.monotonic() - t0:.0f} s", flush=True)
    return codes


def read(path: Path) -> pd.DataFrame:
    try:
        df = pd.read_csv(path, dtype=str, keep_default_na=False)
    except pd.errors.EmptyDataError:
        return pd.DataFrame()
    return df.drop(columns=[c for c in TIMING if c in df.columns])


def compare_csv(a: Path, b: Path, rel: str) -> tuple[list[str], int]:
    """Differences between two CSV files (as text, timing columns aside) and the number of rows."""
    da, db = read(a), read(b)
    if list(da.columns) != list(db.columns):
        return [f"{rel}: columns differ\n    ref:     {list(da.columns)}\n    current: {list(db.columns)}"], 0
    if len(da) != len(db):
        return [f"{rel}: {len(da)} rows in ref, {len(db)} in current"], 0
    diffs = []
    for col in da.columns:
        bad = (da[col].to_numpy() != db[col].to_numpy()).nonzero()[0]
        if len(bad):
            lines = [f"{rel}: column {col}: {len(bad)} of {len(da)} rows differ"]
            lines += [f"    line {i + 2}: ref {da[col].iat[i]!r}  current {db[col].iat[i]!r}"
                      for i in bad[:SHOW]]
            diffs.append("\n".join(lines))
    return diffs, len(da)


def compare_dirs(a: Path, b: Path) -> tuple[list[str], int, int]:
    """Compare every CSV file under two folders: (differences, files, rows)."""
    files_a = {p.relative_to(a).as_posix() for p in a.rglob("*.csv")}
    files_b = {p.relative_to(b).as_posix() for p in b.rglob("*.csv")}
    diffs = [f"{rel}: only in {'ref' if rel in files_a else 'current'}" for rel in sorted(files_a ^ files_b)]
    rows = 0
    for rel in sorted(files_a & files_b):
        d, n = compare_csv(a / rel, b / rel, rel)
        diffs += d
        rows += n
    return diffs, len(files_a & files_b), rows


def report(label: str, a: Path, b: Path, codes: tuple[int, int] = (0, 0)) -> bool:
    """Print one job's result; True when identical."""
    diffs, files, rows = compare_dirs(a, b)
    if codes[0] != codes[1]:
        diffs.insert(0, f"exit code {codes[0]} in ref, {codes[1]} in current")
    if files == 0 and not diffs:
        diffs.append("no CSV file written")
    if diffs:
        print(f"{label}: DIFFERENT\n  " + "\n  ".join("\n  ".join(d.splitlines()) for d in diffs))
        return False
    note = f" (exit code {codes[0]} on both sides)" if codes[0] else ""
    print(f"{label}: identical: {files} files, {rows} rows{note}")
    return True


def prepare_out(out: Path) -> None:
    for side in ("ref", "current"):
        if (out / side).exists() and any((out / side).iterdir()):
            die(f"{out / side} is not empty (sweeps would resume from it): choose another --keep folder")


def compare_trees(args: argparse.Namespace, tmp: Path) -> bool:
    out = args.keep.resolve() if args.keep else tmp / "out"
    prepare_out(out)
    roots = {"ref": tmp / "ref", "current": REPO}
    for side, rev in (("ref", args.ref), ("current", args.current)):
        if rev is not None:
            print(f"{side}: {rev} = {git('rev-parse', '--short', rev + '^{commit}')}")
            git("worktree", "add", "--detach", str(tmp / side), rev)
            roots[side] = tmp / side
    if args.current is None:
        print(f"current: working tree {REPO}")
    print(f"outputs in {out}")
    for side, root in roots.items():
        check_import(side, root)
    jobs = find_jobs(roots["current"], roots["ref"], args.quick, args.jobs)
    codes = {side: run_side(side, root, out / side, jobs) for side, root in roots.items()}
    results = [report(lbl, out / "ref" / lbl, out / "current" / lbl,
                      (codes["ref"][lbl], codes["current"][lbl])) for lbl, _ in jobs]
    return all(results)


def remove(tmp: Path) -> None:
    for side in ("ref", "current"):
        if (tmp / side).exists():
            subprocess.run(["git", "worktree", "remove", "--force", str(tmp / side)], cwd=REPO)
    shutil.rmtree(tmp, ignore_errors=True)
    subprocess.run(["git", "worktree", "prune"], cwd=REPO)


def main(argv=None) -> int:
    args = parse_args(argv)
    if args.compare_only:
        for folder in args.compare_only:
            if not folder.is_dir():
                die(f"{folder}: no such folder")
        ok = report("compare-only", *args.compare_only)
    else:
        tmp = Path(tempfile.mkdtemp(prefix="same_numbers_"))
        try:
            ok = compare_trees(args, tmp)
        finally:
            remove(tmp)
    print("same numbers" if ok else "NUMBERS DIFFER")
    return 0 if ok else 1


if __name__ == "__main__":
    try:
        sys.exit(main())
    except KeyboardInterrupt:
        print("interrupted: the worktrees and temporary outputs are removed", file=sys.stderr)
        sys.exit(130)
