"""The designs computed once per process (drillctl.control.memo, issue #38): the same numbers as a
fresh computation, copies that a caller may write into, and a new computation for new inputs."""
from __future__ import annotations

import numpy as np

from drillctl.control import lqr
from drillctl.control.memo import same_inputs_once


def test_a_remembered_result_is_a_copy_of_the_first():
    calls = []

    @same_inputs_once(maxsize=2)
    def f(a, s):
        calls.append(s)
        return a * s, np.full(2, float(s))

    a = np.arange(3.0)
    first = f(a, 2)
    first[0][:] = -1.0                                          # the caller writes into its copy
    again = f(a.copy(), 2)
    assert calls == [2] and again[0].tolist() == [0.0, 2.0, 4.0]
    assert f(a, 3)[0].tolist() == [0.0, 3.0, 6.0] and calls == [2, 3]
    assert f(a + np.array([0.0, 0.0, 1e-12]), 2)[0][2] != 4.0  # other bytes: computed anew
    assert calls == [2, 3, 2]                                   # maxsize 2: (a, 2) was the oldest, gone
    f(a, 2)
    assert calls == [2, 3, 2, 2]


def test_the_remembered_riccati_recursion_is_the_recursion():
    rng = np.random.default_rng(3)
    A, B, Q = rng.normal(size=(4, 4)) * 0.5, rng.normal(size=(4, 1)), np.eye(4)
    K1, P1 = lqr.finite_horizon_lqr(A, B, Q, 1e-2, 40)
    K2, P2 = lqr.finite_horizon_lqr.__wrapped__(A, B, Q, 1e-2, 40)
    assert np.array_equal(K1, K2) and np.array_equal(P1, P2)
    K1[:] = 0.0
    assert np.array_equal(lqr.finite_horizon_lqr(A, B, Q, 1e-2, 40)[0], K2)
