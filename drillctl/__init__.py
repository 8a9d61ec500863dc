"""drillctl: adaptive LQR vs LQG control of stick-slip in a drill string (Wasilewski et al. 2019).

The packages, lowest layer first (each imports only those below it; docs/development.md is
the map):

- the numerical core (numpy/scipy/numba only), in five domain packages, lowest first:
  :mod:`drillctl.plant` (the chain and its motor, friction and stages, the integrators, the
  refined chain, the distributed string, the bit–rock law), :mod:`drillctl.sensing` (sensors,
  telemetry, readout), :mod:`drillctl.control` (the controller contract, LQR/AR/Kalman design),
  :mod:`drillctl.sim` (the problem, the one closed loop :class:`~drillctl.sim.ClosedLoop`, driven
  by :func:`~drillctl.sim.simulate`, and its compiled twin), :mod:`drillctl.analysis` (metrics,
  interval statistics); ``drillctl.core`` re-exports their old names for one release, deprecated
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
    from drillctl.analysis import summary_metrics
    from drillctl.sim import simulate

    scn = load_scenario("scenarios/single_friction.yaml", ["duration=2.0"])
    problem = scn.to_problem()
    trace = simulate(problem, scn.build_controllers()[0])     # the adaptive controller
    summary_metrics(trace, problem.plant)["Jx"]               # cost (44) at 2 s

The model and the equations: docs/model.md of the repository; every scenario field:
docs/scenarios.md; the result files: docs/results.md.
"""
__version__ = "0.1.0"
