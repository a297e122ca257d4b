"""The rules are the one judge of a valid curve: a new error-level rule (added to a scratch copy
of the registry) makes lint, eval, convert and `Curve` refuse the curve, with no other change.
The readers' fast path cannot miss it: a rule without a `plainly_fine` predicate keeps every
curve on the slow path, where the rule runs."""

from __future__ import annotations

import json
from collections.abc import Iterator
from pathlib import Path

import pytest

from targetcurves.cli import main
from targetcurves.core.diagnostics import Diagnostic
from targetcurves.curves.reader import find_curves, read_curve
from targetcurves.data.loader import loads
from targetcurves.facts.curvefacts import CurveFacts
from targetcurves.rules import CurveRule, plainly_fine, temporary_rules

CURVE = "input = { 0, 1, 2 }\noutput = { 0, 5, 1 }\n"


@pytest.fixture
def extra_rule() -> Iterator[type[CurveRule]]:
    """An error-level rule that refuses outputs above 4 (in a scratch registry)."""
    with temporary_rules():

        class OutputTooHigh(CurveRule):
            """An output above 4 (a rule added by a test).

            **Failing example**

            ```lua
            curve = { input = { 0, 1 } output = { 0, 5 } }
            ```

            **Passing example**

            ```lua
            curve = { input = { 0, 1 } output = { 0, 1 } }
            ```
            """

            code = "TC199"
            name = "output-too-high"

            def check(self, facts: CurveFacts) -> Iterator[Diagnostic]:
                for position, value in enumerate(facts.output.items, 1):
                    if type(value) in (int, float) and value > 4:
                        yield self.at(facts, f"output {position} is above 4", facts.item_span("output", position))

        yield OutputTooHigh


@pytest.fixture
def curve_file(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> Path:
    monkeypatch.chdir(tmp_path)
    path = tmp_path / "c.curve"
    path.write_text(CURVE, encoding="utf-8")
    return path


def test_without_the_rule_every_reader_accepts_the_curve(curve_file: Path, capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["lint", "--no-cache", "c.curve"]) == 0
    assert main(["eval", "c.curve", "--at", "1"]) == 0
    assert main(["convert", "c.curve", "--to", "curves-json", "-o", "c.curves.json"]) == 0
    assert plainly_fine(loads(CURVE, "c.curve"))


def test_a_new_error_rule_is_enforced_everywhere(
    extra_rule: type[CurveRule], curve_file: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    table = loads(CURVE, "c.curve")
    assert not plainly_fine(table)  # the new rule has no predicate: no fast path
    assert not read_curve(table, "", warnings=False).usable
    assert find_curves(table) == {}
    capsys.readouterr()

    assert main(["lint", "--no-cache", "--output-format", "concise", "c.curve"]) == 1
    assert "c.curve:2:15: TC199 output 2 is above 4" in capsys.readouterr().out

    assert main(["eval", "c.curve", "--at", "1"]) == 1
    assert "TC199" in capsys.readouterr().err

    assert main(["convert", "c.curve", "--to", "curves-json", "-o", "c.curves.json"]) == 1  # an error finding, as eval
    assert "TC199" in capsys.readouterr().err
    assert not (curve_file.parent / "c.curves.json").exists()

    from targetcurves.curves.curve import Curve

    with pytest.raises(ValueError, match="output 2 is above 4"):
        Curve([0, 1, 2], [0, 5, 1])

    assert main(["rule", "TC199", "--format", "json"]) == 0
    assert json.loads(capsys.readouterr().out)["name"] == "output-too-high"


def test_the_scratch_rule_is_gone_afterwards(curve_file: Path) -> None:
    assert main(["lint", "--no-cache", "c.curve"]) == 0
    assert main(["rule", "TC199"]) == 2
