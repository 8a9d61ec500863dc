"""Bring-your-own controllers: a class named ``package.module:Name`` that implements the contract
of :mod:`drillctl.control.contract` (``reset(design)``, then ``step(eps, f, u_d) -> u`` per sample,
diagnostics by ``info()`` as declared in ``info_fields``).

:class:`UserController` wraps such a class for a run: it builds it on ``reset`` (so that an error
in the user's constructor is that run's failure, not drillctl's), hands it copies of the inputs,
and refuses what the contract does not allow (a list, a NaN, an info array of the wrong shape)
with a message that names the controller; the base class then saturates as for any controller.
A ``kind: python`` entry runs it in a process of its own (:mod:`.isolated`), so that an exit, a
hang or a flood of output of the user's code is that controller's failure too.
"""
from __future__ import annotations

import difflib
import importlib
import inspect
import math
import numbers
import sys
import traceback
from pathlib import Path
from typing import Any

import numpy as np

from ..control.contract import Controller, Design

__all__ = ["UserController", "UserCodeError", "RESERVED_INFO", "import_class", "split_class_path", "check_step_value",
           "check_info", "check_params"]


#: names an ``info_fields`` key may not take: the datasets, scales and attributes of a traces.h5
#: group (drillctl.io.traces; tests/controllers/test_user_controllers.py holds the two lists together)
RESERVED_INFO = ("x", "eps", "u", "f", "Jx", "Eu", "ctrl_ns", "mode", "state_label", "time", "state",
                 "friction", "ar_lag", "controller", "status", "message", "events", "y", "output",
                 "x_hat", "f_true")


class UserCodeError(RuntimeError):
    """An exception raised inside a user's controller, re-raised with the controller's name and the
    frames of the user's code in its message (what the run's log shows)."""


def _user_error(who: str, what: str, err: BaseException) -> UserCodeError:
    frames = traceback.format_exception(type(err), err, err.__traceback__)[1:]   # from the user call down
    user = "".join(frames[1:-1]).rstrip()
    # no frame of the user's code when the call itself failed (Class(name, **params) with a
    # keyword the class does not take): no empty block under the heading
    tail = f"\n  user code (most recent call last):\n{user}" if user else ""
    return UserCodeError(f"{who}: {what} raised {type(err).__name__}: {err}{tail}")


def split_class_path(spec: str) -> tuple[str, str]:
    """``package.module:Name`` -> (module, attribute); ValueError for any other form.

    Parameters
    ----------
    spec : str
        The class path, ``package.module:Name``.

    Returns
    -------
    module : str
        The dotted module path.
    attribute : str
        The dotted attribute path inside it.

    Raises
    ------
    ValueError
        For any other form.
    """
    module, sep, attr = spec.partition(":")
    ok = sep and module and attr and all(p.isidentifier() for p in module.split(".")) \
        and all(p.isidentifier() for p in attr.split("."))
    if not ok:
        raise ValueError(f"{spec!r} is not of the form package.module:ClassName")
    return module, attr


def import_class(spec: str) -> type:
    """The class ``package.module:Name``, imported with the current folder first on ``sys.path``
    (as ``python -m`` does), so that ``examples.pi_antiwindup:PIAntiWindup`` works from the
    repository root. ValueError (with the reason) when it cannot be imported (whatever the module
    raises, ``sys.exit()`` included, but KeyboardInterrupt) or is not a class with ``reset`` and
    ``step``.

    Parameters
    ----------
    spec : str
        The class path, ``package.module:Name``.

    Returns
    -------
    type
        The class.

    Raises
    ------
    ValueError
        With the reason it cannot be imported or is no controller class.
    """
    module, attr = split_class_path(spec)
    cwd = str(Path.cwd())
    added = cwd not in sys.path
    if added:
        sys.path.insert(0, cwd)
    try:
        obj: Any = importlib.import_module(module)
    except KeyboardInterrupt:                      # Ctrl-C while it imports: the command's, as anywhere
        raise
    except BaseException as err:                   # ImportError, or anything the module raised: an
        # exception, sys.exit() at its top (SystemExit is no Exception), GeneratorExit, ...
        raise ValueError(f"cannot import module {module!r}: {type(err).__name__}: {err}") from None
    finally:
        if added:
            sys.path.remove(cwd)
    for part in attr.split("."):
        if not hasattr(obj, part):
            raise ValueError(f"module {module!r} has no attribute {attr!r}")
        obj = getattr(obj, part)
    if not isinstance(obj, type):
        raise ValueError(f"{spec} is a {type(obj).__name__}, not a class")
    missing = [m for m in ("reset", "step") if not callable(getattr(obj, m, None))]
    if missing:
        raise ValueError(f"{spec} has no {' and no '.join(missing)} method: it does not implement the "
                         "controller contract (subclass drillctl.Controller)")
    return obj


def check_params(cls: type, params: dict[str, Any]) -> None:
    """ValueError unless ``cls(name, **params)`` matches the signature of ``cls`` (the call is
    bound, not made: nothing of the user's code runs). The message names the parameter and, for
    a misspelt one, the closest the class takes.

    Parameters
    ----------
    cls : type
        The user's class (not checked when it has no signature to read).
    params : dict of str to Any
        The keyword arguments of its constructor.

    Raises
    ------
    ValueError
        When ``cls(name, **params)`` does not bind.
    """
    try:
        sig = inspect.signature(cls)
    except (TypeError, ValueError):                 # no signature to read (a C extension): not checked
        return
    try:
        sig.bind("name", **params)
    except TypeError as err:
        taken = [k for k, p in list(sig.parameters.items())[1:]
                 if p.kind in (p.POSITIONAL_OR_KEYWORD, p.KEYWORD_ONLY)]
        hint = ""
        for key in params:
            if key not in sig.parameters and (close := difflib.get_close_matches(key, taken, n=1)):
                hint = f"; did you mean {close[0]!r}?"
                break
        raise ValueError(f"{cls.__module__}.{cls.__qualname__}(name, **params): {err} "
                         f"(it takes {', '.join(taken) or 'no parameters'}){hint}") from None


def check_step_value(u: Any, who: str) -> float:
    """``u`` as a float if it is a real finite scalar [V]; else TypeError/ValueError naming ``who``.

    Parameters
    ----------
    u : Any
        What the user's ``step`` returned.
    who : str
        The controller, for the message.

    Returns
    -------
    float
        u [V].

    Raises
    ------
    TypeError
        When ``u`` is no real scalar (a bool, a list, an array of more than one value).
    ValueError
        When ``u`` is not finite.
    """
    if isinstance(u, np.ndarray) and u.ndim == 0:
        u = u[()]
    if isinstance(u, bool) or not isinstance(u, numbers.Real):
        raise TypeError(f"{who}: step returned {type(u).__name__} {_short(u)}, expected one float (the "
                        "voltage u [V])")
    if not math.isfinite(float(u)):
        raise ValueError(f"{who}: step returned {float(u)}, expected a finite voltage [V]")
    return float(u)


def check_info(info: Any, fields: dict, who: str) -> dict[str, np.ndarray]:
    """``info`` checked against ``fields`` (names -> per-step shapes); ValueError naming ``who``.

    Parameters
    ----------
    info : Any
        What the user's ``info()`` returned.
    fields : dict of str to tuple of int
        The class's ``info_fields``: names -> per-step shapes.
    who : str
        The controller, for the message.

    Returns
    -------
    dict of str to numpy.ndarray
        Each field as an array of its declared shape.

    Raises
    ------
    ValueError
        When a name clashes with :data:`RESERVED_INFO`, the keys differ from ``fields`` or a shape
        differs.
    TypeError
        When ``info`` is no dict.
    """
    clash = sorted(set(fields) & set(RESERVED_INFO))
    if clash:
        raise ValueError(f"{who}: info_fields {clash} clash with names of the trace file; rename them")
    if not isinstance(info, dict):
        raise TypeError(f"{who}: info() returned {type(info).__name__}, expected a dict")
    if set(info) != set(fields):
        raise ValueError(f"{who}: info() keys {sorted(info)} differ from info_fields {sorted(fields)}")
    out = {}
    for key, shape in fields.items():
        arr = np.asarray(info[key])
        if arr.shape != tuple(shape):
            raise ValueError(f"{who}: info()[{key!r}] has shape {arr.shape}, info_fields says {tuple(shape)}")
        out[key] = arr
    return out


def _short(obj: Any) -> str:
    text = repr(obj)
    return text if len(text) <= 60 else text[:57] + "..."


class UserController(Controller):
    """A user's controller class run under the contract's checks.

    Parameters
    ----------
    name : str
        The run's name.
    cls : type
        The user's class; built as ``cls(name, **params)`` on every ``reset`` (or by ``build``).
    params : dict of str to Any or None, optional
        Keyword arguments of the class.
    where : str, optional
        The scenario key path of its entry (``controllers.2``), for messages.

    Whatever the user's code raises in its constructor, ``reset`` or ``step`` becomes a
    :class:`UserCodeError` naming the call (KeyboardInterrupt and GeneratorExit included: its
    process ignores Ctrl-C), but SystemExit, which ends its process as ``os._exit`` would.
    """

    def __init__(self, name: str, cls: type, params: dict[str, Any] | None = None, where: str = ""):
        super().__init__(name)
        self.cls, self.params = cls, dict(params or {})
        self.who = f"{where} ({name}, {cls.__module__}.{cls.__qualname__})" if where else \
            f"{name} ({cls.__module__}.{cls.__qualname__})"
        self.info_fields = {}

    def build(self) -> None:
        """Build the user's instance (the next ``reset`` uses it instead of building another)."""
        try:
            self.inner = self.cls(self.name, **self.params)
        except SystemExit:                          # the end of its process (isolated.py says how)
            raise
        except BaseException as err:                # KeyboardInterrupt, GeneratorExit, ... included
            raise _user_error(self.who, "the constructor", err) from None
        self._fresh = True

    def _reset_impl(self, design: Design) -> None:
        if not getattr(self, "_fresh", False):
            self.build()
        self._fresh = False
        try:
            self.inner.reset(design)
        except SystemExit:                          # the end of its process (isolated.py says how)
            raise
        except BaseException as err:                # KeyboardInterrupt, GeneratorExit, ... included
            raise _user_error(self.who, "reset", err) from None
        fields = getattr(self.inner, "info_fields", {}) or {}
        self.info_fields = {str(k): tuple(v) for k, v in dict(fields).items()}
        self._info = {k: np.zeros(s) for k, s in self.info_fields.items()}

    def _step_impl(self, eps: np.ndarray, f: np.ndarray, u_d: float) -> float:
        try:
            raw = self.inner.step(eps.copy(), f.copy(), float(u_d))
            info = self.inner.info() if callable(getattr(self.inner, "info", None)) else {}
        except SystemExit:                          # the end of its process (isolated.py says how)
            raise
        except BaseException as err:                # KeyboardInterrupt, GeneratorExit, ... included
            raise _user_error(self.who, "step", err) from None
        u = check_step_value(raw, self.who)
        self._info = check_info(info, self.info_fields, self.who)
        return u

    def info(self) -> dict[str, np.ndarray]:
        """The user's diagnostics of the last step, as :func:`check_info` checked them.

        Returns
        -------
        dict of str to numpy.ndarray
            Each of the user's ``info_fields``, of its declared shape.
        """
        return self._info
