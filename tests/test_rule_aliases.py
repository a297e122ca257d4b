"""A renamed rule keeps answering to its old name (its `aliases`): in `select`, `ignore`,
`per-file-ignores`, `noqa` and `targetcurves rule`, which says it was renamed."""

from __future__ import annotations

import json

import pytest

from lint_support import lint, write
from targetcurves.cli import main
from targetcurves.core.codes import renamed
from targetcurves.rules import CurveRule, get_rule, temporary_rules

LONG = 'input = { 0, 1, 2, 3 }\noutput = { 0, 1, 2, 3 }\npre_behavior = "constant"\n'


@pytest.fixture
def renamed_rule(tmp_path, monkeypatch):
    """A rule `too-many-points` (TC190) that was called `long-curve`, and before that TC189."""
    monkeypatch.chdir(tmp_path)
    with temporary_rules():

        class TooManyPoints(CurveRule):
            """More than three points.

            A test rule: it was first `TC189`, then `long-curve`; both still name it.

            **Failing example**

            ```lua
            curve = { input = { 0, 1, 2, 3 } output = { 0, 1, 2, 3 } }
            ```

            **Passing example**

            ```lua
            curve = { input = { 0, 1 } output = { 0, 1 } }
            ```
            """

            code = "TC190"
            name = "too-many-points"
            severity = "warning"
            aliases = ("long-curve", "TC189")
            messages = {"many": "the curve has {n} points"}

            def check(self, facts):
                if (facts.point_count or 0) > 3:
                    yield self.at(facts, self.message("many", n=facts.point_count), facts.value_span("input"))

        yield TooManyPoints


def codes(capsys, *args):
    run = lint(capsys, "--output-format", "json", *args)
    assert run.code in (0, 1), run.err
    return run.codes


@pytest.mark.parametrize("old", ["long-curve", "LONG-CURVE", "TC189", "tc189"])
def test_select_and_ignore_take_the_old_names(renamed_rule, tmp_path, capsys, old):
    write(tmp_path, {"m.curve": LONG})
    assert codes(capsys, "m.curve") == ["TC190", "TC111"]
    assert codes(capsys, "m.curve", "--select", old) == ["TC190"]
    assert codes(capsys, "m.curve", "--ignore", old) == ["TC111"]
    assert get_rule(old) is renamed_rule


def test_configuration_and_per_file_ignores_take_the_old_name(renamed_rule, tmp_path, capsys):
    write(
        tmp_path,
        {
            "m.curve": LONG,
            "legacy/n.curve": LONG,
            "targetcurves.toml": 'ignore = ["TC111"]\n[per-file-ignores]\n"legacy/*" = ["long-curve"]\n',
        },
    )
    assert codes(capsys, "m.curve", "legacy/n.curve") == ["TC190"]
    assert codes(capsys, "legacy/n.curve") == []


@pytest.mark.parametrize("comment", ["-- noqa: long-curve", "-- noqa: TC189", "-- targetcurves: disable=long-curve"])
def test_noqa_takes_the_old_name_and_is_used(renamed_rule, tmp_path, capsys, comment):
    text = LONG.replace("input = { 0, 1, 2, 3 }", "input = { 0, 1, 2, 3 } " + comment)
    if "disable" in comment:
        text = comment + "\n" + LONG
    write(tmp_path, {"m.curve": text})
    assert codes(capsys, "m.curve") == ["TC111"]  # silenced, and no unused-noqa (TC901)


def test_rule_says_it_was_renamed(renamed_rule, capsys):
    assert main(["rule", "long-curve"]) == 0
    captured = capsys.readouterr()
    assert "`long-curve` was renamed: it is now TC190 `too-many-points`" in captured.err
    assert captured.out.startswith("# TC190 `too-many-points`")
    assert "Formerly named `long-curve`, `TC189`" in captured.out
    assert main(["rule", "too-many-points"]) == 0
    assert "renamed" not in capsys.readouterr().err
    assert main(["rule", "TC189", "--format", "json"]) == 0
    entry = json.loads(capsys.readouterr().out)
    assert entry["code"] == "TC190" and entry["aliases"] == ["long-curve", "TC189"]
    assert renamed("long-curve") is renamed_rule and renamed("too-many-points") is None


def test_an_alias_cannot_be_another_rules_name(renamed_rule):
    with pytest.raises(TypeError, match="the name `input-order` is taken by TC106"):

        class Clash(CurveRule):
            """x."""

            code = "TC191"
            name = "clash"
            aliases = ("input-order",)

    with pytest.raises(TypeError, match="taken"):

        class Clash2(CurveRule):
            """x."""

            code = "TC192"
            name = "clash-two"
            aliases = ("TC106",)
