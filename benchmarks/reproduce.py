"""``make reproduce`` timed from scratch (no results yet) in a scratch copy of the tree, the way
``bench_paper`` times ``make paper``; and its row of the benchmark table. Target: the full
report with every figure in under 2 minutes on the bench machine."""
from __future__ import annotations

import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
TARGET_S = 120.0


def bench_reproduce(jobs: int = 2) -> dict:
    """Wall time of ``make reproduce JOBS=<jobs>`` and of ``drillctl reproduce --quick`` (the CI
    run), each from an empty results folder, in a scratch tree (Makefile, pyproject.toml,
    scenarios/, results/reference/ and a link to the venv)."""
    with tempfile.TemporaryDirectory() as tmp:
        tmp = Path(tmp)
        for f in ("Makefile", "pyproject.toml"):
            shutil.copy2(ROOT / f, tmp / f)
        shutil.copytree(ROOT / "scenarios", tmp / "scenarios")
        shutil.copytree(ROOT / "results" / "reference", tmp / "results" / "reference")
        (tmp / ".venv").symlink_to(Path(sys.prefix))
        out = {}
        for key, cmd in (("wall_s", ["make", "-s", "-o", ".venv/.installed", "reproduce", f"JOBS={jobs}"]),
                         ("quick_wall_s", [str(Path(sys.prefix) / "bin" / "drillctl"), "reproduce", "--quick",
                                           "--jobs", str(jobs)])):
            t0 = time.perf_counter()
            proc = subprocess.run(cmd, cwd=tmp, capture_output=True, text=True)
            out[key] = time.perf_counter() - t0
            out[key.replace("wall_s", "rc")] = proc.returncode
    return out


def reproduce_row(res: dict, row) -> None:
    """The table row of :func:`bench_reproduce`'s result (``res["reproduce"]``), if any."""
    m = res.get("reproduce")
    if m:
        ok = m["wall_s"] <= TARGET_S and m["rc"] == 0
        row("make reproduce JOBS=2 (every study) [s]", f"{m['wall_s']:.1f}", "", "",
            f"<= {TARGET_S:.0f} s: {'MET' if ok else 'MISSED'} (exit {m['rc']}); "
            f"reproduce --quick {m['quick_wall_s']:.1f} s (exit {m['quick_rc']})")
