"""The paper-versus-measured table of Sections 4.1-4.4, computed from the traces of a run.

``drillctl report`` reads ``results/<scenario>/traces.h5`` of the five shipped scenarios
(written by ``drillctl run``) and renders every number of SPEC §7 for 4.1-4.4 beside the
paper's value. ``--readme`` rewrites the block between the markers in README.md, so the
README's table is always regenerated from the code, never typed in.
"""
from __future__ import annotations

import re
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from .core.simulate import Trace

__all__ = ["SCENARIOS", "Row", "paper_rows", "render_markdown", "update_readme", "settling_time"]

SCENARIOS = ("single_friction", "friction_noise_g1", "friction_noise_g200", "step_friction", "two_frictions")
BEGIN, END = "<!-- paper-table:begin -->", "<!-- paper-table:end -->"

#: angle errors below this count as "on the reference" for the settling times [rad]
SETTLE_TOL = 0.01


@dataclass(frozen=True)
class Row:
    study: str
    quantity: str
    paper: str
    measured: str
    holds: str   # "yes", "no" or "" when the paper gives a number, not a claim


def settling_time(tr: Trace, n_bodies: int, tol: float = SETTLE_TOL, after: float = 0.0) -> float:
    """First time t ≥ ``after`` from which every angle error stays below ``tol`` [rad]
    until the end of the run [s]; NaN if it never settles."""
    err = np.max(np.abs(tr.eps[:, :n_bodies]), axis=1)
    bad = np.nonzero((err >= tol) & (tr.t >= after - 1e-12))[0]
    if bad.size == 0:
        return after
    k = bad[-1] + 1
    return float(tr.t[k]) if k < tr.t.size else float("nan")


def _at(tr: Trace, t: float, arr: np.ndarray) -> float:
    return float(arr[int(np.argmin(np.abs(tr.t - t)))])


def _p2p(tr: Trace, body: int, window: float = 2.0) -> float:
    sel = tr.t >= tr.t[-1] - window - 1e-12
    return float(np.ptp(tr.eps[sel, body]))


def _f(v: float, digits: int = 4) -> str:
    if not np.isfinite(v):
        return "n/a"
    return f"{v:.{digits}g}" if abs(v) < 1e4 else f"{v:,.0f}".replace(",", " ")


def _yes(ok: bool) -> str:
    return "yes" if ok else "no"


def paper_rows(runs: dict[str, dict[str, Trace]], n_bodies: int = 4, u_max: float = 200.0) -> list[Row]:
    """Rows of the table; ``runs[scenario][controller]`` are the traces of each scenario."""
    rows: list[Row] = []
    sf = runs.get("single_friction")
    if sf:
        a, q = sf["adaptive"], sf["lqg"]
        rows += [
            Row("4.1", "Jx(8 s) adaptive / LQG", "91.73 / 105.5",
                f"{_f(a.Jx[-1])} / {_f(q.Jx[-1])}", ""),
            Row("4.1", "adaptive better than LQG by", "13 %",
                f"{_f(100 * (1 - a.Jx[-1] / q.Jx[-1]), 2)} %", _yes(a.Jx[-1] < q.Jx[-1])),
            Row("4.1", "Eu adaptive / LQG [J]", "≈ 88 000 / ≈ 83 000",
                f"{_f(a.Eu[-1])} / {_f(q.Eu[-1])}", ""),
            Row("4.1", f"adaptive on the reference (every \\|ε_φ\\| < {SETTLE_TOL} rad) from", "about 2 s",
                f"{_f(settling_time(a, n_bodies), 3)} s", ""),
        ]
    g1, g200 = runs.get("friction_noise_g1"), runs.get("friction_noise_g200")
    if g1 and g200:
        a1, a200 = g1["adaptive"], g200["adaptive"]
        bounded = max(np.max(np.abs(tr.eps[tr.t >= 3.0, :n_bodies])) for tr in (a1, a200))
        rows += [
            Row("4.2", "Jx(8 s) adaptive, g = 1 / g = 200 N²m²", "91.3 / 101.3",
                f"{_f(a1.Jx[-1])} / {_f(a200.Jx[-1])}", _yes(a1.Jx[-1] < a200.Jx[-1])),
            Row("4.2", "errors stay bounded (max \\|ε_φ\\| after 3 s, g = 200)", "bounded",
                f"{_f(bounded, 3)} rad", _yes(bool(np.isfinite(bounded) and bounded < 1.0))),
        ]
    st = runs.get("step_friction")
    if st:
        a, q = st["adaptive"], st["lqg"]
        ud = a.u[-1]          # the adaptive run has settled: u(T) = u_d
        late = (a.t >= 1.0) & (a.t < 1.5)
        later = (a.t >= 1.5) & (a.t < 3.0)
        du = np.abs(a.u - ud)
        t1 = float(a.t[late][np.argmax(du[late])])
        t2 = float(a.t[later][np.argmax(du[later])])
        settle = settling_time(a, n_bodies, after=1.0)
        osc0, osc3 = _p2p(q, 0), _p2p(q, n_bodies - 1)
        rows += [
            Row("4.3", "Jx(9 s) adaptive / LQG", "82.25 / 90.28",
                f"{_f(a.Jx[-1])} / {_f(q.Jx[-1])}", _yes(a.Jx[-1] < q.Jx[-1])),
            Row("4.3", "LQG after the switch: peak-to-peak error body 0 / body 3, last 2 s",
                "≈ 0.4 / 0.7 rad (undamped)", f"{_f(osc0, 3)} / {_f(osc3, 3)} rad", _yes(osc0 > 0.1)),
            Row("4.3", f"adaptive errors → 0 after the switch (\\|ε_φ\\| < {SETTLE_TOL} rad)",
                "≈ 3 s after", f"{_f(settle - 1.0, 3)} s after", _yes(np.isfinite(settle))),
            Row("4.3", "Eu adaptive / LQG [J]", "≈ 95 300 / ≈ 93 400",
                f"{_f(a.Eu[-1])} / {_f(q.Eu[-1])}", ""),
            Row("4.3", "adaptive control peaks (max \\|u − u(T)\\| in [1, 1.5) s and [1.5, 3) s)",
                "≈ 1.05 s and ≈ 2.1 s", f"{_f(t1, 3)} s and {_f(t2, 3)} s", ""),
        ]
    tf = runs.get("two_frictions")
    if tf:
        a = tf["adaptive"]
        flat = a.Jx[-1] - _at(a, 2.0, a.Jx)
        late = a.t >= 2.5
        du = float(np.max(np.abs(a.u[late] - a.u[-1])))
        k = int(np.argmax(np.abs(a.eps[:, 0])))
        rows += [
            Row("4.4", "Jx(15 s) adaptive", "96.04", _f(a.Jx[-1]), ""),
            Row("4.4", "Jx constant after the transient: Jx(15 s) − Jx(2 s)", "≈ 0",
                _f(flat, 3), _yes(flat < 1e-2 * a.Jx[-1])),
            Row("4.4", "control constant from 2.5 s: max \\|u(t) − u(15 s)\\|, t ≥ 2.5 s "
                "(constant on the figure's scale: < 1 % of u_max)", "constant",
                f"{_f(du, 3)} V", _yes(du < 0.01 * u_max)),
            Row("4.4", "body-0 error peak", "≈ 2.4 rad near 0.8 s",
                f"{_f(abs(a.eps[k, 0]), 3)} rad at {_f(a.t[k], 3)} s", ""),
        ]
    return rows


def render_markdown(rows: list[Row]) -> str:
    out = ["| study | quantity | paper | measured | claim holds |", "|---|---|---|---|---|"]
    out += [f"| {r.study} | {r.quantity} | {r.paper} | {r.measured} | {r.holds} |" for r in rows]
    return "\n".join(out) + "\n"


def load_runs(results: Path) -> dict[str, dict[str, Trace]]:
    from .io.traces import load_traces

    runs = {}
    for name in SCENARIOS:
        path = Path(results) / name / "traces.h5"
        if path.exists():
            runs[name] = load_traces(path)
    return runs


def update_readme(readme: Path, table: str) -> bool:
    """Replace the block between the paper-table markers; returns whether it changed."""
    return update_block(readme, table, BEGIN, END)


# ---- choices the paper leaves open -------------------------------------------------------
#: (label, scenario, overrides, what the paper says) — each is run beside the shipped default
CHOICES: tuple[tuple[str, str, tuple[str, ...], str], ...] = (
    ("shipped defaults", "single_friction", (), ""),
    ("before N_min: u = u_d (open loop)", "single_friction", ("controllers.adaptive.warmup=open_loop",),
     "Algorithm 2 applies nothing before N_min"),
    ("before N_min: forecast f as constant", "single_friction", ("controllers.adaptive.warmup=hold",), ""),
    ("no stability guard (rho_max = inf)", "single_friction", ("controllers.adaptive.rho_max=.inf",),
     "not in the paper"),
    ("no cond(H) guard (lambda = inf)", "single_friction", ("controllers.adaptive.cond_max=.inf",),
     "λ is the designer's choice"),
    ("LQG: (43) read as the text names the noises", "single_friction", ("controllers.lqg.reading=textbook",),
     "(43) as printed: W process, V measurement"),
    ("integrator: 4× finer sub-steps", "single_friction", ("integrator.substeps=20",), "integrator unstated"),
    ("shipped defaults", "step_friction", (), ""),
    ("before N_min: u = u_d (open loop)", "step_friction", ("controllers.adaptive.warmup=open_loop",), ""),
    ("no stability guard (rho_max = inf)", "step_friction", ("controllers.adaptive.rho_max=.inf",), ""),
    ("LQG: (43) read as the text names the noises", "step_friction", ("controllers.lqg.reading=textbook",), ""),
    ("shipped defaults", "two_frictions", (), ""),
    ("no stability guard (rho_max = inf)", "two_frictions", ("controllers.adaptive.rho_max=.inf",), ""),
    ("shipped defaults", "friction_noise_g200", (), ""),
    ("gaussian instead of uniform noise", "friction_noise_g200", ("noise.distribution=gaussian",),
     "uniform, variance g"),
    ("another noise seed", "friction_noise_g200", ("noise.seed=7",), "seed unstated"),
)


def choice_table(scenario_dir: Path, progress: bool = False) -> str:
    """Run every entry of CHOICES in-process and tabulate Jx of both controllers."""
    from .scenario import load_scenario
    from .core.simulate import simulate

    out = ["| scenario | variant | paper's text | adaptive Jx | LQG Jx |", "|---|---|---|---|---|"]
    for label, name, overrides, note in CHOICES:
        scn = load_scenario(Path(scenario_dir) / f"{name}.yaml", list(overrides))
        problem = scn.to_problem()
        cells = []
        for ctrl in scn.build_controllers():
            tr = simulate(problem, ctrl)
            cells.append(_f(tr.Jx[-1]) + ("" if tr.status == "ok" else f" ({tr.status})"))
        if progress:
            print(f"  {name}: {label}: {' / '.join(cells)}", flush=True)
        out.append(f"| {name} | {label} | {note} | " + " | ".join(cells) + " |")
    return "\n".join(out) + "\n"


CHOICES_BEGIN, CHOICES_END = "<!-- choices-table:begin -->", "<!-- choices-table:end -->"


def update_block(readme: Path, table: str, begin: str = BEGIN, end: str = END) -> bool:
    text = readme.read_text()
    if begin not in text or end not in text:
        raise ValueError(f"{readme} has no {begin} … {end} block")
    new = re.sub(re.escape(begin) + ".*?" + re.escape(end), lambda _: f"{begin}\n{table}{end}", text,
                 flags=re.S)
    if new != text:
        readme.write_text(new)
    return new != text
