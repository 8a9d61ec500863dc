"""The lumped drill string driven by a DC motor (Section 2 of the paper).

Bodies 0..n-1 sit on a chain; spring k_j and damper c_j join body j-1 and body j.
The DC motor drives body 0. State x = [φ_0..φ_{n-1}, φ̇_0..φ̇_{n-1}, T_D] ∈ R^(2n+1).
"""
from __future__ import annotations

from dataclasses import dataclass, field
from functools import lru_cache

import numpy as np

from .friction import FrictionLaw
from .laws import reference_at

__all__ = ["Plant", "StateSpace", "Reference", "Discretisation", "discretise", "reference",
           "check_friction_bodies", "expm", "state_labels", "state_units"]

def expm(M: np.ndarray) -> np.ndarray:
    """scipy.linalg.expm, imported on first use: scipy.linalg costs ~0.2 s to import, which
    commands that only read or validate files should not pay.

    Parameters
    ----------
    M : numpy.ndarray
        Square matrix, shape (n, n).

    Returns
    -------
    numpy.ndarray
        e^M, shape (n, n).

    See Also
    --------
    drillctl.plant.hybrid_kernel.expm : the compiled kernels' exponential (Padé, equal to rounding).

    Examples
    --------
    The exponential of a diagonal matrix is the diagonal of the exponentials:

    >>> np.allclose(expm(np.diag([0.0, np.log(2.0)])), np.diag([1.0, 2.0]))
    True
    """
    from scipy.linalg import expm as _expm

    return _expm(M)


def state_labels(n_bodies: int) -> list[str]:
    """Names of the state entries of a chain of ``n_bodies`` bodies: phi0.., dphi0.., T_D.

    Parameters
    ----------
    n_bodies : int
        Number of bodies of the chain.

    Returns
    -------
    list of str
        2 n_bodies + 1 labels.

    Examples
    --------
    >>> state_labels(2)
    ['phi0', 'phi1', 'dphi0', 'dphi1', 'T_D']
    """
    return [f"phi{i}" for i in range(n_bodies)] + [f"dphi{i}" for i in range(n_bodies)] + ["T_D"]


def state_units(n_bodies: int) -> list[str]:
    """Unit of each state entry: rad for the angles, rad/s for the velocities, N m for T_D.

    Parameters
    ----------
    n_bodies : int
        Number of bodies of the chain.

    Returns
    -------
    list of str
        2 n_bodies + 1 units.

    Examples
    --------
    >>> state_units(2)
    ['rad', 'rad', 'rad/s', 'rad/s', 'N m']
    """
    return ["rad"] * n_bodies + ["rad/s"] * n_bodies + ["N m"]


def bad_friction_body(bodies, n_bodies: int) -> tuple[int, str] | None:
    """(index into ``bodies``, problem) of the first friction body that is not in the chain of
    ``n_bodies`` bodies or carries a second friction; None when all are fine.

    Parameters
    ----------
    bodies : sequence of int
        The body of each friction torque.
    n_bodies : int
        Number of bodies of the chain.

    Returns
    -------
    tuple of (int, str) or None
        The index into ``bodies`` and the problem, or None.

    Examples
    --------
    >>> bad_friction_body((1, 4), 4)
    (1, 'friction body 4 is not in the chain of 4 bodies (0..3)')
    >>> bad_friction_body((3,), 4) is None
    True
    """
    seen = set()
    for i, b in enumerate(bodies):
        if not 0 <= b < n_bodies:
            return i, f"friction body {b} is not in the chain of {n_bodies} bodies (0..{n_bodies - 1})"
        if b in seen:
            return i, f"body {b} already has a friction: at most one friction per body"
        seen.add(b)
    return None


def check_friction_bodies(bodies, n_bodies: int) -> None:
    """Raise ValueError unless every friction body is in the chain of ``n_bodies`` bodies and no
    body carries two frictions (:func:`bad_friction_body`).

    Parameters
    ----------
    bodies : sequence of int
        The body of each friction torque.
    n_bodies : int
        Number of bodies of the chain.

    Raises
    ------
    ValueError
        With the first problem :func:`bad_friction_body` finds.

    Examples
    --------
    >>> check_friction_bodies((3, 3), 4)
    Traceback (most recent call last):
        ...
    ValueError: body 3 already has a friction: at most one friction per body
    """
    bad = bad_friction_body(bodies, n_bodies)
    if bad is not None:
        raise ValueError(bad[1])


@dataclass(frozen=True)
class Plant:
    """Lumped chain with a DC motor; defaults are Table 1 of the paper.

    Attributes
    ----------
    inertias : tuple of float
        I_0..I_{n-1} [kg m^2].
    stiffness : tuple of float
        k_1..k_{n-1} [N m/rad].
    damping : tuple of float
        c_1..c_{n-1} [N m s/rad].
    R_DC : float
        Armature resistance [Ω].
    L : float
        Armature inductance [H].
    K_e : float
        Motor constant (torque and back-emf) [N m/A] = [V s/rad].
    u_max : float
        Voltage limit |u| ≤ u_max [V] (a torque drive's: its torque limit [N m]).
    drive_lag : float
        0 for the paper's DC motor driven by the voltage u; > 0 for a torque drive (a rig's
        top drive) that follows its torque command u [N m] with this first-order lag [s]:
        Ṫ_D = (u − T_D) / drive_lag (R_DC, L and K_e are then unused).

    Examples
    --------
    >>> p = Plant()                                   # Table 1: four bodies
    >>> p.n_bodies, p.n_states, p.angle_index(3), p.velocity_index(3)
    (4, 9, 3, 7)
    """

    inertias: tuple[float, ...] = (5.56e-2, 0.1, 0.1, 1.2114)
    stiffness: tuple[float, ...] = (200.0, 200.0, 200.0)
    damping: tuple[float, ...] = (1.0, 1.0, 1.0)
    R_DC: float = 0.472
    L: float = 7.85e-3
    K_e: float = 4.9
    u_max: float = 200.0
    drive_lag: float = 0.0

    def __post_init__(self) -> None:
        n = len(self.inertias)
        if n < 2:
            raise ValueError("the chain needs at least two bodies")
        if len(self.stiffness) != n - 1 or len(self.damping) != n - 1:
            raise ValueError(f"{n} bodies need {n - 1} springs and {n - 1} dampers")
        if min(self.inertias) <= 0 or min(self.stiffness) <= 0 or min(self.damping) < 0:
            raise ValueError("inertias and stiffnesses must be > 0, damping ≥ 0")
        if self.R_DC <= 0 or self.L <= 0 or self.K_e <= 0 or self.u_max <= 0:
            raise ValueError("R_DC, L, K_e and u_max must be > 0")
        if not self.drive_lag >= 0:
            raise ValueError("drive_lag must be >= 0 s")

    @property
    def n_bodies(self) -> int:
        """Number of bodies n of the chain."""
        return len(self.inertias)

    @property
    def n_states(self) -> int:
        """Size of the state x = [φ_0..φ_{n-1}, φ̇_0..φ̇_{n-1}, T_D]: 2n + 1."""
        return 2 * self.n_bodies + 1

    def angle_index(self, body: int) -> int:
        """Index in x of the angle φ_body [rad] of ``body`` (0 = motor side).

        Parameters
        ----------
        body : int
            The body (0 = motor side).

        Returns
        -------
        int
            Its angle's index in x.
        """
        return body

    def velocity_index(self, body: int) -> int:
        """Index in x of the angular velocity φ̇_body [rad/s] of ``body`` (0 = motor side).

        Parameters
        ----------
        body : int
            The body (0 = motor side).

        Returns
        -------
        int
            Its angular velocity's index in x.
        """
        return self.n_bodies + body

    def chain_matrices(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """M, C, K of (2): diagonal inertia and tridiagonal chain matrices.

        Returns
        -------
        M : numpy.ndarray
            Inertia matrix [kg m^2], shape (n, n).
        C : numpy.ndarray
            Damping matrix [N m s/rad], shape (n, n).
        K : numpy.ndarray
            Stiffness matrix [N m/rad], shape (n, n).

        Examples
        --------
        K and C are symmetric and a rigid rotation (all angles equal) stretches no spring:

        >>> M, C, K = Plant().chain_matrices()
        >>> np.allclose(K, K.T), np.allclose(K @ np.ones(4), 0.0), np.allclose(C @ np.ones(4), 0.0)
        (True, True, True)
        """
        n = self.n_bodies
        M = np.diag(np.asarray(self.inertias, dtype=float))
        K = np.zeros((n, n))
        C = np.zeros((n, n))
        for j, (k, c) in enumerate(zip(self.stiffness, self.damping)):
            a, b = j, j + 1
            K[a, a] += k
            K[b, b] += k
            K[a, b] -= k
            K[b, a] -= k
            C[a, a] += c
            C[b, b] += c
            C[a, b] -= c
            C[b, a] -= c
        return M, C, K

    def matrices(self, friction_bodies: tuple[int, ...] = (3,)) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """A, B, D of (4): ẋ = A x + B u + D T_F, one column of D per friction body.

        Computed once per plant and set of friction bodies (the reference, the design model and
        the integrator all ask for them); the arrays are read-only.

        Parameters
        ----------
        friction_bodies : tuple of int, optional
            The body index of each friction torque, in the order of the columns of D (default:
            one friction on body 3, the paper's).

        Returns
        -------
        A : numpy.ndarray
            (2n+1)×(2n+1) (7), with x in [rad, rad/s, N m].
        B : numpy.ndarray
            (2n+1)×1 (8); maps u [V].
        D : numpy.ndarray
            (2n+1)×m (9), (49); maps each T_F [N m], −1/I_b in the row of φ̇_b.

        Examples
        --------
        >>> p = Plant()
        >>> A, B, D = p.matrices((3,))
        >>> A.shape, B.shape, D.shape
        ((9, 9), (9, 1), (9, 1))
        >>> float(D[7, 0]) == -1.0 / p.inertias[3], float(B[8, 0]) == p.K_e / p.L   # (9), (8)
        (True, True)
        """
        return _matrices(self, tuple(int(b) for b in friction_bodies))

    def ss(self, friction_bodies: tuple[int, ...] = (3,)) -> "StateSpace":
        """(4) as a labelled state-space model ẋ = A x + B [u; T_F], y = C x + D [u; T_F] in
        python-control's sense (:class:`StateSpace`): B = [B D] of (8), (9), C = I, D = 0.

        Parameters
        ----------
        friction_bodies : tuple of int
            The body of each friction torque T_F [N m], in the order of the inputs after u [V]
            (default: one friction on body 3, the paper's).

        Returns
        -------
        StateSpace
            States phi0.., dphi0.., T_D; inputs u, T_F<body>..; outputs the full state.

        See Also
        --------
        matrices : the same A and the paper's B, D, which the simulation uses.
        drillctl.api.to_control : the model as a python-control ``StateSpace``.

        Examples
        --------
        >>> sys = Plant().ss()
        >>> sys.A.shape, sys.B.shape, sys.C.shape, sys.D.shape
        ((9, 9), (9, 2), (9, 9), (9, 2))
        >>> sys.inputs
        ('u', 'T_F3')
        >>> round(float(sys.B[8, 0]), 1)              # K_e / L [N m/(V s)]
        624.2
        """
        bodies = tuple(int(b) for b in friction_bodies)
        A, B, D = self.matrices(bodies)
        nx = self.n_states
        labels = tuple(state_labels(self.n_bodies))
        return StateSpace(A=A, B=np.hstack([B, D]), C=np.eye(nx), D=np.zeros((nx, 1 + len(bodies))),
                          states=labels, inputs=("u",) + tuple(f"T_F{b}" for b in bodies), outputs=labels)

    def _build_matrices(self, friction_bodies: tuple[int, ...]) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        n = self.n_bodies
        check_friction_bodies(friction_bodies, n)
        M, C, K = self.chain_matrices()
        Minv = np.diag(1.0 / np.diag(M))
        A = np.zeros((2 * n + 1, 2 * n + 1))
        A[:n, n:2 * n] = np.eye(n)                       # (7) row 1: φ̇
        A[n:2 * n, :n] = -Minv @ K                       # (7) row 2: −M⁻¹K
        A[n:2 * n, n:2 * n] = -Minv @ C                  #            −M⁻¹C
        A[n:2 * n, 2 * n] = Minv[:, 0]                   #            M⁻¹F_DC
        B = np.zeros((2 * n + 1, 1))
        if self.drive_lag > 0:                           # a torque drive: Ṫ_D = (u − T_D) / lag
            A[2 * n, 2 * n] = -1.0 / self.drive_lag
            B[2 * n, 0] = 1.0 / self.drive_lag
        else:
            A[2 * n, n] = -self.K_e ** 2 / self.L        # (3) −(K_e²/L) E φ̇
            A[2 * n, 2 * n] = -self.R_DC / self.L        #     −(R_DC/L) T_D
            B[2 * n, 0] = self.K_e / self.L              # (8)
        D = np.zeros((2 * n + 1, len(friction_bodies)))
        for col, body in enumerate(friction_bodies):
            D[n + body, col] = -1.0 / self.inertias[body]  # (9), (49)
        return A, B, D


@dataclass(frozen=True)
class StateSpace:
    """A continuous linear model ẋ = A x + B w, y = C x + D w with labels, in python-control's
    names (what ``control.ss`` takes): here w = [u; T_F] stacks the motor voltage u [V] and
    one friction torque T_F [N m] per friction body, so B = [B D] of the paper's (4) and D is
    the feedthrough (0), not the paper's disturbance matrix.

    Attributes
    ----------
    A : ndarray, shape (nx, nx)
        State matrix (7); x = [φ_0..φ_{n-1} [rad], φ̇_0..φ̇_{n-1} [rad/s], T_D [N m]].
    B : ndarray, shape (nx, 1 + m)
        Input matrix: column 0 maps u [V] (8), column 1 + k maps the k-th T_F [N m] (9), (49).
    C : ndarray, shape (ny, nx)
        Output matrix; the full state by default (C = I).
    D : ndarray, shape (ny, 1 + m)
        Feedthrough; 0.
    states, inputs, outputs : tuple of str
        Labels: ``phi0``.. [rad], ``dphi0``.. [rad/s], ``T_D`` [N m]; ``u`` [V] and
        ``T_F<body>`` [N m]; the outputs as the states they measure.

    See Also
    --------
    drillctl.api.to_control : the model as a python-control ``StateSpace`` (the core imports
        numpy and scipy only), ``control.ss(A, B, C, D, states=..., inputs=..., outputs=...)``.

    Examples
    --------
    >>> sys = Plant(inertias=(1.0, 2.0), stiffness=(10.0,), damping=(0.0,)).ss(friction_bodies=(1,))
    >>> sys.states, sys.inputs
    (('phi0', 'phi1', 'dphi0', 'dphi1', 'T_D'), ('u', 'T_F1'))
    >>> float(sys.B[3, 1])                           # −1/I_1 [1/(kg m^2)]
    -0.5
    """

    A: np.ndarray
    B: np.ndarray
    C: np.ndarray
    D: np.ndarray
    states: tuple[str, ...]
    inputs: tuple[str, ...]
    outputs: tuple[str, ...]

    def __post_init__(self) -> None:
        for key in ("states", "inputs", "outputs"):
            object.__setattr__(self, key, tuple(str(v) for v in getattr(self, key)))
        nx, nw, ny = len(self.states), len(self.inputs), len(self.outputs)
        for key, shape in (("A", (nx, nx)), ("B", (nx, nw)), ("C", (ny, nx)), ("D", (ny, nw))):
            arr = np.array(getattr(self, key), dtype=float)         # a copy, made read-only
            if arr.shape != shape:
                raise ValueError(f"{key} has shape {arr.shape}; the labels need {shape}")
            arr.setflags(write=False)
            object.__setattr__(self, key, arr)


@lru_cache(maxsize=64)
def _matrices(plant: Plant, friction_bodies: tuple[int, ...]) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    mats = plant._build_matrices(friction_bodies)
    for a in mats:
        a.setflags(write=False)
    return mats


@dataclass(frozen=True)
class Reference:
    """Operating point x_d(t) = x0 + v t and u_d of (13)-(14).

    Attributes
    ----------
    omega_d : float
        Set-point speed [rad/s].
    x0 : numpy.ndarray
        x_d(0) [rad, rad/s, N m].
    v : numpy.ndarray
        ẋ_d, constant [rad/s, rad/s², N m/s].
    u_d : float
        Voltage at the operating point [V].
    xi : numpy.ndarray
        Static twists ξ_0..ξ_{n-1} (ξ_0 = 0) [rad].
    friction_d : numpy.ndarray
        T_F(ω_d) of each friction [N m].
    """

    omega_d: float
    x0: np.ndarray
    v: np.ndarray
    u_d: float
    xi: np.ndarray
    friction_d: np.ndarray = field(default_factory=lambda: np.zeros(0))

    def at(self, t: float) -> np.ndarray:
        """x_d(t) = x0 + v t [rad, rad/s, N m] at time ``t`` [s].

        Parameters
        ----------
        t : float
            Time [s].

        Returns
        -------
        numpy.ndarray
            x_d(t) [rad, rad/s, N m].

        Examples
        --------
        Every angle advances by ω_d t from its static twist; velocities and T_D stay put:

        >>> law = FrictionLaw(T_C=60.0, T_B=190.0, c_v=0.05, f_T=0.001, phi_c=1e-4)   # Table 2
        >>> ref = reference(Plant(), 10.0, (law,), (3,))
        >>> np.allclose(ref.at(2.0)[:4], ref.xi + 20.0), np.allclose(ref.at(2.0)[4:], ref.x0[4:])
        (True, True)
        """
        return reference_at(self.x0, self.v, t)


def reference(plant: Plant, omega_d: float, laws: tuple[FrictionLaw, ...],
              friction_bodies: tuple[int, ...]) -> Reference:
    """Solve (13) numerically for the static twists, T_D^d and u_d.

    Every body turns at ω_d, so ẋ_d = v = [ω_d·1, 0, 0]; (13) then reads
    v = A x_d(0) + B u_d + D T_F(ω_d) with φ_0(0) = 0 and the velocities fixed at ω_d:
    a square linear system in (ξ_1..ξ_{n-1}, T_D, u_d). This is the general form of the
    closed forms (15) and (50) and holds for any chain and any set of friction bodies.

    Parameters
    ----------
    plant : Plant
        The chain.
    omega_d : float
        Set-point speed ω_d [rad/s].
    laws : tuple of FrictionLaw
        The law in force for each friction torque (it gives T_F(ω_d) [N m]; a sinusoid 0).
    friction_bodies : tuple of int
        The body of each friction torque, in the order of ``laws``.

    Returns
    -------
    Reference
        x_d(0), ẋ_d, u_d [V], the twists ξ [rad] and T_F(ω_d) [N m].

    Examples
    --------
    At the operating point the motor torque T_D carries the friction T_F(ω_d), the last spring
    is twisted by T_F(ω_d)/k_3, and u_d = R_DC T_F(ω_d)/K_e + K_e ω_d (the back-emf):

    >>> law = FrictionLaw(T_C=60.0, T_B=190.0, c_v=0.05, f_T=0.001, phi_c=1e-4)   # Table 2
    >>> p = Plant()
    >>> ref = reference(p, 10.0, (law,), (3,))
    >>> T_F = law.torque(10.0)
    >>> closed_form = [T_F, T_F / p.stiffness[2], p.R_DC * T_F / p.K_e + p.K_e * 10.0]
    >>> np.allclose([ref.x0[-1], ref.xi[2] - ref.xi[3], ref.u_d], closed_form)
    True
    """
    n = plant.n_bodies
    A, B, D = plant.matrices(friction_bodies)
    f_d = np.array([law.operating_torque(omega_d) for law in laws], dtype=float)
    v = np.zeros(2 * n + 1)
    v[:n] = omega_d
    # Known part of x_d(0): velocities at ω_d.
    x_known = np.zeros(2 * n + 1)
    x_known[n:2 * n] = omega_d
    unknown_cols = list(range(1, n)) + [2 * n]            # ξ_1..ξ_{n-1}, T_D
    # Rows n..2n (velocity and torque equations) carry the constraint; rows 0..n-1 hold by construction.
    rows = list(range(n, 2 * n + 1))
    lhs = np.column_stack([A[rows][:, unknown_cols], B[rows, 0]])
    rhs = v[rows] - A[rows] @ x_known - D[rows] @ f_d
    sol = np.linalg.solve(lhs, rhs)
    x0 = x_known.copy()
    x0[unknown_cols] = sol[:-1]
    xi = np.concatenate([[0.0], x0[1:n]])
    return Reference(omega_d=omega_d, x0=x0, v=v, u_d=float(sol[-1]), xi=xi, friction_d=f_d)


@dataclass(frozen=True)
class Discretisation:
    """Zero-order-hold model (21)-(22): ε_{i+1} = A_d ε_i + B_d u_i + D_d f_i.

    Attributes
    ----------
    A_d, B_d, D_d : numpy.ndarray
        Discrete matrices for sampling period Ts.
    Ts : float
        Sampling period [s].
    """

    A_d: np.ndarray
    B_d: np.ndarray
    D_d: np.ndarray
    Ts: float


def discretise(A: np.ndarray, B: np.ndarray, D: np.ndarray, Ts: float) -> Discretisation:
    """(22): A_d = e^(A Ts), [B_d D_d] = ∫_0^Ts e^(A t) dt [B D], by one block exponential.

    Parameters
    ----------
    A, B, D : numpy.ndarray
        The continuous matrices of (4) (:meth:`Plant.matrices`).
    Ts : float
        Sampling period [s].

    Returns
    -------
    Discretisation
        A_d, B_d, D_d of (21).

    Examples
    --------
    The scalar system ẋ = a x + b u + d T_F: A_d = e^(a Ts), B_d = (e^(a Ts) − 1) b / a, and
    D_d likewise with d:

    >>> a, b, d, Ts = -2.0, 3.0, 0.5, 0.1
    >>> zoh = discretise(np.array([[a]]), np.array([[b]]), np.array([[d]]), Ts)
    >>> e = np.exp(a * Ts)
    >>> np.allclose(zoh.A_d, e), np.allclose(zoh.B_d, (e - 1) * b / a), np.allclose(zoh.D_d, (e - 1) * d / a)
    (True, True, True)
    """
    nx, nb, nd = A.shape[0], B.shape[1], D.shape[1]
    blk = np.zeros((nx + nb + nd, nx + nb + nd))
    blk[:nx, :nx] = A
    blk[:nx, nx:nx + nb] = B
    blk[:nx, nx + nb:] = D
    E = expm(blk * Ts)
    return Discretisation(A_d=E[:nx, :nx], B_d=E[:nx, nx:nx + nb], D_d=E[:nx, nx + nb:], Ts=Ts)
