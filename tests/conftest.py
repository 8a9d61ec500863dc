"""Shared builders for the numerical-core tests: the paper's friction tables and the
Problems of its scenarios (SPEC §6), plus a few small numerical helpers."""
from __future__ import annotations

import time

import numpy as np
import pytest

from drillctl.plant.chain import Plant, discretise
from drillctl.plant.friction import FrictionLaw, FrictionSchedule
from drillctl.sim.simulate import NoiseSpec, Problem

# Friction tables of SPEC §6 (T_C, T_B [N m], c_v [s/rad], f_T [N m s/rad], φ_c [rad/s]).
C_V, F_T, PHI_C = 0.05, 0.001, 1e-4
TABLE2 = FrictionLaw(60.0, 190.0, C_V, F_T, PHI_C)
TABLE3_STAGE1 = FrictionLaw(200.0, 210.0, C_V, F_T, PHI_C)
TABLE3_STAGE2 = FrictionLaw(45.0, 310.5518, C_V, F_T, PHI_C)
TABLE4_T1 = FrictionLaw(60.0, 200.0, C_V, F_T, PHI_C)
TABLE4_T2 = FrictionLaw(100.0, 160.0, C_V, F_T, PHI_C)
ALL_LAWS = {"table2": TABLE2, "table3_stage1": TABLE3_STAGE1, "table3_stage2": TABLE3_STAGE2,
            "table4_T1": TABLE4_T1, "table4_T2": TABLE4_T2}

# Section 4 defaults.
OMEGA_D = 10.0
TS = 0.005
Q_DEFAULT = np.diag([1.0] * 8 + [0.0])
R_DEFAULT = 1e-4


def frictions_for(scenario: str) -> tuple[FrictionSchedule, ...]:
    """Friction schedules of the paper's scenarios."""
    if scenario == "single_friction":
        return (FrictionSchedule.constant(3, TABLE2),)
    if scenario == "step_friction":
        return (FrictionSchedule(3, (0.0, 1.0), (TABLE3_STAGE1, TABLE3_STAGE2)),)
    if scenario == "two_frictions":
        return (FrictionSchedule.constant(3, TABLE4_T1), FrictionSchedule.constant(2, TABLE4_T2))
    raise KeyError(scenario)


def make_problem(scenario: str, duration: float, substeps: int = 5,
                 noise: NoiseSpec | None = None, Ts: float = TS) -> Problem:
    """A Problem of one of the paper's scenarios on the Table 1 plant."""
    return Problem(plant=Plant(), frictions=frictions_for(scenario), omega_d=OMEGA_D, Ts=Ts,
                   duration=duration, Q=Q_DEFAULT, R=R_DEFAULT, substeps=substeps,
                   noise=noise or NoiseSpec())


def rel_err(a, b) -> float:
    """‖a − b‖ / ‖b‖ (Frobenius)."""
    a, b = np.asarray(a, dtype=float), np.asarray(b, dtype=float)
    return float(np.linalg.norm(a - b) / np.linalg.norm(b))


def theta_from_roots(roots) -> np.ndarray:
    """AR weights θ whose characteristic polynomial z^n − θ_1 z^(n−1) − … − θ_n has ``roots``."""
    return -np.real(np.poly(roots))[1:]


def random_roots(rng: np.random.Generator, n: int, r_lo: float, r_hi: float) -> np.ndarray:
    """n roots with moduli in [r_lo, r_hi]: conjugate pairs while possible, one real if n is odd."""
    roots = []
    while len(roots) + 2 <= n:
        r, a = rng.uniform(r_lo, r_hi), rng.uniform(0.05, 3.0)
        roots += [r * np.exp(1j * a), r * np.exp(-1j * a)]
    if len(roots) < n:
        roots.append(rng.choice([-1.0, 1.0]) * rng.uniform(r_lo, r_hi))
    return np.array(roots)


@pytest.fixture(scope="session")
def plant() -> Plant:
    return Plant()


@pytest.fixture(scope="session")
def disc_single(plant):
    """ZOH model of the Table 1 plant, friction on body 3, Ts = 5 ms."""
    return discretise(*plant.matrices((3,)), TS)


@pytest.fixture(scope="session")
def disc_two(plant):
    """ZOH model with two frictions (bodies 3 and 2), Ts = 5 ms."""
    return discretise(*plant.matrices((3, 2)), TS)


@pytest.fixture(scope="session")
def single_friction_traces():
    """Section 4.1 (Table 2, ω_d = 10 rad/s, T = 8 s): adaptive and LQG traces, run once."""
    from drillctl.controllers import LQG, AdaptiveLQR
    from drillctl.sim.simulate import simulate

    problem = make_problem("single_friction", 8.0)
    return {"adaptive": simulate(problem, AdaptiveLQR("adaptive")), "lqg": simulate(problem, LQG("lqg"))}


# ---- progress: a line per test file -------------------------------------------------------------
# `make test` runs the suite on every CPU (pytest-xdist); a person reads one line per test file as
# it completes, its counts and the whole run's share done, instead of 900 dots. A failure's letter
# still shows at once (and its report at the end, as always).
class _FileProgress:
    def __init__(self, config: pytest.Config) -> None:
        self.config, self.left, self.counts, self.done, self.total = config, {}, {}, 0, 0
        self.start = time.monotonic()

    def expect(self, nodeids) -> None:
        if self.total:                       # each xdist worker reports the same collection
            return
        for nid in nodeids:
            f = nid.split("::")[0]
            self.left[f] = self.left.get(f, 0) + 1
        self.total = len(nodeids)

    def pytest_collection_finish(self, session: pytest.Session) -> None:
        self.expect([item.nodeid for item in session.items])

    @pytest.hookimpl(optionalhook=True)
    def pytest_xdist_node_collection_finished(self, node, ids) -> None:
        self.expect(ids)

    def pytest_report_teststatus(self, report, config):
        if report.when == "call" and report.passed:
            return "passed", "", "PASSED"    # no dot: the file's line says it

    def pytest_runtest_logreport(self, report) -> None:
        f = report.nodeid.split("::")[0]
        if report.failed:
            outcome = "failed" if report.when == "call" else "error"
        else:
            outcome = "skipped" if report.skipped else "passed" if report.when == "call" else None
        if outcome:
            c = self.counts.setdefault(f, {})
            c[outcome] = c.get(outcome, 0) + 1
        if report.when != "teardown" or f not in self.left:
            return
        self.left[f] -= 1
        self.done += 1
        if self.left[f] == 0:
            said = ", ".join(f"{n} {k}" for k, n in self.counts.get(f, {}).items())
            tr = self.config.pluginmanager.get_plugin("terminalreporter")
            if tr is not None:
                m, sec = divmod(int(time.monotonic() - self.start), 60)
                tr.write_line(f"[{100 * self.done // max(self.total, 1):3d} %  {m:2d}:{sec:02d}] {f}: {said}")


def pytest_configure(config: pytest.Config) -> None:
    if config.getoption("verbose") <= 0 and not hasattr(config, "workerinput"):
        config.pluginmanager.register(_FileProgress(config), "drillctl-file-progress")


@pytest.fixture
def spy(monkeypatch):
    """Counts the compiled runs (drillctl.sim.fastloop.run_compiled) and their samples handed
    back to ClosedLoop.advance: the list of their results, in order."""
    import sys

    from drillctl.sim import fastloop

    runs = []
    real = fastloop.run_compiled

    def counted(*args, **kwargs):
        runs.append(real(*args, **kwargs))
        return runs[-1]

    monkeypatch.setattr(fastloop, "run_compiled", counted)
    monkeypatch.setattr(sys.modules["drillctl.sim.simulate"], "run_compiled", counted)
    return runs
