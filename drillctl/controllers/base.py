"""The controller contract."""
from __future__ import annotations

from abc import ABC, abstractmethod
from dataclasses import dataclass

import numpy as np

from ..core.plant import Discretisation

__all__ = ["Controller", "Design"]


@dataclass(frozen=True)
class Design:
    """What a controller is designed on.

    Attributes
    ----------
    disc : ZOH model (A_d, B_d, D_d, Ts) of the error dynamics (21).
    Q : state weight of (23).
    R : control weight of (23) [1/V²].
    u_max : voltage limit [V].
    """

    disc: Discretisation
    Q: np.ndarray
    R: float
    u_max: float

    @property
    def Ts(self) -> float:
        return self.disc.Ts


class Controller(ABC):
    """One call per sample: measured error ε [rad, rad/s, N m] and disturbance f = T_F^ε
    [N m] (one per friction) in, saturated motor voltage u [V] out."""

    #: names and per-step shapes of the diagnostics this controller records
    info_fields: dict[str, tuple[int, ...]] = {}

    def __init__(self, name: str):
        self.name = name
        self.design: Design | None = None

    @abstractmethod
    def reset(self, design: Design) -> None:
        """Design for ``design`` and forget every past measurement."""

    @abstractmethod
    def step(self, eps: np.ndarray, f: np.ndarray, u_d: float) -> float:
        """Voltage u = clip(u_d + u^ε, ±u_max) [V] for this sample."""

    def info(self) -> dict[str, np.ndarray]:
        """Diagnostics of the last step, matching ``info_fields``."""
        return {}

    def saturate(self, u: float) -> float:
        """clip(u, ±u_max) [V] (NaN stays NaN)."""
        u_max = self.design.u_max
        return min(max(float(u), -u_max), u_max)
