"""End to end with the real pre-commit: the hooks of .pre-commit-hooks.yaml refuse a commit
with a bad curve, showing the finding, and accept a good one; the fix hook fixes.

pre-commit installs hooks from a git repository at a commit, so the test snapshots this
checkout as it is on disk (tracked and new files, uncommitted changes included) into a
temporary repository with one commit. pre-commit then builds the hook's environment with pip
(hatchling, lark, numpy from the package index): about 20-40 s on first use. The test is
skipped, saying why, only when that environment cannot be built for want of the index.
"""

from __future__ import annotations

import os
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

from oracle import missing, need_executable, need_module

ROOT = Path(__file__).resolve().parent.parent
SKIPPED_NAMES = {".git", ".targetcurves_cache", "__pycache__", ".pytest_cache", ".hypothesis", "build", "dist"}
OFFLINE_SIGNS = (
    "Temporary failure in name resolution",
    "NewConnectionError",
    "Network is unreachable",
    "Could not find a version that satisfies",
    "No matching distribution found",
    "ConnectTimeoutError",
)

need_executable("git", "pre-commit installs hooks from a git repository")
# pre-commit as a module of this interpreter (the test extra), not whatever is on PATH
need_module("pre_commit", "the test extra")
PRE_COMMIT = [sys.executable, "-m", "pre_commit"]


def _git(*args: str, cwd: Path, env=None, check: bool = True) -> subprocess.CompletedProcess:
    return subprocess.run(["git", *args], cwd=cwd, env=env, capture_output=True, text=True, check=check, timeout=120)


def _source_files() -> list[str]:
    try:
        listed = _git("ls-files", "-z", "--cached", "--others", "--exclude-standard", cwd=ROOT).stdout
        names = [n for n in listed.split("\0") if n]
    except (subprocess.CalledProcessError, OSError):
        names = [str(p.relative_to(ROOT)) for p in ROOT.rglob("*") if p.is_file()]
    return [n for n in names if not (set(Path(n).parts) & SKIPPED_NAMES) and (ROOT / n).is_file()]


def _snapshot(target: Path, env) -> str:
    """This checkout as it is on disk, committed once in a new repository; returns the commit."""
    for name in _source_files():
        destination = target / name
        destination.parent.mkdir(parents=True, exist_ok=True)
        shutil.copy2(ROOT / name, destination)
    _git("init", "-q", cwd=target, env=env)
    _git("add", "-A", cwd=target, env=env)
    _git("commit", "-q", "--no-verify", "-m", "snapshot", cwd=target, env=env)
    return _git("rev-parse", "HEAD", cwd=target, env=env).stdout.strip()


def test_pre_commit_refuses_a_bad_curve_and_accepts_a_good_one(tmp_path):
    env = dict(os.environ)
    env.update(
        {
            "PRE_COMMIT_HOME": str(tmp_path / "pre-commit-home"),
            "GIT_AUTHOR_NAME": "t",
            "GIT_AUTHOR_EMAIL": "t@example.invalid",
            "GIT_COMMITTER_NAME": "t",
            "GIT_COMMITTER_EMAIL": "t@example.invalid",
            "GIT_CONFIG_NOSYSTEM": "1",
        }
    )
    env.pop("TARGETCURVES_CACHE_DIR", None)
    hooks = tmp_path / "hooks"
    hooks.mkdir()
    revision = _snapshot(hooks, env)

    work = tmp_path / "work"
    work.mkdir()
    _git("init", "-q", cwd=work, env=env)
    (work / ".pre-commit-config.yaml").write_text(
        f"repos:\n- repo: {hooks}\n  rev: {revision}\n  hooks:\n  - id: targetcurves-lint\n  - id: targetcurves-fix\n"
    )
    (work / "targetcurves.toml").write_text('extend-exclude = ["vendor"]\n')
    subprocess.run([*PRE_COMMIT, "install"], cwd=work, env=env, check=True, capture_output=True, timeout=120)

    # 1. a curve whose inputs go backwards: the commit is refused, the finding shown
    (work / "bad.curve").write_text("input = { 1, 0 }\noutput = { 0, 1 }\n")
    (work / "vendor").mkdir()
    (work / "vendor" / "theirs.curve").write_text("input = { 2, 1 }\noutput = { 0, 1 }\n")  # excluded: --force-exclude
    _git("add", "-A", cwd=work, env=env)
    refused = subprocess.run(
        ["git", "commit", "-m", "bad"], cwd=work, env=env, capture_output=True, text=True, timeout=900
    )
    shown = refused.stdout + refused.stderr
    if refused.returncode != 0 and "bad.curve" not in shown:
        log = tmp_path / "pre-commit-home" / "pre-commit.log"
        details = shown + (log.read_text() if log.exists() else "")
        if any(sign in details for sign in OFFLINE_SIGNS):
            missing(
                "pre-commit could not build the hook environment without the package index: "
                + details.strip().splitlines()[-1]
            )
        pytest.fail("pre-commit failed before running the hook:\n" + details)
    assert refused.returncode != 0
    assert "bad.curve:1:14: TC106 input 2 (0) is less than input 1 (1)" in shown
    assert "theirs.curve" not in shown
    assert _git("rev-list", "--all", cwd=work, env=env).stdout.strip() == ""  # nothing committed

    # 2. the curve corrected: the commit goes through
    (work / "bad.curve").write_text("input = { 0, 1 }\noutput = { 0, 1 }\n")
    _git("add", "-A", cwd=work, env=env)
    accepted = subprocess.run(
        ["git", "commit", "-m", "good"], cwd=work, env=env, capture_output=True, text=True, timeout=300
    )
    assert accepted.returncode == 0, accepted.stdout + accepted.stderr
    assert "targetcurves lint" in accepted.stderr + accepted.stdout and "Passed" in accepted.stderr + accepted.stdout

    # 3. the fix hook fixes a misspelt key; pre-commit refuses the commit because files changed,
    #    and the fixed file then commits
    (work / "spelt.curve").write_text('input = { 0, 1 }\noutput = { 0, 1 }\npre_behavior = "cycle"\n')
    _git("add", "spelt.curve", cwd=work, env=env)
    fixed = subprocess.run(
        ["git", "commit", "-m", "spelling"], cwd=work, env=env, capture_output=True, text=True, timeout=300
    )
    assert fixed.returncode != 0
    assert "files were modified by this hook" in fixed.stdout + fixed.stderr
    assert (work / "spelt.curve").read_text().endswith('pre_behaviour = "cycle"\n')
    _git("add", "spelt.curve", cwd=work, env=env)
    again = subprocess.run(
        ["git", "commit", "-m", "spelling"], cwd=work, env=env, capture_output=True, text=True, timeout=300
    )
    assert again.returncode == 0, again.stdout + again.stderr
    assert len(_git("rev-list", "--all", cwd=work, env=env).stdout.split()) == 2
