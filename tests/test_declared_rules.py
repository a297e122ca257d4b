"""lint checks what the project declares its curves mean (issue 22, docs/schema.md): TC118
declared-dimension (error), TC119 output-out-of-range (warning; at the points and, on Bezier
segments, at the extremes found exactly: the evaluator is the oracle), TC903
unused-declaration (a whole-project run); each finding names the curve and the declaration's
file and line."""

from __future__ import annotations

import math
import re
import tomllib

import numpy as np
import pytest
from hypothesis import HealthCheck, assume, given, settings
from hypothesis import strategies as st

from lint_support import lint, write
from targetcurves import Curve
from targetcurves.data.loader import Loader
from targetcurves.facts.declared import CurveDeclaration
from targetcurves.rules import check, get_rule
from targetcurves.settings.curves import read_declarations

LIGHTS = """\
lights =
{
	beacon =
	{
		intensity =
		{
			input = { 0, 1 }
			output = { 0, 12 }
		}
		colour =
		{
			input = { 0, 1 }
			output = { { 0, 0.5, 1 }, { 1, 1.5, 1 } }
		}
	}
}
"""

CONFIG = """\
[project]
name = "lights"

[tool.targetcurves.curves."lights.*.intensity"]
dimension = 3
output-range = [0, 10]

[tool.targetcurves.curves."lights.*.colour"]
dimension = 3
output-range = [[0, 1], [0, 1], [0, 1]]
"""


@pytest.fixture
def here(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    return tmp_path


def test_findings_name_the_curve_and_the_declarations_file_and_line(here, capsys):
    write(here, {"pyproject.toml": CONFIG, "a.graphics": LIGHTS})
    run = lint(capsys, "--output-format", "json", ".")
    assert run.code == 1  # TC118 is an error
    found = {(f["code"], f["location"]["row"], f["location"]["column"]): f for f in run.json()}
    assert sorted(found) == [("TC118", 8, 13), ("TC119", 8, 18), ("TC119", 13, 35)]
    dimension = found[("TC118", 8, 13)]
    assert "`lights.beacon.intensity` are numbers, but its declaration says `dimension = 3`" in dimension["message"]
    full = lint(capsys, ".")
    assert '= declared by `curves."lights.*.intensity"` at pyproject.toml:4' in full.out
    assert "= in the curve `lights.beacon.intensity`" in full.out
    assert "output 2 (12) is above the declared range [0, 10]" in full.out
    assert "component 2 of output 2 (1.5) is above the declared range [0, 1]" in full.out
    assert 'declared by `curves."lights.*.colour"` at pyproject.toml:8' in full.out


def test_the_rules_are_selected_silenced_and_severities_set_as_any(here, capsys):
    write(
        here, {"pyproject.toml": CONFIG + '\n[tool.targetcurves.severity]\nTC118 = "warning"\n', "a.graphics": LIGHTS}
    )
    run = lint(capsys, "--output-format", "json", "--ignore", "TC119", ".")
    assert run.codes == ["TC118"] and run.code == 0
    write(here, {"a.graphics": LIGHTS.replace("output = { 0, 12 }", "output = { 0, 12 } -- noqa: TC118, TC119")})
    assert lint(capsys, "--output-format", "json", ".").codes == ["TC119"]  # the colour's


def test_without_declarations_nothing_changes(here, capsys):
    write(here, {"a.graphics": LIGHTS})
    assert lint(capsys, "--output-format", "json", ".").codes == []


def test_a_merged_declaration_names_the_table_that_gave_the_key(here, capsys):
    write(
        here,
        {
            "targetcurves.toml": '[curves."**.intensity"]\ndimension = 1\n[curves."lights.beacon.*"]\noutput-range = [0, 5]\n',
            "a.graphics": LIGHTS,
        },
    )
    out = lint(capsys, "a.graphics").out
    assert 'declared by `curves."lights.beacon.*"` at targetcurves.toml:3' in out
    assert "TC118" not in out.split("colour")[0]  # the intensity is 1-D as declared


# ---- TC119 on Bezier segments: the extremes, exactly ------------------------------------------
def _bezier(points, handles) -> str:
    """A scalar Bezier curve: points [(x, y)], handles [(out_x, out_y, in_x, in_y)] per segment."""
    n = len(points)
    ins = [(points[0][0], points[0][1])] + [(h[2], h[3]) for h in handles]
    outs = [(h[0], h[1]) for h in handles] + [(points[-1][0], points[-1][1])]
    rows = lambda pairs: ", ".join(f"{{ {x!r}, {y!r} }}" for x, y in pairs)  # noqa: E731
    return (
        (
            "c = {\n"
            f"  input = {{ {', '.join(repr(x) for x, _ in points)} }}\n"
            f"  output = {{ {', '.join(repr(y) for _, y in points)} }}\n"
            f"  in_tangent = {{ {rows(ins)} }}\n"
            f"  out_tangent = {{ {rows(outs)} }}\n"
            '  interpolation = "bezier"\n'
            "}\n"
        )
        if n
        else ""
    )


def _range_findings(text: str, low: float, high: float):
    declaration = CurveDeclaration("c", output_range=((low, high),), file="t.toml", line=1)
    loaded = Loader().loads(text, "t.graphics")
    return [d for d in check(loaded, ["TC119"], declarations=lambda path: declaration)]


UNIT = st.floats(0.0, 1.0)
VALUE = st.floats(-10.0, 10.0).map(lambda v: round(v, 3))


@settings(max_examples=150, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(VALUE, VALUE, VALUE, VALUE, UNIT, UNIT)
def test_a_segments_extremes_are_found_exactly(y0, out_y, in_y, y1, out_w, in_w):
    """For one segment with its points inside [-5, 5]: a finding is given exactly when the
    evaluated curve (targetcurves.Curve, sampled densely) leaves the range, and the value it
    names is the curve's value at the input it names."""
    assume(-5 <= y0 <= 5 and -5 <= y1 <= 5)
    text = _bezier([(0.0, y0), (1.0, y1)], [(round(out_w * 0.9, 3), out_y, round(1 - in_w * 0.9, 3), in_y)])
    findings = _range_findings(text, -5.0, 5.0)
    curve = Curve.__new__(Curve)  # noqa: F841 - the numeric curve below is read from the text
    from targetcurves import find_curves

    evaluated = find_curves(Loader().loads(text, "t.graphics").table)["c"]
    xs = np.linspace(0.0, 1.0, 20001)
    values = evaluated(xs)
    beyond = float(np.max(values)) > 5 + 1e-6 or float(np.min(values)) < -5 - 1e-6
    within = float(np.max(values)) <= 5 + 1e-9 and float(np.min(values)) >= -5 - 1e-9
    if beyond:
        assert findings, (text, values.min(), values.max())
    if within:
        assert not findings, [d.message for d in findings]
    for finding in findings:
        value, where = map(float, re.search(r"reaches (\S+) at input (\S+),", finding.message).groups())
        assert math.isclose(float(evaluated(where)), value, rel_tol=1e-9, abs_tol=1e-9)
        # no sample goes further than the extreme named
        assert float(np.max(values)) <= max(value, 5) + 1e-9 and float(np.min(values)) >= min(value, -5) - 1e-9
        assert finding.span is not None and finding.span.text.startswith("{")  # the out handle


def test_handles_on_the_bound_reach_it_and_are_not_reported():
    text = _bezier([(0.0, 0.0), (1.0, 10.0)], [(0.3, 10.0, 0.7, 10.0)])
    assert _range_findings(text, 0.0, 10.0) == []
    over = _bezier([(0.0, 0.0), (1.0, 10.0)], [(0.3, 10.0, 0.7, 14.0)])
    (finding,) = _range_findings(over, 0.0, 10.0)
    assert "between points 1 and 2 the curve reaches 11.5328" in finding.message


def test_linear_and_step_segments_are_checked_at_their_points_only():
    text = 'c = { input = { 0, 1, 2 }, output = { 0, 10, 0 }, interpolation = { "linear", "step", "linear" } }\n'
    assert _range_findings(text, 0.0, 10.0) == []
    assert [d.line for d in _range_findings(text, 0.0, 9.0)] == [1]


# ---- the examples' declarations are the TOML their pages show ---------------------------------
@pytest.mark.parametrize("code", ["TC118", "TC119"])
def test_the_example_declaration_is_the_toml_on_the_page(code):
    rule = get_rule(code)
    toml = re.search(r"```toml\n(.*?)\n```", rule.documentation().explanation, re.S).group(1)
    table = tomllib.loads(toml)["tool"]["targetcurves"]["curves"]
    (parsed,) = read_declarations(table, "", "[tool.targetcurves]")
    example = rule.example_declaration  # type: ignore[attr-defined]
    assert (parsed.pattern, parsed.dimension, parsed.output_range, parsed.keys) == (
        example.pattern,
        example.dimension,
        example.output_range,
        example.keys,
    )


# ---- TC903: a declaration matching no curve of the whole project ------------------------------
def test_an_unused_declaration_is_reported_by_a_whole_project_run_only(here, capsys):
    write(
        here,
        {
            "targetcurves.toml": '[curves."lights.*.intesity"]\ndimension = 1\n\n[curves."lights.*.colour"]\ndimension = 3\n',
            "a.graphics": LIGHTS,
            "sub/b.graphics": "x = 1\n",
        },
    )
    run = lint(capsys, "--output-format", "json", ".")
    (finding,) = [f for f in run.json() if f["code"] == "TC903"]
    assert finding["filename"].endswith("targetcurves.toml") and finding["location"]["row"] == 1
    assert '`curves."lights.*.intesity"` matches none of the 2 curves linted' in finding["message"]
    assert "the closest curve is `lights.beacon.intensity`" in finding["message"]
    assert run.code == 0  # a warning
    assert (finding["location"], finding["end_location"]) == ({"row": 1, "column": 1}, {"row": 1, "column": 29})
    # the full view shows the table's line in the configuration file
    assert '1 | [curves."lights.*.intesity"]' in lint(capsys, ".").out
    # a run over some files, or a folder below the configuration's, cannot tell
    assert "TC903" not in lint(capsys, "--output-format", "json", "a.graphics").out
    assert "TC903" not in lint(capsys, "--output-format", "json", "sub").out
    assert "TC903" not in lint(capsys, "--output-format", "json", "--ignore", "TC903", ".").out
    # nor does a shard, or the files changed since a revision
    for shard in ("1/2", "2/2"):
        assert "TC903" not in lint(capsys, "--output-format", "json", "--shard", shard, ".").out


def test_unused_declarations_come_from_the_cache_too(here, capsys):
    write(here, {"targetcurves.toml": '[curves."lights.nothing.colour"]\ndimension = 3\n', "a.graphics": LIGHTS})
    first = lint(capsys, "--output-format", "json", "--cache-dir", "cache", ".")
    assert '"lights.beacon.colour"' in next((here / "cache").rglob("*.json")).read_text()  # the cache keeps the paths
    second = lint(capsys, "--output-format", "json", "--cache-dir", "cache", ".")
    assert first.codes == second.codes == ["TC903"]
    write(here, {"a.graphics": LIGHTS.replace("beacon", "nothing")})
    assert lint(capsys, "--output-format", "json", "--cache-dir", "cache", ".").codes == []


def test_a_base_files_declaration_used_by_one_project_is_used(here, capsys):
    write(
        here,
        {
            "base.toml": '[curves."lights.*.colour"]\ndimension = 3\n[curves."parts.*.rotation"]\ndimension = 1\n',
            "one/targetcurves.toml": 'extend = "../base.toml"\n',
            "one/a.graphics": LIGHTS,
            "two/targetcurves.toml": 'extend = "../base.toml"\n',
            "two/b.graphics": "parts = { { rotation = { input = { 0, 1 }, output = { 0, 1 } } } }\n",
        },
    )
    run = lint(capsys, "--output-format", "json", "--jobs", "2", ".")
    assert run.codes == [], run.out
    write(here, {"two/b.graphics": "x = 1\n"})
    run = lint(capsys, "--output-format", "json", ".")
    (finding,) = run.json()
    assert (
        finding["code"] == "TC903"
        and finding["filename"] == str(here / "base.toml")
        and finding["location"]["row"] == 3
    )


# ---- the example ------------------------------------------------------------------------------
def test_the_example_declares_every_curve_and_lints_as_the_readme_says(capsys, monkeypatch):
    from conftest import ROOT

    from targetcurves.facts.paths import find_curve_tables
    from targetcurves.lint.config import ConfigResolver

    monkeypatch.chdir(ROOT)
    run = lint(capsys, "--output-format", "json", "examples/")
    # README: "two warnings on examples/common/effects.graphics ... Exit status 0"
    assert run.code == 0 and run.codes == ["TC116", "TC116"], run.out
    assert {f["filename"] for f in run.json()} == {str(ROOT / "examples" / "common" / "effects.graphics")}
    assert lint(capsys, "examples/").out.rstrip().endswith("Found 2 warnings.")
    curves = ConfigResolver().for_folder(ROOT / "examples").curves
    table = Loader().load(ROOT / "examples" / "aircraft.graphics").table
    paths = [path for path, _ in find_curve_tables(table)]
    assert len(paths) == 7 and all(curves.for_path(path) is not None for path in paths)
    assert curves.unmatched(paths) == []
    rotation = curves.for_path("parts.1.rotation")
    assert rotation is not None and rotation.usd is not None and rotation.usd.attribute == "xformOp:rotateZ"
    deflection = curves.for_path("parts.2.deflection")
    assert deflection is not None and deflection.untimed


def test_docs_schema_shows_the_examples_declarations_as_they_are():
    from conftest import ROOT

    text = (ROOT / "docs" / "schema.md").read_text(encoding="utf-8")
    blocks = re.findall(r"```toml\n(.*?)```", text, re.S)
    assert (ROOT / "examples" / "targetcurves.toml").read_text(encoding="utf-8") in blocks
