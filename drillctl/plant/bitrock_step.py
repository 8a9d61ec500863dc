"""The fixed-step scheme of a lumped chain drilling under the RGD bit–rock law
(:mod:`drillctl.plant.bitrock`), with the bottom-hole profile as its history buffer.

One step of length h = ``dt``, from t_j to t_j+1 = t_j + h:

1. **Depth of cut.** The profile holds the bit's axial position U and the time at the angles
   θ_k = k Δθ, Δθ = 2π/(n · history_cells), when the bit first reached each, and at the furthest
   angle Φ_max it has reached (the head). The surface under a blade is the last pass over it:
   turning into new rock (Φ ≥ Φ_max − Δθ: at its chip within a cell, so a held bit whose angle
   creeps by rounding keeps its cut) that of the blade ahead, θ* = Φ(t_j) − 2π/n; back on rock it
   has cut (Φ < Φ_max − Δθ, after turning backwards), the latest of its own passes,
   θ* = Φ + (2π/n) ⌊(Φ_max − Φ) n/2π⌋, so a bit that turns back loses its chip and does not cut.
   U(t_j − t_n) and t_j − t_n are the linear interpolations of the profile at θ* (second order in
   Δθ; a convex combination, so it cannot amplify anything), and d_j = n (U_j − U(t_j − t_n)).
2. **Torque on bit, held over the step** (first order in h). With the bit on bottom (d_j > 0)
   the bit takes any torque in [−T_f, T_c(d_j) + T_f]: it is the torque that brings the bit to
   rest at t_j+1, clamped to that interval (the set-valued contact at ω = 0, taken as
   Aarsnes & Shor take their static band); off bottom the torque is 0. The chain is then
   advanced *exactly* with the voltage and that torque held (the ZOH matrices (22) at h).
3. **Axial motion**, symplectic Euler: M (V_j+1 − V_j)/h = F_hook − c_a V_j+1 − W_c(d_j) − W_f,
   U_j+1 = U_j + h V_j+1, where W_f ∈ [0, a ℓ σ] is the contact force that brings V to rest
   within the step, clamped (on bottom; 0 off bottom); the damping is implicit, so it only adds
   dissipation. Stable for h ω_a < 2,
   ω_a = √((n ζ a ε + k_hook)/M) the instantaneous stiffness of the cut and the hook over M; the
   scheme is refused beyond h ω_a = 1 (:meth:`BitRock.stability_problem`).
4. **History.** Each θ_k the bit passed during the step beyond Φ_max is stored with U and t
   interpolated linearly in the step, U no higher than the surface the blade passed over
   (max(U, S(θ_k − 2π/n)): a bit off bottom leaves the rock as it was), and the head moves to the
   step's end. The ring holds
   2 · history_cells + 8 angles (θ* never lies more than 2π/n + Δθ behind the head).

Steady drilling (constant ω and V, U and Φ linear in t) is reproduced to rounding: the held
torque and force are the exact ones, linear interpolation is exact on a linear profile, and the
chain's step is exact. Jx is Simpson's rule on each step, the state at the midpoint from the
same held inputs.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from .bitrock import BitRock
from .chain import Plant, discretise
from .friction import SLIP_NEG, SLIP_POS, STICK
from .laws import reference_at

__all__ = ["BitRockIntegrator", "BitRockState", "RECORDED"]

#: what each step leaves on the state for the trace: name → (unit, description)
RECORDED = {
    "bit_rop": ("m/s", "rate of penetration over the sampling interval to t_k, (U(t_k) - U(t_k - Ts)) / Ts"),
    "bit_wob": ("N", "weight on bit W = W_c + W_f, mean over the sampling interval to t_k"),
    "bit_tob": ("N m", "torque on bit, mean over the sampling interval to t_k (the law's, without friction noise)"),
    "bit_depth": ("m", "depth of cut per revolution d = n (U(t) - U(t - t_n))"),
    "bit_delay": ("s", "t_n, the time of the last 2 pi/n of the bit's rotation"),
    "bit_position": ("m", "axial position U of the bit (down positive, 0 at t = 0)"),
}


@dataclass
class BitRockState:
    """The plant state of a bit drilling: the chain's ``x`` [rad, rad/s, N m] and ``modes``
    (STICK while the bit is held at rest) as :class:`~drillctl.plant.integrator.PlantState` has
    them, the axial U [m] and V [m/s], the time t [s], the profile ring (``prof_U`` [m],
    ``prof_t`` [s] at θ_k, ``k_hi`` the newest k) and what the last step did.

    Attributes
    ----------
    x : numpy.ndarray
        The chain's state [φ (rad), φ̇ (rad/s), T_D (N m)].
    modes : tuple of int
        The bit's mode (STICK while held at rest, else the direction of rotation).
    events : int
        Number of mode changes so far.
    U : float
        Axial position of the bit [m] (down positive, 0 at t = 0).
    V : float
        Axial speed of the bit [m/s].
    t : float
        Time [s].
    k_hi : int
        The newest k of the profile ring.
    head : tuple of float
        (Φ_max [rad], U [m], t [s]) where the bit has turned furthest.
    prof_U, prof_t : numpy.ndarray
        The profile ring: U [m] and t [s] at each θ_k.
    torques : numpy.ndarray
        The TOB of the last step [N m], shape (1,).
    wob : float
        The WOB of the last step [N].
    depth : float
        Depth of cut d [m] at the last step.
    delay : float
        t_n [s] at the last step.
    means : tuple of float
        Means over the sampling interval that ended at t: ROP [m/s], WOB [N], TOB [N m].
    """

    x: np.ndarray
    modes: tuple[int, ...]
    events: int = 0
    U: float = 0.0
    V: float = 0.0
    t: float = 0.0
    k_hi: int = 0
    #: (Φ_max [rad], U [m], t [s]) where the bit has turned furthest
    head: tuple[float, float, float] = (0.0, 0.0, 0.0)
    prof_U: np.ndarray = field(default_factory=lambda: np.zeros(0))
    prof_t: np.ndarray = field(default_factory=lambda: np.zeros(0))
    torques: np.ndarray = field(default_factory=lambda: np.zeros(1))
    wob: float = 0.0
    depth: float = 0.0
    delay: float = 0.0
    #: means over the sampling interval that ended at t: ROP [m/s], WOB [N], TOB [N m]
    means: tuple[float, float, float] = (0.0, 0.0, 0.0)

    def recorded(self) -> dict[str, float]:
        """The values of :data:`RECORDED` now.

        Returns
        -------
        dict of str to float
            Each name of :data:`RECORDED` and its value, in its unit.
        """
        rop, wob, tob = self.means
        return {"bit_rop": rop, "bit_wob": wob, "bit_tob": tob,
                "bit_depth": self.depth, "bit_delay": self.delay, "bit_position": self.U}


class BitRockIntegrator:
    """The :class:`~drillctl.plant.integrator.HybridIntegrator` interface (``initial_state``,
    ``advance_sample``) for :class:`~drillctl.sim.simulate.ClosedLoop`, stepping a chain with an
    RGD bit by the scheme of this module.

    Parameters
    ----------
    plant : Plant
        The chain (its DC motor drives body 0).
    bit : BitRock
        The :class:`~drillctl.plant.bitrock.BitRock` (its ``body`` is the friction body).
    omega_d : float
        The set-point speed [rad/s]; the history before t = 0 is steady drilling there.
    Ts : float
        The sampling period [s], a whole number of steps ``bit.dt``.
    Q : numpy.ndarray
        The weight of Jx (44).
    """

    def __init__(self, plant: Plant, bit: BitRock, omega_d: float, Ts: float, Q: np.ndarray):
        steps = Ts / bit.dt
        if abs(steps - round(steps)) > 1e-9 * steps:
            raise ValueError(f"Ts = {Ts:g} s is not a whole number of bit-rock steps dt = {bit.dt:g} s")
        self.bit, self.law, self.steps, self.h = bit, bit.law, int(round(steps)), Ts / round(steps)
        A, B, D = plant.matrices((bit.body,))
        full, half = discretise(A, B, D, self.h), discretise(A, B, D, self.h / 2)
        self.E, self.Gu, self.Gt = full.A_d, full.B_d[:, 0], full.D_d[:, 0]
        self.E2, self.Gu2, self.Gt2 = half.A_d, half.B_d[:, 0], half.D_d[:, 0]
        self.i_phi, self.i_om = plant.angle_index(bit.body), plant.velocity_index(bit.body)
        self.Q = np.asarray(Q, dtype=float)
        self.steady = bit.steady(omega_d)
        self.omega_d = omega_d
        self.ring = 2 * bit.history_cells + 8
        self.sector = 2.0 * math.pi / self.law.n_blades

    def initial_state(self, x0: np.ndarray, laws=None, V0: float = 0.0) -> BitRockState:
        """The state at t = 0 from the chain's ``x0`` and the bit's speed ``V0`` [m/s], at U = 0;
        the profile is that of steady drilling at the set-point up to t = 0 (Φ = Φ_0 + ω_d t,
        U = V_d t for t ≤ 0): a bit that has drilled, then stopped (or not) on bottom.

        Parameters
        ----------
        x0 : numpy.ndarray
            The chain's state at t = 0 [rad, rad/s, N m].
        laws : object, optional
            Unused (the interface of :class:`~drillctl.plant.integrator.HybridIntegrator`).
        V0 : float, optional
            The bit's axial speed [m/s].

        Returns
        -------
        BitRockState
            The state at t = 0.
        """
        x0 = np.array(x0, dtype=float)
        phi0, cell, s = float(x0[self.i_phi]), self.bit.cell, self.steady
        k_hi = math.floor(phi0 / cell)
        ks = np.arange(k_hi - self.ring + 1, k_hi + 1)
        times = (ks * cell - phi0) / self.omega_d                    # ≤ 0: when the bit passed θ_k
        prof_U, prof_t = np.zeros(self.ring), np.zeros(self.ring)
        prof_U[ks % self.ring], prof_t[ks % self.ring] = s.V * times, times
        state = BitRockState(x=x0, modes=(self.bit.mode(float(x0[self.i_om])),), U=0.0, V=float(V0), t=0.0,
                             k_hi=k_hi, head=(phi0, 0.0, 0.0), prof_U=prof_U, prof_t=prof_t)
        d, delay = self._depth(state)
        state.depth, state.delay = d, delay
        if d > 0 and x0[self.i_om] > 0:                                 # drilling: the law's torque and force
            W_c, T_c = self.law.cutting(d)
            W_f, T_f = self.law.contact
            state.torques, state.wob = np.array([T_c + T_f]), W_c + W_f
            state.means = (float(V0), W_c + W_f, T_c + T_f)
        return state

    def _lookup(self, state: BitRockState, theta: float) -> tuple[float, float]:
        """(U, t) of the profile at the angle ``theta`` [rad], linear between the stored θ_k (the
        oldest stored where ``theta`` is older still)."""
        q = theta / self.bit.cell
        k = math.floor(q)
        frac = q - k
        oldest = state.k_hi - self.ring + 1
        if k < oldest:
            k, frac = oldest, 0.0
        if k >= state.k_hi:                                             # between θ_k_hi and the head
            i = state.k_hi % self.ring
            phi_h, U_h, t_h = state.head
            span = phi_h - state.k_hi * self.bit.cell
            w = min(max((theta - state.k_hi * self.bit.cell) / span, 0.0), 1.0) if span > 0 else 0.0
            return state.prof_U[i] + w * (U_h - state.prof_U[i]), state.prof_t[i] + w * (t_h - state.prof_t[i])
        i, j = k % self.ring, (k + 1) % self.ring
        return (state.prof_U[i] + frac * (state.prof_U[j] - state.prof_U[i]),
                state.prof_t[i] + frac * (state.prof_t[j] - state.prof_t[i]))

    def _depth(self, state: BitRockState) -> tuple[float, float]:
        """(d [m], t_n [s]) now: d = n (U(t) − U(t − t_n)), t − t_n the last pass over the
        surface under the blade (Φ(t) − Φ(t − t_n) = 2π/n while the bit turns into new rock)."""
        phi, phi_max = float(state.x[self.i_phi]), state.head[0]
        if phi >= phi_max - self.bit.cell:                              # at its chip (within a cell)
            theta = phi - self.sector
        else:                                                           # back on its own cut
            theta = phi + self.sector * math.floor((phi_max - phi) / self.sector)
        U_past, t_past = self._lookup(state, theta)
        return self.law.n_blades * (state.U - U_past), state.t - t_past

    def _hook_force(self, state: BitRockState) -> float:
        """The hook's force on the bit [N]: ``load`` its constant, ``rop`` k_h (U_top − U) with
        the top at stretch + V_0 t."""
        hook = self.bit.hook
        if hook.kind == "load":
            return hook.wob
        return hook.stiffness * (self.steady.stretch + hook.rop * state.t - state.U)

    def _torque(self, x: np.ndarray, u: float, noise: float, on_bottom: bool, T_cut: float) -> float:
        """The TOB held over the step [N m]: the torque that brings the bit to rest at the
        step's end, clamped to [−T_f, T_c + T_f] on bottom; 0 off bottom."""
        if not on_bottom:
            return 0.0
        _, T_f = self.law.contact
        om_free = float(self.E[self.i_om] @ x + self.Gu[self.i_om] * u + self.Gt[self.i_om] * noise)
        g = float(self.Gt[self.i_om])                                   # < 0: a torque slows the bit
        T_rest = -om_free / g
        return min(max(T_rest, -T_f), T_cut + T_f)

    def _axial(self, state: BitRockState, on_bottom: bool, W_c: float) -> tuple[float, float, float]:
        """(U, V, WOB) after the step: symplectic Euler, the damping implicit, with the contact
        force that brings V to rest within the step, clamped to [0, a ℓ σ] (0 off bottom)."""
        M, h, V = self.bit.mass, self.h, state.V
        F = self._hook_force(state) - W_c
        W_f = 0.0
        if on_bottom:
            W_f = min(max(M * V / h + F, 0.0), self.law.contact[0])
        V_new = (V + h * (F - W_f) / M) / (1.0 + h * self.bit.damping / M)   # M ΔV/h = F − W_f − c_a V_j+1
        return state.U + h * V_new, V_new, W_c + W_f

    def _record(self, state: BitRockState, phi_a: float, U_a: float, t_a: float) -> None:
        """Store every θ_k the step passed above the newest (U, t linear in the step)."""
        phi_b, cell = float(state.x[self.i_phi]), self.bit.cell
        if phi_b <= state.head[0]:
            return
        k_new = math.floor(phi_b / cell)
        for k in range(state.k_hi + 1, k_new + 1):
            s = (k * cell - phi_a) / (phi_b - phi_a)
            i = k % self.ring
            # the rock left behind the blade: its cut, or the surface it passed above (off bottom)
            ahead, _ = self._lookup(state, k * cell - self.sector)
            state.prof_U[i] = max(U_a + s * (state.U - U_a), ahead)
            state.prof_t[i] = t_a + s * (state.t - t_a)
        state.k_hi = max(state.k_hi, k_new)
        state.head = (phi_b, state.U, state.t)

    def step(self, state: BitRockState, u: float, noise: float, xd0: np.ndarray, vd: np.ndarray) -> float:
        """Advance ``state`` in place by one step h with the voltage ``u`` [V] and the friction
        noise ``noise`` [N m] held; returns ∫ εᵀQε dt over the step (Simpson).

        Parameters
        ----------
        state : BitRockState
            Advanced in place.
        u : float
            Held voltage [V].
        noise : float
            Held friction noise [N m].
        xd0, vd : numpy.ndarray
            Reference x_d(0) and its rate v_d of the stage (13).

        Returns
        -------
        float
            ∫ εᵀQε dt over the step.
        """
        x, h = state.x, self.h
        d, delay = self._depth(state)
        on_bottom = d > 0.0
        W_c, T_c = self.law.cutting(d)
        T = self._torque(x, u, noise, on_bottom, T_c)
        w = T + noise
        x_mid = self.E2 @ x + self.Gu2 * u + self.Gt2 * w
        x_new = self.E @ x + self.Gu * u + self.Gt * w                  # (22): exact with u, T held
        if on_bottom and -self.law.contact[1] < T < T_c + self.law.contact[1]:
            x_new[self.i_om] = 0.0                                      # held: at rest to the bit
        phi_a, U_a, t_a = float(x[self.i_phi]), state.U, state.t
        state.U, state.V, state.wob = self._axial(state, on_bottom, W_c)
        t = state.t
        ea, em, eb = (x - reference_at(xd0, vd, t), x_mid - reference_at(xd0, vd, t + h / 2),
                      x_new - reference_at(xd0, vd, t + h))
        dJ = h / 6.0 * (ea @ self.Q @ ea + 4.0 * (em @ self.Q @ em) + eb @ self.Q @ eb)
        state.x, state.t = x_new, t + h
        state.torques, state.depth, state.delay = np.array([T]), d, delay
        om = float(x_new[self.i_om])
        mode = STICK if om == 0.0 else SLIP_POS if om > 0 else SLIP_NEG
        if mode != state.modes[0]:
            state.modes, state.events = (mode,), state.events + 1
        if float(x_new[self.i_phi]) > phi_a:
            self._record(state, phi_a, U_a, t_a)
        return dJ

    def advance_sample(self, state: BitRockState, t0: float, t1: float, u: float, noise: np.ndarray,
                       stages) -> tuple[BitRockState, float]:
        """One sampling interval [t0, t1] [s]: ``steps`` steps with ``u`` [V] and ``noise[0]``
        [N m] held; returns the new state and ∫ εᵀQε dt (against the stage's reference).

        Parameters
        ----------
        state : BitRockState
            The state at t0 (not changed).
        t0, t1 : float
            The sampling interval [s].
        u : float
            Held voltage [V].
        noise : numpy.ndarray
            Held friction noise [N m] (the first entry).
        stages : StageTable
            The references in force (the stage at t0).

        Returns
        -------
        state : BitRockState
            The state at t1.
        J : float
            ∫ εᵀQε dt over the interval.
        """
        ref = stages.at(t0).ref
        new = BitRockState(x=state.x.copy(), modes=state.modes, events=state.events, U=state.U, V=state.V,
                           t=t0, k_hi=state.k_hi, head=state.head, prof_U=state.prof_U.copy(),
                           prof_t=state.prof_t.copy())
        J = wob = tob = 0.0
        for _ in range(self.steps):
            J += self.step(new, float(u), float(noise[0]), ref.x0, ref.v)
            wob, tob = wob + new.wob, tob + float(new.torques[0])
        new.t = t1
        new.means = ((new.U - state.U) / (t1 - t0), wob / self.steps, tob / self.steps)
        return new, J
