"""The documentation stands on its own: the generated pages match the code, every link and every
repository path named in README.md and docs/ exists in a clean clone, nothing points outside the
repository, the snippets of docs/results.md run, and what each domain package exports is documented."""
from __future__ import annotations

import dataclasses
import importlib.util
import inspect
import re
import subprocess
import sys
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[1]
DOCS = REPO / "docs"
PAGES = [REPO / "README.md", *sorted(DOCS.glob("*.md"))]


def _gen_docs():
    spec = importlib.util.spec_from_file_location("gen_docs", REPO / "scripts" / "gen_docs.py")
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


gen_docs = _gen_docs()


# ---- the generated pages -------------------------------------------------------------------
def _diff_hint(path: Path) -> str:
    return f"{path.relative_to(REPO)} differs from what the code writes: run `make docs` and commit it"


def test_scenarios_md_is_what_the_schema_gives():
    assert (DOCS / "scenarios.md").read_text() == gen_docs.scenarios_md(), _diff_hint(DOCS / "scenarios.md")


def test_results_md_tables_are_what_a_run_writes():
    text = (DOCS / "results.md").read_text()
    assert text == gen_docs.fill_blocks(text, gen_docs.results_blocks(), "docs/results.md"), _diff_hint(
        DOCS / "results.md")


def test_studies_md_tables_are_the_readmes():
    text = (DOCS / "studies.md").read_text()
    readme = (REPO / "README.md").read_text()
    assert text == gen_docs.fill_blocks(text, gen_docs.studies_blocks(readme), "docs/studies.md"), _diff_hint(
        DOCS / "studies.md")


def _fields():
    """(model name, field, has a schema description) of every model of the four file kinds."""
    out = []
    for schema in (gen_docs.scenario_schema(), *gen_docs.study_schemas()):
        for name, _ in schema.order():
            for key, prop in schema.node(name).get("properties", {}).items():
                out.append((name, key, bool(prop.get("description"))))
    return out


def test_every_field_is_described_once():
    """A field has a description in the schema or a note in gen_docs.NOTES, never both and never
    neither; every note names a real field."""
    fields = _fields()
    known = {f"{m}.{k}" for m, k, _ in fields}
    assert set(gen_docs.NOTES) <= known, f"notes for no field: {sorted(set(gen_docs.NOTES) - known)}"
    both = [f"{m}.{k}" for m, k, d in fields if d and f"{m}.{k}" in gen_docs.NOTES]
    assert not both, f"described in the schema now, drop the note in scripts/gen_docs.py: {both}"
    neither = [f"{m}.{k}" for m, k, d in fields if not d and f"{m}.{k}" not in gen_docs.NOTES]
    assert not neither, f"fields without a description (add one in the schema): {neither}"


def test_generated_blocks_are_kept_in_the_readme():
    readme = (REPO / "README.md").read_text()
    for name in ("paper-table", "sweep-table", "choices-table", "bench-table", "sweeps-doc"):
        assert readme.count(f"<!-- {name}:begin -->") == 1 and readme.count(f"<!-- {name}:end -->") == 1, name
    assert "\n## What is tried\n" in readme and "\n## Development\n" in readme


# ---- links and paths -----------------------------------------------------------------------
TOP = ({p.name for p in REPO.iterdir()} | {"results"}) - {".git", ".venv", ".pytest_cache", ".hypothesis"}
LINK = re.compile(r"(?<!!)\[[^\]\n]*\]\(([^)\s]+)\)")
CODE = re.compile(r"`([^`\n]+)`")
FENCE = re.compile(r"^```[^\n]*\n(.*?)^```", re.S | re.M)
WRITTEN = re.compile(r"writ", re.I)             # a section that says a command writes the path


def slug(heading: str) -> str:
    """GitHub's anchor of a heading: lower case, punctuation dropped, spaces to hyphens."""
    text = re.sub(r"<[^>]+>", "", heading).strip().lower()
    text = re.sub(r"[^\w\- ]", "", text, flags=re.U)
    return text.replace(" ", "-")


def anchors(text: str) -> set[str]:
    body = FENCE.sub("", text)
    out = {slug(m.group(1)) for m in re.finditer(r"^#{1,6} (.+)$", body, re.M)}
    return out | set(re.findall(r'<a id="([^"]+)"></a>', text))


def _expand(token: str) -> list[str]:
    m = re.search(r"\{([^{}]*)\}", token)
    if not m:
        return [token]
    return [x for part in m.group(1).split(",") for x in _expand(token[:m.start()] + part + token[m.end():])]


def _sections(text: str) -> list[str]:
    """The text cut at its headings (a code block stays whole)."""
    out, cur, fenced = [], [], False
    for line in text.splitlines(keepends=True):
        if line.startswith("```"):
            fenced = not fenced
        if not fenced and re.match(r"#{1,6} ", line) and cur:
            out.append("".join(cur))
            cur = []
        cur.append(line)
    return out + ["".join(cur)]


def repo_paths(text: str) -> list[tuple[str, str]]:
    """(path, the section it is in) for every token that names a path of the repository: in
    backticks or in a code block, starting with a top-level entry of the repository."""
    out = []
    for section in _sections(text):
        tokens = CODE.findall(FENCE.sub("", section))
        for block in FENCE.findall(section):
            tokens += block.split()
        for tok in tokens:
            tok = tok.strip("'\",;:()")
            for path in _expand(tok):
                if "<" in path or "$" in path or path.startswith(("-", "/", "http")):
                    continue
                first = path.split("/")[0]
                if first in TOP and (first != path or "." in path or path in TOP):
                    out.append((path, section))
    return out


def _ignored(path: Path) -> bool:
    """Whether git ignores ``path`` (it would not be in a clean clone); False without git."""
    try:
        res = subprocess.run(["git", "-C", str(REPO), "check-ignore", "-q", str(path)], capture_output=True)
    except OSError:
        return False
    return res.returncode == 0


def broken(page: Path) -> list[str]:
    text = page.read_text()
    bad = []
    for target in LINK.findall(text):
        if re.match(r"[a-z]+:", target):
            continue
        path, _, frag = target.partition("#")
        dest = (page.parent / path).resolve() if path else page
        if not dest.is_relative_to(REPO):
            bad.append(f"{target}: outside the repository")
        elif not dest.exists() or _ignored(dest):
            bad.append(f"{target}: no such file in the repository")
        elif frag and dest.suffix == ".md" and frag not in anchors(dest.read_text()):
            bad.append(f"{target}: no heading or anchor #{frag} in {dest.relative_to(REPO)}")
    for path, section in repo_paths(text):
        if path == "results" or path.startswith("results/"):
            if not WRITTEN.search(section):
                bad.append(f"`{path}`: a results/ path the text does not say a command writes")
            continue
        found = list(REPO.glob(path)) if "*" in path else [REPO / path]
        if not found or not all(p.exists() and not _ignored(p) for p in found):
            bad.append(f"`{path}`: no such path in the repository")
    return bad


@pytest.mark.parametrize("page", PAGES, ids=lambda p: str(p.relative_to(REPO)))
def test_links_and_paths_resolve(page):
    assert not broken(page), f"{page.relative_to(REPO)}: {broken(page)}"


def test_the_link_checker_can_fail(tmp_path, monkeypatch):
    fake = tmp_path / "page.md"
    fake.write_text("# Title\n\nSee [x](nosuch.md), [y](#title), [z](#nothing), `drillctl/core/nosuch.py`,\n"
                    "`scenarios/*.nope`, `results/x.csv`.\n\n## Output\n\n`results/y.csv` is written by make paper.\n")
    monkeypatch.setattr(sys.modules[__name__], "REPO", tmp_path)
    monkeypatch.setattr(sys.modules[__name__], "TOP", TOP | {"results"})
    found = broken(fake)
    assert any("nosuch.md" in b for b in found) and any("#nothing" in b for b in found)
    assert any("nosuch.py" in b for b in found) and any("*.nope" in b for b in found)
    assert any("results/x.csv" in b for b in found) and not any("results/y.csv" in b for b in found)
    assert not any("#title" in b for b in found)


def test_nothing_points_outside_the_repository():
    sources = [*PAGES, *sorted((REPO / "drillctl").rglob("*.py"))]
    for path in sources:
        text = path.read_text()
        for word in ("shared/", "SPEC"):
            assert word not in text, f"{path.relative_to(REPO)} names {word!r}: a file outside the repository"


# ---- the snippets of docs/results.md ---------------------------------------------------------
def test_the_snippets_of_results_md_run(tmp_path, monkeypatch, capsys):
    pytest.importorskip("xarray")
    pytest.importorskip("h5netcdf")
    from drillctl.run.scenario import run_scenario
    from drillctl.scenario import load_scenario

    scn = load_scenario(REPO / "scenarios" / "single_friction.yaml", ["duration=0.5"])
    run_scenario(scn, tmp_path / "results" / "single_friction", plots=False, progress=False)
    monkeypatch.chdir(tmp_path)
    text = (DOCS / "results.md").read_text()
    blocks = re.findall(r"^```python\n(.*?)^```", text, re.S | re.M)
    assert len(blocks) >= 4
    for code in blocks:
        if "results/sweeps/" in code:
            continue                    # needs a finished sweep
        exec(compile(code, "docs/results.md", "exec"), {})


# ---- docstrings of the public API ------------------------------------------------------------
def _words(doc: str | None) -> set[str]:
    return set(re.findall(r"[A-Za-z_][A-Za-z_0-9]*", doc or ""))


def _missing(name: str, obj) -> list[str]:
    doc = inspect.getdoc(obj)
    if not doc:
        return [f"{name}: no docstring"]
    out = []
    if inspect.isclass(obj):
        if dataclasses.is_dataclass(obj):
            out += [f"{name}: field {f.name}" for f in dataclasses.fields(obj) if f.name not in _words(doc)]
        init = vars(obj).get("__init__")
        if init is not None and not dataclasses.is_dataclass(obj):
            out += [f"{name}(): argument {p}" for p in list(inspect.signature(init).parameters)[1:]
                    if p not in _words(doc) | _words(inspect.getdoc(init))]
        for key, member in vars(obj).items():
            if key.startswith("_"):
                continue
            fn = member.__func__ if isinstance(member, (staticmethod, classmethod)) else member
            if isinstance(fn, property) or inspect.isfunction(fn):
                mdoc = inspect.getdoc(fn)
                if not mdoc:
                    out.append(f"{name}.{key}: no docstring")
                elif inspect.isfunction(fn):
                    args = list(inspect.signature(fn).parameters)
                    args = args if isinstance(member, staticmethod) else args[1:]
                    out += [f"{name}.{key}: argument {p}" for p in args if p not in _words(mdoc)]
    elif callable(obj):
        out += [f"{name}: argument {p}" for p in inspect.signature(obj).parameters if p not in _words(doc)]
    return out


@pytest.mark.parametrize("package", ["plant", "sensing", "control", "sim", "analysis"])
def test_what_each_domain_package_exports_is_documented(package):
    """help() in a notebook tells enough: every exported class and function has a docstring that
    names each of its arguments (or dataclass fields), and every public method has one."""
    import importlib

    import drillctl

    pkg = importlib.import_module(f"drillctl.{package}")
    assert inspect.getdoc(drillctl) and inspect.getdoc(pkg)
    missing = [m for name in pkg.__all__ for m in _missing(name, getattr(pkg, name))]
    assert not missing, missing


def test_no_heading_of_the_field_reference_names_a_path_twice_and_gitignore_keeps_only_what_exists():
    """Issue #40: "`controllers[] (kind: adaptive)`, `controllers[] (kind: adaptive)`" headed
    each union's table; .gitignore un-ignored a results/README.md that does not exist."""
    for line in (DOCS / "scenarios.md").read_text().splitlines():
        if line.startswith("### "):
            paths = re.findall(r"`([^`]+)`", line.split(" — ")[0])
            assert len(paths) == len(set(paths)), line
    for line in (REPO / ".gitignore").read_text().splitlines():
        if line.startswith("!"):
            assert (REPO / line[1:].rstrip("/")).exists(), line
