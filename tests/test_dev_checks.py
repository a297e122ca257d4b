"""The checks of the project's own code are wired up: .ci/checks.sh runs ruff (lint and
format), mypy and import-linter; .pre-commit-config.yaml runs the same tools as local hooks."""

from __future__ import annotations

import os
import subprocess
import sys
import tomllib
from pathlib import Path

from oracle import need_module

ROOT = Path(__file__).resolve().parent.parent


def test_checks_script_runs_every_tool() -> None:
    script = ROOT / ".ci" / "checks.sh"
    assert os.access(script, os.X_OK)
    text = script.read_text(encoding="utf-8")
    for command in ("ruff check", "ruff format --check", "mypy", "lint_imports_command", "catalogue --check"):
        assert command in text, command


def test_pre_commit_config_is_valid_and_has_the_hooks() -> None:
    need_module("pre_commit", "validates the configuration")
    need_module("yaml", "pre-commit's own dependency")
    import yaml

    config = ROOT / ".pre-commit-config.yaml"
    result = subprocess.run(
        [sys.executable, "-m", "pre_commit", "validate-config", str(config)], capture_output=True, text=True, timeout=60
    )
    assert result.returncode == 0, result.stdout + result.stderr
    hooks = {
        hook["id"] for repo in yaml.safe_load(config.read_text(encoding="utf-8"))["repos"] for hook in repo["hooks"]
    }
    assert {"ruff", "ruff-format", "mypy", "import-linter"} <= hooks


def test_the_tools_are_configured() -> None:
    tool = tomllib.loads((ROOT / "pyproject.toml").read_text(encoding="utf-8"))["tool"]
    assert {"F", "E", "W", "I", "B", "UP", "SIM"} <= set(tool["ruff"]["lint"]["select"])
    strict = tool["mypy"]["overrides"][0]
    assert "targetcurves.curves.curve" in strict["module"] and strict["disallow_untyped_defs"] is True
    assert "strict" not in strict  # a global-only option: given here, mypy would apply it everywhere
    assert [c["type"] for c in tool["importlinter"]["contracts"]][0] == "layers"


def _extra(name: str) -> set[str]:
    """The distributions an extra of pyproject.toml names (lower case, no version)."""
    import re

    extras = tomllib.loads((ROOT / "pyproject.toml").read_text(encoding="utf-8"))["project"]["optional-dependencies"]
    return {_normal(re.split(r"[<>=!~ \[;]", requirement, maxsplit=1)[0]) for requirement in extras[name]}


def _normal(distribution: str) -> str:
    """A distribution's name as PEP 503 compares them: `pre_commit` is `pre-commit`."""
    import re

    return re.sub(r"[-_.]+", "-", distribution).lower()


def test_all_installs_every_optional_feature() -> None:
    features = _extra("usd") | _extra("plot") | _extra("watch") | _extra("completion") | _extra("lsp")
    assert _extra("all") == features


def test_the_test_extra_holds_every_module_a_test_asks_for() -> None:
    """With only the `test` extra installed nothing skips: every module a test asks tests/oracle.py
    (or pytest.importorskip) for comes from a distribution the extra names."""
    import ast
    import importlib.metadata

    wanted: set[str] = set()
    asking = ("need_module", "importorskip")
    for path in (ROOT / "tests").glob("*.py"):
        for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
            if not (isinstance(node, ast.Call) and getattr(node.func, "attr", getattr(node.func, "id", "")) in asking):
                continue
            if node.args and isinstance(node.args[0], ast.Constant) and isinstance(node.args[0].value, str):
                wanted.add(node.args[0].value.split(".")[0])
    assert {"importlinter", "pxr", "pygls"} <= wanted  # the walk finds the calls
    distributions = importlib.metadata.packages_distributions()
    test_extra = _extra("test")
    for module in sorted(wanted):
        names = {_normal(d) for d in distributions.get(module, [])}
        assert names, f"{module} is not installed here"
        assert names & test_extra, f"tests ask for {module} ({', '.join(sorted(names))}), which the test extra lacks"


def test_pytest_runs_without_a_deprecation_warning() -> None:
    """pytest-asyncio warns at start-up while its loop scope is unset (pyproject.toml sets it)."""
    result = subprocess.run(
        [sys.executable, "-m", "pytest", "-q", "-W", "error::DeprecationWarning", "--co", "tests/test_dev_checks.py"],
        cwd=ROOT,
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert result.returncode == 0, result.stdout[-2000:] + result.stderr[-2000:]


def test_hypothesis_is_derandomized_under_ci() -> None:
    """Under CI=true every property runs the same examples each time, its own @settings too."""
    probe = (
        "import sys; sys.path.insert(0, 'tests'); import conftest; from hypothesis import settings; "
        "print(settings.default.derandomize, settings(max_examples=3).derandomize, settings.default.max_examples)"
    )
    env = {k: v for k, v in os.environ.items() if k != "HYPOTHESIS_PROFILE"}
    ci = subprocess.run(
        [sys.executable, "-c", probe], cwd=ROOT, env={**env, "CI": "true"}, capture_output=True, text=True
    )
    assert ci.stdout.split() == ["True", "True", "60"], ci.stdout + ci.stderr
    local = subprocess.run(
        [sys.executable, "-c", probe],
        cwd=ROOT,
        env={k: v for k, v in env.items() if k != "CI"},
        capture_output=True,
        text=True,
    )
    assert local.stdout.split() == ["False", "False", "60"], local.stdout + local.stderr
    for path in (ROOT / "tests").glob("*.py"):  # no test opts out, no other profile is loaded
        if path.name in ("conftest.py", "test_dev_checks.py"):
            continue
        text = path.read_text(encoding="utf-8")
        assert "derandomize=False" not in text and "load_profile" not in text, path
