"""A field-scale drill string: the distributed torsional model (issue #27, first part).

The torsional wave equation of a string of sections (drill pipe, collars), after Aarsnes &
Shor, "Torsional vibrations with bit off bottom: modeling, characterization and field data
validation", J. Petroleum Sci. Eng. 163 (2018) 712–721 (their eqs. for the pipe and the side
friction; the scheme, the cell count and the time step here are ours):

    ∂τ/∂t + G J ∂ω/∂x = 0,      ρ J ∂ω/∂t + ∂τ/∂x = −c ω − F(x, ω)

with τ the torque, ω the angular velocity, G, ρ, J the shear modulus, density and polar moment of
each section, c a distributed viscous damping [N m s/rad per m] and F the Coulomb side friction
of the inclined hole: a torque per metre of threshold F_s(x) = μ g sin θ(x) ρ A r_o (the weight
of the pipe pressed on the wall times the friction coefficient μ times the outer radius; A&S,
no buoyancy). Their Coulomb inclusion (their eq. 4) as their scheme takes it (eqs. 20–22): in
each step the friction on an element is F̃, the torque that brings the element to rest within the
step (its net torque plus its inertia times ω / dt), limited to ±F_s while |ω| ≤ ω_s (static) and
to ±r F_s above (kinetic, r the ratio of dynamic to static friction; at any step the scheme can
take that is r F_s sign(ω)). So a slow element under a net torque below the threshold stops and
stays stopped, and the friction never does positive work.

**Discretisation (ours).** Each section is split into cells of length Δx (cells in proportion to
the section's length); cell e is an element of stiffness G J / Δx between two nodes, its inertia
ρ J Δx shared half and half by them (a lumped chain of N + 1 nodes: node 0 the top drive, node N
the bit). The side friction and the damping of each cell go half and half to its nodes. The top
drive's inertia sits on node 0, the bit's (if given) on node N. Time stepping is symplectic Euler
(velocities from the torques at the current angles, then angles from the new velocities), stable
for dt ω_max < 2 with ω_max the chain's highest natural frequency, which a uniform chain puts at
2c/Δx: the condition is the CFL condition dt < Δx / c of the wave equation. The chain converges
to the wave equation as Δx → 0 (second order in Δx for its natural frequencies).
"""
from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass, field

import numpy as np

from .chain import Plant

__all__ = ["Section", "Inclination", "SideFriction", "DistributedString", "Drive", "OperatingPoint", "WaveIntegrator",
           "FieldString", "FieldIntegrator", "field_reference", "frequency_equation_roots",
           "G_ACCEL", "MAX_CELL_STEPS"]

#: the most cell-steps (samples × the string's steps per sample × its nodes) one run may take: about
#: 100 s of the compiled kernel (5 ns a cell-step, the field case at 5000 cells); the field case
#: itself takes 1.05e7
MAX_CELL_STEPS = 20_000_000_000


def _steps_per(span: float, dt: float) -> int:
    """Steps of at most ``dt`` [s] in ``span`` [s]."""
    return max(1, math.ceil(span / dt - 1e-9))


#: acceleration of gravity [m/s²]
G_ACCEL = 9.81


@dataclass(frozen=True)
class Section:
    """A length of uniform tube.

    Attributes
    ----------
    length : float
        Length of the section [m].
    od, id : float
        Outer and inner diameters [m].
    G : float
        Shear modulus [Pa].
    rho : float
        Density [kg/m³].

    Examples
    --------
    >>> s = Section(length=1000.0, od=0.1397, id=0.1186, G=77e9, rho=7850.0)
    >>> round(s.J * 1e6, 3), round(s.c, 1)                 # polar moment [10⁻⁶ m⁴], wave speed [m/s]
    (17.969, 3131.9)
    """

    length: float
    od: float
    id: float
    G: float
    rho: float

    def __post_init__(self) -> None:
        if not self.length > 0:
            raise ValueError(f"length must be > 0 m, got {self.length}")
        if not 0 <= self.id < self.od:
            raise ValueError(f"need 0 <= id < od, got id = {self.id}, od = {self.od}")
        if not (self.G > 0 and self.rho > 0):
            raise ValueError("G and rho must be > 0")

    @property
    def J(self) -> float:
        """Polar moment of area π (od⁴ − id⁴) / 32 [m⁴]."""
        return math.pi * (self.od ** 4 - self.id ** 4) / 32.0

    @property
    def area(self) -> float:
        """Cross-section π (od² − id²) / 4 [m²]."""
        return math.pi * (self.od ** 2 - self.id ** 2) / 4.0

    @property
    def c(self) -> float:
        """Torsional wave speed √(G/ρ) [m/s]."""
        return math.sqrt(self.G / self.rho)

    @property
    def impedance(self) -> float:
        """Characteristic impedance ζ = J √(G ρ) [N m s/rad]."""
        return self.J * math.sqrt(self.G * self.rho)


@dataclass(frozen=True)
class Inclination:
    """The hole's inclination θ against measured depth, linear between the points.

    Attributes
    ----------
    md : tuple of float
        Measured depths [m], strictly increasing from 0.
    degrees : tuple of float
        Inclination at each depth [°], 0 vertical.
    """

    md: tuple[float, ...] = (0.0,)
    degrees: tuple[float, ...] = (0.0,)

    def __post_init__(self) -> None:
        if len(self.md) != len(self.degrees) or not self.md:
            raise ValueError("md and degrees need the same number (>= 1) of points")
        if self.md[0] != 0.0:
            raise ValueError("the profile starts at md = 0")
        if any(b <= a for a, b in zip(self.md, self.md[1:])):
            raise ValueError("md must increase strictly (the profile is out of order)")
        if any(not 0.0 <= d <= 180.0 for d in self.degrees):
            raise ValueError("inclinations lie in 0..180 degrees")

    def at(self, x: np.ndarray) -> np.ndarray:
        """θ [rad] at depths ``x`` [m] (held beyond the last point).

        Parameters
        ----------
        x : numpy.ndarray
            Measured depths [m].

        Returns
        -------
        numpy.ndarray
            θ at each depth [rad].
        """
        return np.deg2rad(np.interp(x, self.md, self.degrees))


@dataclass(frozen=True)
class SideFriction:
    """The Coulomb side friction of Aarsnes & Shor: threshold μ g sin θ ρ A r_o per metre.

    Attributes
    ----------
    mu : float
        Static friction coefficient μ [-].
    ratio : float
        Dynamic / static friction r [-].
    omega_s : float
        Speed [rad/s] up to which the friction is static (limited to ±F_s, A&S's ω_c of
        eq. 22), above which it is kinetic (±r F_s).
    inclination : Inclination
        The hole's profile.
    """

    mu: float = 0.0
    ratio: float = 1.0
    omega_s: float = 0.1
    inclination: Inclination = field(default_factory=Inclination)

    def __post_init__(self) -> None:
        if not (self.mu >= 0 and 0 <= self.ratio <= 1 and self.omega_s > 0):
            raise ValueError("need mu >= 0, 0 <= ratio <= 1, omega_s > 0")


@dataclass(frozen=True)
class DistributedString:
    """Sections from the top drive down to the bit, discretised into ``cells`` cells.

    Attributes
    ----------
    sections : tuple of Section
        The sections, from the top down.
    top_inertia : float
        The top drive's inertia [kg m²] (on node 0).
    cells : int
        Number of cells N (N + 1 nodes).
    damping : float
        Distributed viscous damping c [N m s/rad per m of string].
    side : SideFriction
        The side friction.
    bit_inertia : float
        A lumped inertia at the bit [kg m²] (on node N).

    Examples
    --------
    A 1000 m pipe in 100 cells has 101 nodes; the wave takes L / c to travel it:

    >>> pipe = Section(1000.0, 0.1397, 0.1186, 77e9, 7850.0)
    >>> s = DistributedString((pipe,), top_inertia=500.0, cells=100)
    >>> s.n_nodes, round(s.travel_time, 4)
    (101, 0.3193)
    """

    sections: tuple[Section, ...]
    top_inertia: float
    cells: int = 200
    damping: float = 0.0
    side: SideFriction = field(default_factory=SideFriction)
    bit_inertia: float = 0.0

    def __post_init__(self) -> None:
        if not self.sections:
            raise ValueError("at least one section")
        if self.cells < len(self.sections):
            raise ValueError(f"cells = {self.cells}: at least one per section ({len(self.sections)})")
        if not (self.top_inertia > 0 and self.bit_inertia >= 0 and self.damping >= 0):
            raise ValueError("need top_inertia > 0, bit_inertia >= 0, damping >= 0")

    # ---- geometry -------------------------------------------------------------------------
    @property
    def length(self) -> float:
        """Measured depth of the bit [m]."""
        return sum(s.length for s in self.sections)

    @property
    def n_nodes(self) -> int:
        """Number of nodes N + 1 of the discretisation."""
        return self.cells + 1

    @property
    def travel_time(self) -> float:
        """Σ L_i / c_i: the time a torsional wave takes from the top drive to the bit [s]."""
        return sum(s.length / s.c for s in self.sections)

    def held_at(self, omega_d: float) -> bool:
        """Whether the side friction holds the string at ω_d [rad/s]: somewhere it has a
        threshold and |ω_d| ≤ ω_s (inside the static band, eq. 22), so that no steady rotation is
        unique.

        Parameters
        ----------
        omega_d : float
            Set-point speed ω_d [rad/s].

        Returns
        -------
        bool
            True when the side friction holds the string at ω_d.
        """
        return bool(np.any(self.chain()["threshold"] > 0)) and abs(omega_d) <= self.side.omega_s

    def cells_per_section(self) -> list[int]:
        """Cells of each section, in proportion to its length (largest remainders), >= 1 each.

        Returns
        -------
        list of int
            The cells of each section, summing to ``cells``.
        """
        L = np.array([s.length for s in self.sections])
        want = self.cells * L / L.sum()
        n = np.maximum(np.floor(want).astype(int), 1)
        while n.sum() < self.cells:
            n[np.argmax(want - n)] += 1
        while n.sum() > self.cells:
            n[np.argmax(np.where(n > 1, n - want, -np.inf))] -= 1
        return n.tolist()

    def elements(self) -> tuple[np.ndarray, np.ndarray, list[Section]]:
        """(Δx of each cell [m], depth of each node [m], the section of each cell).

        Returns
        -------
        dx : numpy.ndarray
            Length of each cell [m], shape (N,).
        depth : numpy.ndarray
            Measured depth of each node [m], shape (N + 1,).
        sections : list of Section
            The section of each cell.
        """
        dx, secs = [], []
        for s, n in zip(self.sections, self.cells_per_section()):
            dx += [s.length / n] * n
            secs += [s] * n
        dx = np.array(dx)
        return dx, np.concatenate([[0.0], np.cumsum(dx)]), secs

    def chain(self) -> dict[str, np.ndarray]:
        """The lumped chain of the discretisation: node ``inertia`` [kg m²], element ``stiffness``
        [N m/rad], node ``damping`` to the ground [N m s/rad], node side-friction ``threshold``
        [N m], node ``depth`` [m]. Built once per string (it is frozen); each call hands out
        copies, so no caller writes into another's.

        Returns
        -------
        dict of str to numpy.ndarray
            ``inertia`` [kg m²], ``damping`` [N m s/rad], ``threshold`` [N m], ``depth`` [m] of each
            node (N + 1); ``stiffness`` [N m/rad] of each element (N).
        """
        built = self.__dict__.get("_chain")
        if built is None:
            built = self._build_chain()
            object.__setattr__(self, "_chain", built)
        return {name: a.copy() for name, a in built.items()}

    def _build_chain(self) -> dict[str, np.ndarray]:
        dx, depth, secs = self.elements()
        k = np.array([s.G * s.J / d for s, d in zip(secs, dx)])
        cell_I = np.array([s.rho * s.J * d for s, d in zip(secs, dx)])
        # side friction per metre at the cell's middle
        mid = 0.5 * (depth[:-1] + depth[1:])
        theta = self.side.inclination.at(mid)
        per_m = np.array([self.side.mu * G_ACCEL * math.sin(th) * s.rho * s.area * s.od / 2.0
                          for th, s in zip(theta, secs)])
        n = self.n_nodes
        inertia, damping, threshold = np.zeros(n), np.zeros(n), np.zeros(n)
        for arr, cell in ((inertia, cell_I), (damping, self.damping * dx), (threshold, np.abs(per_m) * dx)):
            arr[:-1] += cell / 2.0
            arr[1:] += cell / 2.0
        inertia[0] += self.top_inertia
        inertia[-1] += self.bit_inertia
        return {"inertia": inertia, "stiffness": k, "damping": damping, "threshold": threshold, "depth": depth}

    # ---- linear analysis ------------------------------------------------------------------
    def _scaled_stiffness(self, bit: str) -> tuple[np.ndarray, np.ndarray]:
        """(diagonal, off-diagonal) of M^-1/2 K M^-1/2, tridiagonal and symmetric, of the chain
        with the bit ``free`` or ``fixed`` (its node dropped)."""
        ch = self.chain()
        I, k = ch["inertia"], ch["stiffness"]
        diag = np.zeros(len(I))
        diag[:-1] += k
        diag[1:] += k
        off = -k
        if bit == "fixed":
            I, diag, off = I[:-1], diag[:-1], off[:-1]
        elif bit != "free":
            raise ValueError("bit must be 'free' or 'fixed'")
        s = 1.0 / np.sqrt(I)
        return diag * s * s, off * s[:-1] * s[1:]

    def natural_frequencies(self, bit: str = "free", count: int = 3) -> np.ndarray:
        """The lowest ``count`` non-zero natural frequencies [rad/s] of the discretised chain,
        undamped, the top drive free to turn, the bit ``free`` or ``fixed``.

        Parameters
        ----------
        bit : {'free', 'fixed'}, optional
            The bit's end condition.
        count : int, optional
            How many frequencies.

        Returns
        -------
        numpy.ndarray
            The frequencies, ascending [rad/s].
        """
        from scipy.linalg import eigh_tridiagonal

        w2 = eigh_tridiagonal(*self._scaled_stiffness(bit), eigvals_only=True)
        w = np.sqrt(np.clip(w2, 0.0, None))
        w = w[w > 1e-6 * max(w.max(), 1.0)]         # the rigid rotation of a free string
        return w[:count]

    def max_frequency(self) -> float:
        """ω_max [rad/s], the highest natural frequency of the chain (bit free); solved once per
        string.

        Returns
        -------
        float
            ω_max [rad/s].
        """
        from scipy.linalg import eigh_tridiagonal

        w_max = self.__dict__.get("_w_max")
        if w_max is None:
            d, e = self._scaled_stiffness("free")
            w2 = eigh_tridiagonal(d, e, eigvals_only=True, select="i", select_range=(len(d) - 1, len(d) - 1))
            w_max = float(math.sqrt(w2[-1]))
            object.__setattr__(self, "_w_max", w_max)
        return w_max

    def stable_step(self) -> float:
        """The largest stable time step of the scheme, 2 / ω_max [s] (≈ Δx / c).

        Returns
        -------
        float
            2 / ω_max [s].
        """
        return 2.0 / self.max_frequency()


def frequency_equation_roots(sections: tuple[Section, ...], top_inertia: float, bit: str = "free",
                             count: int = 3, bit_inertia: float = 0.0, omega_max: float | None = None) -> np.ndarray:
    """The lowest ``count`` non-zero natural frequencies [rad/s] of the continuous string, the
    roots of its frequency equation: the mode shape θ(x) carries the state [θ, T = G J θ'] across
    a section of length l as [[cos βl, sin βl / (G J β)], [−G J β sin βl, cos βl]], β = Ω/c; the
    top drive gives T(0) = −I_top Ω² θ(0), and the bit T(L) = I_bit Ω² θ(L) (free) or θ(L) = 0
    (fixed). Found on a fine grid and refined by Brent's method.

    Parameters
    ----------
    sections : tuple of Section
        The sections, from the top down.
    top_inertia : float
        The top drive's inertia [kg m²].
    bit : {'free', 'fixed'}, optional
        The bit's end condition.
    count : int, optional
        How many frequencies.
    bit_inertia : float, optional
        A lumped inertia at the bit [kg m²] (bit free).
    omega_max : float, optional
        Top of the search grid [rad/s] (default: (count + 2) π over the travel time).

    Returns
    -------
    numpy.ndarray
        The roots found below ``omega_max``, ascending [rad/s].

    Examples
    --------
    A free–free uniform shaft without end inertias: Ω_k = k π c / L.

    >>> s = Section(1000.0, 0.14, 0.12, 77e9, 7850.0)
    >>> w = frequency_equation_roots((s,), top_inertia=0.0, count=2)
    >>> np.allclose(w, [np.pi * s.c / 1000.0, 2 * np.pi * s.c / 1000.0])
    True
    """
    from scipy.optimize import brentq

    def end(W: float) -> float:
        th, T = 1.0, -top_inertia * W * W
        for s in sections:
            GJ, beta = s.G * s.J, W / s.c
            cb, sb = math.cos(beta * s.length), math.sin(beta * s.length)
            th, T = cb * th + sb / (GJ * beta) * T, -GJ * beta * sb * th + cb * T
            scale = max(abs(th), abs(T) / GJ, 1e-300)
            th, T = th / scale, T / scale          # a root does not depend on the scale
        return th if bit == "fixed" else T - bit_inertia * W * W * th

    if omega_max is None:
        omega_max = (count + 2) * math.pi / sum(s.length / s.c for s in sections)
    grid = np.linspace(1e-6 * omega_max, omega_max, 20000)
    vals = np.array([end(w) for w in grid])
    roots = []
    for a, b, fa, fb in zip(grid[:-1], grid[1:], vals[:-1], vals[1:]):
        if fa == 0.0 or fa * fb < 0:
            r = brentq(end, a, b, xtol=1e-12) if fa != 0.0 else a
            # a sign change across a pole of the normalised residual is not a root
            if abs(end(r)) < 1e-6:
                roots.append(r)
        if len(roots) == count:
            break
    return np.array(roots)


@dataclass(frozen=True)
class Drive:
    """The top drive's motor: dT_D/dt = a T_D + b u + c ω_0.

    ``dc_motor`` is the paper's DC motor, L di/dt = u − R i − K_e ω_0 with T_D = K_e i, driven by
    the voltage u [V]; ``torque`` is a drive that follows its torque command u [N m] with a first-
    order lag ``lag`` [s] (a VFD's current loop). ``u_max`` bounds |u| [V or N m].

    Attributes
    ----------
    kind : {'dc_motor', 'torque'}
        Which motor.
    u_max : float
        Bound on |u| [V for a DC motor, N m for a torque drive].
    lag : float
        A torque drive's first-order lag [s] (0 for a DC motor).
    R : float
        A DC motor's armature resistance [Ω].
    L : float
        Its armature inductance [H].
    K_e : float
        Its motor constant [N m/A] = [V s/rad].

    Examples
    --------
    >>> Drive.torque(lag=0.005, u_max=60e3).coefficients()
    (-200.0, 200.0, 0.0)
    """

    kind: str
    u_max: float
    lag: float = 0.0
    R: float = 0.0
    L: float = 0.0
    K_e: float = 0.0

    @classmethod
    def torque(cls, lag: float, u_max: float) -> "Drive":
        """A drive that follows its torque command u [N m] with a first-order lag.

        Parameters
        ----------
        lag : float
            First-order lag of the torque loop [s], > 0.
        u_max : float
            Torque limit [N m], > 0.

        Returns
        -------
        Drive
            A ``torque`` drive.
        """
        if not (lag > 0 and u_max > 0):
            raise ValueError("a torque drive needs lag > 0 s and u_max > 0 N m")
        return cls("torque", u_max=u_max, lag=lag)

    @classmethod
    def dc_motor(cls, R: float, L: float, K_e: float, u_max: float) -> "Drive":
        """The paper's DC motor, driven by the voltage u [V].

        Parameters
        ----------
        R : float
            Armature resistance [Ω].
        L : float
            Armature inductance [H].
        K_e : float
            Motor constant [N m/A] = [V s/rad].
        u_max : float
            Voltage limit [V].

        Returns
        -------
        Drive
            A ``dc_motor`` drive.
        """
        if not (R > 0 and L > 0 and K_e > 0 and u_max > 0):
            raise ValueError("a DC motor needs R, L, K_e, u_max > 0")
        return cls("dc_motor", u_max=u_max, R=R, L=L, K_e=K_e)

    def coefficients(self) -> tuple[float, float, float]:
        """(a, b, c) of dT_D/dt = a T_D + b u + c ω_0.

        Returns
        -------
        a : float
            [1/s].
        b : float
            [N m/(V s)] for a DC motor, [1/s] for a torque drive.
        c : float
            [N m/rad].
        """
        if self.kind == "torque":
            return (-1.0 / self.lag, 1.0 / self.lag, 0.0)
        return (-self.R / self.L, self.K_e / self.L, -self.K_e ** 2 / self.L)

    def stable_step(self, top_inertia: float) -> float:
        """The largest step [s] the drive's coupling to the top drive allows: a DC motor's back-emf
        acts on the top drive as a damper K_e²/R (stepped explicitly: dt < 2 I_top R / K_e²); a
        torque drive adds no bound.

        Parameters
        ----------
        top_inertia : float
            The top drive's inertia [kg m²].

        Returns
        -------
        float
            The bound [s]; inf for a torque drive.
        """
        return math.inf if self.kind == "torque" else 2.0 * top_inertia * self.R / self.K_e ** 2

    def input_at(self, T_D: float, omega_0: float) -> float:
        """The u that holds T_D steady at top-drive speed ω_0.

        Parameters
        ----------
        T_D : float
            Drive torque [N m].
        omega_0 : float
            Top-drive speed [rad/s].

        Returns
        -------
        float
            The input u [V or N m].
        """
        a, b, c = self.coefficients()
        return -(a * T_D + c * omega_0) / b


@dataclass(frozen=True)
class OperatingPoint:
    """Every node turning at ω_d with the steady torques along the string.

    Attributes
    ----------
    omega_d : float
        Set-point speed [rad/s].
    phi0 : numpy.ndarray
        Node angles at t = 0 [rad] (φ_0 = 0, each lower node behind by the twist of the elements
        above it).
    torque : numpy.ndarray
        Torque carried by each element [N m].
    T_D : float
        The drive torque [N m].
    u_d : float
        The drive input that holds it [V or N m].
    bit_torque : float
        T_F(ω_d) [N m].
    """

    omega_d: float
    phi0: np.ndarray
    torque: np.ndarray
    T_D: float
    u_d: float
    bit_torque: float


class WaveIntegrator:
    """Integrates a :class:`DistributedString` driven by a :class:`Drive`, with a friction law at
    the bit, by the scheme of the module (compiled, :mod:`drillctl.plant.wave_kernel`).

    Parameters
    ----------
    string : DistributedString
        The string.
    drive : Drive
        Its top drive's motor.
    dt : float
        Time step [s]; refused unless dt < 2 / ω_max (the stability condition, ≈ Δx / c).
    """

    def __init__(self, string: DistributedString, drive: Drive, dt: float):
        limit = string.stable_step()
        if not 0 < dt < limit:
            raise ValueError(f"dt = {dt:g} s breaks the scheme's stability condition dt < 2 / omega_max = "
                             f"{limit:.4g} s (about dx / c; omega_max = {2 / limit:.4g} rad/s is the highest "
                             f"natural frequency of {string.cells} cells)")
        motor = drive.stable_step(string.chain()["inertia"][0])
        if not dt < motor:
            raise ValueError(f"dt = {dt:g} s breaks the DC motor's stability condition dt < 2 I_top R_DC / K_e^2 = "
                             f"{motor:.4g} s (its back-emf damps the top drive by K_e^2/R_DC)")
        self.string, self.drive, self.dt = string, drive, dt
        ch = string.chain()
        self.inv_I = 1.0 / ch["inertia"]
        self.k, self.c, self.thr = ch["stiffness"], ch["damping"], ch["threshold"]
        self.depth = ch["depth"]
        self.drive_coef = np.array(drive.coefficients())

    def operating_point(self, omega_d: float, bit_torque: float) -> OperatingPoint:
        """The steady rotation at ω_d with the bit's friction T_F(ω_d) = ``bit_torque`` [N m]:
        each element carries the losses of every node below it (damping c ω_d, kinetic side
        friction r F_s, the bit's torque). Needs |ω_d| > omega_s (at or below, the side friction holds
        the string and the steady state is not unique).

        Parameters
        ----------
        omega_d : float
            Set-point speed ω_d [rad/s].
        bit_torque : float
            The bit's friction T_F(ω_d) [N m].

        Returns
        -------
        OperatingPoint
            The twists, element torques, T_D and u_d.

        Raises
        ------
        ValueError
            When the side friction holds the string at ω_d.
        """
        side = self.string.side
        if self.string.held_at(omega_d):
            raise ValueError(f"omega_d = {omega_d:g} rad/s is at or below the side friction's omega_s = "
                             f"{side.omega_s:g} rad/s: no unique steady rotation")
        sg = 1.0 if omega_d >= 0 else -1.0
        loss = self.c * omega_d + side.ratio * self.thr * sg
        loss[-1] += bit_torque
        below = np.cumsum(loss[::-1])[::-1]                  # losses of node i and every node below
        torque = below[1:]                                   # element e carries what is below node e
        phi0 = np.concatenate([[0.0], -np.cumsum(torque / self.k)])
        T_D = float(below[0])
        return OperatingPoint(omega_d, phi0, torque, T_D, self.drive.input_at(T_D, omega_d), bit_torque)

    def steps_per(self, Ts: float) -> int:
        """Steps of at most ``dt`` in one interval ``Ts``.

        Parameters
        ----------
        Ts : float
            Sampling period [s].

        Returns
        -------
        int
            Number of steps, ≥ 1.
        """
        return _steps_per(Ts, self.dt)

    def advance(self, phi: np.ndarray, om: np.ndarray, T_D: float, t0: float, span: float, u: float,
                law=None, noise: float = 0.0, ref: OperatingPoint | None = None,
                meas: np.ndarray | None = None, q: np.ndarray | None = None):
        """Advance by ``span`` [s] (in equal steps of at most dt) with u held; ``law`` the bit's
        :class:`~drillctl.plant.friction.FrictionLaw` (None: the bit is off bottom). Returns
        (T_D, ∫ εᵀQε dt over the measured nodes ``meas`` with the weights ``q`` = (q_φ, q_ω, q_T)
        against ``ref``, events, the bit's mode); ``phi`` and ``om`` change in place.

        Parameters
        ----------
        phi, om : numpy.ndarray
            Node angles [rad] and speeds [rad/s]; change in place.
        T_D : float
            Drive torque at t0 [N m].
        t0 : float
            Start time [s].
        span : float
            Length of the advance [s].
        u : float
            Held input [V] (a torque drive's [N m]).
        law : FrictionLaw, optional
            The bit's friction law; None: the bit is off bottom.
        noise : float, optional
            Bit friction noise [N m].
        ref : OperatingPoint, optional
            The reference ε is taken against (None: zero).
        meas : numpy.ndarray, optional
            The measured nodes Jx weighs (None: none).
        q : tuple, optional
            Their weights (q_φ, q_ω, q_T).

        Returns
        -------
        T_D : float
            Drive torque at t0 + span [N m].
        J : float
            ∫ εᵀQε dt over the measured nodes.
        events : int
            Mode changes of the bit.
        mode : int
            The bit's mode at the end (0 in the band, ±1 slipping).

        See Also
        --------
        drillctl.plant.wave_kernel.wave_advance : the compiled steps this calls (written once there).
        """
        from .wave_kernel import wave_advance

        nsteps = self.steps_per(span)
        dt = span / nsteps
        lawv = np.zeros(6) if law is None else np.array([law.T_C, law.T_B, law.c_v, law.f_T, law.phi_c, 1.0])
        if lawv[4] == 0.0:
            lawv[4] = 1.0                                   # no law: the band's width is unused
        if meas is None:
            meas, q = np.zeros(0, dtype=np.int64), (np.zeros(0), np.zeros(0), 0.0)
        xd0 = ref.phi0[meas] if ref is not None else np.zeros(len(meas))
        omega_d = ref.omega_d if ref is not None else 0.0
        TD_d = ref.T_D if ref is not None else 0.0
        return wave_advance(phi, om, float(T_D), nsteps, dt, self.inv_I, self.k, self.c, self.thr,
                            self.string.side.ratio, self.string.side.omega_s, lawv, float(noise), float(u),
                            self.drive_coef, float(t0), np.asarray(xd0, dtype=float), float(omega_d),
                            float(TD_d), np.asarray(meas, dtype=np.int64), np.asarray(q[0], dtype=float),
                            np.asarray(q[1], dtype=float), float(q[2]))

    def energy(self, phi: np.ndarray, om: np.ndarray) -> float:
        """Kinetic plus elastic energy of the chain [J].

        Parameters
        ----------
        phi, om : numpy.ndarray
            Node angles [rad] and speeds [rad/s].

        Returns
        -------
        float
            The energy [J].
        """
        return float(0.5 * np.sum(om ** 2 / self.inv_I) + 0.5 * np.sum(self.k * np.diff(phi) ** 2))


@dataclass(frozen=True)
class FieldString:
    """A distributed string as the plant of a closed-loop run (``plant: {kind: distributed}``):
    the string simulated cell by cell, and the design model the controllers get, the same string
    lumped into ``model_elements`` elements (``model_elements + 1`` bodies: the top drive, the
    bit and the nodes between), whose bodies are measured at the nearest nodes of the string.

    Attributes
    ----------
    string : DistributedString
        The distributed string.
    drive : Drive
        The top drive's motor.
    model_elements : int
        Elements of the design model.
    dt : float
        The time step [s] of the string (0: 90 % of the stable step).
    """

    string: DistributedString
    drive: Drive
    model_elements: int = 10
    dt: float = 0.0

    def __post_init__(self) -> None:
        if self.model_elements < len(self.string.sections):
            raise ValueError(f"model_elements = {self.model_elements}: at least one per section "
                             f"({len(self.string.sections)})")
        if self.model_elements > self.string.cells:
            raise ValueError("the design model cannot have more elements than the string has cells")

    @property
    def step(self) -> float:
        """The largest time step [s]: ``dt``, or 90 % of what the scheme and the drive allow."""
        if self.dt > 0:
            return self.dt
        return 0.9 * min(self.string.stable_step(), self.drive.stable_step(self.string.chain()["inertia"][0]))

    def _plant(self, chain: dict) -> Plant:
        d = self.drive
        kw = (dict(drive_lag=d.lag) if d.kind == "torque" else dict(R_DC=d.R, L=d.L, K_e=d.K_e))
        return Plant(inertias=tuple(chain["inertia"]), stiffness=tuple(chain["stiffness"]),
                     damping=(0.0,) * len(chain["stiffness"]), u_max=d.u_max, **kw)

    def model_plant(self) -> Plant:
        """The design model: the string lumped into ``model_elements`` elements (no distributed
        damping or side friction: at the operating point the kinetic side friction is constant,
        so it drops out of the error dynamics, and the damping is left to the feedback).

        Returns
        -------
        Plant
            The design model's chain.
        """
        return self._plant(dataclasses.replace(self.string, cells=self.model_elements).chain())

    def chain_plant(self) -> Plant:
        """The string's own node chain as a :class:`Plant` (its labels, indices, the drive).

        Returns
        -------
        Plant
            The string's node chain.
        """
        return self._plant(self.string.chain())

    def model_nodes(self) -> np.ndarray:
        """The node of the string nearest to each body of the design model (by depth).

        Returns
        -------
        numpy.ndarray
            The node of each model body, int64.
        """
        fine = self.string.elements()[1]
        coarse = dataclasses.replace(self.string, cells=self.model_elements).elements()[1]
        return np.array([int(np.argmin(np.abs(fine - z))) for z in coarse], dtype=np.int64)

    def measure_index(self) -> np.ndarray:
        """Index into the string's state [φ_0..φ_N, φ̇_0..φ̇_N, T_D] of each entry of the model's.

        Returns
        -------
        numpy.ndarray
            The indices, int64, of the model's state's length.
        """
        nodes, n = self.model_nodes(), self.string.n_nodes
        return np.concatenate([nodes, n + nodes, [2 * n]]).astype(np.int64)

    def integrator(self) -> WaveIntegrator:
        """The :class:`WaveIntegrator` of the string and drive with the time step :attr:`step`.

        Returns
        -------
        WaveIntegrator
            A new integrator.
        """
        return WaveIntegrator(self.string, self.drive, self.step)

    def check_run_size(self, duration: float, Ts: float) -> None:
        """ValueError when a run of ``duration`` [s] sampled every ``Ts`` [s] would take more than
        :data:`MAX_CELL_STEPS` cell-steps, before it starts (the string's bound, as
        :func:`drillctl.sim.simulate.check_run_size` bounds the lumped chain's sub-steps).

        Parameters
        ----------
        duration : float
            Length of the run [s].
        Ts : float
            Sampling period [s].

        Raises
        ------
        ValueError
            When the run would take more than :data:`MAX_CELL_STEPS` cell-steps.
        """
        K, per, nodes = duration / Ts, _steps_per(Ts, self.step), self.string.n_nodes
        if K * per * nodes > MAX_CELL_STEPS:
            raise ValueError(f"{K:,.0f} samples x {per:,} steps of dt = {self.step:.3g} s x {nodes:,} nodes = "
                             f"{K * per * nodes:,.0f} cell-steps; at most {MAX_CELL_STEPS:,} (a larger dt, fewer "
                             "cells or a shorter run)")


class FieldIntegrator:
    """The :class:`~drillctl.plant.integrator.HybridIntegrator` interface of a :class:`FieldString`
    for :class:`~drillctl.sim.simulate.ClosedLoop`: a sampling interval split at stage starts,
    each segment stepped by :class:`WaveIntegrator`, Jx weighing the model's Q at the measured
    nodes.

    Parameters
    ----------
    field_ : FieldString
        The plant.
    Q : numpy.ndarray
        The model's weight of Jx (44); its diagonal weighs the measured nodes.
    """

    def __init__(self, field_: FieldString, Q: np.ndarray):
        self.field = field_
        self.wave = field_.integrator()
        self.nodes = field_.model_nodes()
        q = np.diag(np.asarray(Q, dtype=float))
        m = len(self.nodes)
        self.q = (q[:m].copy(), q[m:2 * m].copy(), float(q[2 * m]))
        self.n = field_.string.n_nodes

    def initial_state(self, x0: np.ndarray, laws):
        """The state ``x0`` with the bit in the mode its speed is in.

        Parameters
        ----------
        x0 : numpy.ndarray
            The string's state [φ_0..φ_N (rad), φ̇_0..φ̇_N (rad/s), T_D (N m)].
        laws : tuple of FrictionLaw
            The bit's law at t = 0 (the first).

        Returns
        -------
        PlantState
            A copy of ``x0`` and the bit's mode.
        """
        from .integrator import PlantState

        x0 = np.array(x0, dtype=float)
        law = laws[0]
        return PlantState(x=x0, modes=(law.mode(x0[2 * self.n - 1]),))

    def advance_sample(self, state, t0: float, t1: float, u: float, noise: np.ndarray, stages):
        """Integrate one sampling interval [t0, t1] split where a stage starts, as
        :meth:`drillctl.plant.integrator.HybridIntegrator.advance_sample` does.

        Parameters
        ----------
        state : PlantState
            The string's state at t0.
        t0, t1 : float
            The sampling interval [s].
        u : float
            Held input [V or N m].
        noise : numpy.ndarray
            Held bit friction noise [N m] (the first entry).
        stages : StageTable
            The laws and references in force.

        Returns
        -------
        state : PlantState
            The state at t1.
        J : float
            ∫ εᵀQε dt over the measured nodes.
        """
        from .integrator import PlantState

        n, x = self.n, state.x.copy()
        phi, om = x[:n], x[n:2 * n]                       # views: stepped in place
        T_D, J, events, mode = x[2 * n], 0.0, state.events, state.modes[0]
        for a, b, stage in stages.segments(t0, t1):
            ref = stage.ref
            op = OperatingPoint(ref.omega_d, ref.x0[:n], np.zeros(0), float(ref.x0[2 * n]), ref.u_d, 0.0)
            T_D, dJ, ev, mode = self.wave.advance(phi, om, T_D, a, b - a, u, stage.laws[0], float(noise[0]), op,
                                                  self.nodes, self.q)
            J += dJ
            events += ev
        x[2 * n] = T_D
        return PlantState(x=x, modes=(int(mode),), events=events), J


def field_reference(field_: FieldString, omega_d: float, laws, friction_bodies):
    """The :class:`~drillctl.plant.chain.Reference` of the string's state at ω_d: every node at
    ω_d, the twists of :meth:`WaveIntegrator.operating_point`, T_D and u_d holding them.

    Parameters
    ----------
    field_ : FieldString
        The plant.
    omega_d : float
        Set-point speed ω_d [rad/s].
    laws : tuple of FrictionLaw
        The law in force at the bit (the first is used).
    friction_bodies : tuple of int
        The friction body of each law (unused: the bit's).

    Returns
    -------
    Reference
        x_d(0), ẋ_d, u_d, the twists and T_F(ω_d) of the string's state.
    """
    from .chain import Reference

    wave = field_.integrator()
    f_d = np.array([law.operating_torque(omega_d) for law in laws], dtype=float)
    op = wave.operating_point(omega_d, float(f_d[0]))
    n = field_.string.n_nodes
    x0 = np.concatenate([op.phi0, np.full(n, omega_d), [op.T_D]])
    v = np.concatenate([np.full(n, omega_d), np.zeros(n + 1)])
    return Reference(omega_d=omega_d, x0=x0, v=v, u_d=op.u_d, xi=op.phi0, friction_d=f_d)
