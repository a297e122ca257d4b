"""The full view, the summary line and --statistics show whether a finding has a fix, its title
and whether it applies, never its edits: their runs build fixes without edits
(LintOptions.fix_edits, docs/lint.md#parallel-runs). What they show must be what a run that builds the
edits would show, and results kept without edits must never serve a run that shows them."""

from __future__ import annotations

import json
import tempfile
from pathlib import Path

from curve_texts import bezier_curve_text
from hypothesis import example, given
from hypothesis import strategies as st

from lint_support import REGRESSIVE, lint, write
from targetcurves.lint import LintOptions, lint_paths
from targetcurves.lint.config import ConfigResolver
from targetcurves.lint.engine import check_text

_FOLDER = tempfile.mkdtemp(prefix="targetcurves-fix-titles-")
SETTINGS = ConfigResolver(cwd=Path(_FOLDER)).for_folder(Path(_FOLDER))

#: Keep Ratio flips a nearly zero handle: no fix
NO_FIX = """c = { input = { 3, 4 } output = { 0, 1 } interpolation = "bezier"
  in_tangent = { { 3, 0 }, { 3.999999, 0 } } out_tangent = { { 5, 0 }, { 4, 1 } } }
"""


#: handles from behind their point to past the next one, some nearly zero (where the fix is
#: unsafe, or there is none)
REACH = st.one_of(st.floats(-0.5, 2.0), st.sampled_from([0.0, 1e-7, 1.0, 1.9]))


def _shown(text: str, edits: bool) -> list[tuple]:
    checked = check_text(text, "c.curves", SETTINGS, edits=edits)
    return [
        (f.code, f.line, f.column, f.message, f.fix and (f.fix.message, f.fix.applicability, bool(f.fix.edits)))
        for f in checked.findings
    ]


@given(bezier_curve_text(REACH))
@example(REGRESSIVE)
@example(NO_FIX)
def test_a_fix_without_edits_is_shown_as_the_fix_with_them(text) -> None:
    whole = _shown(text, edits=True)
    titles = _shown(text, edits=False)
    # the same findings, with a fix exactly where there is one, of the same title and kind
    assert [(*f[:4], f[4] and f[4][:2]) for f in titles] == [(*f[:4], f[4] and f[4][:2]) for f in whole]
    assert all(f[4] is None or f[4][2] for f in whole), "a fix with its edits has edits"
    assert all(f[4] is None or not f[4][2] for f in titles), "a fix without its edits has none"


def test_the_examples_have_a_fix_and_none(tmp_path) -> None:
    (overreach,) = _shown(REGRESSIVE, edits=False)
    (no_fix,) = _shown(NO_FIX, edits=False)
    assert overreach[4] == ("move the handles to where evaluation puts them", "safe", False)
    assert no_fix[4] is None


def test_results_kept_without_edits_do_not_serve_a_run_that_shows_them(tmp_path, monkeypatch, capsys) -> None:
    monkeypatch.chdir(tmp_path)
    (tmp_path / ".git").mkdir()
    write(tmp_path, {"a.curves": REGRESSIVE})
    cache = str(tmp_path / "cache")
    full = lint(capsys, "--cache-dir", cache, ".")
    assert "[*]" in full.out and "1 fixable with `--fix`" in full.out
    shown = lint(capsys, "--cache-dir", cache, "--output-format", "json", ".")
    (item,) = json.loads(shown.out)
    assert item["fix"]["edits"], "the json output shows the fix's edits"
    again = lint(capsys, "--cache-dir", cache, ".")
    assert again.out == full.out


def test_the_configured_output_format_decides_whether_fixes_carry_edits(tmp_path, monkeypatch, capsys) -> None:
    monkeypatch.chdir(tmp_path)
    write(tmp_path, {"a.curves": REGRESSIVE, "targetcurves.toml": 'output-format = "sarif"\n'})
    (result,) = json.loads(lint(capsys, ".").out)["runs"][0]["results"]
    assert result["fixes"][0]["artifactChanges"][0]["replacements"]
    report = lint_paths(["."], LintOptions(cache=False, fix_edits=None))
    assert report.findings[0].fix is not None and report.findings[0].fix.edits
    (tmp_path / "targetcurves.toml").write_text('output-format = "full"\n')
    report = lint_paths(["."], LintOptions(cache=False, fix_edits=None))
    assert report.findings[0].fix is not None and not report.findings[0].fix.edits


TANGENT_ROWS = [
    "{ { 0, 0 }, { 0.5, 1 } }",  # one token of numbers
    "{ { 0, 0 }, { [1] = 0.5, [2] = 1 } }",  # a row with keys
    "{ { 0, 0 }, { 0.5, 1 } -- a comment keeps it from being one token\n}",
    "{ { 0, 0 }, { 0.5 } }",  # a short row: its second entry has no place
    "{ 0, 1 }",  # numbers, not rows
    '"rows"',  # not a table
]


def test_whether_a_handle_has_its_places_is_told_as_finding_them_would() -> None:
    from targetcurves.data.loader import Loader
    from targetcurves.data.model import Table
    from targetcurves.facts.curvefacts import CurveFacts

    def facts_of(table) -> CurveFacts:
        return CurveFacts(table, "c")

    tables = [Loader().loads(f"c = {{ in_tangent = {rows} }}\n", "c.curves").table["c"] for rows in TANGENT_ROWS]
    tables.append(Table.from_python({"in_tangent": [[0, 0], [0.5, 1]]}))  # made in code: no places
    answers = set()
    for table in tables:
        facts = facts_of(table)
        for position in (1, 2, 3, "x"):
            for inners in ((1, 2), (2, 3), (1, "y")):
                found = facts.item_spans("in_tangent", position, inners)
                placed = facts.items_placed("in_tangent", position, inners)
                assert placed == all(span is not None for span in found), (table, position, inners)
                answers.add(placed)
    assert answers == {True, False}
