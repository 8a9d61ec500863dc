"""Check a controller class against the contract, in the spirit of Gymnasium's env checker.

``drillctl check-controller package.module:Name`` and :func:`check_controller` (for tests) run
every rule of :mod:`drillctl.control.contract` on the class: it builds as ``Class(name, **params)``,
``reset(design)`` works, ``step`` returns one finite float [V] within ±u_max, ``info()`` matches
``info_fields``, the inputs are not modified, two fresh instances given the same inputs give the
same outputs, ``reset`` forgets everything before it, a call takes less than one sampling period,
and a short closed-loop run ends ``ok``. Inputs are drawn from ``numpy.random.default_rng(seed)``.
Every instance runs in a process of its own (:mod:`drillctl.controllers.isolated`): an exit, a
hang past ``step_timeout`` or a crash of the class's code is the finding of the rule it happened
in, never the end of the check.
"""
from __future__ import annotations

import traceback
from dataclasses import dataclass, field
from typing import Any, Callable

import numpy as np

from ..control.contract import Design
from ..controllers.isolated import RUN_TIMEOUT, STEP_TIMEOUT, IsolatedController, RemoteInstance, class_path
from ..controllers.user import check_info, check_params, check_step_value, import_class
from ..sim.simulate import Problem, design_for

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
    from ..plant.chain import Plant
    from ..plant.friction import FrictionLaw, FrictionSchedule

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
    if getattr(err, "short", None):             # raised in the instance's process: said there
        return err.short
    frames = traceback.extract_tb(err.__traceback__)[-1:]
    where = f" (at {frames[0].filename}:{frames[0].lineno})" if frames else ""
    return f"{type(err).__name__}: {err}{where}"


class _Checker:
    def __init__(self, cls: type, params: dict, problem: Problem, seed: int, steps: int, target: str,
                 limits: dict[str, float]):
        self.cls, self.params, self.problem, self.target, self.limits = cls, params, problem, target, limits
        self.live: list[RemoteInstance] = []
        self.design = design_for(problem)
        u_d = problem.stages().at(0.0).ref.u_d
        rng = np.random.default_rng(seed)
        self.a = _inputs(rng, self.design, steps, u_d)
        self.b = _inputs(rng, self.design, steps, u_d)
        self.big = [(e * 1e3, f * 1e3, u) for e, f, u in self.a[:20]]

    def new(self) -> RemoteInstance:
        """A fresh instance, in a process of its own (ended by :meth:`close` after the rule)."""
        inst = RemoteInstance(self.cls, "check", self.params, target=self.target, label=self.target, **self.limits)
        self.live.append(inst)
        return inst

    def close(self) -> None:
        while self.live:
            self.live.pop().close()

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
            if ctrl.changed_inputs or not (np.array_equal(e2, e) and np.array_equal(f2, f)):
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
            ctrl.step(e, f, u)
            ns.append(ctrl.last_ns)             # the call in its process, without the pipe
        med = float(np.median(ns)) / 1e3
        if med * 1e-6 > self.design.Ts:
            raise AssertionError(f"median {med:.1f} µs per call exceeds Ts = {self.design.Ts * 1e6:g} µs")
        return f"median {med:.1f} µs per call (Ts = {self.design.Ts * 1e6:g} µs)"

    def closed_loop(self) -> str:
        from ..run.scenario import run_controller

        tr = run_controller(self.problem, IsolatedController("check", self.cls, self.params, target=self.target,
                                                             **self.limits))
        if tr.status != "ok":
            raise AssertionError(f"a {self.problem.duration:g} s run ended {tr.status}: "
                                 f"{tr.message.splitlines()[0] if tr.message else ''}")
        return f"{self.problem.duration:g} s of Section 4.1: Jx = {tr.Jx[-1]:.4g}"


def check_controller(target: str | type, params: dict[str, Any] | None = None, *, problem: Problem | None = None,
                     seed: int = 0, steps: int = 200, step_timeout: float = STEP_TIMEOUT,
                     run_timeout: float = RUN_TIMEOUT) -> CheckReport:
    """Run every rule of :data:`RULES` on the controller class ``target`` (a class or
    ``package.module:Name``), built as ``Class(name, **params)``; designed on ``problem``
    (default :func:`default_problem`), inputs from ``default_rng(seed)``, ``steps`` samples per rule.
    Each instance runs in a process of its own, each call within ``step_timeout`` [s] and all
    calls of one instance within ``run_timeout`` [s]; an exit or a time limit fails the rule.
    A rule that fails skips those after it that need it (construct, reset, step_returns_float).
    ValueError when ``target`` cannot be imported, its signature does not take ``params`` or a
    limit is not > 0."""
    for key, v in (("step_timeout", step_timeout), ("run_timeout", run_timeout)):
        if not v > 0:
            raise ValueError(f"{key} must be > 0 s, not {v!r}")
    cls = import_class(target) if isinstance(target, str) else target
    name = target if isinstance(target, str) else class_path(cls)
    check_params(cls, dict(params or {}))       # a misspelt parameter: bad input, as for run (not a failed rule)
    checker = _Checker(cls, dict(params or {}), problem or default_problem(), seed, steps, name,
                       {"step_timeout": step_timeout, "run_timeout": run_timeout})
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
        finally:
            checker.close()
    return report


def assert_controller(target: str | type, params: dict[str, Any] | None = None, **kw) -> CheckReport:
    """:func:`check_controller`, raising AssertionError (with the report) unless every rule passes."""
    report = check_controller(target, params, **kw)
    if not report.ok:
        raise AssertionError(report.format())
    return report
