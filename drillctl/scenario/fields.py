"""Field types every part of the scenario schema shares (one definition each)."""
from __future__ import annotations

from typing import Annotated

from pydantic import Field

__all__ = ["PosFloat", "NonNegFloat", "PosFloatOrInf", "MAX_SEED"]

#: seeds are stored as 64-bit integers (HDF5 attributes, CSV)
MAX_SEED = 2**63 - 1

PosFloat = Annotated[float, Field(gt=0, allow_inf_nan=False)]
NonNegFloat = Annotated[float, Field(ge=0, allow_inf_nan=False)]
PosFloatOrInf = Annotated[float, Field(gt=0)]   # .inf allowed (switches a guard off), NaN is not
