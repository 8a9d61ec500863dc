"""The closed-loop simulation: sample, control, hold, integrate."""
from __future__ import annotations

import math
import time
from dataclasses import InitVar, dataclass, field
from functools import cached_property
from typing import Callable

import numpy as np

from ..control.contract import Controller, Design
from ..control.estimator import Outputs
from ..plant.chain import Plant, discretise
from ..plant.friction import FrictionSchedule
from ..plant.laws import drive_work, saturate
from ..plant.stages import StageTable
from ..sensing.sensors import PAIR_SIGNALS, Readout, Sensors
from .fastloop import compiled_law_of, run_compiled
from .truth import Integrated, Lumped, Truth

__all__ = ["Problem", "NoiseSpec", "Trace", "Observation", "ClosedLoop", "simulate", "design_for", "DIVERGED_ERROR",
           "NOISE_DISTRIBUTIONS", "check_run_size", "MAX_SAMPLES", "MAX_SUBSTEPS"]

NOISE_DISTRIBUTIONS = ("uniform", "gaussian")
#: where a run starts (:attr:`Problem.start`): at rest, or at the first stage's operating point
START_KINDS = ("rest", "operating_point")

#: the most samples one run may have: its trace takes about 8 (3 (2n + 1) + 6 + m) bytes a
#: sample, ≈ 0.2 GB here for the Table 1 chain (the paper's runs have 1600-3000)
MAX_SAMPLES = 1_000_000
#: the most integrator sub-steps one run may take (samples × substeps)
MAX_SUBSTEPS = 50_000_000


def check_run_size(duration: float, Ts: float, substeps: int = 1) -> None:
    """Raise ValueError when a run of ``duration`` [s] at ``Ts`` [s] would be out of proportion:
    more than :data:`MAX_SAMPLES` samples or :data:`MAX_SUBSTEPS` integrator sub-steps.

    Parameters
    ----------
    duration : float
        Simulated time T [s].
    Ts : float
        Sampling period [s].
    substeps : int, optional
        Integrator sub-steps per sampling interval.

    Raises
    ------
    ValueError
        When duration / Ts exceeds :data:`MAX_SAMPLES` or times ``substeps`` :data:`MAX_SUBSTEPS`.

    Examples
    --------
    >>> check_run_size(16.0, 0.005)                   # 3 200 samples: fine
    >>> check_run_size(1e4, 0.005)
    Traceback (most recent call last):
        ...
    ValueError: duration / Ts = 2,000,000 samples (about 0.596 GiB of traces per controller); at most 1,000,000
    """
    K = duration / Ts
    if K > MAX_SAMPLES:
        raise ValueError(f"duration / Ts = {K:,.0f} samples (about {K * 8 * 40 / 2**30:.3g} GiB of traces "
                         f"per controller); at most {MAX_SAMPLES:,}")
    if K * substeps > MAX_SUBSTEPS:
        raise ValueError(f"{K:,.0f} samples x {substeps} substeps = {K * substeps:,.0f} integrator sub-steps; "
                         f"at most {MAX_SUBSTEPS:,}")


#: a run whose error exceeds this in any state (rad, rad/s, N m) is stopped as diverged
DIVERGED_ERROR = 1e6


@dataclass(frozen=True)
class NoiseSpec:
    """Zero-mean noise added to every friction torque, drawn once per sample and held over
    the interval (it acts on the plant and is part of the measured disturbance).

    Attributes
    ----------
    variance : float
        g [N² m²]; 0 switches the noise off.
    distribution : str
        ``uniform`` (on ±√(3g)) or ``gaussian``.
    seed : int
        Seed of the ``numpy.random.Generator``.
    """

    variance: float = 0.0
    distribution: str = "uniform"
    seed: int = 0

    def draw(self, rng: np.random.Generator, m: int, samples: int | None = None) -> np.ndarray:
        """One sample's noise on each of ``m`` friction torques [N m], drawn from ``rng`` (a
        ``numpy.random.Generator``); zeros, and no draw, when the variance is 0. With
        ``samples``, that many samples' noise at once, shape (samples, m): the same numbers, in
        the same order, as ``samples`` draws of one sample each (a test holds them to the byte).

        Parameters
        ----------
        rng : numpy.random.Generator
            The run's seeded Generator.
        m : int
            Number of friction torques.
        samples : int or None, optional
            Samples to draw at once; None: one sample.

        Returns
        -------
        numpy.ndarray
            The noise [N m], shape (m,), or (samples, m) with ``samples``.

        Raises
        ------
        ValueError
            For a distribution other than :data:`NOISE_DISTRIBUTIONS`.

        Examples
        --------
        Uniform noise of variance g = 3 N² m² lies on ±√(3g) = ±3 N m:

        >>> NoiseSpec().draw(np.random.default_rng(0), 2).tolist()
        [0.0, 0.0]
        >>> n = NoiseSpec(variance=3.0).draw(np.random.default_rng(0), 1000)
        >>> n.shape, bool(np.all(np.abs(n) <= 3.0))
        ((1000,), True)
        """
        size = m if samples is None else (samples, m)
        if self.variance == 0.0:
            return np.zeros(size)
        if self.distribution == "uniform":
            a = np.sqrt(3.0 * self.variance)
            return rng.uniform(-a, a, size=size)
        if self.distribution == "gaussian":
            return rng.normal(0.0, np.sqrt(self.variance), size=size)
        raise ValueError(f"unknown noise distribution {self.distribution!r}")


@dataclass(frozen=True)
class Problem:
    """Everything a run needs except the controller.

    Attributes
    ----------
    plant : Plant
        The model: the chain the controllers are designed on (and, by default, the one integrated).
    frictions : tuple of FrictionSchedule
        One schedule per friction torque, on the model's bodies.
    omega_d : float
        Set-point speed [rad/s].
    Ts : float
        Sampling period [s].
    duration : float
        Simulated time T [s].
    Q : numpy.ndarray
        State weight (also the weight of Jx (44)), shape (2n + 1, 2n + 1).
    R : float
        Control weight [1/V²].
    noise : NoiseSpec
        Friction noise.
    substeps : int
        Integrator sub-steps per sampling interval.
    sensors : Sensors or None
        What is measured and how (:mod:`drillctl.sensing.sensors`); None: the controllers
        read the whole state and the disturbance off the plant.
    start : {'rest', 'operating_point'}
        Where every run starts at t = 0: at rest (the paper's runs), or at the first stage's
        operating point x_d(0) (13) (a bit–rock bit drilling steadily).
    truth : Truth
        What is integrated (:mod:`drillctl.sim.truth`): the model itself (:class:`Lumped`, the
        default), its refined chain (:class:`Refined`, Section 4.7), a distributed string whose design
        model ``plant`` is (:class:`Field`), or the chain drilling under the bit–rock law
        (:class:`BitRockDrilling`). ``plant``, the friction bodies and Q are the model's, the one
        the controllers are designed on and receive the state of, and the trace records.
    refined, distributed, bit_rock : None
        Gone in this release (``truth`` says what they said); given, they raise TypeError with
        the ``truth`` to use.

    Examples
    --------
    >>> from drillctl.plant import FrictionLaw
    >>> law = FrictionLaw(T_C=60.0, T_B=190.0, c_v=0.05, f_T=0.001, phi_c=1e-4)   # Table 2
    >>> problem = Problem(Plant(), (FrictionSchedule.constant(3, law),), omega_d=10.0, Ts=0.005,
    ...                   duration=0.05, Q=np.eye(9), R=1.0)
    >>> problem.n_samples, problem.friction_bodies
    (10, (3,))
    """

    plant: Plant
    frictions: tuple[FrictionSchedule, ...]
    omega_d: float
    Ts: float
    duration: float
    Q: np.ndarray
    R: float
    noise: NoiseSpec = field(default_factory=NoiseSpec)
    substeps: int = 5
    sensors: Sensors | None = None
    truth: Truth = field(default_factory=Lumped)
    start: str = "rest"
    refined: InitVar[object] = None
    distributed: InitVar[object] = None
    bit_rock: InitVar[object] = None

    def __post_init__(self, refined, distributed, bit_rock) -> None:
        """Refuse the fields this release replaced by ``truth`` (with how to say it now), a truth
        that is not one and an unknown ``start``."""
        for name, value, now in (("refined", refined, "Refined(elements, reading)"), ("distributed", distributed,
                                 "Field(string)"), ("bit_rock", bit_rock, "BitRockDrilling()")):
            if value is not None:
                raise TypeError(f"Problem({name}=...) is gone: say truth={now} (drillctl.sim.truth)")
        if not isinstance(self.truth, Truth):
            raise TypeError(f"truth must be a drillctl.sim.truth.Truth (Lumped(), ...), got {self.truth!r}")
        if self.start not in START_KINDS:
            raise ValueError(f"start must be one of {START_KINDS}, got {self.start!r}")

    @property
    def friction_bodies(self) -> tuple[int, ...]:
        """The body each friction torque acts on, in the order of ``frictions``."""
        return tuple(fr.body for fr in self.frictions)

    @property
    def n_samples(self) -> int:
        """Number of sampling intervals K = duration / Ts (the trace has K + 1 samples)."""
        return int(round(self.duration / self.Ts))

    def stages(self) -> StageTable:
        """The friction stages and their operating points (a fresh lookup table).

        Returns
        -------
        StageTable
            The stages of ``frictions`` on ``plant`` at ``omega_d``.
        """
        return StageTable(self.plant, self.omega_d, self.frictions)

    @cached_property
    def integrated(self) -> Integrated:
        """What a run of this problem integrates (``truth.integrated(self)``), built once."""
        return self.truth.integrated(self)


@dataclass
class Trace:
    """The sampled result of one run; arrays indexed by sample k = 0..K (t_k = k Ts).

    Attributes
    ----------
    t : numpy.ndarray
        Sample times [s], shape (K + 1,).
    x : numpy.ndarray
        Plant state [rad, rad/s, N m], shape (K + 1, 2n + 1) (of a refined string: where the
        model's bodies are, the state the controller receives; see :attr:`Problem.truth`).
    eps : numpy.ndarray
        Error ε = x − x_d [rad, rad/s, N m], the same entries as ``x``.
    u : numpy.ndarray
        Voltage applied on [t_k, t_{k+1}) [V]; the last entry is what the controller asks at T.
    f : numpy.ndarray
        Measured disturbance T_F^ε per friction [N m], shape (K + 1, m).
    Jx : numpy.ndarray
        Cumulative ∫ εᵀQε dt (44) [rad² s + rad²/s for Q = diag(I, 0)].
    Eu : numpy.ndarray
        Cumulative ∫ u²/R_DC dt (45) [J].
    ctrl_ns : numpy.ndarray
        Wall time of each controller call [ns], int64; −1 where no call was timed (the
        compiled path, :data:`~drillctl.sim.fastloop.NOT_TIMED`).
    info : dict of str to numpy.ndarray
        Controller diagnostics per sample.
    events : int
        Friction mode changes during the run.
    status : str
        ``ok``, ``diverged`` (stopped early), or a failure recorded by the caller.
    message : str
        Why the status is not ``ok``.
    modes : numpy.ndarray or None
        Friction mode of each friction body at t_k, int8, shape (K + 1, m) (0 sticking, +1
        slipping forwards, −1 backwards; see :mod:`drillctl.plant.friction`).
    y : numpy.ndarray or None
        With sensors, the measured outputs the controller was given (:attr:`Observation.y`),
        shape (K + 1, p); None without.
    outputs : tuple of str or None
        With sensors, the name of each column of ``y`` (``sensors.measured``); None without.
    x_hat : numpy.ndarray or None
        With sensors, the state estimate x̂ = ε̂ + x_d(t_k) [rad, rad/s, N m] the controller
        acted on at t_k (ε̂ its Kalman estimate, or y itself when it was given every state
        unfiltered); NaN for an output-feedback law that keeps no estimate; None without sensors.
    f_true : numpy.ndarray or None
        With sensors, the disturbance read off the plant [N m] (what the controllers
        would be given without sensors, :attr:`Observation.f_true`); ``f`` is then what they
        were given; None without sensors.
    """

    t: np.ndarray
    x: np.ndarray
    eps: np.ndarray
    u: np.ndarray
    f: np.ndarray
    Jx: np.ndarray
    Eu: np.ndarray
    ctrl_ns: np.ndarray
    info: dict[str, np.ndarray]
    events: int
    status: str = "ok"
    message: str = ""
    modes: np.ndarray | None = None
    y: np.ndarray | None = None
    outputs: tuple[str, ...] | None = None
    x_hat: np.ndarray | None = None
    f_true: np.ndarray | None = None

    @classmethod
    def empty(cls, n_states: int, m: int, status: str, message: str) -> "Trace":
        """A run that produced no sample (it raised before the first), with its status.

        Parameters
        ----------
        n_states : int
            The state size 2n + 1.
        m : int
            The number of friction torques.
        status, message : str
            Why (e.g. ``error`` and the exception).

        Returns
        -------
        Trace
            Arrays of zero samples, shapes (0,), (0, n_states) and (0, m).
        """
        z = np.zeros(0)
        return cls(t=z, x=np.zeros((0, n_states)), eps=np.zeros((0, n_states)), u=z,
                   f=np.zeros((0, m)), Jx=z, Eu=z, ctrl_ns=np.zeros(0, dtype=np.int64), info={},
                   events=0, status=status, message=message, modes=np.zeros((0, m), dtype=np.int8))


def design_for(problem: Problem) -> Design:
    """The design model a controller gets for ``problem``: its model plant, ZOH at Ts (22),
    with the problem's Q, R [1/V²] and u_max [V].

    Parameters
    ----------
    problem : Problem
        The run to design for.

    Returns
    -------
    Design
        The ZOH model, Q, R, u_max, the plant, the outputs when sensors do not see every state
        (with the estimator's setup, :func:`estimator_setup`) and the field string.

    Examples
    --------
    >>> from drillctl.plant import FrictionLaw
    >>> law = FrictionLaw(T_C=60.0, T_B=190.0, c_v=0.05, f_T=0.001, phi_c=1e-4)   # Table 2
    >>> problem = Problem(Plant(), (FrictionSchedule.constant(3, law),), omega_d=10.0, Ts=0.005,
    ...                   duration=0.05, Q=np.eye(9), R=1.0)
    >>> design = design_for(problem)
    >>> design.Ts, design.n_disturbances, design.disc.A_d.shape, design.u_max
    (0.005, 1, (9, 9), 200.0)
    """
    A, B, D = problem.plant.matrices(problem.friction_bodies)
    disc = discretise(A, B, D, problem.Ts)
    sensors, n = problem.sensors, problem.plant.n_bodies
    outputs = None
    if sensors is not None and sensors.output_feedback(n):
        outputs = Outputs(C=sensors.output_matrix(n, problem.plant), names=sensors.measured,
                          noise_cov=sensors.noise_cov(problem.plant), process_cov=sensors.process_cov(disc.D_d),
                          prior=_prior(problem), **estimator_setup(sensors, problem))
    return Design(disc=disc, Q=problem.Q, R=problem.R, u_max=problem.plant.u_max, plant=problem.plant,
                  outputs=outputs, field=problem.truth.string)


def _prior(problem: Problem) -> np.ndarray:
    """The error ε(0) an estimator starts from: −x_d(0) at rest, 0 at the operating point."""
    x_d0 = problem.stages().at(0.0).ref.at(0.0)
    return -x_d0 if problem.start == "rest" else np.zeros_like(x_d0)


def estimator_setup(sensors: Sensors, problem: Problem) -> dict:
    """The :class:`~drillctl.control.estimator.Outputs` fields of issue #36: the modal truncation the
    estimator works on (``sensors.design_model``), each output's update period and delay, the
    disturbance reading's delay, and whether the estimator is delay-aware.

    Parameters
    ----------
    sensors : Sensors
        What is measured and how.
    problem : Problem
        The run (its plant, friction bodies and Ts [s]).

    Returns
    -------
    dict
        ``modal``, ``every`` [samples], ``delay`` [samples], ``f_delay`` [samples], ``delay_aware``
        and ``f_variance`` [N² m²], the keyword arguments of ``Outputs``.

    Raises
    ------
    ValueError
        When ``design_model: auto`` finds no modal truncation seen from the measured signals.
    """
    from ..control.reduced import largest_seen, modal_design

    n, bodies = problem.plant.n_bodies, problem.friction_bodies
    choice, modal = sensors.design_model, None
    if choice == "auto":
        choice = largest_seen(problem.plant, bodies, sensors.measured, sensors.output_matrix(n, problem.plant),
                              sensors.nyquist(problem.Ts))
        if choice is None:
            raise ValueError(f"no modal truncation of the design model is seen from {list(sensors.measured)}")
        if choice == n - 1:
            choice = None                       # every mode seen: the controllers' own model
    if choice is not None and choice != "full":
        modal = modal_design(problem.plant, bodies, int(choice), sensors.measured, sensors.nyquist(problem.Ts))
    models = [sensors.model(s) for s in sensors.measured]
    f_delay = 0
    if sensors.disturbance == "estimated":
        f_delay = max(sensors.model(s).delay for s in PAIR_SIGNALS)
    return dict(modal=modal, every=tuple(m.every for m in models), delay=tuple(m.delay for m in models),
                f_delay=f_delay, delay_aware=sensors.estimator == "delay_aware",
                f_variance=sensors.disturbance_walk if sensors.disturbance == "observer" else 0.0)


class _Recorder:
    """The arrays of a run, filled sample by sample and cut where the run stopped."""

    def __init__(self, K: int, Ts: float, nx: int, m: int, info_fields: dict[str, tuple[int, ...]],
                 outputs: tuple[str, ...] | None = None, bit: bool = False):
        self.outputs = outputs
        #: with a bit-rock plant, its recorded values per sample (bitrock_step.RECORDED)
        self.bit = None if not bit else {}
        self.y = None if outputs is None else np.zeros((K + 1, len(outputs)))
        self.x_hat = None if outputs is None else np.zeros((K + 1, nx))
        self.f_true = None if outputs is None else np.zeros((K + 1, m))
        self.t = np.arange(K + 1) * Ts
        self.x = np.zeros((K + 1, nx))
        self.eps = np.zeros((K + 1, nx))
        self.u = np.zeros(K + 1)
        self.f = np.zeros((K + 1, m))
        self.Jx = np.zeros(K + 1)
        self.Eu = np.zeros(K + 1)
        self.ctrl_ns = np.zeros(K + 1, dtype=np.int64)
        self.modes = np.zeros((K + 1, m), dtype=np.int8)
        self.info = {k: np.zeros((K + 1,) + shp) for k, shp in info_fields.items()}

    def sample(self, k: int, obs: "Observation", u: float, ns: int, info: dict[str, np.ndarray], modes,
               eps_hat: np.ndarray | None = None) -> None:
        """Record sample ``k``; with sensors, ``eps_hat`` is the ε̂ the controller acted on."""
        self.x[k], self.eps[k], self.u[k], self.f[k], self.ctrl_ns[k] = obs.x, obs.eps, u, obs.f, ns
        self.modes[k] = modes
        if self.y is not None:
            self.y[k], self.f_true[k] = obs.y, obs.f_true
            self.x_hat[k] = obs.x_d + eps_hat                           # x̂ = ε̂ + x_d(t_k)
        for key, val in info.items():
            self.info[key][k] = val

    def sample_bit(self, k: int, values: dict[str, float]) -> None:
        """Record the bit's values of sample ``k`` (a bit-rock plant)."""
        for key, val in values.items():
            if key not in self.bit:
                self.bit[key] = np.zeros(self.t.size)
            self.bit[key][k] = val

    def trace(self, last: int, events: int, status: str, message: str) -> Trace:
        """The trace of samples 0..``last``."""
        sl = slice(0, last + 1)
        cut = {n: getattr(self, n)[sl] for n in ("t", "x", "eps", "u", "f", "Jx", "Eu", "ctrl_ns", "modes")}
        sensed = {} if self.y is None else {"y": self.y[sl], "outputs": self.outputs, "x_hat": self.x_hat[sl],
                                            "f_true": self.f_true[sl]}
        info = {k: v[sl] for k, v in self.info.items()}
        info.update({k: v[sl] for k, v in (self.bit or {}).items()})
        return Trace(**cut, info=info, events=events,
                     status=status, message=message, **sensed)


@dataclass(frozen=True)
class Observation:
    """What the controller is given at sample t_k.

    Attributes
    ----------
    k : int
        Sample index.
    t : float
        t_k [s].
    x : numpy.ndarray
        The state [rad, rad/s, N m] (of a refined string: at the model's bodies).
    eps : numpy.ndarray
        The error ε_k = x − x_d(t_k) [rad, rad/s, N m], the entries of ``x``.
    f : numpy.ndarray
        Measured disturbance T_F^ε of each friction [N m], shape (m,) (with sensors: as they
        read it, by (24)-(25) when ``disturbance: estimated``).
    u_d : float
        Operating-point voltage of the stage at t_k [V].
    y : numpy.ndarray or None
        With sensors, the measured outputs' errors y = C ε + w in state units, shape (p,);
        None when the controllers read the state itself.
    x_d : numpy.ndarray or None
        With sensors, the reference x_d(t_k) of ``x`` [rad, rad/s, N m]; None without.
    f_true : numpy.ndarray or None
        With sensors, the disturbance read off the plant [N m] (what ``f`` is without
        sensors); None without.
    """

    k: int
    t: float
    x: np.ndarray
    eps: np.ndarray
    f: np.ndarray
    u_d: float
    y: np.ndarray | None = None
    x_d: np.ndarray | None = None
    f_true: np.ndarray | None = None

    @property
    def measured(self) -> np.ndarray:
        """What the controller is given for the state: ``y`` with sensors, else ``eps``."""
        return self.eps if self.y is None else self.y


class ClosedLoop:
    """The closed loop of ``problem`` in stepping form, the one definition every caller drives
    (:func:`simulate`, the Gymnasium environment, the API): ``reset()`` gives the observation
    at t_0, then ``advance(u)`` holds the voltage over [t_k, t_k+1), integrates the plant and
    gives the observation at t_k+1, until :attr:`done`.

    Each sample k: the plant state at t_k gives ε_k and f_k = T_F(φ̇_b(t_k)) − T_F(ω_d) + n_k
    (n_k the friction noise drawn for [t_k, t_k+1) from the problem's seeded Generator; none at
    T); the voltage is clipped to ±u_max, held over the interval while the plant is integrated
    (split at friction stage switches), with Jx (44) and Eu (45) accumulated alongside.

    Parameters
    ----------
    problem : Problem
        The plant, frictions, set point, Ts [s], duration [s], Q, R and noise.
    fast_integrator : bool, optional
        Take the smooth sub-steps in the compiled kernel; ``False`` keeps every
        sub-step in Python (the reference path).

    Attributes
    ----------
    plant : Plant
        The plant that is integrated (the problem's, or the refined string's).
    K : int
        Number of sampling intervals.
    Jx, Eu : float
        The cost (44) [rad² s] and energy (45) [J] so far.
    u, dJ : float
        The voltage last applied [V] (clipped) and the cost of its interval [rad² s].
    status, message : str
        ``ok``, or ``diverged`` and why (set by :meth:`advance`).

    Examples
    --------
    Hold the operating-point voltage u_d for the K = 0.05 s / 5 ms = 10 intervals of the run:

    >>> from drillctl.plant import FrictionLaw
    >>> law = FrictionLaw(T_C=60.0, T_B=190.0, c_v=0.05, f_T=0.001, phi_c=1e-4)   # Table 2
    >>> problem = Problem(Plant(), (FrictionSchedule.constant(3, law),), omega_d=10.0, Ts=0.005,
    ...                   duration=0.05, Q=np.eye(9), R=1.0)
    >>> loop = ClosedLoop(problem)
    >>> obs = loop.reset()
    >>> while not loop.done:
    ...     obs = loop.advance(obs.u_d)
    >>> obs.k, loop.K, round(obs.t, 6), loop.status, loop.Jx > 0.0
    (10, 10, 0.05, 'ok', True)
    """

    def __init__(self, problem: Problem, *, fast_integrator: bool = True):
        self.problem = problem
        truth = problem.truth
        self.plant, self._frictions, _, self._measure = problem.integrated
        self._reference_of = truth.reference_of
        self._integ = truth.integrator(problem, fast_integrator)
        self._vel = [self.plant.velocity_index(fr.body) for fr in self._frictions]
        self.m = len(self._frictions)
        self.K = problem.n_samples
        self.u_max = problem.plant.u_max
        sensors = problem.sensors
        self._readout = None if sensors is None else Readout(
            sensors, self.plant, tuple(fr.body for fr in self._frictions), problem.plant.n_bodies, problem.Ts)

    def reset(self, seed: int | None = None) -> Observation:
        """Start again at t = 0, at rest or at the operating point (``problem.start``); ``seed``
        reseeds the friction noise and the sensors' (default: the problem's ``noise.seed`` and
        ``sensors.seed``). Returns the observation at t_0.

        Parameters
        ----------
        seed : int or None, optional
            Seed of the noise's Generator (and the sensors'); None: the problem's.

        Returns
        -------
        Observation
            The observation at t_0.

        Examples
        --------
        The plant starts at rest, so the error is −x_d(0) and nothing has been spent:

        >>> from drillctl.plant import FrictionLaw
        >>> law = FrictionLaw(T_C=60.0, T_B=190.0, c_v=0.05, f_T=0.001, phi_c=1e-4)   # Table 2
        >>> problem = Problem(Plant(), (FrictionSchedule.constant(3, law),), omega_d=10.0, Ts=0.005,
        ...                   duration=0.05, Q=np.eye(9), R=1.0)
        >>> loop = ClosedLoop(problem)
        >>> obs = loop.reset()
        >>> obs.k, obs.t, loop.Jx, bool(np.all(obs.x == 0.0)), loop.done
        (0, 0.0, 0.0, True, False)
        """
        self._stages = StageTable(self.plant, self.problem.omega_d, self._frictions, self._reference_of)
        self._rng = np.random.default_rng(self.problem.noise.seed if seed is None else seed)
        self._noise_block = None
        stage, at_rest = self._stages.at(0.0), self.problem.start == "rest"
        x0 = np.zeros(self.plant.n_states) if at_rest else stage.ref.at(0.0)
        self._state = self.problem.truth.initial_state(self._integ, x0, stage.laws, at_rest)
        self.k, self.Jx, self.Eu = 0, 0.0, 0.0
        self.status, self.message = "ok", ""
        if self._readout is not None:
            self._readout.reset(seed)
        return self._observe()

    @property
    def done(self) -> bool:
        """Whether the run is over: at T, or stopped as diverged."""
        return self.k >= self.K or self.status != "ok"

    @property
    def modes(self) -> tuple[int, ...]:
        """The friction mode of each friction body now (see :mod:`drillctl.plant.friction`)."""
        return self._state.modes

    @property
    def events(self) -> int:
        """The friction mode changes so far."""
        return self._state.events

    def bit_values(self) -> dict[str, float] | None:
        """A bit-rock plant's ROP, WOB, TOB, depth of cut, delay and position now
        (:data:`~drillctl.plant.bitrock_step.RECORDED`); None for any other plant.

        Returns
        -------
        dict of str to float or None
            Each recorded value, in the units of ``RECORDED``.
        """
        recorded = getattr(self._state, "recorded", None)
        return None if recorded is None else recorded()

    def t_at(self, k: int) -> float:
        """t_k = k Ts [s].

        Parameters
        ----------
        k : int
            Sample index.

        Returns
        -------
        float
            t_k [s].
        """
        return float(k * self.problem.Ts)

    def _observe(self) -> Observation:
        """The measurement at t_k; draws the noise of [t_k, t_k+1) (none at T)."""
        tk = self.t_at(self.k)
        stage = self._stages.at(tk)
        x = self._state.x
        if self._noise_block is not None:
            self._noise = self._noise_block[self.k]
        else:
            self._noise = self.problem.noise.draw(self._rng, self.m) if self.k < self.K else np.zeros(self.m)
        torque = getattr(self._state, "torques", None)                 # a bit-rock plant's: from its cut
        if torque is None:
            torque = np.array([law.torque_at(x[i], tk) for law, i in zip(stage.laws, self._vel)])
        f = torque - stage.ref.friction_d + self._noise
        x_d = stage.ref.at(tk)
        eps = x - x_d                                                   # ε = x − x_d(t_k) (16)
        self._x, self._eps = x, eps
        x_d_sim = x_d
        if self._measure is not None:
            x, eps, x_d = x[self._measure], eps[self._measure], x_d[self._measure]
        y = f_true = None
        if self._readout is not None:
            f_true = f
            y, f = self._readout.read(self.k, self._x, x, x_d, f, torque + self._noise,
                                      np.asarray(stage.ref.friction_d, dtype=float), x_d_sim)
        self.observation = Observation(self.k, tk, x, eps, f, stage.ref.u_d, y,
                                       None if y is None else x_d, f_true)
        return self.observation

    def predraw_noise(self) -> np.ndarray:
        """Draw now, from the same Generator, the noise of every sample still to come, and read
        it from there from now on; right after :meth:`reset`. Returns it, shape (K + 1, m)
        [N m] (row k the noise of [t_k, t_k+1), row K zeros): the numbers per-sample draws give.

        Returns
        -------
        numpy.ndarray
            The noise of every sample [N m], shape (K + 1, m).

        Raises
        ------
        RuntimeError
            When not called right after :meth:`reset`.
        """
        if self.k != 0 or self._noise_block is not None:
            raise RuntimeError("predraw_noise() follows reset()")
        block = np.zeros((self.K + 1, self.m))
        block[0] = self._noise
        if self.K > 1:
            block[1:self.K] = self.problem.noise.draw(self._rng, self.m, self.K - 1)
        self._noise_block = block
        return block

    def advance(self, u: float) -> Observation | None:
        """Hold ``u`` [V] (clipped to ±u_max) over [t_k, t_k+1) and integrate; returns the
        observation at t_k+1, or None when the run stopped as diverged at t_k (a non-finite
        state or voltage, or |ε| > :data:`DIVERGED_ERROR`: nothing is integrated).

        Parameters
        ----------
        u : float
            The voltage to hold [V] (on a torque drive [N m]).

        Returns
        -------
        Observation or None
            The observation at t_k+1; None when the run stopped as diverged.

        Raises
        ------
        RuntimeError
            When the run is over (:attr:`done`).

        See Also
        --------
        drillctl.sim.loop_kernel.run_samples : the same sample, with the control law and the
            recording, compiled for the built-in laws (tests/test_fastloop.py holds the two together).

        Examples
        --------
        The voltage is clipped to ±u_max = ±200 V; one call advances one sample:

        >>> from drillctl.plant import FrictionLaw
        >>> law = FrictionLaw(T_C=60.0, T_B=190.0, c_v=0.05, f_T=0.001, phi_c=1e-4)   # Table 2
        >>> problem = Problem(Plant(), (FrictionSchedule.constant(3, law),), omega_d=10.0, Ts=0.005,
        ...                   duration=0.05, Q=np.eye(9), R=1.0)
        >>> loop = ClosedLoop(problem)
        >>> _ = loop.reset()
        >>> obs = loop.advance(1e4)
        >>> obs.k, round(obs.t, 6), loop.u, round(loop.Eu, 6) == round(200.0 ** 2 / 0.472 * 0.005, 6)
        (1, 0.005, 200.0, True)
        """
        if self.done:
            raise RuntimeError("the run is over: reset() starts it again")
        u = saturate(float(u), self.u_max)
        tk = self.t_at(self.k)
        self.message = _divergence(u, self._x, self._eps, tk)
        if self.message:
            self.status = "diverged"
            return None
        self._state, dJ = self._integ.advance_sample(self._state, tk, self.t_at(self.k + 1), u,
                                                     self._noise, self._stages)
        self.u, self.dJ = u, dJ
        self.Jx += dJ
        if self.plant.drive_lag > 0:                                    # a torque drive: its work
            self.Eu += abs(u * self._x[self.plant.n_bodies]) * self.problem.Ts
        else:
            self.Eu += drive_work(u, self.plant.R_DC, self.problem.Ts)  # (45), u held
        self.k += 1
        return self._observe()


def _divergence(u: float, x: np.ndarray, eps: np.ndarray, t: float) -> str:
    """Why the run must stop at this sample ("" if it need not)."""
    if not (math.isfinite(u) and np.isfinite(x).all()):
        return f"non-finite state or control at t = {t:.4f} s"
    if np.abs(eps).max() > DIVERGED_ERROR:
        return f"error |ε| > {DIVERGED_ERROR:g} (rad, rad/s or N m) at t = {t:.4f} s"
    return ""


def _estimate_of(controller: Controller, index: np.ndarray, nx: int) -> Callable[[np.ndarray], np.ndarray]:
    """The ε̂ ``controller`` acted on, as a function of this sample's outputs y (called after
    its step): its own estimate (:meth:`Controller.estimate`) when it keeps one; y put back in
    state order when it was given every state unfiltered (no ``design.outputs``); NaN for an
    output-feedback law that keeps none."""
    unfiltered = controller.design.outputs is None
    nan = np.full(nx, np.nan)

    def estimate(y: np.ndarray) -> np.ndarray:
        eps_hat = controller.estimate()
        if eps_hat is not None:
            return eps_hat
        if not unfiltered:
            return nan
        eps_hat = np.empty(nx)
        eps_hat[index] = y
        return eps_hat

    return estimate


def simulate(problem: Problem, controller: Controller, design: Design | None = None,
             progress: Callable[[int], None] | None = None, *, fast_integrator: bool = True,
             compiled: bool = True) -> Trace:
    """Run ``controller`` on ``problem`` through the :class:`ClosedLoop`; ``progress(k)`` is
    called after each sample (on the compiled path, every few hundred samples).

    A built-in controller (exactly AdaptiveLQR with path ``fast``, FiniteHorizonLQR, LQG
    measuring every state, OpenLoop) on a lumped chain without sensors runs on the compiled path
    (:mod:`drillctl.sim.fastloop`: the same loop in one kernel, to 1e-12 of this one; its
    ``ctrl_ns`` are :data:`~drillctl.sim.fastloop.NOT_TIMED`); every other run, and every run
    with ``compiled=False`` or ``fast_integrator=False``, takes the Python loop, the reference.

    Parameters
    ----------
    problem : Problem
        The plant, frictions, set point, Ts [s], duration [s], Q, R and noise.
    controller : Controller
        Any :class:`Controller`; it is reset with ``design`` before the first sample.
    design : Design or None, optional
        The model the controller is designed on; default :func:`design_for` (the simulated
        plant).
    progress : callable or None, optional
        Called with the number of samples done.
    fast_integrator : bool, optional
        ``False`` keeps every integrator sub-step in Python (the reference path).
    compiled : bool, optional
        ``False`` keeps the Python loop for a built-in controller too (it times each
        controller call).

    Returns
    -------
    Trace
        The :class:`Trace` of samples 0..K, t_k = k Ts; a run whose error exceeds
        :data:`DIVERGED_ERROR` or goes non-finite stops there with status ``diverged``.

    Examples
    --------
    A controller that applies the operating-point voltage u_d, on a run of K = 10 samples:

    >>> from drillctl.plant import FrictionLaw
    >>> law = FrictionLaw(T_C=60.0, T_B=190.0, c_v=0.05, f_T=0.001, phi_c=1e-4)   # Table 2
    >>> problem = Problem(Plant(), (FrictionSchedule.constant(3, law),), omega_d=10.0, Ts=0.005,
    ...                   duration=0.05, Q=np.eye(9), R=1.0)
    >>> class Hold(Controller):
    ...     def _reset_impl(self, design): pass
    ...     def _step_impl(self, eps, f, u_d): return u_d
    >>> trace = simulate(problem, Hold("hold"))
    >>> trace.status, trace.t.size, trace.x.shape, float(trace.Jx[0]), bool(np.all(np.diff(trace.Jx) >= 0))
    ('ok', 11, (11, 9), 0.0, True)
    """
    loop = ClosedLoop(problem, fast_integrator=fast_integrator)
    controller.reset(design or design_for(problem))
    sensors = problem.sensors
    rec = _Recorder(loop.K, problem.Ts, problem.plant.n_states, loop.m, controller.info_fields,
                    None if sensors is None else tuple(sensors.measured), bit=problem.truth.records_bit)
    estimate = None if sensors is None else _estimate_of(controller, sensors.measured_index(problem.plant.n_bodies),
                                                         problem.plant.n_states)
    obs = loop.reset()
    law = compiled_law_of(problem, controller) if compiled and fast_integrator else None
    if law is not None:
        run_compiled(loop, law, rec, DIVERGED_ERROR, progress)
        return rec.trace(loop.k, loop.events, loop.status, loop.message)
    clock = time.perf_counter_ns
    while True:
        c0 = clock()
        u = controller.step(obs.measured, obs.f, obs.u_d)
        rec.sample(obs.k, obs, u, clock() - c0, controller.info(), loop.modes,
                   None if estimate is None else estimate(obs.y))
        if rec.bit is not None:
            rec.sample_bit(obs.k, loop.bit_values())
        if obs.k == loop.K:
            break
        obs = loop.advance(u)
        if obs is None:
            break
        rec.Jx[obs.k], rec.Eu[obs.k] = loop.Jx, loop.Eu
        if progress is not None:
            progress(obs.k)
    return rec.trace(loop.k, loop.events, loop.status, loop.message)
