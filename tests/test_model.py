"""The data model: Table's array and hash parts, conversion, strict equality, and the way back
from every value to its position."""

from __future__ import annotations

import pytest
from hypothesis import given

from parse_strategies import documents
from targetcurves import Table, loads
from targetcurves.data.model import same_value


def test_array_part_and_hash_part():
    table = loads('1 2 x = "a" [5] = 5 3')
    assert table.array_length == 3 and not table.is_array
    assert table.keys() == [1, 2, 3, "x", 5]
    assert table.items() == [(1, 1), (2, 2), (3, 3), ("x", "a"), (5, 5)]
    assert table.array() == [1, 2, 3]
    assert table.get(5) == 5 and table.get("missing") is None and table.get("missing", 0) == 0
    assert table[3] == 3 and "x" in table and 4 not in table and len(table) == 5
    with pytest.raises(KeyError):
        table["missing"]


def test_array_grows_into_keys_given_before():
    table = loads("[3] = 3 [2] = 2 1")
    assert table.is_array and table.array() == [1, 2, 3]


def test_removing_from_the_middle_of_the_array_moves_the_rest_to_the_hash_part():
    table = loads("t = { 1, 2, 3, 4, [2] = nil }")["t"]
    assert table.array_length == 1 and table.to_python() == {1: 1, 3: 3, 4: 4}


def test_to_python_lists_and_dicts():
    assert loads("").to_python() == []
    assert loads("a = {} b = { 1, { 2 } } c = { x = { } }").to_python() == {"a": [], "b": [1, [2]], "c": {"x": []}}
    assert loads("t = { [2] = 1 }").to_python() == {"t": {2: 1}}


def test_to_python_gives_fresh_lists():
    table = loads("t = { 1, 2 } m = { { 1 }, { 2 } }")
    plain = table.to_python()
    plain["t"].append(3)
    plain["m"][0].append(9)
    assert table["t"].array() == [1, 2] and table["m"][1].array() == [1]


@given(documents())
def test_from_python_is_the_inverse_of_to_python(document):
    table = Table.from_python(document)
    assert Table.from_python(table.to_python()) == table


def test_strict_equality():
    assert loads("a = 0") != loads("a = 0.0")
    assert loads("a = true") != loads("a = 1")
    assert loads("a = -0.0") != loads("a = 0.0")
    assert loads("a = { 1, 2 }") == loads("a = {1;2;}")
    assert loads("x = 1 y = 2") == loads("y = 2 x = 1")  # the order of keys is no difference
    assert same_value(float("nan"), float("nan")) and not same_value(1, 1.0)
    assert (loads("") == 3) is False


def test_tables_are_not_hashable():
    with pytest.raises(TypeError):
        hash(Table())


def test_keys_must_be_int_or_str():
    with pytest.raises(TypeError):
        Table.from_python({1.5: 1})
    with pytest.raises(TypeError):
        Table.from_python({True: 1})


def test_spans_of_keys_values_and_entries():
    table = loads('speed = 12\n"quoted" = { 1, 2 }\n[7] = true\n"pos"')
    assert table.key_span("speed").text == "speed" and table.value_span("speed").text == "12"
    assert table.key_span("quoted").text == '"quoted"'
    assert table.value_span("quoted").text == "{ 1, 2 }"
    assert table.key_span(7).text == "[7]" and table.value_text(7) == "true"
    assert table.key_span(1).text == '"pos"'  # a positional entry: its value
    assert table.entry("speed").span.text == "speed = 12"
    assert table.entry_span(7).text == "[7] = true"
    assert table.value_span("missing") is None and table.entry("missing") is None
    span = table.value_span("quoted")
    assert (span.line, span.column, span.end_line, span.end_column) == (2, 12, 2, 20)


def test_spans_inside_number_tokens():
    table = loads("m = {\n  { 1, 2 },\n  { 3, 4.5 }\n}\nv = { 0x10, 7 }")
    m = table["m"]
    assert m.span.text.startswith("{\n") and m[2].span.text == "{ 3, 4.5 }"
    assert m.value_span(2).text == "{ 3, 4.5 }" and m[2].value_span(2).text == "4.5"
    assert (m[2].value_span(2).line, m[2].value_span(2).column) == (3, 8)
    assert m.entry(1) is None  # no syntax entry for a number read as part of one token
    assert table["v"].value_text(1) == "0x10"


def test_spans_of_a_long_leading_run_of_numbers(monkeypatch):
    from targetcurves.text import lexer

    monkeypatch.setattr(lexer, "HEAD_MIN", 1)
    table = loads('t = { 1, 2.50, 3, "x", 5 }')["t"]
    assert table.array() == [1, 2.5, 3, "x", 5]
    assert [table.value_text(i) for i in range(1, 6)] == ["1", "2.50", "3", '"x"', "5"]
    assert table.value_span(2).column == 10
    assert table.node.head is not None
    assert [e.value.text for e in table.node.entries] == ["1", "2.50", "3", '"x"', "5"]


def test_a_table_made_in_code_has_no_spans():
    table = Table.from_python({"a": [1, 2]})
    assert table.span is None and table.value_span("a") is None and table["a"].value_span(1) is None
    assert table.node is None and repr(table) == "<Table 0 array + 1 keys>"


def test_document_table_points_to_the_document():
    table = loads("a = 1", path="x.graphics")
    assert table.span.path == "x.graphics" and table.node.entries[0].key.value == "a"
