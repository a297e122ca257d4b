"""The document JSON form: the data model as JSON, losing nothing but comments and layout.

- A table whose keys are exactly 1..n (an empty one too) is a JSON array; any other an object.
- In an object, an integer key k is written `"[k]"`; a string key that itself looks like
  `[...]` is written `[` + its JSON string + `]` (`"[\\"[3]\\"]"`), so every key reads back.
- A positional nil is `null`; integers stay integers (`5`) and floats floats (`5.0`).
- A non-finite number has no JSON form: it is refused, naming where it is written.
- The way back (`from_json_value`) refuses what has no Targetware form, naming its JSON path:
  null under a string key, integers beyond 64 bits, an object key in brackets that is neither
  `[integer]` nor `["string"]`.
"""

from __future__ import annotations

import json
import math
import re
from itertools import chain
from typing import Any, cast

from ..core.diagnostics import Diagnostic, ParseError
from ..core.gcpause import gc_paused
from ..text.codes import InvalidNumberCode
from .model import Key, Table
from .places import at_place

_INT_KEY = re.compile(r"\[(-?[0-9]+)\]\Z")
_INT64_MIN, _INT64_MAX = -(2**63), 2**63 - 1


def encode_key(key: int | str) -> str:
    if isinstance(key, int):  # never a bool: table keys are int or str
        return f"[{key}]"
    if key.startswith("[") and key.endswith("]"):
        return "[" + json.dumps(key, ensure_ascii=False) + "]"
    return key


def decode_key(text: str) -> int | str:
    if text.startswith("[") and text.endswith("]"):
        match = _INT_KEY.match(text)
        if match:
            return int(match.group(1))
        inner = text[1:-1]
        try:
            value = json.loads(inner)
        except ValueError:
            value = None
        if isinstance(value, str):
            return value
        raise ValueError(f'object key {text!r} is neither `[integer]` nor `["string"]`')
    return text


def to_json_value(table: Table, *, finite: bool = False) -> Any:
    """The JSON-ready value of a table (lists, dicts, numbers, strings, bools, None).

    A non-finite number raises ParseError (TC004, naming where it is). `finite=True` skips
    that check, for a caller that knows every number is finite or checks afterwards (as
    `json.dumps(..., allow_nan=False)` does, in C)."""
    with gc_paused():
        try:
            return _plain(table, not finite)
        except _NotFinite:
            pass
        # something is (or may be) not finite: the careful walk, which says where
        problems: list[Diagnostic] = []
        value = _encode(table, problems)
    if problems:
        raise ParseError(problems)
    return value


class _NotFinite(Exception):
    """A number that may not be finite (or a sum of finite ones that overflows)."""


def _plain(table: Table, check: bool) -> Any:
    """The JSON value, fast: number tables copied whole, each checked by one sum in C; raises
    _NotFinite at any doubt (then `_encode` finds the culprits)."""
    if table._origins is None and not table._hash:
        # Read as one number token (or a row of one): plain numbers, copied at C speed.
        value: Any = table._to_python()
        if check and value:
            try:
                total = sum(chain.from_iterable(value)) if type(value[0]) is list else sum(value)
                finite = math.isfinite(total)
            except OverflowError:
                finite = False
            if not finite:
                raise _NotFinite
        return value
    if table._hash:
        out: Any = {encode_key(k): _plain(v, check) if type(v) is Table else v for k, v in table.items()}
        values = out.values()
    else:
        out = values = [_plain(v, check) if type(v) is Table else v for v in table._seq]
    if check and float in set(map(type, values)):
        for v in values:
            if type(v) is float and not math.isfinite(v):
                raise _NotFinite
    return out


def _encode(table: Table, problems: list[Diagnostic], path: tuple[Key, ...] = ()) -> Any:
    if table._origins is None:
        # Read as one number token (or a row of one): plain numbers, copied at C speed.
        value: Any = table.to_python()
        rows = value if value and type(value[0]) is list else [value]
        if all(math.isfinite(sum(row)) for row in rows):
            return value

    def item(key, value):
        kind = type(value)
        where = (*path, key)
        if kind is Table:
            return _encode(value, problems, where)
        if kind is float and not math.isfinite(value):
            span = table.value_span(key)
            shown = table.value_text(key) or repr(value)
            problems.append(
                Diagnostic(
                    InvalidNumberCode.code,
                    f"the number `{shown}` {at_place(where)} is not finite and has no JSON form",
                    span,
                    path=None if span is not None else "<data model>",
                )
            )
        return value

    if table.is_array:
        return [item(i, v) for i, v in enumerate(table.array(), 1)]
    return {encode_key(k): item(k, v) for k, v in table.items()}


def dumps(table: Table, indent: int | None = 2) -> str:
    try:
        # json checks every float in C (allow_nan=False): no check of our own first
        return json.dumps(to_json_value(table, finite=True), indent=indent, ensure_ascii=False, allow_nan=False) + "\n"
    except ValueError:
        pass
    # a non-finite number: to_json_value's ParseError says where
    return json.dumps(to_json_value(table), indent=indent, ensure_ascii=False, allow_nan=False) + "\n"


def from_json_value(value: Any, where: str = "$") -> Table:
    """The table a document JSON value describes. Raises ValueError naming the JSON path of
    anything that has no Targetware form."""
    with gc_paused():
        return _decode(value, where)


def _decode(value: Any, where: str) -> Table:
    if not isinstance(value, (list, dict)):
        raise ValueError(f"{where}: a document is a JSON object or array, not {type(value).__name__}")
    table = Table()
    items = enumerate(value, 1) if isinstance(value, list) else value.items()
    written: dict[int | str, str] = {}  # decoded key -> the key as written (`[1]` and `[01]` are one)
    for raw, item in items:
        key: int | str = raw
        if isinstance(value, dict):
            try:
                key = decode_key(cast(str, raw))  # an object's keys are strings
            except ValueError as error:
                raise ValueError(f"{where}: {error}") from None
            if key in written:
                raise ValueError(
                    f"{where}: the keys `{written[key]}` and `{raw}` name the same entry; "
                    "one of them would be lost: give it once"
                )
            written[key] = cast(str, raw)
        path = f"{where}[{key}]" if isinstance(key, int) else f"{where}.{key}"
        if isinstance(item, (list, dict)):
            item = _decode(item, path)
        elif item is None:
            if isinstance(value, dict) and not isinstance(key, int):
                raise ValueError(f"{path}: null is only allowed for positional entries (integer keys)")
        elif not isinstance(item, (bool, int, float, str)):
            raise ValueError(f"{path}: unsupported JSON value")
        elif isinstance(item, float) and not math.isfinite(item):
            raise ValueError(f"{path}: the number is not finite")
        elif type(item) is int and not _INT64_MIN <= item <= _INT64_MAX:
            raise ValueError(f"{path}: the integer {item} does not fit 64 bits")
        if type(key) is int and not _INT64_MIN <= key <= _INT64_MAX:
            raise ValueError(f"{where}: the integer key {key} does not fit 64 bits")
        table.set(key, item)
    return table


def loads_json(text: str) -> Table:
    try:
        value = json.loads(text)
    except json.JSONDecodeError as error:
        raise ValueError(f"line {error.lineno}, column {error.colno}: {error.msg}") from None
    return from_json_value(value)
