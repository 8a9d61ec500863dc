"""The linear stability of steady drilling under the RGD bit–rock law (issue #37): the lumped
chain, its speed controller and the bit's axial motion, coupled through the depth of cut with its
state-dependent delay, linearised about the steady drilling state (docs/model.md, section 16).

About steady drilling at bit speed ω and ROP V (delay τ = 2π/(nω), depth d₀ = 2πV/ω), write the
bit's angle Φ = ωt + φ and position U = Vt + u. The delay's condition Φ(t) − Φ(t − t_n) = 2π/n
gives, to first order, ω δt_n + φ(t) − φ(t − τ) = 0, and with U(t − t_n) = V(t − τ − δt_n) + u(t − τ)

    δd = n (u(t) − u(t − τ)) − (n V/ω) (φ(t) − φ(t − τ)),

the second term the delay's own variation (a bit that speeds up cuts shallower). The contact is
fully mobilised while the bit turns and advances (W_f, T_f constant), so δW = ζ a ε δd and
δT = ½ a² ε δd, and

    M ü + c_a u̇ + k_h u = −ζ a ε δd,       ẋ = A x + B v + D δT,       v = the controller's,

x the chain's state (model (4)), D = −e_bit/I_bit. With z = [x, ξ, u, u̇] (ξ the controller's own
states) this is the linear DDE with one constant delay ż(t) = A₀ z(t) + A₁ z(t − τ),
A₁ = −b cᵀ, cᵀz = n u − (n V/ω) φ, b = ½a²ε D − (ζaε/M) e_u̇, and its characteristic equation is

    det Δ(s) = 0,    Δ(s) = s I − A₀ − A₁ e^(−sτ).

Eliminating all but the cut: with P(s) = M s² + c_a s + k_h, K = n ζ a ε, E(s) = 1 − e^(−sτ)
and G(s) the closed torsional loop's transfer from a torque on the bit to the bit's angle
(φ = −G δT),

    P(s) + K E(s) − (n V/ω) ½ a² ε E(s) P(s) G(s) = 0,

which for V/ω → 0 (or G → 0, a torsionally rigid string) is RGD's axial delay equation
M s² + c_a s + k_h + K (1 − e^(−sτ)) = 0 of :meth:`drillctl.plant.bitrock.BitRock.axial_roots`.

Roots: the infinitesimal generator of the DDE discretised by Chebyshev collocation on [−τ, 0]
(Breda, Maset & Vermiglio, SIAM J. Sci. Comput. 27 (2005) 482–495; the method DDE-BIFTOOL's
``eigAppDDE`` offers), its eigenvalues refined by Newton's method on det Δ(s). Two roots are 0 for
every parameter (the invariance under a shift of U and of the chain's angle); they are dropped.

The controllers, in continuous time (the sampling at Ts = 5 ms left out: ω Ts ≤ 0.22 at the
chain's torsional modes below 45 rad/s; the axial modes at ~560 rad/s see only the bit's inertia):
``open_loop`` (the voltage held), ``pi_speed`` (:class:`~drillctl.controllers.industry.PISpeed`,
its integrator a state, no saturation) and ``torque_feedback`` (its high-pass a state, its 200 Hz
low-pass left out).

Beyond the linearisation, the torsionally rigid limit of the nonlinear model (G → 0):
:func:`rigid_bounce` runs the bit–rock scheme itself with the bit turned at a set speed, and
:func:`lift_off_load` finds the least hook load at which the bounce lifts it off the bottom, the
predictor of the stick-slip map's onset at 10 and 20 rad/s (docs/studies.md).
"""
from __future__ import annotations

import math
from dataclasses import dataclass, replace

import numpy as np

from ..plant.bitrock import BitRock, Hook
from ..plant.chain import Plant

__all__ = ["LinearDDE", "linearise", "CONTROLLERS", "roots", "newton_root", "rightmost", "generator_eigenvalues",
           "simulate_linear", "char_function", "scalar_characteristic", "wob_crossings", "damping_crossings",
           "Bounce", "rigid_bounce", "lift_off_load", "RIGID"]

#: the controllers the linearisation carries (continuous-time forms)
CONTROLLERS = ("open_loop", "pi_speed", "torque_feedback")


@dataclass(frozen=True)
class LinearDDE:
    """ż(t) = A0 z(t) + A1 z(t − tau), z = [x (chain), ξ (controller), u, u̇].

    Attributes
    ----------
    A0, A1 : the coefficient matrices [1/s].
    tau : the delay τ = 2π/(nω) [s].
    i_u, i_phi : the indices of u [m] and of the bit's angle φ [rad] in z.
    b, c : A1 = −b cᵀ: δd = cᵀz(t) − cᵀz(t − τ) [m] and ż ∋ b δd.
    """

    A0: np.ndarray
    A1: np.ndarray
    tau: float
    i_u: int
    i_phi: int
    b: np.ndarray
    c: np.ndarray

    @property
    def size(self) -> int:
        return self.A0.shape[0]

    def delta(self, s: complex) -> np.ndarray:
        """Δ(s) = s I − A0 − A1 e^(−sτ)."""
        return s * np.eye(self.size) - self.A0 - self.A1 * np.exp(-s * self.tau)


def _controller(name: str, plant: Plant, gains: tuple[float, float] | None = None
                ) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """(A_ξ, B_ξ, K_x, K_ξ) of the controller ``name`` on ``plant``: ξ̇ = A_ξ ξ + B_ξ x and the
    voltage's deviation v = −K_x x − K_ξ ξ [V]; ``gains`` = (Kp, Ki) of the PI in place of the
    rig's rule (:func:`~drillctl.controllers.industry.pi_gains`, what the scenarios run)."""
    from ..controllers.industry import impedance, pi_gains, stick_slip_frequency

    nx, n = plant.n_states, plant.n_bodies
    if name == "open_loop":
        return np.zeros((0, 0)), np.zeros((0, nx)), np.zeros(nx), np.zeros(0)
    kp, ki = pi_gains(plant) if gains is None else gains
    g = plant.R_DC / plant.K_e                                          # torque -> voltage [V/(N m)]
    if name == "pi_speed":                                              # e = −ẋ_0, İ = e, v = g (Kp e + Ki I)
        B = np.zeros((1, nx))
        B[0, n] = -1.0
        Kx = np.zeros(nx)
        Kx[n] = g * kp
        return np.zeros((1, 1)), B, Kx, np.array([-g * ki])
    if name == "torque_feedback":
        # τ̃ = k1 (φ0 − φ1) + c1 (φ̇0 − φ̇1); high-pass y = τ̃ − η, η̇ = ω_hp (τ̃ − η); Δω_ref = −α y/ζ;
        # e = Δω_ref − φ̇0, İ = e; v = K_e Δω_ref + g (Kp e + Ki I)   (alpha 0.25, corner ω_s/4: the defaults)
        alpha, zeta, w_hp = 0.25, impedance(plant), 0.25 * stick_slip_frequency(plant)
        k1, c1 = plant.stiffness[0], plant.damping[0]
        tau_row = np.zeros(nx)
        tau_row[[0, 1, n, n + 1]] = k1, -k1, c1, -c1
        # ξ = [I, η]; Δω_ref = −(α/ζ)(τ̃ − η)
        ref_x, ref_eta = -(alpha / zeta) * tau_row, alpha / zeta
        e_x = ref_x.copy()
        e_x[n] -= 1.0
        A = np.array([[0.0, ref_eta], [0.0, -w_hp]])
        B = np.vstack([e_x, w_hp * tau_row])
        v_x = plant.K_e * ref_x + g * kp * e_x                          # v = v_x·x + v_ξ·ξ
        v_xi = np.array([g * ki, plant.K_e * ref_eta + g * kp * ref_eta])
        return A, B, -v_x, -v_xi
    raise ValueError(f"controller must be one of {CONTROLLERS}, got {name!r}")


def linearise(plant: Plant, bit: BitRock, omega: float, controller: str = "pi_speed",
              coupling: float = 1.0) -> LinearDDE:
    """The DDE of the chain, ``controller`` and the bit linearised about steady drilling at the
    bit speed ``omega`` [rad/s]. ``coupling`` scales the delay's own variation (n V/ω) φ in δd:
    1 the model, 0 the torsion held steady in the cut (RGD's axial equation, but for the chain)."""
    A, B, D = plant.matrices((bit.body,))
    Ax, Bx, Kx, Kxi = _controller(controller, plant)
    law, s = bit.law, bit.steady(omega)
    nx, nxi = plant.n_states, Ax.shape[0]
    N = nx + nxi + 2
    i_u, i_phi = nx + nxi, plant.angle_index(bit.body)
    A0 = np.zeros((N, N))
    A0[:nx, :nx] = A - np.outer(B[:, 0], Kx)
    A0[:nx, nx:nx + nxi] = -np.outer(B[:, 0], Kxi)
    A0[nx:nx + nxi, :nx] = Bx
    A0[nx:nx + nxi, nx:nx + nxi] = Ax
    A0[i_u, i_u + 1] = 1.0                                              # u̇
    k_h = bit.hook.stiffness if bit.hook.kind == "rop" else 0.0
    A0[i_u + 1, i_u] = -k_h / bit.mass
    A0[i_u + 1, i_u + 1] = -bit.damping / bit.mass
    c = np.zeros(N)                                                     # δd = cᵀz(t) − cᵀz(t − τ)
    c[i_u] = law.n_blades
    c[i_phi] = -coupling * law.n_blades * s.V / omega
    b = np.zeros(N)                                                     # ż ∋ b δd
    b[:nx] = 0.5 * law.a ** 2 * law.epsilon * D[:, 0]
    b[i_u + 1] = -law.zeta * law.a * law.epsilon / bit.mass
    A0 += np.outer(b, c)
    return LinearDDE(A0=A0, A1=-np.outer(b, c), tau=s.t_n, i_u=i_u, i_phi=i_phi, b=b, c=c)


def _cheb(N: int) -> tuple[np.ndarray, np.ndarray]:
    """Chebyshev points x_j = cos(jπ/N) and the differentiation matrix (Trefethen, *Spectral
    Methods in MATLAB*, 2000, cheb.m)."""
    x = np.cos(np.pi * np.arange(N + 1) / N)
    c = np.ones(N + 1)
    c[0] = c[-1] = 2.0
    c *= (-1.0) ** np.arange(N + 1)
    X = np.tile(x, (N + 1, 1)).T
    dX = X - X.T
    Dm = np.outer(c, 1.0 / c) / (dX + np.eye(N + 1))
    Dm -= np.diag(Dm.sum(axis=1))
    return x, Dm


def generator_eigenvalues(dde: LinearDDE, nodes: int) -> np.ndarray:
    """The eigenvalues of the infinitesimal generator discretised on ``nodes`` + 1 Chebyshev
    points of [−τ, 0]: row block 0 the DDE at θ = 0, the others the derivative of the history."""
    _, Dm = _cheb(nodes)
    Dm = Dm * (2.0 / dde.tau)                                           # θ = τ (x − 1)/2
    d = dde.size
    M = np.kron(Dm, np.eye(d))
    M[:d, :] = 0.0
    M[:d, :d] = dde.A0                                                  # x_0 = 1: θ = 0
    M[:d, nodes * d:] = dde.A1                                          # x_N = −1: θ = −τ
    from threadpoolctl import threadpool_limits

    with threadpool_limits(limits=1, user_api="blas"):                 # a few hundred rows: threads only cost
        return np.linalg.eigvals(M)


def char_function(dde: LinearDDE, s: complex) -> complex:
    """det Δ(s), scaled by nothing (for the tests: it vanishes at a root)."""
    return complex(np.linalg.det(dde.delta(s)))


def newton_root(dde: LinearDDE, s: complex, tol: float = 1e-12, iters: int = 50) -> complex | None:
    """A root of det Δ near ``s`` by Newton's method on det: s ← s − 1/tr(Δ⁻¹ Δ'), Δ' = I + τ A1
    e^(−sτ); None when it does not converge."""
    I = np.eye(dde.size)
    for _ in range(iters):
        e = np.exp(-s * dde.tau)
        try:
            tr = np.trace(np.linalg.solve(dde.delta(s), I + dde.tau * dde.A1 * e))
        except np.linalg.LinAlgError:
            return s
        if tr == 0:
            return None
        step = 1.0 / tr
        s = s - step
        if abs(step) < tol * max(1.0, abs(s)):
            return complex(s)
    return None


def roots(dde: LinearDDE, nodes: int = 60, above: float = -50.0, trivial: float = 1e-7) -> list[complex]:
    """The roots with ℜs > ``above`` [1/s] and ℑs ≥ 0, rightmost first: the generator's
    eigenvalues refined by Newton, duplicates and the trivial roots at 0 dropped. ``nodes``
    resolves roots up to about |ℑs| τ ≈ ``nodes`` (40 nodes: every Lambert-W branch with
    ℑs τ < 45 in the tests); roots beyond are missed or found only by chance."""
    found: list[complex] = []
    for lam in generator_eigenvalues(dde, nodes):
        if lam.real <= above - 10.0 or lam.imag < -1e-9:
            continue
        r = newton_root(dde, complex(lam))
        if r is None or r.real <= above or abs(r) < trivial:
            continue
        r = complex(r.real, abs(r.imag))
        if all(abs(r - q) > 1e-7 * max(1.0, abs(q)) for q in found):
            found.append(r)
    return sorted(found, key=lambda r: -r.real)


def rightmost(dde: LinearDDE, nodes: int = 60, band: tuple[float, float] | None = None) -> complex:
    """The rightmost root (with ``band`` = (lo, hi): of those with lo ≤ ℑs ≤ hi) [1/s]."""
    rs = roots(dde, nodes)
    if band is not None:
        rs = [r for r in rs if band[0] <= r.imag <= band[1]]
    if not rs:
        raise ValueError("no root found in the band")
    return rs[0]


def simulate_linear(dde: LinearDDE, z0: np.ndarray, t_end: float, steps_per_delay: int,
                    past: np.ndarray | None = None) -> tuple[np.ndarray, np.ndarray]:
    """Direct simulation of the DDE from z(0) = ``z0`` and the constant history z(θ) = ``past``
    (default ``z0``) for θ < 0, by Heun's method (second order) on the grid h = τ/``steps_per_delay``,
    so the delayed state is a grid value; returns (t, z at every grid time, shape (steps + 1, size))."""
    m = int(steps_per_delay)
    h = dde.tau / m
    steps = int(math.ceil(t_end / h))
    Z = np.empty((steps + 1 + m, dde.size))
    Z[:m] = z0 if past is None else past                                 # the history
    Z[m] = z0
    for k in range(m, m + steps):
        f0 = dde.A0 @ Z[k] + dde.A1 @ Z[k - m]
        pred = Z[k] + h * f0
        f1 = dde.A0 @ pred + dde.A1 @ Z[k + 1 - m]
        Z[k + 1] = Z[k] + 0.5 * h * (f0 + f1)
    return h * np.arange(steps + 1), Z[m:]


def _torsion_per_cut(dde: LinearDDE, s):
    """g(s) = φ/δd [rad/m] (``s`` a number or an array): the bit's angle per depth of cut through
    the torque ½a²ε δd on the chain and its controller alone (A0 + A1 is A0 without the cut; its
    rows before u)."""
    nt = dde.i_u
    A_t = (dde.A0 + dde.A1)[:nt, :nt]
    s_arr = np.atleast_1d(np.asarray(s, dtype=complex))
    out = np.empty(s_arr.shape, dtype=complex)
    for lo in range(0, s_arr.size, 4096):                               # batched solves
        part = s_arr[lo:lo + 4096]
        mats = part[:, None, None] * np.eye(nt) - A_t
        rhs = np.broadcast_to(dde.b[:nt, None], (part.size, nt, 1)).astype(complex)
        out[lo:lo + 4096] = np.linalg.solve(mats, rhs)[:, dde.i_phi, 0]
    return complex(out[0]) if np.ndim(s) == 0 else out


def scalar_characteristic(dde: LinearDDE, bit: BitRock, s: complex) -> complex:
    """χ(s) = P(s) + K E(s) − c_φ E(s) P(s) g(s), the characteristic function with all but the
    cut eliminated (module docstring): P = M s² + c_a s + k_h, K = n ζ a ε, E = 1 − e^(−sτ),
    c_φ = −n V/ω the delay's term of δd and g = φ/δd the torsion's response to the cut
    (−½a²ε G). Zero exactly where det Δ(s) is, but for the torsion's own poles."""
    k_h = bit.hook.stiffness if bit.hook.kind == "rop" else 0.0
    P = bit.mass * s * s + bit.damping * s + k_h
    E = 1.0 - np.exp(-s * dde.tau)
    return complex(P + bit.law.axial_stiffness * E - dde.c[dde.i_phi] * E * P * _torsion_per_cut(dde, s))


def _sign_changes(f, lo: float, hi: float, n: int) -> list[float]:
    """The zeros of the real function ``f`` (vectorised over an array of Ω) on [lo, hi]: sign
    changes on n points (not across a pole: both sides small against their jump), then brentq."""
    from scipy.optimize import brentq

    grid = np.linspace(lo, hi, n)
    vals = np.asarray(f(grid), dtype=float)
    out = []
    for i in np.nonzero(vals[:-1] * vals[1:] < 0)[0]:
        a, b_ = grid[i], grid[i + 1]
        z = float(brentq(lambda w: float(f(np.array([w]))[0]), a, b_, xtol=1e-12 * max(1.0, b_)))
        mid = float(f(np.array([z]))[0])
        if abs(mid) < 1e-6 * (abs(vals[i]) + abs(vals[i + 1])):         # a zero, not a pole
            out.append(z)
    return out


def wob_crossings(plant: Plant, bit: BitRock, omega: float, controller: str = "pi_speed",
                  omega_max: float = 1000.0, grid: int = 20001) -> list[tuple[float, float]]:
    """(W [N], Ω [rad/s]) of every hook load at which a root of the linearisation crosses the
    imaginary axis at s = iΩ, Ω ≤ ``omega_max``, lowest W first (D-subdivision in the hook load of a
    ``load`` hook; the rest of ``bit`` fixed).

    The load enters only through c_φ = −nV/ω (P, K, E and g do not depend on it), and χ(iΩ) = 0
    is linear in c_φ: c_φ = (P + K E)/(E P g), which must be real and < 0; then
    V = −c_φ ω/n and the load is W = a ℓ σ + V (2π ζ a ε/ω + c_a) (steady drilling's balance)."""
    if bit.hook.kind != "load":
        raise ValueError("wob_crossings needs a load hook")
    dde = linearise(plant, bit, omega, controller)
    law, tau = bit.law, dde.tau
    K, M, c_a = law.axial_stiffness, bit.mass, bit.damping

    def ratio(W: np.ndarray) -> np.ndarray:
        s = 1j * W
        P, E = M * s * s + c_a * s, 1.0 - np.exp(-s * tau)
        return (P + K * E) / (E * P * _torsion_per_cut(dde, s))

    out = []
    for W in _sign_changes(lambda w: ratio(w).imag, 1e-3, omega_max, grid):
        c_phi = float(ratio(np.array([W]))[0].real)
        if c_phi < 0:
            V = -c_phi * omega / law.n_blades
            out.append((law.contact[0] + V * (2 * math.pi * law.zeta * law.a * law.epsilon / omega + c_a), W))
    return sorted(out)


def _with_damping(bit: BitRock, c: float) -> BitRock:
    return replace(bit, damping=c)


def damping_crossings(plant: Plant, bit: BitRock, omega: float, controller: str = "pi_speed",
                      omega_max: float = 1000.0, grid: int = 20001,
                      coupling: float = 1.0) -> list[tuple[float, float, int]]:
    """(c [N s/m], Ω [rad/s], direction) of every axial damping at which a root of the
    linearisation crosses the imaginary axis at s = iΩ, lowest c first (D-subdivision in c_a);
    direction +1 where the root enters the right half-plane as c_a grows, −1 where it leaves.

    c_a enters P = M s² + c_a s + k_h and, under a load hook, V (so c_φ). With c_φ held,
    χ(iΩ) = 0 gives P(iΩ) = −K E/(1 − c_φ E g): −MΩ² + k_h is its real part and c_a = ℑ/Ω; each
    crossing is then iterated with c_φ taken at its own c_a (a fixed point, to 1e-10 relative).
    The direction is the sign of dℜs/dc_a of the root there (Newton on det Δ at c(1 ± 10⁻⁴)).
    ``coupling`` as :func:`linearise`'s (0: RGD's axial equation, whose crossings are the closed
    form −MΩ² + K(1 − cos Ωτ) = 0, c_a = −K sin(Ωτ)/Ω)."""
    M, K = bit.mass, bit.law.axial_stiffness
    k_h = bit.hook.stiffness if bit.hook.kind == "rop" else 0.0

    def crossings(c_held: float) -> list[tuple[float, float]]:
        dde = linearise(plant, _with_damping(bit, c_held), omega, controller, coupling)
        c_phi, tau = dde.c[dde.i_phi], dde.tau

        def R(W: np.ndarray) -> np.ndarray:
            E = 1.0 - np.exp(-1j * W * tau)
            return -K * E / (1.0 - c_phi * E * _torsion_per_cut(dde, 1j * W))

        zeros = _sign_changes(lambda w: R(w).real + M * w * w - k_h, 1e-3, omega_max, grid)
        return [(float(R(np.array([W]))[0].imag) / W, W) for W in zeros]

    out = []
    for c0, W0 in crossings(bit.damping):
        if c0 <= 0:
            continue
        c, W = c0, W0
        for _ in range(30):
            near = [(cc, WW) for cc, WW in crossings(c) if cc > 0]
            if not near:
                break
            c_new, W = min(near, key=lambda r: abs(r[1] - W))
            done = abs(c_new - c) < 1e-10 * c_new
            c = c_new
            if done:
                break
        side = []
        for f in (1.0 - 1e-4, 1.0 + 1e-4):
            r = newton_root(linearise(plant, _with_damping(bit, c * f), omega, controller, coupling), complex(0.0, W))
            side.append(np.nan if r is None else r.real)
        out.append((c, W, int(np.sign(side[1] - side[0]))))
    return sorted(set(out))


#: the inertia [kg m²] and stiffness [N m/rad] of the chain that holds the bit at a set speed in
#: :func:`rigid_bounce`: a bit torque of 10³ N m changes its speed by 10⁻⁶ rad/s over 1 s
RIGID = 1e9


@dataclass(frozen=True)
class Bounce:
    """The bit's axial motion while it turns at a set speed (:func:`rigid_bounce`), over the
    measured window.

    Attributes
    ----------
    off_bottom : float
        Fraction of the scheme's steps with the bit off bottom (depth of cut d ≤ 0).
    tob_mean, tob_std : float
        Mean and standard deviation of the torque on bit [N m].
    rop : float
        Mean rate of penetration [m/s].
    """

    off_bottom: float
    tob_mean: float
    tob_std: float
    rop: float


def rigid_bounce(plant: Plant, bit: BitRock, omega: float, duration: float = 8.0, window: float = 2.0) -> Bounce:
    """The bit's axial motion when the string holds it at the speed ``omega`` [rad/s]: the
    bit–rock scheme itself (:class:`~drillctl.plant.bitrock_step.BitRockIntegrator`, ``bit.dt`` and
    its history) on a two-body chain of inertias and stiffness :data:`RIGID` with ``plant``'s motor,
    started in steady drilling at ``omega`` (zero current, the voltage K_e ω held), for ``duration``
    [s]; measured over its last ``window`` [s]. What the axial delay equation does on its own, the
    torsion taken out: the limit of the coupled model for a torsionally rigid string (G → 0 in
    the module's characteristic equation).

    Parameters
    ----------
    plant : Plant
        The chain whose motor constants (R_DC, L, K_e) drive the rigid one.
    bit : BitRock
        The bit, its law, hook and scheme (its ``body`` is replaced by the rigid chain's last).
    omega : float
        The bit's speed [rad/s], > 0.
    duration, window : float, optional
        The run and the measured window at its end [s].

    Returns
    -------
    Bounce
        The fraction of steps off bottom, the torque on bit and the ROP over the window.
    """
    from ..plant.bitrock_step import BitRockIntegrator

    rigid = Plant(inertias=(RIGID, RIGID), stiffness=(RIGID,), damping=(0.0,), R_DC=plant.R_DC, L=plant.L,
                  K_e=plant.K_e, u_max=math.inf)
    integ = BitRockIntegrator(rigid, replace(bit, body=1), omega, bit.dt, np.eye(rigid.n_states))
    x0 = np.zeros(rigid.n_states)
    x0[[rigid.velocity_index(0), rigid.velocity_index(1)]] = omega
    state, zero = integ.initial_state(x0, V0=integ.steady.V), np.zeros(rigid.n_states)
    steps, first = int(round(duration / integ.h)), int(round((duration - window) / integ.h))
    off, tob = np.zeros(steps - first), np.zeros(steps - first)
    for j in range(steps):
        if j == first:
            U0, t0 = state.U, state.t
        integ.step(state, rigid.K_e * omega, 0.0, zero, zero)
        if j >= first:
            off[j - first], tob[j - first] = state.depth <= 0.0, state.torques[0]
    return Bounce(off_bottom=float(off.mean()), tob_mean=float(tob.mean()), tob_std=float(tob.std()),
                  rop=(state.U - U0) / (state.t - t0))


def lift_off_load(plant: Plant, bit: BitRock, omega: float, lo: float, hi: float, tol: float = 50.0,
                  duration: float = 8.0) -> tuple[float, float] | None:
    """The bracket [W_lo, W_hi] [N], at most ``tol`` wide, of the least hook load at which the bit
    of :func:`rigid_bounce` leaves the bottom within ``duration`` [s] (any step off bottom in its
    last 2 s), by bisection on [``lo``, ``hi``]; None when it does not at ``hi``.

    Parameters
    ----------
    plant, bit, omega
        As :func:`rigid_bounce` (``bit.hook`` a load hook; its load is replaced).
    lo, hi : float
        The loads [N] to search between; the bit must stay on bottom at ``lo``.
    tol : float, optional
        The bracket's width [N].
    duration : float, optional
        Each run's length [s].

    Returns
    -------
    tuple of float or None
        (W_lo, W_hi): on bottom at W_lo, off bottom at W_hi.
    """
    if bit.hook.kind != "load":
        raise ValueError("lift_off_load needs a load hook")

    def lifts(W: float) -> bool:
        return rigid_bounce(plant, replace(bit, hook=Hook("load", wob=W)), omega, duration).off_bottom > 0.0

    if not lifts(hi):
        return None
    if lifts(lo):
        raise ValueError(f"the bit already leaves the bottom at the lower load {lo:g} N")
    while hi - lo > tol:
        mid = 0.5 * (lo + hi)
        lo, hi = (lo, mid) if lifts(mid) else (mid, hi)
    return lo, hi
