"""The engineers' metrics of summary.csv (drillctl.analysis.metrics) on traces with closed-form answers."""
from __future__ import annotations

import math

import numpy as np
import pytest

from drillctl.analysis.metrics import STUCK_SPEED, peak_current, stick_slip_severity, summary_metrics, time_stuck
from drillctl.plant.chain import Plant
from drillctl.sim.simulate import Trace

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


# ---------------------------------------------------------------- the field metrics (issue #35)

def _with_top(bit_err: np.ndarray, top: np.ndarray, T_D: np.ndarray, omega_d: float = 4.0) -> Trace:
    """A Table 1 trace whose bit speed error is ``bit_err`` around ``omega_d``, top speed ``top``,
    drive torque ``T_D``."""
    K = bit_err.size
    x = np.zeros((K, 9))
    x[:, 7], x[:, 4], x[:, 8] = omega_d + bit_err, top, T_D
    eps = np.zeros((K, 9))
    eps[:, 7] = bit_err
    z = np.zeros(K)
    return Trace(t=np.arange(K) * TS, x=x, eps=eps, u=z, f=np.zeros((K, 1)), Jx=z, Eu=z,
                 ctrl_ns=np.zeros(K, dtype=np.int64), info={}, events=0)


def test_the_first_mode_period_is_the_clamped_chains_closed_form():
    """Body 0 clamped, two equal bodies I on two springs k: ω² = (3 ∓ √5)/2 · k/I, the lower
    the first mode; the window is two of its periods."""
    from drillctl.analysis.metrics import CYCLES, cycles_window, first_mode_period

    I, k = 0.5, 200.0
    p = Plant(inertias=(1.0, I, I), stiffness=(k, k), damping=(0.0, 0.0))
    w1 = math.sqrt((3 - math.sqrt(5)) / 2 * k / I)
    assert first_mode_period(p) == pytest.approx(2 * math.pi / w1, rel=1e-12)
    assert cycles_window(p) == pytest.approx(CYCLES * 2 * math.pi / w1, rel=1e-12) and CYCLES >= 2


def test_the_bit_speed_cost_drive_energy_and_torque_swing_are_their_integrals():
    """ε_bit = A sin(2π t / P) over 4 whole periods: ∫ε² dt = A² T / 2 (trapezoid on 200 samples
    a period: exact for a sampled sinusoid over whole periods); T_D ω_0 = 50 N m × 3 rad/s over
    T = 4 s: 600 J; T_D swinging between 20 and 80 N m in the last 2 s: 60 N m."""
    from drillctl.analysis.metrics import drive_energy, speed_error_cost, surface_torque_p2p

    P, A = 1.0, 0.7
    t = np.arange(801) * TS                                      # 4 s
    T_D = np.where(t >= 2.0, 50.0 + 30.0 * np.cos(2 * math.pi * t), 50.0)
    tr = _with_top(A * np.sin(2 * math.pi * t / P), np.full(t.size, 3.0), np.full(t.size, 50.0))
    assert speed_error_cost(tr, 4) == pytest.approx(A * A * 4.0 / 2, rel=1e-12)
    assert drive_energy(tr, 4) == pytest.approx(600.0, rel=1e-12)
    tr = _with_top(np.zeros(t.size), np.zeros(t.size), T_D)
    assert surface_torque_p2p(tr, 2.0) == pytest.approx(60.0, rel=1e-12)
    assert surface_torque_p2p(tr, 1.0) == pytest.approx(60.0, rel=1e-12)


def test_ssi_over_whole_cycles_sees_a_long_cycle_a_2_s_window_misses():
    """A stick-slip cycle of 6 s (stuck 3 s, then 3 s at 2 ω_d) on a chain whose first mode has
    that period (three unit bodies clamped at body 0: λ_1 = (2 − 2 cos(π/7)) k/I, k chosen for
    6 s): over the two whole periods (12 s) half the samples slip, SSI = (2 ω_d − 0)/(2 ω_d) = 1;
    the fixed 2 s window, all slip, sees a steady bit."""
    from drillctl.analysis.metrics import cycles_window, summary_metrics

    omega_d = 4.0
    k = (2 * math.pi / 6.0) ** 2 / (2 - 2 * math.cos(math.pi / 7))
    p = Plant(inertias=(1.0, 1.0, 1.0, 1.0), stiffness=(k, k, k), damping=(0.0, 0.0, 0.0))
    assert cycles_window(p) == pytest.approx(12.0, rel=1e-12)
    t = np.arange(int(23.5 / TS) + 1) * TS
    bit = np.where((t % 6.0) < 3.0, 0.0, 2 * omega_d)
    m = summary_metrics(_with_top(bit - omega_d, np.zeros(t.size), np.zeros(t.size), omega_d), p)
    assert m["ssi_cycles"] == pytest.approx(1.0, rel=2e-3)
    assert m["ssi"] == 0.0                                      # the last 2 s are all slip
    assert not m["steady"]


def test_steady_asks_the_bit_to_stay_within_10_percent_of_its_set_point():
    """The bit within ±9 % of ω_d over the window is steady; one sample at −11 % is not; and a run
    shorter than the window is not judged steady."""
    from drillctl.analysis.metrics import steady

    t = np.arange(401) * TS
    err = 0.09 * 4.0 * np.sin(2 * math.pi * t)
    assert steady(_with_top(err, t, t), 4, 2.0)
    err[300] = -0.11 * 4.0
    assert not steady(_with_top(err, t, t), 4, 2.0)
    assert not steady(_with_top(np.zeros(401), t, t), 4, 2.5)


def test_run_prints_the_lab_chains_ssi_over_whole_cycles_and_its_time_stuck(tmp_path):
    """`drillctl run` on a paper scenario prints its numbers and, beside them, SSI over two
    periods of the chain's first mode and the time stuck, the values of summary.csv."""
    import csv

    from typer.testing import CliRunner

    from drillctl.cli import app

    out = tmp_path / "run"
    res = CliRunner().invoke(app, ["run", "scenarios/single_friction.yaml", "--out", str(out), "--no-plots",
                                   "--set", "duration=2.0"])
    assert res.exit_code == 0, res.output
    lines = res.output.splitlines()
    k = next(i for i, line in enumerate(lines) if line.split()[:1] == ["controller"])
    head = lines[k].split()
    assert head == ["controller", "Jx", "Eu", "converged", "ssi_cycles", "t_stuck", "ctrl_us", "status"], head
    rows = {r["controller"]: r for r in csv.DictReader((out / "summary.csv").open())}
    for line in lines[k + 1:k + 1 + len(rows)]:
        cells = dict(zip(head, line.split()))
        row = rows[cells["controller"]]
        assert float(cells["ssi_cycles"]) == pytest.approx(float(row["ssi_cycles"]), rel=1e-5)
        assert float(cells["t_stuck"]) == pytest.approx(float(row["t_stuck"]), rel=1e-5)
