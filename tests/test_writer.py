"""The writer: a data model as canonical Targetware text that reads back as the same model."""

import math

import pytest
from hypothesis import given

import targetcurves
from format_strategies import tables
from targetcurves.data.jsonform import loads_json
from targetcurves.data.model import Table
from targetcurves.rewrite.format import FormatOptions, format_text
from targetcurves.rewrite.writer import WriteError, key_text, write_table


@given(tables)
def test_written_tables_read_back_equal(table):
    assert targetcurves.loads(write_table(table)) == table


@given(tables)
def test_written_text_is_already_formatted(table):
    text = write_table(table)
    assert format_text(text) == text


@given(tables)
def test_written_text_with_other_settings_is_formatted_for_those_settings(table):
    text = write_table(table, indent="  ", line_length=40)
    assert format_text(text, options=FormatOptions("  ", 40)) == text
    assert targetcurves.loads(text) == table


def test_integers_and_floats_stay_distinct():
    text = write_table(Table.from_python({"i": 5, "f": 5.0, "z": -0.0, "big": 1e16, "small": 1.5e-7}))
    assert text == "i = 5\nf = 5.0\nz = -0.0\nbig = 1e+16\nsmall = 1.5e-07\n"
    back = targetcurves.loads(text)
    assert type(back["i"]) is int and type(back["f"]) is float and math.copysign(1, back["z"]) < 0


def test_floats_read_back_exactly():
    value = 0.1 + 0.2
    assert targetcurves.loads(write_table(Table.from_python({"x": value})))["x"] == value


def test_the_array_part_is_positional_and_other_keys_are_keyed():
    table = Table.from_python({1: "a", 2: "b", 4: "d", "name": "x"})
    assert write_table(table) == '"a"\n"b"\n[4] = "d"\nname = "x"\n'


def test_positional_nil():
    table = Table.from_python({"points": [1, None, 3]})
    assert write_table(table) == "points = { 1, nil, 3 }\n"
    assert targetcurves.loads(write_table(table)) == table


def test_keys_that_are_not_names_are_quoted():
    assert key_text("speed") == "speed"
    assert key_text("top speed") == '"top speed"'
    assert key_text("nil") == '"nil"' and key_text("true") == '"true"'
    assert key_text("include") == "include"  # a name like any other before `=`
    assert key_text("") == '""' and key_text("2d") == '"2d"'
    assert key_text(-3) == "[-3]"


def test_a_curve_from_json_in_the_canonical_style():
    table = loads_json(
        '{"curve_0": {"pre_behaviour": "cycle", "input": [0.58333301544189453], "output": [0],'
        ' "in_tangent": [[0.58333301544189453, 0]], "interpolation": "bezier"}}'
    )
    assert write_table(table) == (
        "curve_0 =\n"
        "{\n"
        '\tpre_behaviour = "cycle"\n'
        "\tinput = { 0.5833330154418945 }\n"
        "\toutput = { 0 }\n"
        "\tin_tangent =\n"
        "\t{\n"
        "\t\t{ 0.5833330154418945, 0 }\n"
        "\t}\n"
        '\tinterpolation = "bezier"\n'
        "}\n"
    )


def test_top_level_tables_stand_apart_by_a_blank_line():
    table = Table.from_python({"a": 1, "t": {"x": 1}, "u": {"y": 2}, "b": 2})
    assert write_table(table) == "a = 1\n\nt =\n{\n\tx = 1\n}\n\nu =\n{\n\ty = 2\n}\n\nb = 2\n"


def test_the_writer_accepts_numpy_like_numbers():
    class Integral(int):
        pass

    assert write_table(Table.from_python({"n": Integral(3)})) == "n = 3\n"


@pytest.mark.parametrize(
    "value, words",
    [
        ({"x": {"y": [1.0, math.inf]}}, "x.y.2"),
        ({"x": math.nan}, "`x`"),
        ({"muzzle flash": {"y": math.inf}}, '`"muzzle flash".y`'),  # the round-trip spelling
        ({"big": 2**63}, "64 bits"),
        ({"k": None}, "nil under a key"),
        ({"s": "\ud800"}, "surrogate"),
        ({"o": object()}, "object"),
    ],
)
def test_what_targetware_cannot_hold_is_refused_with_its_path(value, words):
    table = Table()
    for key, item in value.items():
        table.set(key, Table.from_python(item) if isinstance(item, (dict, list)) else item)
    with pytest.raises(WriteError, match=words.replace(".", r"\.")):
        write_table(table)


def test_an_empty_table_is_an_empty_file():
    assert write_table(Table()) == ""
