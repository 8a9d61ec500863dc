"""Studies built on the runner: the safe expression evaluator of sweep files, the Fig 19b AR
prediction study and the sweep figures. The sweep itself is :mod:`drillctl.sweep`."""
from .expr import Expr, ExprError

__all__ = ["Expr", "ExprError"]
