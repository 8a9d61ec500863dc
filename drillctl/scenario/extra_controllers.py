"""Scenario entries of the industry baselines (``pi_speed``, ``torque_feedback``) and of a user's
own controller class (``python``); :mod:`.models` puts them into the ``controllers`` union.
Defaults come from the constructors, as for the paper's controllers."""
from __future__ import annotations

import inspect
from typing import Annotated, Any, Literal

from pydantic import ConfigDict, Field, model_validator

from ..controllers import Controller, PISpeed, TorqueFeedback
from ..controllers.industry import PI_RULES, TF_RULES
from ..controllers.isolated import RUN_TIMEOUT, STEP_TIMEOUT, IsolatedController
from ..controllers.user import check_params, import_class
from .yamlfile import StrictModel

__all__ = ["PISpeedSpec", "TorqueFeedbackSpec", "PythonSpec"]


def _defaults(cls) -> dict[str, Any]:
    return {k: p.default for k, p in inspect.signature(cls).parameters.items()
            if p.default is not inspect.Parameter.empty}


_PI, _TF = _defaults(PISpeed), _defaults(TorqueFeedback)
NonNegFloat = Annotated[float, Field(ge=0, allow_inf_nan=False)]
PosSeconds = Annotated[float, Field(gt=0, allow_inf_nan=False)]
_KP = "proportional gain [N m s/rad]; default (null): Aarsnes & Shor (2018) scaled to J_td = I_0"
_KI = "integral gain [N m/rad]; default (null): Aarsnes & Shor (2018) Ki/Kp = 2.63 1/s times Kp"


class PISpeedSpec(StrictModel):
    """PI speed loop on the top drive with anti-windup (a rig's stiff speed controller)."""

    kind: Literal["pi_speed"] = Field(..., description="selects the PI speed loop of drillctl/controllers/industry.py")
    name: str = Field("pi_speed", description="name of the run (HDF5 group, summary row)")
    Kp: NonNegFloat | None = Field(_PI["Kp"], description=_KP)
    Ki: NonNegFloat | None = Field(_PI["Ki"], description=_KI)
    rule: Literal[PI_RULES] = Field(_PI["rule"], description="tuning rule of the gains not given: rig (Aarsnes & "
                                    "Shor's stiff PI scaled to the top drive), soft_speed (Kp = zeta, integral corner "
                                    "omega_s/4), soft_torque (Kyllingstad & Nessjoen 2009: Kp = zeta, Ki = omega_s^2 "
                                    "J_td); zeta and omega_s the string's on a distributed plant "
                                    "(drillctl/controllers/industry.py)")

    def build(self, where: str = "") -> Controller:
        return PISpeed(self.name, Kp=self.Kp, Ki=self.Ki, rule=self.rule)


class TorqueFeedbackSpec(StrictModel):
    """Torque feedback (Z-Torque / impedance-matching type): the PI's speed set-point corrected by
    the filtered string torque at the top."""

    kind: Literal["torque_feedback"] = Field(..., description="selects the torque-feedback (Z-Torque type) "
                                                              "controller of drillctl/controllers/industry.py")
    name: str = Field("torque_feedback", description="name of the run (HDF5 group, summary row)")
    alpha: NonNegFloat | None = Field(_TF["alpha"], description="fraction of the impedance match: "
                                      "delta omega_ref = -alpha * filtered torque / zeta [-]; default (null): "
                                      "0.25 (lab), 1 (z_torque)")
    tf_rule: Literal[TF_RULES] = Field(_TF["tf_rule"], description="lab (Simulator4nDOF's alpha 0.25 on the "
                                       "lumped chain's zeta, omega_s) or z_torque (Dwars 2015: alpha = 1, zeta and "
                                       "omega_s of the string on a distributed plant)")
    Kp: NonNegFloat | None = Field(_TF["Kp"], description=_KP)
    Ki: NonNegFloat | None = Field(_TF["Ki"], description=_KI)
    hp_ratio: NonNegFloat = Field(_TF["hp_ratio"], description="high-pass corner of the torque filter "
                                  "as a fraction of the stick-slip frequency omega_s/2pi [-]")
    lp_corner: NonNegFloat = Field(_TF["lp_corner"], description="low-pass corner of the torque filter [Hz]")

    def build(self, where: str = "") -> Controller:
        return TorqueFeedback(self.name, alpha=self.alpha, Kp=self.Kp, Ki=self.Ki, hp_ratio=self.hp_ratio,
                              lp_corner=self.lp_corner, tf_rule=self.tf_rule)


class PythonSpec(StrictModel):
    """Your own controller: a class implementing the contract of drillctl.control.contract,
    built as Class(name, **params), run in a process of its own (an exit, a hang or a flood of
    output of its code ends only its run, with status error)."""

    model_config = ConfigDict(extra="forbid", frozen=True, strict=True, populate_by_name=True,
                              serialize_by_alias=True)

    kind: Literal["python"] = Field(..., description="selects your own controller class")
    name: str = Field("python", description="name of the run (HDF5 group, summary row)")
    class_: str = Field(..., alias="class", description="package.module:ClassName, imported with the "
                        "current folder first on sys.path (e.g. examples.pi_antiwindup:PIAntiWindup "
                        "from the repository root)")
    params: dict[str, Any] = Field(default_factory=dict,
                                   description="keyword arguments of the class, checked against its "
                                               "signature when the scenario is validated")
    step_timeout: PosSeconds = Field(STEP_TIMEOUT, description="the most one call into the class may take "
                                     "(its constructor, reset, one step) [s]; past it the controller's "
                                     "process is killed and its run ends with status error")
    run_timeout: PosSeconds = Field(RUN_TIMEOUT, description="the most all calls of one run may take together "
                                    "[s]; past it the controller's process is killed and its run ends "
                                    "with status error")

    @model_validator(mode="after")
    def _importable(self):
        try:
            cls = import_class(self.class_)
        except ValueError as err:
            raise ValueError(f"class: {err}") from None
        try:
            check_params(cls, self.params)          # the call bound to the signature, not made
        except ValueError as err:
            raise ValueError(f"params: {self.name}: {err}") from None
        return self

    def build(self, where: str = "") -> Controller:
        return IsolatedController(self.name, import_class(self.class_), self.params, where, target=self.class_,
                                  step_timeout=self.step_timeout, run_timeout=self.run_timeout)
