"""What a rig measures: sensor models, the measured set, and the disturbance of (24)-(25).

The paper's controllers read the whole state and the bit's disturbance torque straight off the
plant. Section 2 says how a rig would get them: encoders give the angles and speeds, the motor
current gives T_D = K_e i, and the disturbance on the bit comes from two sensors (Fig. 2): an
accelerometer at distance l from the bit's axis gives φ̈_b = a / l (24), and a strain gauge at
the joint of bit and string gives the torque T_B the string applies to the bit, so that

    T_dist = I_b φ̈_b − T_B                                                       (25)

With the plant's sign convention (I_b φ̈_b = T_B − T_F − n, the friction T_F and its noise n
resisting), −T_dist = T_B − I_b φ̈_b is the friction torque the bit feels, and the disturbance
the controllers use is its deviation from the operating point, f = −T_dist − T_F(ω_d).

Every signal passes through its :class:`SensorModel`, in this order (a sensor's chain from
the physical quantity to the number the controller gets):

1. a first-order low-pass of corner frequency ``cutoff`` [Hz] (the sensor's bandwidth):
   y_k = y_{k−1} + α (s_k − y_{k−1}), α = 1 − exp(−2π f_c Ts), started at s_0;
2. a constant ``bias``;
3. additive zero-mean noise of ``variance`` (``uniform`` on ±√(3 var) or ``gaussian``), drawn
   every sample from the channel's own seeded stream, independent of the friction noise and of
   the other channels';
4. quantisation to the ``resolution``: round(v / q) q;
5. a slower update: a new value every ``every`` samples (k = 0, every, 2 every, ...), held
   between;
6. a ``delay`` of d samples (telemetry): the value the controller gets at t_k is the one
   produced at t_{k−d}; before the first arrives, the value at t_0 (the rig is at rest then).

Units are the signal's own: rad (``phi<i>``), rad/s (``dphi<i>``), A (``current``), m/s²
(``accelerometer``), N m (``strain_gauge``, ``tob``).

Every measured signal but one is a state of the chain. ``tob`` (issue #36) is a downhole tool's
torque reading: the strain gauge of a near-bit sub, which reads the torque the string applies to
the bit, T_B = k_{n−1} (φ_{n−2} − φ_{n−1}) + c_{n−1} (φ̇_{n−2} − φ̇_{n−1}) (the last joint's spring
and damper; in steady rotation it is the torque on bit). It is an *output*, a row of C that is not
a row of the identity: y = C ε + w with C's ``tob`` row −(K, C, 0)_{n−1} of the design chain
(:meth:`Sensors.output_matrix`), read on the simulated plant at its bit (:class:`Readout`).
"""
from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass, field

import numpy as np

from ..plant.chain import Plant, state_labels

__all__ = ["SensorModel", "Sensors", "SensorBank", "Readout", "DISTURBANCE_READINGS", "FILTERS", "PAIR_SIGNALS",
           "SENSOR_NOISES", "OUTPUT_SIGNALS", "TOB", "signal_names", "measurable_names", "bit_torque_row",
           "unobservable_states", "observability_problem", "current_scale"]

#: how the adaptive controller's disturbance is read: straight off the plant, by (24)-(25), or
#: estimated by the Kalman filter from the other readings (``observer``, issue #36: a random-walk
#: disturbance state of the filter; what a rig without a downhole torque reading has)
DISTURBANCE_READINGS = ("direct", "estimated", "observer")
#: when a state estimator runs: only when the measured set is not the whole state, or always
FILTERS = ("auto", "kalman")
#: the two downhole sensors of (24)-(25), one pair on each friction body
PAIR_SIGNALS = ("accelerometer", "strain_gauge")
SENSOR_NOISES = ("uniform", "gaussian")
#: the downhole torque reading (issue #36): the torque the string applies to the bit [N m], a
#: near-bit sub's strain gauge; a linear output of the state, not a state
TOB = "tob"
#: the measured signals that are outputs, not states (listed after the state signals, in this order)
OUTPUT_SIGNALS = (TOB,)
#: a zero variance of a measurement is taken as this in the estimator [unit²], so that its
#: Riccati equation stays well posed with perfect sensors
VARIANCE_FLOOR = 1e-12


def signal_names(n_bodies: int) -> list[str]:
    """The state signals a chain of ``n_bodies`` bodies offers, in state order: each body's
    angle and speed, then the motor current.

    Parameters
    ----------
    n_bodies : int
        Number of bodies of the chain.

    Returns
    -------
    list of str
        2 n_bodies + 1 names.

    Examples
    --------
    >>> signal_names(2)
    ['phi0', 'phi1', 'dphi0', 'dphi1', 'current']
    """
    return state_labels(n_bodies)[:-1] + ["current"]


def measurable_names(n_bodies: int) -> list[str]:
    """Every signal ``measured`` may list, in the order the outputs y take: the state signals of
    :func:`signal_names`, then the outputs that are not states (:data:`OUTPUT_SIGNALS`).

    Parameters
    ----------
    n_bodies : int
        Number of bodies of the chain.

    Returns
    -------
    list of str
        The names, states first.

    Examples
    --------
    >>> measurable_names(2)
    ['phi0', 'phi1', 'dphi0', 'dphi1', 'current', 'tob']
    """
    return signal_names(n_bodies) + list(OUTPUT_SIGNALS)


def bit_torque_row(plant: Plant) -> np.ndarray:
    """The row c of T_B = c x, the torque the string applies to the last body (the bit) [N m]:
    −(K φ + C φ̇) of the last body, i.e. k_{n−1} (φ_{n−2} − φ_{n−1}) + c_{n−1} (φ̇_{n−2} − φ̇_{n−1}).

    Parameters
    ----------
    plant : Plant
        The chain.

    Returns
    -------
    numpy.ndarray
        c, of the state's length [N m/rad, N m s/rad, 0].

    Examples
    --------
    Two bodies on a spring of 4 N m/rad and a damper of 0.5 N m s/rad: twisted by 0.1 rad with the
    top 2 rad/s faster, the string drives the bit with 4·0.1 + 0.5·2 = 1.4 N m:

    >>> p = Plant(inertias=(1.0, 1.0), stiffness=(4.0,), damping=(0.5,), drive_lag=0.01, u_max=1.0)
    >>> float(bit_torque_row(p) @ np.array([0.1, 0.0, 2.0, 0.0, 0.0]))
    1.4
    """
    _, Cm, Km = plant.chain_matrices()
    return -np.concatenate([Km[-1], Cm[-1], [0.0]])


@dataclass(frozen=True)
class SensorModel:
    """How one sensor turns a physical quantity into a number (the module's steps 1-6).

    Attributes
    ----------
    variance : float
        Of the additive noise [unit²]; 0: none.
    distribution : {'gaussian', 'uniform'}
        The noise's distribution.
    bias : float
        Added to every reading [unit].
    resolution : float
        Quantisation step q [unit]; 0: none.
    cutoff : float
        Corner frequency of the first-order low-pass [Hz]; ``inf``: none.
    delay : int
        Samples between a reading and its arrival.
    every : int
        A new reading every this many samples, held between.

    Examples
    --------
    >>> SensorModel().perfect, SensorModel(resolution=0.1).perfect
    (True, False)
    >>> SensorModel(variance=2.0, resolution=0.3).variance_seen   # 2 + q²/12
    2.0075
    """

    variance: float = 0.0
    distribution: str = "gaussian"
    bias: float = 0.0
    resolution: float = 0.0
    cutoff: float = math.inf
    delay: int = 0
    every: int = 1

    def __post_init__(self) -> None:
        if not (self.variance >= 0 and math.isfinite(self.variance)):
            raise ValueError(f"variance must be >= 0 and finite, got {self.variance}")
        if self.distribution not in SENSOR_NOISES:
            raise ValueError(f"distribution must be one of {SENSOR_NOISES}")
        if not (self.resolution >= 0 and math.isfinite(self.resolution)):
            raise ValueError(f"resolution must be >= 0 and finite, got {self.resolution}")
        if not self.cutoff > 0:
            raise ValueError(f"cutoff must be > 0 Hz, got {self.cutoff}")
        if self.delay < 0 or self.every < 1:
            raise ValueError("delay must be >= 0 and every >= 1 samples")
        if not math.isfinite(self.bias):
            raise ValueError("bias must be finite")

    @property
    def perfect(self) -> bool:
        """Whether the reading is the quantity itself at t_k."""
        return self == SensorModel(distribution=self.distribution)

    @property
    def variance_seen(self) -> float:
        """The variance of the reading's error the estimator assumes: the noise's plus the
        quantisation's q²/12 [unit²] (bias, lag and delay are not noise)."""
        return self.variance + self.resolution ** 2 / 12.0


@dataclass(frozen=True)
class Sensors:
    """The sensor setup of a run (``sensors:`` of a scenario).

    Attributes
    ----------
    measured : tuple of str
        The signals measured (names of :func:`measurable_names`): the state signals in state
        order, then ``tob`` (the downhole torque reading, an output that is not a state).
    models : dict of str to SensorModel
        The :class:`SensorModel` of each signal that is not perfect (signal name → model);
        ``accelerometer`` and ``strain_gauge`` apply to the pair on every friction body.
    disturbance : str
        One of :data:`DISTURBANCE_READINGS`: ``direct`` (read off the plant, as without sensors),
        ``estimated`` by (25), or ``observer`` (a state of the Kalman filter).
    radius : float
        l of (24), the accelerometer's distance from the bit's axis [m].
    seed : int
        Seed of the sensors' ``numpy.random.Generator`` (their noise only).
    filter : {'auto', 'kalman'}
        ``auto`` (a Kalman estimator only when ``measured`` is not the whole state) or
        ``kalman`` (always).
    disturbance_variance : float
        The estimator's process noise on each disturbance input [N² m²].
    state_variance : float
        The estimator's process noise on every state [unit²].
    design_model : str or int
        The estimator's design model: ``full`` (the controllers' model), ``auto`` (the
        largest modal truncation the measured set sees, :mod:`drillctl.control.reduced`) or a number
        of flexible modes.
    estimator : {'steady', 'delay_aware'}
        ``steady`` (a steady-state Kalman filter on the readings as they arrive) or
        ``delay_aware`` (each reading used for the instant it was taken,
        :class:`~drillctl.control.estimator.DelayAwareEstimator`).
    disturbance_walk : float
        With ``disturbance: observer``, the variance of the disturbance state's
        random walk a sample [N² m²].
    """

    measured: tuple[str, ...]
    models: dict[str, SensorModel] = field(default_factory=dict)
    disturbance: str = "direct"
    radius: float = 0.1
    seed: int = 0
    filter: str = "auto"
    disturbance_variance: float = 1.0
    state_variance: float = 1e-6
    design_model: str | int = "full"
    estimator: str = "steady"
    disturbance_walk: float = 1e-2

    def __post_init__(self) -> None:
        states = [i for i, s in enumerate(self.measured) if s not in OUTPUT_SIGNALS]
        if states and max(states) > len(states) - 1:
            raise ValueError(f"measured: the state signals come first, then {', '.join(OUTPUT_SIGNALS)} "
                             f"(got {list(self.measured)})")

    def model(self, signal: str) -> SensorModel:
        """The sensor model of ``signal`` (perfect unless given).

        Parameters
        ----------
        signal : str
            A signal name.

        Returns
        -------
        SensorModel
            Its model.
        """
        return self.models.get(signal, _PERFECT)

    @property
    def states_measured(self) -> tuple[str, ...]:
        """The measured signals that are states (all but :data:`OUTPUT_SIGNALS`), first in y."""
        return tuple(s for s in self.measured if s not in OUTPUT_SIGNALS)

    @property
    def tob(self) -> bool:
        """Whether the downhole torque reading ``tob`` is measured (the last entry of y)."""
        return TOB in self.measured

    def measured_index(self, n_bodies: int) -> np.ndarray:
        """Index in the state of a chain of ``n_bodies`` bodies of each measured state signal
        (``current`` measures T_D); an output that is not a state (``tob``) has none.

        Parameters
        ----------
        n_bodies : int
            Number of bodies of the chain.

        Returns
        -------
        numpy.ndarray
            The state indices, int64.
        """
        names = signal_names(n_bodies)
        return np.array([names.index(s) for s in self.states_measured], dtype=np.int64)

    def full_state(self, n_bodies: int) -> bool:
        """Whether every state of a chain of ``n_bodies`` bodies is measured and nothing else (y is
        then ε itself, in state order).

        Parameters
        ----------
        n_bodies : int
            Number of bodies of the chain.

        Returns
        -------
        bool
            True when y is the whole state.
        """
        return len(set(self.states_measured)) == 2 * n_bodies + 1 and not self.tob

    def output_feedback(self, n_bodies: int) -> bool:
        """Whether the state-feedback controllers on a chain of ``n_bodies`` bodies get a state
        estimator (always when the disturbance is the estimator's to estimate, or an output that is
        not a state is read).

        Parameters
        ----------
        n_bodies : int
            Number of bodies of the chain.

        Returns
        -------
        bool
            True when the controllers need an estimator.
        """
        return self.filter == "kalman" or self.disturbance == "observer" or not self.full_state(n_bodies)

    def nyquist(self, Ts: float) -> dict[str, float]:
        """Each measured signal's Nyquist frequency π / (every Ts) [rad/s]: the fastest mode its
        readings can see.

        Parameters
        ----------
        Ts : float
            Sampling period [s].

        Returns
        -------
        dict of str to float
            Signal name → its Nyquist frequency [rad/s].
        """
        return {s: math.pi / (self.model(s).every * Ts) for s in self.measured}

    def output_matrix(self, n_bodies: int, plant: Plant | None = None) -> np.ndarray:
        """C of y = C ε + w on a chain of ``n_bodies`` bodies: the rows of the identity of the
        measured states, then with ``tob`` the row :func:`bit_torque_row` of the design chain
        ``plant`` (needed then).

        Parameters
        ----------
        n_bodies : int
            Number of bodies of the design chain.
        plant : Plant, optional
            The design chain (needed with ``tob``).

        Returns
        -------
        numpy.ndarray
            C, shape (len(measured), 2 n_bodies + 1).

        Raises
        ------
        ValueError
            With ``tob`` and no ``plant`` of ``n_bodies`` bodies.
        """
        C = np.eye(2 * n_bodies + 1)[self.measured_index(n_bodies)]
        if not self.tob:
            return C
        if plant is None or plant.n_bodies != n_bodies:
            raise ValueError("the tob row of C needs the design chain (its last joint's stiffness and damping)")
        return np.vstack([C, bit_torque_row(plant)])

    def noise_cov(self, plant: Plant) -> np.ndarray:
        """The covariance of the measured outputs' errors, in state units (a current's [A²]
        times K_e², K_e the ``plant``'s; ``tob``'s [N² m²]), each at least :data:`VARIANCE_FLOOR`.

        Parameters
        ----------
        plant : Plant
            The design chain (its K_e).

        Returns
        -------
        numpy.ndarray
            Diagonal covariance, one entry per measured signal [state units²].
        """
        g = current_scale(plant)
        v = [self.model(s).variance_seen * (g ** 2 if s == "current" else 1.0) for s in self.measured]
        return np.diag(np.maximum(v, VARIANCE_FLOOR))

    def process_cov(self, D_d: np.ndarray) -> np.ndarray:
        """The estimator's process covariance: the disturbances' through D_d plus every state's.

        Parameters
        ----------
        D_d : numpy.ndarray
            The discrete disturbance matrix of (21), shape (nx, m).

        Returns
        -------
        numpy.ndarray
            The covariance, shape (nx, nx).
        """
        nx = D_d.shape[0]
        return self.disturbance_variance * D_d @ D_d.T + self.state_variance * np.eye(nx)


_PERFECT = SensorModel()


def current_scale(plant: Plant) -> float:
    """T_D per unit of the ``current`` reading: K_e [N m/A] of the paper's DC motor; 1 on a torque
    drive, whose ``current`` signal is the drive's torque reading itself [N m].

    Parameters
    ----------
    plant : Plant
        The chain.

    Returns
    -------
    float
        K_e [N m/A], or 1.0 on a torque drive.
    """
    return plant.K_e if plant.drive_lag == 0 else 1.0


def unobservable_states(A: np.ndarray, C: np.ndarray, labels: list[str], tol: float = 1e-9) -> list[str]:
    """The states that cannot be seen from y = C x (Popov–Belevitch–Hautus test): the labels of
    the entries of every eigenvector v of A with ‖C v‖ ≤ tol ‖v‖; empty when (A, C) is observable.

    Parameters
    ----------
    A : numpy.ndarray
        State matrix, shape (nx, nx).
    C : numpy.ndarray
        Output matrix, shape (ny, nx).
    labels : list of str
        Name of each state.
    tol : float, optional
        Relative tolerance of ‖C v‖.

    Returns
    -------
    list of str
        The labels of the unobservable states, in state order.

    Examples
    --------
    Speeds alone do not see where a free chain is (the rigid rotation moves every angle):

    >>> from drillctl.plant.chain import Plant, state_labels
    >>> A, _, _ = Plant().matrices((3,))
    >>> speeds = np.eye(9)[4:8]
    >>> unobservable_states(A, speeds, state_labels(4))
    ['phi0', 'phi1', 'phi2', 'phi3']
    >>> unobservable_states(A, np.eye(9)[[0]], state_labels(4))   # the motor's angle sees it all
    []
    """
    w, V = np.linalg.eig(A)
    seen: set[int] = set()
    for j in range(len(w)):
        v = V[:, j]
        if np.linalg.norm(C @ v) <= tol * np.linalg.norm(v):
            big = np.abs(v) > 1e-6 * np.abs(v).max()
            seen.update(np.flatnonzero(big).tolist())
    return [labels[i] for i in sorted(seen)]


def observability_problem(sensors: Sensors, plant: Plant, friction_bodies: tuple[int, ...]) -> str:
    """Why the measured set cannot give the state ("" when it can): the unobservable states.

    Parameters
    ----------
    sensors : Sensors
        The sensor setup.
    plant : Plant
        The design chain.
    friction_bodies : tuple of int
        The body of each friction torque.

    Returns
    -------
    str
        The problem, or "".
    """
    if not sensors.output_feedback(plant.n_bodies):
        return ""
    A, _, _ = plant.matrices(friction_bodies)
    hidden = unobservable_states(A, sensors.output_matrix(plant.n_bodies, plant), state_labels(plant.n_bodies))
    if not hidden:
        return ""
    hint = ("measure an angle, e.g. phi0" if not any(s.startswith("phi") for s in sensors.measured)
            else "measure more of the chain: these modes barely move the points measured")
    return (f"the state cannot be estimated from {list(sensors.measured)}: {', '.join(hidden)} cannot be "
            f"seen ({hint})")


class SensorBank:
    """The sensor models of several signals, run sample by sample (steps 1-6 of the module).

    Parameters
    ----------
    models : list of SensorModel
        One :class:`SensorModel` per channel.
    Ts : float
        Sampling period [s].
    keys : list of int, optional
        A fixed number per channel that names its noise stream (default 0, 1, ...): each
        noisy channel draws from ``SeedSequence(seed, spawn_key=(1, key))`` of its own, so a
        channel's noise does not change when another channel is added, removed or made noisy.

    Examples
    --------
    A delay of two samples hands on the value of t_{k−2}, and the value at t_0 before:

    >>> bank = SensorBank([SensorModel(delay=2)], Ts=0.005)
    >>> bank.reset(seed=0)
    >>> [float(bank.read(k, np.array([10.0 * k]))[0]) for k in range(5)]
    [0.0, 0.0, 0.0, 10.0, 20.0]
    """

    def __init__(self, models: list[SensorModel], Ts: float, keys: list[int] | None = None):
        self.models = list(models)
        c = len(self.models)
        self.keys = list(range(c)) if keys is None else list(keys)
        if len(self.keys) != c or len(set(self.keys)) != c:
            raise ValueError("one distinct key per channel")
        self.alpha = np.array([1.0 - math.exp(-2.0 * math.pi * m.cutoff * Ts) if math.isfinite(m.cutoff) else 1.0
                               for m in self.models])
        self._lag = self.alpha < 1.0
        self._no_lag = not self._lag.any()
        self.bias = np.array([m.bias for m in self.models])
        self.q = np.array([m.resolution for m in self.models])
        self.every = np.array([m.every for m in self.models], dtype=np.int64)
        self.delay = np.array([m.delay for m in self.models], dtype=np.int64)
        self._noisy = [j for j, m in enumerate(self.models) if m.variance > 0]
        self._uniform = np.array([self.models[j].distribution == "uniform" for j in self._noisy], dtype=bool)
        sd = np.array([math.sqrt(self.models[j].variance) for j in self._noisy])
        self._scale = np.where(self._uniform, math.sqrt(3.0) * sd, sd)
        self._ring = int(self.delay.max(initial=0)) + 1
        self._cols = np.arange(c)

    def reset(self, seed: int) -> None:
        """Forget every past reading; each noisy channel's stream restarts from ``seed``.

        Parameters
        ----------
        seed : int
            Seed of the channels' noise streams.
        """
        self._rngs = [np.random.default_rng(np.random.SeedSequence(seed, spawn_key=(1, self.keys[j])))
                      for j in self._noisy]
        self._lp = self._held = self._hist = None

    def read(self, k: int, true: np.ndarray) -> np.ndarray:
        """The readings at sample ``k`` of the physical values ``true`` (one per channel).

        Parameters
        ----------
        k : int
            Sample index.
        true : numpy.ndarray
            The physical value of each channel [its unit].

        Returns
        -------
        numpy.ndarray
            The reading of each channel [its unit].
        """
        if k == 0 or self._no_lag:
            self._lp = np.array(true, dtype=float)
        else:                                   # lp + (s − lp) is not s in floating point: not for α = 1
            self._lp = np.where(self._lag, self._lp + self.alpha * (true - self._lp), true)
        v = self._lp + self.bias
        if self._noisy:
            draws = [rng.uniform(-1.0, 1.0) if uni else rng.standard_normal()
                     for rng, uni in zip(self._rngs, self._uniform)]
            v[self._noisy] += self._scale * np.array(draws)
        q = self.q
        v = np.where(q > 0, np.round(v / np.where(q > 0, q, 1.0)) * q, v)
        self._held = v if k == 0 else np.where(k % self.every == 0, v, self._held)
        if k == 0:
            self._hist = np.tile(self._held, (self._ring, 1))
        self._hist[k % self._ring] = self._held
        return self._hist[(k - self.delay) % self._ring, self._cols] if k >= 1 else self._hist[0].copy()


def _scaled(model: SensorModel, c: float) -> SensorModel:
    """``model`` for the quantity times ``c``: its bias, noise and resolution scaled."""
    if model.perfect:
        return model
    return dataclasses.replace(model, variance=model.variance * c * c, bias=model.bias * c,
                               resolution=model.resolution * c)


class Readout:
    """The measurement step of :class:`~drillctl.sim.simulate.ClosedLoop` when a run has
    sensors: from the simulated plant at t_k to the outputs y and the disturbance f the
    controllers get.

    Parameters
    ----------
    sensors : Sensors
        The setup.
    plant : Plant
        The plant that is integrated (a refined string's, or the model itself).
    nodes : tuple of int
        The body of ``plant`` each friction acts on.
    n_bodies : int
        Bodies of the model the controllers are designed on (its states are measured).
    Ts : float
        Sampling period [s].

    Notes
    -----
    The ``tob`` reading is the torque the string applies to the last body of ``plant`` (the bit
    of the simulated string, :func:`bit_torque_row`); its error is the reading less the same torque
    in the reference state x_d of the simulated plant (what the bit's torque is when the string
    turns as it should), as a state signal's error is its reading less its reference.
    """

    def __init__(self, sensors: Sensors, plant: Plant, nodes: tuple[int, ...], n_bodies: int, Ts: float):
        self.sensors = sensors
        self.index = sensors.measured_index(n_bodies)
        self.tob = sensors.tob
        if self.tob:
            self._tob = bit_torque_row(plant)                          # T_B on the simulated plant's bit
        self.estimated = sensors.disturbance == "estimated"
        self.nodes = np.array(nodes, dtype=np.int64)
        A, _, D = plant.matrices(tuple(nodes))
        vel = np.array([plant.velocity_index(b) for b in nodes], dtype=np.int64)
        self._acc_rows = A[vel]                     # φ̈_b = (A x + D w)_b
        self._acc_D = D[vel]
        _, Cm, Km = plant.chain_matrices()
        # string torque on each friction body: −(K φ + C φ̇)_b, both joints of an interior body
        self._gauge = -np.hstack([Km[self.nodes], Cm[self.nodes], np.zeros((len(nodes), 1))])
        self.I_b = np.array([plant.inertias[b] for b in nodes])
        m = len(nodes)
        # the current's sensor [A] acts on T_D = K_e i [N m]: its model in N m (the same readings)
        models = [sensors.model(s) if s != "current" else _scaled(sensors.model(s), current_scale(plant))
                  for s in sensors.measured]
        keys = [int(i) for i in self.index]                 # a state signal's stream: its state index
        if self.tob:
            keys.append(3000)                               # the torque reading's own stream
        if self.estimated:
            models += [sensors.model("accelerometer")] * m + [sensors.model("strain_gauge")] * m
            keys += [1000 + j for j in range(m)] + [2000 + j for j in range(m)]
        self.bank = SensorBank(models, Ts, keys)
        self.p, self.m = len(self.index) + int(self.tob), m

    def reset(self, seed: int | None = None) -> None:
        """Start again; the sensors' noise restarts from ``seed`` (default: ``sensors.seed``).
        Each channel's stream is ``SeedSequence(seed, spawn_key=(1, key))``, never the friction
        noise's (``default_rng(seed)``), even when the two seeds are equal.

        Parameters
        ----------
        seed : int, optional
            Seed of the sensors' noise (default ``sensors.seed``).
        """
        self.bank.reset(self.sensors.seed if seed is None else seed)

    def read(self, k: int, x_sim: np.ndarray, x: np.ndarray, x_d: np.ndarray, f_direct: np.ndarray,
             w: np.ndarray, friction_d: np.ndarray, x_d_sim: np.ndarray | None = None
             ) -> tuple[np.ndarray, np.ndarray]:
        """(y, f) at sample ``k``: the measured outputs' errors in state units and the
        disturbance T_F^ε of each friction [N m].

        ``x_sim`` is the simulated plant's state, ``x`` and ``x_d`` the model's state and its
        reference, ``f_direct`` the disturbance read off the plant, ``w`` the torque on each
        friction body (T_F + noise) [N m], ``friction_d`` T_F(ω_d) of each friction [N m],
        ``x_d_sim`` the simulated plant's reference (default ``x_d``: the model is the plant).

        Parameters
        ----------
        k : int
            Sample index.
        x_sim : numpy.ndarray
            The simulated plant's state [rad, rad/s, N m].
        x : numpy.ndarray
            The model's state.
        x_d : numpy.ndarray
            The model's reference.
        f_direct : numpy.ndarray
            The disturbance read off the plant [N m].
        w : numpy.ndarray
            The torque on each friction body (T_F + noise) [N m].
        friction_d : numpy.ndarray
            T_F(ω_d) of each friction [N m].
        x_d_sim : numpy.ndarray, optional
            The simulated plant's reference (default ``x_d``: the model is the plant).

        Returns
        -------
        y : numpy.ndarray
            The measured outputs' errors, in state units.
        f : numpy.ndarray
            The disturbance T_F^ε of each friction [N m].
        """
        true = x[self.index]
        ref = x_d[self.index]
        if self.tob:                                                       # T_B at the bit [N m]
            true = np.append(true, self._tob @ x_sim)
            ref = np.append(ref, self._tob @ (x_d if x_d_sim is None else x_d_sim))
        if self.estimated:
            acc = self._acc_rows @ x_sim + self._acc_D @ w                 # φ̈_b [rad/s²]
            true = np.concatenate([true, self.sensors.radius * acc, self._gauge @ x_sim])   # a (24), T_B
        r = self.bank.read(k, true)
        y = r[:self.p] - ref
        if not self.estimated:
            return y, f_direct
        a, T_B = r[self.p:self.p + self.m], r[self.p + self.m:]
        return y, T_B - self.I_b * a / self.sensors.radius - friction_d   # (25): f = −T_dist − T_F(ω_d)
