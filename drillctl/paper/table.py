"""The reproduction as data: ``scenarios/paper/claims.yaml`` — the studies ``drillctl
reproduce`` runs, the paper's figures with their captions, and every number and claim of the
paper with its criterion and tolerance (what the paper reports in Section 4). Read by :mod:`.report` and
by the tests."""
from __future__ import annotations

import ast
import string
from pathlib import Path
from typing import Any

from pydantic import Field, ValidationError, model_validator

from ..errors import InputError, ScenarioError
from ..scenario import read_yaml
from ..scenario.yamlfile import StrictModel, format_errors

__all__ = ["CLAIMS_FILE", "StudyEntry", "FigureEntry", "ClaimEntry", "Table", "load_table", "claims_file"]

#: where the table lives, relative to the directory reproduce runs in
CLAIMS_FILE = Path("scenarios/paper/claims.yaml")


class Defaults(StrictModel):
    tol: float = Field(1e-4, gt=0, description="relative drift allowed against results/reference/")
    agree: float = Field(0.10, gt=0, description="a paper number agrees within this relative deviation")


class StudyEntry(StrictModel):
    """A study: the shipped scenario or study file (its ``kind`` decides how it runs), and what
    ``--quick`` makes coarser: grid axis name -> its values, or a field of the file -> its value."""

    section: str
    file: str
    quick: dict[str, Any] = {}


class FigureEntry(StrictModel):
    """A figure of the paper: drawn by its study (``file``, inside the study's folder) or by
    the report from the studies' traces (``make``, :mod:`.derived`; ``file`` picks one of the
    files it draws)."""

    fig: str
    studies: list[str] = Field(..., min_length=1)
    caption: str
    file: str | None = None
    make: str | None = None

    @model_validator(mode="after")
    def _one(self):
        if self.file is None and self.make is None:
            raise ValueError("give file or make")
        return self


class Holds(StrictModel):
    """The criterion of a claim: ``yes`` (and ``partly``) over the evidence's numbers."""

    yes: str
    partly: str | None = None


class ClaimEntry(StrictModel):
    """One row of the report (see the file's header)."""

    id: str
    studies: list[str]
    evidence: str
    quantity: str
    paper: str
    params: dict[str, Any] = {}
    paper_values: dict[str, float] = {}
    measured: str = ""
    holds: Holds | None = None
    tol: float | None = Field(None, gt=0)
    note: str = ""

    def names(self) -> list[str]:
        """The evidence numbers this claim shows, compares or judges (what the reference holds)."""
        out = [f for _, f, _, _ in string.Formatter().parse(self.measured) if f]
        out += list(self.paper_values)
        for expr in (self.holds.yes, self.holds.partly) if self.holds else ():
            if expr:
                out += [n.id for n in ast.walk(ast.parse(expr, mode="eval")) if isinstance(n, ast.Name)
                        and n.id not in ("abs", "min", "max")]
        return sorted(set(out))


class Table(StrictModel):
    defaults: Defaults = Defaults()
    studies: dict[str, StudyEntry]
    figures: list[FigureEntry]
    claims: list[ClaimEntry]

    @model_validator(mode="after")
    def _refs(self):
        ids = [c.id for c in self.claims]
        if len(ids) != len(set(ids)):
            raise ValueError(f"claim ids repeat: {sorted({i for i in ids if ids.count(i) > 1})}")
        for where in [*self.figures, *self.claims]:
            for s in where.studies:
                if s not in self.studies:
                    raise ValueError(f"{getattr(where, 'id', None) or 'Fig ' + where.fig}: unknown study {s!r}")
        return self


def claims_file(scenarios: str | Path) -> Path:
    """The claims of a folder of scenarios (``report --scenarios DIR``): ``DIR/paper/claims.yaml``
    when there is one, else :data:`CLAIMS_FILE` (a folder of a few scenarios of one's own, judged
    by the shipped claims)."""
    own = Path(scenarios) / "paper" / "claims.yaml"
    return own if own.is_file() else CLAIMS_FILE


def load_table(path: str | Path = CLAIMS_FILE) -> Table:
    """The validated table; InputError naming the file and key path."""
    from .criteria import check_expr

    try:
        table = Table.model_validate(read_yaml(path))
    except ScenarioError as err:
        raise InputError(str(err)) from None
    except ValidationError as err:
        raise InputError(format_errors(str(path), err, "claims file")) from None
    for c in table.claims:
        for expr in (c.holds.yes, c.holds.partly) if c.holds else ():
            if expr:
                check_expr(expr, f"{path}: claim {c.id!r}")
    return table
