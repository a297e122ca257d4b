"""Offsets into a document's text and LSP positions, in the encoding the client negotiated.

The library counts positions in characters (code points) from the start of the text, with lines
ending at LF, CRLF or CR (docs/architecture.md); LSP counts lines the same way and columns in
UTF-16 code units by default, or UTF-8 / UTF-32 when the client asks (`general.positionEncodings`).
A `LineIndex` converts between the two for one version of one document.
"""

from __future__ import annotations

import bisect
import re

from lsprotocol import types

_NEWLINE = re.compile(r"\r\n|\r|\n")

UTF8, UTF16, UTF32 = (
    types.PositionEncodingKind.Utf8.value,
    types.PositionEncodingKind.Utf16.value,
    types.PositionEncodingKind.Utf32.value,
)


def encoding_name(encoding: object) -> str:
    """ "utf-8", "utf-16" or "utf-32" (an lsprotocol enum member or its value)."""
    return str(getattr(encoding, "value", encoding))


def _units(text: str, encoding: str) -> int:
    """How many code units `text` is in the encoding."""
    if encoding == UTF32 or text.isascii():
        return len(text)
    if encoding == UTF8:
        return len(text.encode("utf-8", "surrogatepass"))
    return len(text.encode("utf-16-le", "surrogatepass")) // 2


def _char_width(char: str, encoding: str) -> int:
    code = ord(char)
    if encoding == UTF32:
        return 1
    if encoding == UTF8:
        return 1 if code < 0x80 else 2 if code < 0x800 else 3 if code < 0x10000 else 4
    return 2 if code >= 0x10000 else 1


class LineIndex:
    """Line starts of a text, and conversions between character offsets and LSP positions."""

    __slots__ = ("text", "encoding", "line_starts")

    def __init__(self, text: str, encoding: str = UTF16):
        self.text = text
        self.encoding = encoding_name(encoding)
        self.line_starts = [0] + [m.end() for m in _NEWLINE.finditer(text)]

    def line_end(self, line: int) -> int:
        """Offset of the end of a 0-based line's content (before its line break)."""
        if line + 1 < len(self.line_starts):
            end = self.line_starts[line + 1]
            while end > self.line_starts[line] and self.text[end - 1] in "\r\n":
                end -= 1
            return end
        return len(self.text)

    def position(self, offset: int) -> types.Position:
        offset = max(0, min(offset, len(self.text)))
        line = bisect.bisect_right(self.line_starts, offset) - 1
        start = self.line_starts[line]
        return types.Position(line=line, character=_units(self.text[start:offset], self.encoding))

    def range(self, start: int, end: int) -> types.Range:
        return types.Range(start=self.position(start), end=self.position(max(start, end)))

    def offset(self, position: types.Position) -> int:
        """The character offset of a position; a position past the end of its line is the end
        of the line, a line past the end of the text is the end of the text."""
        if position.line >= len(self.line_starts):
            return len(self.text)
        start = self.line_starts[max(0, position.line)]
        end = self.line_end(max(0, position.line))
        wanted = max(0, position.character)
        line_text = self.text[start:end]
        if self.encoding == UTF32 or line_text.isascii():
            return start + min(wanted, len(line_text))
        units = 0
        for index, char in enumerate(line_text):
            if units >= wanted:
                return start + index
            units += _char_width(char, self.encoding)
        return end

    def line_of(self, offset: int) -> int:
        """The 0-based line of an offset."""
        return bisect.bisect_right(self.line_starts, max(0, offset)) - 1

    def line_text(self, line: int) -> str:
        return self.text[self.line_starts[line] : self.line_end(line)]

    @property
    def line_count(self) -> int:
        return len(self.line_starts)

    def end(self) -> types.Position:
        return self.position(len(self.text))


def offset_of_line_column(index: LineIndex, line: int, column: int) -> int:
    """The offset of a 1-based line and character column (as `Finding` carries them)."""
    if line - 1 >= index.line_count:
        return len(index.text)
    start = index.line_starts[max(0, line - 1)]
    return min(start + max(0, column - 1), index.line_end(max(0, line - 1)))
