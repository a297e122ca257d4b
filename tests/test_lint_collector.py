"""The lint engine pauses Python's garbage collector while it lints a file
(docs/lint.md#parallel-runs): safe only because a file's work leaves no cyclic garbage behind,
and only if the collector's own state is given back as it was."""

from __future__ import annotations

import gc

import pytest

from targetcurves.lint.config import ConfigResolver
from targetcurves.lint.engine import lint_file
from targetcurves.rules import Diagnostic

# handles that overreach (TC114 with its fix), a misspelt key (TC111), inputs out of order
LEGACY = """parts =
{
    wing =
    {
        input = { 0, 1, 2 }
        output = { 0, 1, 0 }
        interpolation = "bezier"
        in_tangent = { { 0, 0 }, { 0.5, 1 }, { 1.5, 0 } }
        out_tangent = { { 1.5, 0 }, { 1.9, 1 }, { 2, 0 } }
        pre_behavior = "constant"
    }
    flap = { input = { 1, 0 } output = { 0, 1 } }
}
"""


@pytest.fixture
def legacy(tmp_path):
    path = tmp_path / "legacy.graphics"
    path.write_text(LEGACY)
    return str(path), ConfigResolver(cwd=tmp_path).for_folder(tmp_path)


def test_linting_a_file_leaves_no_cyclic_garbage(legacy) -> None:
    path, settings = legacy
    lint_file(path, settings)  # first use: caches, compiled patterns
    enabled = gc.isenabled()
    gc.collect()
    gc.disable()
    try:
        result = lint_file(path, settings)
        unreachable = gc.collect()
    finally:
        if enabled:
            gc.enable()
    assert {f.code for f in result.findings} >= {"TC111", "TC114"}
    assert any(f.fix is not None for f in result.findings if f.code == "TC114")
    assert unreachable == 0, "a file's objects form cycles: pausing the collector would keep them"


@pytest.mark.parametrize("enabled", [True, False])
def test_the_collector_is_paused_while_linting_and_given_back_as_it_was(legacy, monkeypatch, enabled) -> None:
    path, settings = legacy
    seen: list[bool] = []
    real = Diagnostic.resolve_fix

    def resolve(self, *args):  # runs while the file is linted
        seen.append(gc.isenabled())
        return real(self, *args)

    monkeypatch.setattr(Diagnostic, "resolve_fix", resolve)
    was = gc.isenabled()
    (gc.enable if enabled else gc.disable)()
    try:
        lint_file(path, settings)
        after = gc.isenabled()
    finally:
        (gc.enable if was else gc.disable)()
    assert seen and not any(seen)
    assert after is enabled
