"""The engineers' metrics of summary.csv (drillctl.core.metrics) on traces with closed-form answers."""
from __future__ import annotations

import math

import numpy as np
import pytest

from drillctl.core.metrics import STUCK_SPEED, peak_current, stick_slip_severity, summary_metrics, time_stuck
from drillctl.core.plant import Plant
from drillctl.core.simulate import Trace

TS = 0.005


def _trace(bit: np.ndarray, T_D: np.ndarray | None = None, u: np.ndarray | None = None) -> Trace:
    """A Table 1 trace whose bit (body 3) speed is ``bit``, motor torque ``T_D``, voltage ``u``."""
    K = bit.size
    x = np.zeros((K, 9))
    x[:, 7] = bit
    if T_D is not None:
        x[:, 8] = T_D
    z = np.zeros(K)
    return Trace(t=np.arange(K) * TS, x=x, eps=x.copy(), u=z if u is None else u, f=np.zeros((K, 1)), Jx=z,
                 Eu=z, ctrl_ns=np.zeros(K, dtype=np.int64), info={}, events=0)


def test_ssi_of_a_sinusoid_is_amplitude_over_mean():
    """ω = m + A sin(2π t / 0.5 s): (max − min)/(2 mean) = A/m over whole periods (the 2 s window
    holds four, sampled at 100 points each, so max and min are hit to 1 − cos(π/100))."""
    t = np.arange(801) * TS
    m, A = 10.0, 3.0
    tr = _trace(m + A * np.sin(2 * math.pi * t / 0.5))
    assert stick_slip_severity(tr, 4) == pytest.approx(A / m, rel=1e-3)
    # 2 s of stick (0) then slip (20 rad/s), 401 samples: the window is the whole run
    full_stick = _trace(np.concatenate([np.zeros(200), 20.0 * np.ones(201)]))
    assert stick_slip_severity(full_stick, 4) == pytest.approx(20.0 / (2 * 20.0 * 201 / 401), rel=1e-12)
    # only the last 2 s count: a long steady start changes nothing
    longer = _trace(np.concatenate([10.0 * np.ones(1000), np.zeros(200), 20.0 * np.ones(201)]))
    assert stick_slip_severity(longer, 4) == stick_slip_severity(full_stick, 4)
    assert math.isnan(stick_slip_severity(_trace(np.zeros(100)), 4))            # no mean speed


def test_time_stuck_counts_the_intervals_below_the_threshold():
    """Bit at rest for 1 s (200 intervals), then at 10 rad/s: 1 s stuck; just under the
    threshold counts, at it does not."""
    bit = np.concatenate([np.zeros(200), 10.0 * np.ones(401)])
    assert time_stuck(_trace(bit), 4) == pytest.approx(200 * TS, rel=1e-12)
    edge = np.concatenate([np.full(10, STUCK_SPEED * 0.999), np.full(10, STUCK_SPEED), [5.0]])
    assert time_stuck(_trace(edge), 4) == pytest.approx(10 * TS, rel=1e-12)


def test_peaks_of_current_and_voltage():
    """i = T_D/K_e (4.9 N m/A in Table 1): a torque peak of −98 N m is 20 A; u peak is max |u|."""
    T_D = np.array([0.0, 30.0, -98.0, 10.0])
    u = np.array([0.0, 150.0, -199.0, 3.0])
    tr = _trace(np.ones(4), T_D, u)
    assert peak_current(tr, 4.9) == pytest.approx(20.0, rel=1e-15)
    row = summary_metrics(tr, Plant())
    assert row["i_peak"] == pytest.approx(20.0, rel=1e-15) and row["u_peak"] == 199.0


def test_a_bit_turning_backwards_is_not_stuck():
    """|φ̇| < 0.1 rad/s is stuck whatever the sign: 4 intervals at −5 rad/s (turning backwards)
    and 3 at −0.05 rad/s (stuck, just behind zero) give 3 Ts stuck, not 7 Ts."""
    bit = np.concatenate([np.full(4, -5.0), np.full(3, -0.05), [10.0]])
    assert time_stuck(_trace(bit), 4) == pytest.approx(3 * TS, rel=1e-12)


def test_a_torque_drive_reports_no_motor_current():
    """A torque drive (drive_lag > 0) has no armature: i_peak is NaN, while the DC motor of the
    same trace gives max |T_D| / K_e = 49 / 4.9 = 10 A."""
    tr = _trace(np.ones(3), T_D=np.array([0.0, -49.0, 20.0]))
    assert math.isnan(summary_metrics(tr, Plant(drive_lag=0.02))["i_peak"])
    assert summary_metrics(tr, Plant())["i_peak"] == pytest.approx(10.0, rel=1e-15)
