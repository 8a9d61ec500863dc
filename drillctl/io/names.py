"""What a controller's name may be, as the result files use it (the name of its group in
traces.h5, of its figures, its summary row) and as ``--set controllers.NAME.key=...`` addresses
it. Standard library only, so that the scenario's schema checks a name without importing h5py."""
from __future__ import annotations

__all__ = ["group_name_problem", "path_name_problem"]


def group_name_problem(name: str) -> str:
    """Why ``name`` cannot name a run's group in traces.h5 ("" when it can). HDF5 refuses an
    empty name and ``.`` (the file's root), reads ``a/b`` as group ``b`` inside group ``a`` and
    ends a name at NUL, so the run would be written under another name or not at all.

    >>> group_name_problem("adaptive"), group_name_problem("a/b")
    ('', "has a '/' (HDF5 reads it as a group inside a group)")
    """
    if name in ("", "."):
        return "is not a name HDF5 takes for a group (empty, or '.')"
    if "/" in name:
        return "has a '/' (HDF5 reads it as a group inside a group)"
    if "\0" in name:
        return "has a NUL character (HDF5 ends the name there)"
    return ""


def path_name_problem(name: str) -> str:
    """Why ``--set controllers.NAME.key=value`` cannot address the entry named ``name`` ("" when it
    can): a path splits at dots, and a key of digits is a list index.

    >>> path_name_problem("lqr_2"), path_name_problem("0"), path_name_problem("a.b")
    ('', 'is all digits (--set controllers.0 means the entry at index 0)', "has a '.' (--set paths split at dots)")
    """
    if name.isascii() and name.isdigit():
        return f"is all digits (--set controllers.{name} means the entry at index {name})"
    if "." in name:
        return "has a '.' (--set paths split at dots)"
    return ""
