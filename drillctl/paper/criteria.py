"""The criteria of the claims (``holds:`` of ``scenarios/paper/claims.yaml``): expressions over
the numbers an evidence function measured, e.g. ``gap > se2 and rho >= 0.8``. Parsed with
:mod:`ast` and evaluated by walking the tree: number literals, names, ``+ - * /``, unary
``-``, comparisons, ``and``/``or``/``not`` and the functions ``abs``, ``min``, ``max``; nothing
reaches ``eval``. A comparison with NaN is false (an evidence number that could not be measured
never makes a claim hold)."""
from __future__ import annotations

import ast
import math
import operator
import string
from typing import Any, Mapping

from ..errors import InputError

__all__ = ["check_expr", "evaluate", "verdict", "render"]

_BIN = {ast.Add: operator.add, ast.Sub: operator.sub, ast.Mult: operator.mul, ast.Div: operator.truediv}
_CMP = {ast.Lt: operator.lt, ast.LtE: operator.le, ast.Gt: operator.gt, ast.GtE: operator.ge,
        ast.Eq: operator.eq, ast.NotEq: operator.ne}
_FUN = {"abs": abs, "min": min, "max": max}
_NODES = (ast.Expression, ast.BoolOp, ast.And, ast.Or, ast.UnaryOp, ast.Not, ast.USub, ast.BinOp,
          ast.Compare, ast.Name, ast.Load, ast.Constant, ast.Call, *_BIN, *_CMP)


def check_expr(expr: str, where: str) -> ast.Expression:
    """The parsed expression; InputError (naming ``where``) for anything not allowed."""
    try:
        tree = ast.parse(expr, mode="eval")
    except SyntaxError as err:
        raise InputError(f"{where}: {expr!r}: {err.msg}") from None
    for node in ast.walk(tree):
        if not isinstance(node, _NODES):
            raise InputError(f"{where}: {expr!r}: {type(node).__name__} is not allowed")
        if isinstance(node, ast.Call) and (not isinstance(node.func, ast.Name) or node.func.id not in _FUN
                                           or node.keywords):
            raise InputError(f"{where}: {expr!r}: only abs, min, max may be called")
        if isinstance(node, ast.Constant) and (isinstance(node.value, bool) or
                                               not isinstance(node.value, (int, float))):
            raise InputError(f"{where}: {expr!r}: {node.value!r} is not a number")
    return tree


def _eval(node: ast.AST, v: Mapping[str, float]) -> Any:
    if isinstance(node, ast.Expression):
        return _eval(node.body, v)
    if isinstance(node, ast.Constant):
        return node.value
    if isinstance(node, ast.Name):
        if node.id not in v:
            raise KeyError(node.id)
        return v[node.id]
    if isinstance(node, ast.BoolOp):
        vals = [bool(_eval(x, v)) for x in node.values]
        return all(vals) if isinstance(node.op, ast.And) else any(vals)
    if isinstance(node, ast.UnaryOp):
        x = _eval(node.operand, v)
        return (not x) if isinstance(node.op, ast.Not) else -x
    if isinstance(node, ast.BinOp):
        a, b = _eval(node.left, v), _eval(node.right, v)
        if isinstance(node.op, ast.Div) and b == 0:
            return math.nan
        return _BIN[type(node.op)](a, b)
    if isinstance(node, ast.Compare):
        left = _eval(node.left, v)
        for op, right in zip(node.ops, node.comparators):
            r = _eval(right, v)
            if not _CMP[type(op)](left, r):
                return False
            left = r
        return True
    return _FUN[node.func.id](*(_eval(a, v) for a in node.args))


def evaluate(expr: str, values: Mapping[str, float]) -> bool:
    """Whether ``expr`` holds for ``values``; KeyError for a name ``values`` lacks."""
    return bool(_eval(check_expr(expr, "criterion"), values))


def verdict(yes: str, partly: str | None, values: Mapping[str, float]) -> str:
    """"yes" when ``yes`` holds, else "partly" when ``partly`` holds, else "no"."""
    if evaluate(yes, values):
        return "yes"
    return "partly" if partly and evaluate(partly, values) else "no"


class _Fmt(string.Formatter):
    def format_field(self, value: Any, spec: str) -> str:
        if isinstance(value, float) and not math.isfinite(value):
            return "n/a"
        text = super().format_field(value, spec)
        return text.replace("e+0", "e").replace("e-0", "e-")


def render(template: str, values: Mapping[str, float]) -> str:
    """``template`` (str.format fields: names only, with a format spec) filled from ``values``."""
    for _, field, _, _ in string.Formatter().parse(template):
        if field and not field.isidentifier():
            raise InputError(f"{template!r}: field {field!r} is not a plain name")
    return _Fmt().format(template, **values)
