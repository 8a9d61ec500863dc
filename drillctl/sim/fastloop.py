"""The compiled path of the one closed loop, for the built-in control laws.

:func:`drillctl.sim.simulate.simulate` drives :class:`~drillctl.sim.simulate.ClosedLoop` sample
by sample in Python; for a lumped chain without sensors and a controller of exactly one of the
built-in classes, it hands the run to :func:`run_compiled` instead, which runs every sample in
the compiled kernel :func:`drillctl.sim.loop_kernel.run_samples`: measurement, control law and
the interval's integration with its friction events and stage starts
(:mod:`drillctl.plant.hybrid_kernel`). Only a sample that is to stop the run (a divergence, too
many events) goes to ``ClosedLoop.advance``, which writes the message or raises. The
controller's state lives in its own :class:`~drillctl.control.record.LawRecord`, which the kernel
steps in place with the very function the controller calls in Python
(:func:`drillctl.control.steps.law_step`): nothing is handed back when the run ends. The Python
loop stays the reference of the loop and the only path for other controllers.
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING, Callable

import numpy as np

from ..control.record import LawRecord
from ..plant.friction import STAGE_TOL, FrictionLaw, Sinusoid
from ..plant.integrator import _FIXED_POINT_ITERS, _MAX_EVENTS_PER_INTERVAL, _SAME_STEP, PlantState
from .codes import LOOP_END, LOOP_HAND_BACK, LOOP_PAUSE

if TYPE_CHECKING:
    from ..control.contract import Controller
    from .simulate import ClosedLoop, Problem, _Recorder

__all__ = ["compiled_law_of", "run_compiled", "LoopStats", "NOT_TIMED", "PROGRESS_EVERY"]

#: ``ctrl_ns`` of a sample whose controller call the compiled path took: it times no single call
NOT_TIMED = -1
#: samples between two progress reports on the compiled path
PROGRESS_EVERY = 250


def compiled_law_of(problem: "Problem", controller: "Controller") -> LawRecord | None:
    """The controller's law record for the compiled loop, or None where the Python loop must run it:
    a plant it cannot integrate (``Truth.compiled``: the field string, the bit–rock law), sensors,
    a design with outputs, a law other than FrictionLaw or Sinusoid, or a controller whose own
    class does not define ``_compiled_law`` (a user's controller, a subclass of a built-in: never
    the compiled path).

    Parameters
    ----------
    problem : Problem
        The run.
    controller : Controller
        The controller, already reset on its design.

    Returns
    -------
    LawRecord or None
        The record the controller's ``_compiled_law`` gives; None: the Python loop.
    """
    hook = type(controller).__dict__.get("_compiled_law")
    if hook is None or not problem.truth.compiled or problem.sensors is not None:
        return None
    if controller.design is None or controller.design.outputs is not None:
        return None
    if any(type(law) not in (FrictionLaw, Sinusoid) for fr in problem.frictions for law in fr.laws):
        return None
    if any(len({type(law) for law in fr.laws}) > 1 for fr in problem.frictions):
        return None                     # a friction law in one stage and a driven torque in another
    return hook(controller)


@dataclass
class LoopStats:
    """What the compiled path did: kernel calls, and samples ClosedLoop.advance integrated.

    Attributes
    ----------
    calls : int
        Calls of the kernel :func:`drillctl.sim.loop_kernel.run_samples`.
    handed_back : int
        Samples handed back to ``ClosedLoop.advance``.
    """

    calls: int = 0
    handed_back: int = 0


def _measured_laws(laws) -> tuple[np.ndarray, np.ndarray]:
    """(kind, parameters) of each law for the kernel's measurement: 0 and (T_C, T_B, c_v, f_T,
    φ_c, c_s) of a FrictionLaw, 1 and (a, ω, phase, 0, 0, 0) of a Sinusoid."""
    kind = np.array([1 if isinstance(lw, Sinusoid) else 0 for lw in laws], dtype=np.int64)
    par = np.array([[lw.amplitude, lw.omega, lw.phase, 0.0, 0.0, 0.0] if isinstance(lw, Sinusoid)
                    else [lw.T_C, lw.T_B, lw.c_v, lw.f_T, lw.phi_c, lw.stick_slope] for lw in laws],
                   dtype=float).reshape(len(laws), 6)
    return kind, par


def _info_arrays(rec: "_Recorder", K: int):
    """The info rows of the recorder the kernel writes, or stand-ins for a law without them: the
    adaptive LQR's (order, θ, cond) and the PI's (Δω_ref, filtered torque) side by side."""
    info = rec.info
    if "ar_order" in info:
        ar = info["ar_order"], info["ar_theta"], info["ar_cond"]
    else:
        ar = np.zeros((K + 1, 1)), np.zeros((K + 1, 1, 1)), np.zeros((K + 1, 1))     # float, as _Recorder
    return (*ar, np.zeros((K + 1, 2)))


@dataclass
class _Tables:
    """What the kernel reads of the stages, indexed [stage] and [stage, friction mode code]
    (:func:`drillctl.plant.hybrid_kernel.mode_code`): the propagators of the sub-step h (scipy's,
    as the Python path caches them), the mode matrices, the law rows, the measurement's law rows
    and the operating points (u_d, T_F(ω_d), x_d(0), v_d)."""

    half: np.ndarray
    full: np.ndarray
    Mz: np.ndarray
    law: np.ndarray
    kind: np.ndarray
    par: np.ndarray
    u_d: np.ndarray
    friction_d: np.ndarray
    xd0: np.ndarray
    vd: np.ndarray
    breaks: np.ndarray
    passed_at: np.ndarray


def _tables(loop: "ClosedLoop") -> _Tables:
    """The kernel's tables of every stage of ``loop`` and every friction mode set its frictions
    can take (3 modes a friction law, 1 a driven torque)."""
    st_table, integ, m = loop._stages, loop._integ, loop.m
    stages = [st_table.at(0.0)] + [st_table.at(b) for b in st_table.breaks]
    nx, nz, nc, ns = integ.nx, integ.nx + 3 * integ.p, 3 ** m, len(stages)
    half, full = np.zeros((ns, nc, nx, nz)), np.zeros((ns, nc, nx, nz))
    Mz, law = np.zeros((ns, nc, nz, nz)), np.zeros((ns, m, 5))
    par, u_d, friction_d = np.zeros((ns, m, 6)), np.zeros(ns), np.zeros((ns, m))
    xd0, vd = np.zeros((ns, nx)), np.zeros((ns, nx))
    kind = np.zeros(m, dtype=np.int64)
    for s, stage in enumerate(stages):
        h_s, f_s, Mz_s, law[s] = integ.mode_tables(stage.laws)
        half[s], full[s], Mz[s] = h_s[0], f_s[0], Mz_s[0]
        kind, par[s] = _measured_laws(stage.laws)
        u_d[s], friction_d[s] = stage.ref.u_d, np.asarray(stage.ref.friction_d, dtype=float)
        xd0[s], vd[s] = np.asarray(stage.ref.x0, dtype=float), np.asarray(stage.ref.v, dtype=float)
    breaks = np.array(st_table.breaks, dtype=float).reshape(-1)
    passed_at = np.array(st_table._passed_at, dtype=float).reshape(-1)
    return _Tables(half, full, Mz, law, kind, par, u_d, friction_d, xd0, vd, breaks, passed_at)


def run_compiled(loop: "ClosedLoop", law: LawRecord, rec: "_Recorder", limit: float,
                 progress: Callable[[int], None] | None = None) -> LoopStats:
    """Run the loop (just reset) to its end on the compiled path, filling ``rec``; ``limit`` is
    the divergence bound [rad, rad/s, N m]; ``progress(k)`` every :data:`PROGRESS_EVERY`
    samples and after each sample handed back. Returns what the path did.

    Parameters
    ----------
    loop : ClosedLoop
        The loop, just reset.
    law : LawRecord
        The controller's record (:func:`compiled_law_of`), stepped in place.
    rec : _Recorder
        The run's recorder, filled.
    limit : float
        The divergence bound [rad, rad/s, N m].
    progress : callable or None, optional
        ``progress(k)`` with the samples done.

    Returns
    -------
    LoopStats
        What the path did.
    """
    from .loop_kernel import run_samples  # numba, on first use (not with the core)

    noise = loop.predraw_noise()
    integ, K, Ts, stats = loop._integ, loop.K, loop.problem.Ts, LoopStats()
    measure = np.arange(loop.plant.n_states) if loop._measure is None else np.asarray(loop._measure)
    info = _info_arrays(rec, K)
    tab = _tables(loop)
    plant_i = np.array([_FIXED_POINT_ITERS, loop.plant.n_bodies, int(loop.plant.drive_lag > 0),
                        _MAX_EVENTS_PER_INTERVAL], dtype=np.int64)
    out, out_i = np.zeros(4), np.zeros(1, dtype=np.int64)
    while True:
        k0, state = loop.k, loop._state
        plant_f = np.array([loop.u_max, loop.plant.R_DC, integ.h, _SAME_STEP, loop.Jx, loop.Eu, STAGE_TOL, limit])
        x, modes = np.array(state.x, dtype=float), np.array(state.modes, dtype=np.int64)
        out_i[0] = 0
        k_stop = k0 + PROGRESS_EVERY if progress is not None else -1
        k, u, code = run_samples(
            k0, k_stop, K, Ts, x, modes, plant_f, plant_i, tab.breaks, tab.passed_at, tab.half, tab.full,
            tab.Mz, tab.law, integ.vel_idx, integ.Q, tab.kind, tab.par, tab.u_d, tab.friction_d, tab.xd0,
            tab.vd, measure, noise, law.ints, law.floats, law.k_x, law.beta, law.beta_sum, law.buf, law.order,
            law.theta, law.cond, law.A, law.b, law.L, law.C, law.pred0, law.x_hat, law.pi, law.pi_out,
            rec.x, rec.eps, rec.u, rec.f, rec.Jx, rec.Eu,
            rec.modes, *info, out, out_i)
        stats.calls += 1
        last = k if code != LOOP_PAUSE else k - 1
        rec.ctrl_ns[k0:last + 1] = NOT_TIMED
        for j, key in enumerate(("omega_ref", "torque_filtered")):
            if key in rec.info:
                rec.info[key][k0:last + 1] = info[-1][k0:last + 1, j]
        if k > k0:
            loop.u, loop.dJ = float(out[2]), float(out[3])
        loop.k, loop.Jx, loop.Eu = k, float(out[0]), float(out[1])
        loop._state = PlantState(x=x, modes=tuple(int(v) for v in modes), events=state.events + int(out_i[0]))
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
    return stats
