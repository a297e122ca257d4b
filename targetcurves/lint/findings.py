"""A finding as the linter keeps it: a Diagnostic reduced to plain data.

Findings travel from worker processes and live in the cache, so they carry positions already
worked out (line and column from 1, character offsets) and no source text; the full view
reads the file again to show the line.
"""

from __future__ import annotations

import os
from typing import Any

from ..core.diagnostics import Diagnostic
from ..core.records import FrozenRecord, Record
from ..core.records import set_field as _set
from ..core.source import SourceFile

NO_OFFSET = -1


class EditRecord(FrozenRecord):
    """An edit of a fix: character offsets; line and column (0: not worked out) are found
    from the file's text only by the outputs that show them (json, sarif)."""

    __slots__ = ("path", "start", "end", "content", "line", "column", "end_line", "end_column")
    path: str
    start: int
    end: int
    content: str
    line: int
    column: int
    end_line: int
    end_column: int

    def __init__(
        self,
        path: str,
        start: int,
        end: int,
        content: str,
        line: int = 0,
        column: int = 0,
        end_line: int = 0,
        end_column: int = 0,
    ) -> None:
        _set(self, "path", path)
        _set(self, "start", start)
        _set(self, "end", end)
        _set(self, "content", content)
        _set(self, "line", line)
        _set(self, "column", column)
        _set(self, "end_line", end_line)
        _set(self, "end_column", end_column)


class FixRecord(FrozenRecord):
    __slots__ = ("message", "applicability", "edits")
    message: str
    applicability: str
    edits: tuple[EditRecord, ...]

    def __init__(self, message: str, applicability: str, edits: tuple[EditRecord, ...]) -> None:
        _set(self, "message", message)
        _set(self, "applicability", applicability)
        _set(self, "edits", edits)

    def applies(self, unsafe: bool) -> bool:
        return self.applicability == "safe" or (unsafe and self.applicability == "unsafe")


#: the records of fixes without edits, by title and applicability: every finding of a rule
#: shares its few (a legacy repository's run of the full view has 90,000 such findings)
_TITLED: dict[tuple[str, str], FixRecord] = {}


def _titled(message: str, applicability: str) -> FixRecord:
    key = (message, applicability)
    found = _TITLED.get(key)
    if found is None:
        found = FixRecord(message, applicability, ())
        if len(_TITLED) < 4096:  # titles with fields in them are many: keep a bounded few
            _TITLED[key] = found
    return found


class Finding(Record):
    __slots__ = (
        "code",
        "name",
        "severity",
        "message",
        "path",
        "start",
        "end",
        "line",
        "column",
        "end_line",
        "end_column",
        "notes",
        "fix",
    )
    code: str
    name: str
    severity: str
    message: str
    path: str
    start: int
    end: int
    line: int
    column: int
    end_line: int
    end_column: int
    notes: tuple[str, ...]
    fix: FixRecord | None

    def __init__(
        self,
        code: str,
        name: str,
        severity: str,
        message: str,
        path: str,
        start: int,
        end: int,
        line: int,
        column: int,
        end_line: int,
        end_column: int,
        notes: tuple[str, ...] = (),
        fix: FixRecord | None = None,
    ) -> None:
        self.code = code
        self.name = name
        self.severity = severity
        self.message = message
        self.path = path
        self.start = start
        self.end = end
        self.line = line
        self.column = column
        self.end_line = end_line
        self.end_column = end_column
        self.notes = notes
        self.fix = fix

    @classmethod
    def from_diagnostic(cls, diagnostic: Diagnostic, name: str, severity: str) -> Finding:
        span = diagnostic.span
        fix = None
        made = diagnostic.fix
        if made is not None and made.edits:
            edits = tuple([EditRecord(e.path, e.start, e.end, e.text) for e in made.edits])
            fix = FixRecord(made.message, made.applicability, edits)
        elif made is not None:  # built without its edits (the full view): one record a title
            fix = _titled(made.message, made.applicability)
        if span is not None:
            # one bisection per end, not one per property as Span's line/column would
            line, column = span.source.line_col(span.start)
            end_line, end_column = span.source.line_col(span.end) if span.end != span.start else (line, column)
            start, end, path = span.start, span.end, span.source.path
        else:
            line, column = diagnostic.line, diagnostic.column
            end_line, end_column = line, column
            start = end = NO_OFFSET
            path = diagnostic.filename
        return cls(
            diagnostic.code,
            name,
            severity,
            diagnostic.message,
            path,
            start,
            end,
            line,
            column,
            end_line,
            end_column,
            tuple(diagnostic.notes),
            fix,
        )

    @classmethod
    def for_path(cls, code: str, name: str, path: str, message: str, severity: str = "error") -> Finding:
        return cls(code, name, severity, message, path, NO_OFFSET, NO_OFFSET, 1, 1, 1, 1)

    def to_diagnostic(self, source: SourceFile | None = None) -> Diagnostic:
        """Back to a Diagnostic; with the file's source (same text as linted), with its span."""
        span = None
        if source is not None and 0 <= self.start <= self.end <= len(source.text):
            span = source.span(self.start, self.end)
        return Diagnostic(
            self.code,
            self.message,
            span,
            severity=self.severity,
            notes=self.notes,
            path=self.path,
            position=(self.line, self.column),
            name=self.name,
        )

    # ---- plain data, for the cache and for worker processes -----------------------------

    def to_record(self) -> list:
        fix = None
        if self.fix is not None:
            fix = [
                self.fix.message,
                self.fix.applicability,
                [[e.path, e.start, e.end, e.content] for e in self.fix.edits],
            ]
        return [
            self.code,
            self.name,
            self.severity,
            self.message,
            self.path,
            self.start,
            self.end,
            self.line,
            self.column,
            self.end_line,
            self.end_column,
            list(self.notes),
            fix,
        ]

    @classmethod
    def from_record(cls, record: list) -> Finding:
        *head, notes, fix = record
        fix_record = None
        if fix is not None:
            message, applicability, edits = fix
            fix_record = FixRecord(message, applicability, tuple(EditRecord(*e) for e in edits))
        fields: tuple[Any, ...] = (*head, tuple(notes), fix_record)
        return cls(*fields)

    # ---- order and identity -----------------------------------------------------------------

    def sort_key(self) -> tuple:
        return (self.path, self.line, self.column, self.code, self.message)

    def identity(self, absolute: str | None = None) -> tuple:
        """Two findings with the same identity are one (a file included by several files).
        `absolute`: the finding's path made absolute, when the caller knows it."""
        where = absolute if absolute is not None else os.path.normpath(os.path.abspath(self.path))
        return (self.code, where, self.start, self.end, self.message)
