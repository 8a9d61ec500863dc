"""What a user waits for (issue #38 items 4 and 5), as processes measured in interleaved rounds
(each ratio is of one round's own pair, so a change in the machine's load hits both alike):

- ``drillctl run scenarios/single_friction.yaml`` with its figures against the reference model
  (:mod:`reference_model`, beside this file: the same scenario and controllers, the plant by
  scipy's LSODA), target ≤ 0.4×;
- ``drillctl run ... --no-plots`` against the import floor: a bare process that imports the
  libraries such a run cannot do without (:data:`RUN_FLOOR`: numpy, scipy.linalg, numba, h5py,
  pydantic, yaml, typer; not pandas, not matplotlib), target ≤ 1.2×;
- a failing ``validate`` (an unknown key), what each of tests/scenario/test_bad_inputs.py's ~190
  subprocesses costs, against the floor of what it imports (:data:`VALIDATE_FLOOR`);
- ``drillctl sweep --dry-run`` of the shipped atlas with 10^5 samples, and of 10 grid values ×
  10^6 samples (10^7 points), target ≤ 2 s for 10^5.
"""
from __future__ import annotations

import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
BIN = Path(sys.executable).parent
DRILLCTL = str(BIN / "drillctl")
#: what ``drillctl run --no-plots`` imports that it cannot do without: the arrays, the
#: matrix exponential and Riccati solvers, the compiled kernels, HDF5, the scenario schema and
#: its YAML, the command line
RUN_FLOOR = "import numpy, scipy.linalg, numba, h5py, pydantic, yaml, typer"
#: what ``drillctl validate`` of a scenario cannot do without: the schema, YAML, the command line
VALIDATE_FLOOR = "import pydantic, yaml, typer"
TARGETS = {"run_over_reference": 0.4, "no_plots_over_floor": 1.2, "dry_run_1e5_s": 2.0}

BAD_SCENARIO = (ROOT / "scenarios" / "single_friction.yaml").read_text().replace("omega_d:", "omega_dd:", 1)


#: CPU seconds (user + system) of the last :func:`_timed` process: on a machine shared with
#: other work the wall time also measures the others (and the disk's queue, for fsync)
LAST_CPU = [0.0]


def _timed(cmd: list[str], cwd: Path = ROOT, ok: tuple[int, ...] = (0,)) -> float:
    import resource

    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    t0 = time.perf_counter()
    res = subprocess.run(cmd, cwd=cwd, capture_output=True, text=True)
    wall = time.perf_counter() - t0
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    LAST_CPU[0] = after.ru_utime - before.ru_utime + after.ru_stime - before.ru_stime
    if res.returncode not in ok:
        raise RuntimeError(f"{' '.join(cmd)} failed ({res.returncode}):\n{res.stderr[-2000:]}")
    return wall


def _atlas_file(tmp: Path, n: int, grid: int = 0) -> Path:
    """The shipped atlas with ``n`` samples (and a grid axis of ``grid`` sampling periods)."""
    text = (ROOT / "scenarios" / "sweeps" / "atlas.yaml").read_text()
    text = text.replace("base: ../atlas_base.yaml", f"base: {ROOT / 'scenarios' / 'atlas_base.yaml'}")
    text = text.replace("  n: 10000\n", f"  n: {n}\n")
    if grid:
        periods = [0.005, 0.01, 0.009, 0.0045, 0.003, 0.0025, 0.002, 0.0015, 0.001, 0.0125][:grid]
        text = text.replace("sample:\n", f"max_points: {n * grid}\ngrid:\n  - {{name: Ts, path: Ts, values: "
                                         f"{periods}}}\nsample:\n", 1)
    path = tmp / f"atlas_{n}_{grid}.yaml"
    path.write_text(text)
    return path


def _med(xs) -> float:
    return float(np.median(np.asarray(xs, dtype=float)))


def bench_latency(quick: bool) -> dict:
    rounds = 1 if quick else 5
    keys = ("reference", "run", "run_no_plots", "run_floor", "validate_bad", "validate_floor", "dry_run_1e5",
            "dry_run_1e7")
    t: dict[str, list[float]] = {k: [] for k in keys}
    cpu: dict[str, list[float]] = {k: [] for k in keys}

    def timed(key: str, cmd: list[str], ok: tuple[int, ...] = (0,)) -> None:
        t[key].append(_timed(cmd, ok=ok))
        cpu[key].append(LAST_CPU[0])

    with tempfile.TemporaryDirectory() as tmp:
        tmp = Path(tmp)
        bad = tmp / "bad.yaml"
        bad.write_text(BAD_SCENARIO)
        f5, f7 = _atlas_file(tmp, 100_000), _atlas_file(tmp, 1_000_000, grid=10)
        base = [DRILLCTL, "run", "scenarios/single_friction.yaml", "--no-progress", "--quiet", "--force"]
        _timed(base + ["--out", str(tmp / "warm")])                       # the kernels' cache loaded once
        for _ in range(rounds):
            timed("reference", [sys.executable, str(ROOT / "benchmarks" / "reference_model.py")])
            timed("run", base + ["--out", str(tmp / "sf")])
            timed("run_no_plots", base + ["--out", str(tmp / "sf2"), "--no-plots"])
            timed("run_floor", [sys.executable, "-c", RUN_FLOOR])
            timed("validate_bad", [sys.executable, "-m", "drillctl", "validate", str(bad)], ok=(2,))
            timed("validate_floor", [sys.executable, "-c", VALIDATE_FLOOR])
            timed("dry_run_1e5", [DRILLCTL, "sweep", str(f5), "--dry-run", "--out", str(tmp / "d5")])
            timed("dry_run_1e7", [DRILLCTL, "sweep", str(f7), "--dry-run", "--out", str(tmp / "d7")])
    out = {f"{k}_s": _med(v) for k, v in t.items()}
    out.update({f"{k}_cpu_s": _med(v) for k, v in cpu.items()})
    out["each"], out["each_cpu"] = t, cpu
    pairs = {"run_over_reference": ("run", "reference"), "no_plots_over_floor": ("run_no_plots", "run_floor"),
             "validate_over_floor": ("validate_bad", "validate_floor")}
    for name, (a, b) in pairs.items():
        out[name] = _med([x / y for x, y in zip(t[a], t[b])])
        out[f"{name}_cpu"] = _med([x / y for x, y in zip(cpu[a], cpu[b])])
    out["run_floor"], out["validate_floor"] = RUN_FLOOR, VALIDATE_FLOOR
    out["rounds"] = rounds
    try:
        out["load_after"] = round(os.getloadavg()[0], 2)
    except OSError:
        pass
    return out


def targets(lat: dict) -> dict[str, bool]:
    return {"run_le_0.4x_reference_model": lat["run_over_reference"] <= TARGETS["run_over_reference"],
            "run_no_plots_le_1.2x_import_floor": lat["no_plots_over_floor"] <= TARGETS["no_plots_over_floor"],
            "dry_run_1e5_le_2s": lat["dry_run_1e5_s"] <= TARGETS["dry_run_1e5_s"]}


def rows(lat: dict, row, status) -> None:
    """The table's rows of :func:`bench_latency`."""
    row("drillctl run single_friction vs LSODA reference [s]", f"{lat['run_s']:.2f}",
        f"{lat['reference_s']:.2f} ref", f"{lat['run_over_reference']:.2f}x",
        f"<= 0.4x: {status(lat['run_over_reference'] <= TARGETS['run_over_reference'])}; CPU "
        f"{lat['run_cpu_s']:.2f} vs {lat['reference_cpu_s']:.2f} s, {lat['run_over_reference_cpu']:.2f}x")
    row("drillctl run --no-plots vs import floor [s]", f"{lat['run_no_plots_s']:.2f}",
        f"{lat['run_floor_s']:.2f} floor", f"{lat['no_plots_over_floor']:.2f}x",
        f"<= 1.2x: {status(lat['no_plots_over_floor'] <= TARGETS['no_plots_over_floor'])}; CPU "
        f"{lat['no_plots_over_floor_cpu']:.2f}x (floor: {lat['run_floor']})")
    row("validate of a bad scenario vs its floor [s]", f"{lat['validate_bad_s']:.2f}",
        f"{lat['validate_floor_s']:.2f} floor", f"{lat['validate_over_floor']:.2f}x",
        f"each of test_bad_inputs' subprocesses; CPU {lat['validate_bad_cpu_s']:.2f} s, "
        f"{lat['validate_over_floor_cpu']:.2f}x (floor: {lat['validate_floor']})")
    row("sweep --dry-run, 10^5 / 10^7 points [s]", f"{lat['dry_run_1e5_s']:.2f}", f"{lat['dry_run_1e7_s']:.2f}",
        "", f"10^5 <= 2 s: {status(lat['dry_run_1e5_s'] <= TARGETS['dry_run_1e5_s'])}")


if __name__ == "__main__":
    import json

    res = bench_latency("--quick" in sys.argv)
    print(json.dumps({k: v for k, v in res.items() if k != "each"}, indent=1))
