"""Controllers of your own, checked and ranked.

- :mod:`.checker` — ``drillctl check-controller``: a controller class against the contract
  (resets, shapes, determinism, saturation, speed)
- :mod:`.table` — ``drillctl league``: every controller on every shipped scenario, one table

Nothing is imported here (the table needs pandas, the checker does not).
"""
