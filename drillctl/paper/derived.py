"""Figures the report draws from the vouched studies' traces (``make:`` in
``scenarios/paper/claims.yaml``): the friction characteristics of a scenario (Figs 3, 10, 13),
the friction torque of the Section 4.2 runs (Fig 7), and the adaptive runs of g = 1 and
g = 200 overlaid (Figs 8-9, as ``make paper``'s ``drillctl compare``)."""
from __future__ import annotations

import shutil
import tempfile
from pathlib import Path

from .evidence_runs import RunData
from .table import FigureEntry

__all__ = ["MAKERS", "draw"]


def _g(run: RunData) -> str:
    return f"g = {run.scenario.noise.variance:g} N²m²"


def friction_laws(fig: FigureEntry, runs: list[RunData], path: Path) -> Path:
    from ..figures.friction import plot_friction_laws

    run = runs[0]
    problem = run.scenario.to_problem()
    laws = []
    for j, fr in enumerate(problem.frictions):
        for k, (t0, law) in enumerate(zip(fr.t_starts, fr.laws)):
            label = (f"T{j + 1} (body {fr.body})" if len(problem.frictions) > 1
                     else f"T{k + 1}" if len(fr.laws) > 1 else "T_F")
            laws.append((label + (f", t ≥ {t0:g} s" if len(fr.laws) > 1 else ""), law))
    return plot_friction_laws(laws, problem.omega_d, path,
                              f"Fig {fig.fig}: friction characteristics, {run.scenario.name}")


def friction_torque(fig: FigureEntry, runs: list[RunData], path: Path) -> Path:
    from ..figures.friction import plot_friction_torque

    series = {f"adaptive, {_g(r)}": (r.traces["adaptive"].t, r.traces["adaptive"].f[:, 0]) for r in runs}
    return plot_friction_torque(series, path, f"Fig {fig.fig}: measured friction torque, adaptive LQR")


def overlay_adaptive(fig: FigureEntry, runs: list[RunData], path: Path) -> Path:
    from ..figures.run import plot_one

    merged = {f"adaptive, {_g(r)}": r.traces["adaptive"] for r in runs}
    with tempfile.TemporaryDirectory(dir=path.parent) as tmp:       # only the figure asked for
        plot_one(fig.file, merged, runs[0].plant, tmp, f"Figs 8-9: adaptive, {' vs '.join(_g(r) for r in runs)}")
        shutil.move(str(Path(tmp) / fig.file), path)
    return path


MAKERS = {"friction_laws": friction_laws, "friction_torque": friction_torque, "overlay_adaptive": overlay_adaptive}


def draw(fig: FigureEntry, runs: list[RunData], out_dir: Path) -> Path:
    """Draw ``fig`` from ``runs`` (one per study it names) into ``out_dir/fig<NN>.png``."""
    return MAKERS[fig.make](fig, runs, Path(out_dir) / f"fig{fig.fig.zfill(2)}.png")
