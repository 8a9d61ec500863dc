"""Fig 19b: how well AR(n) models of the measured friction signal predict it.

The signal is ``trace.f`` of one controller's run of a scenario (the paper: the adaptive run of
Section 4.1). For each window (t_start, t_end) and order n: fit AR(n) by least squares (37) on
the N samples ending at t_start with :func:`drillctl.control.ar.fit_ar`, then run the model free
from the last n samples, f̂(t_start + j Ts) = e_1ᵀ G^j F (40), with
:func:`drillctl.control.lqr.forecast`, up to t_end. The error is reported as an RMS over the whole
forecast span and over its first ``first_span`` seconds, in N m and relative to the RMS of the
signal over the same span (1 = no better than forecasting zero).

:func:`forecast_window` is numpy only; :func:`run_ar_prediction` runs the scenario and writes
``summary.csv``, ``forecast.csv``, ``traces.h5`` and the figure. The study file's schema
(``kind: ar_prediction``, run by ``drillctl sweep``) is :class:`ARPredictionSpec`.
"""
from __future__ import annotations

import json
import math
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Annotated, Any, Literal

import numpy as np
from pydantic import Field, model_validator

from ..analysis.metrics import EDGE
from ..control.ar import fit_ar
from ..control.lqr import forecast
from ..errors import SweepError
from ..io.atomic import write_json_atomic
from ..io.folder import RunFolder
from ..io.provenance import record
from ..run import interrupts
from ..run.scenario import root_attrs, run_controller
from ..scenario.yamlfile import FILE_NAME, IDENTIFIER, StrictModel
from ..sim.simulate import Trace

__all__ = ["ARWindowSpec", "ARPredictionSpec", "ARForecast", "ARWindowResult", "ARStudyResult",
           "forecast_window", "run_ar_prediction"]

if TYPE_CHECKING:  # pragma: no cover - pandas is imported where a table is made (not by the sweep's schema)
    import pandas as pd


# ---- the study file ------------------------------------------------------------------------
class ARWindowSpec(StrictModel):
    """One forecast: fit on the N samples ending at ``t_start``, free-run to ``t_end``."""

    name: str = Field(..., pattern=IDENTIFIER)
    t_start: Annotated[float, Field(gt=0, allow_inf_nan=False)] = Field(..., description="[s]")
    t_end: Annotated[float, Field(gt=0, allow_inf_nan=False)] = Field(..., description="[s]")
    N: Annotated[int, Field(ge=2)] | None = Field(None, description="window [samples]; default the study's N")

    @model_validator(mode="after")
    def _order(self):
        if self.t_end <= self.t_start:
            raise ValueError(f"t_end {self.t_end} must exceed t_start {self.t_start}")
        return self


class ARPredictionSpec(StrictModel):
    """Fig 19b: AR(n) forecasts of a run's measured friction signal."""

    kind: Literal["ar_prediction"]
    name: str | None = Field(None, pattern=FILE_NAME)
    description: str = ""
    base: str = Field(..., min_length=1, description="scenario whose run gives the signal")
    controller: str = Field("adaptive", description="the run whose trace.f is the measurement")
    friction: Annotated[int, Field(ge=0)] = Field(0, description="which friction torque of the trace")
    set: dict[str, Any] = Field(default_factory=dict)
    orders: list[Annotated[int, Field(ge=1, le=20)]] = Field(..., min_length=1)
    N: Annotated[int, Field(ge=2)] = Field(220, description="fit window [samples]")
    cond_max: float = Field(math.inf, gt=0, description="order guard on cond(H); .inf = none")
    rho_max: float = Field(math.inf, gt=0, description="order guard on rho(G); .inf = none")
    first_span: Annotated[float, Field(gt=0)] = Field(0.5, description="the short error span [s]")
    windows: list[ARWindowSpec] = Field(..., min_length=1)
    file: str = Field("fig19b.png", pattern=r"^[A-Za-z0-9_.-]+\.png$")
    title: str = ""

    @model_validator(mode="after")
    def _unique(self):
        names = [w.name for w in self.windows]
        if len(set(names)) != len(names):
            raise ValueError(f"window names must be unique, got {names}")
        for i, w in enumerate(self.windows):
            if min(self.orders) + 1 > (w.N or self.N):
                raise ValueError(f"windows.{i}: N must be at least n + 1 for every order")
        return self



# ---- the forecasts -------------------------------------------------------------------------


@dataclass(frozen=True)
class ARForecast:
    """One order's forecast.

    Attributes
    ----------
    n : requested order; order : the order fitted (lower when a guard rejected n).
    theta : AR weights θ_1..θ_order (36).
    cond : cond(H) (38) at the fitted order; rho : spectral radius of G (40).
    t : forecast times t_start .. t_end [s]; f_hat : the forecast [N m] (f_hat[0] = f(t_start)).
    rms, rms_first : RMS of f̂ − f over (t_start, t_end] and over (t_start, t_start + first_span] [N m].
    rel_rms, rel_rms_first : the same divided by the RMS of f over that span.
    max_abs : max |f̂ − f| over the span [N m].
    """

    n: int
    order: int
    theta: np.ndarray
    cond: float
    rho: float
    t: np.ndarray
    f_hat: np.ndarray
    rms: float
    rms_first: float
    rel_rms: float
    rel_rms_first: float
    max_abs: float


@dataclass(frozen=True)
class ARWindowResult:
    """The forecasts of one window; indices into the signal's sample times."""

    name: str
    N: int
    t_start: float
    t_end: float
    i_window0: int
    i_start: int
    i_end: int
    signal_rms: float
    signal_rms_first: float
    forecasts: list[ARForecast]


@dataclass
class ARStudyResult:
    """The signal, its forecasts per window, and the run it came from."""

    t: np.ndarray
    f: np.ndarray
    windows: list[ARWindowResult]
    trace: Trace


def _rms(a: np.ndarray) -> float:
    return float(np.sqrt(np.mean(np.square(a)))) if a.size else math.nan


def sample_index(t: np.ndarray, time: float, Ts: float, what: str) -> int:
    """Index of the sample at ``time`` [s] (nearest; it must lie within the signal), for
    samples ``t`` [s] every ``Ts`` [s]."""
    i = int(round((time - t[0]) / Ts))
    if i < 0 or i >= len(t):
        raise ValueError(f"{what} = {time:g} s is outside the signal [{t[0]:g}, {t[-1]:g}] s")
    return i


def forecast_window(t: np.ndarray, f: np.ndarray, orders: list[int], N: int, t_start: float,
                    t_end: float, first_span: float, cond_max: float = math.inf,
                    rho_max: float = math.inf, name: str = "window", Ts: float | None = None) -> ARWindowResult:
    """AR(n) forecasts of the signal ``f`` [N m] sampled at ``t`` [s], for each n in ``orders``.

    Parameters
    ----------
    Ts : sampling period [s]; default t[1] − t[0] (give it when it is known).
    N : fit window [samples], the N samples ending at t_start.
    t_start, t_end : forecast start (last fitted sample) and end [s].
    first_span : length of the short error span [s].
    cond_max, rho_max : the order guards of :func:`drillctl.control.ar.fit_ar` (inf: none).
    """
    t = np.asarray(t, dtype=float)
    f = np.asarray(f, dtype=float)
    Ts = float(t[1] - t[0]) if Ts is None else Ts
    i0 = sample_index(t, t_start, Ts, "t_start")
    i1 = sample_index(t, t_end, Ts, "t_end")
    if i0 - N + 1 < 0:
        raise ValueError(f"the window of N = {N} samples ending at t_start = {t_start:g} s starts "
                         f"before the signal (t_start must be >= {t[0] + (N - 1) * Ts:g} s)")
    window = f[i0 - N + 1: i0 + 1]
    truth = f[i0 + 1: i1 + 1]
    tt = t[i0: i1 + 1]
    first = (tt[1:] - tt[0]) <= first_span * (1 + EDGE)
    sig_rms, sig_first = _rms(truth), _rms(truth[first])
    out = []
    for n in orders:
        fit = fit_ar(window, n, cond_max, rho_max)
        F = window[::-1][:max(fit.order, 1)]                   # F = [f_i, f_{i−1}, …] (36)
        f_hat = forecast(fit.theta, F, i1 - i0 + 1)            # f̂(i+j) = e_1ᵀ G^j F (40)
        err = f_hat[1:] - truth
        with np.errstate(over="ignore", invalid="ignore"):
            rms, rms_first = _rms(err), _rms(err[first])
        out.append(ARForecast(n=n, order=fit.order, theta=fit.theta, cond=fit.cond, rho=fit.rho,
                              t=tt, f_hat=f_hat, rms=rms, rms_first=rms_first,
                              rel_rms=rms / sig_rms if sig_rms > 0 else math.nan,
                              rel_rms_first=rms_first / sig_first if sig_first > 0 else math.nan,
                              max_abs=float(np.max(np.abs(err))) if err.size else math.nan))
    return ARWindowResult(name=name, N=N, t_start=float(t[i0]), t_end=float(t[i1]), i_window0=i0 - N + 1,
                          i_start=i0, i_end=i1, signal_rms=sig_rms, signal_rms_first=sig_first,
                          forecasts=out)


def summary_frame(res: ARStudyResult) -> "pd.DataFrame":
    """One row per window × order."""
    import pandas as pd

    rows = []
    for w in res.windows:
        for fc in w.forecasts:
            rows.append({"window": w.name, "t_start": w.t_start, "t_end": w.t_end, "N": w.N, "n": fc.n,
                         "order_fitted": fc.order, "rms": fc.rms, "rms_first": fc.rms_first,
                         "rel_rms": fc.rel_rms, "rel_rms_first": fc.rel_rms_first, "max_abs": fc.max_abs,
                         "signal_rms": w.signal_rms, "signal_rms_first": w.signal_rms_first,
                         "cond_H": fc.cond, "rho_G": fc.rho,
                         "theta": " ".join(f"{v:.10g}" for v in fc.theta)})
    return pd.DataFrame(rows)


def forecast_frame(res: ARStudyResult) -> "pd.DataFrame":
    """The forecasts, one row per window × forecast sample: t, measurement, ar<n> columns."""
    import pandas as pd

    frames = []
    for w in res.windows:
        d = {"window": w.name, "t": res.t[w.i_start: w.i_end + 1],
             "measurement": res.f[w.i_start: w.i_end + 1]}
        for fc in w.forecasts:
            d[f"ar{fc.n}"] = fc.f_hat
        frames.append(pd.DataFrame(d))
    return pd.concat(frames, ignore_index=True)


def run_ar_prediction(study: Any, out_dir: str | Path, plots: bool = True):
    """Run the study's scenario, forecast every window, write the files.

    ``study`` is a loaded study file (:class:`drillctl.sweep.study.Study`: its ``spec``, an
    :class:`ARPredictionSpec`, its validated ``base`` scenario, ``source``, ``base_path`` and
    ``name``). Returns ``(result, summary, files)``; ``result`` is None when the run itself
    failed (its status is then in ``summary``). Raises :class:`SweepError` for a window that
    does not fit in the run.
    """
    from ..io.traces import write_traces

    spec = study.spec
    scn = study.base
    problem = scn.to_problem()
    Ts, K = scn.Ts, problem.n_samples
    if spec.friction >= len(problem.frictions):
        raise SweepError(f"{study.source}: friction: {spec.friction} is not one of the "
                         f"{len(problem.frictions)} friction torques of {study.base_path}")
    for i, w in enumerate(spec.windows):
        N = w.N or spec.N
        if w.t_end > scn.duration + 1e-9:
            raise SweepError(f"{study.source}: windows.{i}.t_end: {w.t_end} s is past the run's "
                             f"duration {scn.duration} s")
        if round(w.t_start / Ts) - N + 1 < 0:
            raise SweepError(f"{study.source}: windows.{i}: the window of N = {N} samples ending at "
                             f"t_start = {w.t_start} s starts before t = 0 (t_start >= {(N - 1) * Ts:g} s)")
    ctrl = next(c for c in scn.build_controllers() if c.name == spec.controller)
    folder = RunFolder(out_dir, force=True)            # a rerun brings the study up to date
    with folder as staging:
        trace = run_controller(problem, ctrl)
        attrs = root_attrs(scn, study=study.name)
        prov = record(attrs["scenario_yaml"], (), study=study.name, source=str(study.source),
                      seed=scn.noise.seed, warnings=scn.warnings(), controllers={ctrl.name: trace.status})
        write_traces(staging / "traces.h5", {ctrl.name: trace}, problem.plant, problem.friction_bodies,
                     {**attrs, "provenance": json.dumps(prov)})
        res, summary, names = _forecasts(study, trace, staging, Ts, K, plots)
        write_json_atomic(staging / "run.json", {**prov, "files": ["traces.h5", *names, "run.json"]})
        interrupts.check()
        folder.commit()
        interrupts.finished()
    files = [Path(out_dir) / n for n in ["traces.h5", *names, "run.json"]]
    return res, summary, files


def _forecasts(study: Any, trace: Trace, out: Path, Ts: float, K: int, plots: bool):
    """Forecast every window of the run's signal and write the tables and the figure into
    ``out``; (result or None when the run failed, summary, file names)."""
    import pandas as pd

    from ..figures.ar_prediction import plot_ar_prediction
    from ..io.summary import write_summary

    spec = study.spec
    if trace.status != "ok" or len(trace.t) != K + 1:
        summary = pd.DataFrame([{"window": w.name, "status": trace.status, "message": trace.message}
                                for w in spec.windows])
        write_summary(out / "summary.csv", summary)
        return None, summary, ["summary.csv"]
    f = trace.f[:, spec.friction]
    windows = [forecast_window(trace.t, f, list(spec.orders), w.N or spec.N, w.t_start, w.t_end,
                               spec.first_span, spec.cond_max, spec.rho_max, name=w.name, Ts=Ts)
               for w in spec.windows]
    res = ARStudyResult(t=trace.t, f=f, windows=windows, trace=trace)
    summary = summary_frame(res)
    summary["status"] = "ok"
    write_summary(out / "summary.csv", summary)
    write_summary(out / "forecast.csv", forecast_frame(res))
    names = ["summary.csv", "forecast.csv"]
    if plots:
        names.append(plot_ar_prediction(res, spec, out / spec.file,
                                        spec.title or spec.description or study.name).name)
    return res, summary, names
