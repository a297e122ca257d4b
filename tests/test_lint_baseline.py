"""`lint --add-noqa`: a baseline. After it a second run finds nothing (but what cannot be
silenced), the data are unchanged, existing directives are merged, and a second --add-noqa adds
nothing."""

from __future__ import annotations

import pytest
from hypothesis import given
from hypothesis import strategies as st

from lint_support import lint, write
from targetcurves.data.loader import Loader


@pytest.fixture
def here(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    return tmp_path


def _data(path):
    loaded = Loader(follow_includes=False).loads(path.read_bytes(), str(path))
    return loaded.table


def test_add_noqa_silences_every_finding_and_merges_existing_directives(here, capsys):
    text = (
        "a = { input = { 1, 0 }, output = { 0, 1 } } -- from the exporter\n"
        'b = { input = { 1, 0 }, output = { 0 }, pre_behaviour = "cycle" } -- noqa: TC106 checked by hand\n'
        'c = { input = { 0 }, output = { 0 }, pre_behaviour = "cycle", post_behaviour = "cycle" }\n'
    )
    write(here, {"a.graphics": text})
    before = _data(here / "a.graphics")
    run = lint(capsys, "--add-noqa", "--no-cache", "a.graphics")
    assert run.code == 0
    new = (here / "a.graphics").read_text()
    lines = new.splitlines()
    assert lines[0].endswith("-- from the exporter -- noqa: TC106")
    assert lines[1].count("noqa") == 1 and "-- noqa: TC106, TC" in lines[1] and lines[1].endswith("checked by hand")
    assert lines[2].endswith("} -- noqa: TC116")
    assert _data(here / "a.graphics") == before
    assert "Added" in run.err and "noqa directive" in run.err
    assert lint(capsys, "--no-cache", "--output-format", "concise", "a.graphics").out.strip() == "All checks passed!"
    again = lint(capsys, "--add-noqa", "--no-cache", "a.graphics")
    assert "Added 0 noqa directives." in again.err
    assert (here / "a.graphics").read_text() == new


def test_a_line_ending_in_a_long_comment_is_reported_and_the_rest_is_done(here, capsys):
    text = (
        "a = { input = { 1, 0 }, output = { 0, 1 } }\nb = { input = { 1, 0 }, output = { 0, 1 } } --[[ a\nlong one ]]\n"
    )
    write(here, {"a.graphics": text})
    run = lint(capsys, "--add-noqa", "--no-cache", "a.graphics")
    assert "a.graphics:2: no `noqa` added (the line ends inside a long comment)" in run.err
    assert "Added 1 noqa directive to 1 file." in run.err
    assert (here / "a.graphics").read_text().splitlines()[0].endswith("-- noqa: TC106")


def test_findings_reached_through_an_include_get_their_noqa_in_the_included_file(here, capsys):
    write(
        here,
        {
            "a.graphics": 'c = {\n\tinput = { 0, 1 }\n\toutput = { 0, 1 }\n\tinclude "part.graphics"\n}\n',
            "part.graphics": 'pre_behavior = "cycle"\n',
        },
    )
    lint(capsys, "--add-noqa", "--no-cache", ".")
    assert (here / "part.graphics").read_text() == 'pre_behavior = "cycle" -- noqa: TC111\n'
    assert lint(capsys, "--no-cache", "--output-format", "concise", ".").out.strip() == "All checks passed!"


def test_add_noqa_is_refused_with_fix_and_standard_input(here, capsys):
    assert lint(capsys, "--add-noqa", "--fix", ".").code == 2
    assert lint(capsys, "--add-noqa", "-").code == 2


_BAD = [
    "{ input = { 1, 0 }, output = { 0, 1 } }",
    '{ input = { 0 }, output = { 0 }, pre_behaviour = "cycle" }',
    '{ input = { 0, 1 }, output = { 0, 1 }, pre_behavior = "cycle" }',
    '{ input = { 0, 1 }, output = { 0, 1 }, interpolation = "lienar" }',
    "{ input = { 0, 1 }, output = { 0, 1 } }",
]
_TAILS = ["", " -- a note", " -- noqa: TC106", " -- noqa: TC1O6", " -- noqa:", " -- why -- noqa: TC116 by hand", "\t"]


@given(
    st.lists(st.tuples(st.sampled_from(_BAD), st.sampled_from(_TAILS), st.booleans()), min_size=1, max_size=6),
    st.sampled_from(["\n", "\r\n"]),
)
def test_a_baseline_is_idempotent_and_keeps_the_data(tmp_path_factory, entries, newline):
    here = tmp_path_factory.mktemp("baseline")
    lines = []
    for number, (value, tail, nested) in enumerate(entries):
        entry = f"k{number} = {value}{tail}"
        lines.append(f"group{number} = {{\n\t{entry}\n}}" if nested else entry)
    path = here / "a.graphics"
    path.write_bytes(newline.join(lines).replace("\n", newline).encode() + newline.encode())
    before = _data(path)
    from targetcurves.cli import main

    assert main(["lint", "--add-noqa", "--no-cache", "-s", str(path)]) == 0
    once = path.read_bytes()
    assert _data(path) == before
    assert main(["lint", "--no-cache", "-s", str(path)]) == 0
    from targetcurves.lint import LintOptions, lint_paths

    # what remains is about the noqa comments the file had (unused or mistyped codes: TC901,
    # which cannot be silenced and which `--fix` mends)
    remaining = lint_paths([str(path)], LintOptions(cache=False)).findings
    assert all(f.code == "TC901" for f in remaining)
    if not any("noqa" in tail for _, tail, _ in entries):
        assert remaining == []
    assert main(["lint", "--add-noqa", "--no-cache", "-s", str(path)]) == 0
    assert path.read_bytes() == once
