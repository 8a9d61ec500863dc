"""The controllers, each implementing the contract of :mod:`drillctl.control.contract`
(``reset(design)``, then ``step(eps, f, u_d) -> u`` per sample)."""
from ..control.contract import Controller, Design
from .adaptive import AdaptiveLQR
from .baselines import FiniteHorizonLQR, OpenLoop
from .industry import PISpeed, TorqueFeedback
from .lqg import LQG

__all__ = ["Controller", "Design", "AdaptiveLQR", "LQG", "FiniteHorizonLQR", "OpenLoop",
           "PISpeed", "TorqueFeedback"]
