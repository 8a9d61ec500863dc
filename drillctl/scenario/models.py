"""The scenario schema: pydantic models that validate a scenario file and build core objects.

A scenario names everything a run needs; models and controllers are chosen by an explicit
``kind``. Every default is taken from the core object the field builds (``Plant()``, the
controllers' constructors, ``NoiseSpec``, ``Problem``), and every check that relates several
fields calls the core's own check, so the schema and the core cannot disagree; the schema
only adds the key path to the message.
"""
from __future__ import annotations

import dataclasses
import inspect
import typing
from typing import Annotated, Any, Literal, Union

import numpy as np
import yaml
from pydantic import Discriminator, Field, Tag, TypeAdapter, model_validator

from ..analysis.metrics import numeric_metric_names
from ..control.lqr import horizon_steps
from ..control.reduced import MIN_MARGIN, disturbance_seen, largest_seen
from ..controllers import LQG, AdaptiveLQR, Controller, FiniteHorizonLQR, OpenLoop
from ..controllers.adaptive import WARMUPS, check_window
from ..controllers.lqg import NOISES as LQG_NOISES
from ..controllers.lqg import READINGS
from ..io.names import group_name_problem, path_name_problem
from ..plant.chain import Plant, bad_friction_body
from ..plant.integrator import MAX_SUBSTEPS_PER_SAMPLE, check_substeps
from ..plant.refined import INTERIOR_Q, MAX_ELEMENTS, refine
from ..plant.refined import READINGS as REFINE_READINGS
from ..sensing.sensors import PAIR_SIGNALS, observability_problem
from ..sim.simulate import NOISE_DISTRIBUTIONS, START_KINDS, NoiseSpec, Problem, check_run_size
from ..sim.truth import BitRockDrilling, Lumped, Refined, Truth
from .bitrock_spec import BitRockSpec, HookSpec
from .extra_controllers import PISpeedSpec, PythonSpec, TorqueFeedbackSpec
from .field_plant import DistributedPlantSpec, DriveSpec, InclinationSpec, SectionSpec, SideFrictionSpec
from .fields import MAX_SEED, NonNegFloat, PosFloat, PosFloatOrInf
from .friction_spec import (
    BIT,
    STAGE_KINDS,
    AnyFrictionSpec,
    FrictionSpec,
    FrictionStageSpec,
    SinusoidStageSpec,
)
from .sensing import SensorModelSpec, SensorsSpec
from .yamlfile import FILE_NAME, StrictModel

__all__ = ["Scenario", "PlantSpec", "FrictionSpec", "FrictionStageSpec", "SinusoidStageSpec", "STAGE_KINDS",
           "NoiseSpecModel", "CostSpec", "IntegratorSpec", "AdaptiveSpec", "LQGSpec", "LQRSpec", "OpenLoopSpec",
           "ControllerSpec", "SensorModelSpec", "SensorsSpec", "DistributedPlantSpec", "SectionSpec", "DriveSpec",
           "SideFrictionSpec", "InclinationSpec", "LeagueSpec", "BitRockSpec", "HookSpec"]

_TABLE1 = Plant()
#: an adaptive controller's window may be longer than the run only up to this many samples
SMALL_WINDOW = 10_000
#: a description becomes figure titles and file attributes: a paragraph, not a document [characters]
MAX_DESCRIPTION = 2000
_NOISE = NoiseSpec()
_PROBLEM_DEFAULTS = {f.name: f.default for f in dataclasses.fields(Problem)
                     if f.default is not dataclasses.MISSING}


def _defaults(cls) -> dict[str, Any]:
    """The keyword defaults of ``cls``'s constructor: the one place a controller's default lives."""
    return {k: p.default for k, p in inspect.signature(cls).parameters.items()
            if p.default is not inspect.Parameter.empty}


_ADAPTIVE, _LQG, _LQR = _defaults(AdaptiveLQR), _defaults(LQG), _defaults(FiniteHorizonLQR)



#: the lumped chain's kinds (plant.kind); ``distributed`` is the field string's
CHAIN_KINDS = ("lumped_chain", "refined_chain")


class PlantSpec(StrictModel):
    """The lumped chain with its DC motor (Section 2); defaults are Table 1. With ``kind:
    refined_chain`` the chain given is the controller's model and the plant simulated has its
    interior split into ``elements`` elements (Section 4.7, :mod:`drillctl.plant.refined`)."""

    kind: Literal[CHAIN_KINDS] = "lumped_chain"
    inertias: list[PosFloat] = Field(list(_TABLE1.inertias), min_length=2,
                                     description="I_0..I_{n-1} [kg m^2]")
    stiffness: list[PosFloat] = Field(list(_TABLE1.stiffness), description="k_1..k_{n-1} [N m/rad]")
    damping: list[NonNegFloat] = Field(list(_TABLE1.damping), description="c_1..c_{n-1} [N m s/rad]")
    R_DC: PosFloat = Field(_TABLE1.R_DC, description="armature resistance [Ohm]")
    L: PosFloat = Field(_TABLE1.L, description="armature inductance [H]")
    K_e: PosFloat = Field(_TABLE1.K_e, description="motor constant [N m/A]")
    u_max: PosFloat = Field(_TABLE1.u_max, description="voltage limit [V]")
    elements: Annotated[int, Field(ge=1, le=MAX_ELEMENTS)] = Field(
        1, description="refined_chain: elements of the interior string (1 = the model itself)")
    reading: Literal[REFINE_READINGS] = Field(
        "segments", description="refined_chain: segments (every spring split in m) or shaft (I1-k2-I2 "
                                "split, k1 and k3 kept); see docs/model.md")
    interior_q: Literal[INTERIOR_Q] = Field(
        "per_element", description="refined_chain: the interior nodes' entries of Q divided by m "
                                   "(per_element, the paper's words) or summing to the model's (normalised)")

    @model_validator(mode="after")
    def _chain(self):
        try:
            self.build()                                # Plant's own checks
        except ValueError as err:
            n = len(self.inertias)
            field = "stiffness" if len(self.stiffness) != n - 1 else "damping" if len(self.damping) != n - 1 else ""
            raise ValueError(f"{field}: {err}" if field else str(err)) from None
        defaults = {k: PlantSpec.model_fields[k].default for k in ("elements", "reading", "interior_q")}
        if self.kind == "lumped_chain" and any(getattr(self, k) != v for k, v in defaults.items()):
            raise ValueError("elements: elements, reading and interior_q need kind: refined_chain")
        if self.kind == "refined_chain":
            try:
                refine(self.build(), self.elements, self.reading, np.eye(2 * len(self.inertias) + 1), self.interior_q)
            except ValueError as err:
                raise ValueError(f"reading: {err}") from None
        return self

    def truth(self, drilling: bool) -> Truth:
        """What a run integrates: the chain, its refined string (Section 4.7), or the chain drilling
        under the bit–rock law (the schema takes it on the lumped chain only)."""
        if drilling:
            return BitRockDrilling()
        return Refined(self.elements, self.reading, self.interior_q) if self.kind == "refined_chain" else Lumped()

    def build(self) -> Plant:
        return Plant(inertias=tuple(self.inertias), stiffness=tuple(self.stiffness),
                     damping=tuple(self.damping), R_DC=self.R_DC, L=self.L, K_e=self.K_e,
                     u_max=self.u_max)


def _plant_kind(v: Any) -> str | None:
    """``distributed`` for a distributed string, the lumped chain's schema for its kinds (or none
    given), None (refused as one error) for any other kind."""
    kind = v.get("kind") if isinstance(v, dict) else getattr(v, "kind", None)
    return "distributed" if kind == "distributed" else "chain" if kind in (None, *CHAIN_KINDS) else None


AnyPlantSpec = Annotated[Union[Annotated[PlantSpec, Tag("chain")], Annotated[DistributedPlantSpec, Tag("distributed")]],
                         Discriminator(_plant_kind, custom_error_type="plant_kind", custom_error_message=(
                             "unknown kind: plant.kind is lumped_chain, refined_chain or distributed"))]


class NoiseSpecModel(StrictModel):
    """Zero-mean noise on every friction torque, drawn per sample and held (Section 4.2)."""

    variance: NonNegFloat = Field(_NOISE.variance, description="g [N^2 m^2]")
    distribution: Literal[NOISE_DISTRIBUTIONS] = _NOISE.distribution
    seed: Annotated[int, Field(ge=0, le=MAX_SEED)] = Field(_NOISE.seed, description="seed of the numpy Generator")


class CostSpec(StrictModel):
    """Weights of (23); Q also weighs Jx (44)."""

    Q_diag: list[NonNegFloat] | None = Field(
        None, description="diagonal of Q (2n+1 values); default 1 on angles and velocities, 0 on T_D (46)")
    R: PosFloat = Field(1e-4, description="control weight [1/V^2] (46)")


class LeagueSpec(StrictModel):
    """How the league ranks this scenario and how many runs each of its rows stands for."""

    rank_by: str = Field("Jx", pattern=r"^[A-Za-z][A-Za-z0-9_]*$",
                         description="the summary metric (lower is better) the league ranks this scenario's "
                                     "controllers by: Jx for the paper's cases, a field metric (Jw) for a field case")
    replicates: Annotated[int, Field(ge=1, le=1000)] = Field(
        1, description="runs per controller; above 1 each league row is the mean with its 95 % interval over "
                       "them, replicate r with noise.seed = r and noise.variance = noise_variance (for a chaotic "
                       "case, whose one run another CPU's last bits would move)")
    noise_variance: NonNegFloat = Field(
        0.0, description="the noise variance of the replicates [N^2 m^2] (0: the scenario's own noise, its seed "
                         "varied); a tiny one perturbs a noiseless case")


class IntegratorSpec(StrictModel):
    """Plant integrator (drillctl.plant.integrator)."""

    kind: Literal["hybrid_exponential"] = "hybrid_exponential"
    substeps: Annotated[int, Field(ge=1, le=MAX_SUBSTEPS_PER_SAMPLE)] = Field(_PROBLEM_DEFAULTS["substeps"],
                                                           description="sub-steps per sampling interval")


class AdaptiveSpec(StrictModel):
    """Adaptive LQR of Algorithms 1-2."""

    kind: Literal["adaptive"]
    name: str = "adaptive"
    n: Annotated[int, Field(ge=1, le=20)] = Field(_ADAPTIVE["n"], description="AR order")
    N: Annotated[int, Field(ge=2)] = Field(_ADAPTIVE["N"], description="window length [samples]; no longer than "
                                           f"the run, unless at most {SMALL_WINDOW}")
    N_min: Annotated[int, Field(ge=2)] = Field(_ADAPTIVE["N_min"], description="samples before the AR model is used")
    horizon: PosFloat = Field(_ADAPTIVE["horizon"], description="T_horizon [s]")
    cond_max: PosFloatOrInf = Field(_ADAPTIVE["cond_max"],
                                    description="lambda: lower the AR order while cond(H) > lambda")
    rho_max: PosFloatOrInf = Field(_ADAPTIVE["rho_max"],
                                   description="lower the AR order while the spectral radius of G exceeds this")
    warmup: Literal[WARMUPS] = Field(_ADAPTIVE["warmup"],
                                                       description="law applied before N_min samples")

    @model_validator(mode="after")
    def _window(self):
        try:
            check_window(self.n, self.N, self.N_min)
        except ValueError as err:
            raise ValueError(f"{'N_min' if str(err).startswith('N_min') else 'N'}: {err}") from None
        return self

    def build(self) -> Controller:
        return AdaptiveLQR(self.name, n=self.n, N=self.N, N_min=self.N_min, horizon=self.horizon,
                           cond_max=self.cond_max, rho_max=self.rho_max, warmup=self.warmup)


class LQGSpec(StrictModel):
    """LQG of Algorithm 3."""

    kind: Literal["lqg"]
    name: str = "lqg"
    V: PosFloat = Field(_LQG["V"], description="V of (47)")
    W: PosFloat = Field(_LQG["W"], description="W of (47), times the identity")
    reading: Literal[READINGS] = Field(
        _LQG["reading"], description="printed: W process / V measurement covariance as (43) is printed; "
                               "textbook: V through D_d as system noise, W as measurement noise")

    noise: Literal[LQG_NOISES] = Field(
        "auto", description="the filter's covariances: paper (V, W of (47)), sensors (the sensors' variances, "
        "issue #36), auto (the sensors' when the filter works on a modal truncation or is delay-aware)")

    def build(self) -> Controller:
        return LQG(self.name, V=self.V, W=self.W, reading=self.reading, noise=self.noise)


class LQRSpec(StrictModel):
    """Receding finite-horizon LQR without any disturbance model."""

    kind: Literal["lqr"]
    name: str = "lqr"
    horizon: PosFloat = Field(_LQR["horizon"], description="T_horizon [s]")

    def build(self) -> Controller:
        return FiniteHorizonLQR(self.name, horizon=self.horizon)


class OpenLoopSpec(StrictModel):
    """u = u_d."""

    kind: Literal["open_loop"]
    name: str = "open_loop"

    def build(self) -> Controller:
        return OpenLoop(self.name)


_CONTROLLER_MODELS = (AdaptiveSpec, LQGSpec, LQRSpec, OpenLoopSpec, PISpeedSpec, TorqueFeedbackSpec, PythonSpec)
ControllerSpec = Annotated[Union[_CONTROLLER_MODELS], Field(discriminator="kind")]
#: the ``kind`` of every controller spec
CONTROLLER_KINDS = tuple(typing.get_args(c.model_fields["kind"].annotation)[0] for c in _CONTROLLER_MODELS)


#: the plant of a scenario validated alone (to resolve ``body: bit`` before the friction)
_PLANT = TypeAdapter(AnyPlantSpec)



def _filter_problem(sensors, plant: Plant, bodies: tuple[int, ...], Ts: float) -> str:
    """Why the Kalman filter of the whole design model cannot be computed from the sensors ("" when
    it can): the PBH test passes, but the Riccati equation (43) with the sensors' covariances is too
    ill-conditioned to solve (modes the readings barely see: the top drive's speed and torque and the
    bit's torque on a field string, issue #36)."""
    from ..control.estimator import kalman_gain
    from ..plant.chain import discretise

    A, B, D = plant.matrices(bodies)
    disc = discretise(A, B, D, Ts)
    try:
        kalman_gain(disc.A_d, sensors.output_matrix(plant.n_bodies, plant), sensors.process_cov(disc.D_d),
                    sensors.noise_cov(plant))
    except (ValueError, np.linalg.LinAlgError):
        return (f"the Kalman filter of the whole design model cannot be computed from {list(sensors.measured)}: "
                "its Riccati equation is too ill-conditioned (modes these readings barely see)")
    return ""

class Scenario(StrictModel):
    """A drillctl scenario."""

    name: Annotated[str, Field(min_length=1, max_length=100, pattern=FILE_NAME)]
    description: str = Field("", max_length=MAX_DESCRIPTION)
    duration: PosFloat = Field(..., description="simulated time T [s]")
    omega_d: float = Field(10.0, allow_inf_nan=False, description="set-point speed [rad/s]")
    Ts: PosFloat = Field(0.005, description="sampling period [s]")
    start: Literal[START_KINDS] = Field("rest", description="where a run starts: at rest or at the operating point")
    plant: AnyPlantSpec = PlantSpec()
    friction: list[AnyFrictionSpec] = Field(..., min_length=1)
    noise: NoiseSpecModel = NoiseSpecModel()
    cost: CostSpec = CostSpec()
    integrator: IntegratorSpec = IntegratorSpec()
    league: LeagueSpec = Field(LeagueSpec(), description="how the league ranks this scenario (rank_by) and how many "
                               "replicates each of its rows stands for")
    controllers: list[ControllerSpec] = Field(..., min_length=1)
    sensors: SensorsSpec | None = Field(None, description="what the rig measures; none: the whole state "
                                        "and the disturbance, read off the plant")
    paper: dict[str, dict[str, float]] = Field(
        default_factory=dict, description="the paper's values per controller name, e.g. {adaptive: {Jx: 91.73}}")

    @model_validator(mode="before")
    @classmethod
    def _bit(cls, data: Any) -> Any:
        """Each friction's ``body: bit`` replaced by the index of the chain's last body, so that
        ``--set plant.model_elements=5`` moves the bit's friction with it; left as it is when the
        plant does not validate (its errors are then reported)."""
        frictions = data.get("friction") if isinstance(data, dict) else None
        if not isinstance(frictions, list) or not any(isinstance(f, dict) and f.get("body") == BIT for f in frictions):
            return data
        try:
            plant = _PLANT.validate_python(data.get("plant", {}))
        except ValueError:
            return data
        last = len(plant.inertias) - 1
        return {**data, "friction": [{**f, "body": last} if isinstance(f, dict) and f.get("body") == BIT else f
                                     for f in frictions]}

    @model_validator(mode="after")
    def _consistent(self):
        n = len(self.plant.inertias)
        bad = bad_friction_body([f.body for f in self.friction], n)
        if bad is not None:
            raise ValueError(f"friction.{bad[0]}.body: {bad[1]}")
        if self.cost.Q_diag is not None and len(self.cost.Q_diag) != 2 * n + 1:
            raise ValueError(f"cost.Q_diag: needs 2n+1 = {2 * n + 1} values for {n} bodies")
        names = [c.name for c in self.controllers]
        for j, name in enumerate(names):
            if why := group_name_problem(name) or path_name_problem(name):   # traces.h5's group, --set's key
                raise ValueError(f"controllers.{j}.name: {name!r} {why}; choose another name")
            if name in names[:j]:
                raise ValueError(f"controllers.{j}.name: {name!r} is taken by controllers.{names.index(name)}; "
                                 "controller names must be unique")
        steps = self.duration / self.Ts
        if abs(steps - round(steps)) > 1e-6:
            raise ValueError(f"duration: {self.duration} s is not a whole number of samples Ts = {self.Ts} s")
        try:
            check_run_size(self.duration, self.Ts, self.integrator.substeps)
        except ValueError as err:
            raise ValueError(f"duration: {err}") from None
        bits = [i for i, f in enumerate(self.friction) if isinstance(f, BitRockSpec)]
        if bits:
            self._check_bit_rock(bits, n)
        elif self.plant.kind == "distributed":
            self._check_distributed(n)
        else:
            try:
                check_substeps(self.plant.build(), [f.build() for f in self.friction], self.Ts,
                               self.integrator.substeps)
            except ValueError as err:
                raise ValueError(f"integrator.substeps: {err}") from None
        for i, c in enumerate(self.controllers):
            # the window's buffer is allocated whole (10^8 samples would hang): no longer than the run,
            # unless it is small (the paper's window on a short run simply never fills)
            if isinstance(c, AdaptiveSpec) and c.N > max(round(steps), SMALL_WINDOW):
                raise ValueError(f"controllers.{i}.N: the AR window of {c.N} samples is longer than the run "
                                 f"({round(steps)} samples of Ts = {self.Ts} s in {self.duration} s)")
            if hasattr(c, "horizon"):
                try:
                    horizon_steps(c.horizon, self.Ts)
                except ValueError as err:
                    raise ValueError(f"controllers.{i}.horizon: {err}") from None
        if self.sensors is not None:
            self._check_sensors(n, round(steps))
        self._check_paper(n, names)
        return self

    def _check_bit_rock(self, bits: list[int], n_bodies: int) -> None:
        """A bit-rock law: the one friction, on the last body, where it can run (its own check)."""
        i = bits[0]
        if len(self.friction) != 1:
            raise ValueError(f"friction.{i}: a bit_rock law is the scenario's one friction (for now)")
        if self.friction[i].body != n_bodies - 1:
            raise ValueError(f"friction.{i}.body: the bit is the last body, {n_bodies - 1}")
        bad = self.friction[i].check(self.omega_d, self.Ts, self.duration, n_bodies, self.plant.kind,
                                     self.sensors is not None)
        if bad is not None:
            raise ValueError(f"friction.{i}.{bad[0]}: {bad[1]}")

    def _check_distributed(self, n_bodies: int) -> None:
        """A distributed string: one friction, at the bit (the last body of the design model),
        Stribeck stages only; the set-point speed above the side friction's hold; no (25)
        estimate (its accelerometer would need the string's side friction)."""
        if len(self.friction) != 1 or self.friction[0].body != n_bodies - 1:
            raise ValueError(f"friction: a distributed string takes one friction, at the bit: body {n_bodies - 1} "
                             f"or body: bit (model_elements + 1 bodies; the side friction is plant.side_friction)")
        for j, st in enumerate(self.friction[0].stages):
            if st.kind != "stribeck":
                raise ValueError(f"friction.0.stages.{j}.kind: a distributed string takes the friction law (1) "
                                 "at the bit")
        sf = self.plant.side_friction
        try:
            self.plant.field().check_run_size(self.duration, self.Ts)
        except ValueError as err:
            raise ValueError(f"plant.{'dt' if self.plant.dt > 0 else 'cells'}: {err}") from None
        if self.plant.field().string.held_at(self.omega_d):
            raise ValueError(f"omega_d: {self.omega_d:g} rad/s is at or below plant.side_friction.omega_s = "
                             f"{sf.omega_s:g} rad/s: the side friction holds the string, no unique operating point")
        if self.sensors is not None and self.sensors.disturbance == "estimated":
            raise ValueError("sensors.disturbance: estimated is not available on a distributed string yet")

    def _built_sensors(self):
        return self.sensors.build(len(self.plant.inertias), self.Ts, distributed=self.plant.kind == "distributed")

    def _check_sensors(self, n_bodies: int, n_samples: int) -> None:
        bodies = [f.body for f in self.friction]
        try:
            self.sensors.check(n_bodies, n_samples, bodies, self.Ts)
        except ValueError as err:
            raise ValueError(f"sensors.{err}") from None
        sensors, plant = self._built_sensors(), self.plant.build()
        if not sensors.output_feedback(n_bodies):
            return
        choice = sensors.design_model
        if choice == "full":
            why = observability_problem(sensors, plant, tuple(bodies)) or _filter_problem(sensors, plant, tuple(bodies),
                                                                                          self.Ts)
            if why:
                best = largest_seen(plant, tuple(bodies), sensors.measured, sensors.output_matrix(n_bodies, plant),
                                sensors.nyquist(self.Ts))
                hint = ("" if best is None else f"; sensors.design_model: auto (or at most {best} flexible modes) "
                        "estimates what it can see")
                raise ValueError(f"sensors.measured: {why}{hint}")
            return
        best = largest_seen(plant, tuple(bodies), sensors.measured, sensors.output_matrix(n_bodies, plant),
                                sensors.nyquist(self.Ts))
        if best is None:
            raise ValueError(f"sensors.measured: no modal truncation of the design model is seen from "
                             f"{list(sensors.measured)} (not even the rigid rotation and the static mode: measure "
                             "an angle, e.g. phi0)")
        if choice != "auto" and choice > best:
            top = "" if choice <= n_bodies - 1 else f" (the design model has {n_bodies - 1})"
            raise ValueError(f"sensors.design_model: {choice} flexible modes{top} cannot be seen from "
                             f"{list(sensors.measured)}: the largest truncation it sees keeps {best} (every kept "
                             f"shape moves the measured bodies by at least {MIN_MARGIN:g} of its largest motion)")
        k = best if choice == "auto" else choice
        if sensors.disturbance == "observer" and not disturbance_seen(
                plant, tuple(bodies), sensors.output_matrix(n_bodies, plant), None if k == n_bodies - 1 else k,
                sensors.measured, sensors.nyquist(self.Ts)):
            raise ValueError(f"sensors.disturbance: observer: the bit's disturbance cannot be told from the "
                             f"string's motion in {list(sensors.measured)} (measure an angle, e.g. phi0)")

    def _check_paper(self, n_bodies: int, names: list[str]) -> None:
        known = numeric_metric_names(n_bodies)
        if self.league.rank_by not in known:
            raise ValueError(f"league.rank_by: {self.league.rank_by!r} is not a summary metric (known: "
                             f"{', '.join(known)})")
        for ctrl, values in self.paper.items():
            if ctrl not in names:
                raise ValueError(f"paper.{ctrl}: no controller named {ctrl!r} (the scenario has {names})")
            for metric in values:
                if metric not in known:
                    raise ValueError(f"paper.{ctrl}.{metric}: not a summary metric (known: {', '.join(known)})")

    def warnings(self) -> list[str]:
        """What is valid but probably not meant: printed by ``run`` and ``validate`` and stored
        with the run."""
        out = []
        for i, fr in enumerate(self.friction):
            for j, st in enumerate(getattr(fr, "stages", ())):
                where = f"friction.{i}.stages.{j}"
                if st.t_start >= self.duration:
                    out.append(f"{where}.t_start = {st.t_start:g} s is not before the end of the run "
                               f"({self.duration:g} s): the stage never acts")
                if st.kind != "stribeck":
                    continue
                if st.T_B < 0 or st.T_C < 0:
                    out.append(f"{where}: a negative friction torque (T_C = {st.T_C:g}, T_B = {st.T_B:g} N m)")
                elif st.T_B < st.T_C:
                    out.append(f"{where}: T_B = {st.T_B:g} < T_C = {st.T_C:g} N m: the static torque is "
                               "below the Coulomb torque (no Stribeck drop)")
        if self.plant.kind == "distributed":
            from ..plant.distributed import field_reference

            fs = self.plant.field()
            ref = field_reference(fs, self.omega_d, (self.friction[0].stages[0].build(),), ())
            law, w, h = self.friction[0].stages[0].build(), self.omega_d, 1e-6 * max(abs(self.omega_d), 1.0)
            if self.plant.bit_inertia == 0 and law.torque(w + h) < law.torque(w - h):
                out.append("plant.bit_inertia = 0 under a bit law that weakens with speed at omega_d: the bit node "
                           "is half a cell, and the grid's highest mode may grow (results then follow plant.cells); "
                           "give the bit an inertia of its own (docs/model.md, section 15)")
            if abs(ref.u_d) > fs.drive.u_max:
                out.append(f"plant.drive.u_max = {fs.drive.u_max:g} is below the {ref.u_d:.4g} the operating point "
                           f"needs at omega_d = {self.omega_d:g} rad/s: every controller saturates")
        if self.sensors is not None:
            measured = self.sensors.signals(len(self.plant.inertias))
            for sig in self.sensors.models:
                if sig not in measured and sig not in PAIR_SIGNALS:
                    out.append(f"sensors.models.{sig}: {sig} is not measured (sensors.measured): its sensor "
                               "is not used")
        for i, c in enumerate(self.controllers):
            if hasattr(c, "horizon") and c.horizon < self.Ts:
                out.append(f"controllers.{i}.horizon = {c.horizon:g} s is shorter than Ts = {self.Ts:g} s: "
                           "taken as one step")
        return out

    # ---- to core objects --------------------------------------------------------------
    def Q(self) -> np.ndarray:
        """Q of (23), also the weight of Jx (44): ``cost.Q_diag``, or (46) diag(I_2n, 0)."""
        n = len(self.plant.inertias)
        diag = self.cost.Q_diag if self.cost.Q_diag is not None else [1.0] * (2 * n) + [0.0]
        return np.diag(np.asarray(diag, dtype=float))

    def to_problem(self) -> Problem:
        noise = NoiseSpec(self.noise.variance, self.noise.distribution, self.noise.seed)
        return Problem(plant=self.plant.build(), frictions=tuple(f.build() for f in self.friction),
                       omega_d=self.omega_d, Ts=self.Ts, duration=self.duration, Q=self.Q(), R=self.cost.R,
                       noise=noise, substeps=self.integrator.substeps, start=self.start,
                       sensors=None if self.sensors is None else self._built_sensors(),
                       truth=self.plant.truth(any(isinstance(f, BitRockSpec) for f in self.friction)))

    def build_controllers(self) -> list[Controller]:
        return [c.build(f"controllers.{i}") if c.kind == "python" else c.build()
                for i, c in enumerate(self.controllers)]

    def to_yaml(self) -> str:
        return yaml.safe_dump(self.model_dump(mode="json"), sort_keys=False)


