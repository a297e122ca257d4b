"""The data model as Targetware text, in the canonical style (for conversions from JSON or USD).

`write_table` lays a `Table` out with the formatter's printer, so that its output is already
formatted and reads back as the same table: the array part as positional values (a positional
nil as `nil`), then the other keys in order; integers as integers, floats by `repr` (which reads
back exactly; `5.0`, never `5`). What Targetware cannot hold is refused with the key path.
"""

from __future__ import annotations

import math
import numbers
import re
from typing import cast

from ..data.model import Key, Table
from ..data.places import at_place
from .format import Block, FormatOptions, Member, quote, render

_NAME = re.compile(r"[A-Za-z_][A-Za-z0-9_]*")
_RESERVED = frozenset({"nil", "true", "false"})
_SURROGATE = re.compile(r"[\ud800-\udfff]")
_INT64 = 1 << 63
#: where a value is: its keys from the top (named in messages by data.places)
Keys = tuple[Key, ...]


class WriteError(ValueError):
    """A value with no Targetware form (inf, NaN, a nil under a key, ...), named by its path."""


def write_table(
    table: Table, indent: str = "\t", line_length: int = 100, *, newline: str = "\n", bom: bool = False
) -> str:
    """A file's text holding `table` as its top level, in the canonical style (docs/style.md);
    its lines end with `newline`, and it starts with a BOM when `bom` (a file written back keeps
    them, as `format` does).

    Raises WriteError for a number that is not finite, an integer beyond 64 bits, a nil value
    under a key (`key = nil` means no key), a string that is not valid Unicode text, or a value
    of a type the data model does not have.
    """
    options = FormatOptions(indent=indent, line_length=line_length)
    block = _block(table, ())
    # At the top, a table stands apart from its neighbours by a blank line, as in real files.
    previous_is_table = False
    for index, member in enumerate(block.members):
        is_table = type(member.value) is Block
        member.blank_before = index > 0 and (is_table or previous_is_table)
        previous_is_table = is_table
    return render(block, options, newline, bom)


def key_text(key: int | str, path: Keys = ()) -> str:
    """A key as written before `=`: a name as is (`speed`), other strings quoted
    (`"top speed"`, `"nil"`), integers in brackets (`[3]`)."""
    if type(key) is str:
        if _NAME.fullmatch(key) and key not in _RESERVED:
            return key
        return _string(key, path)
    if isinstance(key, int) and type(key) is not bool:
        return f"[{_integer(key, path)}]"
    raise WriteError(f"{at_place(path)}: a key must be a string or an integer, not {type(key).__name__}")


def _block(table: Table, path: Keys) -> Block:
    members = [Member("", _value(v, (*path, k), True)) for k, v in enumerate(table.array(), 1)]
    for key, value in table.hash_items():
        inner = (*path, key)
        members.append(Member(key_text(key, inner) + " = ", _value(value, inner, False)))
    return Block(members)


def _value(value: object, path: Keys, positional: bool) -> list[str] | Block | str:
    if isinstance(value, Table):
        if value.is_array and not any(isinstance(v, Table) for v in value.array()):
            return [_scalar(v, (*path, k), True) for k, v in enumerate(value.array(), 1)]
        return _block(value, path)
    return _scalar(value, path, positional)


def _scalar(value: object, path: Keys, positional: bool) -> str:
    kind = type(value)  # exact types: a numpy float is a float, but its repr is not a numeral
    if kind is float:
        if math.isfinite(cast(float, value)):
            return repr(value)
    elif kind is int:
        return _integer(cast(int, value), path)
    elif kind is str:
        return _string(cast(str, value), path)
    elif kind is bool:
        return "true" if value else "false"
    elif value is None:
        if positional:
            return "nil"
        raise WriteError(f"{at_place(path)}: nil under a key cannot be written (`key = nil` means no key)")
    elif isinstance(value, numbers.Integral):  # numpy integers and the like
        return _integer(int(value), path)
    elif isinstance(value, numbers.Real):
        return _scalar(float(value), path, positional)
    else:
        raise WriteError(f"{at_place(path)}: a {kind.__name__} has no Targetware form")
    raise WriteError(f"{at_place(path)}: the number {value} is not finite and has no Targetware form")


def _integer(value: int, path: Keys) -> str:
    if not -_INT64 <= value < _INT64:
        raise WriteError(f"{at_place(path)}: the integer {value} does not fit 64 bits (Targetware reads it as a float)")
    if value == -_INT64:
        return "0x8000000000000000"  # `-9223372036854775808` reads as a float, as in Lua
    return str(value)


def _string(value: str, path: Keys) -> str:
    if _SURROGATE.search(value):
        raise WriteError(f"{at_place(path)}: the string holds a lone surrogate, which is not Unicode text")
    return quote(value)


__all__ = ["WriteError", "key_text", "write_table"]
