"""`targetcurves format`: rewriting, --check, --diff, standard input, configuration, errors."""

import os
import stat
import subprocess
import sys

import pytest
from conftest import EXAMPLES, ROOT

from targetcurves.cli import format as format_command
from targetcurves.cli import main

UGLY = "a={1,2}\nb  =  2\n"
PRETTY = "a = { 1, 2 }\nb = 2\n"


@pytest.fixture
def project(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    (tmp_path / "pyproject.toml").write_text("[project]\nname = 'x'\n")
    return tmp_path


def test_rewrites_files_and_reports(project, capsys):
    (project / "a.graphics").write_text(UGLY)
    (project / "b.curve").write_text(PRETTY)
    (project / "notes.txt").write_text(UGLY)
    assert main(["format", "."]) == 0
    assert (project / "a.graphics").read_text() == PRETTY
    assert (project / "notes.txt").read_text() == UGLY  # not a Targetware file
    assert capsys.readouterr().out == "1 file reformatted, 1 file left unchanged\n"


def test_an_unchanged_file_is_not_written(project):
    path = project / "a.graphics"
    path.write_text(PRETTY)
    os.utime(path, (1, 1))
    assert main(["format", "a.graphics"]) == 0
    assert path.stat().st_mtime == 1


def test_writing_keeps_permissions_bom_and_line_endings(project):
    path = project / "a.graphics"
    path.write_bytes("\ufeffa={1,2}\r\nb  =  2\r\n".encode())
    path.chmod(0o640)
    assert main(["format", "a.graphics"]) == 0
    assert path.read_bytes() == "\ufeffa = { 1, 2 }\r\nb = 2\r\n".encode()
    assert stat.S_IMODE(path.stat().st_mode) == 0o640


def test_check_lists_what_would_change_and_writes_nothing(project, capsys):
    (project / "a.graphics").write_text(UGLY)
    (project / "b.graphics").write_text(PRETTY)
    assert main(["format", "--check", "."]) == 1
    assert (project / "a.graphics").read_text() == UGLY
    out = capsys.readouterr().out
    assert out == "Would reformat: a.graphics\n1 file would be reformatted, 1 file already formatted\n"
    assert main(["format", "--check", "b.graphics"]) == 0


def test_diff_prints_a_unified_diff(project, capsys):
    (project / "a.graphics").write_text(UGLY)
    assert main(["format", "--diff", "a.graphics"]) == 1
    captured = capsys.readouterr()
    assert captured.out.splitlines() == [
        "--- a.graphics",
        "+++ a.graphics",
        "@@ -1,2 +1,2 @@",
        "-a={1,2}",
        "-b  =  2",
        "+a = { 1, 2 }",
        "+b = 2",
    ]
    assert "1 file would be reformatted" in captured.err  # standard output is the patch alone
    assert (project / "a.graphics").read_text() == UGLY


def test_diff_marks_a_missing_final_newline(project, capsys):
    (project / "a.graphics").write_text("a=1")
    main(["format", "--diff", "a.graphics"])
    assert "-a=1\n\\ No newline at end of file\n+a = 1\n" in capsys.readouterr().out


def test_a_file_that_does_not_parse_is_reported_and_left_alone(project, capsys):
    (project / "bad.graphics").write_text("a = {\n  b = ,\n")
    (project / "good.graphics").write_text(UGLY)
    assert main(["format", "."]) == 1  # a syntax error (TC001) is an error finding
    assert (project / "bad.graphics").read_text() == "a = {\n  b = ,\n"
    assert (project / "good.graphics").read_text() == PRETTY
    captured = capsys.readouterr()
    assert "bad.graphics:2:7: TC001" in captured.err
    assert "2 |   b = ," in captured.err and "^" in captured.err
    assert "1 file reformatted, 1 file could not be formatted" in captured.out


def test_a_missing_path_is_an_error(project, capsys):
    assert main(["format", "nowhere.graphics"]) == 2
    assert "nowhere.graphics" in capsys.readouterr().err


def test_invalid_utf8_is_reported_with_its_position(project, capsys):
    (project / "a.graphics").write_bytes(b'a = 1\nb = "\xff"\n')
    assert main(["format", "a.graphics"]) == 1  # a syntax error (TC001) is an error finding
    assert "a.graphics:2:6" in capsys.readouterr().err


def test_standard_input_to_standard_output(project, monkeypatch, capsysbinary):
    monkeypatch.setattr(sys, "stdin", _Stdin(b"a={1,2}\r\n"))
    assert main(["format", "-"]) == 0
    assert capsysbinary.readouterr().out == b"a = { 1, 2 }\r\n"


def test_standard_input_check_and_errors(project, monkeypatch, capsys):
    monkeypatch.setattr(sys, "stdin", _Stdin(UGLY.encode()))
    assert main(["format", "--check", "--stdin-filename", "x.graphics"]) == 1
    assert capsys.readouterr().out == "Would reformat: x.graphics\n"
    monkeypatch.setattr(sys, "stdin", _Stdin(b"a = {"))
    assert main(["format", "--stdin-filename", "x.graphics"]) == 1  # a syntax error (TC001) is an error finding
    captured = capsys.readouterr()
    assert captured.out == "" and "x.graphics:1:5: TC001" in captured.err  # at the `{` never closed


def test_configuration_in_pyproject_and_targetcurves_toml(project, capsys):
    text = "t = { a = { 1, 2, 3, 4, 5, 6, 7, 8 } }\n"
    (project / "pyproject.toml").write_text("[tool.targetcurves.format]\nindent = 2\nline-length = 20\n")
    (project / "a.graphics").write_text(text)
    sub = project / "sub"
    sub.mkdir()
    (sub / "targetcurves.toml").write_text('[format]\nindent = "tab"\n')
    (sub / "b.graphics").write_text(text)
    assert main(["format", "."]) == 0
    assert (project / "a.graphics").read_text() == "t =\n{\n  a =\n  {\n    1, 2, 3, 4, 5,\n    6, 7, 8\n  }\n}\n"
    assert (sub / "b.graphics").read_text() == "t =\n{\n\ta = { 1, 2, 3, 4, 5, 6, 7, 8 }\n}\n"
    assert main(["format", "--line-length", "100", "--indent", "tab", "a.graphics"]) == 0
    assert (project / "a.graphics").read_text() == "t =\n{\n\ta = { 1, 2, 3, 4, 5, 6, 7, 8 }\n}\n"
    assert main(["format", "--isolated", "--check", "a.graphics"]) == 0


@pytest.mark.parametrize(
    "section, words",
    [
        ("line-lenght = 80", "did you mean `line-length`"),
        ("line-length = 'long'", "`line-length` must be an integer"),
        ('indent = "\\t\\t"', "`indent` must be"),
    ],
)
def test_bad_configuration_is_a_usage_error(project, capsys, section, words):
    (project / "pyproject.toml").write_text(f"[tool.targetcurves.format]\n{section}\n")
    (project / "a.graphics").write_text(UGLY)
    assert main(["format", "a.graphics"]) == 2
    error = capsys.readouterr().err
    assert "pyproject.toml" in error and words in error
    assert (project / "a.graphics").read_text() == UGLY


def test_usage_errors(project, capsys):
    assert main(["format", "-", "a.graphics"]) == 2
    assert main(["format", "--line-length", "0", "."]) == 2
    assert "error" in capsys.readouterr().err


def test_parallel_formatting_reports_in_a_fixed_order(project, capsys, monkeypatch):
    monkeypatch.setattr(format_command, "_PARALLEL_FILES", 2)
    for index in range(12):
        (project / f"f{index:02}.graphics").write_text(UGLY if index % 3 else PRETTY)
    (project / "f05.graphics").write_text("broken = {")
    assert main(["format", "--check", "."]) == 1  # a syntax error (TC001) is an error finding
    first = capsys.readouterr()
    assert main(["format", "--check", "."]) == 1  # a syntax error (TC001) is an error finding
    second = capsys.readouterr()
    assert first == second
    listed = [line.split(": ")[1] for line in first.out.splitlines() if line.startswith("Would")]
    assert listed == sorted(listed) and len(listed) == 7
    assert main(["format", "."]) == 1  # a syntax error (TC001) is an error finding
    assert all((project / f"f{i:02}.graphics").read_text() == PRETTY for i in range(12) if i != 5)


def test_a_formatting_bug_is_caught_before_anything_is_written(project, capsys, monkeypatch):
    import targetcurves.rewrite.format as formatting

    (project / "a.graphics").write_text("a = { 1, 2 }\nb=2\n")
    real = formatting.format_document
    monkeypatch.setattr(formatting, "format_document", lambda d, o: real(d, o).replace("2", "3"))
    assert main(["format", "a.graphics"]) == 2
    assert "internal error" in capsys.readouterr().err
    assert (project / "a.graphics").read_text() == "a = { 1, 2 }\nb=2\n"


def test_the_examples_are_formatted_by_the_installed_command(tmp_path):
    for example in EXAMPLES.rglob("*.graphics"):
        target = tmp_path / example.relative_to(EXAMPLES)
        target.parent.mkdir(parents=True, exist_ok=True)
        target.write_bytes(example.read_bytes())
    done = subprocess.run(
        [sys.executable, "-m", "targetcurves", "format", "."],
        check=False,
        cwd=tmp_path,
        capture_output=True,
        text=True,
        timeout=120,
        env={**os.environ, "PYTHONPATH": str(ROOT)},
    )
    assert done.returncode == 0, done.stderr
    golden = ROOT / "tests" / "golden"
    assert (tmp_path / "aircraft.graphics").read_text() == (golden / "example_aircraft.graphics.after").read_text()


class _Stdin:
    def __init__(self, data: bytes):
        import io

        self.buffer = io.BytesIO(data)


def test_no_path_formats_the_current_folder(project, capsys):
    (project / "a.graphics").write_text(UGLY)
    assert main(["format"]) == 0
    assert (project / "a.graphics").read_text() == PRETTY


def test_a_symlinked_file_is_written_through_its_link(project):
    (project / "real").mkdir()
    real = project / "real" / "a.graphics"
    real.write_text(UGLY)
    (project / "link.graphics").symlink_to("real/a.graphics")
    assert main(["format", "link.graphics"]) == 0
    assert (project / "link.graphics").is_symlink()
    assert real.read_text() == PRETTY


def test_a_hard_linked_file_is_rewritten_in_place(project):
    first = project / "a.graphics"
    first.write_text(UGLY)
    os.link(first, project / "b.graphics")
    assert main(["format", "a.graphics"]) == 0
    assert (project / "b.graphics").read_text() == PRETTY
    assert first.stat().st_ino == (project / "b.graphics").stat().st_ino


def test_a_file_changed_while_formatting_is_not_overwritten(project, capsys, monkeypatch):
    path = project / "a.graphics"
    path.write_text(UGLY)
    real_format_bytes = format_command._format_bytes

    def edited_meanwhile(data, *rest):
        outcome = real_format_bytes(data, *rest)
        path.write_text(UGLY + "c = 3\n")  # another editor saves while we format
        return outcome

    monkeypatch.setattr(format_command, "_format_bytes", edited_meanwhile)
    assert main(["format", "a.graphics"]) == 2
    assert path.read_text() == UGLY + "c = 3\n"
    assert "a.graphics: changed while formatting; run again" in capsys.readouterr().err


def test_a_fifo_among_the_files_is_an_error_not_a_hang(project, capsys):
    os.mkfifo(project / "pipe.graphics")
    (project / "a.graphics").write_text(UGLY)
    assert main(["format", "pipe.graphics", "a.graphics"]) == 2
    assert (project / "a.graphics").read_text() == PRETTY
    assert "pipe.graphics:1:1: TC902 cannot read the file: not a regular file" in capsys.readouterr().err


def test_a_write_protected_file_is_reported_and_left(project, capsys):
    path = project / "a.graphics"
    path.write_text(UGLY)
    path.chmod(0o444)
    assert main(["format", "a.graphics"]) == 2
    assert path.read_text() == UGLY
    assert "a.graphics: cannot write: permission denied: the file is read-only" in capsys.readouterr().err


def test_format_and_fix_at_once_on_one_tree_lose_nothing(project):
    """Each file ends as one run left it (or both, one after the other), never as a write that
    did not see the other's; a run that lost the race says so."""
    from targetcurves.rewrite.format import format_text

    text = 'c={input={0,1},output={0,1},pre_behavior="cycle"}\n'
    names = [f"f{n}.graphics" for n in range(24)]
    for name in names:
        (project / name).write_text(text)
    fixed = text.replace("pre_behavior", "pre_behaviour")
    allowed = {format_text(text), fixed, format_text(fixed)}
    env = dict(os.environ, PYTHONPATH=os.environ.get("PYTHONPATH", str(ROOT)))
    runs = [
        subprocess.Popen(
            [sys.executable, "-m", "targetcurves", *command],
            cwd=project,
            env=env,
            stdout=subprocess.PIPE,
            stderr=subprocess.PIPE,
            text=True,
        )
        for command in (["lint", "--fix", "--no-cache", "."], ["format", "."])
    ]
    outputs = [run.communicate(timeout=120) for run in runs]
    for name in names:
        assert (project / name).read_text() in allowed, name
    assert all("Traceback" not in err and "internal error" not in err for _, err in outputs)
