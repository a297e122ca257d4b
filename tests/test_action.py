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
            .replace("${{ steps.changed.outputs.selection }}", "--changed-since abc123")
        )
        argv = shlex.split(command)[1:]
        args = build_parser("lint").parse_args(argv)  # SystemExit (a test failure) on a bad flag
        assert args.command == "lint" and args.paths == ["assets/"] and args.select == [["TC1"]]
        assert args.changed_since == "abc123"


def _choose_files(cwd: Path, base_ref: str, tmp_path: Path) -> str:
    """Run the action's "Choose the files" step as GitHub would: bash, its env, GITHUB_OUTPUT."""
    import os
    import subprocess

    step = next(s for s in _action()["runs"]["steps"] if s.get("id") == "changed")
    output = tmp_path / "github-output"
    output.write_text("")
    env = {**os.environ, "BASE_REF": base_ref, "ONLY_CHANGED": "true", "GITHUB_OUTPUT": str(output)}
    subprocess.run(["bash", "-e", "-c", step["run"]], cwd=cwd, env=env, check=True, capture_output=True)
    return output.read_text()


def test_the_action_lints_what_a_pull_request_changed(tmp_path, capsys):
    """The step that chooses the files, run in a clone of a repository with a pull request's
    branch: `--changed-since` the merge base on a pull request, every file elsewhere; and the
    command it makes lints exactly the changed file."""
    import os
    import shutil
    import subprocess

    import pytest

    if shutil.which("git") is None:
        pytest.skip("git is not installed")
    env = {
        **os.environ,
        "GIT_AUTHOR_NAME": "t",
        "GIT_AUTHOR_EMAIL": "t@example.invalid",
        "GIT_COMMITTER_NAME": "t",
        "GIT_COMMITTER_EMAIL": "t@example.invalid",
        "GIT_CONFIG_GLOBAL": os.devnull,
    }

    def git(cwd, *args):
        return subprocess.run(["git", *args], cwd=cwd, env=env, check=True, capture_output=True, text=True).stdout

    origin = tmp_path / "origin"
    origin.mkdir()
    git(origin, "init", "-q", "-b", "main")
    (origin / "a.graphics").write_text("c =\n{\n\tinput = { 0, 1 }\n\toutput = { 0, 1 }\n}\n")
    (origin / "b.graphics").write_text("c =\n{\n\tinput = { 0, 1 }\n\toutput = { 0, 1 }\n}\n")
    git(origin, "add", "-A")
    git(origin, "commit", "-q", "-m", "base")
    clone = tmp_path / "clone"
    git(tmp_path, "clone", "-q", str(origin), str(clone))
    git(clone, "checkout", "-q", "-b", "feature")
    (clone / "b.graphics").write_text("c =\n{\n\tinput = { 1, 0 }\n\toutput = { 0, 1 }\n}\n")
    git(clone, "commit", "-q", "-am", "change b")
    base = git(clone, "rev-parse", "origin/main").strip()
    assert _choose_files(clone, "main", tmp_path) == f"selection=--changed-since {base}\n"
    assert _choose_files(clone, "", tmp_path) == "selection=\n"  # a push to the default branch
    from targetcurves.cli import main

    old = os.getcwd()
    os.chdir(clone)
    try:
        capsys.readouterr()
        assert main(["lint", "--no-cache", "--show-files", "--changed-since", base, "."]) == 0
        assert capsys.readouterr().out.split() == ["b.graphics"]
    finally:
        os.chdir(old)
