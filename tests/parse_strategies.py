"""Hypothesis strategies for the parser's property tests: data models, and each one written out
as Targetware text in a randomly drawn style (separators, whitespace, comments, key forms,
numeral spellings, inline or multi-line), so that parsing the text must give the model back.

`lua=True` restricts the style to what Lua 5.4 also reads as a table constructor body:
a `,` or `;` between all fields, no quoted-string keys (`"k" = v`), no Lua keywords as names,
and no integer key given both by position and in brackets.
"""

from __future__ import annotations

import math
import re
import struct

from hypothesis import strategies as st

#: What must never show in a message: the grammar's and Lark's own names for things.
GRAMMAR_NAMES = re.compile(
    r"__ANON|\$END|_SEP|\b(?:LBRACE|RBRACE|LSQB|RSQB|NUMBER_TABLE|NUMBER_MATRIX|NUMBER_HEAD|STRING_TABLE|NAME_EQUAL|"
    r"EQUAL|NAME|STRING|NUMBER|TRUE|FALSE|NIL|INCLUDE|COMMENT|SEP|first_field|more_fields|first_entry|"
    r"more_entries)\b|Token\(|Tree\(|__start|_fields"
)

_QUOTED = re.compile(r"`[^`]*`")


def shows_grammar_names(message: str) -> bool:
    """Whether a message shows a grammar name outside what it quotes of the user's text."""
    return bool(GRAMMAR_NAMES.search(_QUOTED.sub("", message)))


RESERVED = {"true", "false", "nil"}
LUA_KEYWORDS = RESERVED | {
    "and",
    "break",
    "do",
    "else",
    "elseif",
    "end",
    "for",
    "function",
    "goto",
    "if",
    "in",
    "local",
    "not",
    "or",
    "repeat",
    "return",
    "then",
    "until",
    "while",
}
NAMES = st.one_of(
    st.sampled_from(["a", "b", "x1", "_k", "input", "output", "include", "Nil", "curve_0", "end", "then"]),
    st.from_regex(r"[A-Za-z_][A-Za-z0-9_]{0,6}", fullmatch=True),
)
INT64 = st.integers(-(2**63), 2**63 - 1)

# ---- the data model ------------------------------------------------------------------------------


def floats() -> st.SearchStrategy[float]:
    return st.one_of(
        st.floats(allow_nan=False, allow_infinity=False),
        st.sampled_from([0.0, -0.0, 0.5, 1.0, 1e16, 5e-324, 1.7976931348623157e308, 0.1, 2.0**63]),
    )


def ints() -> st.SearchStrategy[int]:
    return st.one_of(st.integers(-1000, 1000), INT64, st.sampled_from([0, 2**63 - 1, -(2**63), 2**53 + 1]))


def strings() -> st.SearchStrategy[str]:
    return st.one_of(
        st.text(alphabet="abc xyz_-=,;{}[]\"'\\é∂😀\t\n\r", max_size=10),
        st.text(max_size=6),  # any code point but surrogates
    )


scalars = st.one_of(ints(), floats(), strings(), st.booleans())


def keys() -> st.SearchStrategy:
    return st.one_of(NAMES, strings(), st.integers(-5, 12), INT64)


def models(max_leaves: int = 25) -> st.SearchStrategy:
    """Plain data as Table.to_python gives it: dicts (int and str keys) and lists (None
    allowed in lists: a positional nil), nested."""
    return st.recursive(
        scalars,
        lambda children: st.one_of(
            st.lists(st.one_of(children, st.none()), max_size=6),
            st.dictionaries(keys(), children, max_size=6),
        ),
        max_leaves=max_leaves,
    )


def documents(max_leaves: int = 25) -> st.SearchStrategy:
    """The top of a file: a table (list or dict)."""
    return st.one_of(
        st.lists(st.one_of(models(max_leaves), st.none()), max_size=6),
        st.dictionaries(keys(), models(max_leaves), max_size=6),
    )


# ---- writing a model as text ---------------------------------------------------------------------


def _float_spellings(value: float) -> list[str]:
    text = repr(value)
    sign = "-" if math.copysign(1.0, value) < 0 else ""
    magnitude = abs(value)
    out = [text, f"{value:.17g}", f"{value:.16e}", text.upper()]
    if magnitude < 1 and magnitude != 0 and "e" not in text:
        out.append(sign + text.lstrip("-")[1:])  # `.5`
    if value == int(value) and magnitude < 1e16:
        out.append(f"{sign}{int(magnitude)}.")  # `5.`
        out.append(f"{sign}{int(magnitude)}e0")
    # `%.17g` of an integral float has no point: a float must not read as an integer
    return [s if any(c in s for c in ".eEn") else s + ".0" for s in out]


def _int_spellings(value: int, lua: bool) -> list[str]:
    out = [str(value)]
    if abs(value) < 2**63:
        out.append(("-" if value < 0 else "") + "0x" + format(abs(value), "x"))
        out.append(("-" if value < 0 else "") + "0X" + format(abs(value), "X"))
        out.append(("-" if value < 0 else "") + "00" + str(abs(value)))
    if value < 0 and value != -(2**63):
        # hex wraps around: the two's complement spelling of a negative integer
        out.append("0x" + format(value & (2**64 - 1), "x"))
    if value == -(2**63):  # `-9223372036854775808` is a float: only hex spells this integer
        out = ["0x8000000000000000", "-0x8000000000000000"]
    return out


_SIMPLE = {"\t": "\\t", "\n": "\\n", "\r": "\\r", '"': '\\"', "\\": "\\\\"}


def _string_literal(draw, value: str) -> str:
    out = ['"']
    for char in value:
        if char in _SIMPLE:
            choice = draw(st.integers(0, 2))
            if char == "\t" and choice == 0:
                out.append("\t")  # a raw tab is fine
            elif choice == 1 and char not in '"\\':
                out.append(f"\\x{ord(char):02X}")
            else:
                out.append(_SIMPLE[char])
        elif ord(char) < 32 or ord(char) == 127 or (0x80 <= ord(char) < 0xA0):
            out.append(
                draw(st.sampled_from([f"\\x{ord(char):02x}", f"\\u{{{ord(char):x}}}"]))
                if ord(char) < 128
                else f"\\u{{{ord(char):X}}}"
            )
        elif ord(char) > 127 and draw(st.integers(0, 4)) == 0:
            out.append(f"\\u{{{ord(char):x}}}")
        else:
            out.append(char)
    out.append('"')
    return "".join(out)


@st.composite
def trivia(draw, required: bool, lua: bool) -> str:
    """Whitespace and comments between two tokens."""
    newline = draw(st.sampled_from(["\n", "\r\n", "\r"]))
    pieces = []
    for _ in range(draw(st.integers(0, 2))):
        kind = draw(st.sampled_from(["space", "space", "newline", "line", "long"]))
        if kind == "space":
            pieces.append(draw(st.sampled_from([" ", "\t", "  "])))
        elif kind == "newline":
            pieces.append(newline + draw(st.sampled_from(["", "\t", "    "])))
        elif kind == "line":
            pieces.append(" --" + draw(st.sampled_from(["", " note", "[ not long", "-- x"])) + newline)
        else:
            level = "=" * draw(st.integers(0, 2))
            body = draw(st.sampled_from(["", " c ", " ]] " if level else " ] ", "\nmulti\nline\n"]))
            pieces.append(f"--[{level}[{body}]{level}]")
    text = "".join(pieces)
    if required and not text.strip(" \t") and not text:
        text = " "
    return text


@st.composite
def _numeral(draw, value, lua: bool) -> str:
    if type(value) is float:
        return draw(st.sampled_from(_float_spellings(value)))
    return draw(st.sampled_from(_int_spellings(value, lua)))


def _scalar_text(draw, value, lua: bool) -> str:
    if value is None:
        return "nil"
    if type(value) is bool:
        return "true" if value else "false"
    if type(value) in (int, float):
        return draw(_numeral(value, lua))
    return _string_literal(draw, value)


def _is_name(key) -> bool:
    return (
        type(key) is str
        and key.isascii()
        and (key[:1].isalpha() or key[:1] == "_")
        and all(c.isalnum() or c == "_" for c in key)
        and key not in RESERVED
    )


def _key_text(draw, key, lua: bool) -> str:
    if type(key) is int:
        return "[" + draw(_numeral(key, lua)) + "]"
    forms = ["bracket"]
    if _is_name(key) and not (lua and key in LUA_KEYWORDS):
        forms += ["name", "name"]
    if not lua:
        forms.append("quoted")
    form = draw(st.sampled_from(forms))
    if form == "name":
        return key
    literal = _string_literal(draw, key)
    return literal if form == "quoted" else "[" + literal + "]"


def _entries(draw, value, lua: bool) -> list[tuple[object, object]]:
    """(key or None for positional, value) in the order they are written."""
    if isinstance(value, list):
        # a prefix by position, the rest in brackets (in any order), or all in brackets
        cut = draw(st.integers(0, len(value)))
        written = [(None, v) for v in value[:cut]]
        rest = [(i, v) for i, v in enumerate(value[cut:], cut + 1) if v is not None]
        # a nil in brackets would remove the key: only positional nils are written
        if any(v is None for v in value[cut:]):
            written = [(None, v) for v in value]
            rest = []
        return written + draw(st.permutations(rest))
    items = list(value.items())
    positional = []
    if not lua or not any(type(k) is int for k, _ in items):
        index = 1
        while index in value and value[index] is not None:
            positional.append((None, value[index]))
            index += 1
        cut = draw(st.integers(0, len(positional)))
        positional = positional[:cut]
    taken = set(range(1, len(positional) + 1))
    keyed = [(k, v) for k, v in items if k not in taken]
    order = draw(st.permutations(keyed))
    return positional + list(order)


def _write(draw, value, depth: int, lua: bool, top: bool) -> str:
    if not isinstance(value, (list, dict)):
        return _scalar_text(draw, value, lua)
    entries = _entries(draw, value, lua)
    parts = []
    for key, item in entries:
        text = _write(draw, item, depth + 1, lua, False)
        if key is not None:
            text = _key_text(draw, key, lua) + draw(trivia(False, lua)) + "=" + draw(trivia(False, lua)) + text
        parts.append(text)
    out = [] if top else ["{"]
    for index, part in enumerate(parts):
        out.append(draw(trivia(False, lua)))
        out.append(part)
        last = index == len(parts) - 1
        choices = [",", ";"] if lua and not last else ["", ",", ";"]
        separator = draw(st.sampled_from(choices))
        if separator == "" and not last:
            out.append(draw(trivia(True, lua)) or " ")
        else:
            out.append(draw(trivia(False, lua)) + separator)
    out.append(draw(trivia(False, lua)))
    if not top:
        out.append("}")
    return "".join(out)


@st.composite
def written(draw, document, lua: bool = False) -> str:
    """The text of a document (a list or dict) in a drawn style."""
    return _write(draw, document, 0, lua, True)


@st.composite
def documents_with_text(draw, lua: bool = False, max_leaves: int = 25):
    document = draw(documents(max_leaves))
    return document, draw(written(document, lua))


def float_bits_equal(a: float, b: float) -> bool:
    return struct.pack("<d", a) == struct.pack("<d", b)
