"""``drillctl reproduce``: every study of the paper's Section 4, run into
``results/reproduction/<study>/``, judged against the paper's numbers and claims and against
the expected values of ``results/reference/``, reported in REPORT.md and REPORT.html.

- :mod:`.table` — ``scenarios/paper/claims.yaml``: the studies, the figures and their
  captions, the claims with their criteria and tolerances (the data)
- :mod:`.execute` — run each study into its folder, vouch for what a folder holds
- :mod:`.evidence`, :mod:`.evidence_sweeps` — the numbers each claim reads from the results
- :mod:`.criteria` — the claims' criteria (safe expressions) and measured cells
- :mod:`.claims` — each claim judged; the comparison with the expected values
- :mod:`.derived` — the figures the report draws from several runs (Figs 3, 7-10, 13)
- :mod:`.report` — REPORT.md, REPORT.html
- :mod:`.readme` — the same claims judged on ``make paper``'s and ``make sweeps``' folders: the
  README's tables (``drillctl report``)
- :mod:`.pipeline` — :func:`~.pipeline.reproduce`, all of it in order
- :mod:`.command` — the ``drillctl reproduce`` command line

Nothing is imported here, so that registering the command costs ``drillctl --help`` nothing.
"""
