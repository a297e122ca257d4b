"""One reader (targetcurves/core/reading.py): every command, the API and the converters read a
file the same way, with the same limit (docs/format.md#limits), kinds, codes and wording; and
nothing in the package reads a user's file another way."""

from __future__ import annotations

import ast
import os
import subprocess
import sys
from pathlib import Path

import pytest

import targetcurves
from oracle import need_module
from targetcurves.core import reading

ROOT = Path(__file__).resolve().parent.parent
TOO_LARGE = "cannot read the file: larger than 128 MiB, the most read from one file"
MISSING = "cannot read the file: No such file or directory"

#: every command that reads a curve file, as it is run on `path` (cwd: the test's folder)
COMMANDS = {
    "lint": lambda path: ["lint", path],
    "lint --no-cache": lambda path: ["lint", "--no-cache", path],
    "format": lambda path: ["format", path],
    "format --check": lambda path: ["format", "--check", path],
    "eval": lambda path: ["eval", path, "--at", "0.5"],
    "curves": lambda path: ["curves", path],
    "convert to usda": lambda path: ["convert", path, "--to", "usda", "-o", "out.usda"],
    "convert to json": lambda path: ["convert", path, "--to", "curves-json", "-o", "out.json"],
}
#: inputs of the converters that do not read Targetware: each read by the one reader too
CONVERTER_INPUTS = {
    "curves.json": ["convert", "{}", "--from", "curves-json", "--to", "targetware", "-o", "out.graphics"],
    "document.json": ["convert", "{}", "--from", "json", "--to", "targetware", "-o", "out.graphics"],
    "layer.usda": ["convert", "{}", "--to", "targetware", "-o", "out.graphics"],
}


def _run(args: list[str], cwd: Path) -> subprocess.CompletedProcess[str]:
    env = {**os.environ, "PYTHONPATH": str(ROOT)}
    # a generous guard: refusing a file never reads it, a hang is what this would catch
    done = subprocess.run(
        [sys.executable, "-m", "targetcurves", *args], cwd=cwd, env=env, capture_output=True, text=True, timeout=120
    )
    done.stderr = done.stdout + done.stderr  # lint reports on stdout (as ruff), the others on stderr
    return done


def _sparse(path: Path, size: int = 130 * 1024 * 1024) -> Path:
    """A file of `size` bytes that costs no disk (a hole)."""
    with open(path, "wb") as handle:
        handle.truncate(size)
    return path


@pytest.fixture
def folder(tmp_path, monkeypatch):
    (tmp_path / "targetcurves.toml").write_text("")
    monkeypatch.chdir(tmp_path)
    return tmp_path


def test_the_limit_is_the_documented_one():
    assert reading.MAX_FILE_BYTES == 128 * 1024 * 1024
    assert "**128 MiB** (`reading.MAX_FILE_BYTES`)" in (ROOT / "docs" / "format.md").read_text(encoding="utf-8")


@pytest.mark.parametrize("name", sorted(COMMANDS))
def test_a_130_mib_file_is_refused_by_every_command_with_one_message(folder, name):
    if name.startswith("convert to usda"):
        need_module("pxr", "the USD converters")
    _sparse(folder / "big.graphics")
    done = _run(COMMANDS[name]("big.graphics"), folder)
    assert f"big.graphics:1:1: TC902 {TOO_LARGE}" in done.stderr, done.stderr
    assert done.returncode == 2, done.stderr
    assert "All checks passed" not in done.stderr
    assert "internal error" not in done.stderr


@pytest.mark.parametrize("name", sorted(CONVERTER_INPUTS))
def test_a_130_mib_input_of_every_converter_is_refused_alike(folder, name):
    if name.endswith(".usda"):
        need_module("pxr", "the USD converters")
    _sparse(folder / name)
    done = _run([part.replace("{}", name) for part in CONVERTER_INPUTS[name]], folder)
    assert f"{name}:1:1: TC902 {TOO_LARGE}" in done.stderr, done.stderr
    assert done.returncode == 2


@pytest.mark.parametrize("name", sorted(COMMANDS))
def test_a_missing_file_is_worded_one_way_in_every_command(folder, name):
    done = _run(COMMANDS[name]("nope.graphics"), folder)
    assert f"nope.graphics:1:1: TC902 {MISSING}" in done.stderr, done.stderr
    assert done.returncode == 2


@pytest.mark.skipif(not hasattr(os, "mkfifo"), reason="no FIFOs on this system")
@pytest.mark.parametrize("name", sorted(COMMANDS))
def test_a_fifo_is_refused_unread_by_every_command(folder, name):
    os.mkfifo(folder / "pipe.graphics")  # no writer: opening it without O_NONBLOCK would hang
    done = _run(COMMANDS[name]("pipe.graphics"), folder)
    assert "pipe.graphics:1:1: TC902 cannot read the file: not a regular file" in done.stderr, done.stderr
    assert done.returncode == 2


def test_load_refuses_the_130_mib_file_as_the_commands_do(tmp_path):
    big = _sparse(tmp_path / "big.graphics")
    with pytest.raises(OSError) as raised:
        targetcurves.load(big)
    assert str(raised.value).endswith(f"TC902 {TOO_LARGE}")


def test_the_json_and_usd_converters_read_through_the_reader(tmp_path):
    from targetcurves.converter import ConversionError, Options, get_converter

    big = _sparse(tmp_path / "big.json")
    for name in ("curves-json", "json"):
        with pytest.raises(ConversionError) as raised:
            get_converter(name).read(big, Options({}, source_name="big.json"))
        assert [(d.code, d.message) for d in raised.value.diagnostics] == [("TC902", TOO_LARGE)]


def test_a_file_that_grows_past_the_limit_while_read_is_refused(tmp_path, monkeypatch):
    path = tmp_path / "f"
    path.write_bytes(b"x" * 100)
    assert reading.read_bytes(path, limit=100) == b"x" * 100
    with pytest.raises(OSError, match="larger than 99 bytes"):
        reading.read_bytes(path, limit=99)
    monkeypatch.setattr(reading, "MAX_FILE_BYTES", 50)
    with pytest.raises(OSError, match="larger than 50 bytes"):
        reading.check_file(path)


def test_read_text_decodes_as_every_file_is_decoded(tmp_path):
    path = tmp_path / "f"
    path.write_bytes(b"\xef\xbb\xbfa = 1\n")
    assert reading.read_text(path) == "a = 1\n"
    path.write_bytes(b"a = \xff\n")
    from targetcurves.core.source import DecodeError

    with pytest.raises(DecodeError, match="invalid UTF-8"):
        reading.read_text(path)


# ---- nothing reads a user's file another way ----------------------------------------------

#: modules that open files for what is not a user's input, each with why
NOT_INPUT = {
    "targetcurves/core/reading.py": "the reader itself",
    "targetcurves/core/fileio.py": "writing (atomic), not reading",
    "targetcurves/text/parser.py": "the package's own grammar",
    "targetcurves/converter.py": "the package's own manifest",
    "converters/curves_json.py": "the package's own JSON schema",
    "targetcurves/catalogue.py": "the generated docs pages, when writing them",
    "targetcurves/cli/lint.py": "--output-file, written",
    "targetcurves/cli/__init__.py": "os.devnull, written",
    "converters/usd/messages.py": "os.devnull, written (usd-core's own messages are silenced)",
}
_READERS = {"open", "read_bytes", "read_text"}


def _reads(tree: ast.AST) -> list[int]:
    """Lines that open or read a file by other means than core/reading.py."""
    found = []
    for node in ast.walk(tree):
        if not isinstance(node, ast.Call):
            continue
        func = node.func
        if isinstance(func, ast.Name) and func.id == "open":
            found.append(node.lineno)
        elif isinstance(func, ast.Attribute) and func.attr in _READERS:
            owner = func.value
            if isinstance(owner, ast.Name) and owner.id == "reading":
                continue
            if func.attr == "open" and not (isinstance(owner, ast.Name) and owner.id in {"os", "io"}):
                continue  # a method of the project's own (the formatter's `open` of a table)
            found.append(node.lineno)
    return found


def test_no_module_reads_a_file_but_the_reader():
    imported_readers = set()
    wrong = []
    for base in ("targetcurves", "converters"):
        for path in sorted((ROOT / base).rglob("*.py")):
            relative = path.relative_to(ROOT).as_posix()
            tree = ast.parse(path.read_text(encoding="utf-8"))
            for node in ast.walk(tree):
                if isinstance(node, ast.ImportFrom) and (node.module or "").endswith("core.reading"):
                    imported_readers.update(alias.name for alias in node.names)
            if relative in NOT_INPUT:
                continue
            wrong += [f"{relative}:{line}" for line in _reads(tree)]
    assert not wrong, "read files with targetcurves.core.reading, not open()/read_bytes():\n" + "\n".join(wrong)
    assert {"read_bytes", "read_file", "check_file", "io_error"} <= imported_readers
