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
