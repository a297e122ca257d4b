"""One contract for every command (README, "Exit codes"): 0 clean or warnings only, 1 an
error-level finding (a syntax error, TC001, is one), 2 bad usage or configuration, input that
cannot be read (TC902) or an internal error; every command reads the configuration `lint`
reads (an unknown setting is an error; `include-roots` resolve includes); findings sorted by
file and position, each once."""

from __future__ import annotations

import pytest

from oracle import need_module
from targetcurves.cli import main

CLEAN = "c =\n{\n\tinput = { 0, 1 }\n\toutput = { 0, 1 }\n}\n"  # in the canonical style: `format --check` passes it
WARNING = 'c = {\n\tinput = { 0, 1 },\n\toutput = { 0, 1 },\n\tpre_behavior = "constant",\n}\n'  # TC111
ERROR = "c =\n{\n\tinput = { 1, 0 }\n\toutput = { 0, 1 }\n}\n"  # TC106 input-order, canonical style
SYNTAX = "c = { input = { 0,, 1 } }\n"  # TC001

#: every command that reads a curve file, as run on `path`
COMMANDS = {
    "lint": lambda path: ["lint", "--no-cache", path],
    "format": lambda path: ["format", "--check", path],
    "eval": lambda path: ["eval", path, "--at", "0.5"],
    "curves": lambda path: ["curves", path],
    "plot": lambda path: ["plot", path, "-o", "out.png"],
    "convert": lambda path: ["convert", path, "--to", "curves-json", "-o", "out.json", "--force"],
}
#: what each command makes of the documents above (format judges the layout, not the curves)
EXPECTED = {
    "clean": dict.fromkeys(COMMANDS, 0),
    "warning": {**dict.fromkeys(COMMANDS, 0), "format": 1},  # format --check: not canonical
    "error": {**dict.fromkeys(COMMANDS, 1), "format": 0},
    "syntax": dict.fromkeys(COMMANDS, 1),
    "missing": dict.fromkeys(COMMANDS, 2),
}
TEXTS = {"clean": CLEAN, "warning": WARNING, "error": ERROR, "syntax": SYNTAX}


@pytest.fixture
def folder(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    (tmp_path / "targetcurves.toml").write_text("")
    return tmp_path


def _needs(name: str) -> None:
    if name == "plot":
        need_module("matplotlib", "plot")


@pytest.mark.parametrize("case", sorted(EXPECTED))
@pytest.mark.parametrize("name", sorted(COMMANDS))
def test_every_command_exits_by_one_contract(folder, capsys, name, case):
    _needs(name)
    if case != "missing":
        (folder / "c.graphics").write_text(TEXTS[case])
    status = main(COMMANDS[name]("c.graphics"))
    captured = capsys.readouterr()
    assert status == EXPECTED[case][name], captured
    if case == "missing":
        assert "c.graphics:1:1: TC902 cannot read the file: No such file or directory" in captured.out + captured.err
    if case == "syntax":
        assert "c.graphics:1:19: TC001" in captured.out + captured.err
    assert "Traceback" not in captured.err


@pytest.mark.parametrize("name", sorted(COMMANDS))
def test_a_usage_error_is_2_in_every_command(folder, capsys, name):
    (folder / "c.graphics").write_text(CLEAN)
    with pytest.raises(SystemExit) as exited:
        main([*COMMANDS[name]("c.graphics"), "--no-such-option"])
    assert exited.value.code == 2


@pytest.mark.parametrize("name", sorted(COMMANDS))
@pytest.mark.parametrize("setting", ["bogus = 1", 'select = ["TC999"]'])
def test_an_unknown_setting_is_an_error_in_every_command(folder, capsys, name, setting):
    _needs(name)
    (folder / "targetcurves.toml").write_text(setting + "\n")
    (folder / "c.graphics").write_text(CLEAN)
    assert main(COMMANDS[name]("c.graphics")) == 2
    err = capsys.readouterr().err
    assert err.startswith("targetcurves: error: ") and "targetcurves.toml" in err
    assert not (folder / "out.json").exists() and not (folder / "out.png").exists()


@pytest.mark.parametrize("name", ["lint", "eval", "curves", "plot", "convert"])
def test_the_configurations_include_roots_apply_in_every_command(folder, capsys, name):
    _needs(name)
    (folder / "targetcurves.toml").write_text('include-roots = ["shared"]\n')
    (folder / "shared").mkdir()
    (folder / "shared" / "common.graphics").write_text(CLEAN)
    (folder / "main.graphics").write_text('include "common.graphics"\n')
    status = main(COMMANDS[name]("main.graphics"))
    captured = capsys.readouterr()
    assert status == 0, captured
    assert "TC002" not in captured.out + captured.err
    # without the configuration (--isolated, as in lint) the include is not found: an error
    assert main([*COMMANDS[name]("main.graphics"), "--isolated"]) == 1
    assert "TC002 included file `common.graphics` not found" in "".join(capsys.readouterr())
    # --include-root adds a folder to look in, as in lint
    assert main([*COMMANDS[name]("main.graphics"), "--isolated", "--include-root", "shared"]) == 0


def test_convert_prints_an_included_files_finding_once_and_exits_1(folder, capsys):
    (folder / "shared.graphics").write_text(ERROR)
    for name in ("a", "b"):
        (folder / f"{name}.graphics").write_text('include "shared.graphics"\n')
    status = main(["convert", "a.graphics", "b.graphics", "--to", "curves-json", "-o", "out"])
    err = capsys.readouterr().err
    assert status == 1, err
    assert err.count("shared.graphics:3:15: TC106") == 1, err  # once, though two inputs include it


def test_findings_are_sorted_by_file_and_position(folder, capsys):
    (folder / "c.graphics").write_text("b = { input = { 1, 0 } output = { 0, 1 } }\na = { input = { 0, 1 } }\n")
    assert main(["convert", "c.graphics", "--to", "curves-json", "-o", "out.json"]) == 1
    err = capsys.readouterr().err
    lines = [line for line in err.splitlines() if line.startswith("c.graphics:")]
    positions = [tuple(int(n) for n in line.split(":")[1:3]) for line in lines]
    assert len(positions) >= 2 and positions == sorted(positions), err


def test_ordered_sorts_and_drops_repeats():
    from targetcurves.cli.common import ordered
    from targetcurves.core.diagnostics import Diagnostic

    one = Diagnostic("TC106", "x", path="b", position=(2, 1))
    again = Diagnostic("TC106", "x", path="b", position=(2, 1))
    first = Diagnostic("TC101", "y", path="a", position=(9, 9))
    assert ordered([one, first, again]) == [first, one]
