"""`--fix`, `--diff`, `--unsafe-fixes`: fixes applied to a fixpoint, each pass proven (the file
still loads, its data changed only where the fix edited, the finding is gone); files written
atomically with their permissions, never when they would not parse."""

from __future__ import annotations

import os
import re
import stat

import pytest

from lint_support import BAD_ORDER, GOOD, MISSPELT, lint, write
from targetcurves.diagnostics import Diagnostic, Edit, Fix
from targetcurves.lint import engine, fixes
from targetcurves.syntax import Keyed


@pytest.fixture
def here(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    return tmp_path


@pytest.fixture
def fake_rule(monkeypatch):
    """Add findings made by `make(document)` to those of the real rules (reported as TC113,
    a code the configuration knows; these files hold no curve, so the real TC113 is silent)."""

    def install(make):
        real = engine._rule_check

        def patched():
            check, known = real()

            def wrapped(loaded, rules=None):
                found = list(check(loaded, rules))
                top = next(iter(loaded.documents.values()), None)
                return found + (list(make(top)) if top is not None else [])

            return wrapped, known

        monkeypatch.setattr(engine, "_rule_check", patched)

    return install


def too_many_x(document, applicability="safe"):
    """`xxx = 1`: one x too many, fixed by removing one (so `xxxx` takes three passes)."""
    for entry in document.entries:
        if isinstance(entry, Keyed) and re.fullmatch(r"xx+", str(entry.key.value)):
            key = entry.key
            edit = Edit(key.source.path, key.start, key.start + 1, "")
            yield Diagnostic("TC113", f"`{key.value}` has an x too many", key.span, "warning",
                             fix=Fix("remove an x", (edit,), applicability))


def test_fix_applies_safe_fixes_and_reports_what_remains(here, capsys):
    write(here, {"a.curve": 'input = { 1, 0 }\noutput = { 0, 1 }\npre_behavior = "cycle"\npost_behaviour = "constnt"\n'})
    run = lint(capsys, "--fix", "--output-format", "concise", "a.curve")
    assert (here / "a.curve").read_text() == 'input = { 1, 0 }\noutput = { 0, 1 }\npre_behaviour = "cycle"\npost_behaviour = "constant"\n'
    assert run.out.splitlines() == [
        "a.curve:1:14: TC106 input 2 (0) is less than input 1 (1): inputs must be strictly increasing",
        "Found 3 problems (2 fixed, 1 remaining).",
    ]
    assert run.code == 1


def test_fix_keeps_permissions_bom_and_line_endings_and_writes_atomically(here, capsys):
    path = here / "a.curve"
    path.write_bytes(b"\xef\xbb\xbfinput = { 0, 1 }\r\noutput = { 0, 1 }\r\npre_behavior = \"cycle\"\r\n")
    os.chmod(path, 0o751)
    inode = path.stat().st_ino
    run = lint(capsys, "--fix", "a.curve")
    assert run.code == 0
    assert path.read_bytes() == b"\xef\xbb\xbfinput = { 0, 1 }\r\noutput = { 0, 1 }\r\npre_behaviour = \"cycle\"\r\n"
    assert stat.S_IMODE(path.stat().st_mode) == 0o751
    assert path.stat().st_ino != inode  # a new file renamed over the old one
    assert sorted(p.name for p in here.iterdir()) == ["a.curve"]  # no temporary file left


def test_fix_iterates_to_a_fixpoint(here, capsys, fake_rule):
    fake_rule(too_many_x)
    write(here, {"a.graphics": "xxxx = 1\n"})
    run = lint(capsys, "--fix", "a.graphics")
    assert (here / "a.graphics").read_text() == "x = 1\n"
    assert "Found 3 problems (3 fixed, 0 remaining)." in run.out
    assert run.code == 0


def test_fix_stops_after_ten_passes(here, capsys, fake_rule):
    fake_rule(too_many_x)
    write(here, {"a.graphics": "x" * 14 + " = 1\n"})
    run = lint(capsys, "--fix", "a.graphics")
    assert (here / "a.graphics").read_text() == "x" * 4 + " = 1\n"
    assert "fixes did not settle after 10 passes" in run.err


def test_a_fix_that_breaks_the_syntax_is_never_written(here, capsys, fake_rule):
    def breaking(document):
        for entry in document.entries:
            if isinstance(entry, Keyed) and entry.key.value == "broken":
                key = entry.key
                yield Diagnostic("TC113", "a bad fix", key.span, "warning",
                                 fix=Fix("break it", (Edit(key.source.path, key.start, key.end, "{{"),)))

    fake_rule(breaking)
    original = "broken = 1\nxx = 2\n"
    write(here, {"a.graphics": original})
    fake_rule(lambda d: [*breaking(d), *too_many_x(d)])
    run = lint(capsys, "--fix", "--output-format", "concise", "a.graphics")
    # the good fix is applied, the bad one refused with the reason, the file still loads
    assert (here / "a.graphics").read_text() == "broken = 1\nx = 2\n"
    assert "a.graphics:1:1: TC113 a bad fix: its fix was not applied (the fixed text would not load" in run.err
    assert "a.graphics:1:1: TC113 a bad fix" in run.out


def test_a_fix_that_changes_data_it_does_not_edit_is_refused(here, capsys, fake_rule):
    def shifting(document):
        # "remove the first number" of `t = { 1, 2, 3 }`: every later position shifts
        for entry in document.entries:
            if isinstance(entry, Keyed) and entry.key.value == "t":
                table = entry.value
                start = table.start + 2
                yield Diagnostic("TC113", "drop the first", entry.key.span, "warning",
                                 fix=Fix("drop it", (Edit(table.source.path, start, start + 3, ""),)))

    fake_rule(shifting)
    write(here, {"a.graphics": "t = { 1, 2, 3 }\n"})
    run = lint(capsys, "--fix", "a.graphics")
    assert (here / "a.graphics").read_text() == "t = { 1, 2, 3 }\n"
    assert "its fix was not applied (it would change `t.2`, which the fix does not edit)" in run.err


def test_a_fix_that_leaves_its_finding_is_refused(here, capsys, fake_rule):
    def idle(document):
        for entry in document.entries:
            key = entry.key
            yield Diagnostic("TC113", "never fixed", key.span, "warning",
                             fix=Fix("rewrite the same", (Edit(key.source.path, key.start, key.end, key.text),)))

    fake_rule(idle)
    write(here, {"a.graphics": "k = 1\n"})
    run = lint(capsys, "--fix", "a.graphics")
    assert "its fix was not applied (the finding is still there after it)" in run.err
    assert run.code == 0  # a warning remains


def test_unsafe_fixes_only_on_request(here, capsys, fake_rule):
    fake_rule(lambda d: too_many_x(d, "unsafe"))
    write(here, {"a.graphics": "xx = 1\n"})
    run = lint(capsys, "--fix", "a.graphics")
    assert (here / "a.graphics").read_text() == "xx = 1\n"
    assert "(unsafe fix: `--unsafe-fixes`)" in run.out
    run = lint(capsys, "a.graphics")
    assert "1 more with `--fix --unsafe-fixes`" in run.out
    lint(capsys, "--fix", "--unsafe-fixes", "a.graphics")
    assert (here / "a.graphics").read_text() == "x = 1\n"


def test_diff_shows_the_fixes_and_writes_nothing(here, capsys):
    write(here, {"a.curve": MISSPELT, "ok.curve": GOOD})
    run = lint(capsys, "--diff", ".")
    assert run.out == (
        "--- a.curve\n+++ a.curve\n@@ -1,3 +1,3 @@\n input = { 0, 1 }\n output = { 0, 1 }\n"
        '-pre_behavior = "constant"\n+pre_behaviour = "constant"\n'
    )
    assert run.err == "Would fix 1 problem.\n"
    assert run.code == 1
    assert (here / "a.curve").read_text() == MISSPELT


def test_diff_without_fixes_exits_0(here, capsys):
    write(here, {"bad.curve": BAD_ORDER})
    run = lint(capsys, "--diff", "bad.curve")
    assert run.out == "" and run.err == "No fixes available.\n" and run.code == 0


def test_diff_marks_a_missing_final_newline():
    assert fixes.unified_diff("a", "x = 1", "y = 1").endswith("+y = 1\n\\ No newline at end of file\n")


def test_a_file_that_does_not_parse_is_never_written(here, capsys):
    text = 'pre_behavior = "cycle"\ninput = {\n'
    write(here, {"a.curve": text})
    before = (here / "a.curve").stat().st_mtime_ns
    run = lint(capsys, "--fix", "a.curve")
    assert run.code == 1 and "TC001" in run.out
    assert (here / "a.curve").read_text() == text and (here / "a.curve").stat().st_mtime_ns == before


def test_fixes_in_an_included_file_are_made_by_that_file_only(here, capsys):
    write(here, {"top.graphics": 'fx = {\n  include "part.inc"\n}\n', "part.inc": MISSPELT})
    run = lint(capsys, "--fix", "--output-format", "concise", "top.graphics")
    assert (here / "part.inc").read_text() == MISSPELT  # not a linted file: left alone
    assert "part.inc:3:1: TC111" in run.out
    write(here, {"part.curves": MISSPELT, "top.graphics": 'fx = {\n  include "part.curves"\n}\n'})
    run = lint(capsys, "--fix", "--output-format", "concise", "top.graphics", "part.curves")
    assert (here / "part.curves").read_text().endswith('pre_behaviour = "constant"\n')
    assert run.out.splitlines() == ["Found 1 problem (1 fixed, 0 remaining)."]


def test_exit_non_zero_on_fix(here, capsys):
    write(here, {"a.curve": MISSPELT})
    assert lint(capsys, "--fix", "--exit-non-zero-on-fix", "a.curve").code == 1
    assert lint(capsys, "--fix", "--exit-non-zero-on-fix", "a.curve").code == 0  # nothing left to fix


def test_parallel_fix(here, capsys):
    for index in range(30):
        write(here, {f"f{index:02}.curve": MISSPELT if index % 2 else BAD_ORDER})
    run = lint(capsys, "--fix", "--jobs", "2", "--output-format", "concise", ".")
    assert run.out.splitlines()[-1] == "Found 30 problems (15 fixed, 15 remaining)."
    assert all("pre_behaviour" in (here / f"f{i:02}.curve").read_text() for i in range(1, 30, 2))


# ---- a property: whatever the misspellings, --fix changes exactly them ---------------------------

from hypothesis import given, settings  # noqa: E402
from hypothesis import strategies as st  # noqa: E402

from targetcurves.constants import BEHAVIOURS  # noqa: E402
from targetcurves.lint import LintOptions, lint_paths  # noqa: E402
from targetcurves.loader import Loader  # noqa: E402


@st.composite
def curve_files(draw):
    """A file of curves whose behaviour keys are spelt either way, with values sometimes
    misspelt by one dropped letter (a certain suggestion), some lines silenced with `-- noqa`,
    and what the fixed data must be."""
    lines, expected = [], {}
    for index in range(draw(st.integers(1, 4))):
        points = draw(st.integers(2, 5))
        name = f"c{index}"
        fields = {"input": list(range(points)), "output": [draw(st.integers(-9, 9)) for _ in range(points)]}
        body = [f"  input = {{ {', '.join(map(str, fields['input']))} }}",
                f"  output = {{ {', '.join(map(str, fields['output']))} }}"]
        for side in ("pre", "post"):
            if draw(st.booleans()):
                value = draw(st.sampled_from(BEHAVIOURS))
                written = value[:-1] if draw(st.booleans()) and value in ("constant", "oscillate") else value
                key = f"{side}_behavior" if draw(st.booleans()) else f"{side}_behaviour"
                silenced = draw(st.integers(0, 5)) == 0  # a silenced finding is not fixed either
                body.append(f'  {key} = "{written}"' + (" -- noqa" if silenced else ""))
                if silenced:
                    fields[key] = written
                else:
                    fields[f"{side}_behaviour"] = value
        lines += [f"{name} =", "{", *body, "}"]
        expected[name] = fields
    return "\n".join(lines) + "\n", expected


@settings(max_examples=25, deadline=None)
@given(curve_files())
def test_fix_changes_exactly_what_the_findings_name(tmp_path_factory, case):
    text, expected = case
    folder = tmp_path_factory.mktemp("prop")
    path = folder / "curves.graphics"
    path.write_text(text)
    cwd = os.getcwd()
    os.chdir(folder)
    try:
        report = lint_paths(["curves.graphics"], LintOptions(fix=True, cache=False, jobs=1, isolated=True))
    finally:
        os.chdir(cwd)
    fixed = Loader().load(path)
    assert not fixed.errors
    assert fixed.table.to_python() == expected  # renamed keys, corrected values, nothing else
    assert not [f for f in report.findings if f.code in ("TC107", "TC111", "TC901")]
    assert not report.messages  # every fix passed its proof
