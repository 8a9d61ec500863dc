"""YAML 1.2 streams (chapter 9) and encodings (§5.2): every well-formed single-document stream
the specification allows is read as the plain document is; what it refuses is refused, and a
stream of several documents is refused naming the line of the second (issue #23)."""
from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import pytest

from drillctl.errors import ScenarioError
from drillctl.scenario import load_scenario
from drillctl.scenario.yamlfile import read_yaml

ROOT = Path(__file__).resolve().parents[2]
#: a scenario without comments (so that the streams below put them where they test them)
BODY = "\n".join(line for line in (ROOT / "scenarios" / "single_friction.yaml").read_text().splitlines()
                 if line.strip() and not line.lstrip().startswith("#")) + "\n"
BOM = "\ufeff"
N = BODY.count("\n")             # lines of BODY

ALLOWED = {
    "plain": BODY,
    "yaml-1.2-directive": "%YAML 1.2\n---\n" + BODY,
    "yaml-1.1-directive": "%YAML 1.1\n---\n" + BODY,          # read by the 1.2 core schema all the same
    "tag-directive": "%TAG !d! tag:example.com,2026:\n---\n" + BODY,
    "reserved-directive": "%FOO bar baz\n---\n" + BODY,        # [86] ns-reserved-directive: ignored
    "directives-end-marker": "---\n" + BODY,
    "document-end-marker": BODY + "...\n",
    "both-markers": "---\n" + BODY + "...\n",
    "end-marker-then-comments": BODY + "... # done\n# nothing follows\n",
    "comments-before-a-bare-document": "# one\n\n  # two, indented\n" + BODY,
    "comments-before-the-directive": "# header\n%YAML 1.2\n# more\n---\n" + BODY,
    "leading-bom": BOM + BODY,                                 # [202] l-document-prefix
    "bom-before-comments": BOM + "# header\n" + BODY,
    "bom-before-the-directive": BOM + "%YAML 1.2\n---\n" + BODY,
    "bom-per-document-prefix": BOM + "# a\n" + BOM + "# b\n" + BODY,   # l-document-prefix*
    "bom-after-the-end-marker": BODY + "...\n" + BOM + "# trailing comment\n",
    "crlf-line-breaks": BODY.replace("\n", "\r\n"),
    "end-marker-before-the-document": "...\n" + BODY,         # [211]: l-document-suffix+ first
    "prefixes-and-end-markers-before": BOM + "# a\n...\n" + BOM + "...\n# b\n" + BODY,
}
ENCODINGS = {   # §5.2: UTF-8, UTF-16 and UTF-32, by byte-order mark or by the NULs of the first character
    "utf-8-bom": b"\xef\xbb\xbf" + BODY.encode(),
    "utf-16-le-bom": BODY.encode("utf-16"),
    "utf-16-be-bom": b"\xfe\xff" + BODY.encode("utf-16-be"),
    "utf-16-le": BODY.encode("utf-16-le"),
    "utf-16-be": BODY.encode("utf-16-be"),
    "utf-32-le-bom": BODY.encode("utf-32"),
    "utf-32-be-bom": b"\x00\x00\xfe\xff" + BODY.encode("utf-32-be"),
    "utf-32-le": BODY.encode("utf-32-le"),
    "utf-32-be": BODY.encode("utf-32-be"),
}


@pytest.fixture(scope="module")
def plain(tmp_path_factory):
    path = tmp_path_factory.mktemp("plain") / "single_friction.yaml"
    path.write_text(BODY)
    return read_yaml(path), load_scenario(path).to_yaml()


@pytest.mark.parametrize("data", [*ALLOWED.values(), *ENCODINGS.values()], ids=[*ALLOWED, *ENCODINGS])
def test_every_single_document_stream_the_spec_allows_is_read_as_the_document(data, plain, tmp_path):
    path = tmp_path / "s.yaml"
    path.write_bytes(data if isinstance(data, bytes) else data.encode())
    assert read_yaml(path) == plain[0]
    assert load_scenario(path).to_yaml() == plain[1]


@pytest.mark.parametrize("text, needle", [
    (BODY + "---\nname: other\n", f"more than one YAML document: a second one starts on line {N + 1}"),
    (BODY + "...\n---\nname: other\n", f"a second one starts on line {N + 2}"),
    ("---\n" + BODY + "---\n", f"a second one starts on line {N + 2}"),
    (BODY + "...\n%YAML 1.2\n---\nname: other\n", "more than one YAML document"),
    ("name: x\n" + BOM + "duration: 1.0\n", "a byte-order mark (U+FEFF) on line 2, inside the document"),
    ("name: x\ndescription: a" + BOM + "b\n", "on line 2, inside the document"),
    ("%YAML 1.2\n" + BOM + "---\n" + BODY, "on line 2, inside the document"),   # not in a document prefix
    ("%YAML 2.0\n---\n" + BODY, "version 1.* is required"),
    ("%YAML 1.2\n%YAML 1.2\n---\n" + BODY, "duplicate YAML directive"),
    ("%YAML 1.2\n" + BODY, "line 2"),                         # a directive needs the --- marker
    ("%YAML 1.2\n...\n" + BODY, "line 2"),                    # ... a directive ends no document
], ids=["second-after-start", "second-after-end", "empty-second", "second-with-directive", "bom-inside",
        "bom-in-a-value", "bom-after-a-directive", "yaml-2.0", "two-yaml-directives", "directive-without-marker",
        "directive-then-end-marker"])
def test_what_the_spec_refuses_is_refused_naming_the_file(text, needle, tmp_path):
    path = tmp_path / "s.yaml"
    path.write_text(text)
    with pytest.raises(ScenarioError, match="^" + str(path)) as err:
        read_yaml(path)
    assert needle in str(err.value)


def test_a_utf16_scenario_validates_from_the_cli(tmp_path):
    path = tmp_path / "s.yaml"
    path.write_bytes(BODY.encode("utf-16"))
    proc = subprocess.run([sys.executable, "-m", "drillctl", "validate", str(path)], capture_output=True,
                          text=True, timeout=60)
    assert proc.returncode == 0 and f"{path}: ok" in proc.stdout, proc.stdout + proc.stderr


def test_latin1_is_not_yaml(tmp_path):
    path = tmp_path / "s.yaml"
    path.write_bytes(BODY.replace("Table 2", "Caf\xe9").encode("latin-1"))
    with pytest.raises(ScenarioError, match="not UTF-8 text"):
        read_yaml(path)
