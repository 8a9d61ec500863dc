"""The scenario's friction entries: a schedule of stages of the friction law (1) or of a
sinusoidal torque on one body (``body: bit`` naming the last body the controllers model), or the
bit-rock law (:mod:`.bitrock_spec`), told apart by ``kind``."""
from __future__ import annotations

from typing import Annotated, Any, Literal, Union

from pydantic import BeforeValidator, Discriminator, Field, Tag, model_validator

from ..plant.friction import FrictionLaw, FrictionSchedule, Sinusoid, bad_stage_start
from .bitrock_spec import BitRockSpec
from .fields import NonNegFloat, PosFloat
from .yamlfile import StrictModel, did_you_mean

__all__ = ["FrictionStageSpec", "SinusoidStageSpec", "StageSpec", "STAGE_KINDS", "BIT", "FrictionSpec",
           "FRICTION_KINDS", "AnyFrictionSpec"]


class FrictionStageSpec(StrictModel):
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


class SinusoidStageSpec(StrictModel):
    """A torque a sin(2 pi f t + phase) in place of the friction law, active from ``t_start``
    (Section 4.5); measured like a friction torque, with mean 0 at the operating point."""

    t_start: NonNegFloat = Field(0.0, description="start of the stage [s]")
    kind: Literal["sinusoid"]
    amplitude: float = Field(..., allow_inf_nan=False, description="a [N m]")
    frequency: PosFloat = Field(..., description="f [Hz]")
    phase: float = Field(0.0, allow_inf_nan=False, description="phase at t = 0 [rad]")

    def build(self) -> Sinusoid:
        return Sinusoid(amplitude=self.amplitude, frequency=self.frequency, phase=self.phase)


def _stage_kind(v: Any) -> str:
    """The stage's ``kind``; a stage without one is the friction law (1)."""
    return v.get("kind", "stribeck") if isinstance(v, dict) else getattr(v, "kind", "stribeck")


#: the ``kind`` of every friction stage
STAGE_KINDS = ("stribeck", "sinusoid")
StageSpec = Annotated[Union[Annotated[FrictionStageSpec, Tag("stribeck")],
                            Annotated[SinusoidStageSpec, Tag("sinusoid")]],
                     Discriminator(_stage_kind, custom_error_type="stage_kind",
                                   custom_error_message="Input should be 'stribeck' (the default) or 'sinusoid'",
                                   custom_error_context={"expected_tags": ", ".join(map(repr, STAGE_KINDS))})]


#: ``body: bit``: the last body of the chain the controllers model, whatever the plant's count
BIT = "bit"


def _body(v: Any) -> Any:
    """A friction's body as given: an index >= 0 or ``bit``; anything else is one error (not
    one per member of the union)."""
    if isinstance(v, int) and not isinstance(v, bool) and v >= 0 or v == BIT:
        return v
    if isinstance(v, str):
        raise ValueError(f"{v!r} is not a body{did_you_mean(v, [BIT])}: give its index, a valid integer "
                         "(0 = motor side, unquoted), or bit")
    raise ValueError(f"{v!r} is not a body: give its index, a valid integer >= 0 (0 = motor side), or bit")


class FrictionSpec(StrictModel):
    """A friction torque on one body, switched in time between stages."""

    body: Annotated[Union[Annotated[int, Field(ge=0)], Literal["bit"]], BeforeValidator(_body)] = Field(
        ..., description="index of the body (0 = motor side), or bit: the last body of the chain the controllers "
                         "model (model_elements on a distributed string), resolved to its index")
    stages: list[StageSpec] = Field(..., min_length=1)

    @model_validator(mode="after")
    def _stages(self):
        bad = bad_stage_start([s.t_start for s in self.stages])
        if bad is not None:
            raise ValueError(f"stages.{bad[0]}.t_start: {bad[1]}")
        return self

    def build(self) -> FrictionSchedule:
        return FrictionSchedule(body=self.body, t_starts=tuple(s.t_start for s in self.stages),
                                laws=tuple(s.build() for s in self.stages))


def _friction_kind(v: Any) -> str | None:
    """``bit_rock`` for the bit-rock law, a friction schedule without a ``kind`` (its stages carry
    the kinds), None (refused as one error, not the schedule's) for any other kind."""
    kind = v.get("kind") if isinstance(v, dict) else getattr(v, "kind", None)
    return "bit_rock" if kind == "bit_rock" else "schedule" if kind is None else None


#: the tags of the friction entries' union (a friction schedule, the bit-rock law)
FRICTION_KINDS = ("schedule", "bit_rock")
AnyFrictionSpec = Annotated[Union[Annotated[FrictionSpec, Tag("schedule")], Annotated[BitRockSpec, Tag("bit_rock")]],
                            Discriminator(_friction_kind, custom_error_type="friction_kind",
                                          custom_error_message="unknown kind: a friction entry is a schedule (body "
                                          "and stages, no kind) or kind: bit_rock")]
