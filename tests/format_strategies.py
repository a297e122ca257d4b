"""Hypothesis strategies for the formatter's tests: documents in any style, with comments in
every position a comment can stand (between any two tokens), and data models to write."""

from __future__ import annotations

import math

from hypothesis import strategies as st

from targetcurves.data.model import Table

NAMES = ["a", "x1", "_k", "input", "output", "include", "Nil", "speed_2", "curve_0"]
SAFE_TEXT = st.text(alphabet="abc XYZ019 _-=,;{}[]\"'é∂\t", max_size=12)


@st.composite
def line_comment(draw) -> str:
    body = draw(st.text(alphabet="abc -=#{}[]é ", max_size=10))
    if body.startswith("["):
        body = " " + body  # `--[[` would start a long comment
    return "--" + body + draw(st.sampled_from(["", " ", "\t  "]))


@st.composite
def long_comment(draw) -> str:
    level = "=" * draw(st.integers(0, 2))
    body = draw(st.text(alphabet="abc -[]{}\n\r\t ", max_size=14))
    while "]" + level + "]" in body:
        body = body.replace("]" + level + "]", "] ]")
    if body.endswith("]") and level == "":
        body += " "
    return f"--[{level}[{body}]{level}]"


@st.composite
def trivia(draw, newline: str, required: bool = False, markers: bool = False) -> str:
    """What may stand between two tokens: whitespace, line breaks, comments; with `markers`,
    the formatter's region comments too (`-- fmt: off`, `-- fmt: on`, `-- fmt: skip`)."""
    pieces = []
    for _ in range(draw(st.integers(0, 3))):
        kinds = ["space", "space", "break", "blank", "line", "long"] + (["fmt"] if markers else [])
        kind = draw(st.sampled_from(kinds))
        if kind == "fmt":
            pieces.append(
                draw(st.sampled_from(["", newline, "  "]))
                + "-- fmt: "
                + draw(st.sampled_from(["off", "on", "skip"]))
                + newline
            )
            continue
        if kind == "space":
            pieces.append(draw(st.sampled_from([" ", "\t", "  ", " \t "])))
        elif kind == "break":
            pieces.append(draw(st.sampled_from(["", " ", "\t"])) + newline + draw(st.sampled_from(["", "\t", "    "])))
        elif kind == "blank":
            pieces.append(newline + draw(st.sampled_from(["", "  "])) + newline)
        elif kind == "line":
            pieces.append(draw(line_comment()) + newline)
        else:
            pieces.append(draw(long_comment()))
    text = "".join(pieces)
    if required and not text:
        text = " "
    return text


def _numeral(draw) -> str:
    kind = draw(st.sampled_from(["int", "int", "float", "float", "exp", "hex", "dot", "big", "neg0"]))
    if kind == "int":
        return str(draw(st.integers(-1000, 10**6)))
    if kind == "float":
        return repr(draw(st.floats(-1e6, 1e6, allow_nan=False)))
    if kind == "exp":
        return draw(st.sampled_from(["1e3", "2.5E+4", "-1e-3", "7e0", "1E400"]))
    if kind == "hex":
        return draw(st.sampled_from(["0x1F", "0XfF", "-0x10"]))
    if kind == "dot":
        return draw(st.sampled_from([".5", "5.", "-.25", "0.0", "00012"]))
    if kind == "big":
        return draw(st.sampled_from(["12345678901234567890", "0.58333301544189453", "9223372036854775807"]))
    return draw(st.sampled_from(["-0", "-0.0"]))


def _string(draw) -> str:
    pieces = []
    for _ in range(draw(st.integers(0, 4))):
        kind = draw(st.sampled_from(["plain", "plain", "escape", "hex", "unicode"]))
        if kind == "plain":
            pieces.append(draw(st.text(alphabet="ab c,-{}é∂'", max_size=6)))
        elif kind == "escape":
            pieces.append(draw(st.sampled_from(["\\t", "\\n", "\\r", '\\"', "\\\\"])))
        elif kind == "hex":
            pieces.append(draw(st.sampled_from(["\\x41", "\\x07", "\\x7f", "\\xA0"])))
        else:
            pieces.append(draw(st.sampled_from(["\\u{e9}", "\\u{200B}", "\\u{1F600}", "\\u{0}"])))
    return '"' + "".join(pieces) + '"'


class _Writer:
    """Renders a random document token by token, with random trivia between tokens."""

    def __init__(self, draw, newline: str, allow_includes: bool, markers: bool = False):
        self.draw = draw
        self.newline = newline
        self.allow_includes = allow_includes
        self.markers = markers
        self.out: list[str] = []

    def gap(self, required: bool = False) -> None:
        self.out.append(self.draw(trivia(self.newline, required, self.markers)))

    def body(self, depth: int) -> None:
        draw = self.draw
        count = draw(st.integers(0, 5 if depth else 6))
        for index in range(count):
            self.gap(required=index > 0)
            self.entry(depth)
            if draw(st.booleans()):
                self.gap()
                self.out.append(draw(st.sampled_from([",", ";"])))
        self.gap()

    def entry(self, depth: int) -> None:
        draw = self.draw
        kind = draw(st.sampled_from(["keyed", "keyed", "positional", "positional", "include"]))
        if kind == "include" and not self.allow_includes:
            kind = "keyed"
        if kind == "include":
            self.out.append("include")
            self.gap(required=True)
            self.out.append(draw(st.sampled_from(['"a.graphics"', '"sub/b.curve"', '"\\x41.graphics"'])))
            return
        if kind == "keyed":
            form = draw(st.sampled_from(["name", "name", "string", "bracket-string", "bracket-number"]))
            if form == "name":
                self.out.append(draw(st.sampled_from(NAMES)))
            elif form == "string":
                self.out.append(draw(st.sampled_from(['"nil"', '"a b"', '"x"', '"é"', '"t\\tab"'])))
            elif form == "bracket-string":
                self.out.append("[")
                self.gap()
                self.out.append(draw(st.sampled_from(['"true"', '"k"', '"[3]"'])))
                self.gap()
                self.out.append("]")
            else:
                self.out.append("[")
                self.gap()
                self.out.append(draw(st.sampled_from(["1", "2", "7", "-3", "0x10", "0"])))
                self.gap()
                self.out.append("]")
            self.gap()
            self.out.append("=")
            self.gap()
        self.value(depth)

    def value(self, depth: int) -> None:
        draw = self.draw
        choices = ["number", "number", "string", "word"] + (["table", "numbers", "matrix"] if depth < 4 else [])
        kind = draw(st.sampled_from(choices))
        if kind == "number":
            self.out.append(_numeral(draw))
        elif kind == "string":
            self.out.append(_string(draw))
        elif kind == "word":
            self.out.append(draw(st.sampled_from(["true", "false", "nil"])))
        elif kind == "table":
            self.out.append("{")
            self.body(depth + 1)
            self.out.append("}")
        elif kind == "numbers":  # the shape the lexer reads as one token (unless a comment falls in)
            self.numbers(draw(st.integers(1, 30)))
        else:
            self.out.append("{")
            for row in range(draw(st.integers(1, 4))):
                self.out.append(draw(st.sampled_from([" ", self.newline + "\t", ", ", "; "])) if row else " ")
                self.numbers(draw(st.integers(1, 6)))
            self.gap()
            self.out.append("}")

    def numbers(self, count: int) -> None:
        draw = self.draw
        self.out.append("{")
        self.out.append(draw(st.sampled_from(["", " ", self.newline])))
        for index in range(count):
            if index:
                self.out.append(draw(st.sampled_from([", ", ",", " ; ", "," + self.newline + "\t"])))
            self.out.append(draw(st.sampled_from(["0", "1", "-2", "0.5", "-0.25", "1e3", "3.14159", "100"])))
        self.out.append(draw(st.sampled_from(["", " ", ",", " ,", self.newline])))
        self.out.append("}")


@st.composite
def documents(draw, allow_includes: bool = True, markers: bool = True) -> str:
    """The text of a random valid document, in a random style (line endings, BOM, separators,
    spacing), with comments and blank lines anywhere; with `markers`, `-- fmt: off/on/skip`
    among them (regions the formatter keeps as written)."""
    newline = draw(st.sampled_from(["\n", "\n", "\r\n", "\r"]))
    writer = _Writer(draw, newline, allow_includes, markers)
    writer.body(0)
    text = "".join(writer.out)
    if draw(st.booleans()):
        text = text.rstrip(" \t")  # with and without a final line break
    if draw(st.integers(0, 5)) == 0:
        text = "\ufeff" + text
    return text


# ---- data models -------------------------------------------------------------------------

_KEYS = st.one_of(
    st.sampled_from(["a", "input", "nil", "true", "include", "a b", "", "é", "[3]", "x\ty", '"q"']),
    st.from_regex(r"[A-Za-z_][A-Za-z0-9_]{0,6}", fullmatch=True),
    st.text(max_size=5).filter(lambda s: not any(0xD800 <= ord(c) <= 0xDFFF for c in s)),
    st.integers(-(2**63), 2**63 - 1),
)
_FLOATS = st.floats(allow_nan=False, allow_infinity=False) | st.sampled_from([-0.0, 5.0, 1e16, 1e-7, 2.0**63])
_SCALARS = st.one_of(
    st.integers(-(2**63), 2**63 - 1),
    _FLOATS,
    st.booleans(),
    st.text(max_size=8).filter(lambda s: not any(0xD800 <= ord(c) <= 0xDFFF for c in s)),
)


def _python_values():
    return st.recursive(
        _SCALARS,
        lambda inner: st.lists(st.one_of(inner, st.none()), max_size=12) | st.dictionaries(_KEYS, inner, max_size=6),
        max_leaves=40,
    )


tables = st.one_of(
    st.dictionaries(_KEYS, _python_values(), max_size=8),
    st.lists(st.one_of(_python_values(), st.none()), max_size=8),
).map(Table.from_python)


def finite(value: float) -> bool:
    return math.isfinite(value)
