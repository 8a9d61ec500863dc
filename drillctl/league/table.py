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

__all__ = ["SHIPPED", "FIELD", "shipped_scenarios", "blas_kernels", "KERNELS_NOTE", "BUILTIN_KINDS", "METRICS",
           "league_scenario", "run_league", "render_league", "replicate_scenarios", "ensemble_rows",
           "parse_league", "ensembles_agree", "u_unit",
           "LEAGUE_BEGIN", "LEAGUE_END", "LeagueResult", "plot_league"]

#: the five scenarios of Sections 4.1-4.4 and the cases beyond the paper: the field case, Well B of
#: Aarsnes & Shor (2018) on a distributed string, read off the plant and under rig sensing (the
#: surface alone, and the surface with mud-pulse downhole readings; issue #36), and the Table 1 rig
#: drilling under the bit-rock law of Richard, Germay & Detournay (2007) (issue #37); the guard_*
#: demos and the sensing demo are left out
SHIPPED = ("single_friction", "friction_noise_g1", "friction_noise_g200", "step_friction", "two_frictions",
           "field_well_b", "field_surface", "field_mud_pulse", "bit_rock_rgd")
#: the field scenarios of :data:`SHIPPED`: chaotic, their rows ensembles
FIELD = ("field_well_b", "field_surface", "field_mud_pulse")
#: built-in controller kinds, in table order (``python`` is the user's)
BUILTIN_KINDS = ("adaptive", "lqg", "lqr", "open_loop", "pi_speed", "torque_feedback")
#: the table's metric columns (all: lower is better) with their headings; u peak's unit is the
#: scenario's (:func:`u_unit`)
METRICS = {"Jx": "Jx", "Eu": "Eu [J]", "Jw": "Jw [rad²/s]", "ssi": "SSI", "ssi_cycles": "SSI 2 periods",
           "t_stuck": "stuck [s]", "tq_p2p": "torque p2p [N m]", "E_drive": "E drive [J]", "i_peak": "i peak [A]",
           "u_peak": "u peak [{unit}]", "t_settle": "settle [s]"}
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


def _scenario_data(scn: Scenario) -> dict:
    """``scn`` as the data that parses back to it. The sensors' section keeps only the keys that were
    given: a sensor read by telemetry words (bits, or a link's) refuses a ``resolution`` beside them,
    and the full dump would spell out its default (``drillctl league`` on field_mud_pulse.yaml was
    refused so, issue #36)."""
    data = scn.model_dump(mode="json", by_alias=True)
    if scn.sensors is not None:
        data["sensors"] = scn.sensors.model_dump(mode="json", by_alias=True, exclude_unset=True)
    return data


def league_scenario(scn: Scenario, users: list[UserEntry] = (), limits: dict[str, float] | None = None) -> Scenario:
    """``scn`` with every built-in kind it lacks (default parameters, named by kind) and a
    ``kind: python`` entry per user controller in ``users`` (named by the class): a class path,
    or (class path, params); ``limits``: their ``step_timeout`` and ``run_timeout`` [s] (default:
    those of a ``kind: python`` entry)."""
    data = _scenario_data(scn)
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


def u_unit(scn: Scenario) -> str:
    """The unit of the drive input u of ``scn`` as the contract tells its controllers
    (:attr:`drillctl.control.contract.Design.u_unit`): ``N m`` on a torque drive, ``V`` on the
    paper's DC motor."""
    from ..control.contract import U_UNITS, drive_kind

    return U_UNITS[drive_kind(scn.to_problem().plant)]


def replicate_scenarios(scn: Scenario) -> list[Scenario]:
    """The runs behind each league row of ``scn``: itself when ``league.replicates`` is 1; else one
    scenario per replicate r = 0..R−1 with ``noise.seed = r`` and, when ``league.noise_variance``
    > 0, that noise variance; under rig sensing (a ``sensors`` section) also ``sensors.seed = r``, so
    that the interval covers the sensors' noise as well as the bit's (each channel draws from a
    stream of its own, independent of the friction noise's of the same seed)."""
    spec = scn.league
    if spec.replicates == 1:
        return [scn]
    out = []
    for r in range(spec.replicates):
        data = _scenario_data(scn)
        data["noise"]["seed"] = r
        if spec.noise_variance > 0:
            data["noise"]["variance"] = spec.noise_variance
        if data.get("sensors") is not None:
            data["sensors"]["seed"] = r
        out.append(parse_scenario(data, f"{scn.name} replicate {r}"))
    return out


def _run_once(scn: Scenario, progress: Callable[[str], None] | None, tag: str = "") -> pd.DataFrame:
    from ..io.summary import summary_table

    problem = scn.to_problem()
    kinds = {c.name: c.kind for c in scn.controllers}
    traces = {}
    for ctrl in scn.build_controllers():
        if progress:
            progress(f"{scn.name}{tag}: {ctrl.name}")
        # the Python loop for every controller: the league's ctrl_us compares timed calls
        traces[ctrl.name] = run_controller(problem, ctrl, compiled=False)
    df = summary_table(scn.name, traces, problem.plant)
    df.insert(2, "kind", [kinds[n] for n in df["controller"]])
    df["message"] = [traces[n].message.splitlines()[0] if traces[n].message else "" for n in df["controller"]]
    return df


def ensemble_rows(runs: list[pd.DataFrame]) -> pd.DataFrame:
    """One row per controller from the summaries of the replicates ``runs``: each metric of
    :data:`METRICS` the mean over the replicates, with ``<metric>_lo`` and ``<metric>_hi`` its 95 %
    Student-t interval (:func:`drillctl.analysis.stats.t_interval`); the status ``ok`` when every
    replicate ended ok, else the first other; ``replicates`` their number."""
    from ..analysis.stats import t_interval

    first = runs[0].copy()
    if len(runs) == 1:
        first["replicates"] = 1
        return first
    for col in METRICS:
        vals = np.array([r[col].to_numpy(dtype=float) for r in runs])         # replicates × controllers
        stats = [t_interval(v[np.isfinite(v)]) if np.isfinite(v).all() else (np.nan,) * 3 for v in vals.T]
        first[col] = [m for m, _, _ in stats]
        first[f"{col}_lo"] = [lo for _, lo, _ in stats]
        first[f"{col}_hi"] = [hi for _, _, hi in stats]
    status = np.array([r["status"].to_numpy() for r in runs])
    first["status"] = [next((x for x in col if x != "ok"), "ok") for col in status.T]
    first["replicates"] = len(runs)
    return first


def _run_one(scn: Scenario, progress: Callable[[str], None] | None) -> pd.DataFrame:
    reps = replicate_scenarios(scn)
    runs = [_run_once(r, progress, f" [{k + 1}/{len(reps)}]" if len(reps) > 1 else "") for k, r in enumerate(reps)]
    df = ensemble_rows(runs)
    df["rank_by"] = scn.league.rank_by
    df["u_unit"] = u_unit(scn)
    return df


def _rank(df: pd.DataFrame) -> pd.DataFrame:
    """``rank`` per scenario by the metric it names (``rank_by``; 1 = lowest among the runs that
    ended ok; failed runs NaN), and ``rank_Jx`` by Jx."""
    ok = df["status"] == "ok"
    df["rank_Jx"] = df["Jx"].where(ok).groupby(df["scenario"]).rank(method="min")
    key = pd.Series([row[row["rank_by"]] for _, row in df.iterrows()], index=df.index, dtype=float)
    df["rank"] = key.where(ok).groupby(df["scenario"]).rank(method="min")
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
KERNELS_NOTE = ("Computed with the BLAS kernels `{}`. A scenario with replicates (the field case: its stick-slip "
                "turns on when the bit breaks away, and a perturbation of 1e-6 moves a run by a whole slip) is "
                "given as ensemble means with their 95 % intervals, which another CPU's last bits do not move.")


#: a spread below this fraction of the mean is rounding, not chaos: printed ± 0
TINY_SPREAD = 1e-9


def _decimals(m: float, half: float) -> int | None:
    """Decimals that show ``half`` (an interval's half-width) to two significant digits, the mean
    to at most 8; None for a half-width below :data:`TINY_SPREAD` of the mean (printed ± 0)."""
    if not half > TINY_SPREAD * abs(m):
        return None
    d = 1 - int(np.floor(np.log10(half)))
    top = 7 - int(np.floor(np.log10(abs(m)))) if m != 0 else d
    return max(0, min(d, top))


def _fmt_mean(m: float, half: float) -> str:
    """``m ± half``: the mean to the decimal of the half-width's second digit (at most 8
    significant digits), or to 4 significant digits ``± 0`` when every replicate is the same."""
    if not (np.isfinite(m) and np.isfinite(half)):
        return "–"
    d = _decimals(m, half)
    if d is None:
        return f"{_fmt(float(m))} ± 0"
    return f"{m:,.{d}f}".replace(",", " ") + f" ± {half:.2g}"


def _cell(row: pd.Series, col: str) -> str:
    if row.get("replicates", 1) > 1 and f"{col}_hi" in row:
        return _fmt_mean(row[col], row[f"{col}_hi"] - row[col])
    return _fmt(row[col])


def render_league(table: pd.DataFrame) -> str:
    """The table as Markdown, one table per scenario (each with the unit of its u peak): the best
    value of each metric per scenario (among runs that ended ok; lower is better for every metric)
    in bold, ★ on the lowest of the metric the scenario ranks by; the rows of a scenario with
    replicates are their means ± the 95 % half-width; then the BLAS kernels that computed it
    (:func:`blas_kernels`)."""
    cols = list(METRICS)
    out = []
    for scen, grp in table.groupby("scenario", sort=False):
        ok = grp[grp["status"] == "ok"]
        best = {c: ok[c].min() for c in cols}
        first = grp.iloc[0]
        reps = int(first.get("replicates", 1))
        how = (f"; each row the mean ± 95 % half-width over {reps} replicates (their own noise seeds)"
               if reps > 1 else "")
        out += [f"**{scen}**: ranked by {first['rank_by']} (★){how}", "",
                "| scenario | controller | kind | "
                + " | ".join(h.format(unit=first["u_unit"]) for h in METRICS.values()) + " | status |",
                "|" + "---|" * (len(cols) + 4)]
        for _, row in grp.iterrows():
            cells = []
            for c in cols:
                text = _cell(row, c)
                if row["status"] == "ok" and np.isfinite(row[c]) and row[c] == best[c]:
                    text = f"**{text}**"
                cells.append(text)
            star = " ★" if row.get("rank") == 1 else ""
            out.append(f"| {row['scenario']} | {row['controller']}{star} | {row['kind']} | "
                       + " | ".join(cells) + f" | {row['status']} |")
        out.append("")
    return "\n".join(out) + "\n" + KERNELS_NOTE.format(blas_kernels()) + "\n"


def parse_league(text: str) -> dict[tuple[str, str], dict[str, tuple[float, float]]]:
    """The rows of a rendered league (:func:`render_league`): (scenario, controller) → metric →
    (value, half-width) as printed (half-width 0 for a single run, NaN for "–")."""
    out: dict[tuple[str, str], dict[str, tuple[float, float]]] = {}
    for line in text.splitlines():
        if not line.startswith("| ") or line.startswith("| scenario |"):
            continue
        cells = [c.strip() for c in line.strip("|").split("|")]
        vals = {}
        for col, cell in zip(METRICS, cells[3:-1]):
            cell = cell.strip("*")
            if cell == "–":
                vals[col] = (float("nan"), float("nan"))
                continue
            m, _, h = cell.partition(" ± ")
            vals[col] = (float(m.replace(" ", "")), float(h.replace(" ", "")) if h else 0.0)
        out[(cells[0], cells[1].removesuffix(" ★"))] = vals
    return out


def _print_unit(m: float, half: float) -> float:
    """Half the last printed digit of ``m ± half`` as :func:`_fmt_mean` prints it (its rounding)."""
    d = _decimals(m, half)
    if d is not None:
        return 0.5 * 10.0 ** (-d)
    return 0.5 * 10.0 ** (int(np.floor(np.log10(abs(m)))) - 3) if abs(m) < 1e4 and m != 0 else 0.5


def ensembles_agree(old: dict, new: dict, replicates: int, level: float = 0.95) -> list[str]:
    """Where two printed ensembles (:func:`parse_league` of two renderings) disagree: for each
    row and metric, the means may differ by the half-width of their difference,
    k·√(h_old² + h_new²), with k the ratio of the Student-t quantile at a Bonferroni level over
    every compared cell (2R − 2 degrees of freedom) to the 95 % one the half-widths carry
    (R − 1), plus the printed rounding of both. Returns the disagreements (empty: they agree); a
    row missing from either side is one."""
    from scipy.stats import t

    keys = sorted(set(old) | set(new))
    cells = sum(len(old.get(k, {})) for k in keys)
    alpha = (1 - level) / max(cells, 1)
    k_ = t.ppf(1 - alpha / 2, 2 * replicates - 2) / t.ppf(0.5 + level / 2, replicates - 1)
    bad = []
    for key in keys:
        if key not in old or key not in new:
            bad.append(f"{key}: only in {'the new' if key in new else 'the old'} table")
            continue
        for col, (m0, h0) in old[key].items():
            m1, h1 = new[key][col]
            if np.isnan(m0) and np.isnan(m1):
                continue
            tol = k_ * np.hypot(h0, h1) + _print_unit(m0, h0) + _print_unit(m1, h1)
            if not abs(m1 - m0) <= tol:
                bad.append(f"{key} {col}: {m0} ± {h0} against {m1} ± {h1} (allowed {tol:.3g})")
    return bad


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
        axes[1].bar(x, sub["ssi_cycles"], width, label=name)
    axes[0].set_yscale("log")
    axes[0].set_ylabel("Jx at T (44) [rad$^2$ s + rad$^2$/s]")
    axes[1].set_ylabel("stick-slip severity, last 2 periods [-]")
    axes[1].set_xticks(np.arange(len(scen)), scen, rotation=15)
    axes[0].legend(fontsize=8, loc="upper left", bbox_to_anchor=(1.01, 1.0))       # beside the bars, not on them
    axes[0].set_title(f"League: {len(scen)} scenario{'s' * (len(scen) != 1)} x {len(ctrls)} controllers")
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path
