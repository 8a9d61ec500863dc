"""Tables from results, written into README.md by ``drillctl report``:

- :mod:`.choices` — the choices the paper leaves open and how each moves Jx
- :mod:`.markdown` — the rows, their rendering, the README blocks

The paper-versus-measured tables are the claims of ``scenarios/paper/claims.yaml`` judged by
:mod:`drillctl.reproduce` (:mod:`drillctl.reproduce.readme`).
"""
from .choices import CHOICES, CHOICES_BEGIN, CHOICES_END, choice_table
from .markdown import Row, render_markdown, update_block

__all__ = ["Row", "render_markdown", "update_block", "choice_table", "CHOICES", "CHOICES_BEGIN", "CHOICES_END"]
