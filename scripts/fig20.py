#!/usr/bin/env python3
"""Fig 20: a schematic of the refined string of Section 4.7, both readings, for m elements
(docs/img/fig20_refined.png). Each body is a disc whose area is its inertia; springs join
neighbours; the model's bodies (where the controller's state is measured) are marked.

  scripts/fig20.py [--elements 3] [--out docs/img/fig20_refined.png]
"""
from __future__ import annotations

import argparse
from pathlib import Path

import numpy as np
from matplotlib.figure import Figure

from drillctl.figures.common import save_png
from drillctl.plant.chain import Plant
from drillctl.plant.refined import refine

REPO = Path(__file__).resolve().parent.parent


def _draw(ax, r, title: str) -> None:
    inertias = np.asarray(r.plant.inertias)
    comp = np.concatenate([[0.0], np.cumsum([1 / k for k in r.plant.stiffness])])
    x = comp / comp[-1]                                     # position along the compliance
    ax.plot(x, np.zeros_like(x), color="0.5", lw=1.5, zorder=1)
    size = 900 * inertias / inertias.max()
    measured = set(r.node_of_body)
    ax.scatter(x, np.zeros_like(x), s=np.maximum(size, 25), c=["C3" if i in measured else "C0"
                                                               for i in range(len(x))], zorder=2)
    for b, node in enumerate(r.node_of_body):
        ax.annotate(f"body {b}" + (" (motor)" if b == 0 else " (bit)" if b == len(r.node_of_body) - 1 else ""),
                    (x[node], 0), xytext=(0, 16), textcoords="offset points", ha="center", fontsize=8)
    for frac in (1 / 3, 2 / 3):
        ax.axvline(frac, color="C3", lw=0.6, ls=":")
    ax.set_title(title, fontsize=9)
    ax.set_ylim(-1, 1)
    ax.set_yticks([])
    ax.set_xlim(-0.05, 1.05)
    ax.set_xlabel("position along the string (share of the compliance between I0 and I3)", fontsize=8)


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--elements", type=int, default=3)
    ap.add_argument("--out", type=Path, default=REPO / "docs" / "img" / "fig20_refined.png")
    a = ap.parse_args()
    Q = np.diag([1.0] * 8 + [0.0])
    fig = Figure(figsize=(9, 4.2))
    axes = fig.subplots(3, 1)
    _draw(axes[0], refine(Plant(), 1, "segments", Q), "the 4-body model (Table 1) = m = 1 of both readings")
    _draw(axes[1], refine(Plant(), a.elements, "segments", Q),
          f"segments, m = {a.elements}: every spring split in m, {3 * a.elements - 1} interior nodes")
    _draw(axes[2], refine(Plant(), a.elements, "shaft", Q),
          f"shaft, m = {a.elements}: I1-k2-I2 split in m elements, k1 and k3 kept")
    fig.suptitle("Fig 20: the refined string; red = where the controller's 4-body state is measured",
                 fontsize=10)
    fig.subplots_adjust(left=0.03, right=0.98, top=0.88, bottom=0.09, hspace=1.1)
    print(save_png(fig, a.out))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
