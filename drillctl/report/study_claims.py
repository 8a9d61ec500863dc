"""The claims of Sections 4.5 (Figs 16-17) and 4.7 (Fig 21) beside the evidence of their
sweeps' ``summary.csv``; every row states the criterion that decides whether the claim holds."""
from __future__ import annotations

import numpy as np

from .markdown import Row, fmt, grade, yes

__all__ = ["spectrum_rows", "elements_rows", "EQUAL_REL", "PEAK_BAND", "END_BAND", "FLAT_BEYOND"]

#: "equal" amplitudes above 10 Hz: the LQG/adaptive ratio within 1 ± this
EQUAL_REL = 0.1
#: Fig 21: the paper's peak, 150 % of Jx(1) at m = 3, taken as held within this band of Jx(3)/Jx(1)
PEAK_BAND = (1.4, 1.6)
#: Fig 21: the paper's end value, 125 % at m = 11, held within this band of Jx(11)/Jx(1)
END_BAND = (1.15, 1.35)
#: Fig 21: "no significant effect" beyond 11 elements: |Jx(m_max)/Jx(11) − 1| below this
FLAT_BEYOND = 0.05


def _ratio(df, body: int, num: str = "lqg", den: str = "adaptive"):
    """(frequencies, amplitude(num)/amplitude(den) of φ̇_body) sorted by frequency."""
    col = f"amp_dphi{body}"
    a = df[df["controller"] == num].set_index("frequency")[col].astype(float)
    b = df[df["controller"] == den].set_index("frequency")[col].astype(float)
    r = (a / b).dropna().sort_index()
    return r.index.to_numpy(float), r.to_numpy(float)


def spectrum_rows(df) -> list[Row]:
    """Section 4.5: the three bands and the body-to-body trend, from the ratio LQG/adaptive of
    the steady-state amplitudes of φ̇_b (in steady state the ratio of φ_b is the same)."""
    study = "4.5 (Figs 16–17)"
    if not {"adaptive", "lqg"} <= set(df["controller"]) or (df["status"] != "ok").any():
        return [Row(study, "amplitude spectra", "adaptive 2–10× lower below 1 Hz",
                    "the study did not finish ok for both controllers", "")]
    bodies = sorted(int(c[len("amp_dphi"):]) for c in df.columns if c.startswith("amp_dphi"))
    r = {b: _ratio(df, b) for b in bodies}
    f = r[bodies[0]][0]
    lo, mid, hi = f < 1.0, (f >= 1.0) & (f <= 2.5), f >= 10.0
    rows = []
    k = sum(bool((r[b][1][lo] > 1).all()) for b in (1, 3))
    rows.append(Row(study, "LQG/adaptive amplitude of φ̇₁, φ̇₃ below 1 Hz (yes: above 1 at every f < 1 Hz "
                           "for both bodies)", "adaptive 2–10× lower (10× for φ̇₁ at 0.1 Hz)",
                    "; ".join(f"body {b}: {fmt(r[b][1][0], 3)} at {fmt(f[0], 2)} Hz, {fmt(r[b][1][lo].min(), 3)}"
                              f"…{fmt(r[b][1][lo].max(), 3)} below 1 Hz" for b in (1, 3)), grade(k, 2)))
    below = f[mid][r[1][1][mid] < 1]
    b3_ok = bool((r[3][1][mid] >= 1).all())
    rows.append(Row(study, "1–2.5 Hz: LQG/adaptive of φ̇₁ (yes: below 1 somewhere in the band while φ̇₃'s "
                           "stays ≥ 1 throughout)", "LQG lower for body 1 in 1–2.5 Hz; body 3 still lower "
                                                    "with adaptive",
                    f"body 1 below 1 at {len(below)}/{int(mid.sum())} frequencies"
                    + (f" ({fmt(below.min(), 3)}–{fmt(below.max(), 3)} Hz, min {fmt(r[1][1][mid].min(), 3)})"
                       if len(below) else "")
                    + f"; body 3 {fmt(r[3][1][mid].min(), 3)}…{fmt(r[3][1][mid].max(), 3)}",
                    yes(len(below) > 0 and b3_ok)))
    dev = {b: float(np.abs(r[b][1][hi] - 1).max()) for b in (1, 3)}
    rows.append(Row(study, f"above 10 Hz: max |LQG/adaptive − 1| of φ̇₁, φ̇₃ (equal: < {fmt(EQUAL_REL)})",
                    "equal above 10 Hz", "; ".join(f"body {b}: {fmt(dev[b], 3)}" for b in (1, 3)),
                    grade(sum(dev[b] < EQUAL_REL for b in (1, 3)), 2)))
    gm = [float(np.exp(np.log(r[b][1][lo]).mean())) for b in bodies]
    rows.append(Row(study, "geometric mean of LQG/adaptive below 1 Hz per body (yes: rises from body 0 to "
                           "body 3)", "the closer the body to the disturbance, the better the improvement",
                    " / ".join(f"body {b} {fmt(g, 3)}" for b, g in zip(bodies, gm)),
                    yes(all(a < b for a, b in zip(gm, gm[1:])))))
    return rows


def elements_rows(df) -> list[Row]:
    """Section 4.7: Jx(m)/Jx(1) of the adaptive controller for every variant of the study."""
    study = "4.7 (Fig 21)"
    d = df[df["controller"] == "adaptive"]
    if d.empty or (d["status"] != "ok").any():
        return [Row(study, "Jx vs elements", "peak ≈ 150 % at 3 elements",
                    "the study did not finish ok", "")]
    curves = {}
    for v, g in d.groupby("variant", sort=False):
        jx = g.set_index("elements")["Jx"].astype(float).sort_index()
        curves[v] = jx / jx.loc[1]
    peak = {v: (int(c.loc[:11].idxmax()), float(c.loc[:11].max())) for v, c in curves.items()}
    at3 = {v: float(c.loc[3]) for v, c in curves.items()}
    shows = [v for v in curves if peak[v][0] == 3 and PEAK_BAND[0] <= peak[v][1] <= PEAK_BAND[1]]
    rows = [Row(study, f"Jx(3)/Jx(1) and the largest Jx(m)/Jx(1), m ≤ 11, per variant (yes: some variant "
                       f"peaks at m = 3 within {fmt(PEAK_BAND[0])}–{fmt(PEAK_BAND[1])})",
                "peaks ≈ 150 % of the 1-element value at 3 elements",
                "; ".join(f"{v}: {fmt(at3[v], 3)}, max {fmt(peak[v][1], 3)} at m = {peak[v][0]}" for v in curves),
                yes(bool(shows)))]
    end = {v: float(c.loc[11]) for v, c in curves.items()}
    near = [v for v in curves if END_BAND[0] <= end[v] <= END_BAND[1]]
    rows.append(Row(study, f"Jx(11)/Jx(1) per variant (yes: some variant within {fmt(END_BAND[0])}–"
                           f"{fmt(END_BAND[1])})", "≈ 125 % at 11 elements",
                    "; ".join(f"{v}: {fmt(end[v], 3)}" for v in curves)
                    + (f" — within: {', '.join(near)}" if near else ""), yes(bool(near))))
    m_max = int(min(c.index.max() for c in curves.values()))
    if m_max > 11:
        flat = {v: float(c.loc[m_max] / c.loc[11] - 1) for v, c in curves.items()}
        rows.append(Row(study, f"Jx({m_max})/Jx(11) − 1 per variant (flat: |·| < {fmt(FLAT_BEYOND)})",
                        "more elements do not change Jx significantly",
                        "; ".join(f"{v}: {fmt(100 * flat[v], 2)} %" for v in curves),
                        grade(sum(abs(x) < FLAT_BEYOND for x in flat.values()), len(flat))))
    return rows
