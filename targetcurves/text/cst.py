"""Concrete syntax: the syntax tree with every comment attached where it belongs.

`concrete(document)` gives each table body (and the file) its items, and hangs every comment
of the file on exactly one place:

- `open`: after a table's `{`, on the same line;
- `leading`: on its own line(s) before an entry;
- `interior`: inside an entry, before its value (`key = -- why` / `include --[[x]] "a"`);
- `trailing`: after an entry, on the line where the entry ends (a chain of comments with no
  line break between them: `1, --[[a]] -- b`);
- `dangling`: after the last entry of a table or file (an empty table's comment, say).

Each comment keeps the text just before it (`prefix`: whitespace, a separator); each entry and
each closing brace keep theirs too. `unparse` prints the file back from these pieces alone, byte
for byte, so a comment lost or attached twice shows at once; the formatter reads the same
pieces to put each comment where it belongs and to keep blank lines between entries.
"""

from __future__ import annotations

from .syntax import Comment, Document, Entry, Include, Keyed, TableNode


def has_blank_line(prefix: str) -> bool:
    """Whether whitespace between two things holds an empty line (two line breaks or more)."""
    breaks = prefix.count("\n")
    if "\r" in prefix:
        breaks += prefix.count("\r") - prefix.count("\r\n")
    return breaks >= 2


class Attached:
    """A comment and the text between it and whatever stands before it."""

    __slots__ = ("comment", "prefix")

    def __init__(self, comment: Comment, prefix: str):
        self.comment = comment
        self.prefix = prefix

    @property
    def blank_before(self) -> bool:
        return has_blank_line(self.prefix)

    def __repr__(self) -> str:
        return f"<Attached {self.comment.text[:40]!r}>"


class Item:
    """One entry of a body, with its comments.

    `prefix` is the text between the entry's last leading comment (or the previous entry) and
    the entry; `head` the entry's own text from its last interior comment (or its start) up to
    its value (`key = `, `include `; empty for a positional value). `table` is the body of the
    value when the value is a `TableNode`.
    """

    __slots__ = ("entry", "leading", "prefix", "interior", "head", "table", "trailing")

    def __init__(self, entry: Entry, leading: list[Attached], prefix: str):
        self.entry = entry
        self.leading = leading
        self.prefix = prefix
        self.interior: list[Attached] = []
        self.head = ""
        self.table: Body | None = None
        self.trailing: list[Attached] = []

    @property
    def blank_before(self) -> bool:
        """A blank line just before the entry (after its leading comments, if any)."""
        return has_blank_line(self.prefix)

    def __repr__(self) -> str:
        return f"<Item {self.entry!r}>"


class Body:
    """The entries of a table (inside its braces) or of a file, with their comments.

    `suffix` is the text after the last thing in the body: up to `}`, or to the end of file.
    """

    __slots__ = ("node", "open", "items", "dangling", "suffix")

    def __init__(self, node: TableNode | Document):
        self.node = node
        self.open: list[Attached] = []
        self.items: list[Item] = []
        self.dangling: list[Attached] = []
        self.suffix = ""

    def comments(self) -> list[Comment]:
        """Every comment of this body and of the tables inside it, in source order."""
        found: list[Comment] = []
        _collect(self, found)
        return found

    def __repr__(self) -> str:
        return f"<Body {len(self.items)} items>"


def concrete(document: Document) -> Body:
    """The file's body with every comment attached (see the module's docstring)."""
    return _Builder(document).body(document, document.entries, 0, len(document.source.text), False)


class _Builder:
    def __init__(self, document: Document):
        self.text = document.source.text
        self.comments = document.comments
        self.next = 0  # the first comment not attached yet

    def body(self, node: TableNode | Document, entries: list[Entry], start: int, end: int, braced: bool) -> Body:
        # One frame per nesting level (the parser allows 256), never more.
        text = self.text
        comments = self.comments
        count = len(comments)
        body = Body(node)
        pos = start
        # where a comment on the same line as the last thing goes: after `{`, after an entry
        same_line: list[Attached] | None = body.open if braced else None
        leading: list[Attached] = []
        items = body.items
        for entry in entries:
            entry_start = entry.start
            if self.next < count and comments[self.next].start < entry_start:
                pos, same_line = self.gap(pos, entry_start, same_line, leading)
            item = Item(entry, leading, text[pos:entry_start])
            leading = []
            pos = entry_start
            if isinstance(entry, Keyed):
                stop = entry.value.start
            elif isinstance(entry, Include):
                stop = entry.path.start
            else:
                stop = entry_start
            if self.next < count and comments[self.next].start < stop:
                pos, _ = self.gap(pos, stop, None, item.interior)
            item.head = text[pos:stop]
            if not isinstance(entry, Include) and type(entry.value) is TableNode:
                value = entry.value
                item.table = self.body(value, value.entries, value.start + 1, value.end - 1, True)
            pos = entry.end
            same_line = item.trailing
            items.append(item)
        if self.next < count and comments[self.next].start < end:
            pos, _ = self.gap(pos, end, same_line, leading)
        body.dangling = leading
        body.suffix = text[pos:end]
        return body

    def gap(
        self, pos: int, until: int, same_line: list[Attached] | None, others: list[Attached]
    ) -> tuple[int, list[Attached] | None]:
        """Attach the comments between `pos` and `until`: those on the line of what stands
        before (no line break since it) to `same_line`, the rest to `others`."""
        text = self.text
        comments = self.comments
        index = self.next
        while index < len(comments) and comments[index].start < until:
            comment = comments[index]
            index += 1
            prefix = text[pos : comment.start]
            pos = comment.end
            if same_line is not None and "\n" not in prefix and "\r" not in prefix:
                same_line.append(Attached(comment, prefix))
            else:
                same_line = None
                others.append(Attached(comment, prefix))
        self.next = index
        return pos, same_line


def unparse(tree: Document | Body) -> str:
    """The text of a file from its concrete syntax: `unparse(parse(text)) == text`.

    The result starts with U+FEFF when the file had a byte order mark, so that
    `unparse(parse(data)).encode("utf-8") == data` for the bytes of a file too.
    """
    body = concrete(tree) if isinstance(tree, Document) else tree
    parts: list[str] = []
    if body.node.source.has_bom:
        parts.append("\ufeff")
    _emit(body, parts)
    return "".join(parts)


def _emit(body: Body, parts: list[str]) -> None:
    for attached in body.open:
        parts += attached.prefix, attached.comment.text
    for item in body.items:
        for attached in item.leading:
            parts += attached.prefix, attached.comment.text
        parts.append(item.prefix)
        for attached in item.interior:
            parts += attached.prefix, attached.comment.text
        parts.append(item.head)
        entry = item.entry
        if isinstance(entry, Include):
            parts.append(entry.path.text)
        elif item.table is not None:
            parts.append("{")
            _emit(item.table, parts)
            parts.append("}")
        else:
            parts.append(entry.value.text)
        for attached in item.trailing:
            parts += attached.prefix, attached.comment.text
    for attached in body.dangling:
        parts += attached.prefix, attached.comment.text
    parts.append(body.suffix)


def _collect(body: Body, found: list[Comment]) -> None:
    found.extend(a.comment for a in body.open)
    for item in body.items:
        found.extend(a.comment for a in item.leading)
        found.extend(a.comment for a in item.interior)
        if item.table is not None:
            _collect(item.table, found)
        found.extend(a.comment for a in item.trailing)
    found.extend(a.comment for a in body.dangling)
