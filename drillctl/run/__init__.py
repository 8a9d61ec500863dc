"""Running one scenario, and what every command that runs simulations shares.

- :mod:`.scenario` — :func:`~.scenario.run_controller` (the one way a controller is run: a
  failure is recorded, never a crash), :func:`~.scenario.run_scenario` (every controller of a
  scenario into a complete-or-absent folder), the kernels' warm-up
- :mod:`.interrupts` — Ctrl-C that is never mistaken for a result (standard library only)
- :mod:`.progress` — the progress bar of run and sweep (tqdm, imported only when shown)

Nothing is imported here: the command line imports :mod:`.interrupts` before numpy.
"""
