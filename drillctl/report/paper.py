"""Sections 4.1-4.4: every number of the paper beside the one measured in the traces that
``drillctl run`` wrote for the five shipped scenarios (``make paper``)."""
from __future__ import annotations

from pathlib import Path

import numpy as np

from ..core.metrics import SETTLE_TOL, peak_to_peak, settling_time
from ..core.plant import Plant
from ..core.simulate import Trace
from .markdown import Row, fmt, update_block, yes

__all__ = ["SCENARIOS", "BEGIN", "END", "paper_rows", "load_runs", "update_readme"]

SCENARIOS = ("single_friction", "friction_noise_g1", "friction_noise_g200", "step_friction", "two_frictions")
BEGIN, END = "<!-- paper-table:begin -->", "<!-- paper-table:end -->"
_TABLE1 = Plant()


def _at(tr: Trace, t: float, arr: np.ndarray) -> float:
    return float(arr[int(np.argmin(np.abs(tr.t - t)))])


def _rows_41(sf: dict[str, Trace], plant: Plant) -> list[Row]:
    a, q = sf["adaptive"], sf["lqg"]
    return [
        Row("4.1", "Jx(8 s) adaptive / LQG", "91.73 / 105.5",
            f"{fmt(a.Jx[-1])} / {fmt(q.Jx[-1])}", ""),
        Row("4.1", "adaptive better than LQG by", "13 %",
            f"{fmt(100 * (1 - a.Jx[-1] / q.Jx[-1]), 2)} %", yes(a.Jx[-1] < q.Jx[-1])),
        Row("4.1", "Eu adaptive / LQG [J]", "≈ 88 000 / ≈ 83 000",
            f"{fmt(a.Eu[-1])} / {fmt(q.Eu[-1])}", ""),
        Row("4.1", f"adaptive on the reference (every \\|ε_φ\\| < {SETTLE_TOL} rad) from", "about 2 s",
            f"{fmt(settling_time(a, plant.n_bodies), 3)} s", ""),
    ]


def _rows_42(g1: dict[str, Trace], g200: dict[str, Trace], plant: Plant) -> list[Row]:
    a1, a200 = g1["adaptive"], g200["adaptive"]
    n = plant.n_bodies
    bounded = max(np.max(np.abs(tr.eps[tr.t >= 3.0, :n])) for tr in (a1, a200))
    return [
        Row("4.2", "Jx(8 s) adaptive, g = 1 / g = 200 N²m²", "91.3 / 101.3",
            f"{fmt(a1.Jx[-1])} / {fmt(a200.Jx[-1])}", yes(a1.Jx[-1] < a200.Jx[-1])),
        Row("4.2", "errors stay bounded (max \\|ε_φ\\| after 3 s, g = 200)", "bounded",
            f"{fmt(bounded, 3)} rad", yes(bool(np.isfinite(bounded) and bounded < 1.0))),
    ]


def _rows_43(st: dict[str, Trace], plant: Plant) -> list[Row]:
    a, q = st["adaptive"], st["lqg"]
    ud = a.u[-1]          # the adaptive run has settled: u(T) = u_d
    late = (a.t >= 1.0) & (a.t < 1.5)
    later = (a.t >= 1.5) & (a.t < 3.0)
    du = np.abs(a.u - ud)
    t1 = float(a.t[late][np.argmax(du[late])])
    t2 = float(a.t[later][np.argmax(du[later])])
    settle = settling_time(a, plant.n_bodies, after=1.0)
    osc0, osc_last = peak_to_peak(q, 0), peak_to_peak(q, plant.n_bodies - 1)
    return [
        Row("4.3", "Jx(9 s) adaptive / LQG", "82.25 / 90.28",
            f"{fmt(a.Jx[-1])} / {fmt(q.Jx[-1])}", yes(a.Jx[-1] < q.Jx[-1])),
        Row("4.3", f"LQG after the switch: peak-to-peak error body 0 / body {plant.n_bodies - 1}, last 2 s",
            "≈ 0.4 / 0.7 rad (undamped)", f"{fmt(osc0, 3)} / {fmt(osc_last, 3)} rad", yes(osc0 > 0.1)),
        Row("4.3", f"adaptive errors → 0 after the switch (\\|ε_φ\\| < {SETTLE_TOL} rad)",
            "≈ 3 s after", f"{fmt(settle - 1.0, 3)} s after", yes(np.isfinite(settle))),
        Row("4.3", "Eu adaptive / LQG [J]", "≈ 95 300 / ≈ 93 400",
            f"{fmt(a.Eu[-1])} / {fmt(q.Eu[-1])}", ""),
        Row("4.3", "adaptive control peaks (max \\|u − u(T)\\| in [1, 1.5) s and [1.5, 3) s)",
            "≈ 1.05 s and ≈ 2.1 s", f"{fmt(t1, 3)} s and {fmt(t2, 3)} s", ""),
    ]


def _rows_44(tf: dict[str, Trace], plant: Plant) -> list[Row]:
    a = tf["adaptive"]
    flat = a.Jx[-1] - _at(a, 2.0, a.Jx)
    late = a.t >= 2.5
    du = float(np.max(np.abs(a.u[late] - a.u[-1])))
    k = int(np.argmax(np.abs(a.eps[:, 0])))
    return [
        Row("4.4", "Jx(15 s) adaptive", "96.04", fmt(a.Jx[-1]), ""),
        Row("4.4", "Jx constant after the transient: Jx(15 s) − Jx(2 s)", "≈ 0",
            fmt(flat, 3), yes(flat < 1e-2 * a.Jx[-1])),
        Row("4.4", "control constant from 2.5 s: max \\|u(t) − u(15 s)\\|, t ≥ 2.5 s "
            "(constant on the figure's scale: < 1 % of u_max)", "constant",
            f"{fmt(du, 3)} V", yes(du < 0.01 * plant.u_max)),
        Row("4.4", "body-0 error peak", "≈ 2.4 rad near 0.8 s",
            f"{fmt(abs(a.eps[k, 0]), 3)} rad at {fmt(a.t[k], 3)} s", ""),
    ]


def paper_rows(runs: dict[str, dict[str, Trace]], plants: dict[str, Plant] | None = None) -> list[Row]:
    """Rows of the table; ``runs[scenario][controller]`` are the traces of each scenario and
    ``plants[scenario]`` its simulated plant (default: Table 1)."""
    plants = plants or {}

    def plant(name: str) -> Plant:
        return plants.get(name, _TABLE1)

    rows: list[Row] = []
    if runs.get("single_friction"):
        rows += _rows_41(runs["single_friction"], plant("single_friction"))
    if runs.get("friction_noise_g1") and runs.get("friction_noise_g200"):
        rows += _rows_42(runs["friction_noise_g1"], runs["friction_noise_g200"], plant("friction_noise_g200"))
    if runs.get("step_friction"):
        rows += _rows_43(runs["step_friction"], plant("step_friction"))
    if runs.get("two_frictions"):
        rows += _rows_44(runs["two_frictions"], plant("two_frictions"))
    return rows


def vouch(folder: Path, shipped: Path) -> str:
    """Why the run in ``folder`` cannot stand for the shipped scenario ``shipped`` ("" if it
    can): its run.json must exist, record no --set overrides, and hash the same resolved
    scenario as the shipped file resolves to today."""
    import json

    from ..provenance import sha256_text
    from ..scenario import load_scenario

    try:
        meta = json.loads((folder / "run.json").read_text())
    except (OSError, ValueError):
        return "no run.json (written by an older drillctl, or not by drillctl run)"
    if meta.get("overrides"):
        return f"run with --set {' '.join(meta['overrides'])}"
    if not shipped.is_file():
        return f"{shipped} is missing"
    if meta.get("scenario_sha256") != sha256_text(load_scenario(shipped).to_yaml()):
        return f"its scenario differs from {shipped} as it is now"
    return ""


def load_runs(results: Path, scenarios: Path = Path("scenarios")
              ) -> tuple[dict[str, dict[str, Trace]], dict[str, Plant], dict[str, str]]:
    """The traces of each of :data:`SCENARIOS` found under ``results/<scenario>/traces.h5`` that
    are runs of the shipped ``scenarios/<scenario>.yaml`` (:func:`vouch`), the plant each was
    simulated on, and why each other run found there was refused."""
    from ..io.traces import load_traces
    from ..runner import scenario_of

    runs, plants, refused = {}, {}, {}
    for name in SCENARIOS:
        folder = Path(results) / name
        if not (folder / "traces.h5").exists():
            continue
        why = vouch(folder, Path(scenarios) / f"{name}.yaml")
        if why:
            refused[name] = why
            continue
        runs[name] = load_traces(folder / "traces.h5")
        plants[name] = scenario_of(folder / "traces.h5").plant.build()
    return runs, plants, refused


def update_readme(readme: Path, table: str) -> bool:
    """Replace the block between the paper-table markers; returns whether it changed."""
    return update_block(readme, table, BEGIN, END)
