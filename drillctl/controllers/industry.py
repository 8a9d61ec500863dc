"""The speed controllers rigs run today, tuned by published rules from the plant data.

The paper's plant is a lab chain driven by a DC motor whose input is a voltage, not a top drive
commanded in torque. At a fixed voltage the motor is already a stiff speed source: its back-EMF
acts on body 0 as a damper K_e²/R_DC [N m s/rad] (50.9 for Table 1, about 11 ζ). Both baselines
therefore work in voltage, through the motor's static model (3) at steady current,
T_D = (K_e/R_DC)(u − K_e φ̇_0): a speed set-point change Δω_ref [rad/s] is a voltage K_e Δω_ref,
a torque demand τ [N m] a voltage (R_DC/K_e) τ. Both use the operating-point voltage u_d of (14)
as feed-forward, as every controller of drillctl does, so the comparison is about the feedback.

Impedance ideas carry over to the lumped chain: a uniform lumped segment has k = G J_p/Δx and
I = ρ J_p Δx, so √(k I) = J_p √(G ρ) = ζ, the pipe's characteristic impedance, and the first mode
of the chain with the top clamped plays the stick-slip frequency ω_s.
"""
from __future__ import annotations

import math

import numpy as np

from ..control import pi_law
from ..control.contract import Controller, Design
from ..control.record import LAW_PI, LAW_TORQUE_FEEDBACK, LawRecord
from ..plant.chain import Plant

__all__ = ["PISpeed", "TorqueFeedback", "impedance", "stick_slip_frequency", "pi_gains",
           "AARSNES_SHOR_BANDWIDTH", "AARSNES_SHOR_KI_OVER_KP", "PI_RULES", "TF_RULES", "clamped_top_frequency",
           "string_data", "rule_gains", "SOFT_SPEED_CORNER"]

#: how :class:`PISpeed` is tuned: ``rig`` the stiff PI of Aarsnes & Shor (2018) scaled to the top
#: drive (the lab tuning, the default); ``soft_speed`` impedance matched (Kp = ζ, the integral corner
#: Ki/Kp = ω_s · SOFT_SPEED_CORNER below the first mode); ``soft_torque`` Kyllingstad & Nessjøen,
#: SPE/IADC 119660 (2009): Kp = ζ and Ki = ω_s² J_td, so that the top drive's impedance
#: Z(iω) = Kp + i(ω J_td − Ki/ω) is the pure resistance ζ at the stick-slip frequency (its reactance
#: cancelled there) and the up-going wave of the first mode is absorbed, not reflected
PI_RULES = ("rig", "soft_speed", "soft_torque")
#: how :class:`TorqueFeedback` is tuned: ``lab`` (α = 0.25, Simulator4nDOF's, the default) or
#: ``z_torque``: Dwars, SPE/IADC 173037 (2015): α = 1, the top made an endless continuation of the
#: pipe (oscillating top speed = −oscillating torque / ζ), ζ and ω_s those of the string
TF_RULES = ("lab", "z_torque")
#: soft speed's integral corner Ki/Kp as a fraction of ω_s (ours: "below the first mode", a quarter of
#: it, the ratio of Simulator4nDOF's torque high-pass corner to its tuning frequency, 0.05 / 0.2 Hz)
SOFT_SPEED_CORNER = 0.25


def clamped_top_frequency(sections, bit_inertia: float = 0.0) -> float:
    """ω_1 [rad/s], the first natural frequency of the string with its top clamped (the top drive
    a velocity source) and its bit free with a lumped ``bit_inertia`` [kg m²]: the lowest root of
    the transfer-matrix frequency equation, θ(0) = 0, T(0) = 1 carried across each section by
    [[cos βl, sin βl/(G J β)], [−G J β sin βl, cos βl]] (β = Ω/c), and T(L) = I_bit Ω² θ(L) at the bit.
    For one uniform pipe this is β L tan β L = I_pipe / I_bit (π c / 2L without a bit inertia).

    Parameters
    ----------
    sections : sequence of Section
        The string's sections, top first (:class:`~drillctl.plant.distributed.Section`: length [m],
        G [Pa], J [m⁴], wave speed c [m/s]).
    bit_inertia : float, optional
        The lumped inertia at the bit [kg m²].

    Returns
    -------
    float
        ω_1 [rad/s].

    Raises
    ------
    ValueError
        When no root lies below the bare pipe's quarter-wave frequency.

    Examples
    --------
    >>> from drillctl.plant.distributed import Section
    >>> s = Section(1000.0, 0.14, 0.12, 77e9, 7850.0)
    >>> round(clamped_top_frequency((s,)) / (np.pi * s.c / 2000.0), 9)
    1.0
    """
    from scipy.optimize import brentq

    def end(W: float) -> float:
        th, T = 0.0, 1.0
        for s in sections:
            GJ, beta = s.G * s.J, W / s.c
            cb, sb = math.cos(beta * s.length), math.sin(beta * s.length)
            th, T = cb * th + sb / (GJ * beta) * T, -GJ * beta * sb * th + cb * T
        return T - bit_inertia * W * W * th

    top = 1.01 * math.pi / (2.0 * sum(s.length / s.c for s in sections))   # above the bare pipe's quarter wave
    grid = np.linspace(1e-6 * top, top, 4001)
    vals = [end(w) for w in grid]
    for a, b, fa, fb in zip(grid[:-1], grid[1:], vals[:-1], vals[1:]):
        if fa * fb <= 0:
            return float(brentq(end, a, b, xtol=1e-13))
    raise ValueError("no first mode below the bare pipe's quarter-wave frequency")


def string_data(design: Design) -> tuple[float, float, float]:
    """(ζ [N m s/rad], ω_s [rad/s], J_td [kg m²]) the rules tune on: on a distributed string the
    drill pipe's impedance J √(G ρ) (its top section), the clamped-top first mode of the string
    (:func:`clamped_top_frequency`) and the top drive's inertia; on a lumped chain
    :func:`impedance`, :func:`stick_slip_frequency` and I_0.

    Parameters
    ----------
    design : Design
        The design, with its ``field`` string or its ``plant``.

    Returns
    -------
    zeta : float
        ζ [N m s/rad].
    omega_s : float
        ω_s [rad/s].
    J_td : float
        J_td [kg m²].

    Raises
    ------
    ValueError
        On a lumped chain when the design carries no plant.
    """
    field = getattr(design, "field", None)
    if field is not None:
        st = field.string
        return st.sections[0].impedance, clamped_top_frequency(st.sections, st.bit_inertia), st.top_inertia
    plant = _plant(design)
    return impedance(plant), stick_slip_frequency(plant), plant.inertias[0]


def rule_gains(rule: str, design: Design) -> tuple[float, float]:
    """(Kp [N m s/rad], Ki [N m/rad]) of a :data:`PI_RULES` rule on ``design``.

    Parameters
    ----------
    rule : str
        One of :data:`PI_RULES`.
    design : Design
        The design tuned on (its plant, or its field string: :func:`string_data`).

    Returns
    -------
    Kp : float
        Proportional gain [N m s/rad].
    Ki : float
        Integral gain [N m/rad].

    Raises
    ------
    ValueError
        For a rule not in :data:`PI_RULES`, or a design without the plant the rule needs.
    """
    if rule == "rig":
        return pi_gains(_plant(design))
    zeta, omega_s, J_td = string_data(design)
    if rule == "soft_speed":
        return zeta, zeta * SOFT_SPEED_CORNER * omega_s
    if rule == "soft_torque":
        return zeta, omega_s ** 2 * J_td
    raise ValueError(f"rule must be one of {PI_RULES}")

#: Aarsnes & Shor (2018), J. Pet. Sci. Eng. 163:712-721, eqs. 7-9: Kp = 38 kN m s/rad on a
#: top drive of J_td = 2900 kg m²: the speed loop's bandwidth Kp / J_td [rad/s]
AARSNES_SHOR_BANDWIDTH = 38e3 / 2900.0
#: the same paper's Ki / Kp = 100 kN m/rad / 38 kN m s/rad [1/s]
AARSNES_SHOR_KI_OVER_KP = 100e3 / 38e3


def impedance(plant: Plant) -> float:
    """ζ = √(k_1 I_1) [N m s/rad]: the characteristic impedance of the lumped segment next to the
    top drive (a uniform segment has k = G J_p/Δx and I = ρ J_p Δx, so √(k I) = J_p √(G ρ)).

    Parameters
    ----------
    plant : Plant
        The chain (k_1 [N m/rad], I_1 [kg m²]).

    Returns
    -------
    float
        ζ [N m s/rad].
    """
    return math.sqrt(plant.stiffness[0] * plant.inertias[1])


def stick_slip_frequency(plant: Plant) -> float:
    """ω_s [rad/s]: the lowest natural frequency of the chain with body 0 clamped (the top drive
    as a velocity source, what a stiff speed loop makes it), damping left out:
    √(λ_min(M⁻¹K)) over bodies 1..n−1.

    Parameters
    ----------
    plant : Plant
        The chain (inertias [kg m²], stiffnesses [N m/rad]).

    Returns
    -------
    float
        ω_s [rad/s].
    """
    _, _, K = plant.chain_matrices()
    M = np.diag(plant.inertias)
    lam = np.linalg.eigvals(np.linalg.solve(M[1:, 1:], K[1:, 1:]))
    return float(math.sqrt(min(lam.real)))


def pi_gains(plant: Plant) -> tuple[float, float]:
    """(Kp [N m s/rad], Ki [N m/rad]) of the rig's speed loop scaled to ``plant``: the bandwidth
    Kp/J_td and the ratio Ki/Kp of Aarsnes & Shor (2018), with J_td = I_0.

    Parameters
    ----------
    plant : Plant
        The chain (I_0 [kg m²]).

    Returns
    -------
    Kp : float
        Proportional gain [N m s/rad].
    Ki : float
        Integral gain [N m/rad].
    """
    kp = AARSNES_SHOR_BANDWIDTH * plant.inertias[0]
    return kp, AARSNES_SHOR_KI_OVER_KP * kp


def _plant(design: Design) -> Plant:
    if design.plant is None:
        raise ValueError("this controller is tuned from the plant data: the design carries no plant")
    return design.plant


class PISpeed(Controller):
    """PI speed loop on the top drive (body 0) with conditional-integration anti-windup.

    u = u_d + K_e Δω_ref + (R_DC/K_e) (Kp e + Ki I),  e = Δω_ref − ε̇_0,  I_k = I_{k−1} + Ts e_k,
    where Δω_ref is 0 here (see :class:`TorqueFeedback`). The integrator holds (I_k = I_{k−1})
    while the voltage would exceed ±u_max and e pushes it further (Åström & Hägglund, *Advanced
    PID Control*, 2006, §3.5, conditional integration).

    Parameters
    ----------
    name : str
        The run's name (its HDF5 group and summary row).
    Kp : float or None, optional
        Proportional gain [N m s/rad]; None: the ``rule``'s (the default :func:`pi_gains`,
        Aarsnes & Shor 2018 scaled by J_td = I_0: Kp = 13.1 rad/s · I_0).
    Ki : float or None, optional
        Integral gain [N m/rad]; None: the ``rule``'s (:func:`pi_gains`: Ki = 2.63 s⁻¹ · Kp).
    rule : str, optional
        How the gains left None are tuned, one of :data:`PI_RULES` (:func:`rule_gains`).
    """

    info_fields = {"omega_ref": ()}

    def __init__(self, name: str, Kp: float | None = None, Ki: float | None = None, rule: str = "rig"):
        super().__init__(name)
        for key, v in (("Kp", Kp), ("Ki", Ki)):
            if v is not None and not (math.isfinite(v) and v >= 0):
                raise ValueError(f"{key} must be a finite number >= 0, got {v}")
        if rule not in PI_RULES:
            raise ValueError(f"rule must be one of {PI_RULES}")
        self.Kp_set, self.Ki_set, self.rule = Kp, Ki, rule

    def _reset_impl(self, design: Design) -> None:
        plant = _plant(design)
        kp, ki = rule_gains(self.rule, design)
        self.Kp = kp if self.Kp_set is None else float(self.Kp_set)
        self.Ki = ki if self.Ki_set is None else float(self.Ki_set)
        self.n = plant.n_bodies
        self.K_e, self.R_DC = plant.K_e, plant.R_DC
        # torque -> drive input, and the feed-forward of a set-point change: through the DC
        # motor's static model in volts; a torque drive takes the torque itself
        torque_drive = plant.drive_lag > 0
        self._g = 1.0 if torque_drive else self.R_DC / self.K_e     # [V/(N m)] or 1
        self._k_ref = 0.0 if torque_drive else self.K_e             # [V s/rad] or 0
        # the state record the step works on, here and in the compiled loop (pi_law's layout)
        self._pi = np.zeros(pi_law.ROW)
        self._pi[:6] = self.Kp, self.Ki, self._g, self._k_ref, design.Ts, 0.0
        self._out = np.zeros(2)                                    # (Δω_ref, LP) of the last step
        code = LAW_TORQUE_FEEDBACK if self._torque_feedback else LAW_PI
        self._law = LawRecord.of(code, design.u_max, n=self.n, pi=self._pi, pi_out=self._out)

    @property
    def I(self) -> float:  # noqa: E743 (the integral's name in the docs)
        """The integral of the speed error [rad] (conditional integration)."""
        return float(self._pi[pi_law.I])

    def _step_impl(self, eps: np.ndarray, f: np.ndarray, u_d: float) -> float:
        return float(pi_law.pi_step(eps, self.n, self._torque_feedback, u_d, self.design.u_max, self._pi, self._out))

    def info(self) -> dict[str, np.ndarray]:
        """The set-point change of the last step.

        Returns
        -------
        dict of str to numpy.ndarray
            ``omega_ref``: Δω_ref [rad/s] (0 without torque feedback), shape ().
        """
        return {"omega_ref": np.asarray(float(self._out[0]))}

    #: whether the step shifts the set point by the filtered top torque (TorqueFeedback)
    _torque_feedback = False

    def _compiled_law(self) -> LawRecord:
        """This law's record for the compiled loop: this controller's own state record."""
        return self._law


class TorqueFeedback(PISpeed):
    """Torque-feedback stick-slip mitigation (Z-Torque / impedance-matching type): the speed
    set-point of :class:`PISpeed` is corrected by the filtered string torque at the top,

        Δω_ref = −α LP(HP(τ̃)) / ζ,   τ̃ = k_1 (ε_φ0 − ε_φ1) + c_1 (ε̇_0 − ε̇_1)

    (τ̃: deviation of the top segment's torque from its operating-point value [N m]; ζ from
    :func:`impedance`). α = 1 would make the top an endless continuation of the pipe (Dwars,
    SPE/IADC-173037-MS, 2015); the default α = 0.25 and the filters are those of the
    Simulator4nDOF implementation (``TopdriveController.cs`` type 3, Open Source Drilling
    Community): first-order filters with coefficient exp(−2π Ts f_c), a high-pass corner at 1/4
    of the tuning frequency (there 0.05 Hz against 0.2 Hz; here ω_s/4 with ω_s from
    :func:`stick_slip_frequency`) and a low-pass corner of 200 Hz (their 5 ms).

    Parameters
    ----------
    name : str
        The run's name (its HDF5 group and summary row).
    alpha : float or None, optional
        Fraction of the impedance match [-]; None: the ``tf_rule``'s (1 for ``z_torque``, 0.25
        for ``lab``).
    Kp, Ki : float or None, optional
        Those of :class:`PISpeed` [N m s/rad], [N m/rad] (its ``rig`` rule when None).
    hp_ratio : float, optional
        High-pass corner / (ω_s / 2π) [-].
    lp_corner : float, optional
        Low-pass corner [Hz].
    tf_rule : str, optional
        How ζ, ω_s and α are tuned, one of :data:`TF_RULES`: ``lab`` (ζ of :func:`impedance`, ω_s
        of :func:`stick_slip_frequency`) or ``z_torque`` (those of :func:`string_data`).
    """

    info_fields = {"omega_ref": (), "torque_filtered": ()}

    def __init__(self, name: str, alpha: float | None = None, Kp: float | None = None, Ki: float | None = None,
                 hp_ratio: float = 0.25, lp_corner: float = 200.0, tf_rule: str = "lab"):
        super().__init__(name, Kp=Kp, Ki=Ki)
        if tf_rule not in TF_RULES:
            raise ValueError(f"tf_rule must be one of {TF_RULES}")
        if alpha is None:
            alpha = 1.0 if tf_rule == "z_torque" else 0.25
        for key, v in (("alpha", alpha), ("hp_ratio", hp_ratio), ("lp_corner", lp_corner)):
            if not (math.isfinite(v) and v >= 0):
                raise ValueError(f"{key} must be a finite number >= 0, got {v}")
        self.alpha, self.hp_ratio, self.lp_corner = float(alpha), float(hp_ratio), float(lp_corner)
        self.tf_rule = tf_rule

    def _reset_impl(self, design: Design) -> None:
        super()._reset_impl(design)
        plant = design.plant
        if self.tf_rule == "z_torque":
            self.zeta, self.omega_s, _ = string_data(design)
        else:
            self.zeta = impedance(plant)
            self.omega_s = stick_slip_frequency(plant)
        self.k1, self.c1 = plant.stiffness[0], plant.damping[0]
        f_hp = self.hp_ratio * self.omega_s / (2 * math.pi)            # [Hz]
        self.a_hp = math.exp(-2 * math.pi * design.Ts * f_hp)
        self.a_lp = math.exp(-2 * math.pi * design.Ts * self.lp_corner)
        self._pi[6:12] = self.k1, self.c1, self.a_hp, self.a_lp, self.alpha, self.zeta   # hp, lp, τ_prev: 0

    _torque_feedback = True

    def info(self) -> dict[str, np.ndarray]:
        """The set-point change and the filtered top torque of the last step.

        Returns
        -------
        dict of str to numpy.ndarray
            ``omega_ref``: Δω_ref [rad/s] and ``torque_filtered``: LP(HP(τ̃)) [N m], shape () each.
        """
        return {"omega_ref": np.asarray(float(self._out[0])), "torque_filtered": np.asarray(float(self._out[1]))}

    def _compiled_law(self) -> LawRecord:
        """This law for the compiled loop (defined by each built-in class: a subclass of one runs
        on the Python loop, :func:`drillctl.sim.fastloop.compiled_law_of`)."""
        return super()._compiled_law()
