"""A finding as the linter keeps it: a Diagnostic reduced to plain data.

Findings travel from worker processes and live in the cache, so they carry positions already
worked out (line and column from 1, character offsets) and no source text; the full view
reads the file again to show the line.
"""

from __future__ import annotations

import os
from dataclasses import dataclass
from typing import Any

from ..diagnostics import Diagnostic
from ..source import SourceFile

NO_OFFSET = -1


@dataclass(frozen=True, slots=True)
class EditRecord:
    path: str
    start: int
    end: int
    content: str
    line: int
    column: int
    end_line: int
    end_column: int


@dataclass(frozen=True, slots=True)
class FixRecord:
    message: str
    applicability: str
    edits: tuple[EditRecord, ...]

    def applies(self, unsafe: bool) -> bool:
        return self.applicability == "safe" or (unsafe and self.applicability == "unsafe")


@dataclass(slots=True)
class Finding:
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
    notes: tuple[str, ...] = ()
    fix: FixRecord | None = None

    @classmethod
    def from_diagnostic(cls, diagnostic: Diagnostic, name: str, severity: str, sources=None) -> Finding:
        """`sources`: real path -> SourceFile, to place the edits of a fix."""
        span = diagnostic.span
        fix = None
        if diagnostic.fix is not None:
            edits = []
            for edit in diagnostic.fix.edits:
                source = span.source if span is not None and _same(edit.path, span.path) else None
                if source is None and sources is not None:
                    source = sources.get(os.path.realpath(edit.path))
                line, column = source.line_col(edit.start) if source else (0, 0)
                end_line, end_column = source.line_col(edit.end) if source else (0, 0)
                edits.append(EditRecord(edit.path, edit.start, edit.end, edit.text, line, column, end_line, end_column))
            fix = FixRecord(diagnostic.fix.message, diagnostic.fix.applicability, tuple(edits))
        return cls(
            diagnostic.code,
            name,
            severity,
            diagnostic.message,
            diagnostic.filename,
            span.start if span is not None else NO_OFFSET,
            span.end if span is not None else NO_OFFSET,
            diagnostic.line,
            diagnostic.column,
            diagnostic.end_line,
            diagnostic.end_column,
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
            fix = [self.fix.message, self.fix.applicability, [
                [e.path, e.start, e.end, e.content, e.line, e.column, e.end_line, e.end_column] for e in self.fix.edits
            ]]
        return [self.code, self.name, self.severity, self.message, self.path, self.start, self.end,
                self.line, self.column, self.end_line, self.end_column, list(self.notes), fix]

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

    def identity(self) -> tuple:
        """Two findings with the same identity are one (a file included by several files)."""
        return (self.code, os.path.normpath(os.path.abspath(self.path)), self.start, self.end, self.message)


def _same(a: str, b: str) -> bool:
    return a == b or os.path.realpath(a) == os.path.realpath(b)
