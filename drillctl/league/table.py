"""One league table: every shipped scenario with every built-in controller (and any user
controllers), rows scenario × controller, columns the metrics, the best per scenario marked.

Each scenario runs its own controllers with the parameters it ships, then every built-in kind
it does not have with its defaults, then the user controllers; all on the scenario's noise
sequence, through :func:`drillctl.run.scenario.run_controller` and the same summary code as
``drillctl run``, so every number is the one ``drillctl run`` writes for that controller.
"""
from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Any, Callable, Union

import numpy as np
import pandas as pd

from ..errors import InputError
from ..paper.markdown import readme_text, update_block
from ..run.scenario import run_controller
from ..scenario import Scenario, load_scenario, parse_scenario

__all__ = ["SHIPPED", "shipped_scenarios", "blas_kernels", "KERNELS_NOTE", "BUILTIN_KINDS", "METRICS",
           "league_scenario", "run_league", "render_league",
           "LEAGUE_BEGIN", "LEAGUE_END", "LeagueResult", "plot_league"]

#: the five scenarios of Sections 4.1-4.4 and the field case beyond the paper, Well B of Aarsnes &
#: Shor (2018) on a distributed string (the guard_* demos and the sensing demo are left out)
SHIPPED = ("single_friction", "friction_noise_g1", "friction_noise_g200", "step_friction", "two_frictions",
           "field_well_b")
#: built-in controller kinds, in table order (``python`` is the user's)
BUILTIN_KINDS = ("adaptive", "lqg", "lqr", "open_loop", "pi_speed", "torque_feedback")
#: the table's metric columns (all: lower is better) with their headings
METRICS = {"Jx": "Jx", "Eu": "Eu [J]", "ssi": "SSI", "t_stuck": "stuck [s]", "i_peak": "i peak [A]",
           "u_peak": "u peak [V]", "t_settle": "settle [s]"}
LEAGUE_BEGIN, LEAGUE_END = "<!-- league-table:begin -->", "<!-- league-table:end -->"


def shipped_scenarios() -> list[Path]:
    """The files of :data:`SHIPPED`, in the repository that holds the imported drillctl package
    (``<repository>/scenarios/``), whatever the current folder: the user's controller is imported
    from the current folder, the benchmark is the repository's. InputError when they are not
    there (a drillctl installed without its repository: name the scenario files)."""
    folder = Path(__file__).resolve().parents[2] / "scenarios"
    files = [folder / f"{s}.yaml" for s in SHIPPED]
    missing = [f.name for f in files if not f.is_file()]
    if missing:
        raise InputError(f"the shipped scenarios are not beside the installed drillctl ({folder} lacks "
                         f"{', '.join(missing)}): name the scenario files on the command line")
    return files


#: a user controller of the league: a class path, or (class path, keyword arguments)
UserEntry = Union[str, tuple[str, dict[str, Any]]]


def league_scenario(scn: Scenario, users: list[UserEntry] = (), limits: dict[str, float] | None = None) -> Scenario:
    """``scn`` with every built-in kind it lacks (default parameters, named by kind) and a
    ``kind: python`` entry per user controller in ``users`` (named by the class): a class path,
    or (class path, params); ``limits``: their ``step_timeout`` and ``run_timeout`` [s] (default:
    those of a ``kind: python`` entry)."""
    data = scn.model_dump(mode="json", by_alias=True)
    have = {c["kind"] for c in data["controllers"]}
    names = {c["name"] for c in data["controllers"]}
    extra = [{"kind": k, "name": k} for k in BUILTIN_KINDS if k not in have and k not in names]
    for user in users:
        path, params = (user, {}) if isinstance(user, str) else user
        name = path.rpartition(":")[2].replace(".", "_")
        while name in names | {e["name"] for e in extra}:
            name += "_"
        extra.append({"kind": "python", "name": name, "class": path, **({"params": params} if params else {}),
                      **(limits or {})})
    data["controllers"] = data["controllers"] + extra
    return parse_scenario(data, f"league({scn.name})")


@dataclass
class LeagueResult:
    """The table (one row per scenario × controller) and the files written."""

    table: pd.DataFrame
    files: list[Path]


def _run_one(scn: Scenario, progress: Callable[[str], None] | None) -> pd.DataFrame:
    from ..io.summary import summary_table

    problem = scn.to_problem()
    kinds = {c.name: c.kind for c in scn.controllers}
    traces = {}
    for ctrl in scn.build_controllers():
        if progress:
            progress(f"{scn.name}: {ctrl.name}")
        # the Python loop for every controller: the league's ctrl_us compares timed calls
        traces[ctrl.name] = run_controller(problem, ctrl, compiled=False)
    df = summary_table(scn.name, traces, problem.plant)
    df.insert(2, "kind", [kinds[n] for n in df["controller"]])
    df["message"] = [traces[n].message.splitlines()[0] if traces[n].message else "" for n in df["controller"]]
    return df


def _rank(df: pd.DataFrame) -> pd.DataFrame:
    """``rank_Jx`` per scenario (1 = lowest Jx among the runs that ended ok; failed runs NaN)."""
    ok = df["status"] == "ok"
    df["rank_Jx"] = df["Jx"].where(ok).groupby(df["scenario"]).rank(method="min")
    return df


def run_league(scenarios: list[Path], users: list[UserEntry] = (), out: Path | None = None, *, plots: bool = True,
               readme: Path | None = None, progress: Callable[[str], None] | None = None,
               limits: dict[str, float] | None = None) -> LeagueResult:
    """Run the league over ``scenarios`` (files) with the built-ins and ``users`` (class paths,
    or (class path, params) pairs; each in a process of its own, within ``limits``: see
    :func:`league_scenario`);
    write ``league.csv``, ``league.md`` and ``league.png`` into ``out`` (when given) and the table
    into ``readme``'s league block. Raises InputError, before any work, for a scenario that
    cannot be loaded, one given twice or named as another, an ``out`` that cannot be a folder or
    a ``readme`` without the block."""
    from ..io.folder import check_writable_folder
    from ..run.scenario import warm_up_kernels

    if out is not None:
        check_writable_folder(out)
    if readme is not None:
        readme_text(readme, [(LEAGUE_BEGIN, LEAGUE_END)])
    entries = [league_scenario(load_scenario(p), list(users), limits) for p in scenarios]
    seen: dict[str, Path] = {}
    for p, scn in zip(scenarios, entries):      # a league row per scenario name
        if scn.name in seen:
            same = Path(p).resolve() == Path(seen[scn.name]).resolve()
            raise InputError(f"{p}: given twice" if same else
                             f"{p}: its name {scn.name!r} is that of {seen[scn.name]} (a scenario's rows are "
                             "known by its name): rename one")
        seen[scn.name] = Path(p)
    warm_up_kernels()
    frames = [_run_one(scn, progress) for scn in entries]
    table = _rank(pd.concat(frames, ignore_index=True))
    files: list[Path] = []
    md = render_league(table)
    if out is not None:
        from ..io.atomic import write_text_atomic
        from ..io.summary import write_summary

        out.mkdir(parents=True, exist_ok=True)
        files.append(write_summary(out / "league.csv", table))
        write_text_atomic(out / "league.md", md)
        files.append(out / "league.md")
        if plots:
            files.append(plot_league(table, out / "league.png"))
    if readme is not None:
        update_block(readme, md, LEAGUE_BEGIN, LEAGUE_END)
    return LeagueResult(table, files)


def _fmt(v: Any) -> str:
    if isinstance(v, (float, np.floating)) and not np.isfinite(v):
        return "–"
    if isinstance(v, (float, np.floating)):
        return f"{v:.4g}" if abs(v) < 1e4 else f"{v:,.0f}".replace(",", " ")
    return str(v)


def blas_kernels() -> str:
    """The BLAS library and the kernels it chose for this CPU (threadpoolctl), e.g. ``openblas
    Haswell``: a chaotic run (the field case's stick-slip) moves in its printed digits when another
    CPU's kernels round the same products differently."""
    from threadpoolctl import threadpool_info

    blas = [i for i in threadpool_info() if i.get("user_api") == "blas"]
    return f"{blas[0].get('internal_api')} {blas[0].get('architecture')}" if blas else "unknown"


#: the line under the league's table that names the BLAS kernels the rows were computed with
KERNELS_NOTE = ("Computed with the BLAS kernels `{}`; the field case's stick-slip is chaotic, and another CPU's "
                "kernels move its digits.")


def render_league(table: pd.DataFrame) -> str:
    """The table as Markdown: the best value of each metric per scenario (among runs that ended
    ok; lower is better for every metric) in bold, ★ on the lowest Jx; then the BLAS kernels that
    computed it (:func:`blas_kernels`)."""
    cols = list(METRICS)
    out = ["| scenario | controller | kind | " + " | ".join(METRICS.values()) + " | status |",
           "|" + "---|" * (len(cols) + 4)]
    for _, grp in table.groupby("scenario", sort=False):
        ok = grp[grp["status"] == "ok"]
        best = {c: ok[c].min() for c in cols}
        for _, row in grp.iterrows():
            cells = []
            for c in cols:
                text = _fmt(row[c])
                if row["status"] == "ok" and np.isfinite(row[c]) and row[c] == best[c]:
                    text = f"**{text}**"
                cells.append(text)
            star = " ★" if row.get("rank_Jx") == 1 else ""
            out.append(f"| {row['scenario']} | {row['controller']}{star} | {row['kind']} | "
                       + " | ".join(cells) + f" | {row['status']} |")
    return "\n".join(out) + "\n\n" + KERNELS_NOTE.format(blas_kernels()) + "\n"


def plot_league(table: pd.DataFrame, path: Path) -> Path:
    """Bars of Jx (log scale) and of the stick-slip severity, per scenario and controller."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    scen = list(dict.fromkeys(table["scenario"]))
    ctrls = list(dict.fromkeys(table["controller"]))
    fig, axes = plt.subplots(2, 1, figsize=(10, 7), sharex=True)
    width = 0.8 / max(len(ctrls), 1)
    for j, name in enumerate(ctrls):
        sub = table[table["controller"] == name].set_index("scenario").reindex(scen)
        x = np.arange(len(scen)) + (j - (len(ctrls) - 1) / 2) * width
        axes[0].bar(x, sub["Jx"], width, label=name)
        axes[1].bar(x, sub["ssi"], width, label=name)
    axes[0].set_yscale("log")
    axes[0].set_ylabel("Jx at T (44)")
    axes[1].set_ylabel("stick-slip severity, last 2 s [-]")
    axes[1].set_xticks(np.arange(len(scen)), scen, rotation=15)
    axes[0].legend(ncol=3, fontsize=8)
    axes[0].set_title("League: every shipped scenario x every controller")
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path
