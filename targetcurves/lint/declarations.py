"""TC903 `unused-declaration`: the curve declarations (docs/schema.md) that match no curve of a
run over their configuration's whole folder.

A run covers a configuration when one of the folders it was given is that configuration's
folder or above it: then every file the configuration governs that the run could find was
linted, and a declaration none of their curves matches is a typo or a leftover. A table is
used when any configuration holding it (a file extended by several projects) has a curve it
matches; it is reported once, at its line in the file that writes it.
"""

from __future__ import annotations

import os
from collections.abc import Iterable

from ..core.reading import read_text
from ..core.source import DecodeError, SourceFile
from ..facts.declared import CurveDeclaration
from ..settings.globs import curve_glob
from . import registry
from .config import Settings
from .findings import NO_OFFSET, Finding
from .results import FileResult


def _covers(folders: list[str], base: str) -> bool:
    return any(base == folder or base.startswith(folder.rstrip(os.sep) + os.sep) for folder in folders)


def _shown(path: str) -> str:
    relative = os.path.relpath(path)
    return path if relative.startswith("..") else relative


def unused_declarations(
    paths: Iterable[str], files: list[tuple[str, Settings]], results: list[FileResult]
) -> list[Finding]:
    """The TC903 findings of a run over `paths` (as given), whose files and their settings are
    `files` and whose results are `results` (in the same order)."""
    folders = [os.path.abspath(p) for p in paths if os.path.isdir(p)]
    if not folders:
        return []
    curves: dict[int, set[str]] = {}  # id(settings) -> the curve paths of its files
    governing: dict[int, Settings] = {}
    for (_, settings), result in zip(files, results, strict=True):
        if settings.curves and registry.UNUSED_DECLARATION in settings.enabled:
            governing[id(settings)] = settings
            curves.setdefault(id(settings), set()).update(result.curve_paths)
    # a table -> (is it used anywhere, every curve path it could have matched)
    seen: dict[tuple, tuple[CurveDeclaration, bool, set[str], Settings]] = {}
    for key, settings in governing.items():
        if not _covers(folders, str(settings.base)):
            continue
        paths_here = curves[key]
        for table in settings.curves:
            identity = (table.file, table.line, table.pattern)
            pattern = curve_glob(table.pattern)
            used = any(pattern.matches(path) for path in paths_here)
            _, was_used, known, _ = seen.get(identity, (table, False, set(), settings))
            seen[identity] = (table, was_used or used, known | paths_here, settings)
    found = []
    for table, used, known, settings in seen.values():
        if used:
            continue
        import difflib  # only for an unused declaration (start-up time: docs/lint.md#start-up-time)

        close = difflib.get_close_matches(table.pattern, sorted(known), n=1, cutoff=0.6)
        hint = f"; the closest curve is `{close[0]}`" if close else ""
        count = len(known)
        message = (
            f'the declaration `curves."{table.pattern}"` matches none of the {count} '
            f"curve{'s' if count != 1 else ''} linted{hint}"
        )
        severity = settings.severity.get(registry.UNUSED_DECLARATION, "warning")
        where = _shown(table.file) if table.file is not None else "-"
        found.append(
            Finding(registry.UNUSED_DECLARATION, "unused-declaration", severity, message, where, *_place(table))
        )
    return found


def _place(table: CurveDeclaration) -> tuple[int, int, int, int, int, int]:
    """(start, end, line, column, end line, end column) of the table's line in its file, its
    text without the blanks around it (the full output shows it), or its line alone."""
    line = table.line or 1
    if table.file is None or table.line is None:
        return NO_OFFSET, NO_OFFSET, line, 1, line, 1
    try:
        source = SourceFile(read_text(table.file), table.file)
    except (OSError, DecodeError):  # changed since it was read: the line is all there is
        return NO_OFFSET, NO_OFFSET, line, 1, line, 1
    if line > len(source.line_starts):
        return NO_OFFSET, NO_OFFSET, line, 1, line, 1
    text = source.line_text(line)
    column = len(text) - len(text.lstrip()) + 1
    width = len(text.strip())
    start = source.offset(line, column)
    return start, start + width, line, column, line, column + width
