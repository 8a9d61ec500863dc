"""The closed-loop simulation: sample, control, hold, integrate."""
from __future__ import annotations

import math
import time
from bisect import bisect_right
from dataclasses import dataclass, field
from typing import Callable

import numpy as np

from ..controllers.base import Controller, Design
from .friction import FrictionSchedule
from .integrator import HybridIntegrator
from .plant import Plant, discretise, reference

__all__ = ["Problem", "NoiseSpec", "Trace", "simulate", "design_for", "DIVERGED_ERROR"]

#: a run whose error exceeds this in any state (rad, rad/s, N m) is stopped as diverged
DIVERGED_ERROR = 1e6


@dataclass(frozen=True)
class NoiseSpec:
    """Zero-mean noise added to every friction torque, drawn once per sample and held over
    the interval (it acts on the plant and is part of the measured disturbance).

    Attributes
    ----------
    variance : g [N² m²]; 0 switches the noise off.
    distribution : ``uniform`` (on ±√(3g)) or ``gaussian``.
    seed : seed of the ``numpy.random.Generator``.
    """

    variance: float = 0.0
    distribution: str = "uniform"
    seed: int = 0

    def draw(self, rng: np.random.Generator, m: int) -> np.ndarray:
        if self.variance == 0.0:
            return np.zeros(m)
        if self.distribution == "uniform":
            a = np.sqrt(3.0 * self.variance)
            return rng.uniform(-a, a, size=m)
        if self.distribution == "gaussian":
            return rng.normal(0.0, np.sqrt(self.variance), size=m)
        raise ValueError(f"unknown noise distribution {self.distribution!r}")


@dataclass(frozen=True)
class Problem:
    """Everything a run needs except the controller.

    Attributes
    ----------
    plant : the simulated chain.
    frictions : one schedule per friction torque.
    omega_d : set-point speed [rad/s].
    Ts : sampling period [s].
    duration : simulated time T [s].
    Q : state weight (also the weight of Jx (44)).
    R : control weight [1/V²].
    noise : friction noise.
    substeps : integrator sub-steps per sampling interval.
    """

    plant: Plant
    frictions: tuple[FrictionSchedule, ...]
    omega_d: float
    Ts: float
    duration: float
    Q: np.ndarray
    R: float
    noise: NoiseSpec = field(default_factory=NoiseSpec)
    substeps: int = 5

    @property
    def friction_bodies(self) -> tuple[int, ...]:
        return tuple(fr.body for fr in self.frictions)

    @property
    def n_samples(self) -> int:
        return int(round(self.duration / self.Ts))

    def stage_breaks(self) -> list[float]:
        return sorted({t for fr in self.frictions for t in fr.t_starts if t > 0})

    def laws_at(self, t: float):
        return tuple(fr.law_at(t) for fr in self.frictions)


@dataclass
class Trace:
    """The sampled result of one run; arrays indexed by sample k = 0..K (t_k = k Ts).

    Attributes
    ----------
    t : sample times [s].
    x : plant state [rad, rad/s, N m].
    eps : error ε = x − x_d [rad, rad/s, N m].
    u : voltage applied on [t_k, t_{k+1}) [V]; the last entry is what the controller asks at T.
    f : measured disturbance T_F^ε per friction [N m].
    Jx : cumulative ∫ εᵀQε [rad² + rad²/s², as Q weighs them].
    Eu : cumulative ∫ u²/R_DC dt [J].
    ctrl_ns : wall time of each controller call [ns].
    info : controller diagnostics per sample.
    events : friction mode changes during the run.
    """

    t: np.ndarray
    x: np.ndarray
    eps: np.ndarray
    u: np.ndarray
    f: np.ndarray
    Jx: np.ndarray
    Eu: np.ndarray
    ctrl_ns: np.ndarray
    info: dict[str, np.ndarray]
    events: int
    status: str = "ok"
    message: str = ""


def design_for(problem: Problem) -> Design:
    """The design model a controller gets: the simulated plant, ZOH at Ts."""
    A, B, D = problem.plant.matrices(problem.friction_bodies)
    return Design(disc=discretise(A, B, D, problem.Ts), Q=problem.Q, R=problem.R,
                  u_max=problem.plant.u_max)


def simulate(problem: Problem, controller: Controller, design: Design | None = None,
             progress: Callable[[int], None] | None = None, *, fast_integrator: bool = True) -> Trace:
    """Run ``controller`` on ``problem``; ``progress(k)`` is called after each sample.

    Each sample k: the plant state at t_k gives ε_k and f_k = T_F(φ̇_b(t_k)) − T_F(ω_d) + n_k
    (n_k the friction noise drawn for [t_k, t_{k+1})); the controller returns u_k, held over
    the interval while the plant is integrated (split at friction stage switches).
    ``fast_integrator=False`` keeps every integrator sub-step in Python (the reference path).
    """
    plant = problem.plant
    m = len(problem.frictions)
    K = problem.n_samples
    Ts = problem.Ts
    design = design or design_for(problem)
    controller.reset(design)
    integ = HybridIntegrator(plant, problem.friction_bodies, Ts, problem.substeps, problem.Q,
                             fast=fast_integrator)
    rng = np.random.default_rng(problem.noise.seed)
    breaks = problem.stage_breaks()
    # The laws in force at t depend only on how many stage starts t has passed (with the
    # tolerance of FrictionSchedule.stage_at), so laws and operating point are looked up once
    # per stage, not once per sample.
    passed_at = [b - 1e-12 for b in breaks]
    stages: dict[int, tuple] = {}

    def stage_at(t: float) -> tuple:
        """(laws, Reference) in force at time t [s]."""
        i = bisect_right(passed_at, t)
        hit = stages.get(i)
        if hit is None:
            laws = problem.laws_at(t)
            hit = stages[i] = (laws, reference(plant, problem.omega_d, laws, problem.friction_bodies))
        return hit

    nx = plant.n_states
    t = np.arange(K + 1) * Ts
    X = np.zeros((K + 1, nx)); E = np.zeros((K + 1, nx)); U = np.zeros(K + 1)
    Fm = np.zeros((K + 1, m)); Jx = np.zeros(K + 1); Eu = np.zeros(K + 1)
    ctrl_ns = np.zeros(K + 1, dtype=np.int64)
    info = {k: np.zeros((K + 1,) + shp) for k, shp in controller.info_fields.items()}
    state = integ.initial_state(np.zeros(nx), problem.laws_at(0.0))
    vel = [plant.velocity_index(b) for b in problem.friction_bodies]
    status, message = "ok", ""
    last = K
    no_noise = np.zeros(m)
    clock = time.perf_counter_ns
    for k in range(K + 1):
        tk = float(t[k])
        laws, r = stage_at(tk)
        x = state.x
        noise = problem.noise.draw(rng, m) if k < K else no_noise
        f = np.array([law.torque(x[i]) for law, i in zip(laws, vel)]) - r.friction_d + noise
        eps = x - (r.x0 + r.v * tk)                                     # ε = x − x_d(t_k) (16)
        c0 = clock()
        u = controller.step(eps, f, r.u_d)
        ctrl_ns[k] = clock() - c0
        X[k], E[k], U[k], Fm[k] = x, eps, u, f
        for key, val in controller.info().items():
            info[key][k] = val
        if k == K:
            break
        if not (math.isfinite(u) and np.isfinite(x).all()):
            status, message, last = "diverged", f"non-finite state or control at t = {tk:.4f} s", k
            break
        if np.abs(eps).max() > DIVERGED_ERROR:
            status, last = "diverged", k
            message = f"error |ε| > {DIVERGED_ERROR:g} (rad, rad/s or N m) at t = {tk:.4f} s"
            break
        # integrate [t_k, t_{k+1}], split where a friction stage starts
        t_next = float(t[k + 1])
        seg_ends = [b for b in breaks if tk + 1e-12 < b < t_next - 1e-12] + [t_next]
        a, dJ = tk, 0.0
        for b in seg_ends:
            laws_a, rs = stage_at(a) if a != tk else (laws, r)
            state, j = integ.advance(state, a, b, u, noise, laws_a, rs.x0, rs.v)
            dJ += j
            a = b
        Jx[k + 1] = Jx[k] + dJ
        Eu[k + 1] = Eu[k] + u * u / plant.R_DC * Ts                    # (45), u held
        if progress is not None:
            progress(k + 1)
    if last < K:
        sl = slice(0, last + 1)
        t, X, E, U, Fm, Jx, Eu, ctrl_ns = (a[sl] for a in (t, X, E, U, Fm, Jx, Eu, ctrl_ns))
        info = {k: v[sl] for k, v in info.items()}
    return Trace(t=t, x=X, eps=E, u=U, f=Fm, Jx=Jx, Eu=Eu, ctrl_ns=ctrl_ns, info=info,
                 events=state.events, status=status, message=message)
