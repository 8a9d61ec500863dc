"""What the docs say of time, progress and counts is what the tool does (issue #24): every
timing quoted is a row of the README's `make bench` table, with its date and machine; the
install shows its steps; the number of studies `make sweeps` runs; what an SSI above 1 means."""
from __future__ import annotations

import re
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
#: the prose that may state times: the README, docs/ (performance.md is a dated log) and the CLI
PROSE = [ROOT / "README.md", *sorted(p for p in (ROOT / "docs").glob("*.md") if p.name != "performance.md"),
         ROOT / "Makefile", *sorted((ROOT / "drillctl" / "cli").glob("*.py"))]
MEASURED = re.compile(r"measured by `make bench` on (\d{4}-\d\d-\d\d) on (\d+) CPUs: ([^;)]*)")
#: a wall time stated without a measurement (the paper's own "about 2 s" of settling is simulated time)
UNMEASURED = re.compile(r"\b(about|~) ?(\d+(\.\d+)?|four|a few) ?(s|seconds|minutes)\b|\d+-\d+ minutes"
                        r"|a few minutes")


def _bench_table() -> str:
    text = (ROOT / "README.md").read_text()
    return text[text.index("<!-- bench-table:begin -->"):text.index("<!-- bench-table:end -->")]


def test_every_timing_quoted_is_a_value_of_the_bench_table_of_that_date_and_machine():
    table = _bench_table()
    date = re.search(r"Measured by `make bench` on (\d{4}-\d\d-\d\d)", table).group(1)
    cpus = re.search(r"^(\d+) CPUs,", table, re.M).group(1)
    quoted = 0
    for path in PROSE:
        for m in MEASURED.finditer(path.read_text()):
            where = f"{path.relative_to(ROOT)}: {m.group(0)}"
            assert (m.group(1), m.group(2)) == (date, cpus), f"{where}: the table is of {date}, {cpus} CPUs"
            for value in re.findall(r"\d+\.\d+ s", m.group(3)):
                assert re.search(rf"(?<![\d.]){re.escape(value.split()[0])}(?![\d])", table), \
                    f"{where}: {value} is not in the bench table"
                quoted += 1
    assert quoted >= 4


def test_no_wall_time_is_stated_unmeasured():
    bad = []
    for path in PROSE:
        for n, line in enumerate(path.read_text().splitlines(), 1):
            if re.match(r"\| 4\.\d", line) or any(w in line for w in ("paper", "settl", "converg")):   # the paper's
                continue
            if UNMEASURED.search(line):
                bad.append(f"{path.relative_to(ROOT)}:{n}: {line.strip()}")
    assert not bad, "\n".join(bad)


def test_make_install_says_what_each_step_does_and_shows_the_long_one():
    text = (ROOT / "Makefile").read_text()
    recipes = re.findall(r"^\$\((STAMP|DEV)\):.*\n((?:\t.*\n)+)", text, re.M)
    assert len(recipes) == 2
    for _, body in recipes:
        lines = body.splitlines()
        for i, line in enumerate(lines):
            if "pip install" in line or " -m venv" in line:
                assert lines[i - 1].startswith("\t@echo \"install: "), line
    assert "\t$(BIN)/pip install -e .\n" in text and '\t$(BIN)/pip install -e ".[dev]"\n' in text   # pip's own lines


def test_the_docs_count_the_studies_make_sweeps_runs():
    text = (ROOT / "Makefile").read_text()
    sweeps = re.search(r"^SWEEPS\s*:=((?:.*\\\n)*.*)", text, re.M).group(1)
    n = len(re.findall(r"scenarios/sweeps/\S+\.yaml", sweeps))
    word = {5: "five", 6: "six", 7: "seven", 8: "eight", 9: "nine", 10: "ten", 11: "eleven", 12: "twelve",
            13: "thirteen", 14: "fourteen", 15: "fifteen"}[n]
    for doc in (ROOT / "README.md", ROOT / "docs" / "usage.md"):
        (line,) = [ln for ln in doc.read_text().splitlines() if re.match(r"make sweeps +#", ln)]
        assert f"all {word}" in line, (doc.name, line)


def test_the_docs_say_what_a_stick_slip_severity_above_1_means():
    for doc in ("README.md", "docs/model.md", "docs/results.md"):
        text = (ROOT / doc).read_text()
        assert "1 = full stick" not in text and "(1 =\nfull stick)" not in text, doc
        assert "above 1 when the swing exceeds twice the mean" in text.replace("\n", " "), doc


def test_the_fig06_sweep_cites_only_what_the_repository_holds():
    comments = [ln for ln in (ROOT / "scenarios/sweeps/fig06_noise.yaml").read_text().splitlines()
                if ln.lstrip().startswith("#")]
    assert not [ln for ln in comments if "SPEC" in ln]
    for ref in re.findall(r"[\w/]+\.(?:yaml|md)", " ".join(comments)):
        assert (ROOT / ref).is_file(), ref
