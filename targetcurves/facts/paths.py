"""Curves in documents: which tables are curves, and their dotted paths.

A table that has `input` or `output` is a curve (docs/curves.md#curves-in-files), at any depth
of a document; it is named by its dotted path from the top (`curve_0`,
`model.parts.3.rotation`; array positions are 1-based numbers; a key that is not an identifier
is written as a JSON string: `fx."muzzle flash".scale`; the file itself, when it is a curve, has
the empty path ""). Pure Python.
"""

from __future__ import annotations

import json
import re
from collections.abc import Iterable

from ..data.model import Key, Table

_IDENTIFIER = re.compile(r"[A-Za-z_][A-Za-z0-9_]*\Z")
_INTEGER = re.compile(r"-?[0-9]+\Z")


def format_path(keys: Iterable[int | str]) -> str:
    """`("model", "parts", 3, "rotation")` → `model.parts.3.rotation`. A string key that is not
    an identifier is written as a JSON string (`"odd key"`, `"3"`), so every path reads back."""
    parts = []
    for key in keys:
        if isinstance(key, int):  # never a bool: table keys are int or str
            parts.append(str(key))
        elif _IDENTIFIER.match(key):
            parts.append(key)
        else:
            parts.append(json.dumps(key, ensure_ascii=False))
    return ".".join(parts)


def parse_path(text: str) -> tuple[int | str, ...]:
    """The keys of a dotted path (the inverse of `format_path`). Raises ValueError."""
    if text == "":
        return ()
    if '"' not in text and not text.endswith(".") and ".." not in text:
        # no quoted key (most paths): the parts are names and integers
        return tuple(_plain_key(part, text) for part in text.split("."))
    keys: list[int | str] = []
    position = 0
    decoder = json.JSONDecoder()
    while True:
        if text.startswith('"', position):
            try:
                key, position = decoder.raw_decode(text, position)
            except ValueError:
                raise ValueError(f"unterminated quoted key at character {position + 1} of `{text}`") from None
            keys.append(key)
        else:
            end = text.find(".", position)
            end = len(text) if end < 0 else end
            keys.append(_plain_key(text[position:end], text))
            position = end
        if position == len(text):
            return tuple(keys)
        if text[position] != ".":
            raise ValueError(f"expected `.` at character {position + 1} of `{text}`")
        position += 1
        if position == len(text):
            raise ValueError(f"`{text}` ends with `.`")


def _plain_key(part: str, text: str) -> int | str:
    if _INTEGER.match(part):
        return int(part)
    if _IDENTIFIER.match(part):
        return part
    raise ValueError(f"`{part}` in `{text}` is neither a name nor a number; quote such keys: {json.dumps(part)}")


def is_curve_table(table: Table) -> bool:
    return "input" in table or "output" in table


def find_curve_tables(table: Table) -> list[tuple[str, Table]]:
    """Every curve of a document, in document order, with its dotted path. A curve's own
    sub-tables are its parts, not further curves: the search does not descend into curves."""
    found: list[tuple[str, Table]] = []
    # Depth-first without recursion: documents nest up to 256 levels (more across includes).
    stack: list[tuple[tuple[Key, ...], Table]] = [((), table)]
    while stack:
        keys, current = stack.pop()
        if is_curve_table(current):
            found.append((format_path(keys), current))
            continue
        children = [(keys + (key,), value) for key, value in current.items() if type(value) is Table]
        stack.extend(reversed(children))
    return found


__all__ = ["find_curve_tables", "format_path", "is_curve_table", "parse_path"]
