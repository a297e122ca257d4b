"""`lint --plot DIR` says which curves it could not draw, and why."""

from __future__ import annotations

import pytest

from lint_support import lint, write
from oracle import need_module


@pytest.fixture
def here(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    (tmp_path / "targetcurves.toml").write_text("")
    return tmp_path


def test_a_curve_that_lacks_a_failed_include_is_named_as_not_drawn(here, capsys):
    need_module("matplotlib", "lint --plot draws with matplotlib")
    write(
        here,
        {
            "m.graphics": "a = { input = { 0, 2, 1 } output = { 0, 1, 2 } }\n"
            'b = { include "gone.curves"\n  input = { 0, 1 } output = { 0, 1 } }\n'
        },
    )
    run = lint(capsys, "--plot", "plots", "m.graphics")
    assert "targetcurves: m.graphics: could not draw `b`: an include it holds failed" in run.err
    assert "wrote 1 plot to plots" in run.err
    assert [p.name for p in (here / "plots").iterdir()] == ["m.graphics.a.png"]


def test_a_file_that_does_not_parse_is_named_as_not_drawn(here, capsys):
    need_module("matplotlib", "lint --plot draws with matplotlib")
    write(here, {"bad.graphics": "a = { input = { 0, 1 } output = { 0,, 1 } }\n"})
    run = lint(capsys, "--plot", "plots", "bad.graphics")
    assert "targetcurves: bad.graphics: could not draw its curves: two separators in a row" in run.err
