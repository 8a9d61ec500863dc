"""What every YAML input file of drillctl shares (scenarios and study files): reading YAML with
a message that names the file and the line, the strict pydantic base model, and validation
errors reported as ``file: key.path: problem``.

The YAML reader (:class:`Loader`) reads only what a person reading the file would read: the
YAML 1.2 core schema, not PyYAML's YAML 1.1 defaults, and no construct whose meaning is easy to
mistake. So ``yes``/``no``/``on``/``off`` are strings (only ``true``/``false`` are booleans),
``5e-3`` is a number (YAML 1.1 needs ``5.0e-3``), ``1:30`` and ``2026-01-01`` are strings (YAML
1.1 reads 90 and a date), and these are errors: a key given twice in one mapping (YAML keeps
the last silently), an integer with a leading zero (``010``: octal 8 in YAML 1.1, ten in 1.2),
and merge keys ``<<`` (keys that arrive from elsewhere). Hostile input fails fast: an integer
of more than :data:`MAX_INT_DIGITS` digits, aliases that would expand to more than
:data:`MAX_NODES` values (a "billion laughs") and a circular alias are errors, and only regular
files are read (not ``/dev/zero`` or a FIFO), at most :data:`MAX_FILE_BYTES` of them.

The stream is read as YAML 1.2 says (§5.2 character encodings, §9 streams): UTF-8, UTF-16 or
UTF-32, told by a byte-order mark or by the NUL bytes around the first character; a byte-order
mark may begin each document prefix (the file's start, or after a document end marker ``...``,
before comment lines) and nowhere else; directives (``%YAML 1.2``, ``%TAG``), the markers ``---``
and ``...`` and comments before or after the document are accepted. A drillctl file is one
document: a stream of two or more is refused, naming the line where the second one starts.
"""
from __future__ import annotations

import difflib
import os
import re
import stat
import types
import typing
from pathlib import Path
from typing import Any, Iterable

import yaml
from pydantic import BaseModel, ConfigDict, ValidationError

from ..errors import ScenarioError

__all__ = ["StrictModel", "Loader", "load_yaml_text", "read_yaml", "format_errors", "keys_at", "did_you_mean",
           "IDENTIFIER", "FILE_NAME", "MAX_FILE_BYTES", "MAX_INT_DIGITS", "MAX_NODES"]

#: larger input files are refused before they are parsed [bytes]
MAX_FILE_BYTES = 1_000_000
#: longer integers are refused (a seed has at most 19 digits; int() of 10^5 digits takes seconds)
MAX_INT_DIGITS = 100
#: a document whose aliases expand to more values than this is refused (a file without aliases
#: of at most MAX_FILE_BYTES has fewer)
MAX_NODES = 1_000_000


class StrictModel(BaseModel):
    """Base of every file schema: unknown keys are errors, validated objects are frozen, and
    values are taken as typed — a number is a YAML number (``8.0``, not ``"8.0"`` or ``true``;
    an integer is accepted where a float is asked)."""

    model_config = ConfigDict(extra="forbid", frozen=True, strict=True)


class Loader(yaml.SafeLoader):
    """PyYAML's safe loader with the YAML 1.2 core schema's scalars and no ambiguous constructs
    (see the module docstring)."""

    yaml_implicit_resolvers: dict = {}

    def get_single_node(self):
        node = super().get_single_node()
        if node is not None:
            _check_expansion(node)
        return node

    def construct_mapping(self, node, deep=False):
        if not isinstance(node, yaml.MappingNode):
            return super().construct_mapping(node, deep)
        seen: dict = {}
        for key_node, _ in node.value:
            if key_node.tag == "tag:yaml.org,2002:merge" or (
                    isinstance(key_node, yaml.ScalarNode) and key_node.value == "<<" and key_node.style is None):
                raise yaml.constructor.ConstructorError(
                    None, None, "merge keys (<<) are not supported: write the keys out", key_node.start_mark)
            key = self.construct_object(key_node, deep=True)
            try:
                hash(key)
            except TypeError:
                raise yaml.constructor.ConstructorError(
                    None, None, "a mapping key must be a plain value", key_node.start_mark) from None
            if key in seen:
                raise yaml.constructor.ConstructorError(
                    None, None, f"duplicate key {key!r} (first on line {seen[key] + 1})", key_node.start_mark)
            seen[key] = key_node.start_mark.line
        return super().construct_mapping(node, deep)


def _children(node) -> list:
    if isinstance(node, yaml.MappingNode):
        return [n for pair in node.value for n in pair]
    return list(node.value) if isinstance(node, yaml.SequenceNode) else []


def _check_expansion(root) -> None:
    """Raise a ComposerError when the node graph has a cycle (a circular alias) or expands to
    more than :data:`MAX_NODES` values; each node is visited once (sizes are memoised), so an
    alias bomb is counted, not expanded."""
    size: dict[int, int] = {}                   # finished nodes: id -> expanded size
    acc, on_path = {id(root): 1}, {id(root)}
    stack = [(root, iter(_children(root)))]
    while stack:
        node, it = stack[-1]
        child = next(it, None)
        if child is None:
            stack.pop()
            on_path.discard(id(node))
            size[id(node)] = acc[id(node)]
            if stack:
                add, node = size[id(node)], stack[-1][0]
            else:
                continue
        elif id(child) in on_path:
            raise yaml.composer.ComposerError(None, None, "a circular alias (a value that contains itself)",
                                              child.start_mark)
        elif id(child) in size:
            add = size[id(child)]
        else:
            on_path.add(id(child))
            acc[id(child)] = 1
            stack.append((child, iter(_children(child))))
            continue
        acc[id(node)] += add
        if acc[id(node)] > MAX_NODES:
            raise yaml.composer.ComposerError(None, None, f"aliases expand to more than {MAX_NODES} values "
                                              "(an alias bomb?); write the values out", node.start_mark)


def _leading_zero(loader: Loader, node) -> None:
    raise yaml.constructor.ConstructorError(
        None, None, f"{node.value!r}: a number with a leading zero is ambiguous (octal in YAML 1.1); "
                    "write it without the zero, or quote it for a string", node.start_mark)


# YAML 1.2 core schema (https://yaml.org/spec/1.2.2/#1032-tag-resolution), plus the rejection above
Loader.add_implicit_resolver("tag:yaml.org,2002:null", re.compile(r"^(?:~|null|Null|NULL|)$"),
                             ["~", "n", "N", ""])
Loader.add_implicit_resolver("tag:yaml.org,2002:bool", re.compile(r"^(?:true|True|TRUE|false|False|FALSE)$"),
                             list("tTfF"))
Loader.add_implicit_resolver("tag:drillctl,leading-zero", re.compile(r"^[-+]?0[0-9]+$"),
                             list("-+0"))
Loader.add_implicit_resolver("tag:yaml.org,2002:int", re.compile(r"^(?:[-+]?[0-9]+|0o[0-7]+|0x[0-9a-fA-F]+)$"),
                             list("-+0123456789"))
Loader.add_implicit_resolver(
    "tag:yaml.org,2002:float",
    re.compile(r"^(?:[-+]?(?:\.[0-9]+|[0-9]+(?:\.[0-9]*)?)(?:[eE][-+]?[0-9]+)?"
               r"|[-+]?\.(?:inf|Inf|INF)|\.(?:nan|NaN|NAN))$"),
    list("-+.0123456789"))
def _int(loader: Loader, node) -> int:
    text = loader.construct_scalar(node)
    if len(text) > MAX_INT_DIGITS:
        raise yaml.constructor.ConstructorError(
            None, None, f"an integer of {len(text)} digits; at most {MAX_INT_DIGITS} are read", node.start_mark)
    return int(text, 0) if text.startswith(("0o", "0x")) else int(text)


def _float(loader: Loader, node) -> float:
    text = loader.construct_scalar(node).lower()
    return float(text.replace(".inf", "inf").replace(".nan", "nan"))


Loader.add_constructor("tag:drillctl,leading-zero", _leading_zero)
Loader.add_constructor("tag:yaml.org,2002:int", _int)
Loader.add_constructor("tag:yaml.org,2002:float", _float)


def _key_path(text: str, index: int) -> str | None:
    """The key path (``a.b.0``) of the node of ``text`` that starts at character ``index``, or
    of the key that does; None when none does (or the text cannot be composed). Each node is
    visited once (an alias repeats a node, and aliases of aliases would multiply the walk)."""
    seen: set[int] = set()

    def find(node, path: list[str]) -> list[str] | None:
        if id(node) in seen:
            return None
        seen.add(id(node))
        if isinstance(node, yaml.MappingNode):
            for key, value in node.value:
                name = str(key.value) if isinstance(key, yaml.ScalarNode) else "?"
                if key.start_mark.index == index:
                    return [*path, name]
                if (found := find(value, [*path, name])) is not None:
                    return found
        elif isinstance(node, yaml.SequenceNode):
            for i, item in enumerate(node.value):
                if (found := find(item, [*path, str(i)])) is not None:
                    return found
        elif node.start_mark.index == index:
            return path
        return None
    try:
        found = find(yaml.compose(text, Loader=Loader), [])
    except (yaml.YAMLError, RecursionError):
        return None
    return ".".join(found) if found else None


#: a document end marker (YAML 1.2 [204] c-document-end): ``...`` at the start of a line, then
#: white space, a comment or the end of the line
_DOCUMENT_END = re.compile(r"^\.\.\.(?:[ \t]|$)")


def _document_prefixes(text: str, source: str) -> str:
    """``text`` as PyYAML reads the stream YAML 1.2 allows ([211] l-yaml-stream): without the
    byte-order marks of document prefixes ([202] l-document-prefix ::= c-byte-order-mark?
    l-comment*: at the start of the stream, or after a document end marker, on the lines before
    the next document's content), and with the document end markers that precede every document
    (``...`` then a document: an l-document-suffix with no document before it) blanked, lines
    kept. ScenarioError naming the line of a byte-order mark anywhere else (inside a document,
    where [27] nb-char excludes it)."""
    if "\ufeff" not in text and "..." not in text:
        return text
    lines = text.split("\n")
    prefix, started = True, False
    for i, line in enumerate(lines):
        if prefix:
            line = lines[i] = line.lstrip("\ufeff")
            content = line.strip(" \t\r")
            if not started and _DOCUMENT_END.match(line):
                line = lines[i] = ""                  # no document before it: it ends none
                continue
            prefix = not content or content.startswith("#")
            started = started or not prefix
        if "\ufeff" in line:
            raise ScenarioError(f"{source}: a byte-order mark (U+FEFF) on line {i + 1}, inside the document; "
                                "YAML allows one only before a document (at the start of the file)")
        prefix = prefix or bool(_DOCUMENT_END.match(line))
    return "\n".join(lines)


def load_yaml_text(text: str, source: str = "<yaml>") -> Any:
    """Parse ``text`` with :class:`Loader`; ScenarioError naming ``source`` (and the line, and
    for a refused value, its key path). ``text`` is one YAML 1.2 stream of at most one document
    (see the module docstring)."""
    text = _document_prefixes(text, source)
    try:
        return yaml.load(text, Loader=Loader)
    except yaml.composer.ComposerError as err:
        mark = err.problem_mark
        if err.problem != "but found another document" or mark is None:
            return _yaml_error(err, text, source)
        raise ScenarioError(f"{source}: more than one YAML document: a second one starts on line "
                            f"{mark.line + 1} (after a --- or ... marker); a drillctl file holds one "
                            "document: remove the others, or put each in a file of its own") from None
    except yaml.YAMLError as err:
        return _yaml_error(err, text, source)
    except RecursionError:
        raise ScenarioError(f"{source}: not valid YAML: nested too deeply") from None


def _yaml_error(err: yaml.YAMLError, text: str, source: str):
    """Raise the ScenarioError of a YAML error: the file, the line and column, the problem (and
    for a refused value, its key path)."""
    mark = getattr(err, "problem_mark", None)
    where = f" (line {mark.line + 1}, column {mark.column + 1})" if mark else ""
    problem = str(getattr(err, "problem", err))
    if isinstance(err, yaml.constructor.ConstructorError) and mark is not None:
        if key := _key_path(text, mark.index):
            problem = f"{key}: {problem}"
    if "'\\t'" in problem:
        problem += " (a tab: YAML indents with spaces only)"
    raise ScenarioError(f"{source}: not valid YAML{where}: {problem}") from None


def read_yaml(path: str | Path) -> Any:
    """The YAML document in ``path`` (UTF-8, UTF-16 or UTF-32 as YAML 1.2 tells them, at most
    :data:`MAX_FILE_BYTES` bytes), read by :func:`load_yaml_text`; ScenarioError naming the file
    (and line)."""
    path = Path(path)
    try:
        if not stat.S_ISREG(os.stat(path).st_mode):        # /dev/zero never ends, a FIFO blocks on open
            raise ScenarioError(f"{path}: not a regular file; an input must be a regular file")
        with open(path, "rb") as f:
            data = f.read(MAX_FILE_BYTES + 1)               # the cap applied while reading
    except OSError as err:
        raise ScenarioError(f"{path}: cannot read: {err.strerror or err}") from None
    if len(data) > MAX_FILE_BYTES:
        raise ScenarioError(f"{path}: more than {MAX_FILE_BYTES} bytes; an input file may have at most "
                            f"{MAX_FILE_BYTES}")
    encoding = _encoding(data)
    try:
        text = data.decode(encoding)
    except UnicodeDecodeError as err:
        raise ScenarioError(f"{path}: not {encoding.upper()} text (byte {err.start}); YAML files are UTF-8 "
                            "(or UTF-16/32 with a byte-order mark): save the file as UTF-8") from None
    if "\x00" in text:
        raise ScenarioError(f"{path}: not plain UTF-8 text: it holds NUL characters (a binary file?)")
    return load_yaml_text(text, str(path))


#: the byte-order marks of YAML 1.2 §5.2, longest first (UTF-32LE's begins as UTF-16LE's)
_BOMS = ((b"\x00\x00\xfe\xff", "utf-32-be"), (b"\xff\xfe\x00\x00", "utf-32-le"), (b"\xfe\xff", "utf-16-be"),
         (b"\xff\xfe", "utf-16-le"), (b"\xef\xbb\xbf", "utf-8"))


def _encoding(data: bytes) -> str:
    """The character encoding of a YAML stream (1.2 §5.2): its byte-order mark's, else the one
    the NUL bytes around an ASCII first character show, else UTF-8. Decoded with it, the text
    keeps its byte-order mark, which :func:`load_yaml_text` drops where YAML allows one."""
    for bom, encoding in _BOMS:
        if data.startswith(bom):
            return encoding
    head = data[:4]
    if len(head) == 4 and head[:3] == b"\x00\x00\x00":
        return "utf-32-be"
    if len(head) == 4 and head[1:] == b"\x00\x00\x00":
        return "utf-32-le"
    if len(head) >= 2 and head[0] == 0:
        return "utf-16-be"
    if len(head) >= 2 and head[1] == 0:
        return "utf-16-le"
    return "utf-8"


def _kind_of(tp: Any) -> str | None:
    """The ``kind`` literal of a model (a member of a tagged union), or None."""
    field = getattr(tp, "model_fields", {}).get("kind")
    args = typing.get_args(field.annotation) if field is not None else ()
    return args[0] if len(args) == 1 and isinstance(args[0], str) else None


def keys_at(tp: Any, loc: Iterable[Any]) -> list[str] | None:
    """The keys the model reached from ``tp`` by the pydantic error location ``loc`` allows
    (aliases as the file writes them); None when ``loc`` does not lead to a model. A union's tag
    in ``loc`` (``controllers.0.adaptive``) picks the member of that ``kind``."""
    loc = list(loc)
    while typing.get_origin(tp) is typing.Annotated:
        tp = typing.get_args(tp)[0]
    origin, args = typing.get_origin(tp), typing.get_args(tp)
    if isinstance(tp, type) and issubclass(tp, BaseModel):
        fields = {(f.alias or k): f for k, f in tp.model_fields.items()}
        if not loc:
            return list(fields)
        field = fields.get(loc[0]) or tp.model_fields.get(loc[0])
        return keys_at(field.annotation, loc[1:]) if field is not None else None
    if origin in (list, tuple) and args and loc and isinstance(loc[0], int):
        return keys_at(args[0], loc[1:])
    if origin is dict and len(args) == 2 and loc:
        return keys_at(args[1], loc[1:])
    if origin in (typing.Union, types.UnionType):
        members = [a for a in args if a is not type(None)]
        if loc:
            for m in members:
                inner, tags = m, []
                while typing.get_origin(inner) is typing.Annotated:
                    tags += [getattr(x, "tag", None) for x in typing.get_args(inner)[1:]]
                    inner = typing.get_args(inner)[0]
                if _kind_of(inner) == loc[0] or loc[0] in tags:      # its kind, or its union Tag
                    return keys_at(inner, loc[1:])
        for m in members:
            if (found := keys_at(m, loc)) is not None:
                return found
    return None


def did_you_mean(key: str, allowed: Iterable[str]) -> str:
    """`` (did you mean 'x'?)`` for the allowed key closest to ``key``: one that differs only in
    case, else the closest by difflib; "" when none is close."""
    allowed = list(allowed)
    same = [a for a in allowed if str(a).lower() == str(key).lower()]     # T_b: T_B, not T_C
    close = same or difflib.get_close_matches(str(key), allowed, n=1, cutoff=0.6)
    return f" (did you mean {close[0]!r}?)" if close else ""


def _value_error_line(loc: list[str], msg: str, prefix: str) -> str:
    """The line of one problem a value check found at ``loc`` (``key.path: problem`` names its key)."""
    head = re.match(r"^([A-Za-z_][A-Za-z0-9_]*(?:\.[A-Za-z0-9_]+)*): (.*)$", msg, re.S)
    if head:
        loc, msg = loc + head.group(1).split("."), head.group(2)
    loc = [*prefix.split("."), *loc] if prefix else loc
    return f"  {'.'.join(loc) or '(top level)'}: {msg}"


def format_errors(source: str, err: ValidationError, what: str = "scenario", *,
                  drop: Iterable[str] = (), tags: str = "", union_tags: Iterable[str] = (),
                  field_tags: dict[str, tuple[str, ...]] | None = None,
                  model: Any = None, prefix: str = "") -> str:
    """One line per error: ``  key.path: problem``, under ``source: invalid <what>``; the key
    path is the one ``--set`` takes.

    ``drop`` are leading path components to leave out (a wrapper's field, a union's
    discriminator tag); ``tags`` names the valid ``kind`` values for a bad discriminator at the
    top; ``union_tags`` are the ``kind`` values of a list of tagged items (e.g. controllers),
    ``field_tags`` the tags of a field holding a union (``plant``: ``chain``, ``distributed``),
    which pydantic puts into the path after the item's index and which are left out. With
    ``model`` (the class validated), an unknown key names the closest allowed key; ``prefix``
    is the key path of what was validated inside its file (``controllers.3``)."""
    drop, union_tags, field_tags = set(drop), set(union_tags), dict(field_tags or {})
    lines = [f"{source}: invalid {what}"]
    for e in err.errors():
        raw = list(e["loc"])
        loc = [str(p) for j, p in enumerate(raw)
               if not (p in union_tags and j and isinstance(raw[j - 1], int))
               and not (j and p in field_tags.get(raw[j - 1], ()))]
        while loc and loc[0] in drop:
            loc = loc[1:]
        msg = "unknown key" if e["type"] == "extra_forbidden" else e["msg"]
        if e["type"] == "extra_forbidden" and model is not None:
            msg += did_you_mean(raw[-1], keys_at(model, raw[:-1]) or ())
        if e["type"] == "value_error":
            msg = str(e.get("ctx", {}).get("error", msg))
            # a check of several fields names the one it blames first: "key.path: problem"; a
            # check that found several problems gives one such line each
            *more, msg = msg.split("\n")
            for one in more:
                lines.append(_value_error_line(loc, one, prefix))
            head = re.match(r"^([A-Za-z_][A-Za-z0-9_]*(?:\.[A-Za-z0-9_]+)*): (.*)$", msg, re.S)
            if head:
                loc, msg = loc + head.group(1).split("."), head.group(2)
        if e["type"] == "stage_kind" and isinstance(e.get("input"), dict) and "expected_tags" in e.get("ctx", {}):
            # a friction stage's kind: pydantic's context has the kinds, the stage its kind
            e = {**e, "type": "union_tag_invalid", "ctx": {**e["ctx"], "tag": e["input"].get("kind")}}
        if e["type"] == "union_tag_invalid" and "expected_tags" in e.get("ctx", {}):
            tag, kinds = e["ctx"]["tag"], re.findall(r"'([^']*)'", e["ctx"]["expected_tags"])
            msg = f"unknown kind {tag!r}{did_you_mean(tag, kinds)}; the kinds: {', '.join(kinds)}"
            loc = ["kind"] if tags and not loc else loc + ["kind"]
        elif e["type"] in ("union_tag_invalid", "union_tag_not_found", "stage_kind"):
            loc, msg = (["kind"], f"{msg} ({tags})") if tags and not loc else (loc + ["kind"], msg)
        loc = [*prefix.split("."), *loc] if prefix else loc
        lines.append(f"  {'.'.join(loc) or '(top level)'}: {msg}")
    return "\n".join(lines)


#: a name that is also a column or a variable: a letter, then letters, digits, underscores
IDENTIFIER = r"^[A-Za-z][A-Za-z0-9_]*$"
#: a name that becomes a file or folder name: letters, digits, ``_ . -``, not starting with a dot
#: or a dash (so never ``..``, a hidden file or an option)
FILE_NAME = r"^[A-Za-z0-9_][A-Za-z0-9_.-]*$"
