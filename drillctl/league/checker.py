"""Check a controller class against the contract, in the spirit of Gymnasium's env checker.

``drillctl check-controller package.module:Name`` and :func:`check_controller` (for tests) run
every rule of :mod:`drillctl.core.contract` on the class: it builds as ``Class(name, **params)``,
``reset(design)`` works, ``step`` returns one finite float [V] within ±u_max, ``info()`` matches
``info_fields``, the inputs are not modified, two fresh instances given the same inputs give the
same outputs, ``reset`` forgets everything before it, a call takes less than one sampling period,
and a short closed-loop run ends ``ok``. Inputs are drawn from ``numpy.random.default_rng(seed)``.
"""
from __future__ import annotations

import time
import traceback
from dataclasses import dataclass, field
from typing import Any, Callable

import numpy as np

from ..controllers.user import check_info, check_step_value, import_class
from ..core.contract import Design
from ..core.simulate import Problem, design_for

__all__ = ["check_controller", "assert_controller", "CheckReport", "RuleResult", "RULES", "default_problem"]

#: the rules, in the order they run
RULES = ("construct", "reset", "step_returns_float", "saturation", "info_matches_fields",
         "inputs_unchanged", "deterministic", "reset_forgets_state", "time_per_call", "closed_loop")


@dataclass(frozen=True)
class RuleResult:
    """One rule: ``passed`` True/False, or None when skipped (an earlier rule failed)."""

    rule: str
    passed: bool | None
    detail: str = ""


@dataclass
class CheckReport:
    """What :func:`check_controller` found for ``target``."""

    target: str
    results: list[RuleResult] = field(default_factory=list)

    @property
    def ok(self) -> bool:
        return all(r.passed for r in self.results)

    @property
    def failed(self) -> list[str]:
        return [r.rule for r in self.results if r.passed is False]

    def format(self) -> str:
        mark = {True: "pass", False: "FAIL", None: "skip"}
        lines = [f"{self.target}:"]
        lines += [f"  {mark[r.passed]:4}  {r.rule}{': ' + r.detail if r.detail else ''}" for r in self.results]
        lines.append(f"{'ok' if self.ok else 'failed: ' + ', '.join(self.failed)}")
        return "\n".join(lines)


def default_problem(duration: float = 0.5) -> Problem:
    """Section 4.1's problem (Table 1 plant, Table 2 friction on body 3, ω_d = 10 rad/s,
    Ts = 5 ms), ``duration`` [s] long."""
    from ..core.friction import FrictionLaw, FrictionSchedule
    from ..core.plant import Plant

    law = FrictionLaw(T_C=60.0, T_B=190.0, c_v=0.05, f_T=0.001, phi_c=1e-4)
    return Problem(plant=Plant(), frictions=(FrictionSchedule.constant(3, law),), omega_d=10.0, Ts=0.005,
                   duration=duration, Q=np.diag([1.0] * 8 + [0.0]), R=1e-4)


def _inputs(rng: np.random.Generator, design: Design, steps: int, u_d: float) -> list[tuple]:
    """Plausible (ε, f, u_d) per sample: angles ~1 rad, speeds ~5 rad/s, T_D ~50 N m, f ~20 N m."""
    nx, m = design.disc.A_d.shape[0], design.n_disturbances
    n = (nx - 1) // 2
    scale = np.array([1.0] * n + [5.0] * n + [50.0])
    return [(rng.normal(size=nx) * scale, rng.normal(size=m) * 20.0, u_d) for _ in range(steps)]


def _run(ctrl, design: Design, inputs: list[tuple]) -> list[float]:
    ctrl.reset(design)
    return [check_step_value(ctrl.step(e.copy(), f.copy(), u), "the controller") for e, f, u in inputs]


def _short_tb(err: BaseException) -> str:
    frames = traceback.extract_tb(err.__traceback__)[-1:]
    where = f" (at {frames[0].filename}:{frames[0].lineno})" if frames else ""
    return f"{type(err).__name__}: {err}{where}"


class _Checker:
    def __init__(self, cls: type, params: dict, problem: Problem, seed: int, steps: int):
        self.cls, self.params, self.problem = cls, params, problem
        self.design = design_for(problem)
        u_d = problem.stages().at(0.0).ref.u_d
        rng = np.random.default_rng(seed)
        self.a = _inputs(rng, self.design, steps, u_d)
        self.b = _inputs(rng, self.design, steps, u_d)
        self.big = [(e * 1e3, f * 1e3, u) for e, f, u in self.a[:20]]

    def new(self):
        return self.cls("check", **self.params)

    def construct(self) -> str:
        self.new()
        return ""

    def reset(self) -> str:
        self.new().reset(self.design)
        return ""

    def step_returns_float(self) -> str:
        _run(self.new(), self.design, self.a)
        return f"{len(self.a)} steps"

    def saturation(self) -> str:
        u_max = self.design.u_max
        us = _run(self.new(), self.design, self.big + self.a)
        worst = max(abs(u) for u in us)
        if worst > u_max * (1 + 1e-12):
            raise AssertionError(f"|u| = {worst:g} V > u_max = {u_max:g} V (saturate in step, or "
                                 "subclass drillctl.Controller, whose step saturates)")
        return f"max |u| = {worst:g} V <= {u_max:g} V"

    def info_matches_fields(self) -> str:
        ctrl = self.new()
        ctrl.reset(self.design)
        fields = dict(getattr(ctrl, "info_fields", {}) or {})
        for e, f, u in self.a[:50]:
            ctrl.step(e.copy(), f.copy(), u)
            info = ctrl.info() if callable(getattr(ctrl, "info", None)) else {}
            check_info(info, fields, "info")
        return f"fields {sorted(fields)}"

    def inputs_unchanged(self) -> str:
        ctrl = self.new()
        ctrl.reset(self.design)
        for e, f, u in self.a[:50]:
            e2, f2 = e.copy(), f.copy()
            ctrl.step(e2, f2, u)
            if not (np.array_equal(e2, e) and np.array_equal(f2, f)):
                raise AssertionError("step modified its eps or f argument")
        return ""

    def deterministic(self) -> str:
        u1, u2 = _run(self.new(), self.design, self.a), _run(self.new(), self.design, self.a)
        bad = [k for k, (x, y) in enumerate(zip(u1, u2)) if x != y]
        if bad:
            raise AssertionError(f"two fresh instances differ first at step {bad[0]}: {u1[bad[0]]!r} vs {u2[bad[0]]!r}")
        return "two fresh instances, identical outputs"

    def reset_forgets_state(self) -> str:
        ctrl = self.new()
        _run(ctrl, self.design, self.a)
        again, fresh = _run(ctrl, self.design, self.b), _run(self.new(), self.design, self.b)
        bad = [k for k, (x, y) in enumerate(zip(again, fresh)) if x != y]
        if bad:
            raise AssertionError(f"after reset the outputs differ from a fresh instance's at step {bad[0]}: "
                                 f"{again[bad[0]]!r} vs {fresh[bad[0]]!r} (state kept across reset)")
        return ""

    def time_per_call(self) -> str:
        ctrl = self.new()
        ctrl.reset(self.design)
        ns = []
        for e, f, u in self.a:
            t0 = time.perf_counter_ns()
            ctrl.step(e, f, u)
            ns.append(time.perf_counter_ns() - t0)
        med = float(np.median(ns)) / 1e3
        if med * 1e-6 > self.design.Ts:
            raise AssertionError(f"median {med:.1f} µs per call exceeds Ts = {self.design.Ts * 1e6:g} µs")
        return f"median {med:.1f} µs per call (Ts = {self.design.Ts * 1e6:g} µs)"

    def closed_loop(self) -> str:
        from ..controllers.user import UserController
        from ..run.scenario import run_controller

        tr = run_controller(self.problem, UserController("check", self.cls, self.params))
        if tr.status != "ok":
            raise AssertionError(f"a {self.problem.duration:g} s run ended {tr.status}: "
                                 f"{tr.message.splitlines()[0] if tr.message else ''}")
        return f"{self.problem.duration:g} s of Section 4.1: Jx = {tr.Jx[-1]:.4g}"


def check_controller(target: str | type, params: dict[str, Any] | None = None, *, problem: Problem | None = None,
                     seed: int = 0, steps: int = 200) -> CheckReport:
    """Run every rule of :data:`RULES` on the controller class ``target`` (a class or
    ``package.module:Name``), built as ``Class(name, **params)``; designed on ``problem``
    (default :func:`default_problem`), inputs from ``default_rng(seed)``, ``steps`` samples per rule.
    A rule that fails skips those after it that need it (construct, reset, step_returns_float).
    ValueError when ``target`` cannot be imported."""
    cls = import_class(target) if isinstance(target, str) else target
    name = target if isinstance(target, str) else f"{cls.__module__}:{cls.__qualname__}"
    checker = _Checker(cls, dict(params or {}), problem or default_problem(), seed, steps)
    report = CheckReport(name)
    blocked = False
    for rule in RULES:
        if blocked:
            report.results.append(RuleResult(rule, None, "skipped: an earlier rule failed"))
            continue
        fn: Callable[[], str] = getattr(checker, rule)
        try:
            report.results.append(RuleResult(rule, True, fn()))
        except Exception as err:                     # the user's error is the rule's finding
            report.results.append(RuleResult(rule, False, _short_tb(err)))
            blocked = rule in ("construct", "reset", "step_returns_float")
    return report


def assert_controller(target: str | type, params: dict[str, Any] | None = None, **kw) -> CheckReport:
    """:func:`check_controller`, raising AssertionError (with the report) unless every rule passes."""
    report = check_controller(target, params, **kw)
    if not report.ok:
        raise AssertionError(report.format())
    return report
