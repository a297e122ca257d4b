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


def _characters(line_text: str, units: int, encoding: str) -> int:
    """How many characters of a line the first `units` code units are (at most the line)."""
    wanted = max(0, units)
    if encoding == UTF32 or line_text.isascii():
        return min(wanted, len(line_text))
    count = 0
    for index, char in enumerate(line_text):
        if count >= wanted:
            return index
        count += _char_width(char, encoding)
    return len(line_text)


class EditableText:
    """A document's text as the client edits it, with the starts of its lines found only as
    far as an edit asks (docs/editors.md, "Typing"): an edit at line 10 of a 10 MB buffer
    scans 10 lines, not the buffer, and forgets the line starts from the edit on. The cost of
    an edit is then the copy of the text (a `str`), not a new line index."""

    __slots__ = ("text", "_starts", "_complete")

    def __init__(self, text: str):
        self.text = text
        self._starts = [0]
        self._complete = False

    def _reach(self, line: int) -> None:
        """Find line starts until that of `line` + 1 is known (or the text ends)."""
        starts = self._starts
        if self._complete or len(starts) > line + 1:
            return
        for match in _NEWLINE.finditer(self.text, starts[-1]):
            starts.append(match.end())
            if len(starts) > line + 1:
                return
        self._complete = True

    def offset(self, position: types.Position, encoding: str) -> int:
        """The character offset of a position, as `LineIndex.offset` finds it."""
        line = max(0, position.line)
        self._reach(line)
        starts = self._starts
        if line >= len(starts):
            return len(self.text)
        start = starts[line]
        end = starts[line + 1] if line + 1 < len(starts) else len(self.text)
        while end > start and self.text[end - 1] in "\r\n":
            end -= 1
        return start + _characters(self.text[start:end], position.character, encoding)

    def edit(self, start: int, end: int, new: str) -> None:
        """Replace [start, end) by `new`. The line starts before `start` stay true (a line
        break ends before them); those from `start` on are found again when asked for."""
        self.text = self.text[:start] + new + self.text[max(start, end) :]
        keep = max(1, bisect.bisect_left(self._starts, start))
        del self._starts[keep:]
        self._complete = False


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
        return start + _characters(self.text[start:end], position.character, self.encoding)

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
