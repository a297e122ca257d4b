"""action.yml (the GitHub Action) agrees with the command line: every `targetcurves lint`
it runs parses with the real parser, and the inputs it declares are the ones its steps use."""

from __future__ import annotations

import re
import shlex
from pathlib import Path

from oracle import need_module
from targetcurves.cli import build_parser

ROOT = Path(__file__).resolve().parent.parent


def _action() -> dict:
    yaml = need_module("yaml", "PyYAML reads action.yml")
    return yaml.safe_load((ROOT / "action.yml").read_text())


def test_the_action_is_a_composite_action_with_its_inputs_used():
    action = _action()
    assert action["runs"]["using"] == "composite"
    steps = action["runs"]["steps"]
    text = "\n".join(str(step) for step in steps)
    used = set(re.findall(r"inputs\.([a-z-]+)", text))
    assert used == set(action["inputs"]), "every input is used, and only declared inputs are"
    assert any("setup-python" in step.get("uses", "") for step in steps)
    assert all("shell" in step for step in steps if "run" in step)


def test_the_lint_commands_of_the_action_parse():
    steps = _action()["runs"]["steps"]
    runs = [step["run"] for step in steps if "targetcurves lint" in step.get("run", "")]
    assert any("--output-format github" in run for run in runs)
    assert any("--output-format sarif" in run for run in runs)
    for run in runs:
        # the inputs stand in as plausible values: paths, extra options, a file name
        command = (
            run.replace("${{ inputs.paths }}", "assets/")
            .replace("${{ inputs.args }}", "--select TC1")
            .replace("${{ inputs.sarif-file }}", "out.sarif")
        )
        argv = shlex.split(command)[1:]
        args = build_parser("lint").parse_args(argv)  # SystemExit (a test failure) on a bad flag
        assert args.command == "lint" and args.paths == ["assets/"] and args.select == [["TC1"]]
