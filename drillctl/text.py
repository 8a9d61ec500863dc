"""What every layer shares about user text shown on a terminal: :func:`terminal_safe`, which
writes each terminal control character of a text as its Python escape, so that an ESC sequence
or a carriage return in a scenario's description, a file name or a user controller's output is
shown, not executed by the terminal (stdlib only: the relay of a controller's process uses it
as the CLI's streams do)."""
from __future__ import annotations

import re

__all__ = ["terminal_safe"]

#: C0 controls but tab and newline, DEL, C1 controls, and the bidirectional overrides and marks
#: (which reorder what a terminal shows: U+202E makes "gpj.exe" read "exe.jpg")
_UNSAFE = re.compile("[\x00-\x08\x0b-\x1f\x7f-\x9f\u061c\u200e\u200f\u2028\u2029"
                     "\u202a-\u202e\u2066-\u2069]")


def terminal_safe(text: str) -> str:
    r"""``text`` with each terminal control character written as its Python escape (``\x1b``,
    ``\r``, ``\u202e``), as ``repr`` writes it; tabs and newlines are kept. Idempotent: an
    escape is printable ASCII.

    >>> terminal_safe("adaptive\x1b[2J\r")
    'adaptive\\x1b[2J\\r'
    """
    return _UNSAFE.sub(lambda m: m.group().encode("unicode_escape").decode("ascii"), text)
