"""The document JSON form and its way back."""

from __future__ import annotations

import json

import pytest

from targetcurves import ParseError, Table, loads
from targetcurves.data.jsonform import decode_key, dumps, encode_key, from_json_value, loads_json, to_json_value


def test_arrays_objects_and_int_keys():
    table = loads("a = { 1, 2 }\nb = { x = 1, [3] = 2, [-1] = 3 }\nc = {}\nd = { 1, nil, 3 }\ne = { [2] = 1 }")
    assert to_json_value(table) == {
        "a": [1, 2],
        "b": {"x": 1, "[3]": 2, "[-1]": 3},
        "c": [],
        "d": [1, None, 3],
        "e": {"[2]": 1},
    }


def test_a_document_with_only_positional_entries_is_an_array():
    assert to_json_value(loads("1 2 { 3 }")) == [1, 2, [3]]
    assert to_json_value(loads("")) == []


def test_ints_and_floats_stay_distinct_in_the_text():
    text = dumps(loads("a = 5\nb = 5.0\nc = { 0, 0.0, -0.0, 1e16 }\nd = { { 1, 2.0 } }"), indent=None)
    assert text == '{"a": 5, "b": 5.0, "c": [0, 0.0, -0.0, 1e+16], "d": [[1, 2.0]]}\n'
    back = loads_json(text)
    assert type(back["a"]) is int and type(back["b"]) is float
    assert back == loads("a = 5\nb = 5.0\nc = { 0, 0.0, -0.0, 1e16 }\nd = { { 1, 2.0 } }")


@pytest.mark.parametrize("key", ["[3]", "[x]", '["a"]', "[", "]", "[]", "[-1]", "plain", ""])
def test_string_keys_that_look_bracketed_survive(key):
    table = Table.from_python({key: 1, 3: 2, "other": 3})
    encoded = to_json_value(table)
    assert loads_json(json.dumps(encoded)) == table
    assert decode_key(encode_key(key)) == key


def test_key_encoding():
    assert encode_key(3) == "[3]" and encode_key(-7) == "[-7]"
    assert encode_key("[3]") == '["[3]"]'
    assert decode_key("[3]") == 3 and decode_key('["[3]"]') == "[3]" and decode_key("x") == "x"


def test_positional_nil_in_an_object_is_null_under_its_integer_key():
    table = loads("t = { nil, x = 1 }")
    assert to_json_value(table) == {"t": {"[1]": None, "x": 1}}
    assert loads_json(dumps(table)) == table


def test_non_finite_numbers_are_refused_with_their_position():
    with pytest.raises(ParseError) as caught:
        to_json_value(loads("a = 1\nb = { 1, -1e400 }\nc = { { 2e999 } }\nd = 1e309"))
    found = [(d.code, d.line, d.column, d.message) for d in caught.value.diagnostics]
    assert found == [
        ("TC004", 2, 10, "the number `-1e400` at `b.2` is not finite and has no JSON form"),
        ("TC004", 3, 9, "the number `2e999` at `c.1.1` is not finite and has no JSON form"),
        ("TC004", 4, 5, "the number `1e309` at `d` is not finite and has no JSON form"),
    ]


def test_non_finite_numbers_of_a_model_made_in_code():
    with pytest.raises(ParseError) as caught:
        to_json_value(Table.from_python({"x": [1.0, float("nan")]}))
    (diagnostic,) = caught.value.diagnostics
    assert "`x.2`" in diagnostic.message and diagnostic.filename == "<data model>"


@pytest.mark.parametrize(
    "value, message",
    [
        ({"a": None}, "$.a: null is only allowed for positional entries (integer keys)"),
        ({"[x": 1, "[y]": 2}, "$: object key '[y]' is neither `[integer]` nor `[\"string\"]`"),
        ({"a": [1, {"b": 2**64}]}, "$.a[2].b: the integer 18446744073709551616 does not fit 64 bits"),
        ({"[18446744073709551616]": 1}, "$: the integer key 18446744073709551616 does not fit 64 bits"),
        (3, "$: a document is a JSON object or array, not int"),
    ],
)
def test_the_way_back_refuses_what_has_no_targetware_form(value, message):
    with pytest.raises(ValueError) as caught:
        from_json_value(value)
    assert str(caught.value) == message


def test_loads_json_reports_json_syntax_errors_with_position():
    with pytest.raises(ValueError) as caught:
        loads_json('{"a": 1,\n "b": }')
    assert str(caught.value).startswith("line 2, column 7:")


def test_example_files_round_trip(examples_dir):
    from targetcurves import load

    for path in sorted(examples_dir.rglob("*.graphics")):
        table = load(path)
        assert loads_json(dumps(table)) == table
