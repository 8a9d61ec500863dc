"""The paper, reproduced: every study of its Section 4 run, judged against its numbers and
claims and against the expected values of ``results/reference/``, and the tables and reports
made of them (``drillctl reproduce`` writes REPORT.md and REPORT.html; ``drillctl report`` the
README's tables).

- :mod:`.table` — ``scenarios/paper/claims.yaml``: the studies, the figures and their
  captions, the claims with their criteria and tolerances (the data)
- :mod:`.execute` — run each study into its folder, vouch for what a folder holds
- :mod:`.evidence_runs` (Sections 4.1-4.4), :mod:`.evidence_sweeps` (4.2, 4.6),
  :mod:`.evidence_spectrum_refined` (4.5, 4.7) — the numbers each claim reads from the results
- :mod:`.criteria` — the claims' criteria (safe expressions) and measured cells
- :mod:`.claims` — each claim judged; the comparison with the expected values
- :mod:`.derived` — the figures the report draws from several runs (Figs 3, 7-10, 13)
- :mod:`.report` — REPORT.md, REPORT.html
- :mod:`.readme` — the same claims judged on ``make paper``'s and ``make sweeps``' folders: the
  README's tables (``drillctl report``)
- :mod:`.markdown` — the tables' rows, their rendering, the README blocks they are written into
- :mod:`.choices` — the choices the paper leaves open and how each moves Jx
  (``drillctl report --choices``)
- :mod:`.pipeline` — :func:`~.pipeline.reproduce`, all of it in order

The command lines are in :mod:`drillctl.cli`. Nothing is imported here, so that registering the
commands costs ``drillctl --help`` nothing.
"""
