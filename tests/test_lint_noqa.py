"""Suppression comments: `-- noqa`, `-- noqa: CODES`, file-wide `-- targetcurves: noqa`, and
TC901 for the ones that suppress nothing."""

from __future__ import annotations

import pytest

from lint_support import lint, write

CURVE = "input = {{ 0, 1 }}\noutput = {{ 0, 1 }}\ncolour = 1{comment}\nshade = 2\n"


@pytest.fixture
def here(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    return tmp_path


def findings(capsys, *args):
    run = lint(capsys, "--output-format", "json", *args)
    return [(i["code"], i["location"]["row"], i["message"]) for i in run.json()]


@pytest.mark.parametrize(
    "comment",
    [
        " -- noqa",
        " -- noqa: TC113",
        " --noqa:TC113",
        " -- NOQA: unknown-curve-key",
        " -- noqa: TC113 colour is for the editor",
        " -- colour is for the editor -- noqa: TC113",
        " -- noqa: TC106, TC113",
        " -- noqa: TC113 TC106",
    ],
)
def test_line_noqa_suppresses_on_its_line_only(here, capsys, comment):
    write(here, {"a.curve": CURVE.format(comment=comment)})
    found = findings(capsys, "--ignore", "TC901", "a.curve")
    assert found == [("TC113", 4, "a curve does not use the key `shade`")]


def test_noqa_for_another_code_does_not_suppress(here, capsys):
    write(here, {"a.curve": CURVE.format(comment=" -- noqa: TC106")})
    found = findings(capsys, "a.curve")
    assert [(c, r) for c, r, _ in found] == [("TC113", 3), ("TC901", 3), ("TC113", 4)]
    assert found[1][2] == "unused `noqa` directive (unused: `TC106`)"


def test_file_wide_noqa(here, capsys):
    write(here, {"a.curve": "-- targetcurves: noqa: TC113\n" + CURVE.format(comment="")})
    assert findings(capsys, "a.curve") == []
    write(here, {"b.curve": CURVE.format(comment="") + "input = { 0, 1 }\n-- targetcurves: noqa\n"})
    assert findings(capsys, "b.curve") == []
    # a bare file-wide directive is how a file opts out: never reported as unused
    write(here, {"c.curve": "-- targetcurves: noqa\ninput = { 0, 1 }\noutput = { 0, 1 }\n"})
    assert findings(capsys, "c.curve") == []


def test_long_comments_are_not_directives(here, capsys):
    write(here, {"a.curve": CURVE.format(comment=" --[[ noqa ]]")})
    assert [c for c, _, _ in findings(capsys, "a.curve")] == ["TC113", "TC113"]


def test_syntax_errors_cannot_be_silenced(here, capsys):
    write(here, {"a.curve": "-- targetcurves: noqa\ninput = { 0, 1 -- noqa\n"})
    assert [c for c, _, _ in findings(capsys, "a.curve")] == ["TC001"]


def test_directive_in_an_included_file_silences_findings_there(here, capsys):
    write(
        here,
        {
            "top.graphics": 'fx = {\n  include "part.curves"\n}\n',
            "part.curves": "input = { 0, 1 }\noutput = { 0, 1 }\ncolour = 1 -- noqa: TC113\n",
        },
    )
    assert findings(capsys, "top.graphics") == []
    # the included file linted by itself: same directive, used
    assert findings(capsys, "part.curves") == []


def test_unused_directive_reports(here, capsys):
    text = (
        "input = { 0, 1 } -- noqa\n"
        "output = { 0, 1 } -- noqa: TC999, unknown-curve-key, TC113\n"
        "colour = 1 -- noqa: TC113, TC113, TC106\n"
        "-- targetcurves: noqa: TC116\n"
    )
    write(here, {"a.curve": text})
    found = findings(capsys, "--ignore", "TC116", "a.curve")
    messages = [(c, r, m) for c, r, m in found]
    assert messages == [
        ("TC901", 1, "unused blanket `noqa` directive"),
        ("TC901", 2, "unused `noqa` directive (unused: `unknown-curve-key`; unknown: `TC999`; duplicated: `TC113`)"),
        ("TC901", 3, "unused `noqa` directive (unused: `TC106`; duplicated: `TC113`)"),
        ("TC901", 4, "unused file-wide `noqa` directive (non-enabled: `TC116`)"),
    ]


def test_unused_noqa_is_a_warning_and_can_be_switched_off(here, capsys):
    write(here, {"a.curve": "input = { 0, 1 } -- noqa\noutput = { 0, 1 }\n"})
    run = lint(capsys, "--output-format", "json", "a.curve")
    assert run.code == 0 and run.json()[0]["severity"] == "warning" and run.json()[0]["name"] == "unused-noqa"
    assert findings(capsys, "--ignore", "unused-noqa", "a.curve") == []


@pytest.mark.parametrize(
    "before, after",
    [
        # alone on its line: the line goes
        ("input = { 0, 1 }\n-- noqa: TC113\noutput = { 0, 1 }\n", "input = { 0, 1 }\noutput = { 0, 1 }\n"),
        # at the end of a line: the comment and the blanks before it go
        ("input = { 0, 1 }   -- noqa\noutput = { 0, 1 }\n", "input = { 0, 1 }\noutput = { 0, 1 }\n"),
        # after other comment text: only the directive goes
        ("input = { 0, 1 } -- why -- noqa\noutput = { 0, 1 }\n", "input = { 0, 1 } -- why\noutput = { 0, 1 }\n"),
        # followed by an explanation: the explanation stays a comment
        (
            "input = { 0, 1 } -- noqa: TC113 because\noutput = { 0, 1 }\n",
            "input = { 0, 1 } -- because\noutput = { 0, 1 }\n",
        ),
        # only the unused codes go
        (
            "input = { 0, 1 }\noutput = { 0, 1 }\ncolour = 1 -- noqa: TC106, TC113\n",
            "input = { 0, 1 }\noutput = { 0, 1 }\ncolour = 1 -- noqa: TC113\n",
        ),
        # the last line, without a line ending
        ("input = { 0, 1 }\noutput = { 0, 1 }\n-- targetcurves: noqa: TC106", "input = { 0, 1 }\noutput = { 0, 1 }"),
        # CRLF files keep their line endings
        ("input = { 0, 1 }\r\n-- noqa\r\noutput = { 0, 1 }\r\n", "input = { 0, 1 }\r\noutput = { 0, 1 }\r\n"),
    ],
)
def test_fix_removes_unused_directives(here, capsys, before, after):
    (here / "a.curve").write_bytes(before.encode())
    run = lint(capsys, "--fix", "a.curve")
    assert run.code == 0, run.out + run.err
    assert (here / "a.curve").read_bytes().decode() == after
    assert "1 fixed, 0 remaining" in run.out


# ---- a directive used through an include, mistyped codes -------------------------------------

INCLUDER = 'c = {\n\tinput = { 0, 1 }\n\toutput = { 0, 1 }\n\tinclude "part.graphics"\n}\n'
PART = 'pre_behavior = "cycle" -- noqa: TC111\n'


def test_a_directive_used_through_an_include_is_not_unused(here, capsys):
    write(here, {"a.graphics": INCLUDER, "part.graphics": PART})
    alone = lint(capsys, "--output-format", "concise", "--no-cache", "part.graphics")
    assert "TC901" in alone.out  # linted alone, nothing there needs it
    run = lint(capsys, "--output-format", "concise", "--no-cache", ".")
    assert "TC901" not in run.out and "TC111" not in run.out
    for jobs in ("1", "2"):
        run = lint(capsys, "--fix", "--jobs", jobs, "--no-cache", ".")
        assert (here / "part.graphics").read_text() == PART, run
        assert "All checks passed!" in run.out


def test_the_cache_keeps_the_directive_used_through_an_include(here, capsys):
    write(here, {"a.graphics": INCLUDER, "part.graphics": PART})
    for _ in range(2):  # the second run reads the cache
        run = lint(capsys, "--output-format", "concise", ".")
        assert "TC901" not in run.out


@pytest.mark.parametrize("codes", ["TC1O6", "TC106x", "TC", ",,,", "", " ", "TC106x, input-order"])
def test_a_mistyped_code_silences_nothing_and_is_reported(here, capsys, codes):
    write(here, {"a.curve": f"input = {{ 1, 0 }} -- noqa: {codes}\noutput = {{ 0, 1 }}\n"})
    run = lint(capsys, "--output-format", "concise", "--no-cache", "a.curve")
    if "input-order" in codes:
        assert "TC106 " not in run.out  # the valid name still silences
    else:
        assert "TC106 " in run.out
    assert "TC901" in run.out and "unknown" in run.out


@pytest.mark.parametrize("tail", ["checked by hand", "- checked", "(by hand)", "— see the wiki", "Checked"])
def test_an_explanation_after_the_codes_is_not_a_code(here, capsys, tail):
    write(here, {"a.curve": f"input = {{ 1, 0 }} -- noqa: TC106 {tail}\noutput = {{ 0, 1 }}\n"})
    run = lint(capsys, "--output-format", "concise", "--no-cache", "a.curve")
    assert run.out.strip() == "All checks passed!"


# ---- regions: `-- targetcurves: disable=...` ... `-- targetcurves: enable=...` ----------------

BAD = "{ input = { 1, 0 }, output = { 0, 1 } }"


def _regions(here, capsys, lines: list[str]) -> list[str]:
    write(here, {"r.graphics": "\n".join(lines) + "\n"})
    run = lint(capsys, "--output-format", "concise", "--no-cache", "r.graphics")
    return [
        line.split(": ", 1)[0].split(":")[1] + " " + line.split(": ", 1)[1].split(" ")[0]
        for line in run.out.splitlines()
        if line.startswith("r.graphics")
    ]


def test_a_region_silences_its_codes_until_enabled(here, capsys):
    found = _regions(
        here,
        capsys,
        [
            "-- targetcurves: disable=TC106",
            f"a = {BAD}",
            f"b = {BAD}",
            "-- targetcurves: enable=TC106",
            f"c = {BAD}",
        ],
    )
    assert found == ["5 TC106"]


def test_disable_without_codes_silences_everything_until_enable(here, capsys):
    found = _regions(here, capsys, ["-- targetcurves: disable", f"a = {BAD}", "-- targetcurves: enable", f"b = {BAD}"])
    assert found == ["4 TC106"]


def test_an_open_region_runs_to_the_end_of_the_file(here, capsys):
    assert _regions(here, capsys, [f"a = {BAD}", "-- targetcurves: disable=input-order", f"b = {BAD}"]) == ["1 TC106"]


def test_enable_of_one_code_leaves_the_others_disabled(here, capsys):
    found = _regions(
        here,
        capsys,
        [
            "-- targetcurves: disable=TC106, TC116",
            'a = { input = { 0 }, output = { 0 }, pre_behaviour = "cycle" }',
            f"b = {BAD}",
            "-- targetcurves: enable=TC106",
            f"c = {BAD}",
            'd = { input = { 0 }, output = { 0 }, pre_behaviour = "cycle" }',
        ],
    )
    assert found == ["5 TC106"]


def test_unused_unmatched_and_unknown_regions_are_tc901(here, capsys):
    write(
        here,
        {
            "r.graphics": "\n".join(
                [
                    "-- targetcurves: disable=TC114,TC1O6",
                    f"a = {BAD}",
                    "-- targetcurves: enable=TC115",
                ]
            )
            + "\n"
        },
    )
    run = lint(capsys, "--output-format", "concise", "--no-cache", "r.graphics")
    assert "r.graphics:1:1: TC901 unused `disable` region (unused: `TC114`; unknown: `TC1O6`)" in run.out
    assert "r.graphics:3:1: TC901 `enable` that closes no region (unmatched: `TC115`)" in run.out
    assert "r.graphics:2:20: TC106" in run.out


def test_a_noqa_on_a_tables_opening_line_covers_that_line_only(here, capsys):
    write(here, {"a.graphics": "c = { -- noqa: TC106\n\tinput = { 1, 0 },\n\toutput = { 0, 1 }\n}\n"})
    run = lint(capsys, "--output-format", "concise", "--no-cache", "a.graphics")
    assert "a.graphics:2:" in run.out and "TC106" in run.out
