"""The estimator's design model when the measured set cannot see the controllers' whole model
(issue #36): a modal truncation of the chain, chosen by what the sensors see.

A rig measures the top drive (its angle, speed and torque or current) and at best a downhole
tool's speed. On a field string the controllers' design model has a dozen bodies spread over
kilometres; its higher modes barely move the top drive (a 2900 kg m² top drive is almost a node
of them), so a Kalman filter on that model would be asked to estimate what it cannot see: the
Popov–Belevitch–Hautus test of :func:`drillctl.sensing.sensors.unobservable_states` refuses it.

The truncation. The undamped chain M φ̈ + K φ = … has mass-normalised modes Φ (Φᵀ M Φ = I,
Φᵀ K Φ = diag ω_i²), the first of them the rigid rotation (ω_0 = 0). The design model keeps the
rigid rotation, the first ``k`` flexible modes and the *static mode*: the shape the string
takes under a steady torque at the bit with the top held (K ψ = e_bit on bodies 1..n−1,
ψ_0 = 0), made M-orthogonal to the kept modes and normalised (the classical static correction
of a modal truncation: it carries the quasi-static twist of the modes left out, so that a
steady change of the bit torque is represented exactly). With the basis V = blkdiag(Ψ, Ψ, 1)
(Ψ the n × (k + 2) shapes, the 1 the drive's torque T_D) and its M-projector
W = blkdiag(Ψᵀ M, Ψᵀ M, 1) (W V = I), the reduced model is the Galerkin projection

    A_r = W A V,   B_r = W B,   D_r = W D,   C_r = C V,

and an estimate z of its state is lifted back to the controllers' state as ε̂ = V z: the modes
left out are estimated as zero.

The margin. A shape is seen by the measured set when the bodies measured move in it: the margin
of shape i is max over the measured bodies b of |Ψ_bi| / max_j |Ψ_ji|, the share of the shape's
largest motion the sensors see (angles and speeds of a body see the same shape; the rigid
rotation's angle is seen only through a measured angle). ``auto`` keeps the largest k for which
every kept shape's margin is at least :data:`MIN_MARGIN` and the reduced pair (A_r, C_r) passes
the PBH test. The limits (docs/model.md, section 17): what is left out is not estimated at all,
and the margin is a statement about shapes, not about the noise (a mode the top moves by 2 % of
its largest amplitude is "seen", however noisy the readings).
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..plant.chain import Plant, discretise, state_labels

__all__ = ["ModalDesign", "MIN_MARGIN", "modal_shapes", "shape_margins", "modal_design", "largest_seen",
           "measured_bodies"]

#: the least share of a shape's largest motion the measured bodies must see for ``auto`` to keep it
MIN_MARGIN = 0.01


@dataclass(frozen=True)
class ModalDesign:
    """A modal truncation of a chain: the basis, its projector and the reduced model.

    Attributes
    ----------
    flexible : int
        k, the flexible modes kept (the rigid rotation and the static mode come with them).
    V : numpy.ndarray
        (nx, r) basis: ε ≈ V z.
    W : numpy.ndarray
        (r, nx) projector, W V = I.
    A, B, D : numpy.ndarray
        The reduced continuous model (r × r, r × 1, r × m).
    frequencies : numpy.ndarray
        The kept flexible modes' natural frequencies [rad/s].
    margins : numpy.ndarray
        Each kept shape's margin [-] (rigid, the k flexible, static).
    """

    flexible: int
    V: np.ndarray
    W: np.ndarray
    A: np.ndarray
    B: np.ndarray
    D: np.ndarray
    frequencies: np.ndarray
    margins: np.ndarray

    @property
    def size(self) -> int:
        """r, the reduced state's size."""
        return self.V.shape[1]

    def disc(self, Ts: float):
        """The reduced model ZOH at ``Ts`` (22).

        Parameters
        ----------
        Ts : float
            Sampling period [s].

        Returns
        -------
        Discretisation
            A_d, B_d, D_d of the reduced model.
        """
        return discretise(self.A, self.B, self.D, Ts)


def modal_shapes(plant: Plant) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(Φ, ω, ψ): the mass-normalised undamped modes of the chain (columns, rigid rotation first),
    their natural frequencies [rad/s], and the static shape under a unit torque on the last body
    with the top held (not yet orthogonalised).

    Parameters
    ----------
    plant : Plant
        The chain.

    Returns
    -------
    Phi : numpy.ndarray
        The modes, shape (n, n), Φᵀ M Φ = I.
    omega : numpy.ndarray
        Their natural frequencies [rad/s], ascending.
    psi : numpy.ndarray
        The static shape [rad/(N m)], shape (n,).

    Examples
    --------
    Two equal bodies on one spring: the rigid rotation and one mode at √(2k/I):

    >>> p = Plant(inertias=(1.0, 1.0), stiffness=(4.0,), damping=(0.0,), drive_lag=0.01, u_max=1.0)
    >>> Phi, w, psi = modal_shapes(p)
    >>> np.round(w, 9).tolist(), np.round(np.abs(Phi[:, 0]), 6).tolist()
    ([0.0, 2.828427125], [0.707107, 0.707107])
    """
    from scipy.linalg import eigh

    _, _, K = plant.chain_matrices()
    M = np.diag(plant.inertias)
    lam, Phi = eigh(K, M)
    lam = np.clip(lam, 0.0, None)
    n = plant.n_bodies
    psi = np.zeros(n)
    if n > 1:
        e = np.zeros(n - 1)
        e[-1] = 1.0
        psi[1:] = np.linalg.solve(K[1:, 1:], e)
    return Phi, np.sqrt(lam), psi


def measured_bodies(measured: tuple[str, ...] | list[str], n_bodies: int) -> tuple[set[int], bool]:
    """(bodies whose angle or speed is measured, whether an angle is among them).

    Parameters
    ----------
    measured : sequence of str
        The measured signals.
    n_bodies : int
        Number of bodies of the chain.

    Returns
    -------
    bodies : set of int
        The bodies measured.
    angle : bool
        Whether an angle is measured.
    """
    bodies, angle = set(), False
    for s in measured:
        if s.startswith("dphi"):
            bodies.add(int(s[4:]))
        elif s.startswith("phi"):
            bodies.add(int(s[3:]))
            angle = True
    return bodies, angle


def _basis(plant: Plant, k: int) -> tuple[np.ndarray, np.ndarray]:
    """(Ψ, ω of the kept flexible modes): the rigid rotation, k flexible modes, the static shape."""
    Phi, w, psi = modal_shapes(plant)
    M = np.diag(plant.inertias)
    kept = Phi[:, :k + 1]
    s = psi - kept @ (kept.T @ M @ psi)                 # M-orthogonal to the kept modes
    norm = float(np.sqrt(s @ M @ s))
    shapes = [kept]
    if norm > 1e-9 * float(np.sqrt(psi @ M @ psi)) and k + 1 < plant.n_bodies:
        shapes.append((s / norm)[:, None])
    return np.hstack(shapes), w[1:k + 1]


def shape_margins(shapes: np.ndarray, measured, n_bodies: int, omegas: np.ndarray | None = None,
                  nyquist: dict[str, float] | None = None) -> np.ndarray:
    """Each shape's margin: max over measured bodies of |Ψ_bi| / max_j |Ψ_ji|; the rigid rotation
    (the first column) 0 unless an angle is measured. With each shape's frequency ``omegas``
    [rad/s] and each signal's Nyquist frequency π / (its update period) in ``nyquist`` [rad/s], a
    signal sees only the shapes below its Nyquist frequency (a mud-pulse value every 4 s sees no
    flexible mode of a string whose first is at 0.18 Hz, only the quasi-static ones). The downhole
    torque ``tob`` sees a shape by the twist of the bit's joint, |Ψ_{n−2,i} − Ψ_{n−1,i}| / max_j |Ψ_ji|
    (it never sees the rigid rotation, which twists nothing).

    Parameters
    ----------
    shapes : numpy.ndarray
        The shapes Ψ as columns, shape (n, q), the rigid rotation first.
    measured : sequence of str
        The measured signals.
    n_bodies : int
        Number of bodies of the chain.
    omegas : numpy.ndarray, optional
        Each shape's frequency [rad/s].
    nyquist : dict of str to float, optional
        Each signal's Nyquist frequency [rad/s].

    Returns
    -------
    numpy.ndarray
        The margin of each shape [-], shape (q,).
    """
    from ..sensing.sensors import TOB

    q = shapes.shape[1]
    om = np.zeros(q) if omegas is None else np.asarray(omegas, dtype=float)
    big = np.abs(shapes).max(axis=0)
    m = np.zeros(q)
    for i in range(q):
        seen = [s for s in measured if nyquist is None or om[i] < nyquist.get(s, np.inf)]
        bodies, angle = measured_bodies(seen, n_bodies)
        idx = sorted(bodies)
        if idx:
            m[i] = np.abs(shapes[idx, i]).max() / big[i]
        if TOB in seen and n_bodies > 1:                # the bit's torque sees the twist of the last joint
            m[i] = max(m[i], abs(shapes[n_bodies - 2, i] - shapes[n_bodies - 1, i]) / big[i])
        if i == 0 and not angle:
            m[i] = 0.0
    return m


def modal_design(plant: Plant, friction_bodies: tuple[int, ...], k: int, measured,
                 nyquist: dict[str, float] | None = None) -> ModalDesign:
    """The truncation keeping ``k`` flexible modes (:class:`ModalDesign`); ``nyquist`` as in
    :func:`shape_margins`.

    Parameters
    ----------
    plant : Plant
        The controllers' design chain.
    friction_bodies : tuple of int
        The body of each friction torque.
    k : int
        Flexible modes kept, 0..n−1.
    measured : sequence of str
        The measured signals.
    nyquist : dict of str to float, optional
        Each signal's Nyquist frequency [rad/s] (as in :func:`shape_margins`).

    Returns
    -------
    ModalDesign
        The truncation.

    Raises
    ------
    ValueError
        When k is out of range.
    """
    n = plant.n_bodies
    if not 0 <= k <= n - 1:
        raise ValueError(f"{k} flexible modes: the chain of {n} bodies has {n - 1}")
    shapes, freqs = _basis(plant, k)
    M = np.diag(plant.inertias)
    q = shapes.shape[1]
    V = np.zeros((2 * n + 1, 2 * q + 1))
    W = np.zeros((2 * q + 1, 2 * n + 1))
    V[:n, :q] = V[n:2 * n, q:2 * q] = shapes
    W[:q, :n] = W[q:2 * q, n:2 * n] = shapes.T @ M
    V[2 * n, 2 * q] = W[2 * q, 2 * n] = 1.0
    A, B, D = plant.matrices(tuple(friction_bodies))
    omegas = np.concatenate([[0.0], freqs, np.zeros(q - 1 - len(freqs))])   # the static shape: 0
    return ModalDesign(flexible=k, V=V, W=W, A=W @ A @ V, B=W @ B, D=W @ D, frequencies=freqs,
                       margins=shape_margins(shapes, measured, n, omegas, nyquist))


def _observable(md: ModalDesign, C: np.ndarray) -> bool:
    from ..sensing.sensors import unobservable_states

    labels = [f"z{i}" for i in range(md.size)]
    return not unobservable_states(md.A, C @ md.V, labels)


def largest_seen(plant: Plant, friction_bodies: tuple[int, ...], measured, C: np.ndarray,
                 nyquist: dict[str, float] | None = None) -> int | None:
    """The largest k whose truncation the measured set sees (every margin >= :data:`MIN_MARGIN`
    and (A_r, C V) observable); None when not even the rigid rotation and the static mode are.
    ``nyquist`` as in :func:`shape_margins`.

    Parameters
    ----------
    plant : Plant
        The controllers' design chain.
    friction_bodies : tuple of int
        The body of each friction torque.
    measured : sequence of str
        The measured signals.
    C : numpy.ndarray
        The output matrix of the measured set, shape (p, 2n + 1).
    nyquist : dict of str to float, optional
        Each signal's Nyquist frequency [rad/s] (as in :func:`shape_margins`).

    Returns
    -------
    int or None
        The largest k seen, or None.
    """
    best = None
    for k in range(plant.n_bodies):
        md = modal_design(plant, friction_bodies, k, measured, nyquist)
        if md.margins.min() >= MIN_MARGIN and _observable(md, C):
            best = k
        elif best is not None:
            break
    return best


def disturbance_seen(plant: Plant, friction_bodies: tuple[int, ...], C: np.ndarray, k: int | None,
                     measured=(), nyquist: dict[str, float] | None = None) -> bool:
    """Whether the filter of ``disturbance: observer`` can see the disturbance: the model (its
    truncation to k flexible modes, or the whole with ``k`` None) with each disturbance a constant
    state, ḟ = 0, passes the PBH test from C.

    Parameters
    ----------
    plant : Plant
        The controllers' design chain.
    friction_bodies : tuple of int
        The body of each friction torque.
    C : numpy.ndarray
        The output matrix of the measured set, shape (p, 2n + 1).
    k : int or None
        Flexible modes of the truncation; None: the whole model.
    measured : sequence of str, optional
        The measured signals (for the truncation's margins).
    nyquist : dict of str to float, optional
        Each signal's Nyquist frequency [rad/s] (as in :func:`shape_margins`).

    Returns
    -------
    bool
        True when the disturbance is observable.
    """
    from ..sensing.sensors import unobservable_states

    if k is None:
        A, _, D = plant.matrices(tuple(friction_bodies))
        Cz = C
    else:
        md = modal_design(plant, friction_bodies, k, measured, nyquist)
        A, D, Cz = md.A, md.D, C @ md.V
    nz, m = A.shape[0], D.shape[1]
    Aa = np.block([[A, D], [np.zeros((m, nz)), np.zeros((m, m))]])
    Ca = np.hstack([Cz, np.zeros((Cz.shape[0], m))])
    return not unobservable_states(Aa, Ca, [f"z{i}" for i in range(nz + m)])


def describe(md: ModalDesign, n_bodies: int) -> str:
    """One line: what the truncation keeps.

    Parameters
    ----------
    md : ModalDesign
        The truncation.
    n_bodies : int
        Number of bodies of the chain.

    Returns
    -------
    str
        The line.
    """
    f = ", ".join(f"{w / (2 * np.pi):.3g}" for w in md.frequencies)
    return (f"{md.flexible} flexible mode(s) of {n_bodies - 1} ({f} Hz) with the rigid rotation and the static "
            f"mode: {md.size} states of {len(state_labels(n_bodies))}")
