"""The lint rules beyond their cases (tests/rule_cases/, run by test_rule_cases.py): positions in
large tables, notes, selections, fixes checked against evaluation, robustness, docs, `rule`."""

from __future__ import annotations

import json
import subprocess
import sys

import pytest
from conftest import ROOT
from curve_texts import bezier_curve_text, lua_text
from hypothesis import assume, given
from hypothesis import strategies as st

from targetcurves.catalogue import pages
from targetcurves.cli import main
from targetcurves.curves.reader import CurveFacts, find_curve_tables, read_curve
from targetcurves.data.loader import Loader
from targetcurves.data.model import Table, same_value
from targetcurves.rewrite.edits import apply_edits
from targetcurves.rules import all_rules, check, check_curve, get_rule, suggest
from targetcurves.rules.base import RuleDoc

RULES = all_rules()


def lint(text: str, path: str = "example.graphics"):
    return check(Loader().loads(text, path))


def codes(diagnostics) -> list[str]:
    return [d.code for d in diagnostics]


def positions(diagnostics) -> list[tuple[int, int]]:
    return [(d.line, d.column) for d in diagnostics]


def fixed(text: str, diagnostics) -> str:
    return apply_edits(text, [e for d in diagnostics if d.fix for e in d.fix.edits])[0]


def model(text: str) -> Table:
    loaded = Loader().loads(text, "example.graphics")
    assert not loaded.errors
    return loaded.table


# ---- the catalogue ---------------------------------------------------------------------------


@pytest.mark.parametrize("rule", RULES, ids=lambda r: r.code)
def test_each_rule_is_documented(rule):
    doc = RuleDoc.of(rule)
    assert doc.summary.endswith(".") and len(doc.explanation) > 80
    assert rule.name == rule.name.lower() and " " not in rule.name
    assert get_rule(rule.code) is rule and get_rule(rule.name) is rule and get_rule(rule.code.lower()) is rule


def test_get_rule_suggests_for_an_unknown_rule():
    with pytest.raises(KeyError, match="did you mean `input-order`"):
        get_rule("input-ordr")


def test_rule_names_are_unique_and_find_their_rule():
    names = [r.name for r in RULES]
    assert len(set(names)) == len(names)
    assert get_rule("TC106").name == "input-order"


def test_rule_docs_are_current():
    folder = ROOT / "docs" / "rules"
    stale = [name for name, text in pages().items() if (folder / name).read_text(encoding="utf-8") != text]
    assert not stale, f"run `python -m targetcurves.catalogue`: {stale} are not current"
    assert "TC114 the handles of the bezier segment" in (folder / "TC114.md").read_text()


def test_rules_and_check_stay_pure_python():
    code = (
        "import sys, targetcurves.rules as r, targetcurves.curves.reader as c;"
        "from targetcurves.data.loader import Loader;"
        "r.check(Loader().loads('c = { input = { 0, 2, 1 } output = { 0, 1, 2 } }', 'a.graphics'));"
        "assert 'numpy' not in sys.modules, 'numpy imported'"
    )
    subprocess.run([sys.executable, "-c", code], check=True, cwd=ROOT)


# ---- positions ------------------------------------------------------------------------------


def test_position_inside_a_large_numeric_table():
    xs = list(range(10_000))
    xs[7776] = 5  # input 7777 is out of order
    lines = [", ".join(str(x) for x in xs[i : i + 50]) for i in range(0, len(xs), 50)]
    text = (
        "curve = {\n  input = {\n"
        + ",\n".join("    " + line for line in lines)
        + "\n  }\n  output = { "
        + ", ".join("0" for _ in xs)
        + " }\n}\n"
    )
    found = lint(text)
    assert codes(found) == ["TC106"]
    offset = text.index("7775, 5, 7777") + len("7775, ")
    line = text.count("\n", 0, offset) + 1
    column = offset - text.rfind("\n", 0, offset)
    assert positions(found) == [(line, column)]
    assert "input 7777 (5) is less than input 7776 (7775)" in found[0].message


def test_conflicting_spelling_is_not_also_a_spelling_warning():
    found = lint('c = { input = { 0, 1 } output = { 0, 1 } post_behavior = "cycle" post_behaviour = "cycle" }')
    assert codes(found) == ["TC112"]
    assert found[0].notes[-1].startswith("`post_behavior` is given at line 1")


def test_curve_findings_carry_the_curve_path():
    found = lint("model = { parts = { { spin = { input = { 1, 0 } output = { 0, 1 } } } } }")
    assert found[0].notes == ("in the curve `model.parts.1.spin`",)


def test_include_errors_skip_the_curve_that_holds_them(tmp_path):
    (tmp_path / "a.graphics").write_text(
        'c = { include "points.inc" output = { 0, 1 } }\nd = { input = { 1, 0 } output = { 0, 1 } }\n'
    )
    found = check(Loader().load(tmp_path / "a.graphics"))
    assert codes(found) == ["TC002", "TC106"]  # no missing-key for `c`: its include failed


def test_non_finite_numbers_made_in_code_make_a_curve_unusable():
    record = read_curve(Table.from_python({"input": [0.0, float("nan")], "output": [0, 1]}))
    assert codes(record.diagnostics) == ["TC004"] and not record.usable
    assert record.diagnostics[0].message == get_rule("TC004").message("not-finite", where="input 2")


def test_check_can_run_a_selection_of_rules():
    text = 'c = { input = { 0, 2, 1 } output = { 0, 1, 2 } pre_behavior = "cycle" }'
    loaded = Loader().loads(text, "a.graphics")
    assert codes(check(loaded, rules=["behaviour-spelling"])) == ["TC111"]
    assert codes(check(loaded, rules=["TC111", "TC106"])) == ["TC106", "TC111"]  # sorted by position


# ---- fixes ------------------------------------------------------------------------------------


def changed_paths(before: Table, after: Table, prefix=()) -> list[tuple]:
    """The key paths whose values differ (a table changed below is descended into)."""
    out = []
    for key in {*before.keys(), *after.keys()}:
        a, b = before.get(key), after.get(key)
        if type(a) is Table and type(b) is Table:
            out += changed_paths(a, b, prefix + (key,))
        elif not same_value(a, b):
            out.append(prefix + (key,))
    return out


def test_regressive_tangent_fix_writes_what_evaluation_uses():
    doc = get_rule("TC114").documentation()
    text = doc.failing_example + "\n"
    found = lint(text)
    new = fixed(text, found)
    # the handles' inputs move; their outputs stay, as the handles there are level
    assert sorted(changed_paths(model(text), model(new))) == [
        ("curve", "in_tangent", 2, 1),
        ("curve", "out_tangent", 1, 1),
    ]
    assert lint(new) == []
    from targetcurves.curves.reader import curve_from_table

    before = curve_from_table(model(text)["curve"])
    after = curve_from_table(model(new)["curve"])
    xs = [i / 50 for i in range(51)]
    assert max(abs(a - b) for a, b in zip(before(xs), after(xs), strict=True)) < 1e-9


def test_regression_fix_agrees_with_the_numeric_curve():
    from targetcurves.curves.curve import Curve
    from targetcurves.rules.regression import correct_segment

    cases = [
        ((0, 0), (1.5, 0.2), (0.5, 1), (1, 1)),
        ((0, 0), (0, 0), (-1, 2), (1, 1)),
        ((0, 0), (-0.5, 1), (0.9, 1), (1, 1)),
    ]
    for start, out_handle, in_handle, end in cases:
        curve = Curve(
            [start[0], end[0]], [start[1], end[1]], [[*start], [*in_handle]], [[*out_handle], [*end]], "bezier"
        )
        corrected_in, corrected_out = curve.corrected_handles()
        c = correct_segment(start, out_handle, in_handle, end)
        assert c is not None
        assert list(c.out_handle) == pytest.approx(list(corrected_out[0]), abs=1e-14)
        assert list(c.in_handle) == pytest.approx(list(corrected_in[1]), abs=1e-14)


# ---- did-you-mean ---------------------------------------------------------------------------


@pytest.mark.parametrize(
    "value, expected",
    [
        ("BEZIER", ("bezier", True)),
        (" linear ", ("linear", True)),
        ("lin", ("linear", True)),
        ("bezeir", ("bezier", True)),
        ("stpe", ("step", True)),
        ("lnear", ("linear", True)),
        ("cubic", (None, False)),
        ("", (None, False)),
    ],
)
def test_suggest(value, expected):
    assert suggest(value, ("step", "linear", "bezier")) == expected


# ---- robustness ------------------------------------------------------------------------------

_leaf = st.one_of(
    st.none(),
    st.booleans(),
    st.integers(-(2**63), 2**63 - 1),
    st.floats(allow_nan=False, allow_infinity=False),
    st.sampled_from(
        ["step", "linear", "bezier", "cycle", "gradient", "constant", "oscillate", "cycle_relative", "x", ""]
    ),
)
_any = st.recursive(
    _leaf,
    lambda inner: st.one_of(
        st.lists(inner, max_size=5), st.dictionaries(st.sampled_from(["a", "input", 1, 3]), inner, max_size=3)
    ),
    max_leaves=20,
)
_numbers = st.lists(st.one_of(st.integers(-5, 5), st.floats(-5, 5, allow_nan=False)), min_size=0, max_size=6)
_rows = st.lists(st.one_of(_numbers, st.integers(-5, 5)), max_size=6)
_curve_keys = {
    "input": st.one_of(_numbers, _any),
    "output": st.one_of(_numbers, _rows, _any),
    "in_tangent": st.one_of(_rows, _any),
    "out_tangent": st.one_of(_rows, _any),
    "interpolation": st.one_of(
        st.sampled_from(["step", "linear", "bezier", "bez"]),
        st.lists(st.sampled_from(["step", "linear", "bezier", 1]), max_size=6),
        _any,
    ),
    "pre_behaviour": _any,
    "post_behavior": _any,
    "inptu": _any,
}
_curves = st.fixed_dictionaries({}, optional=_curve_keys)


@given(_curves)
def test_random_curve_tables_never_crash_and_usable_ones_evaluate(data):
    table = Table.from_python(data) if data else Table.from_python({"input": []})
    record = read_curve(table, "c")
    assert all(d.code.startswith("TC") and d.name for d in record.diagnostics)
    if record.usable:
        record.to_curve()  # a curve without error findings always builds


@given(_curves)
def test_random_curve_text_never_crashes(data):
    text = "c = " + lua_text(data) + "\n"
    loaded = Loader().loads(text, "random.graphics")
    for diagnostic in check(loaded):
        assert diagnostic.span is not None or diagnostic.code == "TC001"
        if diagnostic.fix:
            new = fixed(text, [diagnostic])
            assert not Loader().loads(new, "random.graphics").errors


@given(_any)
def test_random_documents_never_crash(data):
    table = Table.from_python(data if isinstance(data, (list, dict)) else [data])
    check_curve(CurveFacts(table, ""))  # any table, read as a curve
    for path, curve in find_curve_tables(table):
        assert read_curve(curve, path).path == path


# ---- the `rule` command ---------------------------------------------------------------------


def test_rule_command_prints_a_page(capsys):
    assert main(["rule", "regressive-tangent"]) == 0
    out = capsys.readouterr().out
    assert out.startswith("# TC114 `regressive-tangent`") and "## Failing example" in out


def test_rule_command_json(capsys):
    assert main(["rule", "TC111", "--format", "json"]) == 0
    entry = json.loads(capsys.readouterr().out)
    assert entry["code"] == "TC111" and entry["fixable"] is True and "pre_behavior" in entry["failing_example"]
    assert main(["rule", "--all", "--format", "json"]) == 0
    every = [e["code"] for e in json.loads(capsys.readouterr().out)]
    assert every == [
        *(r.code for r in RULES),
        "TC801",
        "TC802",
        "TC803",
        "TC804",
        "TC805",
        "TC806",
        "TC807",
        "TC808",
        "TC809",
        "TC810",
        "TC901",
        "TC902",
        "TC903",
    ]


def test_rule_command_usage_errors(capsys):
    assert main(["rule", "TC999"]) == 2
    assert "no code `TC999`" in capsys.readouterr().err
    assert main(["rule"]) == 2
    assert main(["rule", "TC101", "--all"]) == 2


def test_rule_command_knows_the_linters_own_codes(capsys):
    assert main(["rule", "unused-noqa"]) == 0
    assert capsys.readouterr().out.startswith("# TC901 `unused-noqa`")


def test_rule_command_knows_the_converters_codes(capsys):
    assert main(["rule", "TC802"]) == 0
    assert capsys.readouterr().out.startswith("# TC802 `usd-unsupported`")
    assert main(["rule", "invalid-json-structure", "--format", "json"]) == 0
    assert json.loads(capsys.readouterr().out)["code"] == "TC801"


def test_every_code_in_the_source_is_in_the_catalogue():
    """A code written anywhere in the package (a rule's, a converter's, the engine's) has a
    class, so `targetcurves rule` and docs/rules/ know it."""
    import re
    from pathlib import Path

    from targetcurves.catalogue import catalogue

    root = Path(__file__).resolve().parent.parent
    known = {c.code for c in catalogue()}
    used = set()
    for folder in ("targetcurves", "converters"):
        for path in (root / folder).rglob("*.py"):
            used |= set(re.findall(r"[\"'](TC[0-9]{3})[\"']", path.read_text(encoding="utf-8")))
    assert used and used <= known, f"codes without a class: {sorted(used - known)}"


@given(bezier_curve_text())
def test_regressive_tangent_fixes_change_nothing_that_is_evaluated(text):
    found = lint(text)
    assert {d.code for d in found} <= {"TC114"}
    assume(found and all(d.fix for d in found))
    new = fixed(text, found)
    assert lint(new) == []
    from targetcurves.curves.reader import curve_from_table

    before, after = curve_from_table(model(text)["c"]), curve_from_table(model(new)["c"])
    import numpy as np

    # The fixed file is evaluated as written...
    assert np.array_equal(after.corrected_handles()[0], after.in_tangent)
    assert np.array_equal(after.corrected_handles()[1], after.out_tangent)
    # ...with the handles evaluation used for the original: exactly, or where Ts's own result
    # would be corrected once more (the fringe of its ellipse) a little shorter, by at most a
    # thousandth of the segment's width and output extent (here 0.1 to 5 wide, outputs within 3)
    for used, written in zip(before.corrected_handles(), (after.in_tangent, after.out_tangent), strict=True):
        assert float(np.max(np.abs(used - written))) <= 1e-3 * 6


def test_a_huge_3d_curve_with_one_short_row_at_the_end():
    n = 100_000
    rows = ",\n".join(f"    {{ {i}, {i}.5, -{i} }}" for i in range(n - 1)) + ",\n    { 7, 7 }"
    text = f"c = {{\n  input = {{ {', '.join(map(str, range(n)))} }}\n  output = {{\n{rows}\n  }}\n}}\n"
    found = lint(text)
    assert codes(found) == ["TC105"]
    assert positions(found) == [(n + 3, 5)]
