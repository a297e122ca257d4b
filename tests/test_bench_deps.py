"""Benchmarks say a missing optional dependency in one line, naming the `bench` extra."""

from __future__ import annotations

import importlib.util

import pytest
from conftest import ROOT

_spec = importlib.util.spec_from_file_location("bench_deps", ROOT / "bench" / "deps.py")
assert _spec is not None and _spec.loader is not None
deps = importlib.util.module_from_spec(_spec)
_spec.loader.exec_module(deps)


def test_a_required_module_that_is_absent_stops_with_one_line(capsys):
    with pytest.raises(SystemExit) as stopped:
        deps.require("bench/x.py", "json", "no_such_module_here")
    assert stopped.value.code == 2
    err = capsys.readouterr().err
    assert err == "bench/x.py: needs no_such_module_here, not installed: pip install 'targetcurves[bench]'\n"


def test_absent_peers_are_said_in_one_line_and_left_out(capsys):
    assert deps.missing_peers("bench/y.py", "json", "no_such_peer") == {"no_such_peer"}
    assert capsys.readouterr().err.count("\n") == 1
    assert deps.missing_peers("bench/y.py", "json") == set() and capsys.readouterr().err == ""


def test_the_bench_extra_is_named_in_the_readme_and_pyproject():
    assert "'.[bench]'" in (ROOT / "README.md").read_text(encoding="utf-8")
    assert "\nbench = [" in (ROOT / "pyproject.toml").read_text(encoding="utf-8")
