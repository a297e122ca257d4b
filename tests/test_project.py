"""Promises of the project itself: the README's commands, CI, packaging, start-up imports."""

import json
import re
import subprocess
import sys
import tomllib

from conftest import ROOT


def _block(name: str) -> str:
    text = (ROOT / "README.md").read_text()
    match = re.search(rf"<!-- {name} -->\n```sh\n(.*?)\n```\n<!-- /{name} -->", text, re.S)
    assert match, f"README lacks the {name} block"
    return match.group(1).strip()


def test_readme_has_exactly_two_setup_commands():
    text = (ROOT / "README.md").read_text()
    assert len(re.findall(r"<!-- (main|test)-command -->", text)) == 2
    assert "pip install" in _block("main-command") and "targetcurves" in _block("main-command")
    assert "pytest" in _block("test-command")


def test_ci_runs_the_readme_test_command():
    ci = (ROOT / ".ci" / "run").read_text()
    assert "block test-command" in ci  # .ci/run extracts and runs exactly the README's command


def test_main_command_example_exists():
    paths = re.findall(r"examples/\S*", _block("main-command"))
    assert paths and all((ROOT / p).exists() for p in paths)


def test_nothing_generic_is_installed_at_the_top_of_site_packages():
    config = tomllib.loads((ROOT / "pyproject.toml").read_text())
    wheel = config["tool"]["hatch"]["build"]["targets"]["wheel"]
    assert wheel["packages"] == ["targetcurves"]
    hook = (ROOT / "hatch_build.py").read_text()
    assert '"targetcurves/grammar"' in hook and '"targetcurves/converters"' in hook
    for group in config["project"].get("entry-points", {}).values():
        for target in group.values():
            assert target.startswith("targetcurves."), target


HEAVY = ("numpy", "pxr", "matplotlib", "scipy")


def _modules_after(argv: list[str]) -> set[str]:
    script = (
        "import sys, json\n"
        "from targetcurves.cli import main\n"
        "try:\n"
        f"    main({argv!r})\n"
        "except SystemExit:\n"
        "    pass\n"
        "sys.stdout.flush()\n"
        "print('\\n@@' + json.dumps(sorted(sys.modules)))\n"
    )
    result = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True, cwd=ROOT, timeout=120)
    marker = result.stdout.rsplit("@@", 1)
    assert len(marker) == 2, result.stderr
    return set(json.loads(marker[1]))


def test_lint_imports_nothing_heavy():
    modules = _modules_after(["lint", "--no-cache", "examples/"])
    assert "targetcurves.cli.lint" in modules
    assert not {m.split(".")[0] for m in modules} & set(HEAVY)


def test_format_imports_nothing_heavy():
    modules = _modules_after(["format", "--check", "examples/"])
    assert "targetcurves.cli.format" in modules
    assert not {m.split(".")[0] for m in modules} & set(HEAVY)
    # the formatter shares lint's settings but needs none of the rules
    assert "targetcurves.rules" not in modules
