"""Completion: behaviour and interpolation names inside their strings, curve keys inside a curve,
and the curve names the project declares (docs/schema.md) where a key is typed in a table they
can be in (`rotation` in a part, for `[curves."parts.*.rotation"]`).

It reads the text itself, not the syntax tree: while a key is half typed the file rarely parses.
One regular-expression pass up to the cursor finds the open tables and whether the cursor is in
a string (strings and comments are skipped, so their braces do not count).
"""

from __future__ import annotations

import re
from collections.abc import Iterable

from lsprotocol import types

from ..facts.constants import ALTERNATE_SPELLINGS, BEHAVIOURS, CURVE_KEYS, INTERPOLATIONS, KNOWN_KEYS
from ..settings.curves import CurveDeclarations
from ..settings.globs import curve_glob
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


def _table_path(text: str, stack: list[int]) -> list[int | str] | None:
    """The keys from the top down to the table opened at the last brace of `stack` (a table
    under a key by its name, an item of a list by its position from 1, as curve paths count),
    or None when one cannot be told from the text."""
    keys: list[int | str] = []
    for depth, brace in enumerate(stack):
        key = _key_before(text, brace)
        if key is not None:
            keys.append(key)
            continue
        if depth == 0:
            return None  # a table with no key at the top: nothing a path names
        position, level = 0, 0
        for token in _TOKENS.finditer(text, stack[depth - 1], brace + 1):
            value = token.group()
            if value == "{":
                level += 1
                if level == 2 and _key_before(text, token.start()) is None:
                    position += 1
            elif value == "}":
                level -= 1
        keys.append(position)
    return keys


def _declared_names(
    declared: CurveDeclarations, path: list[int | str], written: set[str], typed: str | None
) -> list[tuple[str, str]]:
    """(name, what it is) of the curves declared in the table at `path` not yet written there."""
    found: dict[str, str] = {}
    for table in declared:
        pattern = curve_glob(table.pattern)
        name = pattern.last_name
        if name is None or name in found or (name in written and name != typed):
            continue
        if pattern.matches_keys([*path, name]):
            found[name] = table.description or f'declared by `curves."{table.pattern}"`'
    return list(found.items())


def complete(index: LineIndex, offset: int, declared: CurveDeclarations | None = None) -> list[types.CompletionItem]:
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
    line_start = index.line_starts[index.line_of(offset)]
    if not stack:
        at_top = _AT_KEY.search(text, line_start, offset)
        if at_top is None or declared is None:
            return []
        return _declared_items(declared, [], set(_KEYS_AT.findall(text)), at_top.group(1), index, offset)
    at_key = _AT_KEY.search(text, max(line_start, stack[-1] + 1 if stack[-1] >= line_start else line_start), offset)
    if at_key is None:
        return []
    written = _table_keys(text, stack[-1])
    keys = written | {ALTERNATE_SPELLINGS[k] for k in written if k in ALTERNATE_SPELLINGS}
    typed = at_key.group(1)
    if not keys & KNOWN_KEYS - {typed}:
        path = _table_path(text, stack) if declared is not None else None
        if declared is None or path is None:
            return []
        return _declared_items(declared, path, written, typed, index, offset)
    missing = [k for k in CURVE_KEYS if k not in keys or k == typed]
    start = offset - len(typed or "")
    items = _items(missing, types.CompletionItemKind.Field, index.range(start, offset))
    for item in items:
        item.insert_text = item.label
    return items


def _declared_items(
    declared: CurveDeclarations,
    path: list[int | str],
    written: set[str],
    typed: str | None,
    index: LineIndex,
    offset: int,
) -> list[types.CompletionItem]:
    start = offset - len(typed or "")
    items = []
    for order, (name, documentation) in enumerate(_declared_names(declared, path, written, typed)):
        item = types.CompletionItem(
            label=name,
            kind=types.CompletionItemKind.Property,
            sort_text=f"{order:02d}",
            detail="declared curve",
            documentation=documentation,
            text_edit=types.TextEdit(range=index.range(start, offset), new_text=name),
        )
        items.append(item)
    return items
