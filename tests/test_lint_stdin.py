"""`targetcurves lint -` and `--stdin-filename PATH`: standard input linted as the file PATH
(its configuration, per-file-ignores and includes), never cached; with --fix the fixed text
goes to standard output and the findings to standard error (ruff's behaviour)."""

from __future__ import annotations

import io
import json
import sys

import pytest

from lint_support import BAD_ORDER, GOOD, MISSPELT, write
from targetcurves.cli import main


class _Stdin:
    def __init__(self, data: bytes):
        self.buffer = io.BytesIO(data)


@pytest.fixture
def project(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    (tmp_path / ".git").mkdir()
    write(
        tmp_path,
        {
            "targetcurves.toml": 'include-roots = ["shared"]\nextend-exclude = ["vendor"]\n'
            '[per-file-ignores]\n"legacy/*.graphics" = ["TC111"]\n',
            "shared/bad.curves": BAD_ORDER,
        },
    )
    return tmp_path


def stdin_lint(monkeypatch, capture, data: bytes, *args: str):
    monkeypatch.setattr(sys, "stdin", _Stdin(data))
    capture.readouterr()
    code = main(["lint", *args])
    captured = capture.readouterr()
    return code, captured.out, captured.err


def test_dash_lints_standard_input_named_dash(project, monkeypatch, capsys):
    code, out, err = stdin_lint(monkeypatch, capsys, MISSPELT.encode(), "--output-format", "concise", "-")
    assert (code, err) == (0, "")
    assert out.splitlines()[0].startswith("-:3:1: TC111 ")
    code, out, _ = stdin_lint(monkeypatch, capsys, BAD_ORDER.encode(), "--output-format", "json", "-")
    assert code == 1 and [f["code"] for f in json.loads(out)] == ["TC106"]


def test_the_full_view_shows_the_text_read_not_the_file_on_disk(project, monkeypatch, capsys):
    write(project, {"a.curve": GOOD})  # the file named holds other text
    code, out, _ = stdin_lint(monkeypatch, capsys, BAD_ORDER.encode(), "--stdin-filename", "a.curve", "-")
    assert code == 1
    assert out.startswith("a.curve:1:14: TC106 ")
    assert "1 | input = { 1, 0 }\n  |              ^ error: input-order" in out
    assert (project / "a.curve").read_text() == GOOD


def test_stdin_filename_applies_per_file_ignores(project, monkeypatch, capsys):
    data = MISSPELT.encode()
    assert stdin_lint(monkeypatch, capsys, data, "--stdin-filename", "legacy/a.graphics")[:2] == (
        0,
        "All checks passed!\n",
    )
    assert stdin_lint(monkeypatch, capsys, data, "--stdin-filename", "legacy/a.graphics", "-")[:2] == (
        0,
        "All checks passed!\n",
    )
    code, out, _ = stdin_lint(
        monkeypatch, capsys, data, "--output-format", "concise", "--stdin-filename", "other/a.graphics"
    )
    assert out.startswith("other/a.graphics:3:1: TC111 ")


def test_includes_resolve_beside_the_stdin_filename_then_the_include_roots(project, monkeypatch, capsys):
    write(project, {"assets/beside.curves": MISSPELT})
    data = b'a = { include "beside.curves" }\nb = { include "bad.curves" }\n'
    code, out, _ = stdin_lint(
        monkeypatch, capsys, data, "--output-format", "json", "--stdin-filename", "assets/x.graphics"
    )
    found = sorted((f["code"], f["filename"]) for f in json.loads(out))
    assert code == 1 and found == [
        ("TC106", str(project / "shared" / "bad.curves")),
        ("TC111", str(project / "assets" / "beside.curves")),
    ]
    # without the name, beside the current folder: `beside.curves` is not there
    code, out, _ = stdin_lint(monkeypatch, capsys, data, "--output-format", "concise", "-")
    assert code == 1 and "-:1:7: TC002 included file `beside.curves` not found" in out


def test_standard_input_is_never_cached(project, monkeypatch, capsys):
    stdin_lint(monkeypatch, capsys, BAD_ORDER.encode(), "--stdin-filename", "a.curve")
    stdin_lint(monkeypatch, capsys, BAD_ORDER.encode(), "--cache-dir", "cache", "-")
    assert not (project / ".targetcurves_cache").exists() and not (project / "cache").exists()


def test_fix_writes_the_fixed_text_to_standard_output(project, monkeypatch, capsysbinary):
    write(project, {"b.curve": GOOD})
    data = "\ufeff".encode() + MISSPELT.replace("\n", "\r\n").encode()
    code, out, err = stdin_lint(monkeypatch, capsysbinary, data, "--fix", "--stdin-filename", "b.curve")
    assert code == 0
    assert out == "\ufeff".encode() + MISSPELT.replace("behavior", "behaviour").replace("\n", "\r\n").encode()
    assert b"Found 1 problem (1 fixed, 0 remaining)." in err
    assert (project / "b.curve").read_text() == GOOD  # no file is written
    # what remains is reported on standard error, at its place in the fixed text
    data = (BAD_ORDER + 'pre_behavior = "cycle"\n').encode()
    code, out, err = stdin_lint(monkeypatch, capsysbinary, data, "--fix", "--output-format", "concise", "-")
    assert code == 1 and out == data.replace(b"behavior", b"behaviour")
    assert err.startswith(b"-:1:14: TC106 ") and b"(1 fixed, 1 remaining)" in err
    assert stdin_lint(monkeypatch, capsysbinary, data, "--fix", "--exit-non-zero-on-fix", "-")[0] == 1


def test_fix_echoes_text_it_cannot_fix(project, monkeypatch, capsysbinary):
    for data in (GOOD.encode(), b"a = {", b"\xff\xfe bad"):
        code, out, err = stdin_lint(monkeypatch, capsysbinary, data, "--fix", "-")
        assert out == data
        assert code == (0 if data == GOOD.encode() else 1)
    assert b"TC001" in err


def test_fix_output_file_takes_the_findings(project, monkeypatch, capsysbinary):
    data = (BAD_ORDER + 'pre_behavior = "cycle"\n').encode()
    code, out, err = stdin_lint(
        monkeypatch, capsysbinary, data, "--fix", "-o", "report.txt", "--output-format", "concise", "-"
    )
    assert code == 1 and out == data.replace(b"behavior", b"behaviour") and err == b""
    assert (project / "report.txt").read_text().startswith("-:1:14: TC106 ")


def test_diff_of_standard_input(project, monkeypatch, capsys):
    code, out, err = stdin_lint(monkeypatch, capsys, MISSPELT.encode(), "--diff", "--stdin-filename", "b.curve")
    assert code == 1
    assert out.startswith("--- b.curve\n+++ b.curve\n") and '+pre_behaviour = "constant"' in out
    assert "Would fix 1 problem." in err
    assert not (project / "b.curve").exists()


def test_force_exclude_applies_to_the_stdin_filename(project, monkeypatch, capsysbinary):
    data = BAD_ORDER.encode()
    assert stdin_lint(monkeypatch, capsysbinary, data, "--stdin-filename", "vendor/a.curve")[0] == 1
    code, out, _ = stdin_lint(monkeypatch, capsysbinary, data, "--force-exclude", "--stdin-filename", "vendor/a.curve")
    assert (code, out) == (0, b"All checks passed!\n")
    code, out, _ = stdin_lint(
        monkeypatch, capsysbinary, data, "--fix", "--force-exclude", "--stdin-filename", "vendor/a.curve"
    )
    assert (code, out) == (0, data)


@pytest.mark.parametrize(
    "args, message",
    [
        (["-", "a.curve"], "`-` (standard input) cannot be mixed with other paths"),
        (["--stdin-filename", "x.curve", "a.curve"], "--stdin-filename names standard input"),
        (["--plot", "plots", "-"], "--plot cannot draw standard input"),
    ],
)
def test_usage_errors(project, monkeypatch, capsys, args, message):
    code, _, err = stdin_lint(monkeypatch, capsys, GOOD.encode(), *args)
    assert code == 2 and message in err


def test_show_files_names_standard_input(project, monkeypatch, capsys):
    assert stdin_lint(monkeypatch, capsys, b"", "--show-files", "--stdin-filename", "a.curve")[:2] == (0, "a.curve\n")
