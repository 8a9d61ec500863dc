"""Figures of the Section 4.5 spectrum study (Figs 16-17) from its tidy table (see :mod:`.common`)."""
from __future__ import annotations

from pathlib import Path

import pandas as pd
from matplotlib.figure import Figure
from matplotlib.lines import Line2D

from .common import save_png, short_title

__all__ = ["plot_spectrum", "plot_ratio"]

_STYLE = {"adaptive": ("C0", "-", "o", 3), "lqg": ("C3", "--", "s", 2)}
_UNITS = {"phi": ("\\varphi", "rad"), "dphi": ("\\dot\\varphi", "rad/s")}


def _style(name: str, i: int):
    return _STYLE.get(name, (f"C{(i + 4) % 10}", ":", "^", 1))


def _log_log(ax, y: pd.Series) -> None:
    """Both axes log-scaled, when there is a positive value to draw; else (every run of the study
    failed) linear axes that say so: matplotlib cannot log-scale an empty axis."""
    if (pd.to_numeric(y, errors="coerce") > 0).any():
        ax.set_xscale("log")
        ax.set_yscale("log")
    else:
        ax.text(0.5, 0.5, "no value: every run failed (see summary.csv)", ha="center", va="center",
                transform=ax.transAxes, color="red")


def plot_spectrum(tidy: pd.DataFrame, body: int, path: str | Path, title: str,
                  residual_max: float) -> Path:
    """Amplitude of φ_body and φ̇_body against frequency, log-log, one line per controller;
    fits with a relative residual above ``residual_max`` (not a steady sinusoid) are drawn as
    open markers and counted in the legend."""
    fig = Figure(figsize=(10, 4.2))
    axes = fig.subplots(1, 2)
    df = tidy[tidy["body"] == body]
    for ax, q in zip(axes, ("phi", "dphi")):
        sym, unit = _UNITS[q]
        handles = []
        for i, (name, g) in enumerate(df[df["quantity"] == q].groupby("controller", sort=False)):
            color, ls, marker, z = _style(name, i)
            g = g.sort_values("frequency")
            ax.plot(g["frequency"], g["amplitude"], color=color, ls=ls, lw=1.4, zorder=z)
            bad = g["rel_residual"] > residual_max
            ax.plot(g["frequency"][~bad], g["amplitude"][~bad], ls="none", marker=marker, ms=3.5,
                    color=color, zorder=z)
            ax.plot(g["frequency"][bad], g["amplitude"][bad], ls="none", marker=marker, ms=6,
                    mfc="none", mec=color, zorder=z)
            label = name + (f" ({int(bad.sum())} not steady)" if bad.any() else "")
            handles.append(Line2D([], [], color=color, ls=ls, marker=marker, ms=4, label=label))
        _log_log(ax, df.loc[df["quantity"] == q, "amplitude"])
        ax.set_xlabel("forcing frequency $f$ [Hz]")
        ax.set_ylabel(f"amplitude of ${sym}_{body}$ [{unit}]")
        ax.grid(True, which="both", alpha=0.3)
        ax.legend(handles=handles, fontsize=8,
                  title=f"open: residual > {residual_max:g}" if any("not steady" in h.get_label()
                                                                    for h in handles) else None,
                  title_fontsize=7)
    fig.suptitle(short_title(title), fontsize=10)
    fig.subplots_adjust(left=0.08, right=0.98, bottom=0.13, top=0.88, wspace=0.25)
    return save_png(fig, path)


def plot_ratio(ratios: pd.DataFrame, path: str | Path, title: str, num: str, den: str) -> Path:
    """amplitude(num)/amplitude(den) of φ̇_b against frequency, one line per body (above 1:
    ``den`` damps better; in steady state the ratios of φ_b are the same)."""
    fig = Figure(figsize=(6.4, 4.4))
    ax = fig.subplots()
    g = ratios[ratios["quantity"] == "dphi"]
    for body, gb in g.groupby("body"):
        gb = gb.sort_values("frequency")
        ax.plot(gb["frequency"], gb["ratio"], marker=".", ms=3, lw=1.2, label=f"body {body}")
    ax.axhline(1.0, color="k", lw=0.8)
    _log_log(ax, g["ratio"])
    ax.set_xlabel("forcing frequency $f$ [Hz]")
    ax.set_ylabel(f"amplitude of $\\dot\\varphi_b$: {num} / {den} [-]")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=8)
    ax.set_title(short_title(title), fontsize=10)
    fig.subplots_adjust(left=0.13, right=0.97, bottom=0.12, top=0.91)
    return save_png(fig, path)
