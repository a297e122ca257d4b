"""`--fix`, `--diff`, `--unsafe-fixes`: fixes applied to a fixpoint, each pass proven (the file
still loads, its data changed only where the fix edited, the finding is gone); files written
atomically with their permissions, never when they would not parse."""

from __future__ import annotations

import os
import re
import stat

import pytest
from users import as_unprivileged

from lint_support import BAD_ORDER, GOOD, MISSPELT, lint, write
from targetcurves.core.diagnostics import Diagnostic, Edit, Fix
from targetcurves.lint import engine, fixes
from targetcurves.text.syntax import Keyed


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

            def wrapped(loaded, rules=None, **options):
                found = list(check(loaded, rules, **options))
                top = next(iter(loaded.documents.values()), None)
                return found + (list(make(top)) if top is not None else [])

            return wrapped, known

        monkeypatch.setattr(engine, "_rule_check", patched)

    return install


def too_many_x(document, applicability="safe"):
    """`-- xxx` (a comment: a safe fix must not change what the file means) or `xxx = 1` (a key:
    only an unsafe fix may rename it): one x too many, fixed by removing one (so `xxxx` takes
    three passes)."""
    for entry in document.entries:
        if isinstance(entry, Keyed) and re.fullmatch(r"xx+", str(entry.key.value)):
            key = entry.key
            edit = Edit(key.source.path, key.start, key.start + 1, "")
            yield Diagnostic(
                "TC113",
                f"`{key.value}` has an x too many",
                key.span,
                "warning",
                fix=Fix("remove an x", (edit,), applicability),
            )
    source = document.source
    for comment in document.comments:
        found = re.fullmatch(r"--\s*(xx+)", comment.text)
        if found:
            start = comment.start + found.start(1)
            yield Diagnostic(
                "TC113",
                f"`{found.group(1)}` has an x too many",
                source.span(comment.start, comment.end),
                "warning",
                fix=Fix("remove an x", (Edit(source.path, start, start + 1, ""),), applicability),
            )


def test_fix_applies_safe_fixes_and_reports_what_remains(here, capsys):
    write(
        here, {"a.curve": 'input = { 1, 0 }\noutput = { 0, 1 }\npre_behavior = "cycle"\npost_behaviour = "constnt"\n'}
    )
    run = lint(capsys, "--fix", "--output-format", "concise", "a.curve")
    assert (
        here / "a.curve"
    ).read_text() == 'input = { 1, 0 }\noutput = { 0, 1 }\npre_behaviour = "cycle"\npost_behaviour = "constant"\n'
    assert run.out.splitlines() == [
        "a.curve:1:14: TC106 input 2 (0) is less than input 1 (1): inputs must be strictly increasing",
        "Found 3 problems (2 fixed, 1 remaining).",
    ]
    assert run.code == 1


def test_fix_keeps_permissions_bom_and_line_endings_and_writes_atomically(here, capsys):
    path = here / "a.curve"
    path.write_bytes(b'\xef\xbb\xbfinput = { 0, 1 }\r\noutput = { 0, 1 }\r\npre_behavior = "cycle"\r\n')
    os.chmod(path, 0o751)
    inode = path.stat().st_ino
    run = lint(capsys, "--fix", "a.curve")
    assert run.code == 0
    assert path.read_bytes() == b'\xef\xbb\xbfinput = { 0, 1 }\r\noutput = { 0, 1 }\r\npre_behaviour = "cycle"\r\n'
    assert stat.S_IMODE(path.stat().st_mode) == 0o751
    assert path.stat().st_ino != inode  # a new file renamed over the old one
    assert sorted(p.name for p in here.iterdir()) == ["a.curve"]  # no temporary file left


def test_fix_iterates_to_a_fixpoint(here, capsys, fake_rule):
    fake_rule(too_many_x)
    write(here, {"a.graphics": "-- xxxx\n"})
    run = lint(capsys, "--fix", "a.graphics")
    assert (here / "a.graphics").read_text() == "-- x\n"
    assert "Found 3 problems (3 fixed, 0 remaining)." in run.out
    assert run.code == 0


def test_fix_stops_after_ten_passes(here, capsys, fake_rule):
    fake_rule(too_many_x)
    write(here, {"a.graphics": "-- " + "x" * 14 + "\n"})
    run = lint(capsys, "--fix", "a.graphics")
    assert (here / "a.graphics").read_text() == "-- " + "x" * 4 + "\n"
    assert "fixes did not settle after 10 passes" in run.err


def test_a_fix_that_breaks_the_syntax_is_never_written(here, capsys, fake_rule):
    def breaking(document):
        for entry in document.entries:
            if isinstance(entry, Keyed) and entry.key.value == "broken":
                key = entry.key
                yield Diagnostic(
                    "TC113",
                    "a bad fix",
                    key.span,
                    "warning",
                    fix=Fix("break it", (Edit(key.source.path, key.start, key.end, "{{"),)),
                )

    fake_rule(breaking)
    original = "broken = 1\n-- xx\n"
    write(here, {"a.graphics": original})
    fake_rule(lambda d: [*breaking(d), *too_many_x(d)])
    run = lint(capsys, "--fix", "--output-format", "concise", "a.graphics")
    # the good fix is applied, the bad one refused with the reason, the file still loads
    assert (here / "a.graphics").read_text() == "broken = 1\n-- x\n"
    assert "a.graphics:1:1: TC113 a bad fix: its fix was not applied (the fixed text would not load" in run.err
    assert "a.graphics:1:1: TC113 a bad fix" in run.out


def test_a_fix_that_changes_data_it_does_not_edit_is_refused(here, capsys, fake_rule):
    def shifting(document):
        # "remove the first number" of `t = { 1, 2, 3 }`: every later position shifts
        for entry in document.entries:
            if isinstance(entry, Keyed) and entry.key.value == "t":
                table = entry.value
                start = table.start + 2
                yield Diagnostic(
                    "TC113",
                    "drop the first",
                    entry.key.span,
                    "warning",
                    fix=Fix("drop it", (Edit(table.source.path, start, start + 3, ""),)),
                )

    fake_rule(shifting)
    write(here, {"a.graphics": "t = { 1, 2, 3 }\n"})
    run = lint(capsys, "--fix", "a.graphics")
    assert (here / "a.graphics").read_text() == "t = { 1, 2, 3 }\n"
    assert "its fix was not applied (it would change `t.2`, which the fix does not edit)" in run.err


def test_a_fix_that_leaves_its_finding_is_refused(here, capsys, fake_rule):
    def idle(document):
        for entry in document.entries:
            key = entry.key
            yield Diagnostic(
                "TC113",
                "never fixed",
                key.span,
                "warning",
                fix=Fix("rewrite the same", (Edit(key.source.path, key.start, key.end, key.text),)),
            )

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

from targetcurves.data.loader import Loader  # noqa: E402
from targetcurves.facts.constants import BEHAVIOURS  # noqa: E402
from targetcurves.lint import LintOptions, lint_paths  # noqa: E402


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
        body = [
            f"  input = {{ {', '.join(map(str, fields['input']))} }}",
            f"  output = {{ {', '.join(map(str, fields['output']))} }}",
        ]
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


# ---- a fix must keep what the file means (its curves as evaluated, the rest of its data) ----

CYCLING = 'curve = {\n\tinput = { 0, 1 }\n\toutput = { 0, 1 }\n\tpre_behavior = "cycle"\n%s}\n'


def test_a_rename_that_a_later_nil_undoes_is_refused(here, capsys):
    original = CYCLING % "\tpre_behaviour = nil\n"
    write(here, {"a.graphics": original})
    run = lint(capsys, "--fix", "a.graphics")
    assert (here / "a.graphics").read_text() == original
    assert (
        "TC111" in run.err and "its fix was not applied (it would change the behaviours of the curve `curve`" in run.err
    )
    assert "0 fixed" in run.out or "fixed" not in run.out


def test_a_rename_that_an_included_nil_undoes_is_refused(here, capsys):
    original = CYCLING % '\tinclude "reset.graphics"\n'
    write(here, {"a.graphics": original, "reset.graphics": "pre_behaviour = nil\n"})
    run = lint(capsys, "--fix", "a.graphics")
    assert (here / "a.graphics").read_text() == original
    assert "its fix was not applied (it would change the behaviours of the curve `curve`" in run.err


def test_the_rename_is_made_when_nothing_undoes_it(here, capsys):
    write(here, {"a.graphics": CYCLING % ""})
    lint(capsys, "--fix", "a.graphics")
    assert 'pre_behaviour = "cycle"' in (here / "a.graphics").read_text()


def test_a_safe_fix_that_changes_data_outside_the_curves_is_refused(here, capsys, fake_rule):
    fake_rule(too_many_x)
    write(here, {"a.graphics": "xx = 1\n"})
    run = lint(capsys, "--fix", "a.graphics")
    assert (here / "a.graphics").read_text() == "xx = 1\n"
    assert "its fix was not applied (it would change `xx`)" in run.err


def test_a_file_with_a_missing_include_gets_the_fixes_that_can_be_proven(here, capsys):
    text = (
        'a = {\n\tinput = { 0, 1 }\n\toutput = { 0, 1 }\n\tpre_behavior = "cycle"\n}\n'
        'b = {\n\tinput = { 0, 1 }\n\toutput = { 0, 1 }\n\tpre_behavior = "cycle"\n\tinclude "gone.graphics"\n}\n'
        'include "gone-too.graphics"\n'
    )
    write(here, {"m.graphics": text})
    run = lint(capsys, "--fix", "--output-format", "concise", "m.graphics")
    fixed = (here / "m.graphics").read_text()
    # `a` is fixed; `b` holds the failed include, so what it means is not known: left alone
    assert fixed.count('pre_behaviour = "cycle"') == 1 and fixed.index("pre_behaviour") < fixed.index("b = {")
    assert "Found 3 problems (1 fixed, 2 remaining)." in run.out
    assert run.code == 1  # the include errors remain


def test_a_failure_deeper_in_an_include_blocks_the_fixes_of_the_curve_holding_it(here, capsys):
    text = (
        'a = {\n\tinput = { 0, 1 }\n\toutput = { 0, 1 }\n\tpre_behavior = "cycle"\n}\n'
        'b = {\n\tinput = { 0, 1 }\n\toutput = { 0, 1 }\n\tpre_behavior = "cycle"\n\tinclude "sub.graphics"\n}\n'
    )
    write(here, {"m.graphics": text, "sub.graphics": 'include "gone.graphics"\n'})
    run = lint(capsys, "--fix", "--output-format", "concise", "m.graphics")
    fixed = (here / "m.graphics").read_text()
    assert fixed.count('pre_behaviour = "cycle"') == 1 and fixed.index("pre_behaviour") < fixed.index("b = {")
    assert (
        "m.graphics:9:2: TC111 `pre_behavior` is the other spelling of `pre_behaviour`: write `pre_behaviour`: its fix "
        "was not applied (a file included at line 10 inside the curve `b` could not be loaded completely)"
    ) in run.err


def test_a_file_that_does_not_parse_reports_its_fixes_as_not_applied(here, capsys):
    original = 'c = {\n\tinput = { 0, 1 }\n\toutput = { 0, 1 }\n\tpre_behavior = "cycle"\n}\nd = {\n'
    write(here, {"a.graphics": original})
    run = lint(capsys, "--fix", "a.graphics")
    assert (here / "a.graphics").read_text() == original
    if "TC111" in run.out:  # the parser recovered far enough to lint the curve
        assert "its fix was not applied (the file does not parse)" in run.err


def test_a_file_that_cannot_be_written_is_an_error_and_claims_no_fix(here, capsys):
    original = CYCLING % ""
    write(here, {"a.graphics": original})
    os.chmod(here / "a.graphics", 0o444)
    run = lint(capsys, "--fix", "a.graphics")
    assert (here / "a.graphics").read_text() == original
    assert "cannot write the file: permission denied: the file is read-only; no fix was applied" in run.out
    assert "fixed" not in run.out.splitlines()[-1] or "0 fixed" in run.out
    assert run.code == 2


def test_a_file_changed_while_fixing_is_not_overwritten(here, capsys, monkeypatch):
    original = CYCLING % ""
    write(here, {"a.graphics": original})
    real_fix_file = fixes.fix_file

    def edited_meanwhile(path, *args, **kwargs):
        (here / "a.graphics").write_text(original + "-- saved by an editor\n")
        return real_fix_file(path, *args, **kwargs)

    monkeypatch.setattr(fixes, "fix_file", edited_meanwhile)
    run = lint(capsys, "--fix", "a.graphics")
    assert (here / "a.graphics").read_text() == original + "-- saved by an editor\n"
    assert "changed while formatting; run again" in run.out
    assert run.code == 2


def test_fix_writes_through_a_symlink_and_keeps_hard_links(here, capsys):
    (here / "real").mkdir()
    write(here, {"real/a.graphics": CYCLING % "", "b.graphics": CYCLING % ""})
    (here / "link.graphics").symlink_to("real/a.graphics")
    os.link(here / "b.graphics", here / "other-name.txt")
    lint(capsys, "--fix", "link.graphics", "b.graphics")
    assert (here / "link.graphics").is_symlink()
    assert 'pre_behaviour = "cycle"' in (here / "real" / "a.graphics").read_text()
    assert 'pre_behaviour = "cycle"' in (here / "other-name.txt").read_text()
    assert (here / "other-name.txt").stat().st_ino == (here / "b.graphics").stat().st_ino


def test_a_read_only_folder_is_cannot_write_not_an_internal_error():
    """Run as a user who is not root (root may write into any folder): tests/users.py."""
    import contextlib
    import io
    import shutil
    import tempfile
    from pathlib import Path

    from targetcurves.cli import main

    # as root the child cannot read root's site-packages: a first run here imports all it needs
    warm = Path(tempfile.mkdtemp())
    write(warm, {"a.graphics": CYCLING % ""})
    with contextlib.redirect_stdout(io.StringIO()), contextlib.redirect_stderr(io.StringIO()):
        main(["lint", "--fix", "--no-cache", str(warm / "a.graphics")])
    shutil.rmtree(warm)
    folder = Path(tempfile.mkdtemp(dir="/tmp"))

    def fix_there() -> tuple[int, str, str]:
        out, err = io.StringIO(), io.StringIO()
        here = os.getcwd()
        try:
            os.chdir(folder)
            with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
                code = main(["lint", "--fix", "--no-cache", "a.graphics"])
        finally:
            os.chdir(here)
        return code, out.getvalue(), err.getvalue()

    try:
        write(folder, {"a.graphics": CYCLING % ""})
        os.chmod(folder / "a.graphics", 0o666)
        os.chmod(folder, 0o555)
        code, out, err = as_unprivileged(fix_there)
        assert code == 2, (out, err)
        assert "cannot write the file: the folder . is not writable" in out, (out, err)
        assert "Traceback" not in err and "internal error" not in err
        assert "fixed" not in out.splitlines()[-1]
        assert (folder / "a.graphics").read_text() == CYCLING % ""
    finally:
        os.chmod(folder, 0o755)
        shutil.rmtree(folder)


def test_proving_a_rename_needs_no_numpy(here):
    """The same numbers read evaluate the same: a TC111 fix is proven without the evaluator."""
    import subprocess
    import sys

    write(here, {"a.graphics": CYCLING % ""})
    script = (
        "import sys\nfrom targetcurves.cli import main\n"
        "code = main(['lint', '--fix', '--no-cache', '-q', 'a.graphics'])\n"
        "print('numpy' in sys.modules, code)\n"
    )
    done = subprocess.run([sys.executable, "-c", script], cwd=here, capture_output=True, text=True)
    assert done.stdout.split()[-2:] == ["False", "0"], done
    assert 'pre_behaviour = "cycle"' in (here / "a.graphics").read_text()
