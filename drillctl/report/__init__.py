"""The paper-versus-measured tables, regenerated into README.md by ``drillctl report``:

- :mod:`.paper` — Sections 4.1-4.4 from the traces of ``drillctl run``
- :mod:`.claims` — the claims of Sections 4.2 and 4.6 from the sweeps' summaries
- :mod:`.choices` — the choices the paper leaves open and how each moves Jx
- :mod:`.markdown` — the rows, their rendering, the README blocks
"""
from .choices import CHOICES, CHOICES_BEGIN, CHOICES_END, choice_table
from .claims import SWEEP_BEGIN, SWEEP_END, SWEEPS, load_sweeps, missing_sweeps, sweep_rows
from .markdown import Row, render_markdown, update_block
from .paper import BEGIN, END, SCENARIOS, load_runs, paper_rows, update_readme

__all__ = ["SCENARIOS", "SWEEPS", "Row", "paper_rows", "load_runs", "sweep_rows", "missing_sweeps",
           "load_sweeps", "render_markdown", "update_readme", "update_block", "choice_table", "CHOICES",
           "BEGIN", "END", "SWEEP_BEGIN", "SWEEP_END", "CHOICES_BEGIN", "CHOICES_END"]
