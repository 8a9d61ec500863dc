"""Mutation check (``make mutants``): applies each bug of ``scripts/mutants.yaml``, one at a
time, to a scratch copy of the repository, runs the tests that cover the mutated file, and
prints which mutants the tests killed and which survived, and the kill rate.

The copy holds the files git knows of (``git ls-files``: tracked, and untracked but not
ignored), as the working tree has them, or with ``--ref REV`` as commit REV has them. It is
what the tests import: they run from the copy's root with the copy first on PYTHONPATH (the
virtualenv's editable install points at the repository; the script checks that
``drillctl.__file__`` lies inside the copy); a mutated kernels.py is compiled by numba there.

Before the mutants, the selected tests run once on the unmutated copy: a test that fails there
would "kill" every mutant. A mutant whose original text is not found exactly once in its file
is reported ``stale`` (the list needs updating), never skipped silently.

Exit status: 0 when every mutant was killed, 1 when one survived or is stale, 2 when the
unmutated copy fails its tests (or the copy is not what is imported).

    python scripts/mutants.py                 # every mutant
    python scripts/mutants.py --only seed-bound --only deviation-sign
    python scripts/mutants.py --ref HEAD      # the committed code, not the working tree
    python scripts/mutants.py --list
"""
from __future__ import annotations

import argparse
import io
import os
import shutil
import subprocess
import sys
import tarfile
import tempfile
import time
from dataclasses import dataclass
from pathlib import Path

import yaml

ROOT = Path(__file__).resolve().parents[1]
LIST = Path(__file__).with_name("mutants.yaml")
PYTEST = ["-m", "pytest", "-q", "-x", "-p", "no:cacheprovider"]
KEYS = {"id", "file", "original", "mutant", "tests", "why"}


@dataclass(frozen=True)
class Mutant:
    id: str
    file: str
    original: str
    mutant: str
    tests: tuple[str, ...]
    why: str = ""


def load(path: Path = LIST) -> list[Mutant]:
    """The mutants of ``path``; ValueError for a malformed entry or a repeated id."""
    entries = yaml.safe_load(path.read_text(encoding="utf-8"))
    if not isinstance(entries, list):
        raise ValueError(f"{path}: a list of mutants expected")
    out, seen = [], set()
    for i, e in enumerate(entries):
        if not isinstance(e, dict) or not {"id", "file", "original", "mutant", "tests"} <= set(e) or set(e) - KEYS:
            raise ValueError(f"{path}: entry {i}: keys {sorted(KEYS)} expected (why optional), got {e!r}")
        if e["id"] in seen:
            raise ValueError(f"{path}: id {e['id']!r} given twice")
        if e["original"] == e["mutant"]:
            raise ValueError(f"{path}: {e['id']}: the mutant is the original text")
        tests = e["tests"] if isinstance(e["tests"], list) else [e["tests"]]
        if not tests:
            raise ValueError(f"{path}: {e['id']}: no tests")
        seen.add(e["id"])
        out.append(Mutant(str(e["id"]), str(e["file"]), str(e["original"]), str(e["mutant"]),
                          tuple(map(str, tests)), " ".join(str(e.get("why", "")).split())))
    return out


def copy_tree(dest: Path, ref: str | None) -> None:
    """The repository's files into ``dest``: the working tree's (``git ls-files``), or commit ``ref``'s."""
    if ref:
        data = subprocess.run(["git", "archive", "--format=tar", ref], cwd=ROOT, check=True,
                              capture_output=True).stdout
        with tarfile.open(fileobj=io.BytesIO(data)) as tar:
            if hasattr(tarfile, "data_filter"):
                tar.extractall(dest, filter="data")
            else:                                           # Python < 3.10.12: git's own archive
                tar.extractall(dest)
        return
    names = subprocess.run(["git", "ls-files", "-z", "--cached", "--others", "--exclude-standard"], cwd=ROOT,
                           check=True, capture_output=True).stdout.decode().split("\0")
    for name in filter(None, names):
        src = ROOT / name
        if not src.is_file():                   # deleted in the working tree, or a submodule
            continue
        (dest / name).parent.mkdir(parents=True, exist_ok=True)
        shutil.copy2(src, dest / name)


def environment(copy: Path) -> dict[str, str]:
    env = dict(os.environ)
    env["PYTHONPATH"] = os.pathsep.join([str(copy), *filter(None, [env.get("PYTHONPATH")])])
    env.pop("PYTHONSAFEPATH", None)
    return env


def check_import(copy: Path, env: dict[str, str]) -> str | None:
    """None when the copy's drillctl is what the tests import, else why not."""
    res = subprocess.run([sys.executable, "-c", "import drillctl; print(drillctl.__file__)"], cwd=copy, env=env,
                         capture_output=True, text=True)
    if res.returncode != 0:
        return f"import drillctl failed in the copy:\n{res.stderr}"
    where = Path(res.stdout.strip()).resolve()
    if copy.resolve() not in where.parents:
        return f"drillctl is imported from {where}, not from the copy {copy}"
    return None


def run_tests(copy: Path, env: dict[str, str], tests: tuple[str, ...], timeout: float) -> tuple[int | None, str]:
    """pytest on ``tests`` in the copy: (return code or None on a timeout, the output)."""
    try:
        res = subprocess.run([sys.executable, *PYTEST, *tests], cwd=copy, env=env, capture_output=True,
                             text=True, timeout=timeout, stdin=subprocess.DEVNULL)
    except subprocess.TimeoutExpired as err:
        out = err.stdout.decode(errors="replace") if isinstance(err.stdout, bytes) else (err.stdout or "")
        return None, out
    return res.returncode, res.stdout + res.stderr


def first_failure(output: str) -> str:
    """The first FAILED/ERROR line of pytest's summary (what killed the mutant)."""
    for line in output.splitlines():
        if line.startswith(("FAILED ", "ERROR ")):
            return line.split(" - ")[0]
    return (output.strip().splitlines() or ["?"])[-1][:100]


def judge(m: Mutant, copy: Path, env: dict[str, str], timeout: float, verbose: bool) -> tuple[str, str, float]:
    """Apply ``m`` to the copy, run its tests, restore the file: (status, what decided it, seconds)."""
    path = copy / m.file
    text = path.read_text(encoding="utf-8") if path.is_file() else None
    count = text.count(m.original) if text is not None else 0
    if text is None or count != 1:
        why = "file not found" if text is None else \
            ("original text not found" if count == 0 else f"original text found {count} times")
        return "stale", why, 0.0
    path.write_text(text.replace(m.original, m.mutant), encoding="utf-8")
    t0 = time.monotonic()
    try:
        rc, out = run_tests(copy, env, m.tests, timeout)
    finally:
        path.write_text(text, encoding="utf-8")
    dt = time.monotonic() - t0
    if verbose:
        print(out)
    if rc is None:
        return "killed", f"timeout after {timeout:.0f} s", dt
    if rc == 0:
        return "SURVIVED", f"{', '.join(m.tests)} pass", dt
    if rc == 5:
        return "stale", "no test collected", dt
    return "killed", first_failure(out), dt


def summary(mutants: list[Mutant], rows: list[tuple[str, str, float]]) -> int:
    """Print the kill rate; the exit status (1 when a mutant survived or is stale)."""
    killed = sum(r[0] == "killed" for r in rows)
    survived = [m.id for m, r in zip(mutants, rows) if r[0] == "SURVIVED"]
    stale = [m.id for m, r in zip(mutants, rows) if r[0] == "stale"]
    judged = killed + len(survived)
    rate = f"{100.0 * killed / judged:.0f} %" if judged else "n/a"
    print(f"\nkilled {killed} / {judged} ({rate}); survived {len(survived)}"
          f"{': ' + ', '.join(survived) if survived else ''}; stale {len(stale)}"
          f"{': ' + ', '.join(stale) if stale else ''}")
    return 1 if survived or stale else 0


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--only", action="append", default=[], metavar="ID", help="this mutant only (repeatable)")
    ap.add_argument("--ref", help="copy commit REF (git archive) instead of the working tree")
    ap.add_argument("--list", action="store_true", help="list the mutants and exit")
    ap.add_argument("--timeout", type=float, default=600.0, help="seconds per test run (a timeout kills)")
    ap.add_argument("--keep", action="store_true", help="keep the scratch copy (its path is printed)")
    ap.add_argument("-v", "--verbose", action="store_true", help="print pytest's output of each run")
    args = ap.parse_args(argv)

    mutants = load()
    if args.list:
        for m in mutants:
            print(f"{m.id:32} {m.file:34} {m.why}")
        return 0
    if unknown := set(args.only) - {m.id for m in mutants}:
        ap.error(f"no mutant {', '.join(sorted(unknown))} in {LIST.name}")
    if args.only:
        mutants = [m for m in mutants if m.id in args.only]

    tmp = Path(tempfile.mkdtemp(prefix="drillctl-mutants-"))
    copy = tmp / "repo"
    copy.mkdir()
    try:
        copy_tree(copy, args.ref)
        env = environment(copy)
        if why := check_import(copy, env):
            print(f"mutants: {why}", file=sys.stderr)
            return 2
        print(f"mutants: {len(mutants)} from {LIST.relative_to(ROOT)}, on a copy of "
              f"{args.ref or 'the working tree'} in {copy}", flush=True)

        # the unmutated copy first: each file's tests must pass before a failure means anything
        baseline = tuple(dict.fromkeys(t for m in mutants for t in m.tests))
        t0 = time.monotonic()
        rc, out = run_tests(copy, env, baseline, args.timeout)
        if rc != 0:
            print(out[-6000:])
            print(f"mutants: the tests fail on the unmutated copy ({first_failure(out)}): fix that first",
                  file=sys.stderr)
            return 2
        print(f"unmutated: {len(baseline)} test selections pass ({time.monotonic() - t0:.0f} s)\n", flush=True)

        rows = []
        width = max(len(m.id) for m in mutants)
        for m in mutants:
            rows.append(judge(m, copy, env, args.timeout, args.verbose))
            print(f"{m.id:{width}}  {rows[-1][0]:8}  {rows[-1][2]:5.1f} s  {m.file}: {rows[-1][1]}", flush=True)
        return summary(mutants, rows)
    finally:
        if args.keep:
            print(f"the copy: {copy}")
        else:
            shutil.rmtree(tmp, ignore_errors=True)


if __name__ == "__main__":
    sys.exit(main())
