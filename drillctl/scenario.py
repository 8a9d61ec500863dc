"""Scenario files: YAML validated by a pydantic schema, turned into core objects.

A scenario names everything a run needs; models and controllers are chosen by an explicit
``kind``. Unknown keys and wrong types are errors that name the file, the key path and the
problem (:class:`ScenarioError`).
"""
from __future__ import annotations

import copy
import json
from pathlib import Path
from typing import Annotated, Any, Literal, Union

import numpy as np
import yaml
from pydantic import BaseModel, ConfigDict, Field, ValidationError, field_validator, model_validator

from .controllers import AdaptiveLQR, LQG, Controller, FiniteHorizonLQR, OpenLoop
from .core.friction import FrictionLaw, FrictionSchedule
from .core.plant import Plant
from .core.simulate import NoiseSpec, Problem

__all__ = ["Scenario", "ScenarioError", "load_scenario", "parse_scenario", "apply_overrides",
           "set_field", "json_schema"]

_TABLE1 = Plant()


class ScenarioError(Exception):
    """A scenario that cannot be loaded; ``str()`` is a message for the user."""


class _Model(BaseModel):
    model_config = ConfigDict(extra="forbid", frozen=True)


PosFloat = Annotated[float, Field(gt=0, allow_inf_nan=False)]
NonNegFloat = Annotated[float, Field(ge=0, allow_inf_nan=False)]
PosFloatOrInf = Annotated[float, Field(gt=0)]   # .inf allowed (switches a guard off), NaN is not


class PlantSpec(_Model):
    """The lumped chain with its DC motor (Section 2); defaults are Table 1."""

    kind: Literal["lumped_chain"] = "lumped_chain"
    inertias: list[PosFloat] = Field(list(_TABLE1.inertias), min_length=2,
                                     description="I_0..I_{n-1} [kg m^2]")
    stiffness: list[PosFloat] = Field(list(_TABLE1.stiffness), description="k_1..k_{n-1} [N m/rad]")
    damping: list[NonNegFloat] = Field(list(_TABLE1.damping), description="c_1..c_{n-1} [N m s/rad]")
    R_DC: PosFloat = Field(_TABLE1.R_DC, description="armature resistance [Ohm]")
    L: PosFloat = Field(_TABLE1.L, description="armature inductance [H]")
    K_e: PosFloat = Field(_TABLE1.K_e, description="motor constant [N m/A]")
    u_max: PosFloat = Field(_TABLE1.u_max, description="voltage limit [V]")

    @model_validator(mode="after")
    def _chain(self):
        n = len(self.inertias)
        if len(self.stiffness) != n - 1 or len(self.damping) != n - 1:
            raise ValueError(f"{n} inertias need {n - 1} stiffness and {n - 1} damping values")
        return self

    def build(self) -> Plant:
        return Plant(inertias=tuple(self.inertias), stiffness=tuple(self.stiffness),
                     damping=tuple(self.damping), R_DC=self.R_DC, L=self.L, K_e=self.K_e,
                     u_max=self.u_max)


class FrictionStageSpec(_Model):
    """One stage of the friction law (1), active from ``t_start`` until the next stage."""

    t_start: NonNegFloat = Field(0.0, description="start of the stage [s]")
    kind: Literal["stribeck"] = "stribeck"
    T_C: float = Field(..., allow_inf_nan=False, description="Coulomb torque [N m]")
    T_B: float = Field(..., allow_inf_nan=False, description="static torque [N m]")
    c_v: NonNegFloat = Field(..., description="Stribeck steepness [s/rad]")
    f_T: NonNegFloat = Field(..., description="viscous coefficient [N m s/rad]")
    phi_c: PosFloat = Field(..., description="half-width of the sticking band [rad/s]")

    def build(self) -> FrictionLaw:
        return FrictionLaw(T_C=self.T_C, T_B=self.T_B, c_v=self.c_v, f_T=self.f_T, phi_c=self.phi_c)


class FrictionSpec(_Model):
    """A friction torque on one body, switched in time between stages."""

    body: Annotated[int, Field(ge=0)] = Field(..., description="index of the body (0 = motor side)")
    stages: list[FrictionStageSpec] = Field(..., min_length=1)

    @model_validator(mode="after")
    def _stages(self):
        ts = [s.t_start for s in self.stages]
        if ts[0] != 0.0:
            raise ValueError("the first stage must start at t_start = 0")
        if any(b <= a for a, b in zip(ts, ts[1:])):
            raise ValueError("stage t_start values must increase strictly")
        return self

    def build(self) -> FrictionSchedule:
        return FrictionSchedule(body=self.body, t_starts=tuple(s.t_start for s in self.stages),
                                laws=tuple(s.build() for s in self.stages))


class NoiseSpecModel(_Model):
    """Zero-mean noise on every friction torque, drawn per sample and held (Section 4.2)."""

    variance: NonNegFloat = Field(0.0, description="g [N^2 m^2]")
    distribution: Literal["uniform", "gaussian"] = "uniform"
    seed: Annotated[int, Field(ge=0)] = Field(0, description="seed of the numpy Generator")


class CostSpec(_Model):
    """Weights of (23); Q also weighs Jx (44)."""

    Q_diag: list[NonNegFloat] | None = Field(
        None, description="diagonal of Q (2n+1 values); default 1 on angles and velocities, 0 on T_D (46)")
    R: PosFloat = Field(1e-4, description="control weight [1/V^2] (46)")


class IntegratorSpec(_Model):
    """Plant integrator (drillctl.core.integrator)."""

    kind: Literal["hybrid_exponential"] = "hybrid_exponential"
    substeps: Annotated[int, Field(ge=1, le=1000)] = Field(5, description="sub-steps per sampling interval")


class AdaptiveSpec(_Model):
    """Adaptive LQR of Algorithms 1-2."""

    kind: Literal["adaptive"]
    name: str = "adaptive"
    n: Annotated[int, Field(ge=1, le=20)] = Field(3, description="AR order")
    N: Annotated[int, Field(ge=2)] = Field(220, description="window length [samples]")
    N_min: Annotated[int, Field(ge=2)] = Field(40, description="samples before the AR model is used")
    horizon: PosFloat = Field(1.5, description="T_horizon [s]")
    cond_max: PosFloatOrInf = Field(1e8, description="lambda: lower the AR order while cond(H) > lambda")
    rho_max: PosFloatOrInf = Field(1.0, description="lower the AR order while the spectral radius of G exceeds this")
    warmup: Literal["lqr", "open_loop", "hold"] = Field("lqr", description="law applied before N_min samples")

    @model_validator(mode="after")
    def _window(self):
        if self.N < self.n + 1:
            raise ValueError(f"N = {self.N} must be >= n + 1 = {self.n + 1} (39)")
        if not self.n < self.N_min <= self.N:
            raise ValueError(f"N_min = {self.N_min} must satisfy n < N_min <= N")
        return self

    def build(self) -> Controller:
        return AdaptiveLQR(self.name, n=self.n, N=self.N, N_min=self.N_min, horizon=self.horizon,
                           cond_max=self.cond_max, rho_max=self.rho_max, warmup=self.warmup)


class LQGSpec(_Model):
    """LQG of Algorithm 3."""

    kind: Literal["lqg"]
    name: str = "lqg"
    V: PosFloat = Field(1.0, description="V of (47)")
    W: PosFloat = Field(5.5, description="W of (47), times the identity")
    reading: Literal["printed", "textbook"] = Field(
        "printed", description="printed: W process / V measurement covariance as (43) is printed; "
                               "textbook: V through D_d as system noise, W as measurement noise")

    def build(self) -> Controller:
        return LQG(self.name, V=self.V, W=self.W, reading=self.reading)


class LQRSpec(_Model):
    """Receding finite-horizon LQR without any disturbance model."""

    kind: Literal["lqr"]
    name: str = "lqr"
    horizon: PosFloat = Field(1.5, description="T_horizon [s]")

    def build(self) -> Controller:
        return FiniteHorizonLQR(self.name, horizon=self.horizon)


class OpenLoopSpec(_Model):
    """u = u_d."""

    kind: Literal["open_loop"]
    name: str = "open_loop"

    def build(self) -> Controller:
        return OpenLoop(self.name)


ControllerSpec = Annotated[Union[AdaptiveSpec, LQGSpec, LQRSpec, OpenLoopSpec], Field(discriminator="kind")]


class Scenario(_Model):
    """A drillctl scenario."""

    name: Annotated[str, Field(min_length=1, pattern=r"^[A-Za-z0-9_.-]+$")]
    description: str = ""
    duration: PosFloat = Field(..., description="simulated time T [s]")
    omega_d: float = Field(10.0, allow_inf_nan=False, description="set-point speed [rad/s]")
    Ts: PosFloat = Field(0.005, description="sampling period [s]")
    plant: PlantSpec = PlantSpec()
    friction: list[FrictionSpec] = Field(..., min_length=1)
    noise: NoiseSpecModel = NoiseSpecModel()
    cost: CostSpec = CostSpec()
    integrator: IntegratorSpec = IntegratorSpec()
    controllers: list[ControllerSpec] = Field(..., min_length=1)
    paper: dict[str, dict[str, float]] = Field(
        default_factory=dict, description="the paper's values per controller name, e.g. {adaptive: {Jx: 91.73}}")

    @model_validator(mode="after")
    def _consistent(self):
        n = len(self.plant.inertias)
        bodies = [f.body for f in self.friction]
        for b in bodies:
            if b >= n:
                raise ValueError(f"friction body {b} is not in the chain of {n} bodies")
        if len(set(bodies)) != len(bodies):
            raise ValueError("at most one friction per body")
        if self.cost.Q_diag is not None and len(self.cost.Q_diag) != 2 * n + 1:
            raise ValueError(f"cost.Q_diag needs 2n+1 = {2 * n + 1} values for {n} bodies")
        names = [c.name for c in self.controllers]
        if len(set(names)) != len(names):
            raise ValueError(f"controller names must be unique, got {names}")
        steps = self.duration / self.Ts
        if abs(steps - round(steps)) > 1e-6:
            raise ValueError(f"duration {self.duration} s is not a whole number of samples Ts = {self.Ts} s")
        return self

    # ---- to core objects --------------------------------------------------------------
    def Q(self) -> np.ndarray:
        n = len(self.plant.inertias)
        diag = self.cost.Q_diag if self.cost.Q_diag is not None else [1.0] * (2 * n) + [0.0]
        return np.diag(np.asarray(diag, dtype=float))

    def to_problem(self) -> Problem:
        return Problem(plant=self.plant.build(), frictions=tuple(f.build() for f in self.friction),
                       omega_d=self.omega_d, Ts=self.Ts, duration=self.duration, Q=self.Q(),
                       R=self.cost.R, noise=NoiseSpec(self.noise.variance, self.noise.distribution,
                                                      self.noise.seed),
                       substeps=self.integrator.substeps)

    def build_controllers(self) -> list[Controller]:
        return [c.build() for c in self.controllers]

    def to_yaml(self) -> str:
        return yaml.safe_dump(self.model_dump(mode="json"), sort_keys=False)


# ---- loading ------------------------------------------------------------------------------
def _format_errors(source: str, err: ValidationError) -> str:
    lines = [f"{source}: invalid scenario"]
    for e in err.errors():
        loc = ".".join(str(p) for p in e["loc"]) or "(top level)"
        msg = e["msg"]
        if e["type"] == "extra_forbidden":
            msg = "unknown key"
        lines.append(f"  {loc}: {msg}")
    return "\n".join(lines)


def parse_scenario(data: Any, source: str = "<scenario>") -> Scenario:
    """Validate a mapping as a scenario; raises ScenarioError naming ``source`` and the key."""
    if not isinstance(data, dict):
        raise ScenarioError(f"{source}: a scenario must be a mapping of keys, got {type(data).__name__}")
    try:
        return Scenario.model_validate(data)
    except ValidationError as err:
        raise ScenarioError(_format_errors(source, err)) from None


def read_yaml(path: str | Path) -> Any:
    path = Path(path)
    try:
        text = path.read_text()
    except OSError as err:
        raise ScenarioError(f"{path}: cannot read: {err.strerror or err}") from None
    try:
        return yaml.safe_load(text)
    except yaml.YAMLError as err:
        mark = getattr(err, "problem_mark", None)
        where = f" (line {mark.line + 1}, column {mark.column + 1})" if mark else ""
        raise ScenarioError(f"{path}: not valid YAML{where}: {getattr(err, 'problem', err)}") from None


def apply_overrides(data: dict, overrides: list[str], source: str = "<scenario>") -> dict:
    """Apply ``path.to.key=value`` overrides; the value is read as YAML (``1e-3``, ``[1, 2]``,
    ``true``). List items are addressed by index or, for lists of named items, by name
    (``controllers.adaptive.n=2``). Missing intermediate mappings are created; the result is
    validated by the caller like any scenario."""
    data = copy.deepcopy(data)
    for item in overrides:
        if "=" not in item:
            raise ScenarioError(f"--set {item!r}: expected path.to.key=value")
        path, raw = item.split("=", 1)
        if not all(path.strip().split(".")):
            raise ScenarioError(f"--set {item!r}: empty key in path {path!r}")
        try:
            value = yaml.safe_load(raw)
        except yaml.YAMLError:
            raise ScenarioError(f"--set {item!r}: value is not valid YAML") from None
        set_field(data, path.strip(), value, source)
    return data


def set_field(data: Any, path: str, value: Any, source: str = "<scenario>", label: str = "--set") -> None:
    """Set the dotted ``path`` of ``data`` to ``value`` in place (no YAML parsing of the value);
    list items by index or by name as in :func:`apply_overrides`. Raises ScenarioError naming
    ``source``, ``label`` (what set the path, e.g. ``--set`` or a sweep file's key) and the part
    of the path that does not resolve."""
    keys = path.split(".")
    if not all(keys):
        raise ScenarioError(f"{source}: {label}: empty key in path {path!r}")
    node: Any = data
    for depth, key in enumerate(keys):
        last = depth == len(keys) - 1
        where = ".".join(keys[:depth + 1])
        if isinstance(node, list):
            idx = _list_index(node, key)
            if idx is None:
                raise ScenarioError(f"{source}: {label} {where}: no list item {key!r} "
                                    f"(use an index 0..{len(node) - 1} or an item's name)")
            if last:
                node[idx] = value
            else:
                node = node[idx]
        elif isinstance(node, dict):
            if last:
                node[key] = value
            else:
                if key not in node or node[key] is None:
                    node[key] = {}
                node = node[key]
        else:
            raise ScenarioError(f"{source}: {label} {where}: {'.'.join(keys[:depth])} is a "
                                f"{type(node).__name__}, not a mapping or list")


def _list_index(node: list, key: str) -> int | None:
    if key.lstrip("-").isdigit():
        i = int(key)
        return i if -len(node) <= i < len(node) else None
    for i, item in enumerate(node):
        if isinstance(item, dict) and item.get("name") == key:
            return i
    return None


def load_scenario(path: str | Path, overrides: list[str] | None = None) -> Scenario:
    """Read, override and validate a scenario file."""
    data = read_yaml(path)
    if not isinstance(data, dict):
        raise ScenarioError(f"{path}: a scenario must be a mapping of keys")
    if overrides:
        data = apply_overrides(data, overrides, str(path))
    return parse_scenario(data, str(path))


def json_schema() -> str:
    """The JSON Schema of a scenario file."""
    return json.dumps(Scenario.model_json_schema(), indent=2)
