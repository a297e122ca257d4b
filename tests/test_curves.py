"""Curves in documents: finding and naming them, reading them, and the `eval` / `curves` commands."""

from __future__ import annotations

import json

import pytest
from hypothesis import given
from hypothesis import strategies as st

from targetcurves import loads
from targetcurves.cli import main
from targetcurves.core.diagnostics import ParseError
from targetcurves.curves.reader import (
    CurveError,
    curve_from_table,
    find_curve_tables,
    find_curves,
    format_path,
    parse_path,
    read_curve,
    read_curves,
)
from targetcurves.data.model import Table

DOCUMENT = (
    """\
model = {
  parts = {
    { name = "hull" },
    { rotation = { input = { 0, 1, 2 } output = { {0, 0, 0}, {1, 2, 3}, {2, 4, 6} } post_behaviour = "gradient" } },
  }
}
curve_0 = {
  pre_behavior = "cycle"
  input = { 0, 1 }
  output = { 0, 2 }
  in_tangent = { { 0, 0 }, { 2 / 3, 4 / 3 } }
  out_tangent = { { 1 / 3, 2 / 3 }, { 1, 2 } }
  interpolation = "bezier"
}
broken = { input = { 0, 2, 1 } output = { 0, 1, 2 } }
["muzzle flash"] = { input = { 0, 1, 2 } output = { 5, 6, 7 } interpolation = { "step", "linear", "step" } }
""".replace("4 / 3", "1.3333333333333333")
    .replace("2 / 3", "0.6666666666666666")
    .replace("1 / 3", "0.3333333333333333")
)


@pytest.fixture
def document_file(tmp_path):
    path = tmp_path / "ship.graphics"
    path.write_text(DOCUMENT)
    return path


# ---- dotted paths ---------------------------------------------------------------------------


@pytest.mark.parametrize(
    "keys, text",
    [
        ((), ""),
        (("curve_0",), "curve_0"),
        (("model", "parts", 3, "rotation"), "model.parts.3.rotation"),
        (("fx", "muzzle flash", "scale"), 'fx."muzzle flash".scale'),
        (("3",), '"3"'),  # a string key that looks like a number stays distinct from [3]
        (("a.b",), '"a.b"'),
        ((-1, "true"), "-1.true"),
    ],
)
def test_format_and_parse_path(keys, text):
    assert format_path(keys) == text
    assert parse_path(text) == keys


@given(st.lists(st.one_of(st.integers(-(10**6), 10**6), st.text(max_size=8)), max_size=5))
def test_paths_read_back(keys):
    assert parse_path(format_path(keys)) == tuple(keys)


@pytest.mark.parametrize("text", ["a..b", "a.", "odd key", '"open', "a.b c"])
def test_bad_paths_are_refused(text):
    with pytest.raises(ValueError):
        parse_path(text)


# ---- finding curves -------------------------------------------------------------------------


def test_find_curve_tables_in_document_order():
    table = loads(DOCUMENT)
    assert [path for path, _ in find_curve_tables(table)] == [
        "model.parts.2.rotation",
        "curve_0",
        "broken",
        '"muzzle flash"',
    ]


def test_a_file_that_is_a_curve_has_the_empty_path():
    table = loads("input = { 0, 1 }\noutput = { 0, 1 }\n")
    assert [path for path, _ in find_curve_tables(table)] == [""]


def test_the_search_does_not_descend_into_curves():
    table = loads("c = { input = { 0 } output = { 0 } extra = { input = { 1 } output = { 1 } } }")
    assert [path for path, _ in find_curve_tables(table)] == ["c"]


def test_deep_nesting_needs_no_recursion():
    table = Table.from_python({"input": [0], "output": [1]})
    for _ in range(3000):
        table = _wrap(table)
    assert find_curve_tables(table)[0][0] == ".".join(["x"] * 3000)


def _wrap(inner: Table) -> Table:
    outer = Table()
    outer.set("x", inner)
    return outer


# ---- reading curves -------------------------------------------------------------------------


def test_read_curve_gives_the_normalised_view():
    records = {r.path: r for r in read_curves(loads(DOCUMENT))}
    rotation = records["model.parts.2.rotation"]
    assert rotation.usable and not rotation.is_scalar and rotation.dimension == 3
    assert rotation.input == [0, 1, 2] and rotation.output == [[0, 0, 0], [1, 2, 3], [2, 4, 6]]
    assert (rotation.interpolation, rotation.pre, rotation.post) == ("linear", "constant", "gradient")
    assert rotation.segment_interpolation == ("linear", "linear")

    bezier = records["curve_0"]
    assert bezier.usable and bezier.is_scalar and bezier.dimension == 1
    assert bezier.pre == "cycle" and bezier.pre_key == "pre_behavior" and bezier.post_key is None
    assert [d.code for d in bezier.warnings] == ["TC111"]
    assert bezier.out_tangent == [[0.3333333333333333, 0.6666666666666666], [1, 2]]
    assert bezier.outputs == [[0], [2]]

    flash = records['"muzzle flash"']
    assert flash.interpolation == ["step", "linear", "step"] and flash.segment_interpolation == ("step", "linear")

    broken = records["broken"]
    assert not broken.usable and [d.code for d in broken.errors] == ["TC106"]


def test_curve_from_table_raises_with_the_findings():
    table = loads(DOCUMENT)
    with pytest.raises(CurveError) as caught:
        curve_from_table(table["broken"], "broken")
    assert isinstance(caught.value, ValueError) and isinstance(caught.value, ParseError)
    assert [d.code for d in caught.value.diagnostics] == ["TC106"]
    assert "3 (1) is less than input 2" in str(caught.value)


def test_find_curves_gives_the_usable_curves_evaluated():
    curves = find_curves(loads(DOCUMENT))
    assert list(curves) == ["model.parts.2.rotation", "curve_0", '"muzzle flash"']
    rotation = curves["model.parts.2.rotation"]
    assert rotation(3.0).tolist() == [3.0, 6.0, 9.0]  # gradient after the last point
    assert rotation.name == "model.parts.2.rotation"
    bezier = curves["curve_0"]
    assert bezier(0.5) == pytest.approx(1.0)  # handles at 1/3 and 2/3 of a straight line: linear
    assert bezier(1.5) == 2.0  # post_behaviour: the default, constant
    assert bezier(-0.5) == pytest.approx(1.0)  # pre_behavior "cycle" is read
    assert curves['"muzzle flash"'](0.5) == 5.0


def test_find_curves_is_exported_lazily_by_the_package():
    import targetcurves

    assert targetcurves.find_curves is find_curves


def test_the_wiki_curve_is_usable():
    text = (
        'curve_0 =\n{\npre_behaviour = "cycle"\npost_behaviour = "cycle"\ninput = { 0.58333301544189453 }\noutput = { 0 }\n'
        'in_tangent =\n{\n{ 0.58333301544189453, 0 }\n}\nout_tangent =\n{\n{ 0.58333301544189453, 0 }\n}\ninterpolation = "bezier"\n}\n'
    )
    curve = find_curves(loads(text))["curve_0"]
    assert curve(-4.0) == 0.0 and curve(7.5) == 0.0


def test_a_table_that_is_not_a_curve():
    record = read_curve(Table.from_python({"name": "x"}), "x")
    assert [d.code for d in record.errors] == ["TC110", "TC110"]
    with pytest.raises(CurveError):
        record.to_curve()


def test_records_keep_what_they_could_read_from_unusable_curves():
    record = read_curve(loads('c = { input = { 0, "1" } output = { 0, 1 } interpolation = 3 }')["c"], "c")
    assert not record.usable and record.input == [0, "1"] and record.interpolation == "linear"


# ---- the `curves` command -------------------------------------------------------------------


def test_curves_command_lists_every_curve(document_file, capsys):
    assert main(["curves", str(document_file)]) == 1  # a curve is unusable (TC106)
    lines = capsys.readouterr().out.splitlines()
    assert lines[0].split() == ["CURVE", "POINTS", "DIM", "INTERPOLATION", "PRE", "POST", "STATUS"]
    assert lines[1].split() == ["model.parts.2.rotation", "3", "3", "linear", "constant", "gradient", "ok"]
    assert lines[2].split()[:6] == ["curve_0", "2", "1", "bezier", "cycle", "constant"]
    assert "warnings: TC111" in lines[2]
    assert lines[3].split()[-2:] == ["unusable:", "TC106"]
    assert "mixed (linear, step)" in lines[4]


def test_curves_command_json(document_file, capsys):
    assert main(["curves", str(document_file), "--format", "json"]) == 1  # a curve is unusable (TC106)
    entries = json.loads(capsys.readouterr().out)
    assert [e["curve"] for e in entries] == ["model.parts.2.rotation", "curve_0", "broken", '"muzzle flash"']
    assert entries[0]["dimension"] == 3 and entries[0]["usable"] is True
    assert entries[2]["findings"][0]["code"] == "TC106" and entries[2]["findings"][0]["location"] == {
        "row": 15,
        "column": 28,
    }


def test_curves_command_on_a_file_that_does_not_parse(tmp_path, capsys):
    path = tmp_path / "bad.graphics"
    path.write_text("c = { input = { 0,, 1 } }\n")
    assert main(["curves", str(path)]) == 1  # TC001
    assert "bad.graphics:1:19: TC001" in capsys.readouterr().err


# ---- the `eval` command ---------------------------------------------------------------------


def test_eval_json(document_file, capsys):
    assert (
        main(["eval", str(document_file), "--curve", "model.parts.2.rotation", "--at", "0.5", "3", "--format", "json"])
        == 0
    )
    assert json.loads(capsys.readouterr().out) == {
        "curve": "model.parts.2.rotation",
        "input": [0.5, 3.0],
        "output": [[0.5, 1.0, 1.5], [3.0, 6.0, 9.0]],
    }


def test_eval_range_csv_on_a_quoted_name(document_file, capsys):
    assert (
        main(
            [
                "eval",
                str(document_file),
                "--curve",
                '"muzzle flash"',
                "--range",
                "0",
                "2",
                "--samples",
                "5",
                "--format",
                "csv",
            ]
        )
        == 0
    )
    assert capsys.readouterr().out.splitlines() == [
        "input,output",
        "0.0,5.0",
        "0.5,5.0",
        "1.0,6.0",
        "1.5,6.5",
        "2.0,7.0",
    ]


def test_eval_takes_negative_numbers_in_any_form(document_file, capsys):
    assert (
        main(["eval", str(document_file), "--curve", '"muzzle flash"', "--at", "-1e3", "-.5", "-2", "--format", "json"])
        == 0
    )
    assert json.loads(capsys.readouterr().out)["input"] == [-1000.0, -0.5, -2.0]


def test_eval_table_of_a_3d_curve(document_file, capsys):
    assert main(["eval", str(document_file), "--curve", "model.parts.2.rotation", "--at", "1"]) == 0
    lines = capsys.readouterr().out.splitlines()
    assert lines[0].split() == ["input", "output_1", "output_2", "output_3"]
    assert lines[1].split() == ["1.0", "1.0", "2.0", "3.0"]


def test_eval_warns_but_evaluates(document_file, capsys):
    assert main(["eval", str(document_file), "--curve", "curve_0", "--at", "0.25", "--format", "json"]) == 0
    captured = capsys.readouterr()
    assert json.loads(captured.out)["output"] == [pytest.approx(0.5)]
    assert "TC111" in captured.err


def test_eval_an_unusable_curve_prints_its_findings(document_file, capsys):
    assert main(["eval", str(document_file), "--curve", "broken", "--at", "1"]) == 1
    captured = capsys.readouterr()
    assert captured.out == ""
    assert "cannot be evaluated" in captured.err and "ship.graphics:15:28: TC106" in captured.err


def test_eval_an_unknown_curve_lists_the_curves(document_file, capsys):
    assert main(["eval", str(document_file), "--curve", "curve0", "--at", "1"]) == 2
    err = capsys.readouterr().err
    assert "no curve `curve0`" in err and "did you mean `curve_0`" in err
    assert 'model.parts.2.rotation, curve_0, broken, "muzzle flash"' in err


def test_eval_without_a_name_needs_a_single_curve(document_file, tmp_path, capsys):
    assert main(["eval", str(document_file), "--at", "1"]) == 2
    assert "has 4 curves; choose one with --curve" in capsys.readouterr().err
    single = tmp_path / "one.curve"
    single.write_text("input = { 0, 1 }\noutput = { 0, 10 }\n")
    assert main(["eval", str(single), "--at", "0.5", "--format", "json"]) == 0
    assert json.loads(capsys.readouterr().out) == {"curve": "", "input": [0.5], "output": [5.0]}


def test_eval_usage_errors(document_file, tmp_path, capsys):
    assert main(["eval", str(document_file), "--curve", "curve_0", "--at", "nan"]) == 2
    assert main(["eval", str(document_file), "--curve", "curve_0", "--range", "0", "1", "--samples", "0"]) == 2
    with pytest.raises(SystemExit) as caught:  # neither --at nor --range: argparse says so
        main(["eval", str(document_file), "--curve", "curve_0"])
    assert caught.value.code == 2
    empty = tmp_path / "empty.graphics"
    empty.write_text("name = 3\n")
    assert main(["eval", str(empty), "--at", "1"]) == 1  # as `curves` and `plot` say it
    assert f"{empty}: no curves (a curve is a table with `input` or `output`)" in capsys.readouterr().err
    assert main(["eval", str(tmp_path / "absent.graphics"), "--at", "1"]) == 2
