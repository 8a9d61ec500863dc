"""Section 4.7: the simulated drill string refined, the controller's model kept.

The paper designs the controller on the 4-body model of Section 2 and applies it to a plant
whose interior (between I0 and I3) is a uniform shaft split into m elements, measured at 1/3
and 2/3 of its length; Jx weighs the interior's entries of Q by 1/m. It does not say how the
shaft is discretised. Two readings, both uniform shafts with lumped masses, both equal to the
model for m = 1, both keeping the total inertia and the total compliance between I0 and I3:

- ``segments``: each of the model's n − 1 springs k (equal, as in Table 1) becomes m springs
  of stiffness m·k (dampers m·c) in series: (n − 1)m segments, (n − 1)m − 1 interior nodes
  that share the interior inertia I1 + … + I_{n−2} equally. Model body j sits at node j·m
  (for n = 4: 1/3 and 2/3 of the length), where it is measured.
- ``shaft``: only the part between the first and the last interior body (I1, k2, I2 for
  n = 4) is the shaft: m elements of stiffness m·k2 (dampers m·c2), m + 1 nodes, mass
  lumped per element (half at each end node). k1 and k3 are kept, so the shaft's end nodes
  are the measured points, at 1/3 and 2/3 of the compliance between I0 and I3.

In both, each interior node's entries of Q are the model's interior entries divided by m; the
state the controller receives (and the trace records) is the model's: the refined state at the
model bodies' nodes, with T_D.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .chain import Plant

__all__ = ["Refinement", "refine", "READINGS", "INTERIOR_Q", "MAX_ELEMENTS"]

READINGS = ("segments", "shaft")
#: how the interior nodes' entries of Q are scaled: by 1/m (the paper's words), or so that they
#: add up to the model's interior entries (the same total weight whatever m)
INTERIOR_Q = ("per_element", "normalised")
#: the most elements a refined string may have (the plant then has up to 3·MAX + 1 bodies)
MAX_ELEMENTS = 100


@dataclass(frozen=True)
class Refinement:
    """The simulated plant of a refined string and how it maps to the model.

    Attributes
    ----------
    plant : Plant
        The simulated chain.
    node_of_body : tuple of int
        The simulated body at each body of the model.
    measure : numpy.ndarray
        Index into the simulated state of each entry of the model's state
        [φ at the model's bodies, φ̇ at them, T_D], int64.
    Q : numpy.ndarray
        Weight of Jx (44) on the simulated state.
    elements : int
        m, the elements the interior is split into.
    reading : str
        One of :data:`READINGS`.
    """

    plant: Plant
    node_of_body: tuple[int, ...]
    measure: np.ndarray
    Q: np.ndarray
    elements: int
    reading: str


def _uniform(values, what: str) -> float:
    if max(values) - min(values) > 1e-12 * max(abs(v) for v in values):
        raise ValueError(f"a uniform shaft needs equal {what}, got {list(values)}")
    return float(values[0])


def _chain(model: Plant, m: int, reading: str):
    """(inertias, stiffness, damping, node of each model body) of the refined chain."""
    n = model.n_bodies
    I, k, c = list(model.inertias), list(model.stiffness), list(model.damping)
    interior = sum(I[1:-1])
    if reading == "segments":
        kk = _uniform(k, "springs k_1..k_{n-1}")
        cc = _uniform(c, "dampers c_1..c_{n-1}")
        if n > 2:
            _uniform(I[1:-1], "interior inertias")
        segs = (n - 1) * m
        inner = [interior / (segs - 1)] * (segs - 1) if n > 2 else [0.0] * (segs - 1)
        if n == 2 and m > 1:
            raise ValueError("a chain of two bodies has no interior to refine")
        return ([I[0], *inner, I[-1]], [kk * m] * segs, [cc * m] * segs,
                tuple(j * m for j in range(n)))
    if n != 4:
        raise ValueError("the shaft reading needs the 4-body chain of Section 2")
    _uniform(I[1:3], "interior inertias I_1, I_2")
    Ie = interior / m
    inner = [Ie / 2] + [Ie] * (m - 1) + [Ie / 2]
    return ([I[0], *inner, I[3]], [k[0]] + [k[1] * m] * m + [k[2]], [c[0]] + [c[1] * m] * m + [c[2]],
            (0, 1, m + 1, m + 2))


def refine(model: Plant, elements: int, reading: str, Q: np.ndarray,
           interior_q: str = "per_element") -> Refinement:
    """The plant of ``model`` with its interior split into ``elements`` (m ≥ 1) elements by
    ``reading`` (see the module), and ``Q``, the model's weight (2n + 1 square), carried over
    to the simulated state: the interior nodes' entries are the mean of the model's interior
    entries divided by m (``per_element``) or by the number of interior nodes over the model's
    (``normalised``: the same total).

    Parameters
    ----------
    model : Plant
        The model's chain.
    elements : int
        m ≥ 1 (at most :data:`MAX_ELEMENTS`).
    reading : str
        One of :data:`READINGS`.
    Q : numpy.ndarray
        The model's weight of Jx (44), (2n + 1) square.
    interior_q : str, optional
        One of :data:`INTERIOR_Q`.

    Returns
    -------
    Refinement
        The simulated plant, its map to the model and its Q.

    Raises
    ------
    ValueError
        On an unknown ``reading`` or ``interior_q``, ``elements`` out of range, or a chain the
        reading cannot refine.
    """
    if reading not in READINGS:
        raise ValueError(f"reading must be one of {READINGS}, got {reading!r}")
    if interior_q not in INTERIOR_Q:
        raise ValueError(f"interior_q must be one of {INTERIOR_Q}, got {interior_q!r}")
    if not 1 <= elements <= MAX_ELEMENTS:
        raise ValueError(f"elements must be 1..{MAX_ELEMENTS}, got {elements}")
    inertias, stiffness, damping, nodes = _chain(model, elements, reading)
    plant = Plant(inertias=tuple(inertias), stiffness=tuple(stiffness), damping=tuple(damping),
                  R_DC=model.R_DC, L=model.L, K_e=model.K_e, u_max=model.u_max)
    n, N = model.n_bodies, plant.n_bodies
    measure = np.array([*nodes, *(N + b for b in nodes), 2 * N], dtype=np.int64)
    q = np.diag(np.asarray(Q, dtype=float))
    if n > 2:
        q_phi, q_dphi = float(np.mean(q[1:n - 1])), float(np.mean(q[n + 1:2 * n - 1]))
    else:
        q_phi = q_dphi = 0.0
    scale = elements if interior_q == "per_element" else (N - 2) / max(n - 2, 1)
    qs = np.concatenate([np.full(N, q_phi / scale), np.full(N, q_dphi / scale), [0.0]])
    for j, node in enumerate(nodes):
        if j in (0, n - 1):
            qs[node], qs[N + node] = q[j], q[n + j]
    qs[2 * N] = q[2 * n]
    if elements == 1:                 # the model itself (both readings): its own Q, entry by entry
        qs = q.copy()
    return Refinement(plant=plant, node_of_body=tuple(nodes), measure=measure, Q=np.diag(qs),
                      elements=elements, reading=reading)
