"""The built-in laws' steps (drillctl/control/steps.py) on their records (control/record.py),
against answers worked by hand: u = u_d − K ε (28); two samples of Algorithm 3 with the
saturated u^ε carried to the next prediction; the adaptive LQR's window, count and warm-ups;
its forecast term on an exact AR(1) window (f̂(i+j) = θ^j f_i); the dispatch and saturation of
law_step."""
from __future__ import annotations

import numpy as np
import pytest
from conftest import make_problem

from drillctl.control import record, steps
from drillctl.control.record import LawRecord
from drillctl.controllers import LQG
from drillctl.sim.simulate import design_for


def test_lqr_step_is_u_d_minus_k_eps():
    assert steps.lqr_step(np.array([0.5, 0.25, -2.0]), 10.0, np.array([1.0, 2.0, 0.5])) == 10.0 - 1.0 + 1.0


@pytest.mark.parametrize("u_max, u1, u_prev1", [(100.0, 7.0, -3.0), (5.0, 5.0, -5.0)])
def test_lqg_step_by_hand(u_max, u1, u_prev1):
    """A = I, B = (1, 0), L = I/2, C = I, K = (1, 1), x̂_{−1} = 0, u_d = 10. Sample 0: p = pred0 = 0,
    x̂ = ε/2 = (1, 2), u = clip(10 − 3). Sample 1 (ε = 0): p = x̂ + B u^ε_prev, x̂ = p/2, u = 10 − Σx̂;
    with u_max = 5 the applied (saturated) u^ε = −5 is what the prediction carries, not −3."""
    law = LawRecord.of(record.LAW_LQG, u_max, k_x=np.ones(2), A=np.eye(2), b=np.array([1.0, 0.0]),
                       L=0.5 * np.eye(2), C=np.eye(2), pred0=np.zeros(2), x_hat=np.zeros(2))
    args = (law.floats, law.k_x, law.A, law.b, law.L, law.C, law.pred0, law.x_hat)
    assert steps.lqg_step(np.array([2.0, 4.0]), 10.0, *args) == u1
    np.testing.assert_array_equal(law.x_hat, [1.0, 2.0])
    assert law.floats[record.U_PREV] == u_prev1 and law.floats[record.HAS_X_HAT] == 1.0
    pred = np.array([1.0 + u_prev1, 2.0])
    u2 = steps.lqg_step(np.zeros(2), 10.0, *args)
    np.testing.assert_array_equal(law.x_hat, pred / 2)
    assert u2 == min(u_max, 10.0 - pred.sum() / 2)


def _adaptive(warmup: str, n: int = 1, N: int = 6, N_min: int = 3) -> LawRecord:
    return LawRecord.of(record.LAW_ADAPTIVE, 200.0, n=n, N=N, N_min=N_min, warmup=record.WARMUP_CODES[warmup],
                        cond_max=1e8, rho_max=1.0, k_x=np.array([2.0, 1.0]), beta=np.full((1, 4), 0.5),
                        beta_sum=np.array([2.0]), buf=np.zeros((1, N)), order=np.zeros(1, dtype=np.int64),
                        theta=np.zeros((1, n)), cond=np.zeros(1))


def _window(law: LawRecord, eps, f):
    return steps.adaptive_window(eps, f, law.ints, law.k_x, law.beta_sum, law.buf, law.order, law.theta, law.cond)


@pytest.mark.parametrize("warmup, first", [("lqr", -5.0), ("open_loop", 0.0), ("hold", -5.0 - 2.0 * 3.0)])
def test_adaptive_window_warm_ups_count_and_shift(warmup, first):
    """K_x ε = 2·2 + 1·1 = 5, Σβ = 2, f = 3: −5 (lqr), 0 (open loop: u = u_d), −5 − 6 (hold).
    The count reaches N_min = 3 at the third sample, which is the first with the AR term due."""
    law = _adaptive(warmup)
    eps = np.array([2.0, 1.0])
    law.theta[:] = 9.0
    assert _window(law, eps, np.array([3.0])) == (first, False)
    assert law.count == 1 and law.buf[0, -1] == 3.0 and law.theta[0, 0] == 0.0 and np.isnan(law.cond[0])
    assert _window(law, eps, np.array([4.0]))[1] is False
    u_eps, due = _window(law, eps, np.array([5.0]))
    assert (u_eps, due) == (-5.0, True) and law.count == 3
    np.testing.assert_array_equal(law.buf[0], [0.0, 0.0, 0.0, 3.0, 4.0, 5.0])       # newest last


def test_adaptive_step_forecasts_an_exact_ar1_window():
    """f_k = 0.9^k: the fit is θ = 0.9, the forecast f̂(i+j) = 0.9^j f_i, so the term is
    Σ_j β_j 0.9^j f_i with β_j = 0.5 (four of them) on top of −K_x ε."""
    law = _adaptive("lqr", n=1, N=6, N_min=3)
    eps = np.array([2.0, 1.0])
    f = 0.9 ** np.arange(6.0)
    for k in range(6):
        u = steps.adaptive_step(eps, f[k:k + 1], 10.0, law.ints, law.floats, law.k_x, law.beta, law.beta_sum,
                                law.buf, law.order, law.theta, law.cond)
    assert law.order[0] == 1 and law.theta[0, 0] == pytest.approx(0.9, rel=1e-12)
    want = 10.0 - 5.0 - 0.5 * f[5] * sum(0.9 ** j for j in range(4))
    assert u == pytest.approx(want, rel=1e-12)


def test_law_step_dispatches_and_saturates():
    eps, f = np.array([2.0, 1.0]), np.zeros(1)
    lqr = LawRecord.of(record.LAW_LQR, 2.5, k_x=np.array([-1.0, 0.0]))
    ol = LawRecord.of(record.LAW_OPEN_LOOP, 2.5)
    for law, want in ((lqr, 2.5), (ol, -2.5)):          # 1 + 2 = 3 -> 2.5; u_d = −7 -> −2.5
        u_d = 1.0 if law is lqr else -7.0
        got = steps.law_step(eps, f, u_d, law.ints, law.floats, law.k_x, law.beta, law.beta_sum, law.buf,
                             law.order, law.theta, law.cond, law.A, law.b, law.L, law.C, law.pred0, law.x_hat,
                             law.pi, law.pi_out)
        assert got == want


def test_the_lqgs_x_hat_and_u_prev_read_its_record():
    """LQG.x_hat and LQG.u_prev were attributes before the record: they read it now, None and 0
    before the first step, then the step's x̂ and saturated u^ε."""
    design = design_for(make_problem("single_friction", 0.05))
    lqg = LQG("lqg")
    lqg.reset(design)
    assert lqg.x_hat is None and lqg.u_prev == 0.0
    eps = np.full(design.disc.A_d.shape[0], 0.01)
    u = lqg.step(eps, np.zeros(1), 66.0)
    np.testing.assert_array_equal(lqg.x_hat, lqg.estimate())
    assert lqg.u_prev == u - 66.0
