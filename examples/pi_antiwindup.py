"""A user's own controller for drillctl, written as a user would: a PI speed loop on the top
drive (body 0) with back-calculation anti-windup.

Use it in a scenario (run drillctl from the repository root, so that ``examples`` is importable):

    controllers:
      - {name: my_pi, kind: python, class: "examples.pi_antiwindup:PIAntiWindup",
         params: {Kp: 2.0, Ki: 5.0, Tt: 0.05}}

and check it against the contract with ``drillctl check-controller examples.pi_antiwindup:PIAntiWindup``.

The contract (drillctl.control.contract): ``__init__(name, **params)``; ``_reset_impl(design)``
designs the controller and clears every state; ``_step_impl(eps, f, u_d)`` returns the voltage
before saturation [V]; the base class's ``step`` saturates to ±u_max. ``eps`` is the error
x − x_d = [φ_0..φ_3, φ̇_0..φ̇_3, T_D] [rad, rad/s, N m], ``f`` the measured friction disturbance
[N m], ``u_d`` the operating-point voltage [V]. Diagnostics: declare ``info_fields`` and return
them from ``info()``; they are written to traces.h5.
"""
import numpy as np

from drillctl.controllers import Controller, Design


class PIAntiWindup(Controller):
    """u = u_d + Kp e + I, e = −ε̇_0 [rad/s]; İ = Ki e + (u_sat − u)/Tt (back-calculation,
    Åström & Hägglund 2006, §3.5), discretised by forward Euler.

    Parameters
    ----------
    Kp : proportional gain [V s/rad].
    Ki : integral gain [V/rad].
    Tt : tracking time constant of the anti-windup [s].
    """

    info_fields = {"integral": ()}

    def __init__(self, name, Kp=2.0, Ki=5.0, Tt=0.05):
        super().__init__(name)
        if Tt <= 0:
            raise ValueError("Tt must be > 0 s")
        self.Kp, self.Ki, self.Tt = float(Kp), float(Ki), float(Tt)

    def _reset_impl(self, design: Design) -> None:
        self.n = design.disc.A_d.shape[0] // 2          # state size 2n + 1: body 0's speed is eps[n]
        self.integral = 0.0

    def _step_impl(self, eps, f, u_d):
        e = -float(eps[self.n])
        u = u_d + self.Kp * e + self.integral
        u_sat = self.saturate(u)
        self.integral += self.design.Ts * (self.Ki * e + (u_sat - u) / self.Tt)
        return u

    def info(self):
        return {"integral": np.asarray(self.integral)}
