"""The spelling of a place in a document: the one way every command names where a value is.

A place is the keys from the top (`("model", "parts", 3, "rotation")`). Two spellings:

- the **round-trip** spelling, `format_path` / `parse_path`: dotted, array positions as 1-based
  numbers, a key that is not an identifier as a JSON string (`fx."muzzle flash".scale`), the
  top of the file "" (docs/curves.md#curves-in-files). Curve paths, `--curve`, curves JSON,
  the Blender add-on's state and USD's customData read it back.
- the **message** spelling, `shown_place`: the round-trip spelling in backquotes, or "the top
  of the file" (`at_place`: "at `...`" / "at the top of the file").

JSON paths (`$.parts[2].input`) name places in a JSON file, not in a document: converters/jsoninput.
Pure Python.
"""

from __future__ import annotations

import json
import re
from collections.abc import Iterable, Sequence

from .model import Key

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


def shown_place(keys: Sequence[Key]) -> str:
    """A place as a message names it: "`model.parts.3`", or "the top of the file"."""
    return f"`{format_path(keys)}`" if keys else "the top of the file"


def at_place(keys: Sequence[Key]) -> str:
    """ "at `model.parts.3`", or "at the top of the file"."""
    return f"at {shown_place(keys)}"


__all__ = ["at_place", "format_path", "parse_path", "shown_place"]
