"""The choices the paper leaves open: each variant run beside the shipped defaults, and how it
moves Jx (``drillctl report --choices``, run by ``make paper``)."""
from __future__ import annotations

from pathlib import Path

from .markdown import fmt

__all__ = ["CHOICES", "CHOICES_BEGIN", "CHOICES_END", "choice_table"]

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
    ("60 s, shipped defaults", "two_frictions", ("duration=60",), "run for 15 s"),
    ("60 s, no guard at all (rho_max = lambda = inf)", "two_frictions",
     ("duration=60", "controllers.adaptive.rho_max=.inf", "controllers.adaptive.cond_max=.inf"), ""),
    ("shipped defaults", "friction_noise_g200", (), ""),
    ("gaussian instead of uniform noise", "friction_noise_g200", ("noise.distribution=gaussian",),
     "uniform, variance g"),
    ("another noise seed", "friction_noise_g200", ("noise.seed=7",), "seed unstated"),
    # where each guard matters (scenarios/guard_rho.yaml, scenarios/guard_cond.yaml) and, beside it,
    # the same scenario changed so that it does not
    # Section 4.5 at 1 Hz (scenarios/sinusoid.yaml): what the spectrum study leaves open
    ("shipped defaults", "sinusoid", (), ""),
    ("AR order n = 2 (a sinusoid is exactly AR(2))", "sinusoid", ("controllers.adaptive.n=2",), "n = 3"),
    ("no cond(H) guard (lambda = inf)", "sinusoid", ("controllers.adaptive.cond_max=.inf",),
     "λ is the designer's choice"),
    ("amplitude 100 N m (x10)", "sinusoid", ("friction.0.stages.0.amplitude=100",), "amplitude unstated"),
    ("track omega_d = 10 rad/s, not the origin", "sinusoid", ("omega_d=10",), "steer to the origin"),
    ("shipped defaults", "guard_rho", (), ""),
    ("no stability guard (rho_max = inf)", "guard_rho", ("controllers.adaptive.rho_max=.inf",), "not in the paper"),
    ("no cond(H) guard (lambda = inf)", "guard_rho", ("controllers.adaptive.cond_max=.inf",), ""),
    ("stage switch at 1.5 s", "guard_rho", ("friction.0.stages.1.t_start=1.5",), ""),
    ("stage switch at 1.5 s, no stability guard", "guard_rho",
     ("friction.0.stages.1.t_start=1.5", "controllers.adaptive.rho_max=.inf"), ""),
    ("shipped defaults", "guard_cond", (), ""),
    ("no cond(H) guard (lambda = inf)", "guard_cond", ("controllers.adaptive.cond_max=.inf",),
     "λ is the designer's choice"),
    ("lambda = 1e12", "guard_cond", ("controllers.adaptive.cond_max=1.0e12",), ""),
    ("no stability guard (rho_max = inf)", "guard_cond", ("controllers.adaptive.rho_max=.inf",), ""),
    ("viscous term f_T = 0.001 N m s/rad", "guard_cond", ("friction.0.stages.0.f_T=0.001",), ""),
    ("viscous term f_T = 0.001 N m s/rad, no cond(H) guard", "guard_cond",
     ("friction.0.stages.0.f_T=0.001", "controllers.adaptive.cond_max=.inf"), ""),
)


def choice_table(scenario_dir: Path, progress: bool = False) -> str:
    """Run every entry of CHOICES in-process and tabulate Jx of both controllers."""
    from ..run.scenario import run_controller
    from ..scenario import load_scenario

    out = ["| scenario | variant | paper's text | adaptive Jx | LQG Jx |", "|---|---|---|---|---|"]
    for label, name, overrides, note in CHOICES:
        scn = load_scenario(Path(scenario_dir) / f"{name}.yaml", list(overrides))
        problem = scn.to_problem()
        cells = []
        for ctrl in scn.build_controllers():
            tr = run_controller(problem, ctrl)
            jx = fmt(tr.Jx[-1]) if len(tr.Jx) else "n/a"
            cells.append(jx + ("" if tr.status == "ok" else f" ({tr.status})"))
        if progress:
            print(f"  {name}: {label}: {' / '.join(cells)}", flush=True)
        out.append(f"| {name} | {label} | {note} | " + " | ".join(cells) + " |")
    return "\n".join(out) + "\n"


CHOICES_BEGIN, CHOICES_END = "<!-- choices-table:begin -->", "<!-- choices-table:end -->"
