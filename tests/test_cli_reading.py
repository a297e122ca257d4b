"""The reading commands (`curves`, `eval`, `plot`) read files one way: TC902 for what cannot be
read (FIFOs and devices refused unread), includes that failed reported while the curves that
do not need them go on, one resolution of curve names, one answer for a file without curves."""

from __future__ import annotations

import json
import os
import subprocess
import sys

import pytest

from oracle import need_module
from targetcurves.cli import main

CURVES = (
    "a = { input = { 0, 1 } output = { 0, 2 } }\nparts = { { deflection = { input = { 0, 1 } output = { 0, 1 } } } }\n"
)


@pytest.fixture
def folder(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    (tmp_path / "targetcurves.toml").write_text("")
    return tmp_path


def command(name: str, path: str, *extra: str) -> list[str]:
    if name == "eval":
        return ["eval", path, *extra, "--at", "0.5"]
    if name == "plot":
        return ["plot", path, *extra, "-o", "out.png"]
    return ["curves", path, *extra]


def reading_commands() -> list[str]:
    return ["curves", "eval", "plot"]


def _needs(name):
    if name == "plot":
        need_module("matplotlib", "plot")


@pytest.mark.skipif(not hasattr(os, "mkfifo"), reason="no FIFOs here")
@pytest.mark.parametrize("name", reading_commands())
@pytest.mark.parametrize("target", ["pipe.graphics", "/dev/zero", "."])
def test_what_is_not_a_regular_file_is_tc902_never_a_hang(folder, name, target):
    _needs(name)
    os.mkfifo(folder / "pipe.graphics")
    done = subprocess.run(
        [sys.executable, "-m", "targetcurves", *command(name, target)], capture_output=True, text=True, timeout=60
    )
    assert done.returncode == 2
    assert f"{target}:1:1: TC902 cannot read the file: " in done.stderr
    assert "internal error" not in done.stderr


@pytest.mark.parametrize("name", reading_commands())
def test_a_file_without_curves_is_one_message_and_exit_1_everywhere(folder, name, capsys):
    _needs(name)
    (folder / "none.graphics").write_text("x = 1\n")
    assert main(command(name, "none.graphics")) == 1
    assert capsys.readouterr().err.strip() == "none.graphics: no curves (a curve is a table with `input` or `output`)"


@pytest.mark.parametrize("name", ["eval", "plot"])
def test_a_unique_last_part_names_a_curve_in_eval_and_plot(folder, name, capsys):
    _needs(name)
    (folder / "c.graphics").write_text(CURVES)
    assert main(command(name, "c.graphics", "--curve", "deflection")) == 0
    assert main(command(name, "c.graphics", "--curve", '"parts".1."deflection"')) == 0  # parse_path's spelling
    capsys.readouterr()
    assert main(command(name, "c.graphics", "--curve", "deflect")) == 2
    assert "no curve `deflect` in c.graphics (did you mean `parts.1.deflection`?)" in capsys.readouterr().err


@pytest.mark.parametrize("name", ["eval", "plot"])
def test_a_last_part_of_several_curves_is_refused_naming_them(folder, name, capsys):
    _needs(name)
    (folder / "c.graphics").write_text(
        "x = { s = { input = { 0, 1 } output = { 0, 1 } } }\ny = { s = { input = { 0, 1 } output = { 0, 1 } } }\n"
    )
    assert main(command(name, "c.graphics", "--curve", "s")) == 2
    assert "`s` names several curves of c.graphics: x.s, y.s; give the whole path" in capsys.readouterr().err


MISSING = (
    'a = { input = { 0, 1 } output = { 0, 2 } }\nb = { include "gone.curves"\n  input = { 0, 1 } output = { 0, 1 } }\n'
)


def test_a_missing_include_does_not_block_the_curves_that_do_not_need_it(folder, capsys):
    (folder / "m.graphics").write_text(MISSING)
    assert (
        main(["eval", "m.graphics", "--curve", "a", "--at", "0.5"]) == 1
    )  # the include that failed is an error finding
    out, err = capsys.readouterr()
    assert "0.5     1.0" in out
    assert "m.graphics:2:7: TC002 included file `gone.curves` not found" in err
    assert "1 of 2 curves lack what it holds" in err
    assert main(["eval", "m.graphics", "--curve", "b", "--at", "0.5"]) == 1
    assert (
        "the curve `b` cannot be evaluated: it lacks what an include that failed holds (m.graphics:2:7"
        in capsys.readouterr().err
    )
    assert main(["curves", "m.graphics"]) == 1
    out = capsys.readouterr().out
    assert "unusable: TC002 (an include it holds failed)" in out.splitlines()[2] and " ok" in out.splitlines()[1]


def test_a_missing_include_in_plot_skips_only_what_needs_it(folder, capsys):
    need_module("matplotlib", "plot")
    (folder / "m.graphics").write_text(MISSING)
    assert main(["plot", "m.graphics", "-o", "out.png"]) == 1
    err = capsys.readouterr().err
    assert "`b` lacks what an include that failed holds" in err and "skipped `b`" in err
    assert (folder / "out.png").stat().st_size > 0


def test_curves_json_keeps_the_notes_of_findings(folder, capsys):
    (folder / "m.graphics").write_text(MISSING)
    assert main(["curves", "m.graphics", "--format", "json"]) == 1
    import json

    entries = {entry["curve"]: entry for entry in json.loads(capsys.readouterr().out)}
    assert entries["a"]["usable"] and not entries["b"]["usable"]
    [finding] = entries["b"]["findings"]
    assert finding["code"] == "TC002" and "notes" in finding


def test_a_curve_spanning_beyond_the_floats_evaluates(folder, capsys):
    (folder / "huge.curve").write_text("input = { -1e308, 1e308 }\noutput = { 0, 1 }\n")
    assert main(["eval", "huge.curve", "--range", "-1e308", "1e308", "--samples", "3", "--format", "json"]) == 0
    assert json.loads(capsys.readouterr().out)["output"] == [0.0, 0.5, 1.0]


def test_values_that_overflow_at_the_inputs_asked_are_refused_without_a_warning(folder, capsys):
    (folder / "g.curve").write_text('input = { 0, 1 }\noutput = { 0, 1e307 }\npost_behaviour = "gradient"\n')
    assert main(["eval", "g.curve", "--at", "0.5", "100"]) == 2
    err = capsys.readouterr().err
    assert err.strip() == (
        "targetcurves: error: cannot evaluate `(the file)`: the curve's value at x = 100.0 is beyond the largest float: "
        "the post behaviour `gradient` takes the curve there"
    )
