"""Source text and positions: decoding files, and turning offsets into line and column.

Positions are stored as character offsets and turned into (line, column) only when a message or
a span needs them: most numbers of a file are never reported, so their positions cost nothing.
Lines end at LF, CRLF or CR; columns count characters (code points) from 1, as ruff does.
"""

from __future__ import annotations

import bisect
import re
from pathlib import Path

from .records import FrozenRecord
from .records import set_field as _set

_NEWLINE = re.compile(r"\r\n|\r|\n")
_LF = re.compile(r"\n")

#: How much of a source line a rendered diagnostic shows at most (a 100 MB line is not printed).
MAX_SHOWN_LINE = 160


class SourceFile:
    """The text of one file (or string) with its path, and the map from offsets to lines."""

    __slots__ = ("path", "text", "has_bom", "_line_starts")

    def __init__(self, text: str, path: str | Path | None = None, *, has_bom: bool = False):
        self.path = str(path) if path is not None else "<string>"
        self.text = text
        self.has_bom = has_bom
        self._line_starts: list[int] | None = None

    @property
    def line_starts(self) -> list[int]:
        if self._line_starts is None:
            # Without a CR every line ends at an LF, and looking for LF alone is many times faster
            # than the three-way alternative over long lines (lint finds them for each file it
            # reports on: for the findings' positions, and again for the full view's lines).
            ends = _LF if "\r" not in self.text else _NEWLINE
            self._line_starts = [0] + [m.end() for m in ends.finditer(self.text)]
        return self._line_starts

    def line_col(self, offset: int) -> tuple[int, int]:
        """1-based line and column of a character offset."""
        starts = self.line_starts
        index = bisect.bisect_right(starts, offset) - 1
        return index + 1, offset - starts[index] + 1

    def offset(self, line: int, column: int) -> int:
        """The character offset of a 1-based line and column."""
        return self.line_starts[line - 1] + column - 1

    def line_text(self, line: int) -> str:
        """The text of a 1-based line, without its line ending."""
        starts = self.line_starts
        start = starts[line - 1]
        end = starts[line] if line < len(starts) else len(self.text)
        return self.text[start:end].rstrip("\r\n")

    def span(self, start: int, end: int) -> Span:
        return Span(self, start, end)

    def __repr__(self) -> str:
        return f"SourceFile({self.path!r}, {len(self.text)} chars)"


class Span(FrozenRecord):
    """A range of a source file: [start, end) in characters, with lines and columns on demand."""

    __slots__ = ("source", "start", "end")
    source: SourceFile
    start: int
    end: int

    def __init__(self, source: SourceFile, start: int, end: int) -> None:
        _set(self, "source", source)
        _set(self, "start", start)
        _set(self, "end", end)

    @property
    def path(self) -> str:
        return self.source.path

    @property
    def line(self) -> int:
        return self.source.line_col(self.start)[0]

    @property
    def column(self) -> int:
        return self.source.line_col(self.start)[1]

    @property
    def end_line(self) -> int:
        return self.source.line_col(self.end)[0]

    @property
    def end_column(self) -> int:
        return self.source.line_col(self.end)[1]

    @property
    def text(self) -> str:
        return self.source.text[self.start : self.end]

    def to(self, other: Span) -> Span:
        """The span from the start of this one to the end of `other` (same file)."""
        return Span(self.source, self.start, other.end)

    def __repr__(self) -> str:
        return f"<Span {self.path}:{self.line}:{self.column}-{self.end_line}:{self.end_column}>"


class DecodeError(Exception):
    """Bytes that are not a text file; carries the offset of the offending byte."""

    def __init__(self, message: str, byte_offset: int, line: int, column: int):
        super().__init__(message)
        self.message = message
        self.byte_offset = byte_offset
        self.line = line
        self.column = column


def decode(data: bytes) -> tuple[str, bool]:
    """Decode a file's bytes as UTF-8 (optional BOM). Returns (text, had_bom).

    Raises DecodeError naming the byte offset, line and column of invalid UTF-8 or of a NUL
    byte (a NUL byte is what makes a file binary for git and ruff alike).
    """
    has_bom = data.startswith(b"\xef\xbb\xbf")
    body = data[3:] if has_bom else data
    base = 3 if has_bom else 0
    nul = body.find(b"\x00")
    try:
        text = body.decode("utf-8")
    except UnicodeDecodeError as error:
        if 0 <= nul < error.start:
            raise _nul_error(body, nul, base) from None
        line, column = _byte_line_col(body, error.start)
        raise DecodeError(
            f"invalid UTF-8 (byte 0x{body[error.start]:02x} at byte offset {error.start + base}): "
            "files are read as UTF-8",
            error.start + base,
            line,
            column,
        ) from None
    if nul >= 0:
        raise _nul_error(body, nul, base)
    return text, has_bom


def decode_replacing(data: bytes) -> str:
    """The text of bytes that are not all UTF-8, for showing a line: bad bytes become U+FFFD."""
    body = data[3:] if data.startswith(b"\xef\xbb\xbf") else data
    return body.decode("utf-8", errors="replace")


def _nul_error(body: bytes, nul: int, base: int) -> DecodeError:
    line, column = _byte_line_col(body, nul)
    return DecodeError(
        f"a NUL byte at byte offset {nul + base}: this looks like a binary file, not text",
        nul + base,
        line,
        column,
    )


def _byte_line_col(data: bytes, byte_offset: int) -> tuple[int, int]:
    before = data[:byte_offset]
    line_start = max(before.rfind(b"\n"), before.rfind(b"\r")) + 1
    line = before.count(b"\n") + before.count(b"\r") - before.count(b"\r\n") + 1
    column = len(before[line_start:].decode("utf-8", errors="replace")) + 1
    return line, column
