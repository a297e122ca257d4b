"""The main commands run where the POSIX-only pieces are missing (Windows): each child process
hides `fcntl` (sys.modules['fcntl'] = None) and removes from `os` what Windows lacks
(O_NOFOLLOW, O_NONBLOCK, O_NOCTTY, O_DIRECTORY, pread, fchown, fchmod, geteuid, getegid, fork,
mkfifo) before targetcurves is imported; every command must still do its job (README, "Where
it is tested": the real Windows and macOS runs are .github/workflows/portable.yml)."""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

import pytest
from conftest import ROOT

_HIDDEN = ("O_NOFOLLOW", "O_NONBLOCK", "O_NOCTTY", "O_DIRECTORY", "pread", "fchown", "fchmod")
_HIDDEN += ("geteuid", "getegid", "fork", "mkfifo")
_CHILD = f"""
import os, sys
sys.modules["fcntl"] = None
for name in {_HIDDEN!r}:
    if hasattr(os, name):
        delattr(os, name)
from targetcurves.cli import main
sys.exit(main(sys.argv[1:]))
"""
BAD = 'fx =\n{\n    input = { 1, 0 }\n    output = { 0, 1 }\n    pre_behavior = "constant"\n}\n'


def windows_like(cwd: Path, *argv: str) -> subprocess.CompletedProcess:
    env = {**os.environ, "PYTHONPATH": str(ROOT), "XDG_CACHE_HOME": str(cwd / ".user-cache")}
    return subprocess.run(
        [sys.executable, "-c", _CHILD, *argv], cwd=cwd, capture_output=True, text=True, timeout=300, env=env
    )


@pytest.fixture
def project(tmp_path) -> Path:
    (tmp_path / "targetcurves.toml").write_text("")
    (tmp_path / "a.graphics").write_text(BAD)
    (tmp_path / "ugly.curves").write_text("ramp={input={0,1},output={0,1}}\n")
    return tmp_path


def test_the_child_really_lacks_the_posix_pieces(project):
    done = subprocess.run(
        [sys.executable, "-c", _CHILD.replace("from targetcurves.cli import main\nsys.exit(main(sys.argv[1:]))", "")
         + "import targetcurves.core.fileio as f; print(f.fcntl, hasattr(os, 'O_NOFOLLOW'))"],
        capture_output=True, text=True, timeout=120, env={**os.environ, "PYTHONPATH": str(ROOT)},
    )  # fmt: skip
    assert done.stdout.split() == ["None", "False"], done.stderr


def test_lint_with_its_cache_twice(project):
    first = windows_like(project, "lint", "--output-format", "json", ".")
    assert first.returncode == 1, first.stderr
    second = windows_like(project, "lint", "--output-format", "json", ".")
    assert json.loads(second.stdout) == json.loads(first.stdout) and second.stderr == ""
    assert (project / ".targetcurves_cache" / "lint-v2.json").is_file()


def test_lint_fix_and_format_write_files(project):
    fixed = windows_like(project, "lint", "--fix", "--no-cache", "a.graphics")
    assert fixed.returncode == 1, fixed.stderr  # TC106 stays; TC111 fixed
    assert "pre_behaviour" in (project / "a.graphics").read_text()
    formatted = windows_like(project, "format", "ugly.curves")
    assert formatted.returncode == 0, formatted.stderr
    assert (project / "ugly.curves").read_text() != "ramp={input={0,1},output={0,1}}\n"
    assert windows_like(project, "format", "--check", "ugly.curves").returncode == 0


def test_convert_curves_and_eval(project):
    done = windows_like(project, "convert", "ugly.curves", "--to", "json", "-o", "out.json")
    assert done.returncode == 0, done.stderr
    assert json.loads((project / "out.json").read_text())
    assert windows_like(project, "curves", "ugly.curves").returncode == 0
    evaluated = windows_like(project, "eval", "ugly.curves", "--at", "0.5")
    assert evaluated.returncode == 0 and "0.5" in evaluated.stdout, evaluated.stderr


def test_a_windows_born_repository_linted_here(tmp_path, monkeypatch, capsys):
    from targetcurves.cli import main

    monkeypatch.chdir(tmp_path)
    (tmp_path / "targetcurves.toml").write_text("")
    (tmp_path / "Common").mkdir()
    (tmp_path / "Common" / "Effects.graphics").write_text("fx = { input = { 1, 0 }, output = { 0, 1 } }\n")
    (tmp_path / "top.graphics").write_text('include "common\\\\effects.graphics"\n')  # as written on Windows
    assert main(["lint", "--no-cache", "--output-format", "concise", "top.graphics"]) == 1
    out = capsys.readouterr().out
    assert "TC005" in out and "TC006" in out and "TC106" in out  # followed: its curve is checked
    assert main(["lint", "--no-cache", "--fix", "--output-format", "concise", "top.graphics"]) == 1
    assert (tmp_path / "top.graphics").read_text() == 'include "Common/Effects.graphics"\n'
    capsys.readouterr()
    assert main(["lint", "--no-cache", "--output-format", "concise", "top.graphics"]) == 1
    out = capsys.readouterr().out
    assert "TC005" not in out and "TC006" not in out and "TC106" in out
