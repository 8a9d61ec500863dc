"""drillctl: adaptive LQR vs LQG control of stick-slip in a drill string (Wasilewski et al. 2019).

The packages, lowest layer first (each imports only those below it):

- :mod:`drillctl.core` — the numerical core: plant, friction, operating point, ZOH model,
  integrator, closed-loop :func:`~drillctl.core.simulate`, metrics (numpy/scipy/numba only)
- :mod:`drillctl.controllers` — ``AdaptiveLQR`` (Algorithms 1-2), ``LQG`` (Algorithm 3),
  ``FiniteHorizonLQR``, ``OpenLoop``, the industry baselines ``PISpeed`` and ``TorqueFeedback``,
  and ``Controller``, the base class of your own (``kind: python``)
- :mod:`drillctl.io`, :mod:`drillctl.figures` — traces.h5, summary.csv and the figures
- :mod:`drillctl.scenario` — scenario files: ``load_scenario(path, overrides)`` → ``Scenario``,
  whose ``to_problem()`` and ``build_controllers()`` give the core objects
- :mod:`drillctl.run.scenario`, :mod:`drillctl.studies`, :mod:`drillctl.sweep`, :mod:`drillctl.paper`,
  :mod:`drillctl.cli` — runs, sweeps, the paper-versus-measured tables, the command line
- :mod:`drillctl.api` (notebooks: traces as xarray, summary as pandas), :mod:`drillctl.league.checker`
  (a controller class against the contract), :mod:`drillctl.league.table` (every controller on every
  scenario)

Units are SI throughout: angles [rad], angular velocities [rad/s], torques [N m], voltage [V],
time [s]; every docstring and every HDF5 dataset states its unit. Example::

    from drillctl.scenario import load_scenario
    from drillctl.core import simulate, summary_metrics

    scn = load_scenario("scenarios/single_friction.yaml", ["duration=2.0"])
    problem = scn.to_problem()
    trace = simulate(problem, scn.build_controllers()[0])     # the adaptive controller
    summary_metrics(trace, problem.plant)["Jx"]               # cost (44) at 2 s

The model and the equations: docs/model.md of the repository; every scenario field:
docs/scenarios.md; the result files: docs/results.md.
"""
__version__ = "0.1.0"
