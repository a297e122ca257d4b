"""Rule plugins (entry point group `targetcurves.rules`, docs/plugins.md), in this process:
the example plugin (examples/plugins/studio-rules) works wherever a built-in rule does, its
cases pass, and a plugin that cannot be used stops `lint` and `rule` with exit 2 naming it.
tests/test_plugin_install.py installs it into a fresh environment and drives it from outside."""

from __future__ import annotations

import json
import os
import sys
from importlib.metadata import EntryPoint

import pytest
from conftest import ROOT
from rulecases import findings_of, fixed_by, read_cases, template_pattern

from lint_support import lint, write
from targetcurves.cli import main
from targetcurves.lint import cache
from targetcurves.rules import all_rules, get_rule, temporary_rules
from targetcurves.rules.plugins import GROUP, PluginError, fingerprint, forget_plugins, load_plugins

EXAMPLE = ROOT / "examples" / "plugins" / "studio-rules"
STUDIO = EntryPoint(name="studio", value="studio_rules.rules", group=GROUP)
#: ST101 at 4:20 (fixable, unsafe), TC111 at 5:3, ST102 at 7:35
TEXT = (
    'light = {\n  input = { 0, 1 }\n  output = { 0, 1 }\n  post_behaviour = "constant"\n  pre_behavior = "cycle"\n}\n'
    "rotation = { input = { 0, 1 } output = { 90, 180 } }\n"
)


@pytest.fixture
def plugins(monkeypatch, tmp_path):
    """Load entry points as if installed (their rules are forgotten afterwards)."""
    monkeypatch.syspath_prepend(str(EXAMPLE))
    monkeypatch.syspath_prepend(str(tmp_path))
    monkeypatch.chdir(tmp_path)
    with temporary_rules():
        forget_plugins()

        def use(*entries: EntryPoint):
            forget_plugins()
            for name in [m for m in sys.modules if m.startswith(("studio_rules", "broken_rules"))]:
                del sys.modules[name]
            return load_plugins(entries)

        try:
            yield use
        finally:
            forget_plugins()
            for name in [m for m in sys.modules if m.startswith(("studio_rules", "broken_rules"))]:
                del sys.modules[name]


def codes(capsys, *args):
    run = lint(capsys, "--output-format", "json", *args)
    assert run.code in (0, 1), run.err
    return run.codes


def test_the_example_plugin_is_linted_selected_and_silenced(plugins, tmp_path, capsys):
    (loaded,) = plugins(STUDIO)
    assert loaded.codes == ("ST101", "ST102")
    write(tmp_path, {"m.graphics": TEXT})
    assert codes(capsys, "m.graphics") == ["ST101", "TC111", "ST102"]
    assert codes(capsys, "m.graphics", "--select", "ST") == ["ST101", "ST102"]
    assert codes(capsys, "m.graphics", "--select", "ST10") == ["ST101", "ST102"]
    assert codes(capsys, "m.graphics", "--select", "TC") == ["TC111"]
    assert codes(capsys, "m.graphics", "--ignore", "light-cycles,rotation-from-zero") == ["TC111"]
    noqa = TEXT.replace('"constant"', '"constant" -- noqa: ST101').replace("180 } }", "180 } } -- noqa: ST102")
    write(tmp_path, {"n.graphics": noqa, "legacy/o.graphics": TEXT})
    assert codes(capsys, "n.graphics") == ["TC111"]  # silenced, and no unused-noqa
    region = "-- targetcurves: disable=ST101,rotation-starts-at-zero\n" + TEXT
    write(tmp_path, {"r.graphics": region, "targetcurves.toml": '[per-file-ignores]\n"legacy/*" = ["ST1"]\n'})
    assert codes(capsys, "r.graphics") == ["TC111"]
    assert codes(capsys, "legacy/o.graphics") == ["TC111"]


def test_the_example_plugins_fix(plugins, tmp_path, capsys):
    plugins(STUDIO)
    write(tmp_path, {"m.graphics": TEXT})
    assert main(["lint", "--no-cache", "--fix", "--select", "ST101", "m.graphics"]) == 0  # a warning
    assert (tmp_path / "m.graphics").read_text() == TEXT  # its fix is unsafe: not applied
    assert "1 more with `--fix --unsafe-fixes`" in capsys.readouterr().out
    assert main(["lint", "--no-cache", "--fix", "--unsafe-fixes", "--select", "ST101", "m.graphics"]) == 0
    assert (tmp_path / "m.graphics").read_text() == TEXT.replace('"constant"', '"cycle"')


def test_rule_documents_the_plugins_rules(plugins, capsys):
    plugins(STUDIO)
    assert main(["rule", "ST101"]) == 0
    page = capsys.readouterr().out
    assert page.startswith("# ST101 `light-cycles`") and "## Failing example" in page
    assert "example.graphics:4:20: ST101 a light's curve cycles" in page  # its example, run
    assert main(["rule", "rotation-from-zero"]) == 0
    assert "`rotation-from-zero` was renamed: it is now ST102" in capsys.readouterr().err
    assert main(["rule", "--all", "--format", "json"]) == 0
    every = {entry["code"]: entry for entry in json.loads(capsys.readouterr().out)}
    assert every["ST101"]["fixable"] is True and every["ST102"]["aliases"] == ["rotation-from-zero"]
    assert "TC106" in every
    from targetcurves.catalogue import pages

    assert "ST101.md" not in pages()  # docs/rules/ holds the project's own codes


def test_sarif_describes_the_plugins_rules(plugins, tmp_path, capsys):
    plugins(STUDIO)
    write(tmp_path, {"m.graphics": TEXT})
    run = lint(capsys, "--output-format", "sarif", "m.graphics")
    driver = json.loads(run.out)["runs"][0]["tool"]["driver"]
    rules = {rule["id"]: rule for rule in driver["rules"]}
    assert rules["ST101"]["name"] == "light-cycles"
    assert rules["ST101"]["shortDescription"]["text"] == "A light's curve that does not cycle."
    results = json.loads(run.out)["runs"][0]["results"]
    assert {r["ruleId"] for r in results} == {"ST101", "ST102", "TC111"}
    assert all(driver["rules"][r["ruleIndex"]]["id"] == r["ruleId"] for r in results)


def test_the_example_plugins_cases(plugins):
    """A plugin's cases in the project's form (tests/rule_cases/README.md)."""
    plugins(STUDIO)
    for code in ("ST101", "ST102"):
        rule = get_rule(code)
        said = []
        for case in read_cases(EXAMPLE / "cases" / f"{code}.yml", rule):
            found = findings_of(case.text)
            assert found == list(case.findings or ()), case.name
            said += [f.split(" ", 2)[2] for f in found if f.split(" ", 2)[1] == code]
            assert fixed_by(rule, case.text) == case.fixed, case.name
        for key, template in rule.messages.items():
            assert any(template_pattern(template).match(m) for m in said), f"{code}: no case shows `{key}`"


def test_plugins_are_in_the_cache_key(plugins):
    cache.linter_fingerprint.cache_clear()
    try:
        plugins()
        without = (fingerprint(), cache.linter_fingerprint())
        cache.linter_fingerprint.cache_clear()
        plugins(STUDIO)
        with_plugin = (fingerprint(), cache.linter_fingerprint())
    finally:
        cache.linter_fingerprint.cache_clear()
    assert without[0] == "" and "studio=studio_rules.rules" in with_plugin[0] and "ST101,ST102" in with_plugin[0]
    assert without[1] != with_plugin[1]


BROKEN = {
    "import": (
        "raise RuntimeError('the studio server is down')\n",
        "failed to import: RuntimeError: the studio server is down",
    ),
    "taken": (
        "from targetcurves.rules import CurveRule\n\nclass Again(CurveRule):\n    '''x.'''\n    code = 'ST101'\n    name = 'again'\n",
        "cannot declare its rules: code ST101 is declared twice",
    ),
    "taken-name": (
        "from targetcurves.rules import CurveRule\n\nclass Again(CurveRule):\n    '''x.'''\n    code = 'XY101'\n    name = 'input-order'\n",
        "cannot declare its rules: code XY101: the name `input-order` is taken by TC106",
    ),
    "our-prefix": (
        "from targetcurves.rules import CurveRule\n\nclass Ours(CurveRule):\n    '''x.'''\n    code = 'TC777'\n    name = 'ours'\n",
        "claims the code TC777: `TC` codes are the project's own",
    ),
    "no-rule": ("X = 1\n", "declares no rule"),
    "bad-doc": (
        "from targetcurves.rules import CurveRule\n\nclass Bare(CurveRule):\n    '''No examples.'''\n    code = 'XY102'\n    name = 'bare'\n",
        "has a rule whose docstring is not in the built-ins' form: XY102: the docstring needs a failing",
    ),
}


@pytest.mark.parametrize("kind", sorted(BROKEN))
@pytest.mark.parametrize("command", [["lint", "--no-cache", "m.graphics"], ["rule", "TC106"]])
def test_a_plugin_that_cannot_be_used_stops_the_run(plugins, tmp_path, capsys, kind, command):
    source, reason = BROKEN[kind]
    (tmp_path / "broken_rules.py").write_text(source, encoding="utf-8")
    write(tmp_path, {"m.graphics": TEXT})
    broken = EntryPoint(name="studio-extra", value="broken_rules", group=GROUP)  # loaded after `studio`
    with pytest.raises(PluginError):
        plugins(STUDIO, broken)
    before = {rule.code for rule in all_rules()}
    assert main(command) == 2
    err = capsys.readouterr().err
    assert f"the rule plugin `studio-extra` (broken_rules) {reason}" in err, err
    assert "Traceback" not in err
    assert {rule.code for rule in all_rules()} == before  # the broken plugin declared nothing


def test_a_plugin_value_that_is_no_rule(plugins):
    with pytest.raises(PluginError, match="is neither a module of rules nor a rule class"):
        plugins(EntryPoint(name="odd", value="json:dumps", group=GROUP))
    (one,) = plugins(EntryPoint(name="one", value="studio_rules.rules:LightCycles", group=GROUP))
    assert one.codes == ("ST101",)


def test_a_plugin_rule_does_not_decide_what_a_valid_curve_is(plugins):
    """The readers (eval, convert, find_curves) apply the project's rules only."""
    from targetcurves.data.model import Table
    from targetcurves.rules import check_curve
    from targetcurves.rules.plugins import Plugin  # noqa: F401 - the public type of a loaded plugin

    plugins(STUDIO)
    from targetcurves.facts.curvefacts import CurveFacts

    facts = CurveFacts(Table.from_python({"input": [0, 1], "output": [90, 180]}), "rotation")
    assert check_curve(facts) == []
    assert [d.code for d in check_curve(facts, ["ST102"])] == ["ST102"]


DOCUMENT_RULE = '''
from targetcurves.rules import DocumentRule


class NoTabs(DocumentRule):
    """A tab in a file.

    The studio indents with spaces. The finding is at the first tab of each line.

    **Failing example**

    ```lua
    curve = {
    \tinput = { 0, 1 } output = { 0, 1 } }
    ```

    **Passing example**

    ```lua
    curve = { input = { 0, 1 } output = { 0, 1 } }
    ```
    """

    code = "XY201"
    name = "no-tabs"
    severity = "warning"
    messages = {"tab": "a tab: the studio indents with spaces"}

    def check(self, loaded):
        from targetcurves.rules import Span

        for document in loaded.documents.values():
            text = document.source.text
            at = text.find("\\t")
            while at >= 0:
                yield self.finding(self.message("tab"), Span(document.source, at, at + 1))
                at = text.find("\\t", text.find("\\n", at) + 1) if "\\n" in text[at:] else -1
'''


def test_a_plugins_document_rule(plugins, tmp_path, capsys):
    """A DocumentRule of a plugin looks at the whole loaded document."""
    (tmp_path / "broken_rules.py").write_text(DOCUMENT_RULE, encoding="utf-8")
    plugins(EntryPoint(name="tabs", value="broken_rules", group=GROUP))
    write(tmp_path, {"m.graphics": "a = {\n\tinput = { 0, 1 }\n\toutput = { 0, 1 }\n}\n"})
    run = lint(capsys, "--output-format", "json", "m.graphics")
    assert [(f["code"], f["location"]["row"]) for f in run.json()] == [("XY201", 2), ("XY201", 3)]
    assert codes(capsys, "m.graphics", "--ignore", "no-tabs") == []


def test_the_rule_api_is_typed_for_plugins():
    """The example plugin passes `mypy --strict` against the public rule API (py.typed)."""
    import subprocess

    from oracle import need_module

    need_module("mypy", "the type checker (extra `dev`)")
    assert (ROOT / "targetcurves" / "py.typed").is_file()
    done = subprocess.run(
        [sys.executable, "-m", "mypy", "--strict", "--follow-imports=silent", "--no-incremental", "studio_rules"],
        cwd=EXAMPLE,
        env={**os.environ, "PYTHONPATH": str(ROOT)},
        capture_output=True,
        text=True,
        timeout=600,
    )
    assert done.returncode == 0, done.stdout + done.stderr


def test_an_installed_distribution_is_found_without_being_named(plugins, tmp_path):
    """The installed plugins are found from the distributions' metadata (importlib.metadata is
    asked only when an entry_points.txt on the path names the group: a cheap look first)."""
    from targetcurves.rules import plugins as module

    assert not module._may_be_registered()  # nothing in this environment registers rules
    info = tmp_path / "studio_rules-1.0.dist-info"
    info.mkdir()
    (info / "METADATA").write_text("Metadata-Version: 2.1\nName: studio-rules\nVersion: 1.0\n")
    (info / "entry_points.txt").write_text(f"[{GROUP}]\nstudio = studio_rules.rules\n")
    assert module._may_be_registered()
    forget_plugins()
    (loaded,) = load_plugins()
    assert (loaded.name, loaded.distribution, loaded.codes) == ("studio", "studio-rules", ("ST101", "ST102"))


def test_the_server_shows_a_plugin_that_cannot_be_used(plugins, tmp_path):
    from targetcurves.server.documents import LintSettings, lint_document

    (tmp_path / "broken_rules.py").write_text("import nowhere_at_all\n", encoding="utf-8")
    with pytest.raises(PluginError):
        plugins(EntryPoint(name="broken", value="broken_rules", group=GROUP))
    state = lint_document(TEXT, str(tmp_path / "m.graphics"), 1, LintSettings())
    assert state.problem is not None and state.problem.startswith("rule plugin error: the rule plugin `broken`")
    assert "No module named 'nowhere_at_all'" in state.problem and state.findings == []
