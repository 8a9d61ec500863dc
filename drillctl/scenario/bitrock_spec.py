"""``friction: [{kind: bit_rock, ...}]`` of a scenario (issue #37): the bit drills under the
bit–rock law of Richard, Germay & Detournay (2007) with its axial motion; it builds
:class:`drillctl.plant.bitrock.BitRock`. Why a friction entry and not a plant section: it takes
the place of the friction law on the bit body (the torque the controllers see as disturbance is
its TOB, as before), and the chain and its motor stay the plant they were."""
from __future__ import annotations

from typing import Annotated, Literal

from pydantic import Field, model_validator

from ..plant.bitrock import HOOK_KINDS, BitRock, BitRockLaw, Hook
from ..plant.friction import FrictionSchedule
from ..sim.simulate import check_run_size
from .fields import NonNegFloat, PosFloat
from .yamlfile import StrictModel

__all__ = ["BitRockSpec", "HookSpec"]


class HookSpec(StrictModel):
    """The hook's boundary condition on the axial motion."""

    kind: Literal[HOOK_KINDS] = Field(..., description="load: a constant force on the bit; rop: the top "
                                      "moves at a set rate of penetration and pulls the bit through a spring")
    wob: NonNegFloat = Field(0.0, description="load: the force on the bit, weight of the BHA less hook load [N]")
    rop: NonNegFloat = Field(0.0, description="rop: the top's speed [m/s]")
    stiffness: NonNegFloat = Field(0.0, description="rop: axial stiffness between the top and the bit [N/m]")

    def build(self) -> Hook:
        return Hook(kind=self.kind, wob=self.wob, rop=self.rop, stiffness=self.stiffness)


class BitRockSpec(StrictModel):
    """The bit–rock interaction of Richard, Germay & Detournay (2007) on one body: cutting
    (zeta a epsilon d, a^2 epsilon d / 2) and wear-flat contact (a ell sigma, mu gamma a W_f / 2)
    with the depth of cut d = n (U(t) - U(t - t_n)), the bit's axial motion under the hook."""

    kind: Literal["bit_rock"] = Field(..., description="selects the bit-rock law of drillctl/plant/bitrock.py "
                                      "in place of a friction schedule")
    body: Annotated[int, Field(ge=0)] = Field(..., description="index of the bit body (0 = motor side)")
    a: PosFloat = Field(..., description="bit radius [m]")
    epsilon: NonNegFloat = Field(..., description="intrinsic specific energy of the rock [Pa]")
    zeta: NonNegFloat = Field(..., description="vertical / horizontal cutting force on a cutter [-]")
    sigma: NonNegFloat = Field(..., description="contact stress under the wear flats [Pa]")
    ell: NonNegFloat = Field(..., description="total wear-flat length [m]")
    mu: NonNegFloat = Field(..., description="wear-flat friction coefficient [-]")
    gamma: NonNegFloat = Field(1.0, description="bit geometry factor [-]")
    n_blades: Annotated[int, Field(ge=1, le=100)] = Field(..., description="number of blades n [-]")
    mass: PosFloat = Field(..., description="axial mass of the bit and BHA [kg]")
    damping: NonNegFloat = Field(0.0, description="axial viscous damping to the hole [N s/m]")
    hook: HookSpec = Field(..., description="the hook's boundary condition: a constant load or a set ROP")
    dt: PosFloat = Field(..., description="time step of the bit-rock scheme, also the history's sampling "
                         "interval [s]; Ts a whole multiple; dt sqrt((n zeta a epsilon + k_hook)/mass) <= 1")
    history_cells: Annotated[int, Field(ge=2, le=100_000)] = Field(
        100, description="cells of the bottom-hole profile per blade sector 2 pi/n; omega_max dt <= 2 pi/(n cells)")
    omega_max: PosFloat = Field(..., description="fastest bit speed the history must resolve [rad/s]")

    @model_validator(mode="after")
    def _build(self):
        try:
            self.hook.build()
        except ValueError as err:
            raise ValueError(f"hook: {err}") from None
        bad = self.model().stability_problem()
        if bad is not None:
            raise ValueError(f"{bad[0]}: {bad[1]}")
        return self

    def model(self) -> BitRock:
        law = BitRockLaw(a=self.a, epsilon=self.epsilon, zeta=self.zeta, sigma=self.sigma, ell=self.ell,
                         mu=self.mu, gamma=self.gamma, n_blades=self.n_blades)
        return BitRock(body=self.body, law=law, mass=self.mass, damping=self.damping, hook=self.hook.build(),
                       dt=self.dt, history_cells=self.history_cells, omega_max=self.omega_max)

    def build(self) -> FrictionSchedule:
        return FrictionSchedule(body=self.body, t_starts=(0.0,), laws=(self.model(),))

    def check(self, omega_d: float, Ts: float, duration: float, n_bodies: int, plant_kind: str,
              sensors: bool) -> tuple[str, str] | None:
        """(field, why) where the bit cannot run in this scenario, or None: a lumped chain only,
        the bit the last body, no sensors, the set-point > 0 and below omega_max (the speed the
        history resolves), Ts a whole number of dt, the run's dt steps within the run-size limit
        (:func:`~drillctl.sim.simulate.check_run_size`, a dt step counted as a sub-step), and a
        steady drilling state at the set-point."""
        if plant_kind != "lumped_chain":
            return "kind", "bit_rock needs plant kind lumped_chain (the refined and distributed strings: not yet)"
        if sensors:
            return "kind", "bit_rock with sensors is not available yet"
        if not omega_d > 0:
            return "kind", f"bit_rock needs omega_d > 0 rad/s (steady drilling), got {omega_d:g}"
        steps = Ts / self.dt
        if abs(steps - round(steps)) > 1e-9 * steps or round(steps) < 1:
            return "dt", f"Ts = {Ts:g} s is not a whole number of bit-rock steps dt = {self.dt:g} s"
        if omega_d >= self.omega_max:
            return "omega_max", (f"{self.omega_max:g} rad/s is not above omega_d = {omega_d:g} rad/s: the history "
                                 "resolves the bit's speed only up to omega_max")
        try:
            check_run_size(duration, Ts, round(steps))
        except ValueError as err:
            return "dt", f"{err} (each sample is Ts / dt = {round(steps)} bit-rock steps)"
        try:
            self.model().steady(omega_d)
        except ValueError as err:
            return "hook.wob", str(err)
        return None
