"""Curves in documents: which tables are curves, and their dotted paths.

A table that has `input` or `output` is a curve (docs/curves.md#curves-in-files), at any depth
of a document; it is named by its dotted path from the top (`curve_0`,
`model.parts.3.rotation`), spelt by targetcurves.data.places (`format_path`, `parse_path`:
re-exported here); the file itself, when it is a curve, has the empty path "". Pure Python.
"""

from __future__ import annotations

from ..data.model import Key, Table
from ..data.places import format_path, parse_path


def is_curve_table(table: Table) -> bool:
    return "input" in table or "output" in table


def find_curve_tables(table: Table) -> list[tuple[str, Table]]:
    """Every curve of a document, in document order, with its dotted path. A curve's own
    sub-tables are its parts, not further curves: the search does not descend into curves."""
    found: list[tuple[str, Table]] = []
    # Depth-first without recursion: documents nest up to 256 levels (more across includes).
    stack: list[tuple[tuple[Key, ...], Table]] = [((), table)]
    while stack:
        keys, current = stack.pop()
        if is_curve_table(current):
            found.append((format_path(keys), current))
            continue
        children = [(keys + (key,), value) for key, value in current.items() if type(value) is Table]
        stack.extend(reversed(children))
    return found


__all__ = ["find_curve_tables", "format_path", "is_curve_table", "parse_path"]
