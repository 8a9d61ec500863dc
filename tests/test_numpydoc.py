"""The docstrings of the numerical core are numpydoc with types (issue #34, part 4).

Each public function, class and method of :data:`MODULES` (and each function a kernel module
exports in ``__all__``) lists every parameter of its signature under ``Parameters`` (a class: its
constructor's under ``Parameters`` or ``Attributes``) as ``name : type`` on its own line, the
description indented below it; what returns a value has a ``Returns`` (or ``Yields``) section whose
entries carry a type. Each compiled kernel and its Python reference name each other under
``See Also`` (:data:`KERNEL_PAIRS`). The parser is the few lines below (numpydoc is no dependency).
"""
from __future__ import annotations

import ast
import dataclasses
import importlib
import inspect
import re
import textwrap

import pytest

#: the modules whose docstrings are checked
MODULES = (
    "drillctl.plant", "drillctl.plant.chain", "drillctl.plant.friction", "drillctl.plant.stages",
    "drillctl.plant.integrator", "drillctl.plant.refined", "drillctl.plant.distributed",
    "drillctl.plant.wave_kernel", "drillctl.plant.kernels", "drillctl.plant.hybrid_kernel",
    "drillctl.plant.kernel_codes", "drillctl.plant.bitrock", "drillctl.plant.bitrock_step",
    "drillctl.plant.laws", "drillctl.plant.jit",
    "drillctl.sensing", "drillctl.sensing.sensors",
    "drillctl.analysis", "drillctl.analysis.metrics", "drillctl.analysis.stats",
    "drillctl.control", "drillctl.control.ar", "drillctl.control.lqr", "drillctl.control.estimator",
    "drillctl.control.memo", "drillctl.control.reduced", "drillctl.control.record", "drillctl.control.steps",
    "drillctl.control.pi_law", "drillctl.control.ar_kernel", "drillctl.control.contract",
    "drillctl.sim", "drillctl.sim.simulate", "drillctl.sim.fastloop", "drillctl.sim.loop_kernel",
    "drillctl.sim.codes", "drillctl.sim.truth",
    "drillctl.controllers", "drillctl.controllers.adaptive", "drillctl.controllers.lqg",
    "drillctl.controllers.baselines", "drillctl.controllers.industry", "drillctl.controllers.user",
    "drillctl.controllers.isolated", "drillctl.controllers.wire",
)

#: (compiled kernel, its Python reference): each names the other under See Also
KERNEL_PAIRS = (
    ("drillctl.plant.kernels._substep", "drillctl.plant.integrator.HybridIntegrator._substep"),
    ("drillctl.plant.kernels.advance_smooth", "drillctl.plant.integrator.HybridIntegrator.advance"),
    ("drillctl.plant.kernels._outside", "drillctl.plant.integrator.HybridIntegrator._outside"),
    ("drillctl.plant.kernels._slip_torques", "drillctl.plant.integrator.HybridIntegrator._torques"),
    ("drillctl.plant.hybrid_kernel.segment", "drillctl.plant.integrator.HybridIntegrator.advance"),
    ("drillctl.plant.hybrid_kernel.interval", "drillctl.plant.integrator.HybridIntegrator.advance_sample"),
    ("drillctl.plant.hybrid_kernel._locate", "drillctl.plant.integrator.HybridIntegrator._locate"),
    ("drillctl.plant.hybrid_kernel._illinois", "drillctl.plant.integrator._illinois"),
    ("drillctl.plant.hybrid_kernel._simpson", "drillctl.plant.integrator.HybridIntegrator._simpson"),
    ("drillctl.plant.hybrid_kernel.expm", "drillctl.plant.chain.expm"),
    ("drillctl.plant.hybrid_kernel._propagators_of", "drillctl.plant.integrator.HybridIntegrator._propagators"),
    ("drillctl.plant.hybrid_kernel._stage_at", "drillctl.plant.stages.StageTable.at"),
    # no Python twin: the wrapper that calls it (the tests hold its formulas to closed forms)
    ("drillctl.plant.wave_kernel.wave_advance", "drillctl.plant.distributed.WaveIntegrator.advance"),
    ("drillctl.control.ar_kernel.ar_fit", "drillctl.control.ar.fit_ar"),
    ("drillctl.control.ar_kernel.schur_cohn_within", "drillctl.control.ar.spectral_radius"),
    ("drillctl.control.ar_kernel.ar_forecast_term", "drillctl.control.lqr.forecast"),
)

#: (Python reference, its compiled kernel) where only the reference's side is checked so far; a pair
#: moves to KERNEL_PAIRS when the kernel function's own docstring gets its See Also (none left)
REFERENCES_OF_KERNELS: tuple[tuple[str, str], ...] = ()

_PARAM_SECTIONS = ("Parameters", "Other Parameters", "Attributes")
_RETURN_SECTIONS = ("Returns", "Yields")


def sections(doc: str | None) -> dict[str, list[str]]:
    """The numpydoc sections of ``doc``: title -> its lines (a title is a line underlined by dashes)."""
    lines = inspect.cleandoc(doc or "").splitlines()
    out: dict[str, list[str]] = {}
    title = None
    i = 0
    while i < len(lines):
        if i + 1 < len(lines) and lines[i].strip() and re.fullmatch(r"\s*-{3,}\s*", lines[i + 1]):
            title = lines[i].strip()
            out[title] = []
            i += 2
            continue
        if title is not None:
            out[title].append(lines[i])
        i += 1
    return out


#: numpydoc's sections, in the order numpydoc writes them
SECTION_ORDER = ("Parameters", "Attributes", "Other Parameters", "Returns", "Yields", "Receives", "Raises", "Warns",
                 "Warnings", "See Also", "Notes", "References", "Examples", "Methods")


def section_problems(where: str, doc: str | None) -> list[str]:
    """A section title numpydoc does not know, one written twice (the later would hide the first in
    :func:`sections`), or sections out of numpydoc's order."""
    lines = inspect.cleandoc(doc or "").splitlines()
    titles = [lines[i].strip() for i in range(len(lines) - 1)
              if lines[i].strip() and re.fullmatch(r"\s*-{3,}\s*", lines[i + 1])]
    out = [f"{where}: section {t!r} is not numpydoc's" for t in titles if t not in SECTION_ORDER]
    out += [f"{where}: section {t!r} appears twice" for t in sorted({t for t in titles if titles.count(t) > 1})]
    known = [SECTION_ORDER.index(t) for t in titles if t in SECTION_ORDER]
    if known != sorted(known):
        out.append(f"{where}: sections out of numpydoc's order: {titles}")
    return out


def entries(lines: list[str]) -> list[tuple[str, str | None, bool]]:
    """(header, type or None, has an indented description) of each entry of a section: an entry
    starts at the section's own indentation, its description is indented deeper below it."""
    text = textwrap.dedent("\n".join(lines)).splitlines()
    out = []
    for i, line in enumerate(text):
        if not line.strip() or line[0].isspace():
            continue
        described = i + 1 < len(text) and text[i + 1][:1].isspace() and bool(text[i + 1].strip())
        head, sep, typ = line.partition(" : ")
        out.append((head.strip(), typ.strip() if sep else None, described))
    return out


def _looks_like_a_type(typ: str) -> bool:
    """``float``, ``tuple of float``, ``numpy.ndarray, optional``: a few words, not a sentence (the
    old one-line form ``name : what it is [unit].`` reads as a 'type' otherwise)."""
    return len(typ.split()) <= 8 and ";" not in typ and not typ.endswith((".", ":"))


def documented(doc: str | None, titles=_PARAM_SECTIONS) -> dict[str, str | None]:
    """name -> type of every parameter the ``titles`` sections of ``doc`` document (``a, b : int``
    documents both; ``*args`` documents ``args``)."""
    found: dict[str, str | None] = {}
    secs = sections(doc)
    for title in titles:
        for head, typ, described in entries(secs.get(title, [])):
            for name in head.split(","):
                typ_ok = typ if typ and described and _looks_like_a_type(typ) else None
                found[name.strip().lstrip("*")] = typ_ok
    return found


def _returns_value(fn) -> bool:
    """Whether the source of ``fn`` returns or yields a value (nested functions aside)."""
    try:
        tree = ast.parse(textwrap.dedent(inspect.getsource(fn)))
    except (OSError, TypeError, SyntaxError):
        return False
    top = tree.body[0]

    def walk(node):
        for child in ast.iter_child_nodes(node):
            if isinstance(child, (ast.FunctionDef, ast.AsyncFunctionDef, ast.Lambda, ast.ClassDef)):
                continue
            if isinstance(child, (ast.Yield, ast.YieldFrom)):
                return True
            if isinstance(child, ast.Return) and child.value is not None and not (
                    isinstance(child.value, ast.Constant) and child.value.value is None):
                return True
            if walk(child):
                return True
        return False

    return walk(top)


def _python(obj):
    """The Python function behind a numba dispatcher (or the object itself)."""
    return getattr(obj, "py_func", obj)


def _params(fn, method: bool = False) -> list[str]:
    """The parameters of ``fn``'s signature, less a method's ``self`` or ``cls`` (a function's own
    parameter named ``cls``, the class a user passes, is kept)."""
    try:
        sig = inspect.signature(_python(fn))
    except (TypeError, ValueError):
        return []
    names = list(sig.parameters)
    return names[1:] if method and names[:1] in (["self"], ["cls"]) else names


def _function_problems(where: str, fn, doc: str | None, params: list[str]) -> list[str]:
    problems = []
    if not (doc or "").strip():
        return [f"{where}: no docstring"]
    secs = sections(doc)
    problems += section_problems(where, doc)
    if params:
        if not any(t in secs for t in _PARAM_SECTIONS):
            problems.append(f"{where}: no Parameters section")
        else:
            docd = documented(doc)
            problems += [f"{where}: parameter {p!r} not documented" for p in params if p not in docd]
            problems += [f"{where}: parameter {p!r} has no ' : type' (and an indented description)"
                         for p, typ in docd.items() if p in params and typ is None]
    if fn is not None and _returns_value(_python(fn)):
        ret = [s for s in _RETURN_SECTIONS if s in secs]
        if not ret:
            problems.append(f"{where}: returns a value but has no Returns section")
        for s in ret:
            for head, _typ, described in entries(secs[s]):
                if not described or head.endswith("."):
                    problems.append(f"{where}: {s} entry {head!r} is no 'type' or 'name : type' line "
                                    f"with an indented description")
    return problems


def _own(module, name: str, obj) -> bool:
    return getattr(_python(obj), "__module__", None) == module.__name__


def _public(module):
    """(name, object) of the functions and classes ``module`` defines and makes public."""
    exported = set(getattr(module, "__all__", ()))
    for name, obj in vars(module).items():
        if not (inspect.isfunction(_python(obj)) or inspect.isclass(obj)):
            continue
        if (name.startswith("_") and name not in exported) or not _own(module, name, obj):
            continue
        yield name, obj


def _class_problems(where: str, cls) -> list[str]:
    problems = []
    if not (cls.__doc__ or "").strip():
        return [f"{where}: no docstring"]
    init = cls.__dict__.get("__init__")
    problems += section_problems(where, cls.__doc__)
    if dataclasses.is_dataclass(cls) or init is not None or "__new__" in cls.__dict__:
        params = _params(cls)
        docd = {**documented(cls.__doc__), **(documented(init.__doc__) if init is not None else {})}
        if params and not docd:
            problems.append(f"{where}: no Parameters or Attributes section")
        else:
            problems += [f"{where}: parameter {p!r} not documented" for p in params if p not in docd]
            problems += [f"{where}: parameter {p!r} has no ' : type' (and an indented description)"
                         for p in params if p in docd and docd[p] is None]
    for name, member in cls.__dict__.items():
        if name.startswith("_"):
            continue
        if isinstance(member, property):
            if not (member.__doc__ or "").strip():
                problems.append(f"{where}.{name}: no docstring")
            continue
        fn = member.__func__ if isinstance(member, (staticmethod, classmethod)) else member
        if not inspect.isfunction(_python(fn)):
            continue
        problems += _function_problems(f"{where}.{name}", fn, fn.__doc__, _params(fn, method=True))
    return problems


def problems_of(modname: str) -> list[str]:
    module = importlib.import_module(modname)
    out = []
    for name, obj in _public(module):
        where = f"{modname}.{name}"
        if inspect.isclass(obj):
            out += _class_problems(where, obj)
        else:
            out += _function_problems(where, obj, obj.__doc__, _params(obj))
    return out


def _resolve(path: str):
    parts = path.split(".")
    for i in range(len(parts), 0, -1):
        try:
            obj = importlib.import_module(".".join(parts[:i]))
        except ImportError:
            continue
        for attr in parts[i:]:
            obj = getattr(obj, attr)
        return obj
    raise ImportError(path)


def see_also(obj) -> str:
    return "\n".join(sections(obj.__doc__).get("See Also", []))


@pytest.mark.parametrize("modname", MODULES)
def test_public_docstrings_are_numpydoc_with_types(modname):
    problems = problems_of(modname)
    assert not problems, "\n".join(problems)


def _names(text: str, target: str) -> bool:
    """Whether ``text`` names ``target``: its full dotted path, or its tail after drillctl.plant."""
    tail = target.split("drillctl.plant.", 1)[-1]
    return re.search(r"(?<![\w.])(~?drillctl\.plant\.)?" + re.escape(tail) + r"(?![\w])", text) is not None


@pytest.mark.parametrize("kernel, reference", KERNEL_PAIRS, ids=[k.rsplit(".", 1)[-1] for k, _ in KERNEL_PAIRS])
def test_each_kernel_and_its_reference_name_each_other(kernel, reference):
    assert _names(see_also(_resolve(kernel)), reference), f"{kernel}'s See Also does not name {reference}"
    assert _names(see_also(_resolve(reference)), kernel), f"{reference}'s See Also does not name {kernel}"


@pytest.mark.parametrize("reference, kernel", REFERENCES_OF_KERNELS,
                         ids=[r.rsplit(".", 1)[-1] for r, _ in REFERENCES_OF_KERNELS])
def test_each_reference_names_its_kernel(reference, kernel):
    _resolve(kernel)                                            # the kernel exists under that name
    assert _names(see_also(_resolve(reference)), kernel), f"{reference}'s See Also does not name {kernel}"


def test_the_parser_reads_a_numpydoc_docstring():
    """What the checks above rest on: a typed entry, an untyped one, one without a description."""
    def f(Ts, n, flag, *args):
        """Do it.

        Parameters
        ----------
        Ts : float
            Sampling period [s].
        n : number of steps.
        flag : bool
        *args : tuple
            More.

        Returns
        -------
        float
            The answer [s].
        """
        return Ts

    assert documented(f.__doc__) == {"Ts": "float", "n": None, "flag": None, "args": "tuple"}
    probs = _function_problems("f", f, f.__doc__, _params(f))
    assert sorted(probs) == sorted([
        "f: parameter 'n' has no ' : type' (and an indented description)",
        "f: parameter 'flag' has no ' : type' (and an indented description)"])
    assert _returns_value(f)
    assert _function_problems("g", None, "Only a summary.", ["x"]) == ["g: no Parameters section"]
    twice = "Do it.\n\nParameters\n----------\nx : int\n    One.\n\nParameters\n----------\nx : int\n    Two.\n"
    assert _function_problems("h", None, twice, ["x"]) == ["h: section 'Parameters' appears twice"]
    keys = "Do it.\n\nExamples\n--------\n>>> 1\n\nKeys\n----\nx : one.\n"
    assert section_problems("k", keys) == ["k: section 'Keys' is not numpydoc's"]
    late = "Do it.\n\nReturns\n-------\nint\n    One.\n\nParameters\n----------\nx : int\n    One.\n"
    assert section_problems("m", late) == ["m: sections out of numpydoc's order: ['Returns', 'Parameters']"]
    # a function's parameter named cls is checked; a method's self and a classmethod's cls are not
    def g(cls, x):
        """Do it.\n\nParameters\n----------\nx : int\n    One.\n"""

    assert _params(g) == ["cls", "x"] and _params(g, method=True) == ["x"]
    assert _function_problems("g", None, g.__doc__, _params(g)) == ["g: parameter 'cls' not documented"]
    # a grouped entry (the kernels' many arrays) types each name in it; one without a type types none
    grouped = "Do it.\n\nParameters\n----------\nints, floats : numpy.ndarray\n    The record.\nA, b\n    More.\n"
    assert documented(grouped) == {"ints": "numpy.ndarray", "floats": "numpy.ndarray", "A": None, "b": None}
    assert _function_problems("n", None, grouped, ["ints", "floats", "A", "b"]) == [
        "n: parameter 'A' has no ' : type' (and an indented description)",
        "n: parameter 'b' has no ' : type' (and an indented description)"]
