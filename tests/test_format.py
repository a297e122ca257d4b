"""The canonical style: properties over generated documents in any style (with comments in
every position), and the decisions of docs/style.md one by one."""

import itertools
import re

import pytest
from hypothesis import given
from hypothesis import strategies as st

from format_strategies import documents
from targetcurves.core.diagnostics import ParseError
from targetcurves.gate.verify import layout_difference as difference
from targetcurves.gate.verify import verify
from targetcurves.rewrite.format import (
    FormatOptions,
    _pack_items,
    _packer,
    comment_text,
    format_text,
    line_ending,
    quote,
)
from targetcurves.text.parser import parse
from targetcurves.text.syntax import NumberTable

_LONG_COMMENT = re.compile(r"--\[(=*)\[.*?\]\1\]", re.DOTALL)
OPTIONS = st.sampled_from([FormatOptions(), FormatOptions("  ", 30), FormatOptions("\t", 1), FormatOptions("    ", 60)])


def fmt(text, **options) -> str:
    return format_text(text, options=FormatOptions(**options))


# ---- properties ------------------------------------------------------------------------------


@given(documents(), OPTIONS)
def test_formatting_is_idempotent(text, options):
    once = format_text(text, options=options)
    assert format_text(once, options=options) == once


@given(documents(), OPTIONS)
def test_formatting_keeps_the_data_model_and_the_includes(text, options):
    verify(text, format_text(text, options=options), "data")  # the same model and includes


@given(documents(), OPTIONS)
def test_formatting_keeps_every_comment_in_order(text, options):
    before = [comment_text(c) for c in parse(text).comments]
    after = [c.text for c in parse(format_text(text, options=options)).comments]
    if "fmt:" in text:  # inside a `fmt: off` region (or a skipped entry) comments keep everything
        after = [comment_text(c) for c in parse(format_text(text, options=options)).comments]
    # the formatter prints a comment as comment_text gives it (trailing whitespace dropped)
    assert [c.replace("\r\n", "\n").replace("\r", "\n") for c in after] == before


@given(documents(), OPTIONS)
def test_formatting_changes_nothing_but_layout(text, options):
    assert difference(parse(text), parse(format_text(text, options=options))) is None


@given(documents(markers=False), OPTIONS)
def test_formatted_text_is_tidy(text, options):
    result = format_text(text, options=options)
    newline = line_ending(text.removeprefix("\ufeff"))
    assert result.startswith("\ufeff") == text.startswith("\ufeff")
    body = result.removeprefix("\ufeff")
    if not body:
        return
    assert body.endswith(newline) and not body.endswith(newline * 2)
    single_lines = body.replace(newline, "")  # every line ends the way the file's first did
    assert "\n" not in single_lines and "\r" not in single_lines
    # the lines of long comments are theirs: blank lines inside them are no blank lines
    lines = _LONG_COMMENT.sub("--[[]]", body).split(newline)[:-1]
    assert all(line == line.rstrip() for line in lines)
    assert lines[0] != ""
    for previous, line in itertools.pairwise(lines):
        assert not (previous == "" and line == ""), "two blank lines in a row"
        assert not (re.fullmatch(r"\s*\{(?: --.*)?", previous) and line == ""), "a blank line after `{`"
        assert not (previous == "" and line.strip() == "}"), "a blank line before `}`"


@given(
    st.lists(st.sampled_from(["0", "1", "-2.5", "3.14159", "1e-3", "12345678901234567"]), min_size=1, max_size=60),
    st.integers(1, 80),
)
def test_packing_by_regular_expression_matches_packing_item_by_item(items, width):
    joined = ", ".join(items)
    assert _packer(width).findall(joined) == _pack_items(items, width)


# ---- layout decisions --------------------------------------------------------------------------


def test_keyed_entries_one_per_line_and_tables_braced_on_their_own_lines():
    assert fmt('a = 1, b = "x"; c = { d = true }') == 'a = 1\nb = "x"\nc =\n{\n\td = true\n}\n'


def test_short_tables_of_scalars_stay_inline():
    assert fmt("input = {0,0.5;1}") == "input = { 0, 0.5, 1 }\n"
    assert fmt('i = {"step","linear"}') == 'i = { "step", "linear" }\n'
    assert fmt("e = {  }") == "e = {}\n"


def test_a_table_that_reaches_the_line_length_exactly_stays_inline():
    numbers = ", ".join(["1234567"] * 10 + ["12"])
    line = "x = { " + numbers + " }"
    assert len(line) == 100
    assert fmt(line) == line + "\n"
    assert fmt(line.replace("x =", "xy =")) == "xy =\n{\n\t" + numbers + "\n}\n"


def test_long_tables_wrap_in_filled_rows_ending_with_commas():
    text = "x = {" + ", ".join(str(i) for i in range(40)) + "}"
    result = fmt(text, line_length=30)
    rows = result.splitlines()[2:-1]
    assert all(len(row.expandtabs(4)) <= 30 for row in rows)
    assert all(row.endswith(",") for row in rows[:-1]) and not rows[-1].endswith(",")
    assert [n for row in rows for n in re.findall(r"\d+", row)] == [str(i) for i in range(40)]
    # a row takes as many numbers as fit: the next number would not have fitted
    for row, following in itertools.pairwise(rows):
        first = following.strip().split(",")[0]
        assert len((row + " " + first + ",").expandtabs(4)) > 30


def test_wrapped_number_tables_are_still_read_as_one_token():
    result = fmt("x = {" + ", ".join(str(i) for i in range(40)) + "}\nm = {{1,2},{3,4}}", line_length=30)
    document = parse(result)
    assert [type(e.value) for e in document.entries] == [NumberTable, NumberTable]


def test_a_number_longer_than_the_line_stands_alone():
    long = "0.12345678901234567"
    assert fmt(f"x = {{ {long}, {long}, 1 }}", line_length=10) == f"x =\n{{\n\t{long},\n\t{long},\n\t1\n}}\n"


def test_tables_of_tables_put_one_inner_table_per_line():
    assert fmt("o = { {0,0,1}, {0.5,0.5,0.7} }") == "o =\n{\n\t{ 0, 0, 1 }\n\t{ 0.5, 0.5, 0.7 }\n}\n"
    assert fmt("p = { {name='x'} }".replace("'", '"')) == 'p =\n{\n\t{\n\t\tname = "x"\n\t}\n}\n'


def test_indentation_with_spaces():
    assert fmt("a = { b = { c = 1 } }", indent="  ") == "a =\n{\n  b =\n  {\n    c = 1\n  }\n}\n"


def test_a_tab_counts_four_columns_against_the_line_length():
    inner = "x = { 1, 2, 3 }"  # 15 characters; at depth 1 with a tab: 19 columns
    assert fmt("t = { " + inner + " }", line_length=19) == "t =\n{\n\t" + inner + "\n}\n"
    assert fmt("t = { " + inner + " }", line_length=18).count("\n") > 3


def test_numerals_keep_their_text():
    text = "a = { 0x1F, 1e3, .5, 5., -0.0, 00012, 1E400, 12345678901234567890 }\n"
    assert fmt(text) == text


def test_strings_are_written_with_canonical_escapes():
    assert fmt('s = "caf\\u{e9}\\x41\\t\\"q\\"\\\\"') == 's = "caféA\\t\\"q\\"\\\\"\n'
    assert fmt('s = "bell\\x07 zero-width\\u{200B}"') == 's = "bell\\x07 zero-width\\u{200b}"\n'
    assert fmt('s = "tab\there"') == 's = "tab\\there"\n'  # a raw tab in a string
    canonical = 's = "plain, \\"kept\\" as written é"\n'
    assert fmt(canonical) == canonical


def test_quote():
    assert quote('a\nb\r\t"\\') == '"a\\nb\\r\\t\\"\\\\"'
    assert quote("\x00\x7f\xa0\u2028é") == '"\\x00\\x7f\\xa0\\u{2028}é"'


def test_keys_keep_their_form():
    text = '"x" = 1\n["y"] = 2\n[ 3 ] = 3\n"a b" = 4\nname = 5\n[0x10] = 6\n'
    assert fmt(text) == '"x" = 1\n["y"] = 2\n[3] = 3\n"a b" = 4\nname = 5\n[0x10] = 6\n'


def test_a_comment_inside_a_bracket_key_moves_before_the_entry():
    assert fmt("[ --k\n 3 --[[n]] ] = 4") == "--k\n--[[n]]\n[3] = 4\n"


def test_includes_stand_on_their_own_lines():
    assert fmt('include "a"; include"b" x = 1') == 'include "a"\ninclude "b"\nx = 1\n'


def test_blank_lines_between_entries_are_kept_and_collapsed():
    assert fmt("\n\na = 1\n\n\n\nb = 2\nc = 3\n\n") == "a = 1\n\nb = 2\nc = 3\n"
    assert fmt("t = {\n\n a = 1\n\n b = 2\n\n}") == "t =\n{\n\ta = 1\n\n\tb = 2\n}\n"


def test_comment_placement():
    text = "-- lead\na = 1 -- trail\nt = { -- open\n  1, -- one\n  2\n  -- dangling\n} -- close\nk = -- inside\n  2\n"
    assert fmt(text) == (
        "-- lead\na = 1 -- trail\nt =\n{ -- open\n\t1, -- one\n\t2\n\t-- dangling\n} -- close\n-- inside\nk = 2\n"
    )


def test_a_table_with_a_comment_is_never_inline():
    assert fmt("t = { 1, 2 --[[two]] }") == "t =\n{\n\t1, 2 --[[two]]\n}\n"


def test_trailing_whitespace_of_comments_is_dropped_and_long_comments_kept():
    assert fmt("a = 1 -- x  \t\n--[[ one  \n   two ]]\n") == "a = 1 -- x\n--[[ one\n   two ]]\n"


def test_line_endings_and_bom_are_kept():
    assert fmt("\ufeffa = 1\r\nb = {\r\n1}\r\n") == "\ufeffa = 1\r\nb = { 1 }\r\n"
    assert fmt("a = 1\rb = 2") == "a = 1\rb = 2\r"
    assert fmt("--[[x\r\ny]]\na = 1") == "--[[x\r\ny]]\r\na = 1\r\n"  # the first line's ending
    data = "\ufeffa=1\r\n".encode("utf-8")
    assert format_text(data).encode("utf-8") == "\ufeffa = 1\r\n".encode("utf-8")


def test_an_empty_file_stays_empty_and_gets_a_final_newline_otherwise():
    assert fmt("") == "" and fmt(" \n\n\t") == ""
    assert fmt("a = 1") == "a = 1\n"
    assert fmt("-- only a comment") == "-- only a comment\n"


def test_deep_nesting_formats_without_recursion_errors():
    text = "a = " + "{ " * 250 + "1" + " }" * 250
    result = fmt(text)
    assert format_text(result) == result
    assert difference(parse(text), parse(result)) is None


def test_a_file_that_does_not_parse_raises_with_its_diagnostics():
    with pytest.raises(ParseError) as error:
        format_text("a = {\n", "broken.graphics")
    assert "broken.graphics:1:5" in error.value.render()  # the `{` never closed


def test_options_are_checked():
    with pytest.raises(ValueError, match="indent"):
        FormatOptions(indent="\t ")
    with pytest.raises(ValueError, match="line-length"):
        FormatOptions(line_length=0)


# ---- the safety check ------------------------------------------------------------------------


def test_difference_sees_a_changed_numeral_a_lost_comment_and_a_moved_value():
    base = parse("a = { 1, 2.0 } -- c\nb = 2")
    assert difference(base, parse("a = {1,2.0}-- c   \n\nb=2")) is None
    assert "2.00" in difference(base, parse("a = { 1, 2.00 } -- c\nb = 2"))
    assert "comments" in difference(base, parse("a = { 1, 2.0 }\nb = 2"))
    assert difference(base, parse("a = { 1 } -- c\nb = 2, 2.0")) is not None
    assert difference(parse("x = { {1, 2} }"), parse("x = { { 1, 2 } }")) is None
    assert difference(parse("x = { {1, 2} }"), parse("x = { 1, 2 }")) is not None


# ---- regions the formatter leaves alone ---------------------------------------------------------

MESSY = "table = {\n    1,   2,   3,\n    4,   5,   6,\n}\nb  =  2   -- a note   \n"


@given(documents(allow_includes=False, markers=False), documents(allow_includes=False, markers=False), OPTIONS)
def test_a_fmt_off_region_is_kept_byte_for_byte(before, after, options):
    before, after = before.removeprefix("\ufeff"), after.removeprefix("\ufeff")
    if not before.endswith(("\n", "\r")):
        before += "\n"
    text = before + "-- fmt: off\n" + MESSY + "-- fmt: on\n" + after
    once = format_text(text, options=options).replace("\r\n", "\n").replace("\r", "\n")
    assert "-- fmt: off\n" + MESSY + "-- fmt: on" in once
    assert format_text(once, options=options) == once
    verify(text, once, "data")


def test_fmt_off_inside_a_table_runs_to_its_end_without_fmt_on():
    text = "f = {\n  -- fmt: off\n  g    = { 1,2 },\n  h    = 3\n}\ni={1,2}\n"
    assert fmt(text) == "f =\n{\n  -- fmt: off\n  g    = { 1,2 },\n  h    = 3\n}\ni = { 1, 2 }\n"


def test_fmt_skip_keeps_one_entry_as_written():
    text = "a={1,2}\ni = { 1,   2 } -- fmt: skip\nj={3}\n"
    assert fmt(text) == "a = { 1, 2 }\ni = { 1,   2 } -- fmt: skip\nj = { 3 }\n"
    nested = "t = {\n  i = {1,   2} -- fmt: skip\n}\n"
    assert fmt(nested) == "t =\n{\n\ti = {1,   2} -- fmt: skip\n}\n"


def test_a_marker_after_an_entry_on_its_line_is_only_a_comment():
    assert fmt("a={1,2} -- fmt: off\nb  =  2\n") == "a = { 1, 2 } -- fmt: off\nb = 2\n"


def test_regions_keep_crlf_files_crlf():
    text = "a={1,2}\r\n-- fmt: off\r\nb  =  2\r\n-- fmt: on\r\nc  = 3\r\n"
    assert fmt(text) == "a = { 1, 2 }\r\n-- fmt: off\r\nb  =  2\r\n-- fmt: on\r\nc = 3\r\n"
