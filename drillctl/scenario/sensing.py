"""The ``sensors:`` section of a scenario (issue #25): what the rig measures and how; it builds
:class:`drillctl.sensing.sensors.Sensors`."""
from __future__ import annotations

import dataclasses
import math
from typing import Annotated, Literal

from pydantic import Field, field_validator, model_validator

from ..sensing.sensors import (
    DISTURBANCE_READINGS,
    FILTERS,
    PAIR_SIGNALS,
    SENSOR_NOISES,
    TOB,
    SensorModel,
    Sensors,
    measurable_names,
    signal_names,
)
from .fields import MAX_SEED, NonNegFloat, PosFloat, PosFloatOrInf
from .yamlfile import StrictModel, did_you_mean

__all__ = ["SensorModelSpec", "SensorsSpec", "MEASURED_SETS", "MAX_SENSOR_VARIANCE", "MAX_SENSOR_BIAS",
           "TelemetryLink", "LINKS", "DESIGN_MODELS"]

_SENSOR = SensorModel()
#: the largest error variance a sensor may have [unit² of its signal]: the bound keeps the
#: estimator's arithmetic (times K_e² for a current) far from overflow
MAX_SENSOR_VARIANCE = 1e60
#: the largest |bias| a sensor may have [unit of its signal]: the standard deviation of the
#: largest variance (a bias of 1e300 turns every reading and what is computed of it into inf)
MAX_SENSOR_BIAS = math.sqrt(MAX_SENSOR_VARIANCE)
#: named measured sets: every state, what a rig has at the surface, or that plus a downhole tool's
#: speed and torque at the bit (an at-bit / near-bit tool: ``dphi<n-1>`` and ``tob``)
MEASURED_SETS = ("full", "surface", "surface_downhole")
#: how the estimator's design model is chosen (``sensors.design_model``): ``full`` the controllers'
#: own model (today's), ``auto`` the largest modal truncation the measured set sees, or a number of
#: flexible modes
DESIGN_MODELS = ("full", "auto")


@dataclasses.dataclass(frozen=True)
class TelemetryLink:
    """A named downhole-to-surface link: its update period and latency [s] and the word length of
    each value [bits] (over the sensor's ``full_scale``).

    Attributes
    ----------
    period : a new value every this many seconds.
    latency : from the reading downhole to its arrival at the surface [s].
    bits : word length of each value sent.
    source : where the numbers come from.
    """

    period: float
    latency: float
    bits: int
    source: str


#: the named links of ``sensors.models.<signal>.link``. Mud pulse: conventional mud-pulse telemetry
#: carries 1 to 12 bit/s depending on depth, mud and pumps (oilauthority.com glossary "Data Rate";
#: the same range in the reviews of mud-pulse signal transmission, e.g. Klotz et al., SPE 112636,
#: 2008 [mem]); at 6 bit/s a frame of two 12-bit words (speed and torque) takes 4 s, so a new value
#: every 4 s, reaching the surface a frame plus the pressure wave's travel later (about 1.4 km/s
#: in mud, 2 s over the field case's 2.5 km): 6 s. Wired pipe: 57 600 bit/s (Hernandez et al.,
#: SPE 113157, 2008, the IntelliServ network [mem]; the same figure in the glossary above), a new
#: value every 10 ms (a rig's control step) arriving 20 ms late (the repeaters' hops), 16-bit words.
LINKS = {
    "mud_pulse": TelemetryLink(period=4.0, latency=6.0, bits=12,
                               source="1-12 bit/s mud pulse: 2 x 12-bit words at 6 bit/s, plus ~2 s travel"),
    "wired_pipe": TelemetryLink(period=0.01, latency=0.02, bits=16,
                                source="57 600 bit/s wired drill pipe (Hernandez et al., SPE 113157, 2008)"),
}
#: the estimator's process noise on the bit's disturbance on a distributed string [N^2 m^2]: 1 kN m
#: rms, the uncertainty of a bit torque of kN m that the design model takes as known (the lab's 1 N^2 m^2
#: would make the filter trust a linear model of a 2.5 km string to the N m)
FIELD_DISTURBANCE_VARIANCE = 1.0e6
#: ``disturbance: observer``: the random walk of the bit's disturbance a sample [N^2 m^2], ours: 10 N m a
#: sample on the field string (100 N m in a second of 100 samples, against a bit torque of kN m), 0.1 N m
#: on the lab chain (against its 60-190 N m)
FIELD_DISTURBANCE_WALK = 1.0e2
LAB_DISTURBANCE_WALK = 1.0e-2
_SENSORS = {f.name: f.default for f in dataclasses.fields(Sensors) if f.default is not dataclasses.MISSING}


class SensorModelSpec(StrictModel):
    """One sensor's imperfections (drillctl.sensing.sensors, applied in this order: low-pass,
    bias, noise, quantisation, update rate, delay), in the signal's unit."""

    cutoff: PosFloatOrInf | None = Field(None, description="corner frequency of a first-order low-pass [Hz]; "
                                         "null (the default) or .inf: none")
    bias: float = Field(_SENSOR.bias, allow_inf_nan=False, description="added to every reading [unit]")
    variance: NonNegFloat = Field(_SENSOR.variance, description="of the additive noise [unit^2]")
    distribution: Literal[SENSOR_NOISES] = Field(_SENSOR.distribution, description="of the noise: uniform on "
                                                 "+-sqrt(3 variance), or gaussian")
    resolution: NonNegFloat = Field(_SENSOR.resolution, description="quantisation step [unit]; 0: none")
    every: Annotated[int, Field(ge=1)] = Field(_SENSOR.every, description="a new reading every this many "
                                               "samples, held between")
    delay: Annotated[int, Field(ge=0)] = Field(_SENSOR.delay, description="samples from reading to arrival")
    link: Literal[tuple(LINKS)] | None = Field(
        None, description="a named telemetry link (mud_pulse, wired_pipe): its period, latency and word length "
        "unless given here (drillctl.scenario.sensing.LINKS cites the numbers)")
    period: PosFloat | None = Field(None, description="telemetry: a new reading every this many seconds (a "
                                    "whole number of samples, at least one); instead of every")
    latency: NonNegFloat | None = Field(None, description="telemetry: seconds from reading to arrival (a whole "
                                        "number of samples); instead of delay")
    bits: Annotated[int, Field(ge=1, le=64)] | None = Field(
        None, description="telemetry word length: the reading quantised to 2 full_scale / 2^bits")
    full_scale: PosFloat | None = Field(None, description="the word's range +-full_scale [unit], with bits")

    @model_validator(mode="after")
    def _telemetry(self):
        given = self.model_fields_set
        for seconds, samples in (("period", "every"), ("latency", "delay")):
            if seconds in given and samples in given and getattr(self, seconds) is not None:
                raise ValueError(f"{seconds}: give {seconds} [s] or {samples} [samples], not both")
        bits = self.word_bits()
        if bits is not None and self.full_scale is None:
            raise ValueError("full_scale: a word length (bits, or a link's) needs the range +-full_scale it spans")
        if bits is not None and "resolution" in given:
            raise ValueError("resolution: give resolution or a word length (bits, full_scale), not both")
        return self

    def word_bits(self) -> int | None:
        """The word length [bits]: ``bits``, else the link's, else None."""
        if self.bits is not None:
            return self.bits
        return None if self.link is None else LINKS[self.link].bits

    def telemetry(self) -> tuple[float | None, float | None]:
        """(period, latency) [s] given or of the link; None where the samples are given instead."""
        link = LINKS.get(self.link) if self.link is not None else None
        period = self.period if self.period is not None else (link.period if link and "every" not in
                                                              self.model_fields_set else None)
        latency = self.latency if self.latency is not None else (link.latency if link and "delay" not in
                                                                 self.model_fields_set else None)
        return period, latency

    def samples(self, Ts: float) -> tuple[int, int]:
        """(every, delay) in samples of ``Ts`` [s]; ValueError for a period shorter than Ts or a
        time that is not a whole number of samples."""
        period, latency = self.telemetry()
        every, delay = self.every, self.delay
        if period is not None:
            if period < Ts * (1 - 1e-9):
                raise ValueError(f"period: {period:g} s is shorter than the sample Ts = {Ts:g} s: a reading "
                                 "cannot come more often than the controller samples")
            every = _whole(period, Ts, "period")
        if latency is not None:
            delay = _whole(latency, Ts, "latency")
        return every, delay

    def build(self, Ts: float | None = None) -> SensorModel:
        """The sensor; ``Ts`` [s] turns a period and latency into samples (needed when given)."""
        every, delay = (self.every, self.delay) if Ts is None else self.samples(Ts)
        resolution = self.resolution
        bits = self.word_bits()
        if bits is not None:
            resolution = 2.0 * self.full_scale / 2.0 ** bits
        return SensorModel(variance=self.variance, distribution=self.distribution, bias=self.bias,
                           resolution=resolution, cutoff=_SENSOR.cutoff if self.cutoff is None else self.cutoff,
                           delay=delay, every=every)


def _whole(seconds: float, Ts: float, key: str) -> int:
    """``seconds`` as a whole number of samples of Ts (to 1e-6 of a sample)."""
    n = seconds / Ts
    if abs(n - round(n)) > 1e-6:
        raise ValueError(f"{key}: {seconds:g} s is not a whole number of samples Ts = {Ts:g} s")
    return int(round(n))


class SensorsSpec(StrictModel):
    """What the rig measures (the paper's Section 2, Fig. 2, (24)-(25)): the state signals
    measured, each signal's sensor, and how the disturbance is read. Without this section
    the controllers read the whole state and the disturbance off the plant."""

    measured: list[str] | Literal[MEASURED_SETS] | None = Field(
        None, description="state signals measured: the angles phi<i>, the speeds dphi<i>, the motor current; "
        "or full (all of them, the default), surface (phi0, dphi0, current: the top drive's angle and speed "
        "and the motor current, on a torque drive its torque in N m) or surface_downhole (surface and an "
        "at-bit tool's speed dphi<n-1> and torque tob); tob: the torque the string applies to the bit (in N m), "
        "a near-bit sub's strain gauge (an output, not a state)")
    disturbance: Literal[DISTURBANCE_READINGS] = Field(
        _SENSORS["disturbance"], description="direct: read off the plant; estimated: T_dist = I_b a/l - T_B (25) "
        "from an accelerometer and a strain gauge on each friction body; observer: estimated by the Kalman filter "
        "from the measured signals (a random-walk state of variance disturbance_walk a sample), what a rig "
        "without a downhole torque reading has")
    radius: PosFloat = Field(_SENSORS["radius"], description="l of (24): the accelerometer's distance from the "
                             "bit's axis [m]")
    seed: Annotated[int, Field(ge=0, le=MAX_SEED)] = Field(_SENSORS["seed"], description="seed of the sensors' "
                                                           "numpy Generator (independent of noise.seed)")
    filter: Literal[FILTERS] = Field(_SENSORS["filter"], description="auto: a Kalman estimator for the "
                                     "state-feedback controllers when not every state is measured; kalman: always")
    disturbance_variance: PosFloat | None = Field(
        None, description="the estimator's process noise on each disturbance [N^2 m^2]; default "
        f"{_SENSORS['disturbance_variance']:g} on a lumped chain, {FIELD_DISTURBANCE_VARIANCE:g} (1 kN m rms, a third "
        "of the field case's bit torque) on a distributed string")
    disturbance_walk: PosFloat | None = Field(
        None, description="disturbance: observer: the variance of the disturbance's random walk a sample [N^2 m^2]; "
        f"default {FIELD_DISTURBANCE_WALK:g} (10 N m a sample) on a distributed string, {LAB_DISTURBANCE_WALK:g} "
        "(0.1 N m) on a lumped chain")
    state_variance: PosFloat = Field(_SENSORS["state_variance"],
                                     description="the estimator's process noise on every state [state unit^2]")
    design_model: Literal[DESIGN_MODELS] | Annotated[int, Field(ge=0, le=200)] | None = Field(
        None, description="the estimator's design model: full (the controllers' model, every mode), auto (the "
        "largest modal truncation whose every mode the measured set sees: the rigid rotation, the drive, the "
        "first k flexible modes and the static mode), or k; the estimate is lifted back to the controllers' "
        "state. Default: auto on a distributed string, full on a lumped chain")
    estimator: Literal["steady", "delay_aware"] | None = Field(
        None, description="default: delay_aware on a distributed string, steady on a lumped chain. "
        "steady: a steady-state Kalman filter on the readings as they arrive (a late "
        "reading used as if it were now); delay_aware: each reading used for the instant it was taken (a filter "
        "run behind by the longest delay over the readings taken then, predicted forward over the delay)")
    models: dict[str, SensorModelSpec] = Field(
        default_factory=dict, description="sensor of each signal: a measured one (phi<i> in rad, "
                                          "dphi<i> in rad/s, current in A, tob in N m), accelerometer (m/s^2), "
                                          "strain_gauge (N m); default perfect")

    @field_validator("measured", mode="before")
    @classmethod
    def _named_set(cls, v):
        """A string is one of the named sets (else pydantic reports both arms of the union, with
        its internals in the key path: ``sensors.measured.list[str]``)."""
        if isinstance(v, str) and v not in MEASURED_SETS:
            raise ValueError(f"{v!r} is not a named set{did_you_mean(v, MEASURED_SETS)}: give "
                             f"{', '.join(MEASURED_SETS[:-1])} or {MEASURED_SETS[-1]}, or a list of signals, "
                             "e.g. [phi0, dphi0, current]")
        return v

    def signals(self, n_bodies: int) -> list[str]:
        """The measured signals as listed (a named set spelled out)."""
        names = signal_names(n_bodies)
        if self.measured is None or self.measured == "full":
            return names
        if self.measured == "surface":
            return ["phi0", "dphi0", "current"]
        if self.measured == "surface_downhole":
            return ["phi0", "dphi0", f"dphi{n_bodies - 1}", "current", TOB]
        return list(self.measured)

    def check(self, n_bodies: int, n_samples: int, friction_bodies: list[int], Ts: float | None = None) -> None:
        """Raise ValueError (with the key path below ``sensors``) for settings the chain refuses."""
        names = measurable_names(n_bodies)
        measured = self.signals(n_bodies)
        for j, s in enumerate(measured):
            if s not in names:
                raise ValueError(f"measured.{j}: no signal {s!r} on {n_bodies} bodies{did_you_mean(s, names)} "
                                 f"(signals: {', '.join(names)})")
            if s in measured[:j]:
                raise ValueError(f"measured.{j}: {s!r} is listed twice")
        if not measured:
            raise ValueError("measured: at least one signal")
        for s, model in self.models.items():
            if s in PAIR_SIGNALS:
                if self.disturbance != "estimated":
                    raise ValueError(f"models.{s}: the {s} is read only with disturbance: estimated")
            elif s not in names:
                known = [*names, *PAIR_SIGNALS]
                raise ValueError(f"models.{s}: no signal {s!r} on {n_bodies} bodies{did_you_mean(s, known)} "
                                 f"(signals: {', '.join(known)})")
            # the estimator's variance of the reading: finite and of a sane size
            try:
                seen = model.build().variance_seen
            except OverflowError:
                seen = math.inf
            if not seen < MAX_SENSOR_VARIANCE:
                raise ValueError(f"models.{s}: variance + resolution^2/12 = {seen:.3g} is beyond "
                                 f"{MAX_SENSOR_VARIANCE:.3g} (the signal's unit^2): no sensor reads that badly")
            if not abs(model.bias) <= MAX_SENSOR_BIAS:
                raise ValueError(f"models.{s}.bias: {model.bias:.3g} is beyond +-{MAX_SENSOR_BIAS:.3g} (the signal's "
                                 "unit): no sensor reads that badly")
            try:
                every, delay = model.samples(Ts) if Ts is not None else (model.every, model.delay)
            except ValueError as err:
                raise ValueError(f"models.{s}.{err}") from None
            period, latency = model.telemetry()
            for key, n, secs in (("delay", delay, ("latency", latency)), ("every", every, ("period", period))):
                if n >= n_samples:
                    where = key if secs[1] is None else secs[0]
                    raise ValueError(f"models.{s}.{where}: {n} samples is not shorter than "
                                     f"the run ({n_samples} samples)")
        if self.disturbance == "estimated" and 0 in friction_bodies:
            raise ValueError("disturbance: estimated needs the friction bodies away from the motor (body 0 "
                             "also carries the motor torque, which a strain gauge does not see)")

    def build(self, n_bodies: int, Ts: float | None = None, distributed: bool = False) -> Sensors:
        """The sensors; ``Ts`` [s] turns telemetry periods and latencies into samples; on a
        ``distributed`` string the design model defaults to ``auto`` and the estimator to
        ``delay_aware``."""
        names = measurable_names(n_bodies)
        measured = sorted(self.signals(n_bodies), key=names.index)
        return Sensors(measured=tuple(measured), models={k: v.build(Ts) for k, v in self.models.items()},
                       disturbance=self.disturbance, radius=self.radius, seed=self.seed, filter=self.filter,
                       disturbance_variance=((FIELD_DISTURBANCE_VARIANCE if distributed else
                                              _SENSORS["disturbance_variance"]) if self.disturbance_variance is None
                                             else self.disturbance_variance),
                       state_variance=self.state_variance,
                       disturbance_walk=((FIELD_DISTURBANCE_WALK if distributed else LAB_DISTURBANCE_WALK)
                                         if self.disturbance_walk is None else self.disturbance_walk),
                       design_model=(("auto" if distributed else "full") if self.design_model is None
                                     else self.design_model),
                       estimator=(("delay_aware" if distributed else "steady") if self.estimator is None
                                  else self.estimator))


