"""drillctl: adaptive LQR vs LQG control of stick-slip in a drill string (Wasilewski et al. 2019).

The packages, lowest layer first (each imports only those below it; docs/development.md is
the map):

- :mod:`drillctl.core` — the numerical core: plant (and its state-space model), friction,
  operating point, ZOH model, integrator, the one closed loop (:class:`~drillctl.core.ClosedLoop`,
  driven by :func:`~drillctl.core.simulate`), metrics (numpy/scipy/numba only)
- :mod:`drillctl.controllers` — ``AdaptiveLQR`` (Algorithms 1-2), ``LQG`` (Algorithm 3),
  ``FiniteHorizonLQR``, ``OpenLoop``, the industry baselines ``PISpeed`` and ``TorqueFeedback``,
  and ``Controller``, the base class of your own (``kind: python``)
- :mod:`drillctl.io`, :mod:`drillctl.figures` — traces.h5, summary.csv, provenance; the figures
- :mod:`drillctl.scenario` — scenario files: ``load_scenario(path, overrides)`` → ``Scenario``,
  whose ``to_problem()`` and ``build_controllers()`` give the core objects
- :mod:`drillctl.run`, :mod:`drillctl.studies`, :mod:`drillctl.sweep` — one scenario, single
  studies, sweeps; :mod:`drillctl.paper` — the paper's studies judged, the reports and tables
- :mod:`drillctl.api` (notebooks: controllers as objects, traces as xarray or pandas),
  :mod:`drillctl.gym_env` (Gymnasium), :mod:`drillctl.league` (your controller checked and ranked)
- :mod:`drillctl.cli` — every command and its exit codes

Importing drillctl changes nothing in the importing process.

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
