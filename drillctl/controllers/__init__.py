"""Controllers behind one contract: ``reset(design)``, then ``step(eps, f, u_d) -> u`` per sample."""
from .base import Controller, Design
from .adaptive import AdaptiveLQR
from .lqg import LQG
from .baselines import FiniteHorizonLQR, OpenLoop

__all__ = ["Controller", "Design", "AdaptiveLQR", "LQG", "FiniteHorizonLQR", "OpenLoop"]
