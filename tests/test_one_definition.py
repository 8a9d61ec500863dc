"""Each law of the model is written once (issue #34), in drillctl/plant/laws.py, and each
built-in control law's step once, in drillctl/control/steps.py: the Python classes call them and
every compiled kernel compiles those same functions. These tests read the package's code
(comments and strings left out) and fail when a second implementation of a law appears outside
its home, and when a law's pattern no longer finds its home (a pattern that finds nothing could
not fail)."""
from __future__ import annotations

import io
import math
import re
import tokenize
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1] / "drillctl"
HOME = ROOT / "plant" / "laws.py"
STEPS = ROOT / "control" / "steps.py"

#: law -> what its formula looks like in code
LAWS = {
    # sign (T_C + (T_B − T_C) e^(−c_v sign ω)) + f_T ω, in any spelling of its parameters
    "the slipping branch of (1)": re.compile(r"(T_B|T_C|par\[\w+, *[01]\]).*\bexp\(|\bexp\(.*(T_B|T_C)"),
    # a sin(ω t + phase)
    "the sinusoid of Section 4.5": re.compile(r"\bsin\(\s*[\w.\[\], ]*\*\s*t\w*\s*\+"),
    # x_d(t) = x_d(0) + v t
    "the reference x_d(t) (13)": re.compile(r"\bx(?:_?d)?0\b(?:\[[^\]]*\])?\s*\+\s*[\w.\[\], ]+?\*\s*\(?\s*t\w*\b"),
    # clip(u, ±u_max) (other clamps, the side friction's band for one, are laws of their own)
    "the saturation clip(u, ±u_max)":
        re.compile(r"\bmin\(\s*max\(\s*(float\()?u\b|\bclip\([^)]*u_max|-\s*u_max\s*>\s*u\b"),
    # u² / R_DC · Ts
    "the energy (45)": re.compile(r"\bu\s*\*\s*u\s*/|\bu\s*\*\*\s*2\s*/"),
}

#: a built-in control law's step -> what it looks like in code (home: control/steps.py)
CONTROL_STEPS = {
    # u = u_d − K ε (28), on ε, on the LQG's x̂ or on the adaptive LQR's augmented z
    "the LQR law u_d - K x": re.compile(r"\bu_d\s*-\s*(float\()?\s*(np\.dot\(|[\w.\[\]()\"']+\s*@)"),
    # x̂ = p + L (ε − C p), Algorithm 3 line 2 (the estimators of issue #36 are filters of their own);
    # a string key is blanked, so d["L"] reads d[   ]
    "the LQG's correction": re.compile(r"\bpred\s*\+\s*(np\.dot\(\s*L\b|(\w+\[\s*\]|(?<![.\w])L)\s*@)"),
    # the adaptive LQR's window of the last N disturbances, shifted by one
    "the adaptive LQR's window shift": re.compile(r"\bbuf\[[^\]]*\]\s*=\s*buf\["),
}


def code_lines(text: str) -> list[tuple[int, str]]:
    """(line number, code) of ``text`` with every comment and string token blanked out."""
    lines = text.splitlines()
    keep = [list(line) for line in lines]
    for tok in tokenize.generate_tokens(io.StringIO(text).readline):
        if tok.type in (tokenize.COMMENT, tokenize.STRING) or tok.type == getattr(tokenize, "FSTRING_MIDDLE", -1):
            (r0, c0), (r1, c1) = tok.start, tok.end
            for r in range(r0, r1 + 1):
                row = keep[r - 1]
                lo = c0 if r == r0 else 0
                hi = c1 if r == r1 else len(row)
                row[lo:hi] = " " * (hi - lo)
    return [(i + 1, "".join(row)) for i, row in enumerate(keep)]


def matches(path: Path, pattern: re.Pattern) -> list[str]:
    return [f"{path.relative_to(ROOT.parent)}:{n}: {line.strip()}"
            for n, line in code_lines(path.read_text()) if pattern.search(line)]


@pytest.mark.parametrize("law", sorted(LAWS))
def test_each_law_has_one_home(law):
    pattern = LAWS[law]
    assert matches(HOME, pattern), f"{law}: the pattern no longer finds its home in {HOME.name}"
    elsewhere = [m for path in sorted(ROOT.rglob("*.py")) if path != HOME for m in matches(path, pattern)]
    assert not elsewhere, f"{law} is written again outside plant/laws.py: {elsewhere}"


@pytest.mark.parametrize("step", sorted(CONTROL_STEPS))
def test_each_control_laws_step_has_one_home(step):
    pattern = CONTROL_STEPS[step]
    assert matches(STEPS, pattern), f"{step}: the pattern no longer finds its home in {STEPS.name}"
    elsewhere = [m for path in sorted(ROOT.rglob("*.py")) if path != STEPS for m in matches(path, pattern)]
    assert not elsewhere, f"{step} is written again outside control/steps.py: {elsewhere}"


def test_the_checker_sees_a_second_copy_of_a_step(tmp_path):
    """Each pattern finds the step as the Python controllers and the loop kernel wrote it before
    it had one home."""
    before = {
        "the LQR law u_d - K x": ["return u_d - float(self._k @ eps)", "u = u_d - np.dot(k_x, eps)",
                                  "return u_d - float(K0.ravel() @ z)"],
        "the LQG's correction": ['self.x_hat = pred + d["L"] @ (eps - d["C"] @ pred)',
                                 "x_hat[:] = pred + np.dot(L, eps - np.dot(C, pred))"],
        "the adaptive LQR's window shift": ["buf[:, :-1] = buf[:, 1:]", "buf[r, i] = buf[r, i + 1]"],
    }
    assert set(before) == set(CONTROL_STEPS)
    for step, lines in before.items():
        for line in lines:
            f = tmp_path / "copy.py"
            f.write_text(f"x = 1\n{line}  # {step}\ns = '{line}'\n")
            found = [ln for _, ln in code_lines(f.read_text()) if CONTROL_STEPS[step].search(ln)]
            assert len(found) == 1, (step, line, found)
    # the estimators' own filters (issue #36) are not the LQG's step
    assert not CONTROL_STEPS["the LQG's correction"].search("self.z = pred + self.L @ (y - self.C @ pred)")


def test_the_checker_sees_a_second_copy(tmp_path):
    """Each pattern finds the law as the code wrote it before it had one home."""
    before = {
        "the slipping branch of (1)": "nb -= sg * (T_C + (T_B - T_C) * math.exp(-c_v * sg * w)) + f_T * w",
        "the sinusoid of Section 4.5": "torque = par[j, 0] * math.sin(par[j, 1] * tk + par[j, 2])",
        "the reference x_d(t) (13)": "eps_full[i] = x[i] - (xd0[i] + vd[i] * tk)",
        "the saturation clip(u, ±u_max)": "u = min(max(float(u), -self.u_max), self.u_max)",
        "the energy (45)": "self.Eu += u * u / self.plant.R_DC * self.problem.Ts",
    }
    assert set(before) == set(LAWS)
    for law, line in before.items():
        f = tmp_path / "copy.py"
        f.write_text(f"x = 1\n{line}  # {law}\ns = '{line}'\n")
        found = [ln for _, ln in code_lines(f.read_text()) if LAWS[law].search(ln)]
        assert len(found) == 1, (law, found)          # the code line, not its comment or string


def test_the_python_and_the_compiled_laws_agree_to_the_bit():
    """The kernels compile the very functions the Python classes call: on a grid of inputs
    (both slip directions, the exponent's cap, NaN) the two give the same bits."""
    from drillctl.plant import kernels, laws

    grid = [-1e4, -10.0, -1e-3, -0.0, 0.0, 1e-3, 0.7, 10.0, 1e4]
    for w in grid:
        for sign in (1.0, -1.0):
            a = laws.slip_branch(60.0, 190.0, 0.05, 0.001, w, sign)
            b = kernels.slip_branch(60.0, 190.0, 0.05, 0.001, w, sign)
            assert a == b or (math.isnan(a) and math.isnan(b)), (w, sign, a, b)
        assert laws.reference_at(0.3, 10.0, w) == kernels.reference_at(0.3, 10.0, w)
        assert laws.sinusoid(2.0, 3.0, 0.1, w) == kernels.sinusoid(2.0, 3.0, 0.1, w)
        assert laws.drive_work(w, 0.472, 0.005) == kernels.drive_work(w, 0.472, 0.005)
        for u_max in (200.0, 1e-3):
            assert laws.saturate(w, u_max) == kernels.saturate(w, u_max)
    assert math.isnan(kernels.saturate(math.nan, 200.0)) and math.isnan(laws.saturate(math.nan, 200.0))


def test_a_field_run_builds_its_strings_chain_once(monkeypatch, tmp_path):
    """Issue #34: validation, the warnings, the problem, the loop and its reset all asked for
    the field string's chain (~25 builds and ~7 eigen-solves a run); now the string is built once
    per distinct spec and caches its chain and its highest frequency."""
    from drillctl.plant import distributed
    from drillctl.run.scenario import run_scenario
    from drillctl.scenario import field_plant, load_scenario

    builds, solves = [], []
    build, w_max = distributed.DistributedString._build_chain, distributed.DistributedString.max_frequency

    def counted_build(self):
        builds.append(self.cells)
        return build(self)

    def counted_w_max(self):
        solves.append(self.cells) if "_w_max" not in self.__dict__ else None
        return w_max(self)

    monkeypatch.setattr(field_plant, "_FIELDS", {})            # nothing built by an earlier test
    monkeypatch.setattr(distributed.DistributedString, "_build_chain", counted_build)
    monkeypatch.setattr(distributed.DistributedString, "max_frequency", counted_w_max)
    scn = load_scenario(str(Path(__file__).resolve().parents[1] / "scenarios" / "field_well_b.yaml"),
                        ["duration=0.05", "controllers=[{kind: lqr}]"])
    cells = scn.plant.cells
    run_scenario(scn, tmp_path / "run", plots=False, progress=False)
    assert builds.count(cells) == 1 and solves.count(cells) == 1, (builds, solves)
