"""The evidence of Sections 4.5 (Figs 16-17, the spectrum study) and 4.7 (Fig 21, the refined
string): named numbers measured in their sweeps' tidy summaries (study id -> DataFrame)."""
from __future__ import annotations

import numpy as np

__all__ = ["spectrum", "elements"]


def _ratio(df, body: int, num: str = "lqg", den: str = "adaptive"):
    """(frequencies [Hz], amplitude(num)/amplitude(den) of φ̇_body) sorted by frequency."""
    col = f"amp_dphi{body}"
    a = df[df["controller"] == num].set_index("frequency")[col].astype(float)
    b = df[df["controller"] == den].set_index("frequency")[col].astype(float)
    r = (a / b).dropna().sort_index()
    return r.index.to_numpy(float), r.to_numpy(float)


def spectrum(res: dict, params: dict) -> dict[str, float]:
    """LQG/adaptive ratio of the steady-state amplitude of φ̇_b per band: below 1 Hz, 1-2.5 Hz,
    above 10 Hz (in steady state the ratio of φ_b is the same), and its geometric mean below
    1 Hz per body."""
    df = res["fig16_17_spectrum"]
    if not {"adaptive", "lqg"} <= set(df["controller"]) or (df["status"] != "ok").any():
        raise ValueError("the spectrum study did not finish ok for both controllers")
    bodies = sorted(int(c[len("amp_dphi"):]) for c in df.columns if c.startswith("amp_dphi"))
    r = {b: _ratio(df, b) for b in bodies}
    f = r[bodies[0]][0]
    lo, mid, hi = f < 1.0, (f >= 1.0) & (f <= 2.5), f >= 10.0
    out: dict[str, float] = {"f_first": float(f[0]), "n_mid": float(mid.sum()), "n_bodies": float(len(bodies))}
    for b in (1, 3):
        x = r[b][1]
        out.update({f"r{b}_first": float(x[0]), f"r{b}_lo_min": float(x[lo].min()), f"r{b}_lo_max": float(x[lo].max()),
                    f"r{b}_mid_min": float(x[mid].min()), f"r{b}_mid_max": float(x[mid].max()),
                    f"dev{b}": float(np.abs(x[hi] - 1).max())})
    out["k_lo"] = float(sum(bool((r[b][1][lo] > 1).all()) for b in (1, 3)))
    out["k1_below"] = float((r[1][1][mid] < 1).sum())
    gm = [float(np.exp(np.log(r[b][1][lo]).mean())) for b in bodies]
    out.update({f"gm{b}": g for b, g in zip(bodies, gm)})
    out["gm_up"] = float(sum(a < b for a, b in zip(gm, gm[1:])))
    return out


def elements(res: dict, params: dict) -> dict[str, float]:
    """Jx(m)/Jx(1) of the adaptive controller for each variant i of the study (in the file's
    order): at m = 3 (``at3_i``), its largest value for m ≤ 11 and where (``peak_i``,
    ``mpeak_i``), at m = 11 (``end_i``), and |Jx(m_max)/Jx(11) − 1| (``flat_i``); with the
    counts of variants inside the claim's bands (``params``: peak, end, flat)."""
    d = res["fig21_elements"]
    d = d[d["controller"] == "adaptive"]
    if d.empty or (d["status"] != "ok").any():
        raise ValueError("the elements study did not finish ok")
    out: dict[str, float] = {}
    k_peak = k_end = k_flat = 0
    variants = list(d["variant"].drop_duplicates())
    for i, v in enumerate(variants):
        jx = d[d["variant"] == v].set_index("elements")["Jx"].astype(float).sort_index()
        c = jx / jx.loc[1]
        head = c.loc[:11]
        out.update({f"at3_{i}": float(c.loc[3]), f"peak_{i}": float(head.max()), f"mpeak_{i}": float(head.idxmax()),
                    f"end_{i}": float(c.loc[11]), f"flat_{i}": float(abs(c.iloc[-1] / c.loc[11] - 1))})
        k_peak += int(head.idxmax()) == 3 and params["peak"][0] <= head.max() <= params["peak"][1]
        k_end += params["end"][0] <= c.loc[11] <= params["end"][1]
        k_flat += abs(c.iloc[-1] / c.loc[11] - 1) < params["flat"]
    out.update({"n_var": float(len(variants)), "k_peak": float(k_peak), "k_end": float(k_end),
                "k_flat": float(k_flat), "m_max": float(d["elements"].max())})
    return out
