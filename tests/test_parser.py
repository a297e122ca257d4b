"""docs/format.md, rule by rule: every accepted form and every rejected one, with the exact position
(line, column) of each error and, where it matters, the wording of its message."""

from __future__ import annotations

import pytest
from hypothesis import given
from hypothesis import strategies as st

from parse_strategies import shows_grammar_names
from targetcurves import ParseError, Table, loads
from targetcurves.text.parser import MAX_DEPTH, numeral_value, parse
from targetcurves.text.syntax import Comment, Keyed, NumberTable, Positional


def data(text):
    return loads(text).to_python()


def errors(text) -> list[tuple[int, int, str]]:
    with pytest.raises(ParseError) as caught:
        loads(text)
    return [(d.line, d.column, d.message) for d in caught.value.diagnostics]


def error(text) -> tuple[int, int, str]:
    found = errors(text)
    assert len(found) == 1, found
    return found[0]


def where(text) -> tuple[int, int]:
    return error(text)[:2]


def same(a, b) -> bool:
    """Strict equality of plain data: 0 is not 0.0, True is not 1."""
    return Table.from_python(a) == Table.from_python(b) if isinstance(a, (list, dict)) else a == b


# ---- separators ------------------------------------------------------------------------------


@pytest.mark.parametrize(
    "text",
    [
        "a = 1\nb = 2",
        "a = 1 b = 2",
        "a = 1, b = 2",
        "a = 1; b = 2",
        "a = 1,\nb = 2;",
        "a = 1\n,b = 2",
        "a = 1 , b = 2 ;",
        "a = 1\tb = 2\n\n\n",
    ],
)
def test_separators_between_entries(text):
    assert data(text) == {"a": 1, "b": 2}


@pytest.mark.parametrize("inner", ["1, 2, 3", "1; 2; 3", "1 2 3", "1,2;3", "1, 2, 3,", "1; 2; 3;", "\n1\n2\n3\n"])
def test_separators_in_tables(inner):
    assert data("x = {" + inner + "}")["x"] == [1, 2, 3]
    assert data("x = { a = 1 " + inner.replace("1", "'").replace("'", "4") + " }")["x"]["a"] == 1


def test_trailing_separator_at_end_of_file_and_before_brace():
    assert data("a = 1,") == {"a": 1}
    assert data("a = 1;\n") == {"a": 1}
    assert data("t = { x = 1, }") == {"t": {"x": 1}}
    assert data("t = { {1, 2}, {3, 4}, }") == {"t": [[1, 2], [3, 4]]}


@pytest.mark.parametrize(
    "text, position",
    [
        ("a = 1,, b = 2", (1, 7)),
        ("a = 1;; b = 2", (1, 7)),
        ("a = 1,; b = 2", (1, 7)),
        ("a = 1, ,b = 2", (1, 8)),
        ("a = 1,\n,b = 2", (2, 1)),
        ("x = {1,, 2}", (1, 8)),
        ("x = {1, 2,,}", (1, 11)),
    ],
)
def test_two_separators_in_a_row(text, position):
    line, column, message = error(text)
    assert (line, column) == position
    assert message == "two separators in a row: write one `,` or `;` between entries"


@pytest.mark.parametrize(
    "text, position",
    [
        (", a = 1", (1, 1)),
        ("; a = 1", (1, 1)),
        ("x = {, 1}", (1, 6)),
        ("x = {\n  ; a = 1 }", (2, 3)),
        ("x = {,}", (1, 6)),
    ],
)
def test_leading_separator(text, position):
    line, column, message = error(text)
    assert (line, column) == position
    assert message.endswith("a separator must follow an entry")


def test_separator_alone():
    assert error(",") == (1, 1, "unexpected `,`: a separator must follow an entry")


# ---- comments --------------------------------------------------------------------------------


def test_line_comments():
    assert data("-- first\na = 1 -- after\n-- last") == {"a": 1}
    assert data("a = 1 --no newline at the end") == {"a": 1}
    assert data("x = { 1, -- one\n 2 }") == {"x": [1, 2]}
    assert data("a -- between\n= -- again\n 1") == {"a": 1}


@pytest.mark.parametrize(
    "comment",
    [
        "--[[ long ]]",
        "--[[ over\nseveral\nlines ]]",
        "--[==[ holds ]] and ]=] ]==]",
        "--[=[ a ]=]",
        "--[[]]",
        "--[[ -- nested line comment ]]",
    ],
)
def test_long_comments(comment):
    assert data(f"a = 1 {comment} b = 2") == {"a": 1, "b": 2}


def test_bracket_that_is_not_a_long_comment_is_a_line_comment():
    assert data("--[ not long\na = 1") == {"a": 1}
    assert data("--[= not long either\na = 1") == {"a": 1}


def test_long_comment_keeps_line_numbers():
    assert where("--[[ one\ntwo\nthree ]] a = +1") == (3, 14)


@pytest.mark.parametrize(
    "text, position",
    [("--[[ never closed", (1, 1)), ("a = 1\n  --[==[ closed at the wrong level ]] ]=]\nb = 2", (2, 3))],
)
def test_unfinished_long_comment(text, position):
    line, column, message = error(text)
    assert (line, column) == position
    assert message.startswith("unfinished long comment")


def test_comments_are_kept_with_their_spans():
    document = parse("-- head\na = 1 --[[ long\n]] b = 2 -- tail")
    assert [c.text for c in document.comments] == ["-- head", "--[[ long\n]]", "-- tail"]
    assert [(c.span.line, c.span.column) for c in document.comments] == [(1, 1), (2, 7), (3, 10)]
    assert [c.is_long for c in document.comments] == [False, True, False]
    assert all(isinstance(c, Comment) for c in document.comments)


# ---- keys ------------------------------------------------------------------------------------


def test_key_forms():
    text = 'name = 1\n"quoted key" = 2\n["bracket key"] = 3\n[12] = 4\n[0x10] = 5\n[-3] = 6\n_x9 = 7'
    assert data(text) == {"name": 1, "quoted key": 2, "bracket key": 3, 12: 4, 16: 5, -3: 6, "_x9": 7}


def test_string_keys_are_not_numbers():
    table = loads('["3"] = "s" [3] = "i"')
    assert table["3"] == "s" and table[3] == "i"


def test_quoted_keys_resolve_escapes():
    assert data('"a\\tb" = 1 ["\\u{41}"] = 2') == {"a\tb": 1, "A": 2}


def test_include_is_a_name_when_followed_by_equals():
    assert data("include = 3") == {"include": 3}
    assert data("t = { include = { 1 } }") == {"t": {"include": [1]}}


@pytest.mark.parametrize("word", ["true", "false", "nil"])
def test_reserved_words_must_be_quoted_as_keys(word):
    assert error(f"a = 1\n  {word} = 2") == (
        2,
        3,
        f'`{word}` is a reserved word: quote it to use it as a key (`"{word}" = ...`)',
    )
    assert data(f'"{word}" = 2') == {word: 2}
    assert data(f'["{word}"] = 2') == {word: 2}


@pytest.mark.parametrize("key", ["1.5", "1e2", "0.0", ".5"])
def test_float_bracket_keys_are_refused(key):
    assert error(f"a = 1\nt = {{ [{key}] = 1 }}") == (
        2,
        8,
        f"a bracket key must be a string or an integer, not `{key}`",
    )


@pytest.mark.parametrize(
    "text, position, fragment",
    [
        ("[x] = 1", (1, 2), "a bracket key must be a string or an integer"),
        ("[true] = 1", (1, 2), "a bracket key must be a string or an integer"),
        ("[] = 1", (1, 2), "a bracket key must be a string or an integer"),
        ("a = 1 2 = 3", (1, 7), "a number as a key goes in brackets: `[2] = ...`"),
        ("a b = 1", (1, 3), "expected `=` after key `a`, found name `b`"),
        ("a.b = 1", (1, 2), "a name cannot contain `.`"),
        ("= 1", (1, 1), "expected an entry or end of file, found `=`"),
        ("a = = 1", (1, 5), "expected a value after `=`, found `=`"),
        ("a = [1]", (1, 5), "tables are written with braces"),
        ("a =", (1, 4), "expected a value after `=`, found end of file"),
    ],
)
def test_malformed_keys_and_entries(text, position, fragment):
    line, column, message = error(text)
    assert (line, column) == position
    assert fragment in message


# ---- numerals --------------------------------------------------------------------------------


@pytest.mark.parametrize(
    "numeral, value",
    [
        ("0", 0),
        ("12", 12),
        ("-7", -7),
        ("007", 7),
        ("12.", 12.0),
        ("5.", 5.0),
        (".5", 0.5),
        ("-.5", -0.5),
        ("0.0", 0.0),
        ("-0.0", -0.0),
        ("1e3", 1000.0),
        ("1E3", 1000.0),
        ("1e-3", 0.001),
        ("2.5E+4", 25000.0),
        ("0x1F", 31),
        ("0X1f", 31),
        ("-0x10", -16),
        ("0x7fffffffffffffff", 2**63 - 1),
        ("0xffffffffffffffff", -1),  # hex wraps around (Lua 5.4)
        ("0x10000000000000000", 0),
        ("9223372036854775807", 2**63 - 1),
        ("9223372036854775808", 9.223372036854776e18),  # beyond int64: a float (Lua 5.4)
        ("-9223372036854775807", -(2**63) + 1),
        ("-9223372036854775808", -9.223372036854776e18),  # minus applies to a float
        ("123456789012345678901234567890", 1.2345678901234568e29),
        ("0.66666666666666674", 0.66666666666666674),
        ("1e400", float("inf")),
    ],
)
def test_numerals(numeral, value):
    for text in (f"a = {numeral}", f"a = {{ {numeral} }}", f"a = {{ {numeral}, 1 }}", f"a = {{ {{ {numeral} }} }}"):
        got = loads(text)["a"]
        while isinstance(got, Table):
            got = got[1]
        assert type(got) is type(value) and same(got, value), (text, got)
        assert numeral_value(numeral) == value or numeral.endswith("e400")


def test_integers_and_floats_stay_distinct():
    table = loads("a = 0 b = 0.0 c = { 1, 1.0, 1e0 }")
    assert type(table["a"]) is int and type(table["b"]) is float
    assert [type(v) for v in table["c"].array()] == [int, float, float]
    assert loads("a = 0") != loads("a = 0.0")


@pytest.mark.parametrize(
    "numeral",
    [
        "0.1",
        "0.30000000000000004",
        "1.7976931348623157e308",
        "4.9406564584124654e-324",
        "2.2250738585072014e-308",
        "123456789.12345678",
        "-0.66666666666666674",
    ],
)
def test_seventeen_significant_digits_are_exact(numeral):
    assert loads(f"a = {numeral}")["a"] == float(numeral)
    assert loads(f"a = {{ {numeral}, {numeral} }}")["a"].array() == [float(numeral)] * 2


def test_numerals_keep_their_source_text():
    table = loads("a = 1e3\nb = { 0x1F, 5., .5, 1.50 }\nc = { { 2.0, 007 } }")
    assert table.value_text("a") == "1e3"
    assert [table["b"].value_text(i) for i in range(1, 5)] == ["0x1F", "5.", ".5", "1.50"]
    assert [table["c"][1].value_text(i) for i in (1, 2)] == ["2.0", "007"]


def test_numeral_overflowing_to_infinity_is_a_note_not_an_error():
    from targetcurves import Loader

    loaded = Loader().loads("a = 1\nb = 1e400\nc = { 1, -2e999 }\nd = { { 1.5e310 } }")
    assert not loaded.errors
    notes = [(d.code, d.line, d.column, d.message) for d in loaded.notes]
    assert notes == [
        ("TC004", 2, 5, "numeral `1e400` overflows to infinity"),
        ("TC004", 3, 10, "numeral `-2e999` overflows to infinity"),
        ("TC004", 4, 9, "numeral `1.5e310` overflows to infinity"),
    ]
    assert loaded.table["b"] == float("inf") and loaded.table["c"][2] == float("-inf")


def test_two_numbers_with_a_space_are_two_entries():
    assert data("x = { 1 -2 }") == {"x": [1, -2]}
    assert data("1 -2") == [1, -2]


@pytest.mark.parametrize(
    "text, position, message",
    [
        ("a = +1", (1, 5), "a number may not start with `+` (write `1`, not `+1`)"),
        ("a = { 1, +2 }", (1, 10), "a number may not start with `+` (write `1`, not `+1`)"),
        ("a = 1.5.3", (1, 5), "malformed number `1.5.3`"),
        ("a = 12abc", (1, 5), "malformed number `12abc`"),
        ("a = 0x", (1, 5), "malformed number `0x`"),
        ("a = 1e", (1, 5), "malformed number `1e`"),
        ("a = 1e+", (1, 5), "malformed number `1e+`"),
        ("a = 1..2", (1, 5), "malformed number `1..2`"),
        ("a = 1-2", (1, 5), "malformed number `1-2`: there is no arithmetic here; separate numbers with `,`"),
        ("x = { 1, 2-3 }", (1, 10), "malformed number `2-3`: there is no arithmetic here; separate numbers with `,`"),
        ("a = - 1", (1, 5), "`-` must stand directly before a number"),
        ("a = .", (1, 5), "unexpected character `.`"),
    ],
)
def test_malformed_numerals(text, position, message):
    assert error(text) == (*position, message)


# ---- strings ---------------------------------------------------------------------------------


@pytest.mark.parametrize(
    "literal, value",
    [
        ('""', ""),
        ('"plain text"', "plain text"),
        ('"\\t\\n\\r\\"\\\\"', '\t\n\r"\\'),
        ('"\\x41\\x7e\\x00"', "A~\x00"),
        ('"\\u{48}\\u{e9}\\u{1F600}"', "Hé😀"),
        ('"\\u{0000041}"', "A"),
        ('"ünïcödé ✓"', "ünïcödé ✓"),
        ('"tab\tinside"', "tab\tinside"),
        ('"-- not a comment"', "-- not a comment"),
        ('"{ 1, 2 }"', "{ 1, 2 }"),
    ],
)
def test_strings(literal, value):
    assert loads(f"a = {literal}")["a"] == value
    assert loads(f"a = {{ {literal} }}")["a"][1] == value


@pytest.mark.parametrize(
    "text, position, message",
    [
        ('a = "ab\\qc"', (1, 8), "unknown escape `\\q` in a string"),
        ('a = "\\xZZ"', (1, 6), "unknown escape `\\x` in a string (`\\x` takes two hex digits)"),
        ('a = "\\x4"', (1, 6), "unknown escape `\\x` in a string (`\\x` takes two hex digits)"),
        ('a = "\\u41"', (1, 6), "unknown escape `\\u` in a string (write `\\u{XXXX}` with braces)"),
        ('a = "ok"\nb = "\\a"', (2, 6), "unknown escape `\\a` in a string"),
        ('a = "\\u{110000}"', (1, 6), "`\\u{110000}` is not a Unicode character"),
        ('a = "\\u{D800}"', (1, 6), "`\\u{D800}` is not a Unicode character"),
        ("a = 'single'", (1, 5), "strings use double quotes: `\"...\"`, not `'...'`"),
    ],
)
def test_bad_escapes_and_quotes(text, position, message):
    line, column, got = error(text)
    assert (line, column) == position
    assert got.startswith(message)


def test_unknown_escape_lists_the_known_ones():
    assert error('a = "\\q"')[2].endswith('the escapes are \\t \\n \\r \\" \\\\ \\xHH \\u{H...}')


def test_every_bad_escape_of_a_string_is_reported():
    assert [e[:2] for e in errors('a = "\\q and \\w"')] == [(1, 6), (1, 13)]


@pytest.mark.parametrize(
    "text, position",
    [
        ('a = "abc', (1, 5)),
        ('a = "abc\nb = 2', (1, 5)),
        ('x = { "a", "b }', (1, 12)),
        ('a = "ends with backslash\\"', (1, 5)),
    ],
)
def test_unterminated_string(text, position):
    assert (*position, 'unterminated string: a string must end with `"` on the line it starts') in errors(text)


@pytest.mark.parametrize("newline", ["\n", "\r\n", "\r"])
def test_raw_newline_inside_a_string_is_reported_at_the_newline(newline):
    text = f'a = "first{newline}second"{newline}b = 2'
    line, column, message = error(text)
    assert (line, column) == (1, 11)
    assert message.startswith("line break inside a string")


# ---- encodings -------------------------------------------------------------------------------


def test_bom_is_skipped_and_remembered():
    document = parse(b"\xef\xbb\xbfa = +1".replace(b"+", b""))
    assert document.source.has_bom
    assert loads(b"\xef\xbb\xbfa = 1") == loads("a = 1")
    assert loads("\ufeffa = 1") == loads("a = 1")
    assert where(b"\xef\xbb\xbfa = +1") == (1, 5)  # columns count from after the BOM


@pytest.mark.parametrize("newline", ["\n", "\r\n", "\r"])
def test_line_endings_give_the_right_lines(newline):
    text = newline.join(["a = 1", "-- comment", "b = { 1,", "  2 }", "c = +3"])
    assert where(text) == (5, 5)
    assert where(text.encode()) == (5, 5)
    table = loads(text.replace("+", ""))
    assert table.value_span("b").line == 3 and table.value_span("b").end_line == 4


def test_mixed_line_endings():
    assert where("a = 1\r\nb = 2\rc = 3\nd = +4") == (4, 5)


@pytest.mark.parametrize(
    "data, line, column, offset",
    [
        (b'a = "\xff"', 1, 6, 5),
        (b'a = 1\r\n\r\nb = "\xc3"', 3, 6, 14),
        (b'\xef\xbb\xbfa = "\xc3\xa9" b = "\xe2\x82"', 1, 14, 17),
        (b"a = 1\rb = \x80", 2, 5, 10),
    ],
)
def test_invalid_utf8_names_byte_offset_and_line(data, line, column, offset):
    with pytest.raises(ParseError) as caught:
        loads(data)
    (diagnostic,) = caught.value.diagnostics
    assert (diagnostic.line, diagnostic.column) == (line, column)
    assert f"invalid UTF-8 (byte 0x{data[offset]:02x} at byte offset {offset})" in diagnostic.message
    assert "^" in diagnostic.render()


def test_nul_byte():
    with pytest.raises(ParseError) as caught:
        loads(b"a = 1\nb = 2\x00")
    (diagnostic,) = caught.value.diagnostics
    assert (diagnostic.line, diagnostic.column) == (2, 6)
    assert "NUL byte at byte offset 11" in diagnostic.message
    assert "\x00" not in diagnostic.render()  # shown as a visible symbol
    assert where("a = 1\nb = \x00") == (2, 5)


def test_columns_count_characters_not_bytes():
    assert where('a = "éé" b = +1') == (1, 14)
    assert where('a = "😀" b = +1') == (1, 13)


# ---- empty files -----------------------------------------------------------------------------


@pytest.mark.parametrize(
    "text", ["", "   \n\t\n", "-- only a comment", "--[[ long\ncomment ]]\n", "\ufeff", b"\xef\xbb\xbf"]
)
def test_empty_file_is_an_empty_table(text):
    table = loads(text)
    assert len(table) == 0 and table.is_array and table.to_python() == []


# ---- tables and nesting ----------------------------------------------------------------------


def test_tables_nest_with_keyed_and_positional_entries():
    text = 't = {\n  1, x = { 2, { y = 3 } }, "s", [5] = true, false\n}'
    assert data(text) == {"t": {1: 1, 2: "s", 3: False, "x": [2, {"y": 3}], 5: True}}


def test_newline_between_equals_and_brace():
    assert data("a =\n{\n  1\n}") == {"a": [1]}


def test_nesting_up_to_the_limit():
    depth = MAX_DEPTH
    table = loads("a = " + "{" * depth + "}" * depth)
    for _ in range(depth):
        table = table[1] if table.array_length else table["a"]
    assert isinstance(table, Table)


@pytest.mark.parametrize("inner", ["", "1", "1, 2", "{1}", "x = 1"])
def test_nesting_beyond_the_limit_is_an_error_with_position(inner):
    text = "a = 1\nb = " + "{" * (MAX_DEPTH + 1) + inner + "}" * (MAX_DEPTH + 1)
    line, column, message = error(text)
    assert message == f"tables nested deeper than {MAX_DEPTH} levels"
    assert line == 2 and column <= 5 + MAX_DEPTH


def test_very_deep_nesting_is_no_recursion_error():
    text = "{" * 100_000
    line, column, message = error(text)
    assert (line, column) == (1, MAX_DEPTH + 1)


# ---- values ----------------------------------------------------------------------------------


def test_booleans_and_nil():
    assert data("a = true b = false c = { true, false, nil, 1 }") == {
        "a": True,
        "b": False,
        "c": [True, False, None, 1],
    }


def test_key_equals_nil_removes_the_key():
    assert data("a = 1 b = 2 a = nil") == {"b": 2}
    assert data("a = nil") == []
    table = loads("t = { 1, 2, 3, [2] = nil }")["t"]
    assert 2 not in table and table.to_python() == {1: 1, 3: 3}


def test_positional_nil_keeps_its_index():
    table = loads("t = { nil, 2, nil }")["t"]
    assert table.to_python() == [None, 2, None]
    assert table.array_length == 3


def test_later_entry_wins_and_positional_numbering_ignores_bracket_keys():
    assert data("t = { [1] = 'x' }".replace("'", '"'))["t"] == ["x"]
    assert data('t = { [1] = "x", "y" }')["t"] == ["y"]  # the positional entry comes later
    assert data('t = { "y", [1] = "x" }')["t"] == ["x"]
    assert data('t = { [2] = "b", "a" }')["t"] == ["a", "b"]


def test_syntax_tree_keeps_entries_as_written():
    document = parse("a = 1\n2\nb = { 3, 4 }\nc = { x = 1 }")
    kinds = [type(e) for e in document.entries]
    assert kinds == [Keyed, Positional, Keyed, Keyed]
    assert isinstance(document.entries[2].value, NumberTable)
    assert document.entries[0].key.form == "name"
    assert [document.entries[i].span.text for i in range(4)] == ["a = 1", "2", "b = { 3, 4 }", "c = { x = 1 }"]


def test_spans_of_values_inside_number_tables():
    text = "out = {\n  { 0, 1.5, -2 },\n  { 3e1, 4, 5 }\n}"
    table = loads(text)
    span = table["out"][2].value_span(1)
    assert (span.line, span.column, span.end_line, span.end_column, span.text) == (3, 5, 3, 8, "3e1")
    row = table["out"].value_span(1)
    assert (row.line, row.column, row.text) == (2, 3, "{ 0, 1.5, -2 }")
    assert table["out"][1].value_text(3) == "-2"


# ---- several errors, and how they are shown --------------------------------------------------


def test_several_errors_in_one_file_are_all_reported():
    text = 'a = 1\nb = = 2\nc = +3\nd = "x\ne = 1.5.3\nf = { 1,, 2 }\ng = 4\ntrue = 5\nh = {'
    found = errors(text)
    assert [(line, column) for line, column, _ in found] == [(2, 5), (3, 5), (4, 5), (5, 5), (6, 9), (8, 1), (9, 5)]
    assert found[-1][2] == "`{` was never closed: add the `}` that closes this table"


def test_an_error_does_not_echo_on_the_next_line():
    assert [e[:2] for e in errors("a = \nb = 2\nc = 3")] == [(2, 1)]


def test_stray_closing_brace_then_more_entries():
    assert errors("x = { a = 1 }}\ny = 2") == [(1, 14, "unexpected `}`: no table is open here")]


def test_unclosed_table_is_blamed_on_its_brace_and_says_where_the_file_ends():
    with pytest.raises(ParseError) as caught:
        parse("a = {\n  b = { 1, 2 }\n  c = 3\n")
    [found] = caught.value.diagnostics
    assert (found.line, found.column, found.message) == (
        1,
        5,
        "`{` was never closed: add the `}` that closes this table",
    )
    assert found.notes == ("the file ends at line 4, column 1, where 1 table is still open",)


def test_unclosed_table_is_blamed_on_the_table_left_open_not_the_outermost():
    text = 'parts = {\n\t{\n\t\tname = "a"\n\t\trotation = { input = { 0, 1 }, output = { 0, 360 }\n\t}\n\t{\n\t}\n}\n'
    with pytest.raises(ParseError) as caught:
        parse(text)
    [found] = caught.value.diagnostics
    assert (found.line, found.column) == (4, 14)  # `rotation = {`, not `parts = {`
    assert found.notes == (
        "the `}` at line 5, column 2 is indented less than line 4, so it seems to close an outer table: "
        "this one needs its own `}`",
        "the file ends at line 9, column 1, where 1 table is still open",
    )


@st.composite
def _indented_tree(draw, depth=0):
    """A table of numbers and tables written one entry a line, indented by depth."""
    count = draw(st.integers(0, 3))
    return [draw(_indented_tree(depth + 1)) if depth < 3 and draw(st.booleans()) else 1 for _ in range(count)]


def _write_tree(tree, pad, out, braces):
    for i, child in enumerate(tree):
        if child == 1:
            out.append(f"{pad}v{i} = 1\n")
            continue
        out.append(f"{pad}t{i} = ")
        opened = sum(map(len, out))
        out.append("{\n")
        _write_tree(child, pad + "\t", out, braces)
        out.append(pad)
        braces.append((opened, sum(map(len, out))))
        out.append("}\n")


@given(_indented_tree().filter(lambda tree: any(child != 1 for child in tree)), st.data())
def test_the_table_whose_closing_brace_is_removed_is_the_one_blamed(tree, data):
    out: list[str] = []
    braces: list[tuple[int, int]] = []
    _write_tree(tree, "", out, braces)
    text = "".join(out)
    opened, closing = data.draw(st.sampled_from(braces))
    with pytest.raises(ParseError) as caught:
        parse(text[:closing] + text[closing + 1 :])
    found = [d for d in caught.value.diagnostics if d.message.startswith("`{` was never closed")]
    assert [d.span.start for d in found] == [opened]


def test_include_statement_errors():
    assert error("include foo") == (
        1,
        9,
        'expected the file name after `include` (`include "file.graphics"`), found name `foo`',
    )
    assert where("include") == (1, 8)


def test_error_count_is_bounded():
    found = errors("\n".join("a = +1" for _ in range(500)))
    assert 10 <= len(found) <= 60


def test_parse_error_rendering_with_caret():
    with pytest.raises(ParseError) as caught:
        loads("x = 1\nbad = { 1, +2 }\n", path="curves/plane.graphics")
    error = caught.value
    assert isinstance(error, ValueError)
    assert str(error) == "curves/plane.graphics:2:12: TC001 a number may not start with `+` (write `1`, not `+1`)"
    assert error.render() == (
        "curves/plane.graphics:2:12: TC001 a number may not start with `+` (write `1`, not `+1`)\n"
        "  |\n"
        "2 | bad = { 1, +2 }\n"
        "  |            ^"
    )


def test_rendering_marks_the_whole_token():
    with pytest.raises(ParseError) as caught:
        loads("value = 12abc")
    assert caught.value.render().splitlines()[-1] == "  |         ^^^^^"


def test_summary_counts_further_errors():
    with pytest.raises(ParseError) as caught:
        loads("a = +1\nb = +2\nc = +3")
    assert str(caught.value).endswith("(and 2 more)")


@pytest.mark.parametrize(
    "text",
    [
        "a = ",
        "= 1",
        "a b",
        "{",
        "}",
        "[",
        "]",
        "[1",
        "[1]",
        "[1] 2",
        '["a"',
        "a = {",
        "a = {,",
        "a = 1,,",
        "include",
        "include 3",
        "include {",
        "a = include",
        "x = { [1.5] }",
        "t = { a = }",
        "a = ]",
        ";",
        "a = 1 ; ; b",
        "a = { 1 2 = 3 }",
        "true",
        "nil = nil",
        "a = {{1, 2}, {3,}",
        "a = {{1,2}} }",
        '"k"',
        '"k" 1',
        "[true] = 1",
        "a = -",
        "-- x\n{",
        "a = { b = { c = ",
    ],
)
def test_messages_never_show_grammar_names(text):
    try:
        loads(text)
    except ParseError as caught:
        for diagnostic in caught.diagnostics:
            assert not shows_grammar_names(diagnostic.message), diagnostic.message
            assert diagnostic.code == "TC001"
            assert diagnostic.span is not None
    else:
        pass  # some of these are fine (`"k" 1` is two entries): only messages are checked


# ---- a very long line --------------------------------------------------------------------------

_LONG = 20_000_000  # 20 MB keeps the suite fast; bench/parse.py goes to 100 MB by hand


def test_a_very_long_line_of_numbers_parses():
    count = _LONG // 10
    text = "x = {" + ", ".join(["0.12345678"] * count) + "}"
    table = loads(text)
    assert table["x"].array_length == count
    assert table["x"].value_span(count).column == len(text) - 10


def test_an_error_at_the_end_of_a_very_long_line_is_shown_briefly():
    text = "x = {" + ", ".join(["0.12345678"] * (_LONG // 10)) + ", +1}"
    with pytest.raises(ParseError) as caught:
        loads(text)
    (diagnostic,) = caught.value.diagnostics
    assert diagnostic.column == len(text) - 2
    rendered = diagnostic.render()
    assert len(rendered) < 600
    assert rendered.splitlines()[-1].rstrip().endswith("^")


def test_a_very_long_string_parses_and_its_errors_are_shown_briefly():
    body = "x" * _LONG
    assert len(loads(f'a = "{body}"')["a"]) == _LONG
    with pytest.raises(ParseError) as caught:
        loads(f'a = "{body}')
    assert len(caught.value.render()) < 600


# ---- Lark's grammar cache ----------------------------------------------------------------------

_PARSE_IN_A_FRESH_PROCESS = "import targetcurves; print(targetcurves.loads('a = { 1, 2 }').to_python())"


def _fresh_parse(env_changes: dict) -> str:
    import os
    import subprocess
    import sys
    from pathlib import Path

    env = dict(os.environ, **env_changes)
    root = Path(__file__).resolve().parent.parent
    done = subprocess.run(
        [sys.executable, "-c", _PARSE_IN_A_FRESH_PROCESS], capture_output=True, text=True, env=env, cwd=root, timeout=60
    )
    assert done.returncode == 0, done.stderr
    assert done.stderr == ""
    return done.stdout.strip()


def test_grammar_cache_is_written_and_used(tmp_path):
    assert _fresh_parse({"XDG_CACHE_HOME": str(tmp_path)}) == "{'a': [1, 2]}"
    (cache,) = (tmp_path / "targetcurves").glob("*.cache")
    assert cache.stat().st_size > 0
    before = cache.stat().st_mtime_ns
    assert _fresh_parse({"XDG_CACHE_HOME": str(tmp_path)}) == "{'a': [1, 2]}"
    assert cache.stat().st_mtime_ns == before  # read, not rewritten


def test_a_corrupt_grammar_cache_is_rebuilt(tmp_path):
    _fresh_parse({"XDG_CACHE_HOME": str(tmp_path)})
    (cache,) = (tmp_path / "targetcurves").glob("*.cache")
    cache.write_bytes(b"not a pickle at all")
    assert _fresh_parse({"XDG_CACHE_HOME": str(tmp_path)}) == "{'a': [1, 2]}"
    cache.write_bytes(cache.read_bytes()[:40])  # truncated by a concurrent writer
    assert _fresh_parse({"XDG_CACHE_HOME": str(tmp_path)}) == "{'a': [1, 2]}"


@pytest.mark.parametrize("kind", ["missing", "read-only", "a file"])
def test_an_unusable_cache_folder_means_no_cache_not_a_crash(tmp_path, kind):
    import os

    place = tmp_path / "cache"
    if kind == "read-only":
        place.mkdir()
        place.chmod(0o500)
    elif kind == "a file":
        place.write_text("")
    else:
        place = tmp_path / "no" / "such" / "folder"
        tmp_path.chmod(0o500)
    try:
        assert _fresh_parse({"XDG_CACHE_HOME": str(place), "TMPDIR": str(place)}) == "{'a': [1, 2]}"
    finally:
        tmp_path.chmod(0o700)
        if place.is_dir():
            place.chmod(0o700)
    if os.geteuid() != 0 and kind != "a file":  # root may write anywhere
        assert not (place / "targetcurves").exists() or not any((place / "targetcurves").iterdir())


def test_the_garbage_collector_is_left_as_it_was():
    import gc

    assert gc.isenabled()
    loads("a = { 1, 2 }").to_python()
    with pytest.raises(ParseError):
        loads("a = +")
    assert gc.isenabled()
    gc.disable()
    try:
        loads("a = { 1, 2 }").to_python()
        assert not gc.isenabled()
    finally:
        gc.enable()


def test_an_unfinished_last_entry_is_not_reported_again_at_end_of_file():
    # The unterminated string leaves `x =` unfinished: one error, not a second at the end.
    with pytest.raises(ParseError) as raised:
        parse('bad = { 1,, 2 }\nx = "unterminated\n', "a.graphics")
    assert [(d.line, d.column) for d in raised.value.diagnostics] == [(1, 11), (2, 5)]
    # Without an earlier error on its line, a missing last value is still reported.
    with pytest.raises(ParseError) as raised:
        parse("x =\n", "c.graphics")
    assert [(d.line, d.column, d.message) for d in raised.value.diagnostics] == [
        (2, 1, "expected a value after `=`, found end of file")
    ]


@pytest.mark.parametrize("name", ["cycle", "bezier", "constant"])
def test_a_bare_name_as_a_value_suggests_the_quoted_string(name):
    assert errors(f"curve = {{ post_behaviour = {name} }}") == [
        (1, 28, f'expected a value after `=`, found name `{name}`: a string is written in quotes (`"{name}"`)')
    ]


@pytest.mark.parametrize(
    "text",
    [
        "[" * 20_000,
        "}" * 20_000,
        "x = = " * 4_000,
        "k = " * 5_000,
        '{ "a" = = { [ } ] = , ; true nil include 1.5 "s' * 1_000,
        "a = {\n" + "  [ = 1, ] ] }}}\n" * 200 + "}",
    ],
    ids=["runs of [", "runs of }", "= =", "keys with no values", "soup", "a mistake a line"],
)
def test_recovery_does_no_work_per_skipped_token(text, monkeypatch):
    """Panic mode: the parser is copied (to name what was expected, to complete an entry) a
    bounded number of times per reported error, however many tokens the recovery skips."""
    from lark.parsers.lalr_interactive_parser import InteractiveParser

    copies = []
    original = InteractiveParser.copy
    monkeypatch.setattr(InteractiveParser, "copy", lambda self, *a, **k: copies.append(1) or original(self, *a, **k))
    with pytest.raises(ParseError) as raised:
        parse(text)
    errors = len(raised.value.diagnostics)
    assert 1 <= errors <= 50
    assert len(copies) <= 100 * errors, (len(copies), errors)


# ---- what a process keeps for the next one --------------------------------------------------

_FIRST_PARSE = """
import sys
from targetcurves.text import lexer

if sys.argv[1] == "known":
    def refuse(conf):
        raise AssertionError("the order kept beside Lark's cache was not used")
    lexer.lark_order = refuse
from targetcurves import loads

assert loads('a = { "x", "y" }, b = true, c = { 1, 2 }').to_python() == {"a": ["x", "y"], "b": True, "c": [1, 2]}
"""


def test_the_lexers_order_is_kept_beside_larks_cache_and_a_damaged_one_is_learnt_again(tmp_path):
    import os
    import subprocess
    import sys

    environment = {**os.environ, "XDG_CACHE_HOME": str(tmp_path)}

    def first_parse(mode: str) -> None:
        done = subprocess.run(
            [sys.executable, "-c", _FIRST_PARSE, mode], env=environment, capture_output=True, text=True, check=False
        )
        assert done.returncode == 0, done.stderr

    first_parse("learn")
    (kept,) = (tmp_path / "targetcurves").glob("grammar-Lexer-*.order")
    learnt = kept.read_text()
    first_parse("known")  # read, not learnt again
    for damage in ("", "[1, 2]", '[["NO_SUCH_TERMINAL"], {}]', '[["NAME"], {}]', "not json", learnt[:-9]):
        kept.write_text(damage)
        first_parse("learn")
        assert kept.read_text() == learnt  # learnt again, and kept again


def test_the_fast_path_makes_every_shortcut_and_the_plain_path_none():
    """What the property tests compare: the speed-only tokens are made on the fast path only."""
    from targetcurves.core.source import SourceFile
    from targetcurves.text import lexer
    from targetcurves.text.parser import ParseState, _acquire, _release

    text = 'a = { "x", "y" }, b = { 1, 2 }, c = { {1, 2}, {3, 4} }, d = { ' + "1, " * 600 + '"s" }'
    saved = lexer.HEAD_MIN
    lexer.HEAD_MIN = 100
    try:
        kinds = {}
        for lexer_class in (lexer.Lexer, lexer.PlainLexer):
            parser, builder = _acquire(lexer_class)
            try:
                made = parser.parser.lexer.lexer  # (Lark's wrapper around ours)
                kinds[lexer_class] = {token.type for token in made._tokens(ParseState(SourceFile(text)))}
            finally:
                _release(lexer_class, (parser, builder))
    finally:
        lexer.HEAD_MIN = saved
    assert kinds[lexer.PlainLexer] == {"NAME", "EQUAL", "LBRACE", "RBRACE", "STRING", "NUMBER", "SEP"}
    assert kinds[lexer.Lexer] - kinds[lexer.PlainLexer] == lexer.SHORTCUTS
