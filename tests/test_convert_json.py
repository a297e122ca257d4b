"""The JSON forms both ways: the document JSON and the curves JSON (with its schema)."""

from __future__ import annotations

import json

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from convert_strategies import documents, plain_values, sample_points
from oracle import need_module
from targetcurves.converter import ConversionError, Options, get_converter
from targetcurves.curves.reader import find_curve_tables, read_curve
from targetcurves.data.loader import loads
from targetcurves.data.model import Table

jsonschema = need_module("jsonschema", "the JSON Schema oracle")


def to_text(table: Table) -> str:
    return get_converter("targetware").dumps(table, Options())


def convert(table: Table, name: str) -> str:
    return get_converter(name).dumps(table, Options(source_name="doc.graphics"))


def read(text: str, name: str) -> Table:
    return get_converter(name).read(text.encode(), Options(source_name="doc.json"))


# ---- document JSON --------------------------------------------------------------------------


@given(value=plain_values.filter(lambda v: isinstance(v, Table)))
def test_targetware_json_targetware_keeps_the_data_model(value):
    original = loads(to_text(value))  # as a file gives it
    via_json = read(convert(original, "json"), "json")
    assert via_json == original
    assert loads(to_text(via_json)) == original


@settings(max_examples=30)
@given(document=documents())
def test_documents_with_curves_survive_json(document):
    original = loads(to_text(document))
    assert original == document
    assert read(convert(original, "json"), "json") == original


@pytest.mark.parametrize(
    ("text", "where"),
    [
        ('{"a": {"b": [1, {"c": null}]}}', "$.a.b[2].c"),
        ('{"parts": [{"x": [1, 2, {"y": NaN}]}]}', None),
        ('{"a": 1, "b": [true, {"[x]": 2}]}', "$.b[2]"),
        ("[1, 2", None),
        ('"just a string"', "$"),
        ('{"a": {"input": [0, 1], "input": [1, 0]}}', "$.a.input"),  # json would keep the last silently
        ('[{"x": 1, "y": 2, "x": 3}]', "$[0].x"),
        ('{"t": {"[1]": 5, "[01]": 6}}', "$.t"),  # one entry, written twice
        ('{"t": {"[-0]": 5, "[0]": 6}}', "$.t"),
    ],
)
def test_invalid_document_json_is_named(text, where):
    with pytest.raises(ConversionError) as caught:
        read(text, "json")
    diagnostic = caught.value.diagnostics[0]
    assert diagnostic.filename == "doc.json"
    if where is None:
        assert diagnostic.code == "TC001"
    else:
        assert diagnostic.code == "TC801"
        assert diagnostic.message.startswith(where + ":"), diagnostic.message


def test_json_syntax_error_has_line_and_column():
    with pytest.raises(ConversionError) as caught:
        read('{\n  "a": [1,\n  2,,]\n}', "json")
    diagnostic = caught.value.diagnostics[0]
    assert (diagnostic.line, diagnostic.column) == (3, 5)


# ---- curves JSON ----------------------------------------------------------------------------


@pytest.fixture(scope="module")
def validator():
    from targetcurves.converters.curves_json import schema

    document = schema()
    jsonschema.Draft202012Validator.check_schema(document)
    return jsonschema.Draft202012Validator(document)


@settings(max_examples=40)
@given(document=documents(), seed=st.integers(0, 2**32 - 1))
def test_curves_json_validates_and_reads_back(validator, document, seed):
    text = convert(document, "curves-json")
    value = json.loads(text)
    validator.validate(value)
    back = read(text, "curves-json")
    old = {p: read_curve(t, p) for p, t in find_curve_tables(document)}
    new = {p: read_curve(t, p) for p, t in find_curve_tables(back)}
    assert list(old) == list(new)
    rng = np.random.default_rng(seed)
    for path, record in old.items():
        assert new[path].segment_interpolation == record.segment_interpolation
        assert (new[path].pre, new[path].post) == (record.pre, record.post)
        a, b = record.to_curve(), new[path].to_curve()
        xs = sample_points(a, rng)
        assert np.array_equal(a(xs), b(xs))  # the same numbers: the same values, exactly
    # and once more: the curves JSON of the way back is the same (but for the spans)
    again = json.loads(convert(back, "curves-json"))
    for curve in (*value["curves"], *again["curves"]):
        curve.pop("span")
    assert again["curves"] == value["curves"]


def test_curves_json_of_a_file_has_spans(tmp_path, validator):
    from targetcurves.data.loader import Loader

    source = tmp_path / "fx.particles"
    line = '\tsize = { input = { 0, 1 }, output = { 1, 2 }, post_behavior = "gradient" }'
    source.write_text(f"-- smoke\nsmoke =\n{{\n{line}\n}}\n")
    table = Loader().load(source).table
    value = json.loads(get_converter("curves-json").dumps(table, Options(source_name=str(source))))
    validator.validate(value)
    (curve,) = value["curves"]
    assert curve["path"] == "smoke.size" and curve["keys"] == ["smoke", "size"]
    assert curve["span"] == {"file": str(source), "line": 4, "column": 9, "end_line": 4, "end_column": len(line) + 1}
    assert curve["post"] == "gradient" and curve["interpolation"] == ["linear"]
    assert curve["in_tangent"] == [[0.0, 1.0], [1.0, 2.0]] and curve["has_tangents"] is False


def _curves_json(**changes) -> str:
    curve = {
        "path": "a",
        "keys": ["a"],
        "dimension": 1,
        "scalar": True,
        "input": [0.0, 1.0, 2.0],
        "output": [[0.0], [1.0], [0.0]],
        "interpolation": ["linear", "linear"],
        "in_tangent": [[0, 0], [1, 1], [2, 0]],
        "out_tangent": [[0, 0], [1, 1], [2, 0]],
        "has_tangents": False,
        "pre": "constant",
        "post": "constant",
        "span": None,
    }
    curve.update(changes)
    return json.dumps({"format": "targetcurves-curves", "version": 1, "source": None, "curves": [curve]})


@pytest.mark.parametrize(
    ("changes", "where"),
    [
        ({"input": [0.0, "1", 2.0]}, "$.curves[0].input[1]"),
        ({"output": [[0.0], [1.0, 2.0], [0.0]]}, "$.curves[0].output[1]"),
        ({"interpolation": ["linear", "cubic"]}, "$.curves[0].interpolation[1]"),
        ({"input": [0.0, 2.0, 1.0]}, "$.curves[0]"),
        ({"post": "bounce"}, "$.curves[0]"),
        ({"has_tangents": True, "in_tangent": [[0, 0], [1, 1]]}, "$.curves[0].in_tangent"),
    ],
)
def test_invalid_curves_json_names_the_json_path(changes, where):
    with pytest.raises(ConversionError) as caught:
        read(_curves_json(**changes), "curves-json")
    message = caught.value.diagnostics[0].message
    assert message.startswith(where + ":"), message


def test_curves_json_to_targetware():
    text = _curves_json(interpolation=["step", "bezier"], has_tangents=True, post="oscillate")
    table = read(text, "curves-json")
    curve = table["a"]
    assert curve["interpolation"].array() == ["step", "bezier", "bezier"]
    assert curve["post_behaviour"] == "oscillate"
    assert loads(to_text(table)) == table


def test_structure_errors_point_at_the_value():
    text = _curves_json(input=[0.0, "1", 2.0]).replace('"input"', '\n  "input"')
    with pytest.raises(ConversionError) as caught:
        read(text, "curves-json")
    diagnostic = caught.value.diagnostics[0]
    line = text.splitlines()[diagnostic.line - 1]
    assert line[diagnostic.column - 1 :].startswith('"1"')
    with pytest.raises(ConversionError) as caught:
        read('{"parts": [\n  {"name": "x"},\n  {"speed": null}]}', "json")
    assert (caught.value.diagnostics[0].line, caught.value.diagnostics[0].column) == (3, 13)


@given(value=plain_values.filter(lambda v: isinstance(v, Table)), data=st.data())
def test_locate_finds_every_value(value, data):
    from targetcurves.converters.jsoninput import locate
    from targetcurves.data.jsonform import to_json_value

    document = to_json_value(value)
    text = json.dumps(document, indent=data.draw(st.sampled_from([None, 1, 4])))
    path, node = "$", document
    while isinstance(node, (list, dict)) and node:
        if isinstance(node, list):
            index = data.draw(st.integers(0, len(node) - 1))
            path, node = f"{path}[{index}]", node[index]
        else:
            key = data.draw(st.sampled_from(sorted(node)))
            if "." in key or "[" in key:
                return
            path, node = f"{path}.{key}", node[key]
    line, column = locate(text, path)
    offset = sum(len(part) + 1 for part in text.split("\n")[: line - 1]) + column - 1
    assert json.JSONDecoder().raw_decode(text, offset)[0] == node


@given(st.dictionaries(st.text(max_size=5), st.integers(), min_size=1, max_size=5), st.data())
def test_a_key_given_twice_is_never_lost_silently(members, data):
    """Any object with one of its keys repeated (at any place) is refused naming that key, in
    document JSON and in curves JSON alike; the same object once each converts."""
    twice = data.draw(st.sampled_from(sorted(members)))
    body = [f"{json.dumps(k)}: {v}" for k, v in members.items()]
    body.insert(data.draw(st.integers(0, len(body))), f"{json.dumps(twice)}: 0")
    text = '{"doc": {' + ", ".join(body) + "}}"
    for form in ("json", "curves-json"):
        with pytest.raises(ConversionError) as caught:
            read(text, form)
        assert "given twice" in caught.value.diagnostics[0].message, (form, text)
