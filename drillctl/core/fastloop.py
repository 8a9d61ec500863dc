"""The compiled path of the one closed loop, for the built-in control laws.

:func:`drillctl.core.simulate.simulate` drives :class:`~drillctl.core.simulate.ClosedLoop` sample
by sample in Python; for a lumped chain without sensors and a controller of exactly one of the
built-in classes, it hands the run to :func:`run_compiled` instead, which takes consecutive
samples in the compiled kernel :func:`drillctl.core.loop_kernel.run_samples` and gives each sample
the kernel cannot integrate (a friction mode change, a stage start, a divergence) to
``ClosedLoop.advance``, then goes on in the kernel. The controller's state lives in the arrays of
its :class:`CompiledLaw`, read and written by the kernel, and is handed back to the controller
when the run ends. The Python loop stays the reference and the only path for other controllers.
"""
from __future__ import annotations

from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Callable

import numpy as np

from .friction import STAGE_TOL, FrictionLaw, Sinusoid
from .integrator import _FIXED_POINT_ITERS, _SAME_STEP, PlantState
from .kernel_codes import LOOP_END, LOOP_HAND_BACK, LOOP_PAUSE

if TYPE_CHECKING:
    from .contract import Controller
    from .simulate import ClosedLoop, Problem, _Recorder
    from .stages import StageTable

__all__ = ["CompiledLaw", "compiled_law_of", "run_compiled", "LoopStats", "NOT_TIMED", "PROGRESS_EVERY"]

#: ``ctrl_ns`` of a sample whose controller call the compiled path took: it times no single call
NOT_TIMED = -1
#: samples between two progress reports on the compiled path
PROGRESS_EVERY = 250


def _empty(*shape: int) -> np.ndarray:
    return np.zeros(shape or (1,))


@dataclass
class CompiledLaw:
    """A built-in control law as the compiled loop runs it.

    Attributes
    ----------
    ints : (law code, AR order n, window N, N_min, warm-up code, samples seen) (int64).
    floats : (u_max [V], cond_max, rho_max, u_prev [V], 1.0 once x̂ exists).
    k_x : the state gain [V per rad, rad/s, N m]: K_x,0, K_0 or K_LQG.
    beta, beta_sum, buf : the adaptive LQR's β (m, S), Σ_j β_j (m,) and its window (m, N),
        its own array (the kernel moves it in place).
    A, b, L, C, pred0, x_hat : the LQG's A_d, B_d[:, 0], Kalman gain, output matrix, first
        prediction and estimate [rad, rad/s, N m].
    restore : called with this law and the last sample's info when the run ends: the
        controller takes its state back (sample count, x̂, u_prev, info).
    """

    ints: np.ndarray
    floats: np.ndarray
    k_x: np.ndarray = field(default_factory=_empty)
    beta: np.ndarray = field(default_factory=lambda: _empty(1, 1))
    beta_sum: np.ndarray = field(default_factory=_empty)
    buf: np.ndarray = field(default_factory=lambda: _empty(1, 1))
    A: np.ndarray = field(default_factory=lambda: _empty(1, 1))
    b: np.ndarray = field(default_factory=_empty)
    L: np.ndarray = field(default_factory=lambda: _empty(1, 1))
    C: np.ndarray = field(default_factory=lambda: _empty(1, 1))
    pred0: np.ndarray = field(default_factory=_empty)
    x_hat: np.ndarray = field(default_factory=_empty)
    restore: Callable[["CompiledLaw", dict], None] | None = None

    @classmethod
    def of(cls, code: int, u_max: float, *, n: int = 0, N: int = 1, N_min: int = 0, warmup: int = 0,
           count: int = 0, cond_max: float = 0.0, rho_max: float = 0.0, u_prev: float = 0.0,
           has_x_hat: bool = False, **arrays) -> "CompiledLaw":
        """The law ``code`` (:mod:`drillctl.core.kernel_codes`) with its settings; ``arrays``
        are the fields above (float64, C-contiguous)."""
        ints = np.array([code, n, N, N_min, warmup, count], dtype=np.int64)
        floats = np.array([u_max, cond_max, rho_max, u_prev, 1.0 if has_x_hat else 0.0])
        conv = {k: v if k in ("restore", "buf") else np.ascontiguousarray(v, dtype=float)
                for k, v in arrays.items()}
        return cls(ints=ints, floats=floats, **conv)


def compiled_law_of(problem: "Problem", controller: "Controller") -> CompiledLaw | None:
    """The controller's law for the compiled loop, or None where the Python loop must run it:
    a distributed string, sensors, a design with outputs, a law other than FrictionLaw or
    Sinusoid, or a controller whose own class does not define ``_compiled_law`` (a user's
    controller, a subclass of a built-in: never the compiled path)."""
    hook = type(controller).__dict__.get("_compiled_law")
    if hook is None or problem.distributed is not None or problem.sensors is not None:
        return None
    if controller.design is None or controller.design.outputs is not None:
        return None
    if any(type(law) not in (FrictionLaw, Sinusoid) for fr in problem.frictions for law in fr.laws):
        return None
    return hook(controller)


@dataclass
class LoopStats:
    """What the compiled path did: kernel calls, and samples ClosedLoop.advance integrated."""

    calls: int = 0
    handed_back: int = 0


def _hand_back_sample(stages: "StageTable", k0: int, K: int, Ts: float) -> int:
    """The first sample from k0 whose interval a stage start splits, or whose end lies in the
    next stage (ClosedLoop.advance integrates it, StageTable.segments splits it); K if none."""
    t0 = k0 * Ts
    stage = stages.at(t0)
    for b in stages.breaks:
        if b - STAGE_TOL <= t0:                                 # passed: t0 is in its stage
            continue
        k = max(k0, int(b / Ts) - 2)
        while k < K:
            if len(stages.segments(k * Ts, (k + 1) * Ts)) > 1 or stages.at((k + 1) * Ts) is not stage:
                return k
            k += 1
        return K
    return K


def _measured_laws(laws) -> tuple[np.ndarray, np.ndarray]:
    """(kind, parameters) of each law for the kernel's measurement: 0 and (T_C, T_B, c_v, f_T,
    φ_c, c_s) of a FrictionLaw, 1 and (a, ω, phase, 0, 0, 0) of a Sinusoid."""
    kind = np.array([1 if isinstance(lw, Sinusoid) else 0 for lw in laws], dtype=np.int64)
    par = np.array([[lw.amplitude, lw.omega, lw.phase, 0.0, 0.0, 0.0] if isinstance(lw, Sinusoid)
                    else [lw.T_C, lw.T_B, lw.c_v, lw.f_T, lw.phi_c, lw.stick_slope] for lw in laws],
                   dtype=float).reshape(len(laws), 6)
    return kind, par


def _info_arrays(rec: "_Recorder", K: int):
    """The adaptive LQR's info rows of the recorder, or stand-ins for a law without info."""
    if "ar_order" in rec.info:
        return rec.info["ar_order"], rec.info["ar_theta"], rec.info["ar_cond"]
    return np.zeros((K + 1, 1)), np.zeros((K + 1, 1, 1)), np.zeros((K + 1, 1))     # float, as _Recorder


def run_compiled(loop: "ClosedLoop", law: CompiledLaw, rec: "_Recorder", limit: float,
                 progress: Callable[[int], None] | None = None) -> LoopStats:
    """Run the loop (just reset) to its end on the compiled path, filling ``rec``; ``limit`` is
    the divergence bound [rad, rad/s, N m]; ``progress(k)`` every :data:`PROGRESS_EVERY`
    samples and after each sample handed back. Returns what the path did."""
    from .loop_kernel import run_samples  # numba, on first use (not with the core)

    noise = loop.predraw_noise()
    integ, K, Ts, stats = loop._integ, loop.K, loop.problem.Ts, LoopStats()
    measure = np.arange(loop.plant.n_states) if loop._measure is None else np.asarray(loop._measure)
    info = _info_arrays(rec, K)
    plant_i = np.array([_FIXED_POINT_ITERS, loop.plant.n_bodies, int(loop.plant.drive_lag > 0)], dtype=np.int64)
    out = np.zeros(4)
    while True:
        k0, state = loop.k, loop._state
        stage = loop._stages.at(loop.t_at(k0))
        E_half, E_full, modes, law_par = integ.kernel_args(state.modes, stage.laws, integ.h)
        kind, par = _measured_laws(stage.laws)
        meas_f = np.concatenate([[limit, stage.ref.u_d], np.asarray(stage.ref.friction_d, dtype=float)])
        plant_f = np.array([loop.u_max, loop.plant.R_DC, integ.h, _SAME_STEP, loop.Jx, loop.Eu])
        x = np.array(state.x, dtype=float)
        k_stop = k0 + PROGRESS_EVERY if progress is not None else -1
        k, u, code = run_samples(
            k0, _hand_back_sample(loop._stages, k0, K, Ts), k_stop, K, Ts, x, plant_f, plant_i, E_half, E_full,
            integ.vel_idx, modes, law_par, integ.Q, kind, par, meas_f, np.asarray(stage.ref.x0, dtype=float),
            np.asarray(stage.ref.v, dtype=float), measure, noise, law.ints, law.floats, law.k_x, law.beta,
            law.beta_sum, law.buf, law.A, law.b, law.L, law.C, law.pred0, law.x_hat, rec.x, rec.eps, rec.u,
            rec.f, rec.Jx, rec.Eu, *info, out)
        stats.calls += 1
        last = k if code != LOOP_PAUSE else k - 1
        rec.modes[k0:last + 1], rec.ctrl_ns[k0:last + 1] = state.modes, NOT_TIMED
        if k > k0:
            loop.u, loop.dJ = float(out[2]), float(out[3])
        loop.k, loop.Jx, loop.Eu = k, float(out[0]), float(out[1])
        loop._state = PlantState(x=x, modes=state.modes, events=state.events)
        if code == LOOP_END:
            if progress is not None:
                progress(loop.k)
            break
        if code == LOOP_HAND_BACK:
            stats.handed_back += 1
            loop._observe()                                     # its ε, f and noise, for advance
            if loop.advance(u) is None:
                break
            rec.Jx[loop.k], rec.Eu[loop.k] = loop.Jx, loop.Eu
        if progress is not None:
            progress(loop.k)
    if law.restore is not None:
        law.restore(law, {key: arr[loop.k].copy() for key, arr in rec.info.items()})
    return stats
