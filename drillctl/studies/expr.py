"""A small, safe arithmetic evaluator for the derived values of a sweep.

A derived value is an expression over the point's named values, e.g. ``round(T_N / Ts)`` or
``min(N, round(0.2 / Ts))``. The expression is parsed with :mod:`ast` and evaluated by walking
the tree: only number literals, names of the point's values, the operators ``+ - * / // % **``
(unary ``+ -`` too) and calls of the functions in :data:`FUNCTIONS` are accepted. Nothing is
passed to ``eval``/``exec``, there is no attribute access, subscripting, keyword argument,
comprehension, lambda or string, so an expression can neither reach Python objects nor run code.

>>> Expr("min(N, round(0.2 / Ts))").evaluate({"N": 300, "Ts": 0.005})
40
"""
from __future__ import annotations

import ast
import math
import operator
from typing import Any, Callable, Mapping

__all__ = ["Expr", "ExprError", "ExprLimitError", "FUNCTIONS"]

MAX_LENGTH = 200        # characters of one expression
MAX_EXPONENT = 64       # |b| in a ** b, so that no expression can build a huge integer
MAX_MAGNITUDE = 1e15    # |value| of any literal and any intermediate result
MAX_NDIGITS = 30        # |ndigits| of round(x, ndigits): round(1, -10**15) builds 10**(10**15)


class ExprError(ValueError):
    """An expression that is not allowed or cannot be evaluated; ``str()`` says why."""


class ExprLimitError(ExprError):
    """An expression that exceeds a bound on its cost (length, exponent, magnitude, digits)."""


def _round(x, ndigits=None):
    if ndigits is not None and (isinstance(ndigits, bool) or not isinstance(ndigits, int)):
        raise ExprError(f"round(): ndigits must be an integer, got {ndigits!r}")
    if ndigits is not None and abs(ndigits) > MAX_NDIGITS:
        raise ExprLimitError(f"round(): |ndigits| = {abs(ndigits):g} exceeds {MAX_NDIGITS}")
    return round(x) if ndigits is None else round(x, ndigits)


#: the functions an expression may call, with how many positional arguments each takes
FUNCTIONS: dict[str, tuple[Callable[..., Any], int, int]] = {
    "round": (_round, 1, 2),
    "min": (min, 1, 64),
    "max": (max, 1, 64),
    "int": (int, 1, 1),
    "float": (float, 1, 1),
    "abs": (abs, 1, 1),
    "floor": (math.floor, 1, 1),
    "ceil": (math.ceil, 1, 1),
}

_BINARY: dict[type, Callable[[Any, Any], Any]] = {
    ast.Add: operator.add, ast.Sub: operator.sub, ast.Mult: operator.mul, ast.Div: operator.truediv,
    ast.FloorDiv: operator.floordiv, ast.Mod: operator.mod, ast.Pow: operator.pow,
}
_UNARY: dict[type, Callable[[Any], Any]] = {ast.UAdd: operator.pos, ast.USub: operator.neg}

def _describe(node: ast.AST) -> str:
    names = {ast.Attribute: "attribute access", ast.Subscript: "subscripting", ast.Lambda: "lambda",
             ast.Compare: "comparison", ast.BoolOp: "and/or", ast.IfExp: "if-else",
             ast.ListComp: "comprehension", ast.GeneratorExp: "comprehension",
             ast.DictComp: "comprehension", ast.SetComp: "comprehension", ast.List: "list",
             ast.Tuple: "tuple", ast.Dict: "dict", ast.Set: "set", ast.JoinedStr: "f-string",
             ast.NamedExpr: "assignment (:=)", ast.Starred: "*unpacking"}
    return names.get(type(node), type(node).__name__)


class Expr:
    """A parsed, checked arithmetic expression.

    Parameters
    ----------
    source : the expression text.

    Attributes
    ----------
    source : the text.
    names : the value names it reads (function names excluded).

    Raises
    ------
    ExprError : when the text is not an expression or uses anything but numbers, names,
        arithmetic and the allowed functions.
    """

    def __init__(self, source: str):
        if not isinstance(source, str):
            raise ExprError(f"an expression must be a string, got {type(source).__name__}")
        if len(source) > MAX_LENGTH:
            raise ExprLimitError(f"expression longer than {MAX_LENGTH} characters")
        try:
            tree = ast.parse(source.strip(), mode="eval")
        except SyntaxError as err:
            raise ExprError(f"not an expression: {err.msg}") from None
        self.source = source
        self._tree = tree.body
        names: set[str] = set()
        self._check(self._tree, names)
        self.names = frozenset(names)

    def __repr__(self) -> str:
        return f"Expr({self.source!r})"

    def _check(self, node: ast.AST, names: set[str]) -> None:
        if isinstance(node, ast.Constant):
            if isinstance(node.value, bool) or not isinstance(node.value, (int, float)):
                raise ExprError(f"only number literals are allowed, got {node.value!r}")
            if abs(node.value) > MAX_MAGNITUDE:
                raise ExprLimitError(f"literal {node.value:g} exceeds {MAX_MAGNITUDE:g}")
        elif isinstance(node, ast.Name):
            if node.id.startswith("_"):
                raise ExprError(f"name {node.id!r} is not allowed")
            if node.id in FUNCTIONS:
                raise ExprError(f"{node.id!r} is a function; call it")
            names.add(node.id)
        elif isinstance(node, ast.BinOp):
            if type(node.op) not in _BINARY:
                raise ExprError(f"operator {type(node.op).__name__} is not allowed")
            self._check(node.left, names)
            self._check(node.right, names)
        elif isinstance(node, ast.UnaryOp):
            if type(node.op) not in _UNARY:
                raise ExprError(f"operator {type(node.op).__name__} is not allowed")
            self._check(node.operand, names)
        elif isinstance(node, ast.Call):
            if not isinstance(node.func, ast.Name) or node.func.id not in FUNCTIONS:
                what = node.func.id if isinstance(node.func, ast.Name) else _describe(node.func)
                raise ExprError(f"call of {what!r} is not allowed; functions: {', '.join(FUNCTIONS)}")
            if node.keywords:
                raise ExprError(f"{node.func.id}(): keyword arguments are not allowed")
            _, lo, hi = FUNCTIONS[node.func.id]
            if not lo <= len(node.args) <= hi:
                raise ExprError(f"{node.func.id}() takes {lo}..{hi} arguments, got {len(node.args)}")
            for arg in node.args:
                self._check(arg, names)
        else:
            raise ExprError(f"{_describe(node)} is not allowed in an expression")

    def evaluate(self, values: Mapping[str, Any]) -> int | float:
        """The value of the expression with ``values`` for its names.

        Raises
        ------
        ExprError : for a missing name, a non-numeric value, division by zero, overflow or a
            non-finite result.
        """
        try:
            out = self._eval(self._tree, values)
        except ExprError as err:
            if type(err) is ExprError and not str(err).startswith(repr(self.source)):
                raise ExprError(f"{self.source!r}: {err}") from None
            raise
        except (ZeroDivisionError, OverflowError, ValueError, TypeError) as err:
            raise ExprError(f"{self.source!r}: {err}") from None
        return out

    def _eval(self, node: ast.AST, values: Mapping[str, Any]) -> int | float:
        if isinstance(node, ast.Constant):
            return node.value
        if isinstance(node, ast.Name):
            if node.id not in values:
                raise ExprError(f"{self.source!r}: unknown name {node.id!r}")
            v = values[node.id]
            if isinstance(v, bool) or not isinstance(v, (int, float)):
                raise ExprError(f"{self.source!r}: {node.id} = {v!r} is not a number")
            return self._bounded(v)
        if isinstance(node, ast.UnaryOp):
            return self._bounded(_UNARY[type(node.op)](self._eval(node.operand, values)))
        if isinstance(node, ast.BinOp):
            a, b = self._eval(node.left, values), self._eval(node.right, values)
            if isinstance(node.op, ast.Pow) and abs(b) > MAX_EXPONENT:
                raise ExprLimitError(f"{self.source!r}: exponent {b} exceeds {MAX_EXPONENT}")
            return self._bounded(_BINARY[type(node.op)](a, b))
        assert isinstance(node, ast.Call)                 # _check admitted nothing else
        fn = FUNCTIONS[node.func.id][0]
        try:
            return self._bounded(fn(*(self._eval(a, values) for a in node.args)))
        except ExprLimitError as err:
            if str(err).startswith(repr(self.source)):
                raise
            raise ExprLimitError(f"{self.source!r}: {err}") from None

    def _bounded(self, v: Any) -> int | float:
        if isinstance(v, complex):
            raise ExprError(f"{self.source!r}: complex result")
        if isinstance(v, float) and not math.isfinite(v):
            raise ExprError(f"{self.source!r}: non-finite result {v}")
        if abs(v) > MAX_MAGNITUDE:
            raise ExprLimitError(f"{self.source!r}: |{v:g}| exceeds {MAX_MAGNITUDE:g}")
        return v
