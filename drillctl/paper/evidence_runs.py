"""The evidence of Sections 4.1-4.4: named numbers measured in the traces of the shipped
scenarios' runs. Each function takes the loaded results of the studies a claim names (study id
-> :class:`RunData`) and the claim's ``params`` and returns the numbers its ``measured``,
``paper_values`` and ``holds`` use (``scenarios/paper/claims.yaml``). The criteria are not
here: they are data."""
from __future__ import annotations

from dataclasses import dataclass
from typing import Any, Callable

import numpy as np

from ..analysis.metrics import peak_to_peak, settling_time
from ..plant.chain import Plant
from ..sim.simulate import Trace

__all__ = ["RunData", "EVIDENCE", "evidence"]


@dataclass(frozen=True)
class RunData:
    """A vouched run: its traces by controller, the plant it simulated, its scenario."""

    traces: dict[str, Trace]
    plant: Plant
    scenario: Any


def _final(tr: Trace) -> tuple[float, float]:
    return float(tr.Jx[-1]), float(tr.Eu[-1])


def run_4_1(res: dict[str, RunData], params: dict) -> dict[str, float]:
    r = res["single_friction"]
    a, q = r.traces["adaptive"], r.traces["lqg"]
    (ja, ea), (jq, eq) = _final(a), _final(q)
    return {"Jx_adaptive": ja, "Jx_lqg": jq, "Eu_adaptive": ea, "Eu_lqg": eq,
            "better_pct": 100 * (1 - ja / jq), "settle_adaptive": settling_time(a, r.plant.n_bodies)}


def run_4_2(res: dict[str, RunData], params: dict) -> dict[str, float]:
    a1 = res["friction_noise_g1"].traces["adaptive"]
    a200 = res["friction_noise_g200"].traces["adaptive"]
    n = res["friction_noise_g200"].plant.n_bodies
    bounded = max(float(np.max(np.abs(tr.eps[tr.t >= 3.0, :n]))) for tr in (a1, a200))
    return {"Jx_g1": float(a1.Jx[-1]), "Jx_g200": float(a200.Jx[-1]), "bounded": bounded}


def run_4_3(res: dict[str, RunData], params: dict) -> dict[str, float]:
    r = res["step_friction"]
    a, q = r.traces["adaptive"], r.traces["lqg"]
    du = np.abs(a.u - a.u[-1])            # the adaptive run has settled: u(T) = u_d
    late, later = (a.t >= 1.0) & (a.t < 1.5), (a.t >= 1.5) & (a.t < 3.0)
    settle = settling_time(a, r.plant.n_bodies, after=1.0)
    (ja, ea), (jq, eq) = _final(a), _final(q)
    return {"Jx_adaptive": ja, "Jx_lqg": jq, "Eu_adaptive": ea, "Eu_lqg": eq,
            "p2p_0": peak_to_peak(q, 0), "p2p_3": peak_to_peak(q, r.plant.n_bodies - 1),
            "settle_after": settle - 1.0, "settled": float(np.isfinite(settle)),
            "peak_1": float(a.t[late][np.argmax(du[late])]), "peak_2": float(a.t[later][np.argmax(du[later])])}


def run_4_4(res: dict[str, RunData], params: dict) -> dict[str, float]:
    r = res["two_frictions"]
    a = r.traces["adaptive"]
    k2 = int(np.argmin(np.abs(a.t - 2.0)))
    k = int(np.argmax(np.abs(a.eps[:, 0])))
    return {"Jx_adaptive": float(a.Jx[-1]), "flat": float(a.Jx[-1] - a.Jx[k2]),
            "du": float(np.max(np.abs(a.u[a.t >= 2.5] - a.u[-1]))), "u_max": float(r.plant.u_max),
            "peak": float(abs(a.eps[k, 0])), "t_peak": float(a.t[k])}


def _sweep_evidence() -> dict[str, Callable]:
    from . import evidence_sensing as b
    from . import evidence_spectrum_refined as m
    from . import evidence_sweeps as s

    return {"noise_sweep": s.noise_sweep, "window_sweep": s.window_sweep, "ts_sweep": s.ts_sweep,
            "horizon_sweep": s.horizon_sweep, "ar_orders": s.ar_orders, "spectrum": m.spectrum,
            "elements": m.elements, "sensing_noise": b.sensing_noise, "sensing_delay": b.sensing_delay,
            "sensing_surface": b.sensing_surface}


#: evidence name (``evidence:`` of a claim) -> function; a claim whose evidence is not here is
#: reported as not measured
EVIDENCE: dict[str, Callable[[dict, dict], dict[str, float]]] = {
    "run_4_1": run_4_1, "run_4_2": run_4_2, "run_4_3": run_4_3, "run_4_4": run_4_4, **_sweep_evidence()}


def evidence(name: str) -> Callable[[dict, dict], dict[str, float]] | None:
    return EVIDENCE.get(name)
