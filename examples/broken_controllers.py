"""Deliberately broken controllers, one contract rule broken each: what drillctl reports for them
(``drillctl check-controller examples.broken_controllers:ReturnsNaN``, or in a scenario with
``kind: python``). Not for use."""
import numpy as np

from drillctl.controllers import Controller


class _Base(Controller):
    def _reset_impl(self, design):
        self.n = design.disc.A_d.shape[0] // 2

    def _step_impl(self, eps, f, u_d):
        return u_d - 2.0 * float(eps[self.n])


class Raises(_Base):
    """Raises after 100 samples."""

    def _reset_impl(self, design):
        super()._reset_impl(design)
        self.k = 0

    def _step_impl(self, eps, f, u_d):
        self.k += 1
        if self.k > 100:
            raise RuntimeError("my controller broke at sample 101")
        return super()._step_impl(eps, f, u_d)


class ReturnsNaN(_Base):
    """Returns NaN."""

    def _step_impl(self, eps, f, u_d):
        return float("nan")


class ReturnsList(_Base):
    """Returns a list instead of one float (the base step's float() refuses it)."""

    def step(self, eps, f, u_d):
        return [u_d]


class KeepsState(_Base):
    """Never clears its integral on reset: the second run starts where the first ended."""

    integral = 0.0

    def _step_impl(self, eps, f, u_d):
        self.integral += float(eps[0])
        return u_d - 0.01 * self.integral


class Unsaturated(_Base):
    """Overrides step and skips the saturation the base class does."""

    def step(self, eps, f, u_d):
        return self._step_impl(eps, f, u_d)


class WrongInfo(_Base):
    """Declares a diagnostic of one shape and returns another."""

    info_fields = {"gain": (2,)}

    def info(self):
        return {"gain": np.zeros(3)}


class Unseeded(_Base):
    """Adds noise from an unseeded generator: two runs on the same inputs differ (randomness must
    come from a seed the class is given, e.g. a ``seed`` parameter)."""

    def _reset_impl(self, design):
        super()._reset_impl(design)
        self.rng = np.random.default_rng()

    def _step_impl(self, eps, f, u_d):
        return super()._step_impl(eps, f, u_d) + self.rng.normal()
