"""drillctl reproduce: the CI run (``--quick``) held against results/reference/, a claim broken on
purpose, a changed run refused, the same bytes on a rerun, and the README's tables (drillctl
report) judged by the same claims on other folders."""
from __future__ import annotations

import hashlib
import json
import math
import re
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

from drillctl.errors import InputError
from drillctl.paper.claims import ClaimResult, _deviation, compare_reference, write_reference
from drillctl.paper.criteria import check_expr, evaluate, verdict
from drillctl.paper.table import load_table

ROOT = Path(__file__).resolve().parents[2]
EXE = str(Path(sys.executable).with_name("drillctl"))
TABLE = load_table(ROOT / "scenarios/paper/claims.yaml")


def _reproduce(cwd: Path, *args: str, timeout: float = 400) -> subprocess.CompletedProcess:
    return subprocess.run([EXE, "reproduce", *args], cwd=cwd, capture_output=True, text=True, timeout=timeout)


def _tree(tmp: Path) -> Path:
    """A scratch copy of what reproduce reads (scenarios/, results/reference/)."""
    shutil.copytree(ROOT / "scenarios", tmp / "scenarios")
    shutil.copytree(ROOT / "results/reference", tmp / "results/reference")
    return tmp


def _digests(folder: Path) -> dict[str, str]:
    return {str(p.relative_to(folder)): hashlib.sha256(p.read_bytes()).hexdigest()
            for p in sorted(folder.rglob("*")) if p.suffix in (".png", ".md", ".html")}


@pytest.fixture(scope="module")
def quick(tmp_path_factory) -> tuple[Path, subprocess.CompletedProcess]:
    """``drillctl reproduce --quick`` in the repository, into a scratch folder: the CI run."""
    out = tmp_path_factory.mktemp("repro") / "quick"
    proc = _reproduce(ROOT, "--quick", "--jobs", "2", "--out", str(out))
    return out, proc


# ---- the table -------------------------------------------------------------------------------
def test_the_table_has_every_figure_and_every_row_of_spec_section_7():
    figs = {f.fig for f in TABLE.figures}
    # SPEC §6: Figs 3-19 (18 and 19 as a and b) and 21; Fig 20 is a drawing of the model
    want = {str(n) for n in range(3, 18)} | {"18a", "18b", "19a", "19b", "21"}
    assert figs == want
    sections = {c.id.split()[0] for c in TABLE.claims}
    assert sections == {"3", "4.1", "4.2", "4.3", "4.4", "4.5", "4.6", "4.7", "beyond"}
    # the rows beyond the paper (issue #25) state no paper number: there is none to compare with
    beyond = [c for c in TABLE.claims if c.id.startswith("beyond")]
    assert beyond and all(not c.paper_values and TABLE.studies[c.studies[0]].section == "beyond the paper"
                          for c in beyond)
    for f in TABLE.figures:
        assert f.caption and f.caption[0].isupper()


def test_a_claims_criterion_is_data_and_only_arithmetic():
    assert evaluate("a > b and not c == 1", {"a": 2.0, "b": 1.0, "c": 0.0})
    assert not evaluate("x < 1 or x >= 1", {"x": math.nan})           # NaN never makes a claim hold
    assert verdict("k == n", "k > 0", {"k": 1.0, "n": 3.0}) == "partly"
    assert verdict("k == n", "k > 0", {"k": 0.0, "n": 3.0}) == "no"
    for bad in ("__import__('os')", "x.real > 0", "[1][0]", "'a' < 'b'", "open(1)"):
        with pytest.raises(InputError):
            check_expr(bad, "test")


@pytest.mark.parametrize("expr, holds", [
    ("x <= 2", True), ("x >= 2", True), ("x == 2", True),      # at the threshold: the equal ones hold
    ("x < 2", False), ("x > 2", False), ("x != 2", False),     # and the strict ones do not
    ("2 >= x", True), ("2 <= x", True), ("2 > x", False), ("2 < x", False),
    ("1 < x <= 2", True), ("2 <= x < 3", True), ("1 < x < 2", False),
])
def test_each_comparison_of_a_criterion_at_its_threshold(expr, holds):
    # x equal to the threshold: where `<=` read as `<` (or `>=` as `>`) flips a verdict
    assert evaluate(expr, {"x": 2.0}) is holds
    assert verdict(expr, None, {"x": 2.0}) == ("yes" if holds else "no")


@pytest.mark.parametrize("expr, holds", [
    ("x > 1 and x < 0", False), ("x > 1 and x > 0", True),     # `and`: both must hold
    ("x > 1 or x < 0", True), ("x < 1 or x < 0", False),       # `or`: one is enough
])
def test_and_needs_both_sides_or_one(expr, holds):
    assert evaluate(expr, {"x": 2.0}) is holds


def test_the_deviation_is_measured_relative_to_the_paper():
    # (measured − paper) / paper, written out: +25 % above the paper's value, −25 % below,
    # −100 % for a measured zero, n/a where the paper's value is zero
    claim = next(c for c in TABLE.claims if c.paper_values).model_copy(
        update={"paper_values": {"a": 80.0, "b": 200.0, "c": 40.0, "z": 0.0}})
    text, devs = _deviation(claim, {"a": 100.0, "b": 150.0, "c": 0.0, "z": 3.0})
    assert text == "+25.0 % / -25.0 % / -100.0 % / n/a"
    assert devs[:3] == [0.25, -0.25, -1.0] and math.isnan(devs[3])


def test_the_reference_comparison_names_the_claim_and_the_drift(tmp_path):
    claim = next(c for c in TABLE.claims if c.id == "4.1 adaptive better")
    ref = tmp_path / "ref.json"
    write_reference(ref, [ClaimResult(claim, "4.1", "", "", "yes", {"Jx_adaptive": 88.0, "Jx_lqg": 90.0,
                                                                     "better_pct": 2.2})])
    same = ClaimResult(claim, "4.1", "", "", "yes", {"Jx_adaptive": 88.0 * (1 + 5e-5), "Jx_lqg": 90.0,
                                                     "better_pct": 2.2})
    assert compare_reference(ref, [same], TABLE) == []             # within the 1e-4 tolerance
    moved = ClaimResult(claim, "4.1", "", "", "no", {"Jx_adaptive": 88.0 * (1 + 3e-4), "Jx_lqg": 90.0,
                                                     "better_pct": 2.2})
    lines = compare_reference(ref, [moved], TABLE)
    assert any("'4.1 adaptive better'" in s and "verdict yes -> no" in s for s in lines)
    assert any("Jx_adaptive" in s and "drift 0.03 %" in s for s in lines)


# ---- the CI run ------------------------------------------------------------------------------
@pytest.mark.slow
def test_quick_reproduction_matches_the_expected_values(quick):
    out, proc = quick
    assert proc.returncode == 0, proc.stderr[-3000:]
    md = (out / "REPORT.md").read_text()
    for c in TABLE.claims:
        assert f"| {c.id} |" in md, c.id
    for f in TABLE.figures:
        assert f"### Fig {f.fig}\n" in md
    assert "study not available yet" not in md and "not measured yet" not in md
    page = (out / "REPORT.html").read_text()
    assert page.count('src="data:image/png;base64,') == md.count("![Fig ")   # self-contained
    assert 'src="http' not in page and "src=\"fig" not in page


@pytest.mark.slow
def test_reproduce_prints_a_line_per_study_when_piped(quick):
    """Its stdout a pipe (capture_output): one line per study as it finishes, what was done —
    ran (a sweep: how many points) with the time, reused, refused — and a line before a sweep's
    points are computed (issue #24: it printed only "vouched: ..." even for what it had just run)."""
    out, proc = quick
    lines = proc.stdout.splitlines()
    for sid in TABLE.studies:
        done = [ln for ln in lines if ln.startswith(f"study {sid}: ran ")]
        assert len(done) == 1, (sid, proc.stdout)
        assert re.fullmatch(rf"study {sid}: ran( \d+ points?)? in \d+\.\d s", done[0]), done[0]
    assert any(re.fullmatch(r"study fig06_noise: running \d+ of \d+ points \(local engine\)", ln) for ln in lines)
    assert lines.index(next(ln for ln in lines if ln.startswith("study fig06_noise: running"))) < \
        lines.index(next(ln for ln in lines if ln.startswith("study fig06_noise: ran")))


@pytest.mark.slow
def test_a_rerun_changes_no_byte(quick):
    out, proc = quick
    assert proc.returncode == 0
    before = _digests(out)
    again = _reproduce(ROOT, "--quick", "--jobs", "1", "--out", str(out))
    assert again.returncode == 0, again.stderr[-2000:]
    assert [ln for ln in again.stdout.splitlines() if ln.startswith("study ")] == \
        [f"study {sid}: reused (vouched)" for sid in TABLE.studies]
    assert _digests(out) == before
    # and a run drawn again from scratch gives the same figures and report
    forced = _reproduce(ROOT, "--quick", "--out", str(out), "--study", "single_friction", "--force")
    assert forced.returncode == 0, forced.stderr[-2000:]
    assert _digests(out) == before


def _cells(line: str) -> list[str]:
    return [c.strip() for c in re.split(r"(?<!\\)\|", line.strip())[1:-1]]


def _block(text: str, begin: str, end: str) -> list[str]:
    return text.split(begin + "\n", 1)[1].split(end, 1)[0].splitlines()


@pytest.mark.slow
def test_the_readme_tables_are_the_reports_rows_on_other_folders(quick, tmp_path):
    """drillctl report judges the claims of the table as reproduce does, on the folders it is
    given (make paper's and make sweeps' layout; here a copy of the quick reproduction): each
    4.1-4.4 row is REPORT.md's row of that claim (quantity, paper, measured, verdict of a claim
    with a criterion). The sweeps of --quick grids are not the shipped sweeps and are refused
    with the reason; only the AR study (no quick grid) enters the sweep table."""
    from drillctl.paper.readme import BEGIN, END, SWEEP_BEGIN, SWEEP_END, study_label

    out, proc = quick
    assert proc.returncode == 0
    res = tmp_path / "results"
    shutil.copytree(out, res)
    readme = tmp_path / "README.md"
    readme.write_text(f"{BEGIN}\nold\n{END}\n{SWEEP_BEGIN}\nold\n{SWEEP_END}\n")
    p = subprocess.run([EXE, "report", "--results", str(res), "--sweeps", str(res), "--readme", str(readme)],
                       cwd=ROOT, capture_output=True, text=True, timeout=300)
    assert p.returncode == 0, p.stderr[-2000:]
    report = {c[1]: c for c in map(_cells, (out / "REPORT.md").read_text().splitlines()) if len(c) == 7}
    runs = {"single_friction", "friction_noise_g1", "friction_noise_g200", "step_friction", "two_frictions"}

    def want(claims, run: bool) -> list[list[str]]:
        return [[study_label(TABLE, c.studies[0], run), *report[c.id][2:5], report[c.id][6] if c.holds else ""]
                for c in claims]

    text = readme.read_text()
    paper = [_cells(line) for line in _block(text, BEGIN, END)[2:]]
    assert paper == want([c for c in TABLE.claims if c.studies and set(c.studies) <= runs], True)
    assert len(paper) == 15 and {r[4] for r in paper} == {"yes", ""}
    lines = _block(text, SWEEP_BEGIN, SWEEP_END)
    sweep = [_cells(line) for line in lines[2:] if line.startswith("|")]
    assert sweep == want([c for c in TABLE.claims if c.studies == ["fig19b_ar_order"]], False) and len(sweep) == 4
    assert lines[-1].startswith("No results yet for fig06_noise, fig18a_window")
    assert "fig18a_window: not used for the sweep table: refused: its sweep differs" in p.stderr


# ---- a claim broken on purpose, a changed run refused ------------------------------------------
@pytest.mark.slow
def test_a_broken_claim_fails_naming_it(tmp_path):
    """The adaptive controller without its AR model (cond_max below 1: every fit lowers the order
    to 0, no forecast): reproduce fails and names the Section 4.1 claims that moved."""
    tree = _tree(tmp_path)
    path = tree / "scenarios/single_friction.yaml"
    text = path.read_text()
    assert "kind: adaptive," in text
    path.write_text(text.replace("kind: adaptive,", "kind: adaptive, cond_max: 0.5,"))
    proc = _reproduce(tree, "--quick", "--study", "single_friction")
    assert proc.returncode == 1, proc.stdout + proc.stderr
    assert "claim '4.1 adaptive better': Jx_adaptive = " in proc.stderr
    assert "claim '4.1 Jx': Jx_adaptive" in proc.stderr
    assert "differences" in (tree / "results/reproduction-quick/REPORT.md").read_text().lower()


@pytest.mark.slow
def test_a_changed_run_in_the_default_folder_is_refused(tmp_path):
    tree = _tree(tmp_path)
    folder = tree / "results/reproduction-quick/single_friction"
    subprocess.run([EXE, "run", "scenarios/single_friction.yaml", "--set", "noise.variance=5", "--out", str(folder),
                    "--no-plots", "--quiet", "--no-progress"], cwd=tree, check=True, timeout=120)
    proc = _reproduce(tree, "--quick", "--study", "single_friction")
    assert proc.returncode == 1
    assert "refused" in proc.stderr and "run with --set noise.variance=5" in proc.stderr
    md = (tree / "results/reproduction-quick/REPORT.md").read_text()
    assert "| 4.1 Jx |" in md and "refused: " in md and "run with --set noise.variance=5" in md
    assert json.loads((folder / "run.json").read_text())["overrides"] == ["noise.variance=5"]   # left alone
    forced = _reproduce(tree, "--quick", "--study", "single_friction", "--force")
    assert forced.returncode == 0, forced.stderr
    assert json.loads((folder / "run.json").read_text())["overrides"] == []


@pytest.mark.slow
def test_a_run_by_other_code_is_run_again_and_a_changed_study_refused(tmp_path):
    tree = _tree(tmp_path)
    out = tree / "results/reproduction-quick"
    assert _reproduce(tree, "--quick", "--study", "single_friction").returncode == 0
    meta = json.loads((out / "single_friction/run.json").read_text())
    meta["code_fingerprint"] = "0" * 16                             # as if older code made it
    (out / "single_friction/run.json").write_text(json.dumps(meta))
    again = _reproduce(tree, "--quick", "--study", "single_friction")
    assert again.returncode == 0, again.stderr
    assert json.loads((out / "single_friction/run.json").read_text())["code_fingerprint"] != "0" * 16
    # the AR-order study run with --set into its folder: refused, left alone
    subprocess.run([EXE, "sweep", "scenarios/sweeps/fig19b_ar_order.yaml", "--set", "noise.variance=3",
                    "--out", str(out / "fig19b_ar_order"), "--quiet", "--no-plots"], cwd=tree, check=True, timeout=120)
    proc = _reproduce(tree, "--quick", "--study", "fig19b_ar_order")
    assert proc.returncode == 1
    assert "fig19b_ar_order: its scenario differs from the shipped file" in proc.stderr


@pytest.mark.slow
def test_ctrl_c_keeps_what_is_finished_and_a_rerun_completes(tmp_path):
    """SIGINT while the Fig 6 sweep runs: exit 130, no report, the finished runs complete, no
    staging folder, lock or temporary file left; the same command then finishes."""
    import signal

    from faultlib import Cli, leftovers, run_problems

    tree = _tree(tmp_path)
    out = tree / "results/reproduction-quick"
    args = ["reproduce", "--quick", "--jobs", "2", "--study", "single_friction", "--study", "fig06_noise"]
    with Cli(args, tree) as c:
        assert c.wait_for(lambda: any((out / "fig06_noise/points").glob("*/point.json")), timeout=120), c.describe()
        c.send(signal.SIGINT)
        rc = c.finish()
    assert rc == 130, c.describe()
    assert "interrupted" in c.stderr
    assert not (out / "REPORT.md").exists()
    assert run_problems(out / "single_friction", ["adaptive", "lqg"]) == []
    assert leftovers(out, "single_friction") == [] and leftovers(tree / "results", "reproduction-quick") == []
    again = _reproduce(tree, *args[1:])
    assert again.returncode == 0, again.stderr[-2000:]
    assert (out / "REPORT.md").is_file()


def test_a_quick_study_says_in_its_titles_what_it_cut():
    """Issue #40: reproduce --quick's sensing figure said "mean of 5 sensor seeds" over one."""
    from drillctl.paper.execute import quick_study
    from drillctl.sweep import load_study

    entry = next(e for e in TABLE.studies.values() if Path(e.file).name == "sensing_delay.yaml")
    study = load_study(ROOT / entry.file)
    quick = quick_study(study, entry.quick)
    n_d = len(study.spec.grid[0].points())
    assert [p.title for p in quick.spec.plots] == [
        f"{p.title} [--quick: d {len(entry.quick['d'])} of {n_d} values, rep 1 of 5 values]"
        for p in study.spec.plots]
    assert "mean of 5 sensor seeds" in study.spec.plots[0].title
    full = quick_study(study, {"d": study.spec.grid[0].points()})       # nothing cut: titles as shipped
    assert [p.title for p in full.spec.plots] == [p.title for p in study.spec.plots]
