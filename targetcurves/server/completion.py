"""Completion: behaviour and interpolation names inside their strings, curve keys inside a curve.

It reads the text itself, not the syntax tree: while a key is half typed the file rarely parses.
One regular-expression pass up to the cursor finds the open tables and whether the cursor is in
a string (strings and comments are skipped, so their braces do not count).
"""

from __future__ import annotations

import re
from collections.abc import Iterable

from lsprotocol import types

from ..facts.constants import ALTERNATE_SPELLINGS, BEHAVIOURS, CURVE_KEYS, INTERPOLATIONS, KNOWN_KEYS
from .hover import MEANINGS
from .positions import LineIndex

_TOKENS = re.compile(r'"(?:[^"\\\r\n]|\\.)*"?|--\[(=*)\[.*?\]\1\]|--[^\r\n]*|[{}]', re.DOTALL)
_KEY_BEFORE = re.compile(r"([A-Za-z_][A-Za-z0-9_]*)\s*=\s*\Z")
_KEYS_AT = re.compile(r"(?:^|[{,;\s])([A-Za-z_][A-Za-z0-9_]*)\s*=(?!=)")
_AT_KEY = re.compile(r"(?:^|[{,;])\s*([A-Za-z_][A-Za-z0-9_]*)?\Z", re.MULTILINE)
_BEHAVIOUR_KEYS = frozenset({"pre_behaviour", "post_behaviour", *ALTERNATE_SPELLINGS})


def _key_before(text: str, offset: int) -> str | None:
    match = _KEY_BEFORE.search(text, max(0, offset - 200), offset)
    return match.group(1) if match else None


def _scan(text: str, offset: int) -> tuple[list[int], int | None]:
    """(offsets of the open `{` around the offset, the start of the open string at it or None)."""
    stack: list[int] = []
    for token in _TOKENS.finditer(text, 0, offset):
        value = token.group()
        if value == "{":
            stack.append(token.start())
        elif value == "}":
            if stack:
                stack.pop()
        elif value.startswith('"') and (
            token.end() == offset and (len(value) == 1 or not value.endswith('"') or value.endswith('\\"'))
        ):
            return stack, token.start()
    return stack, None


def _table_keys(text: str, brace: int) -> set[str]:
    """The keys written directly in the table opened at `brace` (not in its sub-tables)."""
    depth = 0
    keys: set[str] = set()
    position = brace
    for token in _TOKENS.finditer(text, brace):
        value = token.group()
        if depth == 1:
            keys.update(m.group(1) for m in _KEYS_AT.finditer(text, position, token.start()))
        if value == "{":
            depth += 1
        elif value == "}":
            depth -= 1
            if depth == 0:
                break
        position = token.end()
    else:
        keys.update(m.group(1) for m in _KEYS_AT.finditer(text, position))
    return keys


def _items(
    names: Iterable[str], kind: types.CompletionItemKind, edit_range: types.Range | None
) -> list[types.CompletionItem]:
    items = []
    for order, name in enumerate(names):
        item = types.CompletionItem(
            label=name,
            kind=kind,
            sort_text=f"{order:02d}",
            documentation=MEANINGS.get(name),
        )
        if edit_range is not None:
            item.text_edit = types.TextEdit(range=edit_range, new_text=name)
        items.append(item)
    return items


def complete(index: LineIndex, offset: int) -> list[types.CompletionItem]:
    text = index.text
    stack, string_start = _scan(text, offset)
    if string_start is not None:
        key = _key_before(text, string_start)
        if key is None and stack:
            key = _key_before(text, stack[-1])  # a string in `interpolation = { "linear", ... }`
        names: tuple[str, ...]
        if key in _BEHAVIOUR_KEYS:
            names = BEHAVIOURS
        elif key == "interpolation":
            names = INTERPOLATIONS
        else:
            return []
        replace = index.range(string_start + 1, offset)
        return _items(names, types.CompletionItemKind.EnumMember, replace)
    if not stack:
        return []
    line_start = index.line_starts[index.line_of(offset)]
    at_key = _AT_KEY.search(text, max(line_start, stack[-1] + 1 if stack[-1] >= line_start else line_start), offset)
    if at_key is None:
        return []
    written = _table_keys(text, stack[-1])
    keys = written | {ALTERNATE_SPELLINGS[k] for k in written if k in ALTERNATE_SPELLINGS}
    typed = at_key.group(1)
    if not keys & KNOWN_KEYS - {typed}:
        return []
    missing = [k for k in CURVE_KEYS if k not in keys or k == typed]
    start = offset - len(typed or "")
    items = _items(missing, types.CompletionItemKind.Field, index.range(start, offset))
    for item in items:
        item.insert_text = item.label
    return items
