"""Lua 5.4 numerals: the value of one numeral, and of a whole table of them at C speed.

A table made only of decimal numerals is read by the C JSON parser: JSON's numerals are a subset
of Lua's with the same values (decimal, no leading zeros, a digit on both sides of the point),
except integers beyond 64 bits, which Lua turns into floats and which are caught here. Anything
JSON does not read is left to the grammar's general rules, which apply `numeral_value`.
"""

from __future__ import annotations

import json
import re

_INT64 = 1 << 63


def _wrap_int64(value: int) -> int:
    return ((value + _INT64) % (1 << 64)) - _INT64


def numeral_value(text: str) -> int | float:
    """The value of a numeral as Lua 5.4 reads it (the leading `-` applied afterwards).

    An integer numeral is an int; a decimal integer that does not fit 64 bits becomes a float,
    a hexadecimal one wraps around (both as in Lua 5.4). Anything with `.` or an exponent is a
    float, correctly rounded; one too large for a float is infinity (reported as TC004).
    """
    negative = text.startswith("-")
    body = text[1:] if negative else text
    if body[:2] in ("0x", "0X"):
        digits = body[2:].lstrip("0")[-16:] or "0"  # only the low 64 bits survive the wrap
        value: int | float = _wrap_int64(int(digits, 16))
        return _wrap_int64(-value) if negative else value  # type: ignore[arg-type]
    if "." in body or "e" in body or "E" in body or len(body.lstrip("0")) > 19:
        value = float(body)
    else:
        value = int(body)
        if value >= _INT64:
            value = float(body)
    return -value if negative else value


_TO_JSON = str.maketrans("{};", "[],")
_DIGITS_AS_ZERO = str.maketrans("123456789", "000000000")
_NINETEEN_DIGITS = "0" * 19
# A decimal without an exponent overflows a float only with more than 308 digits in a row.
_OVERFLOWING_DIGITS = "0" * 309
_TRAILING_COMMA = re.compile(r",([ \t\n\r]*)\]")
_ROW_GAP = re.compile(r"\](?=[ \t\n\r\f\v]*\[)")
_decode = json.JSONDecoder().decode
_decode_lua_ints = json.JSONDecoder(parse_int=numeral_value).decode


def read_number_table(text: str, nested: bool) -> list | None:
    """The numbers of `{ 1, 2.5, -3 }` (or, `nested`, of `{ {0, 1}, {2, 3} }`) as Lua reads
    them; None when JSON does not read the text (`.5`, `0x1F`, numbers without separators...):
    then the table is not a table of JSON numerals, and the grammar's general rules read it."""
    json_text = text.translate(_TO_JSON)
    if nested:  # rows may stand apart with no separator: JSON needs a comma there
        json_text = _ROW_GAP.sub("],", json_text)
    # An integer of 19 digits or more may not fit 64 bits: then every integer goes through
    # numeral_value (a run of 19 digits is found at C speed; most files have none).
    decode = _decode_lua_ints if _NINETEEN_DIGITS in text.translate(_DIGITS_AS_ZERO) else _decode
    try:
        values = decode(json_text)
    except ValueError:
        if "," not in json_text:
            return None
        try:  # a trailing separator: JSON has none
            values = decode(_TRAILING_COMMA.sub(r"\1]", json_text))
        except ValueError:
            return None
    return values if values else None


def may_overflow(text: str) -> bool:
    """Whether some numeral of a table's text may be too large for a float (cheap to ask)."""
    return "e" in text or "E" in text or (len(text) > 309 and _OVERFLOWING_DIGITS in text.translate(_DIGITS_AS_ZERO))
