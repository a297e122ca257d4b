"""Property tests: any document written in any style parses back to the same data model; broken
input of any kind raises ParseError and nothing else."""

from __future__ import annotations

import json

from hypothesis import assume, example, given
from hypothesis import strategies as st

from parse_strategies import documents, documents_with_text, shows_grammar_names
from targetcurves import ParseError, Table, loads
from targetcurves.data.jsonform import dumps, from_json_value, loads_json, to_json_value


@given(documents_with_text())
def test_written_documents_parse_back_to_the_same_model(case):
    document, text = case
    table = loads(text)
    assert table == Table.from_python(document), text
    assert loads(b"\xef\xbb\xbf" + text.encode("utf-8")) == table  # as bytes, with a BOM


@given(documents_with_text())
def test_every_value_leads_back_to_its_text(case):
    document, text = case
    table = loads(text)

    def walk(table: Table) -> None:
        for key, value in table.items():
            span = table.value_span(key)
            assert span is not None, key
            if isinstance(value, Table):
                assert span.text.startswith("{") and span.text.endswith("}")
                walk(value)
            elif value is None:
                assert span.text == "nil"
            elif type(value) is bool:
                assert span.text == ("true" if value else "false")
            elif type(value) is str:
                assert span.text.startswith('"') and span.text.endswith('"')
            else:
                assert loads("x = " + span.text)["x"] == Table.from_python([value])[1] or value != value

    walk(table)


def _check_only_parse_errors(data) -> None:
    try:
        loads(data)
    except ParseError as error:
        assert error.diagnostics
        for diagnostic in error.diagnostics:
            assert not shows_grammar_names(diagnostic.message), diagnostic.message
            assert diagnostic.line >= 1 and diagnostic.column >= 1
            assert diagnostic.render().startswith(diagnostic.concise())
            assert len(diagnostic.render()) < 2000


_PIECES = [
    "{",
    "}",
    "[",
    "]",
    "=",
    ",",
    ";",
    '"',
    "'",
    "-",
    "--",
    "--[[",
    "]]",
    ".",
    "+",
    "e",
    "0x",
    "\\",
    "\n",
    "\r",
    " ",
    "nil",
    "true",
    "include",
    "1",
    "\x00",
    "é",
]


@st.composite
def mutated(draw):
    _, text = draw(documents_with_text())
    for _ in range(draw(st.integers(1, 3))):
        kind = draw(st.sampled_from(["delete", "insert", "replace", "truncate", "duplicate"]))
        at = draw(st.integers(0, len(text)))
        if kind == "delete":
            text = text[:at] + text[at + 1 :]
        elif kind == "insert":
            text = text[:at] + draw(st.sampled_from(_PIECES)) + text[at:]
        elif kind == "replace":
            text = text[:at] + draw(st.sampled_from(_PIECES)) + text[at + 1 :]
        elif kind == "truncate":
            text = text[:at]
        else:
            end = draw(st.integers(at, len(text)))
            text = text[:end] + text[at:end] + text[end:]
    return text


@given(mutated())
@example("{" * 300 + "1")
@example("x = " + "{" * 257 + "}" * 257)
@example('a = "\\u{FFFFFFFF}"')
@example("a = 0x" + "f" * 5000)
@example("a = " + "9" * 5000)
@example("a = { " + "9" * 5000 + " }")
@example("a = 1e" + "9" * 5000)
@example("--[==[")
@example("[" * 1000)
def test_broken_text_raises_parse_error_and_nothing_else(text):
    _check_only_parse_errors(text)


@given(st.binary(max_size=200))
@example(b"\xff\xfe")
@example(b"\xef\xbb\xbf\xef\xbb\xbf")
@example(b"a = 1\r\n\xc3")
def test_random_bytes_raise_parse_error_and_nothing_else(data):
    _check_only_parse_errors(data)


@given(st.text(alphabet='{}[]=,;"-\n 1.xe+\\', max_size=40))
def test_random_syntax_soup_raises_parse_error_and_nothing_else(text):
    _check_only_parse_errors(text)


# ---- the document JSON form ------------------------------------------------------------------


@given(documents_with_text())
def test_json_round_trip(case):
    document, text = case
    table = loads(text)
    assume(_all_finite(table))
    assert loads_json(dumps(table)) == table
    assert from_json_value(json.loads(json.dumps(to_json_value(table)))) == table


def _all_finite(table: Table) -> bool:
    for value in table.values():
        if isinstance(value, Table):
            if not _all_finite(value):
                return False
        elif type(value) is float and value in (float("inf"), float("-inf")):
            return False
    return True


@given(documents())
def test_json_round_trip_of_models_made_in_code(document):
    table = Table.from_python(document)
    assert loads_json(dumps(table)) == table


@given(documents_with_text())
def test_leading_runs_of_numbers_read_as_one_token_give_the_same_model(case):
    from targetcurves.text import lexer

    document, text = case
    saved = lexer.HEAD_MIN
    lexer.HEAD_MIN = 1  # every table that starts with numbers takes the NUMBER_HEAD path
    try:
        assert loads(text) == Table.from_python(document), text
        _check_only_parse_errors(text[: len(text) // 2])
    finally:
        lexer.HEAD_MIN = saved


# ---- the fast path is the grammar's own path -------------------------------------------------


def _shape(node) -> object:
    """A syntax node as plain data with its spans, a table of numbers read as one token
    (NumberTable) spelled out as the table of single numbers the grammar's rules make."""
    from targetcurves.text.syntax import Include, Keyed, NumberTable, Positional, TableNode

    if isinstance(node, NumberTable):
        if node.nested:
            rows = [
                ("table", [("positional", ("number", v, type(v).__name__)) for v in row], node.row_offsets()[r])
                for r, row in enumerate(node.values)
            ]
            return ("table", [("positional", row) for row in rows], (node.start, node.end))
        numbers = [("positional", ("number", v, type(v).__name__)) for v in node.values]
        return ("table", numbers, (node.start, node.end))
    if isinstance(node, TableNode):
        return ("table", [_shape(e) for e in node.entries], (node.start, node.end))
    if isinstance(node, Keyed):
        return ("keyed", node.key.form, node.key.value, (node.key.start, node.key.end), _shape(node.value))
    if isinstance(node, Positional):
        return ("positional", _shape(node.value))
    if isinstance(node, Include):
        return ("include", node.path.value)
    if type(node.value) in (int, float):
        return ("number", node.value, type(node.value).__name__)
    return (type(node).__name__, node.value, (node.start, node.end))


def _read(text: str, shortcuts: bool) -> object:
    from targetcurves.text.parser import parse

    try:
        document = parse(text, shortcuts=shortcuts)
    except ParseError as error:
        return ("refused", [(d.line, d.column, d.span.end if d.span else None, d.message) for d in error.diagnostics])
    return [_shape(entry) for entry in document.entries], [c.text for c in document.comments]


def _both_paths_agree(text: str) -> None:
    from targetcurves.text import lexer

    fast = _read(text, True)
    assert fast == _read(text, False), text
    saved = lexer.HEAD_MIN
    lexer.HEAD_MIN = 1  # every table that starts with numbers takes the NUMBER_HEAD path
    try:
        assert _read(text, True) == fast, text
    finally:
        lexer.HEAD_MIN = saved


@given(documents_with_text())
@example(([], "t = { 1, 2.5, -3, 1e400 }, m = { {0, 1}; {2, 3}, }, h = { 1, 2, 3, x = 1 }"))
@example(([], "t = { .5, 0x10, 1 }, m = { {0, 1}, {} }, e = {}, c = { 1 --[[x]], 2 }"))
@example(([], 's = { "a", "b"; "c" "d", }, e = { "a\\n", "b" }, c = { "a" --c\n "b" }, m = { "a", 1 }'))
@example(([], "n = { 1, 9223372036854775808, -9223372036854775808 }, r = { {1e400, 2}, {3, 18446744073709551616} }"))
def test_the_fast_path_reads_what_the_grammar_alone_reads(case):
    """The speed-only tokens (tables of numbers read by the JSON reader) give the very tree,
    spans included, that the grammar's own tokens give; the plain path makes none of them."""
    _, text = case
    _both_paths_agree(text)


@given(mutated())
@example("t = { 1, 2 3 }")
@example("t = { {1, 2}, {3 4} }")
@example("t = { 1, 2, }, u = { 1,, 2 }")
@example('s = { "a",, "b" }, t = { , "a" }, u = { "a" "b }')
@example('a = 1\nb u{15} c = {1} d = {{1}} e {"s"} f = { "x" "y" ]include= 1')
@example('["k"] include="v" ["b"] = { {1, 2} {3, 4} } g')
def test_on_broken_text_the_fast_path_and_the_grammar_alone_agree(text):
    """On broken text too: both refuse with the same errors (places and messages), or both
    read the same tree."""
    _both_paths_agree(text)
