"""The ``sensors:`` section of a scenario (issue #25): what the rig measures and how; it builds
:class:`drillctl.core.sensors.Sensors`."""
from __future__ import annotations

import dataclasses
import math
from typing import Annotated, Literal

from pydantic import Field, field_validator

from ..core.sensors import (
    DISTURBANCE_READINGS,
    FILTERS,
    PAIR_SIGNALS,
    SENSOR_NOISES,
    SensorModel,
    Sensors,
    signal_names,
)
from .fields import MAX_SEED, NonNegFloat, PosFloat, PosFloatOrInf
from .yamlfile import StrictModel, did_you_mean

__all__ = ["SensorModelSpec", "SensorsSpec", "MEASURED_SETS", "MAX_SENSOR_VARIANCE", "MAX_SENSOR_BIAS"]

_SENSOR = SensorModel()
#: the largest error variance a sensor may have [unit² of its signal]: the bound keeps the
#: estimator's arithmetic (times K_e² for a current) far from overflow
MAX_SENSOR_VARIANCE = 1e60
#: the largest |bias| a sensor may have [unit of its signal]: the standard deviation of the
#: largest variance (a bias of 1e300 turns every reading and what is computed of it into inf)
MAX_SENSOR_BIAS = math.sqrt(MAX_SENSOR_VARIANCE)
#: named measured sets: every state, or what a rig has at the surface
MEASURED_SETS = ("full", "surface")
_SENSORS = {f.name: f.default for f in dataclasses.fields(Sensors) if f.default is not dataclasses.MISSING}


class SensorModelSpec(StrictModel):
    """One sensor's imperfections (drillctl.core.sensors, applied in this order: low-pass,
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

    def build(self) -> SensorModel:
        return SensorModel(variance=self.variance, distribution=self.distribution, bias=self.bias,
                           resolution=self.resolution, cutoff=_SENSOR.cutoff if self.cutoff is None else self.cutoff,
                           delay=self.delay, every=self.every)


class SensorsSpec(StrictModel):
    """What the rig measures (the paper's Section 2, Fig. 2, (24)-(25)): the state signals
    measured, each signal's sensor, and how the disturbance is read. Without this section
    the controllers read the whole state and the disturbance off the plant."""

    measured: list[str] | Literal[MEASURED_SETS] | None = Field(
        None, description="state signals measured: the angles phi<i>, the speeds dphi<i>, the motor current; "
        "or full (all of them, the default) or surface (phi0, dphi0, current: the top drive's angle and speed "
        "and the motor current)")
    disturbance: Literal[DISTURBANCE_READINGS] = Field(
        _SENSORS["disturbance"], description="direct: read off the plant; estimated: T_dist = I_b a/l - T_B (25) "
        "from an accelerometer and a strain gauge on each friction body")
    radius: PosFloat = Field(_SENSORS["radius"], description="l of (24): the accelerometer's distance from the "
                             "bit's axis [m]")
    seed: Annotated[int, Field(ge=0, le=MAX_SEED)] = Field(_SENSORS["seed"], description="seed of the sensors' "
                                                           "numpy Generator (independent of noise.seed)")
    filter: Literal[FILTERS] = Field(_SENSORS["filter"], description="auto: a Kalman estimator for the "
                                     "state-feedback controllers when not every state is measured; kalman: always")
    disturbance_variance: PosFloat = Field(_SENSORS["disturbance_variance"],
                                           description="the estimator's process noise on each disturbance [N^2 m^2]")
    state_variance: PosFloat = Field(_SENSORS["state_variance"],
                                     description="the estimator's process noise on every state [state unit^2]")
    models: dict[str, SensorModelSpec] = Field(
        default_factory=dict, description="sensor of each signal: a measured one (phi<i> in rad, "
                                          "dphi<i> in rad/s, current in A), accelerometer (m/s^2), strain_gauge "
                                          "(N m); default perfect")

    @field_validator("measured", mode="before")
    @classmethod
    def _named_set(cls, v):
        """A string is one of the named sets (else pydantic reports both arms of the union, with
        its internals in the key path: ``sensors.measured.list[str]``)."""
        if isinstance(v, str) and v not in MEASURED_SETS:
            raise ValueError(f"{v!r} is not a named set{did_you_mean(v, MEASURED_SETS)}: give "
                             f"{' or '.join(MEASURED_SETS)}, or a list of signals, e.g. [phi0, dphi0, current]")
        return v

    def signals(self, n_bodies: int) -> list[str]:
        """The measured signals as listed (a named set spelled out)."""
        names = signal_names(n_bodies)
        if self.measured is None or self.measured == "full":
            return names
        if self.measured == "surface":
            return ["phi0", "dphi0", "current"]
        return list(self.measured)

    def check(self, n_bodies: int, n_samples: int, friction_bodies: list[int]) -> None:
        """Raise ValueError (with the key path below ``sensors``) for settings the chain refuses."""
        names = signal_names(n_bodies)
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
            for key in ("delay", "every"):
                if getattr(model, key) >= n_samples:
                    raise ValueError(f"models.{s}.{key}: {getattr(model, key)} samples is not shorter than "
                                     f"the run ({n_samples} samples)")
        if self.disturbance == "estimated" and 0 in friction_bodies:
            raise ValueError("disturbance: estimated needs the friction bodies away from the motor (body 0 "
                             "also carries the motor torque, which a strain gauge does not see)")

    def build(self, n_bodies: int) -> Sensors:
        names = signal_names(n_bodies)
        measured = sorted(self.signals(n_bodies), key=names.index)
        return Sensors(measured=tuple(measured), models={k: v.build() for k, v in self.models.items()},
                       disturbance=self.disturbance, radius=self.radius, seed=self.seed, filter=self.filter,
                       disturbance_variance=self.disturbance_variance, state_variance=self.state_variance)


