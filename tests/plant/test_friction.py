"""Friction law (1) and its time-switched schedule."""
from __future__ import annotations

import math

import numpy as np
import pytest
from conftest import ALL_LAWS, TABLE2, TABLE3_STAGE1, TABLE3_STAGE2

from drillctl.plant.friction import SLIP_NEG, SLIP_POS, STICK, FrictionLaw, FrictionSchedule

LAWS = pytest.mark.parametrize("law", list(ALL_LAWS.values()), ids=list(ALL_LAWS))


def slip_formula(law: FrictionLaw, w: float) -> float:
    """(1) for |ω| ≥ φ_c, written out independently."""
    return (law.T_C + (law.T_B - law.T_C) * math.exp(-law.c_v * abs(w))) * math.copysign(1.0, w) + law.f_T * w


def band_formula(law: FrictionLaw, w: float) -> float:
    """(1) for |ω| < φ_c."""
    return (w / law.phi_c) * (law.T_C + (law.T_B - law.T_C) * math.exp(-law.c_v * law.phi_c) + law.f_T * law.phi_c)


@LAWS
@pytest.mark.parametrize("sign", [1.0, -1.0])
def test_continuous_at_band_edge(law, sign):
    pc = law.phi_c
    edge = sign * slip_formula(law, pc)              # value of the slipping branch at ±φ_c
    inside = law.torque(sign * pc * (1 - 1e-12))
    at = law.torque(sign * pc)
    outside = law.torque(sign * pc * (1 + 1e-12))
    # the law's slope is ~T_B/φ_c, so a 1e-12 relative step in ω moves T_F by ~1e-12 relative
    for val in (inside, at, outside):
        assert val == pytest.approx(edge, rel=1e-10)
    # and both sides agree with the band formula evaluated at the edge
    assert band_formula(law, sign * pc) == pytest.approx(edge, rel=1e-14)


@LAWS
def test_piecewise_values_match_formula(law):
    rng = np.random.default_rng(0)
    for w in np.concatenate([rng.uniform(-50, 50, 50), rng.uniform(-law.phi_c, law.phi_c, 50)]):
        expect = slip_formula(law, w) if abs(w) >= law.phi_c else band_formula(law, w)
        assert law.torque(w) == pytest.approx(expect, rel=1e-14, abs=1e-300)


@LAWS
def test_odd(law):
    rng = np.random.default_rng(1)
    ws = np.concatenate([rng.uniform(-30, 30, 100), rng.uniform(-2 * law.phi_c, 2 * law.phi_c, 100), [0.0]])
    for w in ws:
        assert law.torque(-w) == -law.torque(w)
    assert law.torque(0.0) == 0.0


@LAWS
def test_stick_slope_is_band_formula(law):
    expect = (law.T_C + (law.T_B - law.T_C) * math.exp(-law.c_v * law.phi_c) + law.f_T * law.phi_c) / law.phi_c
    assert law.stick_slope == pytest.approx(expect, rel=1e-14)
    # the stiffness the integrator has to absorb: ≈ T_B/φ_c
    assert law.stick_slope == pytest.approx(law.T_B / law.phi_c, rel=1e-4)


@LAWS
def test_torque_array_elementwise(law):
    rng = np.random.default_rng(2)
    ws = np.concatenate([rng.uniform(-30, 30, 200), rng.uniform(-2 * law.phi_c, 2 * law.phi_c, 200),
                         [0.0, law.phi_c, -law.phi_c]])
    got = law.torque_array(ws)
    assert got.shape == ws.shape
    np.testing.assert_allclose(got, [law.torque(w) for w in ws], rtol=1e-14, atol=0)
    grid = ws[:400].reshape(2, -1)
    np.testing.assert_allclose(law.torque_array(grid), got[:400].reshape(2, -1), rtol=1e-14, atol=0)


def test_mode():
    law = TABLE2
    pc = law.phi_c
    assert law.mode(0.0) == STICK
    assert law.mode(0.5 * pc) == STICK
    assert law.mode(-0.5 * pc) == STICK
    assert law.mode(pc) == SLIP_POS          # |ω| ≥ φ_c is the slipping branch of (1)
    assert law.mode(-pc) == SLIP_NEG
    assert law.mode(10.0) == SLIP_POS
    assert law.mode(-10.0) == SLIP_NEG


def test_slip_branch_is_the_law_outside_the_band():
    law = TABLE2
    for w in (1e-3, 0.7, 10.0, 100.0):
        assert law.slip_branch(w, 1) == pytest.approx(law.torque(w), rel=1e-15)
        assert law.slip_branch(-w, -1) == pytest.approx(law.torque(-w), rel=1e-15)


def test_table3_stages_share_the_operating_torque():
    # SPEC §6: both stages give the same T_F(ω_d) at ω_d = 10 rad/s
    assert TABLE3_STAGE1.torque(10.0) == pytest.approx(TABLE3_STAGE2.torque(10.0), rel=1e-6)


@pytest.mark.parametrize("bad", [dict(phi_c=0.0), dict(phi_c=-1e-4), dict(T_C=float("nan")),
                                 dict(T_B=float("inf")), dict(f_T=float("nan"))])
def test_law_validation(bad):
    args = dict(T_C=60.0, T_B=190.0, c_v=0.05, f_T=0.001, phi_c=1e-4)
    args.update(bad)
    with pytest.raises(ValueError):
        FrictionLaw(**args)


def test_schedule_half_open_stages():
    sch = FrictionSchedule(3, (0.0, 1.0, 2.5), (TABLE3_STAGE1, TABLE3_STAGE2, TABLE2))
    assert sch.stage_at(0.0) == 0
    assert sch.stage_at(0.999999) == 0
    assert sch.stage_at(1.0) == 1                  # a stage owns its start time …
    assert sch.stage_at(2.5 - 1e-9) == 1                  # … and not the next one's
    assert sch.stage_at(2.5) == 2
    assert sch.stage_at(100.0) == 2
    assert sch.law_at(0.5) is TABLE3_STAGE1
    assert sch.law_at(1.0) is TABLE3_STAGE2
    assert sch.law_at(3.0) is TABLE2
    # sample times k·Ts computed in floating point still land in the right stage
    t = np.arange(400) * 0.005
    stages = np.array([sch.stage_at(x) for x in t])
    np.testing.assert_array_equal(stages, np.where(np.arange(400) >= 200, 1, 0))


def test_schedule_constant():
    sch = FrictionSchedule.constant(2, TABLE2)
    assert sch.body == 2 and sch.t_starts == (0.0,) and sch.laws == (TABLE2,)
    assert sch.stage_at(0.0) == 0 and sch.stage_at(1e6) == 0


@pytest.mark.parametrize("t_starts,laws", [
    ((0.0, 1.0), (TABLE2,)),                      # one start per stage
    ((), ()),                                     # at least one stage
    ((0.5,), (TABLE2,)),                          # first stage at t = 0
    ((0.0, 1.0, 1.0), (TABLE2, TABLE2, TABLE2)),  # strictly increasing
    ((0.0, 2.0, 1.0), (TABLE2, TABLE2, TABLE2)),
])
def test_schedule_validation(t_starts, laws):
    with pytest.raises(ValueError):
        FrictionSchedule(3, t_starts, laws)
