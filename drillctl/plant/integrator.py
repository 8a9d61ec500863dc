"""Plant integrator that is exact for the linear part and accurate through the sticking band.

Between two samples the voltage u and the friction noise are constant (zero-order hold).
Each friction body is in one of three *modes*: slipping forwards, slipping backwards, or
inside the sticking band |ω| < φ_c. Inside one mode the right-hand side is smooth:

- in the band, (1) is linear, T_F = c_s ω with c_s ≈ T_B/φ_c ≈ 2·10⁶ N m s: it is moved into
  the system matrix, A_m = A + D_j c_s e_{ω_j}ᵀ, and propagated *exactly* by a matrix
  exponential, so the stiffness costs nothing;
- when slipping, the branch g(ω) = ±(T_C + (T_B − T_C) e^(−c_v|ω|)) + f_T ω has a slope of
  at most c_v (T_B − T_C) ≈ 6.5 N m s: it is not stiff. Over a sub-step of length h the
  torque is represented by the quadratic through its values at s = 0, h/2, h; the linear
  system with that polynomial input is again solved exactly, and the node values are found
  by fixed-point iteration (an exponential collocation method of order 4; each iteration
  contracts by ≈ h·|g'|/I ≈ 10⁻²).

Mode changes are events: when a node leaves the mode's region the crossing time is located
by regula falsi (Illinois) on the exact solution of the sub-step, the state is taken on the
new side of the boundary, and integration restarts there in the new mode. Friction is
continuous at |ω| = φ_c, so a mode change never makes the torque jump.

A torque that depends on time only (:class:`~drillctl.plant.friction.Sinusoid`, Section 4.5) is
a mode of its own, DRIVEN, that never changes: its quadratic on a sub-step goes through its exact
values at the three nodes (no iteration), in the compiled kernel as in the Python path.

Jx is integrated alongside by Simpson's rule on each sub-step (order 4).
"""
from __future__ import annotations

import math
from collections import OrderedDict
from dataclasses import dataclass

import numpy as np

from .chain import Plant, expm
from .friction import DRIVEN, SLIP_NEG, SLIP_POS, STICK, FrictionLaw, Sinusoid
from .laws import reference_at
from .stages import StageTable

__all__ = ["HybridIntegrator", "PlantState", "IntegrationError", "check_substeps", "MAX_CONTRACTION",
           "MAX_PHASE_STEP", "MAX_SUBSTEPS_PER_SAMPLE"]

_FIXED_POINT_ITERS = 4
_MAX_EVENTS_PER_INTERVAL = 200
_SAME_STEP = 1e-9          # a step within this relative distance of h is taken as h
#: HybridIntegrator.mode_tables of the last few (plant, bodies, h, laws), for every integrator
_MODE_TABLES: OrderedDict = OrderedDict()


#: the fixed-point iteration of a slipping sub-step contracts by about h·|g'|/I per iteration
#: (g' the slope of the slipping branch, at most c_v |T_B − T_C| + f_T; I the body's inertia);
#: sub-steps where this exceeds MAX_CONTRACTION are refused: the iteration would not settle and
#: the run would be garbage, not physics (the shipped scenarios: ≈ 5e-6)
MAX_CONTRACTION = 0.5
#: a sinusoidal torque is represented on each sub-step by the quadratic through its values at
#: s = 0, h/2, h; its error is about (Ω h)³/125 of the amplitude. Sub-steps over which the
#: phase Ω h exceeds this are refused (0.5 rad: 1e-3; the 4.5 study at 20 Hz: 0.13 rad, 2e-5)
MAX_PHASE_STEP = 0.5
#: the most integrator sub-steps a sampling interval may be split into (the scenario's integrator.substeps)
MAX_SUBSTEPS_PER_SAMPLE = 1000


def check_substeps(plant: Plant, frictions, Ts: float, substeps: int) -> None:
    """Raise ValueError when a sub-step h = Ts/substeps [s] is too long for the steepest
    slipping branch of ``frictions`` (FrictionSchedules) on ``plant``, naming the sub-steps
    that would do.

    Parameters
    ----------
    plant : Plant
        The lumped chain (its inertias [kg m^2]).
    frictions : iterable of FrictionSchedule
        The friction schedules, each on one body.
    Ts : float
        Sampling period [s].
    substeps : int
        Number of sub-steps per sampling interval.

    Raises
    ------
    ValueError
        When the fixed-point contraction h·|g'|/I exceeds :data:`MAX_CONTRACTION` or a
        sinusoid's phase step Ω h exceeds :data:`MAX_PHASE_STEP`.
    """
    worst, need = 0.0, substeps
    h = Ts / substeps
    for fr in frictions:
        inertia = plant.inertias[fr.body]
        for law in fr.laws:
            if isinstance(law, Sinusoid):
                if law.omega * h > MAX_PHASE_STEP:
                    raise ValueError(
                        f"a sub-step of Ts/substeps = {h:g} s is too long for a {law.frequency:g} Hz sinusoid "
                        f"(2 pi f h = {law.omega * h:.3g} rad > {MAX_PHASE_STEP}); "
                        f"{_use_substeps(int(math.ceil(Ts * law.omega / MAX_PHASE_STEP)))}")
                continue
            slope = law.c_v * abs(law.T_B - law.T_C) + law.f_T          # max |g'| [N m s/rad]
            factor = Ts / substeps * slope / inertia
            if factor > worst:
                worst, need = factor, int(math.ceil(Ts * slope / inertia / MAX_CONTRACTION))
    if worst > MAX_CONTRACTION:
        raise ValueError(f"a sub-step of Ts/substeps = {Ts / substeps:g} s is too long for the friction "
                         f"law's slope (h·c_v|T_B − T_C|/I = {worst:.3g} > {MAX_CONTRACTION}): the collocation "
                         f"would not converge; {_use_substeps(need)}")


def _use_substeps(need: int) -> str:
    """What to do about sub-steps that are too long: the count that will do, or, above
    :data:`MAX_SUBSTEPS_PER_SAMPLE`, that none will."""
    if need <= MAX_SUBSTEPS_PER_SAMPLE:
        return f"use substeps >= {need}"
    return (f"it would take {need} substeps, above the most ({MAX_SUBSTEPS_PER_SAMPLE}): shorten Ts or soften "
            "the law")


class IntegrationError(RuntimeError):
    """The integrator could not advance the state (e.g. events chattering)."""


@dataclass
class PlantState:
    """Explicit plant state carried between calls.

    Attributes
    ----------
    x : numpy.ndarray
        State [φ (rad), φ̇ (rad/s), T_D (N m)].
    modes : tuple of int
        Mode of each friction body (STICK, SLIP_POS, SLIP_NEG; DRIVEN for a time-only torque).
    events : int
        Number of mode changes so far.
    """

    x: np.ndarray
    modes: tuple[int, ...]
    events: int = 0


class HybridIntegrator:
    """Integrates ẋ = A x + B u + Σ_j D_j (T_F,j(φ̇_bj) + n_j) over zero-order-hold intervals.

    Parameters
    ----------
    plant : Plant
        The lumped chain.
    friction_bodies : tuple of int
        Body index of each friction torque.
    Ts : float
        Sampling period [s]; sub-steps are Ts/substeps long.
    substeps : int
        Number of sub-steps per sampling interval.
    Q : numpy.ndarray
        Weight of the cost Jx (44) on the plant state, shape (n_states, n_states).
    fast : bool, optional
        Integrate in the compiled kernel :func:`drillctl.plant.hybrid_kernel.segment`, events
        included (the same steps and formulas; the compiled loop uses it too); ``False`` keeps
        every sub-step and event in Python (the reference path the kernel is tested against).

    See Also
    --------
    drillctl.plant.kernels.advance_smooth : the compiled smooth sub-steps.
    drillctl.plant.hybrid_kernel.interval : the compiled sampling interval, events included.
    """

    def __init__(self, plant: Plant, friction_bodies: tuple[int, ...], Ts: float, substeps: int,
                 Q: np.ndarray, fast: bool = True):
        if substeps < 1:
            raise ValueError("substeps must be ≥ 1")
        self.bodies = tuple(friction_bodies)
        self.A, self.B, self.D = plant.matrices(self.bodies)
        self.nx = self.A.shape[0]
        self.m = len(self.bodies)
        self.p = 1 + self.m                      # inputs: u, then one torque per friction
        self.Bin = np.hstack([self.B, self.D])
        self.vel_idx = np.array([plant.velocity_index(b) for b in self.bodies], dtype=np.int64)
        self.h = Ts / substeps
        self.Q = np.ascontiguousarray(Q, dtype=float)
        self.fast = fast
        self._cache: dict = {}
        self._kcache: dict = {}
        self._plant = plant

    # ---- public API -------------------------------------------------------------------
    def initial_state(self, x0: np.ndarray, laws: tuple[FrictionLaw, ...]) -> PlantState:
        """The state ``x0`` with each friction body in the mode its speed is in.

        Parameters
        ----------
        x0 : numpy.ndarray
            Initial state [φ (rad), φ̇ (rad/s), T_D (N m)].
        laws : tuple of FrictionLaw
            The friction law of each friction torque at t = 0.

        Returns
        -------
        PlantState
            A copy of ``x0``, its modes, no events.
        """
        x0 = np.asarray(x0, dtype=float).copy()
        modes = tuple(law.mode(x0[i]) for law, i in zip(laws, self.vel_idx))
        return PlantState(x=x0, modes=modes)

    def advance_sample(self, state: PlantState, t0: float, t1: float, u: float, noise: np.ndarray,
                       stages: StageTable) -> tuple[PlantState, float]:
        """Integrate one sampling interval [t0, t1] [s] with the held voltage u [V] and friction
        noise [N m], split where a friction stage starts; returns the new state and
        ∫ εᵀQε dt over the interval (each segment against its stage's reference).

        Parameters
        ----------
        state : PlantState
            The state at t0.
        t0, t1 : float
            The sampling interval [s].
        u : float
            Held voltage [V] (a torque drive's torque [N m]).
        noise : numpy.ndarray
            Held friction noise of each friction torque [N m].
        stages : StageTable
            The friction laws and references in force.

        Returns
        -------
        state : PlantState
            The state at t1.
        J : float
            ∫ εᵀQε dt over [t0, t1].

        See Also
        --------
        drillctl.plant.hybrid_kernel.interval : this method compiled (the compiled loop's).
        """
        J = 0.0
        for a, b, stage in stages.segments(t0, t1):
            state, dJ = self.advance(state, a, b, u, noise, stage.laws, stage.ref.x0, stage.ref.v)
            J += dJ
        return state, J

    def advance(self, state: PlantState, t0: float, t1: float, u: float, noise: np.ndarray,
                laws: tuple[FrictionLaw, ...], xd0: np.ndarray, vd: np.ndarray) -> tuple[PlantState, float]:
        """Integrate from t0 to t1 [s] with constant voltage u [V], constant friction noise
        [N m] and friction laws ``laws``; returns the new state and ∫ εᵀQε dt over [t0, t1],
        with ε = x − (xd0 + vd t).

        Parameters
        ----------
        state : PlantState
            The state at t0.
        t0, t1 : float
            Start and end [s] (within one stage).
        u : float
            Held voltage [V] (a torque drive's torque [N m]).
        noise : numpy.ndarray
            Held friction noise of each friction torque [N m].
        laws : tuple of FrictionLaw
            The friction law of each friction torque.
        xd0, vd : numpy.ndarray
            Reference x_d(0) and its rate v_d of the stage (13) [state's units, per s].

        Returns
        -------
        state : PlantState
            The state at t1.
        J : float
            ∫ εᵀQε dt over [t0, t1].

        See Also
        --------
        drillctl.plant.hybrid_kernel.segment : this method compiled, events included (``fast=True``).
        drillctl.plant.kernels.advance_smooth : its smooth sub-steps compiled.
        """
        span = t1 - t0
        if span <= 0:
            return state, 0.0
        if self.fast:
            return self._advance_compiled(state, t0, t1, u, noise, laws, xd0, vd)
        nsub = max(1, int(np.ceil(span / self.h - 1e-9)))
        h = span / nsub
        if abs(h - self.h) <= _SAME_STEP * self.h:
            # t1 − t0 of a whole sample carries the rounding of t: use the nominal sub-step, so
            # that the propagators are computed once per mode and not once per interval.
            h = self.h
        x, modes, events = state.x, state.modes, state.events
        J = 0.0
        t = t0
        noise = np.asarray(noise, dtype=float)
        w_const = np.concatenate([[u], noise])
        n_events = 0
        end = t1
        tol = 1e-15 * max(1.0, abs(end))
        while end - t > tol:
            rest = end - t
            if abs(rest - h) <= _SAME_STEP * h:
                # the last sub-step: rest differs from h only by the rounding of t
                step, t_next = h, end
            else:
                step = min(h, rest)
                t_next = t + step
            x_new, x_mid, coeffs, event = self._substep(x, t, step, modes, laws, w_const)
            if event is None:
                J += self._simpson(x, x_mid, x_new, t, step, xd0, vd)
                x, t = x_new, t_next
                continue
            n_events += 1
            if n_events > _MAX_EVENTS_PER_INTERVAL:
                raise IntegrationError(_too_many_events(t))
            tau, j, new_mode = self._locate(x, step, modes, laws, coeffs, event)
            E_tau = self._expm_aug(modes, laws, tau)
            E_half = self._expm_aug(modes, laws, tau / 2)
            z0 = np.concatenate([x, coeffs])
            x_tau = (E_tau @ z0)[:self.nx]
            x_half = (E_half @ z0)[:self.nx]
            J += self._simpson(x, x_half, x_tau, t, tau, xd0, vd)
            x, t = x_tau, t + tau
            modes = modes[:j] + (new_mode,) + modes[j + 1:]
            events += 1
        return PlantState(x=x, modes=modes, events=events), J

    # ---- internals --------------------------------------------------------------------
    def _advance_compiled(self, state, t0, t1, u, noise, laws, xd0, vd):
        """:meth:`advance` by :func:`drillctl.plant.hybrid_kernel.segment`: the smooth sub-steps
        and the events (the same steps as below, compiled; the compiled loop integrates with it
        too)."""
        from .hybrid_kernel import scratch, segment  # numba, imported on first use (not with the core)

        half, full, Mz, law_par = self.mode_tables(laws)
        x = np.array(state.x, dtype=float)
        modes = np.array(state.modes, dtype=np.int64)
        work = self.__dict__.get("_work")
        if work is None:           # the kernel's scratch, made once (its boxing cost 15 µs an interval)
            work = self._work = scratch(self.nx, self.m)
        J, n_events, failed, t = segment(x, float(t0), float(t1), self.h, float(u), np.asarray(noise, dtype=float),
                                         modes, 0, half, full, Mz, law_par, np.asarray(xd0, dtype=float),
                                         np.asarray(vd, dtype=float), self.Q, self.vel_idx, _FIXED_POINT_ITERS,
                                         _SAME_STEP, _MAX_EVENTS_PER_INTERVAL, work)
        if failed:
            raise IntegrationError(_too_many_events(t))
        return PlantState(x=x, modes=tuple(int(v) for v in modes), events=state.events + n_events), J

    def mode_tables(self, laws: tuple[FrictionLaw, ...]):
        """(E_half, E_full, M_z, law rows) of every friction mode set under ``laws`` with the
        nominal sub-step, indexed [0, code] by :func:`drillctl.plant.hybrid_kernel.mode_code` (a
        friction law takes 3 modes, a driven torque 1; codes no mode set has are zeros). Kept
        per process for the last few (plant, bodies, h, laws): the controllers of a sweep point
        share them; the kernels only read them.

        Parameters
        ----------
        laws : tuple of FrictionLaw
            The friction law (or Sinusoid) of each friction torque.

        Returns
        -------
        tuple of numpy.ndarray
            E_half, E_full (1, 3^m, nx, nz), M_z (1, 3^m, nz, nz) and the law rows (m, 5).
        """
        try:
            key = (self._plant, self.bodies, self.h, laws)
            hit = _MODE_TABLES.get(key)
        except TypeError:                                   # a plant that does not hash: no sharing
            key, hit = None, None
        if hit is None:
            m, nz = self.m, self.nx + 3 * self.p
            nc = 3 ** m
            half, full = np.zeros((1, nc, self.nx, nz)), np.zeros((1, nc, self.nx, nz))
            Mz, law_par = np.zeros((1, nc, nz, nz)), np.zeros((m, 5))
            driven = [isinstance(lw, Sinusoid) for lw in laws]
            for code in range(nc):
                digits = [(code // 3 ** j) % 3 for j in range(m)]
                if any(d and dr for d, dr in zip(digits, driven)):
                    continue                                    # a driven torque's digit is 0
                modes = tuple(DRIVEN if dr else d - 1 for d, dr in zip(digits, driven))
                half[0, code], full[0, code], _, law_par = self.kernel_args(modes, laws, self.h)
                Mz[0, code] = self._aug_matrix(modes, laws)
            hit = (half, full, Mz, law_par)
            if key is not None:
                _MODE_TABLES[key] = hit
                if len(_MODE_TABLES) > 32:
                    _MODE_TABLES.popitem(last=False)
        return hit

    def kernel_args(self, modes: tuple[int, ...], laws: tuple[FrictionLaw, ...], h: float):
        """(E_half, E_full, modes, law rows) that :func:`kernels.advance_smooth` takes for the
        friction ``modes`` under ``laws`` with sub-step ``h`` [s] (cached per mode).

        Parameters
        ----------
        modes : tuple of int
            Mode of each friction body.
        laws : tuple of FrictionLaw
            The friction law (or Sinusoid) of each friction torque.
        h : float
            Sub-step [s].

        Returns
        -------
        tuple of numpy.ndarray
            E_half, E_full (their first nx rows), the modes (int64) and the law rows (m, 5).
        """
        key = (modes, laws, h)
        args = self._kcache.get(key)
        if args is None:
            E_half, E_full = self._propagators(modes, laws, h)
            law_par = np.array([[lw.amplitude, lw.omega, lw.phase, 0.0, 0.0] if isinstance(lw, Sinusoid)
                                else [lw.T_C, lw.T_B, lw.c_v, lw.f_T, lw.phi_c] for lw in laws],
                               dtype=float).reshape(len(laws), 5)
            args = (np.ascontiguousarray(E_half[:self.nx]), np.ascontiguousarray(E_full[:self.nx]),
                    np.array(modes, dtype=np.int64), law_par)
            if len(self._kcache) > 256:
                self._kcache.clear()
            self._kcache[key] = args
        return args

    def _mode_matrix(self, modes: tuple[int, ...], laws: tuple[FrictionLaw, ...]) -> np.ndarray:
        A_m = self.A.copy()
        for j, (mode, law) in enumerate(zip(modes, laws)):
            if mode == STICK:
                # T_F = c_s ω inside the band: D_j c_s e_ωᵀ joins the linear part.
                A_m[:, self.vel_idx[j]] += self.D[:, j] * law.stick_slope
        return A_m

    def _aug_matrix(self, modes, laws) -> np.ndarray:
        """Block matrix of the linear system with a quadratic input w(s) = w0 + w1 s + w2 s²:
        z = [x, w, w', w''], ż = [A_m x + B_in w, w', w'', 0]."""
        nx, p = self.nx, self.p
        size = nx + 3 * p
        Mz = np.zeros((size, size))
        Mz[:nx, :nx] = self._mode_matrix(modes, laws)
        Mz[:nx, nx:nx + p] = self.Bin
        Mz[nx:nx + p, nx + p:nx + 2 * p] = np.eye(p)
        Mz[nx + p:nx + 2 * p, nx + 2 * p:] = np.eye(p)
        return Mz

    def _expm_aug(self, modes, laws, tau: float) -> np.ndarray:
        return expm(self._aug_matrix(modes, laws) * tau)

    def _propagators(self, modes, laws, h: float):
        """(e^(M_z h/2), e^(M_z h)) of the friction ``modes`` under ``laws``, cached per mode.

        See Also
        --------
        drillctl.plant.hybrid_kernel._propagators_of : this method compiled (their first nx rows).
        """
        key = (modes, laws, h)
        hit = self._cache.get(key)
        if hit is None:
            Mz = self._aug_matrix(modes, laws)
            hit = (expm(Mz * (h / 2)), expm(Mz * h))
            if len(self._cache) > 256:
                self._cache.clear()
            self._cache[key] = hit
        return hit

    def _simpson(self, xa, xm, xb, t, h, xd0, vd) -> float:
        """∫ εᵀQε over [t, t+h] by Simpson's rule, ε = x − (xd0 + vd t).

        See Also
        --------
        drillctl.plant.hybrid_kernel._simpson : this method compiled.
        """
        ea = xa - reference_at(xd0, vd, t)
        em = xm - reference_at(xd0, vd, t + h / 2)
        eb = xb - reference_at(xd0, vd, t + h)
        Q = self.Q
        return h / 6.0 * (ea @ Q @ ea + 4.0 * (em @ Q @ em) + eb @ Q @ eb)

    @staticmethod
    def _quadratic(a: np.ndarray, b: np.ndarray, c: np.ndarray, h: float):
        """Coefficients (w, w', w'') at s = 0 of the quadratic through (0,a), (h/2,b), (h,c)."""
        w1 = (4 * b - 3 * a - c) / h
        w2 = 2 * (a - 2 * b + c) / h ** 2
        return a, w1, 2 * w2

    def _torques(self, omegas: np.ndarray, modes, laws, noise: np.ndarray, t: float) -> np.ndarray:
        """The torques outside the linear part at speeds ``omegas`` and time ``t``: the noise,
        the slipping branches and the driven (time-only) torques.

        See Also
        --------
        drillctl.plant.kernels._slip_torques : this method compiled.
        """
        out = noise.copy()
        for j, (mode, law) in enumerate(zip(modes, laws)):
            if mode == DRIVEN:
                out[j] += law.torque_at(float(omegas[j]), t)
            elif mode != STICK:
                out[j] += law.slip_branch(float(omegas[j]), mode)
        return out

    def _substep(self, x, t, h, modes, laws, w_const):
        """One collocation sub-step from time ``t``; returns x(h), x(h/2), the input
        coefficients and the first node that left its mode's region (or None).

        See Also
        --------
        drillctl.plant.kernels._substep : this method and :meth:`_check` compiled (one copy).
        """
        nx, p = self.nx, self.p
        E_half, E_full = self._propagators(modes, laws, h)
        u, noise = w_const[:1], w_const[1:]
        om0 = x[self.vel_idx]
        T0 = self._torques(om0, modes, laws, noise, t)
        driven = DRIVEN in modes
        # first guess at the nodes: the start's speeds (and the driven torques' own times)
        Ta = self._torques(om0, modes, laws, noise, t + h / 2) if driven else T0
        Tb = self._torques(om0, modes, laws, noise, t + h) if driven else T0
        slipping = any(md in (SLIP_POS, SLIP_NEG) for md in modes)
        zeros_p = np.zeros(p)
        coeffs = np.concatenate([w_const[:1], T0, zeros_p, zeros_p])
        iters = _FIXED_POINT_ITERS if slipping else 1
        vi = self.vel_idx
        for _ in range(iters):
            w0, w1, w2 = self._quadratic(T0, Ta, Tb, h)
            coeffs = np.concatenate([u, w0, [0.0], w1, [0.0], w2])
            z0 = np.concatenate([x, coeffs])
            om_half = E_half[vi] @ z0
            om_full = E_full[vi] @ z0
            if not slipping:
                break
            Ta = self._torques(om_half, modes, laws, noise, t + h / 2)
            Tb = self._torques(om_full, modes, laws, noise, t + h)
        z0 = np.concatenate([x, coeffs])
        x_half = E_half[:nx] @ z0
        x_full = E_full[:nx] @ z0
        event = self._check(x_half, x_full, modes, laws)
        return x_full, x_half, coeffs, event

    def _outside(self, omega: float, mode: int, law: FrictionLaw) -> bool:
        """Whether ω has left the region of ``mode`` (a driven torque never does).

        See Also
        --------
        drillctl.plant.kernels._outside : this method compiled.
        """
        if mode == DRIVEN:
            return False
        if mode == STICK:
            return abs(omega) > law.phi_c
        return mode * omega < law.phi_c

    def _check(self, x_half, x_full, modes, laws):
        for node, xs in ((0.5, x_half), (1.0, x_full)):
            for j, (mode, law) in enumerate(zip(modes, laws)):
                if self._outside(xs[self.vel_idx[j]], mode, law):
                    return node
        return None

    def _locate(self, x, h, modes, laws, coeffs, node_frac):
        """Earliest crossing in (0, node·h]: returns (τ, friction index, new mode), with the
        state at τ on the new side of the boundary.

        See Also
        --------
        drillctl.plant.hybrid_kernel._locate : this method compiled.
        """
        Mz = self._aug_matrix(modes, laws)
        z0 = np.concatenate([x, coeffs])

        def state_at(tau):
            return (expm(Mz * tau) @ z0)[:self.nx]

        hi = node_frac * h
        x_hi = state_at(hi)
        # which frictions cross within (0, hi]; take the earliest one
        best = None
        for j, (mode, law) in enumerate(zip(modes, laws)):
            vi = self.vel_idx[j]
            if not self._outside(x_hi[vi], mode, law):
                continue
            if mode == STICK:
                sgn = 1.0 if x_hi[vi] > 0 else -1.0
                fun = lambda s, vi=vi, law=law, sgn=sgn: sgn * state_at(s)[vi] - law.phi_c
            else:
                fun = lambda s, vi=vi, law=law, mode=mode: law.phi_c - mode * state_at(s)[vi]
            tau = _illinois(fun, 0.0, hi)
            if best is None or tau < best[0]:
                if mode == STICK:
                    new_mode = SLIP_POS if sgn > 0 else SLIP_NEG
                else:
                    new_mode = STICK
                best = (tau, j, new_mode)
        if best is None:
            # The node was outside only by rounding: the cached propagator that flagged it and
            # the expm recomputed here differ by ~1 ulp. Take the crossing at the node itself,
            # for the friction closest to its boundary (a grazing contact, not a failure).
            def margin(j):
                om, law = x_hi[self.vel_idx[j]], laws[j]
                return law.phi_c - abs(om) if modes[j] == STICK else modes[j] * om - law.phi_c
            j = min(range(len(modes)), key=margin)
            om = x_hi[self.vel_idx[j]]
            new_mode = (SLIP_POS if om > 0 else SLIP_NEG) if modes[j] == STICK else STICK
            best = (hi, j, new_mode)
        return best


def _too_many_events(t: float) -> str:
    return f"more than {_MAX_EVENTS_PER_INTERVAL} friction mode changes in one sampling interval at t = {t:.6f} s"


def _illinois(fun, a: float, b: float, tol: float = 1e-14, maxiter: int = 100) -> float:
    """Root of ``fun`` in [a, b] with fun(a) ≤ 0 < fun(b) by the Illinois variant of regula
    falsi; returns a point where fun > 0 (on the new side), within ``tol`` relative of b.

    See Also
    --------
    drillctl.plant.hybrid_kernel._illinois : this function compiled on the crossing function.
    """
    fa, fb = fun(a), fun(b)
    if fb <= 0:
        return b
    if fa > 0:
        return a
    side = 0
    for _ in range(maxiter):
        if b - a <= tol * max(abs(b), 1e-12) + 1e-18:
            break
        c = b - fb * (b - a) / (fb - fa)
        if not a < c < b:
            c = 0.5 * (a + b)
        fc = fun(c)
        if fc > 0:
            b, fb = c, fc
            if side == 1:
                fa *= 0.5
            side = 1
        else:
            a, fa = c, fc
            if side == -1:
                fb *= 0.5
            side = -1
    return b
