"""The concrete syntax: every comment attached to exactly one place, and the file printed back
byte for byte from the pieces (`unparse(parse(x)) == x`)."""

from hypothesis import given
from hypothesis import strategies as st

from format_strategies import documents
from targetcurves.text.cst import concrete, has_blank_line, unparse
from targetcurves.text.parser import parse


@given(documents())
def test_unparse_gives_back_the_text(text):
    assert unparse(parse(text)) == text


@given(documents(), st.sampled_from(["utf-8", "utf-8-sig"]))
def test_unparse_gives_back_the_bytes(text, encoding):
    data = text.removeprefix("\ufeff").encode(encoding)
    assert unparse(parse(data)).encode("utf-8") == data


@given(documents())
def test_every_comment_is_attached_once_in_order(text):
    document = parse(text)
    attached = concrete(document).comments()
    assert [(c.start, c.end) for c in attached] == [(c.start, c.end) for c in document.comments]


def test_unparse_of_a_file_in_an_odd_style():
    text = '\ufeff\t-- head  \r\nx={--o\r\n1 ,--t\r\n\r\n--l\r\n2;}\r\n[ --k\r\n 3 ]= --v\r\n4\rinclude--i\n"f" --end'
    assert unparse(parse(text)) == text
    assert unparse(concrete(parse(text))) == text


def _places(text):
    body = concrete(parse(text))
    return body, body.items


def test_leading_and_trailing_comments():
    body, items = _places("-- about a\na = 1 -- after a\n-- about b\nb = 2\n")
    assert [a.comment.text for a in items[0].leading] == ["-- about a"]
    assert [a.comment.text for a in items[0].trailing] == ["-- after a"]
    assert [a.comment.text for a in items[1].leading] == ["-- about b"]
    assert not items[1].trailing and not body.dangling


def test_a_chain_of_comments_on_one_line_trails_the_entry():
    _, items = _places("a = 1, --[[x]] --[[y]] -- z\nb = 2")
    assert [a.comment.text for a in items[0].trailing] == ["--[[x]]", "--[[y]]", "-- z"]
    assert not items[1].leading


def test_a_comment_after_an_own_line_comment_leads_the_next_entry():
    _, items = _places("a = 1\n--[[x]] --[[y]]\nb = 2")
    assert not items[0].trailing
    assert [a.comment.text for a in items[1].leading] == ["--[[x]]", "--[[y]]"]


def test_open_dangling_and_closing_comments_of_a_table():
    _, items = _places("t = { -- open\n  1\n  -- dangling\n} -- closing\n")
    table = items[0].table
    assert [a.comment.text for a in table.open] == ["-- open"]
    assert [a.comment.text for a in table.dangling] == ["-- dangling"]
    assert [a.comment.text for a in items[0].trailing] == ["-- closing"]


def test_the_comment_of_an_empty_table_dangles():
    _, items = _places("t = {\n  -- nothing yet\n}")
    table = items[0].table
    assert not table.items and not table.open
    assert [a.comment.text for a in table.dangling] == ["-- nothing yet"]


def test_comments_inside_an_entry_are_interior():
    _, items = _places('[ --k\n 3 ] = --v\n 4\ninclude --i\n "f"')
    assert [a.comment.text for a in items[0].interior] == ["--k", "--v"]
    assert [a.comment.text for a in items[1].interior] == ["--i"]


def test_comments_at_the_end_of_the_file_dangle():
    body, _ = _places("a = 1\n\n-- the end\n--[[ really ]]")
    assert [a.comment.text for a in body.dangling] == ["-- the end", "--[[ really ]]"]
    assert body.dangling[0].blank_before and not body.dangling[1].blank_before


def test_blank_lines_are_seen_in_every_line_ending():
    for newline in ("\n", "\r\n", "\r"):
        _, items = _places(f"a = 1{newline}{newline}b = 2{newline}c = 3")
        assert [item.blank_before for item in items] == [False, True, False]
    assert not has_blank_line(" \r\n ") and has_blank_line("\r\r") and has_blank_line("\n \t\n")


def test_a_comment_only_file():
    body, items = _places("-- one\n\n--[[ two\n]]\n")
    assert not items and len(body.dangling) == 2
    assert unparse(body) == "-- one\n\n--[[ two\n]]\n"


def test_deep_nesting_does_not_recurse_too_far():
    text = "a = " + "{" * 255 + "1" + "}" * 255 + "\n"
    document = parse(text)
    assert unparse(document) == text
