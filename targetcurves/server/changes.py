"""A change of a document's text as LSP text edits: the lines that differ, so that the client
keeps its cursor, folds and marks on the lines that stay."""

from __future__ import annotations

import difflib

from lsprotocol import types

from .positions import LineIndex

#: beyond this many differing lines, one edit replaces them all (the diff would cost more)
MAX_DIFFED_LINES = 5000


def _lines(text: str) -> list[str]:
    return text.splitlines(keepends=True)


def text_edits(index: LineIndex, before: str, after: str, shift: int = 0) -> list[types.TextEdit]:
    """Edits that turn `before` into `after`; `before` is `index.text[shift:]` (shift: a
    byte-order mark the library's text does not count)."""
    if before == after:
        return []
    old, new = _lines(before), _lines(after)
    head = 0
    while head < min(len(old), len(new)) and old[head] == new[head]:
        head += 1
    tail = 0
    while tail < min(len(old), len(new)) - head and old[-1 - tail] == new[-1 - tail]:
        tail += 1
    starts = [0]
    for line in old:
        starts.append(starts[-1] + len(line))
    old_mid, new_mid = old[head : len(old) - tail], new[head : len(new) - tail]
    if len(old_mid) + len(new_mid) > MAX_DIFFED_LINES:
        blocks = [("replace", 0, len(old_mid), 0, len(new_mid))]
    else:
        matcher = difflib.SequenceMatcher(None, old_mid, new_mid, autojunk=False)
        blocks = [b for b in matcher.get_opcodes() if b[0] != "equal"]
    edits = []
    for _, i1, i2, j1, j2 in blocks:
        start, end = starts[head + i1] + shift, starts[head + i2] + shift
        edits.append(types.TextEdit(range=index.range(start, end), new_text="".join(new_mid[j1:j2])))
    return edits
