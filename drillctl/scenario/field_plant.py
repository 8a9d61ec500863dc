"""``plant: {kind: distributed}`` of a scenario (issue #27): a field-scale string, its sections,
side friction, top drive and design model; it builds :class:`drillctl.plant.distributed.FieldString`."""
from __future__ import annotations

from typing import Annotated, Literal

from pydantic import Field, model_validator

from ..plant.chain import Plant
from ..plant.distributed import DistributedString, Drive, FieldString, Inclination, Section, SideFriction
from ..sim.truth import Field as StringTruth
from .fields import NonNegFloat, PosFloat
from .yamlfile import StrictModel

__all__ = ["SectionSpec", "InclinationSpec", "SideFrictionSpec", "DriveSpec", "DistributedPlantSpec"]

_TABLE1 = Plant()


class SectionSpec(StrictModel):
    """A length of uniform tube of the string (drill pipe, a collar), top down."""

    name: str = Field("", max_length=100, description="what it is (pipe, collar, ...): a label only")
    length: PosFloat = Field(..., description="[m]")
    od: PosFloat = Field(..., description="outer diameter [m]")
    id: NonNegFloat = Field(..., description="inner diameter [m], below od")
    G: PosFloat = Field(..., description="shear modulus [Pa]")
    rho: PosFloat = Field(..., description="density [kg/m^3]")

    def build(self) -> Section:
        return Section(length=self.length, od=self.od, id=self.id, G=self.G, rho=self.rho)


class InclinationSpec(StrictModel):
    """The hole's inclination against measured depth, linear between the points."""

    md: list[NonNegFloat] = Field([0.0], min_length=1, description="measured depths [m], from 0, increasing")
    degrees: list[Annotated[float, Field(ge=0, le=180, allow_inf_nan=False)]] = Field(
        [0.0], min_length=1, description="inclination at each depth [deg], 0 vertical")

    def build(self) -> Inclination:
        return Inclination(md=tuple(self.md), degrees=tuple(self.degrees))


class SideFrictionSpec(StrictModel):
    """The Coulomb side friction of Aarsnes & Shor (2018): mu g sin(theta) rho A r_o per metre."""

    mu: NonNegFloat = Field(0.0, description="static friction coefficient")
    ratio: Annotated[float, Field(ge=0, le=1, allow_inf_nan=False)] = Field(
        1.0, description="dynamic / static friction")
    omega_s: PosFloat = Field(0.1, description="speed below which the friction holds [rad/s]")
    inclination: InclinationSpec = Field(InclinationSpec(), description="the hole's profile; vertical by default")

    def build(self) -> SideFriction:
        return SideFriction(mu=self.mu, ratio=self.ratio, omega_s=self.omega_s, inclination=self.inclination.build())


class DriveSpec(StrictModel):
    """The top drive's motor: a torque drive (its command u in N m, followed with a lag) or the
    paper's DC motor (the voltage u)."""

    kind: Literal["torque", "dc_motor"] = Field("torque", description="torque: a torque drive; dc_motor: "
                                                "the paper's DC motor")
    u_max: PosFloat = Field(..., description="torque limit [N m] (dc_motor: voltage limit [V])")
    lag: PosFloat = Field(0.005, description="torque: the drive's first-order lag [s]")
    R_DC: PosFloat = Field(_TABLE1.R_DC, description="dc_motor: armature resistance [Ohm]")
    L: PosFloat = Field(_TABLE1.L, description="dc_motor: armature inductance [H]")
    K_e: PosFloat = Field(_TABLE1.K_e, description="dc_motor: motor constant [N m/A]")

    @model_validator(mode="after")
    def _relevant(self):
        # a setting the kind does not use, given a value of its own (its default, as a resolved
        # scenario writes it back, is fine)
        unused = {"torque": ("R_DC", "L", "K_e"), "dc_motor": ("lag",)}[self.kind]
        given = [k for k in unused if getattr(self, k) != type(self).model_fields[k].default]
        if given:
            raise ValueError(f"{given[0]}: not a setting of a {self.kind} drive")
        return self

    def build(self) -> Drive:
        if self.kind == "torque":
            return Drive.torque(lag=self.lag, u_max=self.u_max)
        return Drive.dc_motor(R=self.R_DC, L=self.L, K_e=self.K_e, u_max=self.u_max)


#: the field strings built so far, by their spec's JSON (:meth:`DistributedPlantSpec.field`)
_FIELDS: dict[str, FieldString] = {}


class DistributedPlantSpec(StrictModel):
    """A field-scale string (issue #27, drillctl.plant.distributed): the torsional wave equation of
    its sections, discretised into ``cells`` cells, with distributed damping, the side friction of
    an inclined hole and a top drive; the controllers are designed on the same string lumped into
    ``model_elements`` elements and measure it at the nodes nearest that model's bodies."""

    kind: Literal["distributed"] = Field(..., description="selects the distributed string")
    sections: list[SectionSpec] = Field(..., min_length=1, description="top down")
    top_inertia: PosFloat = Field(..., description="the top drive's inertia [kg m^2]")
    bit_inertia: NonNegFloat = Field(0.0, description="a lumped inertia at the bit [kg m^2]")
    cells: Annotated[int, Field(ge=1, le=20_000)] = Field(500, description="cells of the discretisation")
    damping: NonNegFloat = Field(0.0, description="distributed viscous damping [N m s/rad per m]")
    side_friction: SideFrictionSpec = Field(SideFrictionSpec(), description="the Coulomb side friction; none "
                                            "by default (mu = 0)")
    drive: DriveSpec = Field(..., description="the top drive's motor")
    model_elements: Annotated[int, Field(ge=1, le=200)] = Field(
        10, description="elements of the controllers' design model (model_elements + 1 bodies)")
    dt: NonNegFloat = Field(0.0, description="the string's largest time step [s] (each sampling period is split "
                            "into equal steps no longer than it); 0: 90 % of the stable step")

    @model_validator(mode="after")
    def _string(self):
        for i, sec in enumerate(self.sections):
            try:
                sec.build()
            except ValueError as err:
                raise ValueError(f"sections.{i}: {err}") from None
        try:
            self.side_friction.inclination.build()
        except ValueError as err:
            raise ValueError(f"side_friction.inclination: {err}") from None
        try:
            fs = self.field()
        except ValueError as err:
            key = "model_elements" if "model_elements" in str(err) or "design model" in str(err) else "cells"
            raise ValueError(f"{key}: {err}") from None
        if self.dt > 0:
            try:
                fs.integrator()
            except ValueError as err:
                raise ValueError(f"dt: {err}") from None
        else:
            wave, motor = fs.string.stable_step(), fs.drive.stable_step(fs.string.chain()["inertia"][0])
            if motor < 0.01 * wave:
                raise ValueError(f"drive: the DC motor's stability condition dt < 2 I_top R_DC / K_e^2 = {motor:.3g} s "
                                 f"is over 100 times below the string's ({wave:.3g} s): its back-emf K_e^2/R_DC "
                                 "would need that many steps; a torque drive, or a larger R_DC / smaller K_e")
        return self

    def field(self) -> FieldString:
        """The field string this spec describes, built once per distinct spec: validation, the
        warnings, the problem and the loop share it (with the chain and the eigen-solve it
        caches). Keyed by the spec's JSON, so a changed copy gets its own."""
        key = self.model_dump_json()
        hit = _FIELDS.get(key)
        if hit is None:
            string = DistributedString(sections=tuple(s.build() for s in self.sections), top_inertia=self.top_inertia,
                                       cells=self.cells, damping=self.damping, side=self.side_friction.build(),
                                       bit_inertia=self.bit_inertia)
            hit = FieldString(string, self.drive.build(), model_elements=self.model_elements, dt=self.dt)
            while len(_FIELDS) >= 8:                        # a sweep's points: the last few specs
                _FIELDS.pop(next(iter(_FIELDS)))
            _FIELDS[key] = hit
        return hit

    @property
    def n_bodies(self) -> int:
        return self.model_elements + 1

    @property
    def inertias(self) -> list[float]:
        """The design model's inertias [kg m^2] (one per body)."""
        return list(self.build().inertias)

    def build(self) -> Plant:
        """The design model."""
        return self.field().model_plant()

    def truth(self, drilling: bool) -> StringTruth:
        """What a run integrates: this string (the schema takes no bit–rock law on it)."""
        return StringTruth(self.field())
