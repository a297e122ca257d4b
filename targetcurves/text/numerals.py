"""Lua 5.4 numerals: the value of one numeral, and of a whole table of them at C speed.

A table made only of decimal numerals is read by the C JSON parser: JSON's numerals are a subset
of Lua's with the same values (decimal, no leading zeros, a digit on both sides of the point),
except integers beyond 64 bits, which Lua turns into floats and which are caught here. Anything
JSON does not read is left to the grammar's general rules, which apply `numeral_value`.
"""

from __future__ import annotations

import json
import json.scanner
import re
from typing import Any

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


_DIGITS_AS_ZERO = str.maketrans("123456789", "000000000")
# A decimal without an exponent overflows a float only with more than 308 digits in a row.
_OVERFLOWING_DIGITS = "0" * 309
_TRAILING_COMMA = re.compile(r",([ \t\n\r]*)\]")
_ROW_GAP = re.compile(r"\](?=[ \t\n\r\f\v]*\[)")
_NINETEEN_DIGITS = "0" * 19
_DIGIT_RUN = re.compile(r"[0-9]*+")
# The C scanner behind json.loads, called directly: a table is one call, not three (decode,
# raw_decode and the scanner), which is most of what a small table costs.
_scan: Any = json.scanner.make_scanner(json.JSONDecoder())  # type: ignore[arg-type]  # typeshed types the class, not its call
_scan_lua_ints: Any = json.scanner.make_scanner(json.JSONDecoder(parse_int=numeral_value))  # type: ignore[arg-type]


def long_digit_runs(text: str) -> tuple[bool, bool]:
    """Asked once per file (`text`), from one pass over it: whether some integer may not fit 64
    bits (a run of 19 digits: only then is each integer of a table read by `numeral_value`), and
    whether some decimal without an exponent may overflow a float (a run of 309 digits: only
    then does `may_overflow` look into the digits of a table)."""
    # (digits made `0`, then each run of 19 found at C speed: a regular expression would try
    # every digit; a run after `.` is a fraction, one before `.` or an exponent a float's, so
    # only a run that stands alone may be an integer; most long runs in real files are fractions)
    zeros = text.translate(_DIGITS_AS_ZERO)
    long_decimals = _OVERFLOWING_DIGITS in zeros
    start = zeros.find(_NINETEEN_DIGITS)
    while start >= 0:
        end = _DIGIT_RUN.match(text, start).end()  # type: ignore[union-attr]  # matches "" anywhere
        if (start == 0 or text[start - 1] != ".") and text[end : end + 1] not in (".", "e", "E"):
            return True, long_decimals
        start = zeros.find(_NINETEEN_DIGITS, end)
    return False, long_decimals


def _decode(json_text: str, long_integers: bool) -> list | None:
    try:
        values, end = (_scan_lua_ints if long_integers else _scan)(json_text, 0)
    except (StopIteration, ValueError):
        return None
    return values if end == len(json_text) else None


def read_number_table(text: str, nested: bool, long_integers: bool = True) -> list | None:
    """The numbers of `{ 1, 2.5, -3 }` (or, `nested`, of `{ {0, 1}, {2, 3} }`) as Lua reads
    them; None when JSON does not read the text (`.5`, `0x1F`, numbers without separators...):
    then the table is not a table of JSON numerals, and the grammar's general rules read it.
    `long_integers=False` says that the text holds no integer too long for 64 bits
    (long_digit_runs of the whole file)."""
    if nested:
        json_text = text.replace("{", "[").replace("}", "]")
        # rows may stand apart with no separator: JSON needs a comma there
        json_text = _ROW_GAP.sub("],", json_text)
    else:
        json_text = "[" + text[1:-1] + "]"
    if ";" in json_text:
        json_text = json_text.replace(";", ",")
    values = _decode(json_text, long_integers)
    if values is None and "," in json_text:  # a trailing separator: JSON has none
        values = _decode(_TRAILING_COMMA.sub(r"\1]", json_text), long_integers)
    return values if values else None


def may_overflow(text: str, long_decimals: bool = True) -> bool:
    """Whether some numeral of a table's text may be too large for a float (cheap to ask);
    `long_decimals=False` says that the file holds no run of 309 digits (long_digit_runs)."""
    return (
        "e" in text
        or "E" in text
        or (long_decimals and len(text) > 309 and _OVERFLOWING_DIGITS in text.translate(_DIGITS_AS_ZERO))
    )
