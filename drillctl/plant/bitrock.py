"""The bit–rock interaction of Richard, Germay & Detournay (RGD), "A simplified model to explore
the root cause of stick–slip vibrations in drilling systems with drag bits", J. Sound Vib. 305
(2007) 432–456, on a lumped chain: the bit has an axial degree of freedom U (its position, down
positive) beside its angle Φ, and the weight and torque on bit follow from the depth of cut.

The law (RGD section 2; the notation of the issue and of docs/model.md, section 16):

- depth of cut, per revolution, d(t) = n (U(t) − U(t − t_n)), where t_n, the time the bit took
  to turn the last 2π/n, solves Φ(t) − Φ(t − t_n) = 2π/n (a state-dependent delay);
- cutting: W_c = ζ a ε d, T_c = ½ a² ε d;
- frictional contact of the wear flats: W_f = a ℓ σ, T_f = ½ μ γ a W_f;
- the bit is on bottom while d > 0; with d ≤ 0 it has left the bottom and W = T = 0.

The contact is set-valued where the motion it resists stops: a bit at rest holds any torque in
[−T_f, T_c + T_f] and any contact force in [0, a ℓ σ] (:mod:`drillctl.plant.bitrock_step` says how
the scheme takes that). A steady drilling state at bit speed ω and rate of penetration V has
d = 2π V / ω (t_n = 2π/(n ω)), W = ζ a ε d + a ℓ σ and T = ½ a² ε d + ½ μ γ a² ℓ σ: the
operating point every controller is designed around.
"""
from __future__ import annotations

import cmath
import math
from dataclasses import dataclass

from .friction import SLIP_NEG, SLIP_POS, STICK

__all__ = ["BitRockLaw", "Hook", "BitRock", "SteadyDrilling", "HOOK_KINDS", "STABILITY_MARGIN"]

#: the hook's boundary conditions: a constant force on the bit, or a top moving at a set ROP
HOOK_KINDS = ("load", "rop")
#: the axial step is refused unless dt·ω_a ≤ this (symplectic Euler is stable for dt·ω_a < 2)
STABILITY_MARGIN = 1.0


def _finite_nonneg(obj, names) -> None:
    for name in names:
        v = getattr(obj, name)
        if not (math.isfinite(v) and v >= 0):
            raise ValueError(f"{name} must be finite and >= 0, got {v}")


@dataclass(frozen=True)
class BitRockLaw:
    """The RGD interface law of a drag bit.

    Attributes
    ----------
    a : float
        Bit radius [m].
    epsilon : float
        Intrinsic specific energy ε of the rock [Pa].
    zeta : float
        Ratio ζ of the vertical to the horizontal cutting force on a cutter [-].
    sigma : float
        Contact stress σ under the wear flats [Pa].
    ell : float
        Total wear-flat length ℓ [m].
    mu : float
        Friction coefficient μ of the wear flats [-].
    gamma : float
        Bit geometry factor γ [-].
    n_blades : int
        Number of blades n [-], ≥ 1.

    Examples
    --------
    The steady state d = 2π V/ω and its weight and torque:

    >>> law = BitRockLaw(a=0.108, epsilon=60e6, zeta=0.6, sigma=60e6, ell=1e-3, mu=0.6, gamma=1.0, n_blades=4)
    >>> d, W, T = law.steady(V=1e-3, omega=2 * math.pi)                 # 1 mm/s at one turn a second
    >>> round(d, 12), round(W, 3), round(T, 3)
    (0.001, 10368.0, 559.872)
    """

    a: float
    epsilon: float
    zeta: float
    sigma: float
    ell: float
    mu: float
    gamma: float
    n_blades: int

    def __post_init__(self) -> None:
        if not (math.isfinite(self.a) and self.a > 0):
            raise ValueError(f"a must be > 0 m, got {self.a}")
        _finite_nonneg(self, ("epsilon", "zeta", "sigma", "ell", "mu", "gamma"))
        if int(self.n_blades) != self.n_blades or self.n_blades < 1:
            raise ValueError(f"n_blades must be an integer >= 1, got {self.n_blades}")

    def cutting(self, d: float) -> tuple[float, float]:
        """(W_c [N], T_c [N m]) of the cut at depth ``d`` [m per revolution]: ζ a ε d and ½ a² ε d
        while d > 0, 0 otherwise.

        Parameters
        ----------
        d : float
            Depth of cut [m per revolution].

        Returns
        -------
        W_c : float
            Cutting weight [N].
        T_c : float
            Cutting torque [N m].
        """
        if d <= 0.0:
            return 0.0, 0.0
        return self.zeta * self.a * self.epsilon * d, 0.5 * self.a * self.a * self.epsilon * d

    @property
    def contact(self) -> tuple[float, float]:
        """(W_f [N], T_f [N m]) of the wear flats fully mobilised: a ℓ σ and ½ μ γ a W_f."""
        W_f = self.a * self.ell * self.sigma
        return W_f, 0.5 * self.mu * self.gamma * self.a * W_f

    @property
    def axial_stiffness(self) -> float:
        """∂W_c/∂U at fixed history, n ζ a ε [N/m]: the instantaneous stiffness of the cut."""
        return self.n_blades * self.zeta * self.a * self.epsilon

    def steady(self, V: float, omega: float) -> tuple[float, float, float]:
        """(d [m], W [N], T [N m]) of steady drilling at ROP ``V`` [m/s] and bit speed ``omega``
        [rad/s] > 0: d = 2π V/ω, W = W_c + W_f, T = T_c + T_f.

        Parameters
        ----------
        V : float
            Rate of penetration [m/s].
        omega : float
            Bit speed [rad/s], > 0.

        Returns
        -------
        d : float
            Depth of cut [m].
        W : float
            Weight on bit [N].
        T : float
            Torque on bit [N m].
        """
        d = 2.0 * math.pi * V / omega
        W_c, T_c = self.cutting(d)
        W_f, T_f = self.contact
        return d, W_c + W_f, T_c + T_f


@dataclass(frozen=True)
class Hook:
    """The boundary condition at the top of the axial string.

    Attributes
    ----------
    kind : {'load', 'rop'}
        ``load``: a constant force ``wob`` on the bit (the weight of the BHA less the hook
        load); ``rop``: the top moves down at ``rop`` and pulls the bit through an axial spring
        of ``stiffness``.
    wob : float
        The force of ``load`` [N].
    rop : float
        The top's speed of ``rop`` [m/s].
    stiffness : float
        The axial stiffness between the top and the bit of ``rop`` [N/m].
    """

    kind: str
    wob: float = 0.0
    rop: float = 0.0
    stiffness: float = 0.0

    def __post_init__(self) -> None:
        if self.kind not in HOOK_KINDS:
            raise ValueError(f"hook kind must be one of {HOOK_KINDS}, got {self.kind!r}")
        _finite_nonneg(self, ("wob", "rop", "stiffness"))
        if self.kind == "rop" and not (self.rop > 0 and self.stiffness > 0):
            raise ValueError("a rop hook needs rop > 0 m/s and stiffness > 0 N/m")
        if self.kind == "load" and not self.wob > 0:
            raise ValueError("a load hook needs wob > 0 N")


@dataclass(frozen=True)
class SteadyDrilling:
    """The steady drilling state at a bit speed: ROP V [m/s], depth of cut d [m], WOB W [N],
    TOB T [N m], delay t_n [s], and the hook's pre-stretch [m] (``rop``; 0 for ``load``).

    Attributes
    ----------
    V : float
        Rate of penetration [m/s].
    d : float
        Depth of cut [m].
    W : float
        Weight on bit [N].
    T : float
        Torque on bit [N m].
    t_n : float
        The delay 2π/(n ω) between two blades [s].
    stretch : float
        The hook spring's pre-stretch [m] (``rop``; 0 for ``load``).
    """

    V: float
    d: float
    W: float
    T: float
    t_n: float
    stretch: float


@dataclass(frozen=True)
class BitRock:
    """The bit of a lumped chain drilling under the RGD law, with its axial motion.

    It takes the place of a friction law on ``body`` (the torque it puts there is the TOB), and
    is stepped by :class:`drillctl.plant.bitrock_step.BitRockIntegrator`.

    Attributes
    ----------
    body : int
        The chain's body the bit is (usually the last).
    law : BitRockLaw
        The interface law.
    mass : float
        The axial mass M of bit and BHA [kg].
    damping : float
        Axial viscous damping c_a to the hole [N s/m].
    hook : Hook
        The boundary condition at the top.
    dt : float
        The fixed time step of the scheme, also the history's sampling interval [s].
    history_cells : int
        Cells of the bottom-hole profile per blade sector 2π/n (its angular resolution).
    omega_max : float
        The fastest bit speed the history must resolve [rad/s].

    Examples
    --------
    >>> law = BitRockLaw(a=0.108, epsilon=60e6, zeta=0.6, sigma=60e6, ell=1e-3, mu=0.6, gamma=1.0, n_blades=4)
    >>> bit = BitRock(body=3, law=law, mass=100.0, damping=0.0, hook=Hook("rop", rop=1e-3, stiffness=1e6),
    ...               dt=1e-4, history_cells=50, omega_max=50.0)
    >>> s = bit.steady(2 * math.pi)
    >>> round(s.d, 12), round(s.t_n, 12), round(bit.operating_torque(2 * math.pi), 3)
    (0.001, 0.25, 559.872)
    """

    body: int
    law: BitRockLaw
    mass: float
    damping: float
    hook: Hook
    dt: float
    history_cells: int
    omega_max: float

    def __post_init__(self) -> None:
        if not (math.isfinite(self.mass) and self.mass > 0):
            raise ValueError(f"mass must be > 0 kg, got {self.mass}")
        _finite_nonneg(self, ("damping",))
        if not (math.isfinite(self.dt) and self.dt > 0):
            raise ValueError(f"dt must be > 0 s, got {self.dt}")
        if int(self.history_cells) != self.history_cells or self.history_cells < 2:
            raise ValueError(f"history_cells must be an integer >= 2, got {self.history_cells}")
        if not (math.isfinite(self.omega_max) and self.omega_max > 0):
            raise ValueError(f"omega_max must be > 0 rad/s, got {self.omega_max}")

    @property
    def cell(self) -> float:
        """Δθ = 2π/(n · history_cells), the angular spacing of the stored profile [rad]."""
        return 2.0 * math.pi / (self.law.n_blades * self.history_cells)

    @property
    def omega_axial(self) -> float:
        """ω_a = √((n ζ a ε + k_h)/M) [rad/s]: the fastest axial motion the step must follow."""
        k = self.law.axial_stiffness + (self.hook.stiffness if self.hook.kind == "rop" else 0.0)
        return math.sqrt(k / self.mass)

    def stability_problem(self) -> tuple[str, str] | None:
        """(field, why) of the first condition of the scheme the numbers break, or None.

        - stability of the axial step (symplectic Euler on the cut's instantaneous stiffness):
          dt·ω_a ≤ :data:`STABILITY_MARGIN` (the scheme's limit is dt·ω_a < 2);
        - resolution of the history: the bit turns at most one cell a step up to ``omega_max``,
          ω_max·dt ≤ Δθ (the CFL number of the transport form of the delay).

        Returns
        -------
        tuple of (str, str) or None
            The field to change and why, or None when the scheme is stable and resolved.
        """
        wa = self.omega_axial
        if self.dt * wa > STABILITY_MARGIN:
            return "dt", (f"dt = {self.dt:g} s breaks the axial step's stability condition dt*omega_a <= "
                          f"{STABILITY_MARGIN:g} (omega_a = sqrt((n zeta a epsilon + k_hook)/M) = {wa:.4g} rad/s): "
                          f"use dt <= {STABILITY_MARGIN / wa:.3g} s")
        if self.omega_max * self.dt > self.cell * (1.0 + 1e-12):
            return "history_cells", (f"history_cells = {self.history_cells} is finer than the step resolves: "
                                     f"omega_max*dt = {self.omega_max * self.dt:.4g} rad > the cell 2 pi/(n cells) = "
                                     f"{self.cell:.4g} rad; use history_cells <= "
                                     f"{int(2 * math.pi / (self.law.n_blades * self.omega_max * self.dt))} "
                                     "or a smaller dt")
        return None

    def steady(self, omega: float) -> SteadyDrilling:
        """The steady drilling state at bit speed ``omega`` [rad/s] > 0 under the hook.

        ``load``: the hook's force carries the cut, the contact and the damping,
        W_s = ζ a ε 2πV/ω + a ℓ σ + c_a V, which gives V; ``rop``: V is the top's speed and the
        spring is stretched by (W + c_a V)/k_h.

        Parameters
        ----------
        omega : float
            Bit speed [rad/s], > 0.

        Returns
        -------
        SteadyDrilling
            V, d, W, T, t_n and the hook's stretch.

        Raises
        ------
        ValueError
            When ``omega`` ≤ 0, or a ``load`` hook's wob does not exceed the contact force.
        """
        if not omega > 0:
            raise ValueError(f"steady drilling needs a bit speed > 0 rad/s, got {omega}")
        law, hook = self.law, self.hook
        W_f, _ = law.contact
        if hook.kind == "load":
            slope = law.zeta * law.a * law.epsilon * 2.0 * math.pi / omega + self.damping   # [N s/m]
            V = (hook.wob - W_f) / slope if slope > 0 else 0.0
            if not V > 0:
                raise ValueError(f"hook wob = {hook.wob:g} N does not exceed the contact force a ell sigma = "
                                 f"{W_f:g} N: the bit would not cut (no steady drilling state)")
        else:
            V = hook.rop
        d, W, T = law.steady(V, omega)
        stretch = (W + self.damping * V) / hook.stiffness if hook.kind == "rop" else 0.0
        return SteadyDrilling(V=V, d=d, W=W, T=T, t_n=2.0 * math.pi / (law.n_blades * omega), stretch=stretch)

    def axial_roots(self, omega: float, count: int = 3) -> list[complex]:
        """The rightmost roots s [1/s] of the axial motion linearised about steady drilling at
        the bit speed ``omega`` [rad/s] > 0, the rotation held steady (RGD's delay equation):

            M s² + c_a s + k_h + K (1 − e^(−s t_n)) = 0,   K = n ζ a ε,  t_n = 2π/(n ω),

        each found by Newton's method from the ℑ-axis crossing of a delay branch, 2π j/t_n and
        the axial frequency √((K + k_h)/M); the steady state is linearly stable when every
        real part is < 0 (RGD: never, for c_a = 0 and k_h = 0).

        Parameters
        ----------
        omega : float
            Bit speed [rad/s], > 0.
        count : int, optional
            How many roots.

        Returns
        -------
        list of complex
            The roots with ℑ s > 0, rightmost first [1/s].
        """
        K, M, c = self.law.axial_stiffness, self.mass, self.damping
        k_h = self.hook.stiffness if self.hook.kind == "rop" else 0.0
        tau = 2.0 * math.pi / (self.law.n_blades * omega)
        w_a = math.sqrt((K + k_h) / M)
        starts = [complex(0.0, 2.0 * math.pi * j / tau) for j in range(1, int(2 * w_a * tau / (2 * math.pi)) + 2)]
        found: list[complex] = []
        for s in starts + [complex(0.0, w_a)]:
            for _ in range(100):                                        # Newton on f(s) = 0
                e = cmath.exp(-s * tau)
                f = M * s * s + c * s + k_h + K * (1.0 - e)
                step = f / (2.0 * M * s + c + K * tau * e)
                s -= step
                if abs(step) < 1e-12 * max(1.0, abs(s)):
                    break
            if s.imag > 0 and all(abs(s - r) > 1e-6 * max(1.0, abs(r)) for r in found):
                found.append(s)
        return sorted(found, key=lambda r: -r.real)[:count]

    # ---- what a friction law offers the loop (the stage table, the initial mode) ----------
    def operating_torque(self, omega_d: float) -> float:
        """The TOB of steady drilling at the set-point ``omega_d`` [rad/s]: what the operating
        point (13) carries [N m].

        Parameters
        ----------
        omega_d : float
            Set-point speed [rad/s].

        Returns
        -------
        float
            The steady TOB [N m].
        """
        return self.steady(omega_d).T

    def torque_at(self, omega: float, t: float) -> float:
        """Not a function of the speed: the TOB follows from the depth of cut, which the
        integrator's state carries (:attr:`BitRockState.torques`).

        Parameters
        ----------
        omega : float
            Bit speed [rad/s].
        t : float
            Time [s].

        Raises
        ------
        TypeError
            Always.
        """
        raise TypeError("the bit-rock torque depends on the cut's history: read the integrator state's torques")

    def mode(self, omega: float) -> int:
        """STICK at rest, else the direction of rotation.

        Parameters
        ----------
        omega : float
            Bit speed [rad/s].

        Returns
        -------
        int
            STICK, SLIP_POS or SLIP_NEG.
        """
        if omega == 0.0:
            return STICK
        return SLIP_POS if omega > 0 else SLIP_NEG
