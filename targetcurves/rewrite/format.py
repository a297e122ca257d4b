"""The canonical style (docs/style.md): one layout for every file, whatever its source style.

`format_text` parses a file and prints it in the canonical style, keeping every comment, every
numeral's text and every blank line between entries (runs collapsed to one). The writer
(writer.py) lays out a data model the same way. Both describe a file as `Block`s of `Member`s,
and one printer lays those out, so that what the writer produces is already formatted.

Tables of numbers the lexer read as one token (`NumberTable`) never become one object per
number: their numerals are copied through as text (untouched when the table is already laid
out canonically) and wrapped by a regular expression.
"""

from __future__ import annotations

import functools
import re
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Union

from ..core.gcpause import gc_paused as _gc_paused
from ..text.cst import Attached, Body, Item, concrete
from ..text.parser import parse
from ..text.syntax import (
    Boolean,
    Comment,
    Document,
    Entry,
    Include,
    Key,
    Keyed,
    Nil,
    Number,
    NumberTable,
    Positional,
    String,
    TableNode,
    Value,
)

#: How many columns a tab counts for when a line is measured (ruff's default indent width).
TAB_WIDTH = 4


@dataclass(frozen=True, slots=True)
class FormatOptions:
    """`indent`: one level of indentation, a tab or 1-16 spaces; `line_length`: the width
    (in characters, a tab counting TAB_WIDTH) that tables are kept within where they can be."""

    indent: str = "\t"
    line_length: int = 100

    def __post_init__(self) -> None:
        if self.indent != "\t" and not (1 <= len(self.indent) <= 16 and self.indent.strip(" ") == ""):
            raise ValueError(f"indent must be a tab or 1 to 16 spaces, not {self.indent!r}")
        if type(self.line_length) is not int or not 1 <= self.line_length <= 1000:
            raise ValueError(f"line-length must be an integer from 1 to 1000, not {self.line_length!r}")


DEFAULT_OPTIONS = FormatOptions()


# ---- the layout every file is described in ------------------------------------------------

#: Comments before something: (text, a blank line before it); comments after it: their texts.
Leading = Sequence[tuple[str, bool]]
Trailing = Sequence[str]
#: What a member holds (see Member).
MemberValue = Union[str, list[str], "Block", NumberTable, "Verbatim", None]
#: The layout of a table's body: the texts of its scalars, or a Block.
Layout = Union[list[str], "Block"]


class Member:
    """One entry to print: `head` is `key = `, `include "path"` or empty (a positional value);
    `value` is a scalar's text, a `list` of scalar texts (a table of scalars without comments),
    a `Block`, a `NumberTable` token, or None (an include). Comments are their texts; `leading`
    holds (text, blank line before it)."""

    __slots__ = ("head", "value", "leading", "blank_before", "trailing")

    def __init__(
        self, head: str, value: MemberValue, leading: Leading = (), blank_before: bool = False, trailing: Trailing = ()
    ):
        self.head = head
        self.value = value
        self.leading = leading
        self.blank_before = blank_before
        self.trailing = trailing


class Block:
    """A table (or a file) to print entry by entry: `open` are the comments after `{`,
    `dangling` (text, blank line before it) those after the last entry."""

    __slots__ = ("members", "open", "dangling")

    def __init__(self, members: list[Member], open: Trailing = (), dangling: Leading = ()):
        self.members = members
        self.open = open
        self.dangling = dangling


# ---- scalars, keys and comments as the canonical style writes them -------------------------

_ESCAPES = {'"': '\\"', "\\": "\\\\", "\t": "\\t", "\n": "\\n", "\r": "\\r"}


def quote(value: str) -> str:
    """A string in canonical form: `"` and `\\` escaped, tab and line breaks as `\\t \\n \\r`,
    other non-printable characters as `\\xhh` (below U+0100) or `\\u{h...}`; all else as is."""
    if value.isprintable() and '"' not in value and "\\" not in value:
        return f'"{value}"'
    out = []
    for char in value:
        escape = _ESCAPES.get(char)
        if escape is not None:
            out.append(escape)
        elif char.isprintable():
            out.append(char)
        elif ord(char) < 0x100:
            out.append(f"\\x{ord(char):02x}")
        else:
            out.append(f"\\u{{{ord(char):x}}}")
    return '"' + "".join(out) + '"'


def _quoted(raw: str, value: str) -> str:
    """A string as written (`raw`, with its quotes) when that is already canonical."""
    body = raw[1:-1]
    if "\\" not in body and body.isprintable():
        return raw
    return quote(value)


_LINE_BREAK = re.compile(r"\r\n|\r|\n")


def comment_text(comment: Comment) -> str:
    """A comment as the canonical style prints it: as written, without trailing whitespace on
    any of its lines (a long comment's lines joined by `\\n`)."""
    text = comment.text
    if comment.is_long:
        return "\n".join(line.rstrip() for line in _LINE_BREAK.split(text))
    return text.rstrip()


def _key_text(key: Key, interior: list[Attached]) -> str:
    form = key.form
    if form == "name":
        return key.text
    if form == "string":
        return _quoted(key.text, str(key.value))  # a string key's value is a str
    if form == "bracket-string":
        return "[" + quote(str(key.value)) + "]"
    # `[ 12 ]`: the numeral as written, without the spaces (or comments) around it
    text = key.source.text
    pieces = []
    pos = key.start + 1
    for attached in interior:
        comment = attached.comment
        if key.start < comment.start < key.end:
            pieces.append(text[pos : comment.start])
            pos = comment.end
    pieces.append(text[pos : key.end - 1])
    return "[" + "".join(pieces).strip() + "]"


# ---- syntax to layout --------------------------------------------------------------------


def _layout(body: Body, top: bool) -> Layout:
    """The layout of a body: a list of texts for a table of scalars without comments (printed
    inline or packed), else a Block."""
    if _has_markers(body):
        return _layout_with_regions(body)
    members = []
    simple = not top and not body.open and not body.dangling
    for item in body.items:
        member = _member(item, item.leading)
        if simple and (member.head or member.leading or member.trailing or type(member.value) is not str):
            simple = False
        members.append(member)
    if simple:
        return [member.value for member in members]  # type: ignore[misc]  # each is a str (above)
    return Block(
        members,
        [comment_text(a.comment) for a in body.open],
        [(comment_text(a.comment), a.blank_before) for a in body.dangling],
    )


def _member(item: Item, leading_comments: list[Attached]) -> Member:
    """One entry laid out (`leading_comments`: those of its leading comments to print)."""
    entry = item.entry
    node: Value | None
    if isinstance(entry, Keyed):
        head = _key_text(entry.key, item.interior) + " = "
        node = entry.value
    elif isinstance(entry, Positional):
        head = ""
        node = entry.value
    else:
        head = "include " + _quoted(entry.path.text, entry.path.value)
        node = None
    value: MemberValue
    if isinstance(node, Number):
        value = node.text
    elif isinstance(node, String):
        value = _quoted(node.text, node.value)
    elif isinstance(node, NumberTable):
        value = node
    elif isinstance(node, TableNode) and item.table is not None:
        value = _layout(item.table, False)
    elif isinstance(node, Boolean):
        value = "true" if node.value else "false"
    elif isinstance(node, Nil):
        value = "nil"
    else:
        value = None
    leading = [(comment_text(a.comment), a.blank_before) for a in leading_comments]
    if item.interior:  # a comment inside an entry moves before it, on its own line
        leading += [(comment_text(a.comment), False) for a in item.interior]
    trailing = [comment_text(a.comment) for a in item.trailing]
    return Member(head, value, leading, item.blank_before, trailing)


# ---- regions the formatter leaves alone: `-- fmt: off` ... `-- fmt: on`, `-- fmt: skip` ----

_MARKER = re.compile(r"--\s*fmt:\s*(off|on|skip)\s*")


class Verbatim:
    """Text printed exactly as it was written: its lines (`indented`: the first one goes at
    the printer's indentation, as an entry's own text starts after it)."""

    __slots__ = ("lines", "indented")

    def __init__(self, text: str, indented: bool):
        self.lines = _LINE_BREAK.split(text)
        self.indented = indented


def _marker(attached: Attached) -> str | None:
    text = attached.comment.text
    if "fmt" not in text:
        return None
    found = _MARKER.fullmatch(text)
    return found.group(1) if found else None


def _has_markers(body: Body) -> bool:
    for item in body.items:
        for attached in item.leading:
            if "fmt" in attached.comment.text and _marker(attached) == "off":
                return True
        for attached in item.trailing:
            if "fmt" in attached.comment.text and _marker(attached) == "skip":
                return True
    return False


def _find(comments: list[Attached], kind: str) -> int | None:
    return next((i for i, a in enumerate(comments) if _marker(a) == kind), None)


def _layout_with_regions(body: Body) -> Block:
    """A body holding `-- fmt: off` (on a line of its own, before an entry) or `-- fmt: skip`
    (after an entry, on its last line): the text from the line of `fmt: off` to the end of
    `fmt: on` (in the same table; without one, to the end of the table), and an entry marked
    `fmt: skip`, are kept byte for byte; the rest is laid out as always."""
    text = body.node.source.text
    members: list[Member] = []
    items = body.items
    dangling = list(body.dangling)
    index = 0
    skipped_leading: list[Attached] | None = None  # an entry's leading comments left after `fmt: on`
    while index < len(items):
        item = items[index]
        leading = item.leading if skipped_leading is None else skipped_leading
        skipped_leading = None
        off = _find(leading, "off")
        if off is None:
            skip = _find(item.trailing, "skip")
            member = _member(item, leading)
            if skip is not None:  # its own comments (inside it, after it) are in the text kept
                raw = text[item.entry.start : item.trailing[skip].comment.end]
                kept = [(comment_text(a.comment), a.blank_before) for a in leading]
                member = Member("", Verbatim(raw, True), kept, member.blank_before)
            members.append(member)
            index += 1
            continue
        marker = leading[off].comment
        line_start = max(text.rfind("\n", 0, marker.start), text.rfind("\r", 0, marker.start)) + 1
        own_line = not text[line_start : marker.start].strip()
        start = line_start if own_line else marker.start
        end = None
        rest = leading[off + 1 :]
        for later in range(index, len(items)):
            candidates = rest if later == index else items[later].leading
            on = _find(candidates, "on")
            if on is not None:
                end = candidates[on].comment.end
                skipped_leading = candidates[on + 1 :]
                index = later
                break
        else:
            on = _find(dangling, "on")
            if on is not None:
                end = dangling[on].comment.end
                dangling = dangling[on + 1 :]
            else:
                end = _body_end(body)
                dangling = []
            index = len(items)
        before = [(comment_text(a.comment), a.blank_before) for a in leading[:off]]
        members.append(Member("", Verbatim(text[start:end], not own_line), before, leading[off].blank_before))
    return Block(
        members,
        [comment_text(a.comment) for a in body.open],
        [(comment_text(a.comment), a.blank_before) for a in dangling],
    )


def _body_end(body: Body) -> int:
    """Where the last thing of a body (entry, comment after it) ends."""
    end = 0
    if body.items:
        last = body.items[-1]
        end = last.trailing[-1].comment.end if last.trailing else last.entry.end
    if body.dangling:
        end = max(end, body.dangling[-1].comment.end)
    return end


# ---- the printer ---------------------------------------------------------------------------

# A NumberTable token already in canonical inline form: `{ 1, 2.5, -3 }`.
_INLINE_NUMBERS = re.compile(r"\{ [^\s,;{}]+(?:, [^\s,;{}]+)* \}")
_ROW = re.compile(r"\{[^{}]*\}")
# A NUMBER_MATRIX token whose rows are all in canonical inline form.
_INLINE_MATRIX = re.compile(r"\{\s*+(?:\{ [^\s,;{}]++(?:, [^\s,;{}]++)*+ \}\s*+)++\}")


_NO_WHITESPACE = str.maketrans("", "", " \t\n\r\f\v")


def _compact(token: str) -> str:
    """A NumberTable token without whitespace, `;` or trailing separators: `{1,2}`, `{{1,2}{3,4}}`.
    (The token holds numerals, separators, braces and whitespace only.)"""
    return token.translate(_NO_WHITESPACE).replace(";", ",").replace(",}", "}").replace("},{", "}{")


def _inline_numbers(token: str) -> str:
    """A flat NumberTable token in canonical inline form, `{ 1, 2.5, -3 }`."""
    if _INLINE_NUMBERS.fullmatch(token):
        return token  # already canonical: copied through, numerals untouched
    return "{ " + _compact(token)[1:-1].replace(",", ", ") + " }"


def _matrix_rows(token: str) -> list[str]:
    """The rows of a NUMBER_MATRIX token in canonical inline form: whole-token string
    operations, never a step per number."""
    if _INLINE_MATRIX.fullmatch(token):
        return _ROW.findall(token, 1, len(token) - 1)
    rows = _compact(token)[2:-2].replace(",", ", ").replace("}{", " }\n{ ")
    return ("{ " + rows + " }").split("\n")


@functools.lru_cache(maxsize=64)
def _packer(width: int) -> re.Pattern[str]:
    """Splits `a, b, c, ...` (numerals joined by `, `) into rows of at most `width` characters
    (a longer numeral stands alone), filling each row before the next: the same rows as
    `_pack_items` gives, for text that holds no `,` inside items."""
    return re.compile(rf"((?:.{{1,{width}}}(?=, |\Z))|[^,]+)(?:, |\Z)")


def _pack_items(items: list[str], width: int) -> list[str]:
    rows: list[str] = []
    row: list[str] = []
    size = -2
    for item in items:
        if row and size + 2 + len(item) > width:
            rows.append(", ".join(row))
            row = []
            size = -2
        row.append(item)
        size += 2 + len(item)
    if row:
        rows.append(", ".join(row))
    return rows


class _Printer:
    def __init__(self, options: FormatOptions):
        self.lines: list[str] = []
        self.unit = options.indent
        self.unit_columns = TAB_WIDTH if options.indent == "\t" else len(options.indent)
        self.width = options.line_length
        self.pads = [""]

    def pad(self, level: int) -> str:
        pads = self.pads
        while len(pads) <= level:
            pads.append(pads[-1] + self.unit)
        return pads[level]

    def room(self, level: int) -> int:
        """Columns left on a line indented `level` times."""
        return self.width - level * self.unit_columns

    # -- blocks

    def block(self, block: Block, level: int) -> None:
        """The entries of a table or file, at `level`, one per line (scalars: packed rows)."""
        members = block.members
        if members and all(not m.head and type(m.value) is str for m in members):
            self.packed(block, level)
            return
        lines = self.lines
        pad = self.pad(level)
        printed = False  # no blank line right after `{` or at the top of the file
        for member in members:
            printed = self.comments(member.leading, pad, printed)
            if member.blank_before and printed:
                lines.append("")
            value = member.value
            trail = " " + " ".join(member.trailing) if member.trailing else ""
            if type(value) is str:
                lines.append(pad + member.head + value + trail)
            elif type(value) is Verbatim:
                lines.append((pad if value.indented else "") + value.lines[0])
                lines.extend(value.lines[1:])
            elif value is None:
                lines.append(pad + member.head + trail)
            else:
                self.table(member.head, value, level, trail)
            printed = True
        self.comments(block.dangling, pad, printed)

    def comments(self, comments: Leading, pad: str, printed: bool) -> bool:
        lines = self.lines
        for text, blank_before in comments:
            if blank_before and printed:
                lines.append("")
            lines.append(pad + text)
            printed = True
        return printed

    def packed(self, block: Block, level: int) -> None:
        """Positional scalars with comments among them: rows filled up to the line length,
        a row ending where a comment or a blank line stands."""
        lines = self.lines
        pad = self.pad(level)
        width = max(1, self.room(level) - 1)  # the comma that ends a row
        members = block.members
        last = len(members) - 1
        row: list[str] = []
        size = -2
        printed = False
        for index, member in enumerate(members):
            if row and (member.leading or member.blank_before):
                lines.append(pad + ", ".join(row) + ",")
                row, size, printed = [], -2, True
            printed = self.comments(member.leading, pad, printed)
            if member.blank_before and printed:
                lines.append("")
            text = member.value
            assert isinstance(text, str)  # packed() is only for members that are scalar texts
            if row and size + 2 + len(text) > width:
                lines.append(pad + ", ".join(row) + ",")
                row, size = [], -2
            row.append(text)
            size += 2 + len(text)
            if member.trailing:
                comma = "," if index < last else ""
                lines.append(pad + ", ".join(row) + comma + " " + " ".join(member.trailing))
                row, size = [], -2
            printed = True
        if row:
            lines.append(pad + ", ".join(row))
        self.comments(block.dangling, pad, printed)

    # -- tables

    def table(self, head: str, value: MemberValue, level: int, trail: str) -> None:
        if isinstance(value, NumberTable):
            if value.nested:
                self.matrix(head, value.text, level, trail)
            else:
                self.numbers(head, value.text, level, trail)
        elif isinstance(value, list):
            self.scalars(head, value, level, trail)
        elif isinstance(value, Block):
            self.open(head, level, value.open)
            self.block(value, level + 1)
            self.lines.append(self.pad(level) + "}" + trail)

    def open(self, head: str, level: int, comments: Trailing) -> None:
        """`key =` and `{` on lines of their own (`{` alone for a positional table)."""
        pad = self.pad(level)
        if head:
            self.lines.append(pad + head.rstrip())
        self.lines.append(pad + "{" + (" " + " ".join(comments) if comments else ""))

    def numbers(self, head: str, token: str, level: int, trail: str) -> None:
        """A table of numbers read as one token: its numerals' text is copied, never parsed."""
        inline = _inline_numbers(token)
        if len(head) + len(inline) <= self.room(level):
            self.lines.append(self.pad(level) + head + inline + trail)
        else:
            self.wrap(head, inline, level, trail)

    def wrap(self, head: str, inline: str, level: int, trail: str) -> None:
        """`{ 1, 2, ... }` (canonical inline numbers) in rows filled up to the line length."""
        self.open(head, level, ())
        inner = self.pad(level + 1)
        rows = _packer(max(1, self.room(level + 1) - 1)).findall(inline, 2, len(inline) - 2)
        self.lines.append(inner + (",\n" + inner).join(rows))
        self.lines.append(self.pad(level) + "}" + trail)

    def matrix(self, head: str, token: str, level: int, trail: str) -> None:
        """Rows of numbers read as one token: one row per line, all rows handled at once."""
        self.open(head, level, ())
        rows = _matrix_rows(token)
        inner = self.pad(level + 1)
        room = self.room(level + 1)
        lines = self.lines
        if max(map(len, rows)) <= room:
            lines.append(inner + ("\n" + inner).join(rows))
        else:
            for row in rows:
                if len(row) <= room:
                    lines.append(inner + row)
                else:
                    self.wrap("", row, level + 1, "")
        lines.append(self.pad(level) + "}" + trail)

    def scalars(self, head: str, items: list[str], level: int, trail: str) -> None:
        inline = "{ " + ", ".join(items) + " }" if items else "{}"
        if not items or len(head) + len(inline) <= self.room(level):
            self.lines.append(self.pad(level) + head + inline + trail)
            return
        self.open(head, level, ())
        inner = self.pad(level + 1)
        rows = _pack_items(items, max(1, self.room(level + 1) - 1))
        self.lines.append(inner + (",\n" + inner).join(rows))
        self.lines.append(self.pad(level) + "}" + trail)


def render(block: Block, options: FormatOptions, newline: str = "\n", bom: bool = False) -> str:
    """The text of a file laid out as `block`: lines ending with `newline`, a final newline,
    U+FEFF first when `bom`. An empty block is an empty file."""
    printer = _Printer(options)
    with _gc_paused():
        printer.block(block, 0)
    text = "\n".join(printer.lines) + "\n" if printer.lines else ""
    if newline != "\n":
        text = text.replace("\n", newline)
    return "\ufeff" + text if bom else text


# ---- the entry points ----------------------------------------------------------------------


def line_ending(text: str) -> str:
    """The file's line ending: the first one in it (LF when it has none)."""
    lf = text.find("\n")
    cr = text.find("\r")
    if cr < 0 or (0 <= lf < cr):
        return "\n"
    return "\r\n" if text.startswith("\n", cr + 1) else "\r"


def format_document(document: Document, options: FormatOptions = DEFAULT_OPTIONS) -> str:
    """A parsed file in the canonical style (keeping its BOM and its line ending)."""
    with _gc_paused():
        block = _layout(concrete(document), True)
    assert isinstance(block, Block)  # the top of a file is always a Block (`top`)
    source = document.source
    return render(block, options, line_ending(source.text), source.has_bom)


def format_text(text: str | bytes, path: str | Path | None = None, options: FormatOptions = DEFAULT_OPTIONS) -> str:
    """Parse and format; raises ParseError (with every diagnostic) when the text does not parse."""
    return format_document(parse(text, path), options)


def fingerprint(entries: list[Entry]) -> list[object]:
    """The entries as a flat list: keys, values (numerals as written), table boundaries. A
    table of numbers (or of rows of numbers) is one string, `{1,2}` / `{{1,2}{3,4}}`, whether
    the lexer read it as one token or not (formatting may turn one kind into the other)."""
    out: list[object] = []
    _fingerprint_into(entries, out)
    return out


def _fingerprint_into(entries: list[Entry], out: list[object]) -> None:
    for entry in entries:
        if isinstance(entry, Include):
            out.append(("include", entry.path.value))
            continue
        if isinstance(entry, Keyed):
            out.append(("key", entry.key.value))
        node = entry.value
        if isinstance(node, Number):
            out.append(node.text)
        elif isinstance(node, NumberTable):
            out.append(_compact(node.text))
        elif isinstance(node, TableNode):
            numbers = _numbers_only(node)
            if numbers is not None:
                out.append(numbers)
            else:
                out.append("{")
                _fingerprint_into(node.entries, out)
                out.append("}")
        else:  # strings by value, booleans, nil
            out.append((type(node).__name__, node.value))


def _numbers_only(node: TableNode) -> str | None:
    """`{1,2}` for a table of positional numerals, `{{1,2}{3,4}}` for one of such rows (as
    `_compact` writes a NumberTable token); None for any other table."""
    entries = [e for e in node.entries if isinstance(e, Positional)]
    if len(entries) != len(node.entries):
        return None
    numerals = [e.value for e in entries if isinstance(e.value, Number)]
    if len(numerals) == len(entries):
        return "{" + ",".join(n.text for n in numerals) + "}"
    rows = []
    for entry in entries:
        value = entry.value
        if type(value) is NumberTable and not value.nested:
            rows.append(_compact(value.text))
        elif type(value) is TableNode and all(
            isinstance(e, Positional) and type(e.value) is Number for e in value.entries
        ):
            rows.append("{" + ",".join(e.value.text for e in value.entries if isinstance(e, Positional)) + "}")
        else:
            return None
    return "{" + "".join(rows) + "}"


__all__ = [
    "Block",
    "FormatOptions",
    "Member",
    "comment_text",
    "fingerprint",
    "format_document",
    "format_text",
    "line_ending",
    "quote",
    "render",
]
