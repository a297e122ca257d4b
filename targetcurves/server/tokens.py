"""Semantic tokens: colours for editors without the TextMate grammar (Neovim, Helix, Emacs).

Read from the syntax tree of the document itself: keys are properties, `include` a keyword,
strings strings (a behaviour or interpolation name where one belongs: an enum member),
numbers numbers, `true`/`false`/`nil` keywords, comments comments. A file that does not parse
has no tokens (the editor keeps its last ones). At most MAX_TOKENS are sent for one request: a
10 MB table of numbers is coloured where the client asks for a range.
"""

from __future__ import annotations

from lsprotocol import types

from ..facts.constants import ALTERNATE_SPELLINGS, BEHAVIOURS, INTERPOLATIONS
from ..text.syntax import Boolean, Entry, Include, Keyed, Nil, Number, NumberTable, Positional, String, TableNode
from .documents import LintState
from .positions import LineIndex

TOKEN_TYPES = ["comment", "string", "number", "keyword", "property", "enumMember"]
COMMENT, STRING, NUMBER, KEYWORD, PROPERTY, ENUM = range(len(TOKEN_TYPES))
LEGEND = types.SemanticTokensLegend(token_types=TOKEN_TYPES, token_modifiers=[])
MAX_TOKENS = 200_000

_BEHAVIOUR_KEYS = frozenset({"pre_behaviour", "post_behaviour", *ALTERNATE_SPELLINGS})
_NAMES = {"interpolation": frozenset(INTERPOLATIONS), **dict.fromkeys(_BEHAVIOUR_KEYS, frozenset(BEHAVIOURS))}


def _spans(state: LintState, first: int, last: int) -> list[tuple[int, int, int]]:
    """(start, end, type) of the tokens overlapping [first, last) (library offsets), sorted."""
    document = state.document
    if document is None:
        return []
    found: list[tuple[int, int, int]] = []

    def value(node: object, key: str | None) -> None:
        if isinstance(node, String):
            names = _NAMES.get(key or "")
            found.append((node.start, node.end, ENUM if names and node.value in names else STRING))
        elif isinstance(node, Number):
            found.append((node.start, node.end, NUMBER))
        elif isinstance(node, Boolean | Nil):
            found.append((node.start, node.end, KEYWORD))
        elif isinstance(node, NumberTable):
            found.extend((s, e, NUMBER) for s, e in node.element_offsets() if s < last and e > first)

    stack: list[tuple[list[Entry], str | None]] = [(document.entries, None)]
    while stack and len(found) < MAX_TOKENS:
        entries, parent_key = stack.pop()
        for entry in entries:
            if entry.end <= first or entry.start >= last:
                continue
            if isinstance(entry, Include):
                found.append((entry.start, entry.start + len("include"), KEYWORD))
                found.append((entry.path.start, entry.path.end, STRING))
                continue
            key = parent_key if isinstance(entry, Positional) else None
            if isinstance(entry, Keyed):
                found.append((entry.key.start, entry.key.end, PROPERTY))
                key = str(entry.key.value)
            node = entry.value
            if isinstance(node, TableNode):
                if node.head is not None:
                    value(node.head, key)
                stack.append((node.entries_after_head, key if key == "interpolation" else None))
            else:
                value(node, key)
    found.extend((c.start, c.end, COMMENT) for c in document.comments if c.start < last and c.end > first)
    found.sort()
    return found[:MAX_TOKENS]


def semantic_tokens(state: LintState, index: LineIndex, rng: types.Range | None = None) -> list[int]:
    """The LSP encoding (5 integers a token, positions relative to the previous token) of the
    document's tokens, or of those in a range. Tokens never span lines: a long comment is cut
    at each line break."""
    shift = state.bom
    if rng is None:
        first, last = 0, len(state.body)
    else:
        first, last = index.offset(rng.start) - shift, index.offset(rng.end) - shift
    data: list[int] = []
    previous_line = previous_char = 0
    for start, end, kind in _spans(state, first, last):
        line = index.line_of(start + shift)
        position = start + shift
        while position < end + shift:
            line_end = min(index.line_end(line), end + shift)
            if line_end > position:
                begin = index.position(position)
                length = index.position(line_end).character - begin.character
                delta_line = begin.line - previous_line
                delta_char = begin.character - previous_char if delta_line == 0 else begin.character
                data += [delta_line, delta_char, length, kind, 0]
                previous_line, previous_char = begin.line, begin.character
            line += 1
            if line >= index.line_count:
                break
            position = index.line_starts[line]
    return data
