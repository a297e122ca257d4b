"""Our own modules are imported unconditionally: a broken one fails the run (exit 2) naming it,
never "All checks passed!". Checked on a temporary copy of the repository."""

from __future__ import annotations

import os
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent


@pytest.fixture(scope="module")
def copy(tmp_path_factory: pytest.TempPathFactory) -> Path:
    target = tmp_path_factory.mktemp("repo")
    for part in ("targetcurves", "converters", "grammar"):
        shutil.copytree(ROOT / part, target / part, ignore=shutil.ignore_patterns("__pycache__"))
    shutil.copy(ROOT / "pyproject.toml", target / "pyproject.toml")
    (target / "ok.curve").write_text("input = { 0, 1 }\noutput = { 0, 1 }\n", encoding="utf-8")
    return target


def run_in(copy: Path, *args: str) -> subprocess.CompletedProcess[str]:
    env = {**os.environ, "PYTHONPATH": str(copy), "PYTHONDONTWRITEBYTECODE": "1"}
    env.pop("TARGETCURVES_DEBUG", None)
    return subprocess.run(
        [sys.executable, "-m", "targetcurves", *args], cwd=copy, env=env, capture_output=True, text=True, timeout=120
    )


def break_module(copy: Path, relative: str, text: str) -> str:
    path = copy / relative
    original = path.read_text(encoding="utf-8")
    path.write_text(original + text, encoding="utf-8")
    return original


@pytest.mark.parametrize(
    ("relative", "module", "breakage"),
    [
        (
            "targetcurves/rules/shape/tc106_input_order.py",
            "targetcurves.rules.shape.tc106_input_order",
            "\nraise RuntimeError('a bad edit')\n",
        ),
        (
            "targetcurves/rules/tangents/tc114_regressive_tangent.py",
            "targetcurves.rules.tangents.tc114_regressive_tangent",
            "\ndef broken(:\n",
        ),
        (
            "targetcurves/rules/names/tc107_unknown_behaviour.py",
            "targetcurves.rules.names.tc107_unknown_behaviour",
            "\nfrom .nowhere import nothing\n",
        ),
    ],
)
@pytest.mark.parametrize("command", [["lint", "ok.curve"], ["rule", "TC106"], ["eval", "ok.curve", "--at", "0.5"]])
def test_a_broken_rule_module_fails_the_run_naming_it(
    copy: Path, relative: str, module: str, breakage: str, command: list[str]
) -> None:
    assert run_in(copy, *command).returncode == 0  # the copy works before it is broken
    original = break_module(copy, relative, breakage)
    try:
        result = run_in(copy, *command)
    finally:
        (copy / relative).write_text(original, encoding="utf-8")
    assert result.returncode == 2, result
    assert f"the module {module} failed to import" in result.stderr
    assert "All checks passed" not in result.stdout
    assert "Traceback" not in result.stderr
