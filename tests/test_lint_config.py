"""Configuration of `targetcurves lint`: where it is found, what each setting does, and that
mistakes in it are errors naming the file and the setting (exit 2)."""

from __future__ import annotations

from pathlib import Path

import pytest

from lint_support import BAD_ORDER, GOOD, lint, write
from targetcurves.lint import registry
from targetcurves.lint.config import ConfigError, ConfigResolver

#: TC106 error at 1:14, TC111 warning at 3:1, TC113 warning at 4:1
MIXED = 'input = { 1, 0 }\noutput = { 0, 1 }\npre_behavior = "constant"\ncolour = 1\n'


@pytest.fixture
def tree(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    write(tmp_path, {"m.curve": MIXED})
    return tmp_path


def codes(capsys, *args):
    run = lint(capsys, "--output-format", "json", *args)
    assert run.code in (0, 1), run.err
    return run.codes


def test_default_selects_every_rule(tree, capsys):
    assert codes(capsys, "m.curve") == ["TC106", "TC111", "TC113"]


@pytest.mark.parametrize(
    "config, expected",
    [
        ('select = ["TC106"]', ["TC106"]),
        ('select = ["input-order", "unknown-curve-key"]', ["TC106", "TC113"]),
        ('select = ["TC11"]', ["TC111", "TC113"]),
        ('ignore = ["TC11"]', ["TC106"]),
        ('select = ["ALL"]\nignore = ["TC1"]', []),
        # the more specific selector wins, whichever list it is in (ruff)
        ('select = ["TC111"]\nignore = ["TC1"]', ["TC111"]),
        ('select = ["TC1"]\nignore = ["TC111"]', ["TC106", "TC113"]),
        # at equal specificity, ignore wins
        ('select = ["TC113"]\nignore = ["TC113"]', []),
        ('select = ["TC106"]\nextend-select = ["behaviour-spelling"]', ["TC106", "TC111"]),
        ('ignore = ["tc106"]', ["TC111", "TC113"]),  # codes in any case
    ],
)
def test_selection(tree, capsys, config, expected):
    write(tree, {"targetcurves.toml": config + "\n"})
    assert codes(capsys, "m.curve") == expected


def test_syntax_errors_cannot_be_switched_off(tree, capsys):
    write(tree, {"targetcurves.toml": 'select = []\nignore = ["ALL"]\n', "broken.curve": "input = {\n"})
    assert codes(capsys, "broken.curve") == ["TC001"]


def test_command_line_select_replaces_the_configuration(tree, capsys):
    write(tree, {"targetcurves.toml": 'select = ["TC106"]\n'})
    assert codes(capsys, "--select", "TC113", "m.curve") == ["TC113"]
    assert codes(capsys, "--extend-select", "TC111", "m.curve") == ["TC106", "TC111"]
    assert codes(capsys, "--ignore", "TC106", "m.curve") == []
    assert codes(capsys, "--select", "TC106,TC113", "m.curve") == ["TC106", "TC113"]


def test_severity_per_rule(tree, capsys):
    write(tree, {"targetcurves.toml": '[severity]\nTC113 = "error"\ninput-order = "warning"\n'})
    run = lint(capsys, "--output-format", "json", "m.curve")
    severity = {item["code"]: item["severity"] for item in run.json()}
    assert severity == {"TC106": "warning", "TC111": "warning", "TC113": "error"}
    assert run.code == 1  # TC113 is an error now


def test_severity_most_specific_wins(tree, capsys):
    write(tree, {"targetcurves.toml": '[severity]\nTC113 = "warning"\nTC1 = "error"\n'})
    run = lint(capsys, "--output-format", "json", "m.curve")
    assert {i["code"]: i["severity"] for i in run.json()} == {"TC106": "error", "TC111": "error", "TC113": "warning"}


def test_severity_demoted_to_warning_gives_exit_0(tree, capsys):
    write(tree, {"targetcurves.toml": '[severity]\nTC106 = "warning"\n'})
    assert lint(capsys, "m.curve").code == 0


def test_per_file_ignores(tree, capsys):
    write(
        tree,
        {
            "targetcurves.toml": '[per-file-ignores]\n"legacy/*.curve" = ["TC113"]\n"m.curve" = ["TC1"]\n',
            "legacy/old.curve": MIXED,
            "legacy/deeper/old.curve": MIXED,
        },
    )
    run = lint(capsys, "--output-format", "json", ".")
    found = sorted((Path(i["filename"]).relative_to(tree).as_posix(), i["code"]) for i in run.json())
    assert found == [
        ("legacy/deeper/old.curve", "TC106"),
        ("legacy/deeper/old.curve", "TC111"),
        ("legacy/deeper/old.curve", "TC113"),
        ("legacy/old.curve", "TC106"),
        ("legacy/old.curve", "TC111"),
    ]


def test_per_file_ignores_negated_and_by_name(tree, capsys):
    write(
        tree,
        {
            "targetcurves.toml": '[per-file-ignores]\n"!keep.curve" = ["TC113"]\n"**/{a,b}.curve" = ["TC106"]\n',
            "keep.curve": MIXED,
            "sub/a.curve": MIXED,
        },
    )
    run = lint(capsys, "--output-format", "json", "keep.curve", "sub/a.curve")
    found = sorted((Path(i["filename"]).name, i["code"]) for i in run.json())
    assert found == [("a.curve", "TC111"), ("keep.curve", "TC106"), ("keep.curve", "TC111"), ("keep.curve", "TC113")]


def test_pyproject_section(tree, capsys):
    write(tree, {"pyproject.toml": '[project]\nname = "x"\n\n[tool.targetcurves]\nselect = ["TC113"]\n'})
    assert codes(capsys, "m.curve") == ["TC113"]


def test_pyproject_without_section_does_not_count(tree, capsys):
    write(
        tree,
        {
            "targetcurves.toml": 'select = ["TC113"]\n',
            "sub/pyproject.toml": '[project]\nname = "x"\n',
            "sub/m.curve": MIXED,
        },
    )
    assert codes(capsys, "sub/m.curve") == ["TC113"]


def test_closest_configuration_wins(tree, capsys):
    write(
        tree,
        {
            "targetcurves.toml": 'select = ["TC106"]\n',
            "sub/pyproject.toml": '[tool.targetcurves]\nselect = ["TC111"]\n',
            "sub/m.curve": MIXED,
            "sub/inner/targetcurves.toml": 'select = ["TC113"]\n',
            "sub/inner/m.curve": MIXED,
        },
    )
    run = lint(capsys, "--output-format", "json", ".")
    found = sorted((Path(i["filename"]).relative_to(tree).as_posix(), i["code"]) for i in run.json())
    assert found == [("m.curve", "TC106"), ("sub/inner/m.curve", "TC113"), ("sub/m.curve", "TC111")]


def test_targetcurves_toml_before_pyproject_in_one_folder(tree, capsys):
    write(
        tree,
        {"targetcurves.toml": 'select = ["TC106"]\n', "pyproject.toml": '[tool.targetcurves]\nselect = ["TC113"]\n'},
    )
    assert codes(capsys, "m.curve") == ["TC106"]


def test_config_option_and_isolated(tree, capsys):
    write(tree, {"targetcurves.toml": 'select = ["TC106"]\n', "other/custom.toml": 'select = ["TC113"]\n'})
    assert codes(capsys, "--config", "other/custom.toml", "m.curve") == ["TC113"]
    assert codes(capsys, "--isolated", "m.curve") == ["TC106", "TC111", "TC113"]


def test_config_option_paths_are_relative_to_the_current_folder(tree, capsys):
    # as ruff: a file given with --config has its globs resolved against the current folder
    write(tree, {"other/custom.toml": 'extend-exclude = ["skipped"]\n', "skipped/m.curve": MIXED})
    run = lint(capsys, "--output-format", "json", "--config", "other/custom.toml", ".")
    assert {Path(i["filename"]).relative_to(tree).as_posix() for i in run.json()} == {"m.curve"}


def test_include_roots(tree, capsys):
    write(
        tree,
        {
            "targetcurves.toml": 'include-roots = ["shared"]\n',
            "assets/uses.graphics": 'include "ramp.curves"\n',
            "shared/ramp.curves": BAD_ORDER,
        },
    )
    run = lint(capsys, "--output-format", "json", "assets/uses.graphics")
    assert [(Path(i["filename"]).name, i["code"]) for i in run.json()] == [("ramp.curves", "TC106")]
    write(tree, {"targetcurves.toml": ""})
    assert codes(capsys, "assets/uses.graphics") == ["TC002"]


def test_include_root_on_the_command_line(tree, capsys):
    write(tree, {"assets/uses.graphics": 'include "ramp.curves"\n', "shared/ramp.curves": GOOD})
    assert codes(capsys, "--include-root", "shared", "assets/uses.graphics") == []


def test_allow_outside_roots(tmp_path, monkeypatch, capsys):
    project = tmp_path / "project"
    write(
        tmp_path,
        {
            "outside/ramp.curves": BAD_ORDER,
            "project/targetcurves.toml": "",
            "project/a.graphics": 'include "../outside/ramp.curves"\n',
        },
    )
    monkeypatch.chdir(project)
    assert codes(capsys, "a.graphics") == ["TC002"]
    write(project, {"targetcurves.toml": "allow-outside-roots = true\n"})
    assert codes(capsys, "a.graphics") == ["TC106"]


# ---- mistakes in the configuration ---------------------------------------------------------


@pytest.mark.parametrize(
    "name, text, words",
    [
        ("targetcurves.toml", 'selct = ["TC106"]\n', ["unknown setting `selct`", "did you mean `select`"]),
        (
            "pyproject.toml",
            "[tool.targetcurves]\nper_file_ignores = {}\n",
            ["unknown setting `per_file_ignores`", "[tool.targetcurves]", "`per-file-ignores`"],
        ),
        ("targetcurves.toml", 'select = ["TC999"]\n', ["`select`", "unknown rule or prefix `TC999`"]),
        ("targetcurves.toml", 'ignore = ["input-ordr"]\n', ["`ignore`", "`input-ordr`", "did you mean `input-order`"]),
        ("targetcurves.toml", '[per-file-ignores]\n"*.curve" = ["XX1"]\n', ["`per-file-ignores`", "`XX1`"]),
        ("targetcurves.toml", '[severity]\nTC113 = "fatal"\n', ["severity of `TC113`", '"error" or "warning"']),
        ("targetcurves.toml", '[severity]\nTC9999 = "error"\n', ["`severity`", "`TC9999`"]),
        ("targetcurves.toml", 'select = "TC106"\n', ["`select`", "must be a list of strings"]),
        ("targetcurves.toml", 'allow-outside-roots = "yes"\n', ["`allow-outside-roots`", "true or false"]),
        ("targetcurves.toml", 'output-format = "xml"\n', ["`output-format`", "full, concise"]),
        ("targetcurves.toml", 'select = ["TC106"]\nfoo bar\n', ["invalid TOML", "line 2"]),
    ],
)
def test_bad_configuration_is_an_error_naming_file_and_setting(tree, capsys, name, text, words):
    write(tree, {name: text})
    run = lint(capsys, "m.curve")
    assert run.code == 2
    assert run.out == ""
    assert run.err.startswith("targetcurves: error: ")
    assert str(tree / name) in run.err
    for word in words:
        assert word in run.err
    assert "Traceback" not in run.err


def test_bad_command_line_selector_is_a_usage_error(tree, capsys):
    run = lint(capsys, "--select", "TC9x", "m.curve")
    assert run.code == 2 and "unknown rule or prefix `TC9x`" in run.err


def test_missing_config_file(tree, capsys):
    run = lint(capsys, "--config", "nope.toml", "m.curve")
    assert run.code == 2 and "nope.toml" in run.err


def test_output_format_from_the_configuration(tree, capsys):
    write(tree, {"targetcurves.toml": 'output-format = "concise"\n'})
    run = lint(capsys, "m.curve")
    assert (
        run.out.splitlines()[0]
        == "m.curve:1:14: TC106 input 2 (0) is less than input 1 (1): inputs must be strictly increasing"
    )


# ---- the resolver and the registry directly --------------------------------------------------


def test_resolver_finds_each_folder_once(tmp_path):
    write(tmp_path, {"targetcurves.toml": 'select = ["TC106"]\n', "a/b/c/x.curve": GOOD})
    resolver = ConfigResolver(cwd=tmp_path)
    first = resolver.for_folder(tmp_path / "a" / "b" / "c")
    assert first is resolver.for_folder(tmp_path / "a")
    assert first.config == str(tmp_path / "targetcurves.toml")
    assert first.base == tmp_path
    assert first.enabled == frozenset({"TC106"}) | registry.ALWAYS_ON


def test_fingerprint_follows_what_changes_results(tmp_path):
    base = ConfigResolver(cwd=tmp_path, isolated=True).for_folder(tmp_path)
    same = ConfigResolver(cwd=tmp_path, isolated=True).for_folder(tmp_path)
    other = ConfigResolver(cwd=tmp_path, isolated=True, overrides={"ignore": ["TC113"]}).for_folder(tmp_path)
    excluded = ConfigResolver(cwd=tmp_path, isolated=True, overrides={"extend-exclude": ["x"]}).for_folder(tmp_path)
    assert base.fingerprint == same.fingerprint == excluded.fingerprint
    assert base.fingerprint != other.fingerprint


def test_prefix_expansion():
    assert registry.expand("TC10")[1] == frozenset(c for c in registry.rules() if c.startswith("TC10"))
    assert registry.expand("ALL")[1] == frozenset(registry.rules())
    assert registry.expand("unused-noqa")[1] == frozenset({"TC901"})
    with pytest.raises(KeyError):
        registry.expand("TC7")


def test_config_error_is_an_exception_with_the_file(tmp_path):
    write(tmp_path, {"targetcurves.toml": "colour = 1\n"})
    with pytest.raises(ConfigError, match="targetcurves.toml: unknown setting `colour`"):
        ConfigResolver(cwd=tmp_path).for_folder(tmp_path)


def test_the_formatter_section_is_allowed(tree, capsys):
    write(
        tree,
        {"pyproject.toml": '[tool.targetcurves]\nselect = ["TC113"]\n\n[tool.targetcurves.format]\nline-length = 80\n'},
    )
    assert codes(capsys, "m.curve") == ["TC113"]
    write(tree, {"pyproject.toml": "[tool.targetcurves]\nformat = 3\n"})
    run = lint(capsys, "m.curve")
    assert run.code == 2 and "`format` in [tool.targetcurves] must be a table" in run.err
