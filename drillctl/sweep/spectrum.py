"""The Section 4.5 study file (``kind: spectrum``): a sweep over the forcing frequency.

The file names a base scenario whose ``friction[friction].stages[stage]`` is a ``kind:
sinusoid`` torque, the frequencies, and how steady state is reached. It runs as a sweep (so
it is parallel, resumable and runs on Dask): :meth:`SpectrumSpec.to_sweep` gives the points,
one per frequency, each with its own duration: ``settle`` seconds, then the measurement window
of whole periods (``periods``, more when they last less than ``min_window``). Each point's
summary rows get the steady-state amplitudes of :mod:`drillctl.studies.spectrum`;
:func:`write_spectrum` writes the tidy table, the ratios and the figures.
"""
from __future__ import annotations

import math
from pathlib import Path
from typing import Annotated, Any, Literal

import numpy as np
from pydantic import Field, model_validator

from ..scenario.models import MAX_DESCRIPTION, MAX_SEED
from ..scenario.yamlfile import FILE_NAME, StrictModel
from .spec import AxisSpec, SweepSpec, ZipSpec

__all__ = ["FrequencySpec", "SpectrumFigure", "SpectrumSpec", "write_spectrum"]

PosFloat = Annotated[float, Field(gt=0, allow_inf_nan=False)]


class FrequencySpec(StrictModel):
    """``num`` frequencies from ``start`` to ``stop`` [Hz], both included, evenly spaced on a
    log (default) or linear scale; or an explicit list ``values``."""

    start: PosFloat | None = Field(None, description="lowest frequency [Hz]")
    stop: PosFloat | None = Field(None, description="highest frequency [Hz]")
    num: Annotated[int, Field(ge=1, le=10_000)] | None = Field(None, description="how many frequencies")
    spacing: Literal["log", "linear"] = Field("log", description="even spacing on a log or a linear scale")
    values: list[PosFloat] | None = Field(None, min_length=1, description="the frequencies [Hz]")

    @model_validator(mode="after")
    def _one_of(self):
        ranged = (self.start, self.stop, self.num)
        if self.values is not None:
            if any(v is not None for v in ranged):
                raise ValueError("give either values or start, stop and num")
        elif any(v is None for v in ranged):
            raise ValueError("give start, stop and num (or values)")
        elif self.stop < self.start:
            raise ValueError(f"stop {self.stop} < start {self.start}")
        points = self.points()
        twice = sorted({f for f in points if points.count(f) > 1})
        if twice:      # one point each: the same frequency twice would be the same point
            what = "values" if self.values is not None else f"start {self.start}, stop {self.stop}, num {self.num}"
            raise ValueError(f"{what}: the frequencies must differ (to 12 significant digits), "
                             f"{', '.join(f'{f:g}' for f in twice)} Hz comes more than once")
        return self

    def points(self) -> list[float]:
        """The frequencies [Hz], rounded to 12 significant digits (they are part of point ids)."""
        if self.values is not None:
            raw = np.asarray(self.values, dtype=float)
        elif self.spacing == "log":
            raw = np.geomspace(self.start, self.stop, self.num)
        else:
            raw = np.linspace(self.start, self.stop, self.num)
        return [float(f"{v:.12g}") for v in raw]


class SpectrumFigure(StrictModel):
    """A figure of amplitude against frequency (log-log) for one body: two panels, φ_b and
    φ̇_b, one line per controller; fits whose residual exceeds the study's ``residual_max``
    are open markers."""

    file: str = Field(..., pattern=FILE_NAME[:-1] + r"\.png$", description="PNG file in the output folder")
    body: Annotated[int, Field(ge=0)] = Field(..., description="the body whose phi and dphi it shows")
    title: str = Field("", description="default: the study's description")


class SpectrumSpec(StrictModel):
    """Section 4.5: steady-state amplitude spectra under a sinusoidal torque."""

    kind: Literal["spectrum"] = Field(..., description="selects the spectrum study (Section 4.5)")
    name: str | None = Field(None, pattern=FILE_NAME, description="default: the file's stem")
    description: str = Field("", max_length=MAX_DESCRIPTION, description="figure titles")
    base: str = Field(..., min_length=1, description="base scenario, relative to this file")
    friction: Annotated[int, Field(ge=0)] = Field(0, description="the friction entry with the sinusoid")
    stage: Annotated[int, Field(ge=0)] = Field(0, description="its stage of kind sinusoid")
    controllers: list[str] | None = Field(None, min_length=1, description="default: all of the base's")
    set: dict[str, Any] = Field(default_factory=dict, description="dotted field -> value for every point")
    frequencies: FrequencySpec = Field(..., description="the forcing frequencies, one point each")
    amplitude: PosFloat | None = Field(None, description="[N m]; default: the base scenario's")
    settle: PosFloat = Field(..., description="time before the measurement window [s]")
    periods: Annotated[int, Field(ge=1, le=10_000)] = Field(..., description="whole periods measured")
    min_window: float = Field(0.0, ge=0, allow_inf_nan=False,
                              description="measure more whole periods until the window is this long [s]")
    residual_max: PosFloat = Field(0.01, description="fits with a larger relative residual are marked")
    ratio: list[str] = Field(["lqg", "adaptive"], max_length=2,
                             description="ratio.csv and ratio.png: amplitude of the first / the second "
                                         "controller; [] for none")
    figures: list[SpectrumFigure] = Field(default_factory=list,
                                          description="amplitude-vs-frequency figures, one per body named")
    seed: Annotated[int, Field(ge=0, le=MAX_SEED)] = Field(0, description="the points' noise seeds derive from it")

    @model_validator(mode="after")
    def _ratio(self):
        if len(self.ratio) == 1 or (len(self.ratio) == 2 and self.ratio[0] == self.ratio[1]):
            raise ValueError("ratio: name two different controllers, or [] for no ratio")
        return self

    @property
    def path(self) -> str:
        """The scenario field the frequency axis sets."""
        return f"friction.{self.friction}.stages.{self.stage}.frequency"

    def window(self, f: float) -> tuple[int, float]:
        """(whole periods measured, window length [s]) at frequency ``f`` [Hz]."""
        n = max(self.periods, int(math.ceil(self.min_window * f - 1e-9)))
        return n, n / f

    def set_by(self) -> dict[str, str]:
        """Scenario path -> the key of this file that sets it for every point."""
        out = {self.path: "frequencies", "duration": "settle/periods", "noise.seed": "seed"}
        if self.amplitude is not None:
            out[f"friction.{self.friction}.stages.{self.stage}.amplitude"] = "amplitude"
        return out

    def to_sweep(self, Ts: float) -> SweepSpec:
        """The sweep that runs the study at sampling period ``Ts`` [s]: one point per frequency,
        zipped with its duration (``settle`` + the window, up to a whole sample), the start of
        its window ``t_measure`` and the periods in it."""
        freqs = self.frequencies.points()
        durations, starts, periods = [], [], []
        for f in freqs:
            n, span = self.window(f)
            K = int(math.ceil((self.settle + span) / Ts - 1e-9))
            durations.append(float(f"{K * Ts:.12g}"))
            starts.append(float(f"{K * Ts - span:.12g}"))
            periods.append(n)
        fixed = dict(self.set)
        if self.amplitude is not None:
            fixed[f"friction.{self.friction}.stages.{self.stage}.amplitude"] = self.amplitude
        axes = [AxisSpec(name="frequency", path=self.path, values=freqs),
                AxisSpec(name="duration", path="duration", values=durations),
                AxisSpec(name="t_measure", values=starts),
                AxisSpec(name="periods", values=periods)]
        return SweepSpec(kind="sweep", name=self.name, description=self.description, base=self.base,
                         seed=self.seed, controllers=self.controllers, set=fixed,
                         zip=[ZipSpec(axes=axes)])


def write_spectrum(summary, spec: SpectrumSpec, out_dir: Path, title: str, plots: bool = True) -> list[Path]:
    """``spectrum.csv`` (the tidy table), ``ratio.csv`` and the figures of the study from the
    sweep's ``summary``; returns the files written."""
    from ..io.summary import write_summary
    from ..studies.spectrum import ratio_table, spectrum_table

    tidy = spectrum_table(summary)
    files = [out_dir / "spectrum.csv"]
    write_summary(files[0], tidy)
    if spec.ratio:
        files.append(out_dir / "ratio.csv")
        write_summary(files[1], ratio_table(tidy, *spec.ratio))
    if plots:
        from ..figures.spectrum import plot_ratio, plot_spectrum

        for fig in spec.figures:
            files.append(plot_spectrum(tidy, fig.body, out_dir / fig.file, fig.title or title,
                                       spec.residual_max))
        if spec.ratio:
            files.append(plot_ratio(ratio_table(tidy, *spec.ratio), out_dir / "ratio.png",
                                    f"{spec.name or out_dir.name}: amplitude ratio per body", *spec.ratio))
    return files
