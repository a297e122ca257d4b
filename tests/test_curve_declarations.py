"""What a curve means, declared once (issue 22): `[tool.targetcurves.curves."pattern"]` tables
read into settings.curves.CurveDeclaration, found for a curve path by the one curve-path glob
dialect (settings.globs.CurveGlob), each naming its file and line; unknown keys and bad
values are configuration errors naming them."""

from __future__ import annotations

import json
import re

import pytest
from hypothesis import assume, given, settings
from hypothesis import strategies as st

from lint_support import lint, write
from targetcurves.facts.paths import format_path
from targetcurves.lint.config import ConfigError, ConfigResolver
from targetcurves.settings.curves import CurveDeclaration, UsdTarget
from targetcurves.settings.globs import CurveGlob, _Automaton, curve_glob_problem

PYPROJECT = """\
[project]
name = "x"

[tool.targetcurves]
select = ["ALL"]

[tool.targetcurves.curves."parts.*.rotation"]
input = "time"
dimension = 1
output-range = [-360, 360]
usd = { attribute = "xformOp:rotateZ" }

[tool.targetcurves.curves."parts.*.deflection"]
input = "untimed"

[tool.targetcurves.curves."lights.*.intensity"]
dimension = 1
output-range = [0, 10]
usd = { attribute = "inputs:intensity", prim-type = "SphereLight" }
description = "how bright"
"""


@pytest.fixture
def here(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    return tmp_path


def test_the_issues_example_is_read_with_file_and_line(here):
    write(here, {"pyproject.toml": PYPROJECT})
    curves = ConfigResolver().for_folder(here).curves
    assert [t.pattern for t in curves] == ["parts.*.rotation", "parts.*.deflection", "lights.*.intensity"]
    rotation = curves.for_path("parts.1.rotation")
    assert rotation is not None
    assert (rotation.input, rotation.dimension, rotation.output_range) == ("time", 1, ((-360.0, 360.0),))
    assert rotation.usd == UsdTarget("xformOp:rotateZ", None, 1.0)
    assert (rotation.file, rotation.line) == (str(here / "pyproject.toml"), 7)
    deflection = curves.for_path("parts.2.deflection")
    assert deflection is not None and deflection.untimed and deflection.line == 13
    light = curves.for_path("lights.beacon.intensity")
    assert light is not None and light.usd == UsdTarget("inputs:intensity", "SphereLight", 1.0)
    assert light.description == "how bright" and light.line == 16
    assert curves.for_path("lights.beacon.colour") is None
    assert curves.for_path("parts.1.x.rotation") is None  # `*` is one part


def test_targetcurves_toml_and_the_other_ways_to_write_a_table(here):
    write(
        here,
        {
            "targetcurves.toml": (
                'select = ["ALL"]\n'  # 1
                "[curves]\n"  # 2
                '"a.*" = { dimension = 2 }\n'  # 3
                '"b.**".input = "untimed"\n'  # 4
                '[curves."c"]\n'  # 5
                "dimension = 3\n"  # 6
                '[curves."c".usd]\n'  # 7
                'attribute = "xformOp:translate"\n'  # 8
                "scale = 0.01\n"
            )
        },
    )
    curves = ConfigResolver().for_folder(here).curves
    assert {t.pattern: t.line for t in curves} == {"a.*": 3, "b.**": 4, "c": 5}
    c = curves.for_path("c")
    assert c is not None and c.usd == UsdTarget("xformOp:translate", None, 0.01) and c.dimension == 3
    assert c.where == f"{here / 'targetcurves.toml'}:5"


def test_matching_tables_apply_key_by_key_later_over_earlier(here):
    write(
        here,
        {
            "targetcurves.toml": (
                '[curves."parts.*.deflection"]\ninput = "untimed"\ndimension = 1\n'
                '[curves."parts.2.deflection"]\noutput-range = [-30, 30]\ndimension = 2\n'
            )
        },
    )
    curves = ConfigResolver().for_folder(here).curves
    merged = curves.for_path("parts.2.deflection")
    assert merged is not None
    assert (merged.input, merged.dimension, merged.output_range) == ("untimed", 2, ((-30.0, 30.0),))
    assert merged.origin("input").pattern == "parts.*.deflection" and merged.origin("input").line == 1
    assert merged.origin("dimension").pattern == "parts.2.deflection" and merged.origin("dimension").line == 4
    other = curves.for_path("parts.1.deflection")
    assert other is not None and other.output_range is None and other.input == "untimed"


def test_extend_the_files_tables_over_the_bases(here):
    write(
        here,
        {
            "base.toml": '[curves."a"]\ndimension = 1\n[curves."b"]\ndimension = 1\n',
            "p/targetcurves.toml": 'extend = "../base.toml"\n[curves."b"]\ndimension = 3\n[curves."c"]\ninput = "untimed"\n',
        },
    )
    curves = ConfigResolver().for_folder(here / "p").curves
    assert [(t.pattern, t.dimension, t.input) for t in curves] == [
        ("a", 1, "time"),
        ("b", 3, "time"),
        ("c", None, "untimed"),
    ]
    assert curves.for_path("a").file.endswith("base.toml")  # type: ignore[union-attr]
    assert curves.for_path("b").file.endswith("p/targetcurves.toml")  # type: ignore[union-attr]


def test_the_command_line_declares_too(here):
    resolver = ConfigResolver(overrides={"curves": {"x.*": {"input": "untimed"}}})
    found = resolver.for_folder(here).curves.for_path("x.y")
    assert found == CurveDeclaration("x.*", input="untimed", keys=frozenset({"input"}))
    assert found.where == "the command line"


@pytest.mark.parametrize(
    "body, message",
    [
        (
            "dimensoin = 1",
            r"line 1: `curves.\"a\.\*\"` in the file: unknown key `dimensoin` \(did you mean `dimension`\?\)",
        ),
        ("output_range = [0, 1]", r"unknown key `output_range` \(did you mean `output-range`\?\)"),
        ('input = "seconds"', r'`input` must be "time" or "untimed"'),
        ("dimension = 0", r"`dimension` must be a whole number from 1"),
        ("dimension = true", r"`dimension` must be a whole number"),
        ("output-range = [1, 0]", r"`output-range` must be \[low, high\]"),
        ("output-range = [0, inf]", r"finite numbers"),
        ("output-range = [[0, 1], [0, 1]]\ndimension = 3", r"2 ranges, one per component, but `dimension` is 3"),
        ('usd = { attribute = "x", prim = "Xform" }', r"unknown key `usd.prim` \(did you mean `prim-type`\?\)"),
        ("usd = { scale = 2 }", r"`usd.attribute` must name a USD attribute"),
        ('usd = { attribute = "xformOp: rotateZ" }', r"`usd.attribute` must name a USD attribute"),
        ('usd = "xformOp:rotateZ"', r"`usd` must be a table"),
        ("description = 3", r"`description` must be a string"),
    ],
)
def test_bad_declarations_are_configuration_errors(here, capsys, body, message):
    write(here, {"targetcurves.toml": f'[curves."a.*"]\n{body}\n', "x.curve": "input = { 0 }\noutput = { 0 }\n"})
    with pytest.raises(ConfigError, match=message) as error:
        ConfigResolver().for_folder(here)
    assert str(here / "targetcurves.toml") in str(error.value)
    run = lint(capsys, "x.curve")
    assert run.code == 2 and re.search(message, run.err), run.err


@pytest.mark.parametrize(
    "pattern",
    ["a..b", "a.", "[ab", "x{a,{b}}", '"open', 'a"b".c', "", "{a,b}{c,d}{e,f}{g,h}.{a,b}{c,d}{e,f}{g,h}.{y,z}"],
)
def test_bad_patterns_are_configuration_errors(here, pattern):
    write(here, {"targetcurves.toml": f"[curves]\n{__import__('json').dumps(pattern)} = {{ dimension = 1 }}\n"})
    assert curve_glob_problem(pattern) is not None
    with pytest.raises(ConfigError, match="invalid curve pattern"):
        ConfigResolver().for_folder(here)


# ---- the dialect ----------------------------------------------------------------------------
@pytest.mark.parametrize(
    "pattern, path, expected",
    [
        ("parts.*.rotation", "parts.1.rotation", True),
        ("parts.*.rotation", "parts.1.x.rotation", False),
        ("*", "a.b", False),
        ("*tion", "rotation", True),
        ("**.rotation", "rotation", True),
        ("**.rotation", "model.parts.3.rotation", True),
        ("a.**.b", "a.b", True),
        ("a.**.b", "a.x.y.b", True),
        ("a.**.b", "a.x.y.c", False),
        ("parts.**", "parts.1.rotation", True),
        ("parts.**", "parts", False),  # as gitignore's `a/**`: what is under it
        ("**", "anything.at.all", True),
        ("lights.{beacon,sweep}.intensity", "lights.sweep.intensity", True),
        ("p?rts.[0-9].*", "parts.3.rotation", True),
        ('fx."muzzle flash".*', 'fx."muzzle flash".scale', True),
        ('fx."a.b"', 'fx."a.b"', True),  # a dot in a quoted key is no separator
        ("fx.a.b", 'fx."a.b"', False),
        ("fx.*", 'fx."a.b"', True),
        ("fx.*", 'fx."a/b"', True),  # nor a slash
        (r"fx.a\*", 'fx."a*"', True),
    ],
)
def test_the_curve_path_dialect(pattern, path, expected):
    assert CurveGlob(pattern).matches(path) is expected


KEYS = st.lists(st.one_of(st.sampled_from(["a", "b", "ab", "x.y", "a/b"]), st.integers(1, 3)), min_size=1, max_size=5)
PARTS = st.lists(st.sampled_from(["a", "b", "*", "**", "?", "[ab]", "{a,b}", "a*", "1", "*b"]), min_size=1, max_size=5)


def _reference(parts: list[str], keys: list[int | str]) -> bool:
    """Part-by-part matching: the obvious recursive reading of the dialect (small inputs)."""
    if not parts:
        return not keys
    head, rest = parts[0], parts[1:]
    if head == "**":
        if not rest:
            return len(keys) >= 1
        return any(_reference(rest, keys[i:]) for i in range(len(keys) + 1))
    if not keys:
        return False
    one = any(_Automaton(p, object(), folders=False).matches(str(keys[0])) for p in _braces(head))
    return one and _reference(rest, keys[1:])


def _braces(part: str) -> list[str]:
    return ["a", "b"] if part == "{a,b}" else [part]


@settings(max_examples=300, deadline=None)
@given(PARTS, KEYS)
def test_the_dialect_is_part_by_part_matching(parts, keys):
    pattern = ".".join(parts)
    assert CurveGlob(pattern).matches(format_path(keys)) is _reference(parts, keys)


def test_pathological_curve_patterns_finish_at_once():
    import time

    cases = [
        ("**." * 40 + "x", ".".join(["a"] * 3000)),
        ("*a*a*a*a*a*a*a*a*a*b", "a" * 5000),
        ("**.*a*a*a*a*a*a*b.**.c", ".".join(["a" * 300] * 30)),
    ]
    started = time.perf_counter()
    for pattern, path in cases:
        assert CurveGlob(pattern).matches(path) is False
    # linear in the path: well under a second (a backtracking regular expression takes years)
    assert time.perf_counter() - started < 10


# ---- the line of each table, however it is written ----------------------------------------------
_PART = st.text(alphabet=st.sampled_from(list("ab*/ é😀\t'\\")), min_size=1, max_size=4).filter(
    lambda p: not p.endswith("\\")
)
#: patterns whose TOML keys need escapes: quoted parts (`"a.b"`), tabs, backslashes, astral characters
PATTERN_TEXT = st.lists(
    st.one_of(_PART, _PART.map(lambda p: json.dumps(p, ensure_ascii=False))), min_size=1, max_size=3
).map(".".join)


def _basic(text: str) -> str:
    """`text` as a TOML basic string, with TOML's escapes (\\U for some characters)."""
    out = []
    for c in text:
        if c in '"\\':
            out.append("\\" + c)
        elif c == "\t":
            out.append("\\t")
        elif c == "😀":
            out.append("\\U0001F600")
        else:
            out.append(c)
    return '"' + "".join(out) + '"'


@settings(max_examples=150, deadline=None)
@given(
    st.lists(
        st.tuples(PATTERN_TEXT, st.sampled_from(["header", "literal", "key", "dotted"]), st.integers(0, 2)),
        min_size=1,
        max_size=5,
        unique_by=lambda t: t[0],
    )
)
def test_each_tables_line_is_found_however_it_is_written(tmp_path_factory, tables):
    import tomllib

    from targetcurves.settings.curves import read_declarations

    lines: list[str] = []
    expected: dict[str, int] = {}
    headers = [
        (p, form, blank)
        for p, form, blank in tables
        if form in ("header", "literal") and not ("'" in p and form == "literal")
    ]
    keyed = [(p, form, blank) for p, form, blank in tables if (p, form, blank) not in headers]
    for pattern, form, blank in headers:
        lines += ["# a comment"] * blank
        quoted = f"'{pattern}'" if form == "literal" else _basic(pattern)
        expected[pattern] = len(lines) + 1
        lines += [f"[curves.{quoted}]  # the table", "dimension = 1", ""]
    if keyed:
        lines.append("[curves]")
        for pattern, form, blank in keyed:
            lines += [""] * blank
            expected[pattern] = len(lines) + 1
            lines.append(
                f"{_basic(pattern)} = {{ dimension = 2 }}" if form == "key" else f"{_basic(pattern)}.input = 'untimed'"
            )
    text = "\n".join(lines) + "\n"
    data = tomllib.loads(text)
    assume(all(curve_glob_problem(p) is None for p in data["curves"]))
    assert set(data["curves"]) == set(expected)
    path = tmp_path_factory.mktemp("lines") / "targetcurves.toml"
    path.write_text(text, encoding="utf-8")
    found = {t.pattern: t.line for t in read_declarations(data["curves"], str(path), "the file")}
    assert found == expected, text


def test_a_multi_line_string_holds_no_table(here):
    quotes = '"' * 3
    write(
        here,
        {
            "targetcurves.toml": (
                f'[curves."real"]\ndescription = {quotes}\n[curves."fake"]\nis text {quotes}\n'
                f"[curves.\"other\"]\ndescription = '''one line'''\n"
            )
        },
    )
    curves = ConfigResolver().for_folder(here).curves
    assert {t.pattern: t.line for t in curves} == {"real": 1, "other": 5}
