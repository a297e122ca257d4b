"""How a finding of the declaration rules names the declaration it checks against."""

from __future__ import annotations

import os

from ...facts.declared import CurveDeclaration


def declared_at(declaration: CurveDeclaration, key: str) -> str:
    """The note naming the table that declares `key` (kebab-case): its pattern, file and line,
    the file relative to the current folder when it is inside it (as findings name files)."""
    table = declaration.origin(key)
    where = "the command line"
    if table.file is not None:
        shown = table.file
        relative = os.path.relpath(shown) if os.path.isabs(shown) else shown
        if not relative.startswith(".."):
            shown = relative
        where = f"{shown}:{table.line}" if table.line is not None else shown
    return f'declared by `curves."{table.pattern}"` at {where}'
