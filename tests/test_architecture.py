"""The package's layering, checked on the source: every import (module level or inside a
function, but not under ``if TYPE_CHECKING:``) points to the same package or to a lower layer,
the import graph has no cycle, and the numerical core imports nothing but the standard library,
numpy, scipy and numba. A new package gets a layer here, or this test fails."""
from __future__ import annotations

import ast
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1] / "drillctl"

#: lowest first; a module may import its own package and the layers below its own
LAYERS = (
    ("drillctl", "drillctl.errors"),                        # the version, the error kinds (stdlib only)
    ("drillctl.plant",),                                    # what is integrated: chain, friction, strings
    ("drillctl.sensing",),                                  # what is measured
    ("drillctl.control",),                                  # the controller contract; LQR, AR, Kalman design
    ("drillctl.sim",),                                      # the problem, the one closed loop, the trace
    ("drillctl.analysis",),                                 # metrics and interval statistics
    ("drillctl.core",),                                     # deprecated re-exports of the five above
    ("drillctl.controllers",),                              # implement control.contract
    ("drillctl.io",),                                       # result files, written atomically; provenance
    ("drillctl.figures",),                                  # figures of core objects
    ("drillctl.scenario",),                                 # the scenario schema -> core objects
    ("drillctl.run",),                                      # one scenario; Ctrl-C; the progress bar
    ("drillctl.studies",),                                  # single studies built on runs
    ("drillctl.sweep",),                                    # many scenarios
    ("drillctl.paper",),                                    # every study judged against the paper; its tables
    ("drillctl.league", "drillctl.api", "drillctl.gym_env"),  # controllers checked and ranked, the API, Gymnasium
    ("drillctl.cli",),                                      # every command, the exit codes
    ("drillctl.__main__",),                                 # python -m drillctl
)
CORE_THIRD_PARTY = {"numpy", "scipy", "numba"}
#: the numerical core: numpy, scipy, numba and the standard library only
CORE = ("drillctl.plant", "drillctl.sensing", "drillctl.control", "drillctl.sim", "drillctl.analysis")


def _in_core(name: str) -> bool:
    return any(name == c or name.startswith(c + ".") for c in CORE)


def _modules() -> dict[str, Path]:
    out = {}
    for path in ROOT.rglob("*.py"):
        parts = list(path.relative_to(ROOT.parent).with_suffix("").parts)
        if parts[-1] == "__init__":
            parts = parts[:-1]
        out[".".join(parts)] = path
    return out


MODULES = _modules()


def _is_type_checking(node: ast.If) -> bool:
    t = node.test
    return (isinstance(t, ast.Name) and t.id == "TYPE_CHECKING") or (
        isinstance(t, ast.Attribute) and t.attr == "TYPE_CHECKING")


def _walk(node: ast.AST):
    """Every node under ``node`` except the bodies of ``if TYPE_CHECKING:``."""
    for child in ast.iter_child_nodes(node):
        if isinstance(child, ast.If) and _is_type_checking(child):
            for sub in child.orelse:
                yield sub
                yield from _walk(sub)
            continue
        yield child
        yield from _walk(child)


def imports_of(name: str) -> set[str]:
    """Absolute names of everything module ``name`` imports (drillctl modules resolved to the
    module, others to their top-level package)."""
    path = MODULES[name]
    package = name if path.name == "__init__.py" else name.rpartition(".")[0]
    out: set[str] = set()
    for node in _walk(ast.parse(path.read_text(), str(path))):
        if isinstance(node, ast.Import):
            out.update(a.name for a in node.names)
        elif isinstance(node, ast.ImportFrom):
            if node.level:
                base = package.split(".")
                base = base[:len(base) - node.level + 1]
                mod = ".".join(base + ([node.module] if node.module else []))
            else:
                mod = node.module
            subs = [f"{mod}.{a.name}" for a in node.names if f"{mod}.{a.name}" in MODULES]
            out.update(subs or [mod])
    return out


def _owner(module: str) -> tuple[int, str]:
    """(layer, package) of a drillctl module: the longest LAYERS entry it lies in."""
    best = None
    for level, names in enumerate(LAYERS):
        for n in names:
            if (module == n or module.startswith(n + ".")) and (best is None or len(n) > len(best[1])):
                best = (level, n)
    assert best is not None, f"{module} is in no layer of LAYERS: give it one"
    return best


def test_every_module_has_a_layer():
    for name in MODULES:
        _owner(name)


@pytest.mark.parametrize("name", sorted(MODULES))
def test_no_import_points_up_a_layer(name):
    level, package = _owner(name)
    for target in imports_of(name):
        if not target.startswith("drillctl"):
            continue
        t_level, t_package = _owner(target)
        assert t_package == package or t_level < level, (
            f"{name} (layer {level}, {package}) imports {target} (layer {t_level}, {t_package})")


def test_the_core_imports_only_numpy_scipy_numba_and_the_standard_library():
    std = sys.stdlib_module_names
    for name in MODULES:
        if not _in_core(name):
            continue
        for target in imports_of(name):
            top = target.split(".")[0]
            if top == "drillctl":
                assert _in_core(target) or target == "drillctl", (name, target)
            elif top != "__future__":
                assert top in std or top in CORE_THIRD_PARTY, f"{name} imports {target}"


def test_the_import_graph_has_no_cycle():
    graph = {n: {t for t in imports_of(n) if t in MODULES and t != n} for n in MODULES}
    # Tarjan's strongly connected components; any component of size > 1 is a cycle
    index, low, stack, on_stack, cycles = {}, {}, [], set(), []

    counter = [0]

    def visit(v):
        index[v] = low[v] = counter[0]
        counter[0] += 1
        stack.append(v)
        on_stack.add(v)
        for w in graph[v]:
            if w not in index:
                visit(w)
                low[v] = min(low[v], low[w])
            elif w in on_stack:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            comp = []
            while True:
                w = stack.pop()
                on_stack.discard(w)
                comp.append(w)
                if w == v:
                    break
            if len(comp) > 1:
                cycles.append(sorted(comp))

    sys.setrecursionlimit(max(sys.getrecursionlimit(), 10_000))
    for v in graph:
        if v not in index:
            visit(v)
    assert not cycles, f"import cycles: {cycles}"


def test_the_checker_sees_a_cycle_and_an_upward_import(tmp_path, monkeypatch):
    """The checks above must be able to fail: an import from the core up to the sweep is
    reported, and so is a cycle."""
    fake = dict(MODULES)
    up = tmp_path / "up.py"
    up.write_text("def f():\n    from ..sweep.plan import plan_sweep\n")
    fake["drillctl.plant.up"] = up
    a, b = tmp_path / "a.py", tmp_path / "b.py"
    a.write_text("from .b import x\n")
    b.write_text("def g():\n    from .a import y\n")
    fake["drillctl.io.a"], fake["drillctl.io.b"] = a, b
    monkeypatch.setattr(sys.modules[__name__], "MODULES", fake)
    with pytest.raises(AssertionError, match="imports drillctl.sweep.plan"):
        test_no_import_points_up_a_layer("drillctl.plant.up")
    with pytest.raises(AssertionError, match="import cycles"):
        test_the_import_graph_has_no_cycle()


@pytest.mark.parametrize("package", CORE)
def test_importing_a_core_package_loads_nothing_above_it(package):
    below = CORE[:CORE.index(package) + 1]
    code = (f"import sys, {package};"
            f"bad = sorted(m for m in sys.modules if m.startswith('drillctl.') and not m.startswith({below!r}));"
            "bad += [m for m in ('yaml', 'pydantic', 'h5py', 'pandas', 'matplotlib', 'numba') if m in sys.modules];"
            "assert not bad, bad")
    subprocess.run([sys.executable, "-c", code], check=True)


# ---- sizes: a module you can hold in your head, functions that fit on a screen -----------------
MAX_MODULE_LINES = 400      # lines of code: no blank, comment-only or docstring lines
MAX_FUNCTION_LINES = 60     # from the def to the last line, less the docstring
#: longer on purpose; each is named, with the reason, in the README's development map
LONGER = {"drillctl.control.ar_kernel.ar_fit"}
SOURCES = {**MODULES, **{f"benchmarks.{p.stem}": p for p in (ROOT.parent / "benchmarks").glob("*.py")}}


def _docstring_lines(node) -> set[int]:
    body = getattr(node, "body", None)
    if isinstance(body, list) and body and isinstance(body[0], ast.Expr) and isinstance(body[0].value, ast.Constant) \
            and isinstance(body[0].value.value, str):
        return set(range(body[0].lineno, body[0].end_lineno + 1))
    return set()


def code_lines(text: str) -> int:
    tree = ast.parse(text)
    doc = set().union(*(_docstring_lines(n) for n in ast.walk(tree)))
    return sum(1 for i, line in enumerate(text.splitlines(), 1)
               if line.strip() and not line.strip().startswith("#") and i not in doc)


def long_functions(name: str, text: str) -> dict[str, int]:
    out = {}
    for node in ast.walk(ast.parse(text)):
        if isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef)):
            n = node.end_lineno - node.lineno + 1 - len(_docstring_lines(node))
            if n > MAX_FUNCTION_LINES:
                out[f"{name}.{node.name}"] = n
    return out


@pytest.mark.parametrize("name", sorted(SOURCES))
def test_modules_and_functions_stay_small(name):
    text = SOURCES[name].read_text()
    assert code_lines(text) <= MAX_MODULE_LINES, f"{name}: {code_lines(text)} lines of code"
    too_long = {f: n for f, n in long_functions(name, text).items() if f not in LONGER}
    assert not too_long, f"functions over {MAX_FUNCTION_LINES} lines: {too_long}"


def test_the_longer_functions_are_explained_in_the_readme():
    readme = (ROOT.parent / "README.md").read_text()
    for qualname in LONGER:
        module, _, func = qualname.rpartition(".")
        assert long_functions(module, MODULES[module].read_text()), f"{qualname} is short now: drop it from LONGER"
        assert f"`{func}`" in readme, f"the README's development map does not say why {qualname} is long"


def test_the_size_check_counts_code_not_docstrings():
    body = "\n".join(f"    x{i} = {i}" for i in range(61))
    text = f'def f():\n    """doc\n\n    more doc\n    """\n{body}\n'
    assert long_functions("m", text) == {"m.f": 62}
    assert code_lines(text) == 62


def test_drillctl_core_is_a_deprecated_alias_of_the_domain_packages():
    """Issue #34, one release of compatibility: a notebook's ``from drillctl.core import ...``
    and ``from drillctl.core.plant import Plant`` keep working, with a DeprecationWarning."""
    code = ("import warnings\n"
            "with warnings.catch_warnings(record=True) as w:\n"
            "    warnings.simplefilter('always')\n"
            "    from drillctl.core import simulate, FrictionLaw, summary_metrics\n"
            "    from drillctl.core.plant import Plant\n"
            "    from drillctl.core.simulate import Problem\n"
            "import sys, drillctl.sim, drillctl.plant, drillctl.analysis, drillctl.core as core\n"
            "assert any(issubclass(x.category, DeprecationWarning) and 'drillctl.core' in str(x.message) for x in w)\n"
            "assert simulate is drillctl.sim.simulate and Problem is drillctl.sim.Problem\n"
            "assert Plant is drillctl.plant.Plant and FrictionLaw is drillctl.plant.FrictionLaw\n"
            "assert summary_metrics is drillctl.analysis.summary_metrics\n"
            "assert sorted(core.__all__) == sorted(core.PUBLIC)\n"
            "for old, new in core.MOVED.items():\n"
            "    assert sys.modules[f'drillctl.core.{old}'].__name__ == new, (old, new)\n")
    subprocess.run([sys.executable, "-c", code], check=True)
