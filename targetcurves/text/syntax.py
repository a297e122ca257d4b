"""The syntax tree: what a file says, as written, with the span of every node.

Nodes hold character offsets into their `SourceFile`; `node.span` makes a `Span` on demand.
Comments are kept on the `Document` in source order (the formatter attaches them to nodes).
A table of numbers that the lexer read as one token (`NumberTable`) keeps its text; the
position and spelling of each single number in it are found again only when asked for.
"""

from __future__ import annotations

import re

from ..core.source import SourceFile, Span


class Node:
    # (subclasses set the three slots themselves, without a call to this __init__: a node is
    # made for nearly every token, and the call was a fifth of making one)
    __slots__ = ("source", "start", "end")

    def __init__(self, source: SourceFile, start: int, end: int):
        self.source = source
        self.start = start
        self.end = end

    @property
    def span(self) -> Span:
        return Span(self.source, self.start, self.end)

    @property
    def text(self) -> str:
        """The node's source text, exactly as written."""
        return self.source.text[self.start : self.end]

    def __repr__(self) -> str:
        return f"<{type(self).__name__} {self.text[:40]!r}>"


# ---- values -------------------------------------------------------------------------------


class Number(Node):
    """A numeral: `value` is an int or a float (Lua 5.4 rules); the text is kept as written."""

    __slots__ = ("value",)

    def __init__(self, source, start, end, value: int | float):
        self.source, self.start, self.end = source, start, end
        self.value = value


class String(Node):
    """A double-quoted string; `value` is the text with escapes resolved."""

    __slots__ = ("value",)

    def __init__(self, source, start, end, value: str):
        self.source, self.start, self.end = source, start, end
        self.value = value


class Boolean(Node):
    __slots__ = ("value",)

    def __init__(self, source, start, end, value: bool):
        self.source, self.start, self.end = source, start, end
        self.value = value


class Nil(Node):
    __slots__ = ()
    value = None


class TableNode(Node):
    """A table constructor `{ ... }` with its entries in source order.

    A long run of numbers at its start may have been read as one token: then `head` is that
    NumberTable (`{ 1, 2, ...` up to the first other entry) and `entries_after_head` the rest;
    `entries` still lists every entry (one Positional per number, made when first asked for).
    A table of strings read as one token has their values in `strings` too (else None).
    """

    __slots__ = ("head", "entries_after_head", "_entries", "strings")

    def __init__(
        self,
        source,
        start,
        end,
        entries: list[Entry],
        head: NumberTable | None = None,
        strings: list[str] | None = None,
    ):
        self.source, self.start, self.end = source, start, end
        self.head = head
        self.entries_after_head = entries
        self._entries = entries if head is None else None
        self.strings = strings

    @property
    def entries(self) -> list[Entry]:
        if self._entries is None:
            head, source = self.head, self.source
            assert head is not None  # _entries is None only while the head is unread
            numbers = [
                Positional(source, start, end, Number(source, start, end, value))
                for (start, end), value in zip(head.element_offsets(), head.values, strict=True)
            ]
            self._entries = numbers + self.entries_after_head
        return self._entries


# One numeral of the JSON-compatible form the NUMBER_TABLE terminal accepts.
_NUMERAL = re.compile(r"-?(?:0|[1-9][0-9]*)(?:\.[0-9]+)?(?:[eE][+-]?[0-9]+)?")
#: where a row of a NUMBER_MATRIX token opens: the token holds no other braces
#: (grammar/targetware.lark), so each `{` inside it opens a row and the next `}` closes it
_ROW_OPENS = re.compile(r"\{")


class NumberTable(Node):
    """`{ 1, 2.5, -3 }` (rows = 1) or `{ {0, 1}, {2, 3} }` (rows = 2), read as one token.

    `values` is the list of numbers (or of lists of numbers); spans of single numbers are
    found again from the text by `element_span`, only when something asks.
    """

    __slots__ = ("values", "nested", "_offsets", "_row_starts", "_row_offsets")

    def __init__(self, source, start, end, values: list, nested: bool):
        self.source, self.start, self.end = source, start, end
        self.values = values
        self.nested = nested
        self._offsets: list[list[tuple[int, int]]] | list[tuple[int, int]] | None = None
        self._row_starts: list[int] | None = None
        self._row_offsets: dict[int, list[tuple[int, int]]] | None = None

    def _numeral_offsets(self, start: int, end: int) -> list[tuple[int, int]]:
        # pos/endpos instead of a slice: the spans come out as offsets of the whole text
        return [m.span() for m in _NUMERAL.finditer(self.source.text, start, end)]

    def row_offsets(self) -> list[tuple[int, int]]:
        """[start, end) of each inner `{...}` of a nested table."""
        return [self._row_range(row) for row in range(len(self._opens()))]

    def _opens(self) -> list[int]:
        # only where each row opens, found once: a search for `{` alone is several times faster
        # than matching whole rows, and findings ask for the ends of a few rows only
        if self._row_starts is None:
            text = self.source.text
            self._row_starts = [m.start() for m in _ROW_OPENS.finditer(text, self.start + 1, self.end - 1)]
        return self._row_starts

    def _row_range(self, row: int) -> tuple[int, int]:
        start = self._opens()[row]
        return start, self.source.text.index("}", start) + 1

    def element_offsets(self, row: int | None = None) -> list[tuple[int, int]]:
        """[start, end) of each numeral: of the table, or of one row (0-based) when nested."""
        if row is None:
            if self._offsets is None:
                self._offsets = self._numeral_offsets(self.start, self.end)
            return self._offsets  # type: ignore[return-value]
        # each row scanned once, when first asked for: findings in a big table ask for the
        # same rows again and again (a TC114 finding and its fix, four times)
        if self._row_offsets is None:
            self._row_offsets = {}
        found = self._row_offsets.get(row)
        if found is None:
            start, end = self._row_range(row)
            found = self._row_offsets[row] = self._numeral_offsets(start, end)
        return found

    def element_span(self, index: int, row: int | None = None) -> Span:
        start, end = self.element_offsets(row)[index]
        return Span(self.source, start, end)

    def row_span(self, row: int) -> Span:
        start, end = self._row_range(row)
        return Span(self.source, start, end)

    def element_text(self, index: int, row: int | None = None) -> str:
        start, end = self.element_offsets(row)[index]
        return self.source.text[start:end]


Value = Number | String | Boolean | Nil | TableNode | NumberTable


# ---- keys and entries ---------------------------------------------------------------------


class Key(Node):
    """A key as written: `name`, `"quoted"`, `["bracket"]` or `[12]`; `value` is str or int."""

    __slots__ = ("value", "form")

    def __init__(self, source, start, end, value: str | int, form: str):
        self.source, self.start, self.end = source, start, end
        self.value = value
        #: "name", "string", "bracket-string" or "bracket-number"
        self.form = form


class Keyed(Node):
    """`key = value`."""

    __slots__ = ("key", "value")

    def __init__(self, source, start, end, key: Key, value: Value):
        self.source, self.start, self.end = source, start, end
        self.key = key
        self.value = value


class Positional(Node):
    """A bare value, assigned to the next array index."""

    __slots__ = ("value",)

    def __init__(self, source, start, end, value: Value):
        self.source, self.start, self.end = source, start, end
        self.value = value


class Include(Node):
    """`include "path"`."""

    __slots__ = ("path",)

    def __init__(self, source, start, end, path: String):
        self.source, self.start, self.end = source, start, end
        self.path = path


Entry = Keyed | Positional | Include


class Comment(Node):
    """`-- ...` or `--[[ ... ]]`; `text` (inherited) is the comment as written."""

    __slots__ = ()

    @property
    def is_long(self) -> bool:
        return self.text.startswith("--[") and bool(re.match(r"--\[=*\[", self.text))


class Document(Node):
    """A whole file: its top-level entries, its comments, and non-fatal problems found."""

    __slots__ = ("entries", "comments", "notes")

    def __init__(self, source: SourceFile, entries: list[Entry], comments: list[Comment], notes):
        super().__init__(source, 0, len(source.text))
        self.entries = entries
        self.comments = comments
        #: Diagnostics that do not stop reading the file (a numeral that overflows, say).
        self.notes = notes
