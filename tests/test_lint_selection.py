"""Which files a run lints: `--changed-since REV` in real git repositories, `--shard K/N`, and
`merge-reports` for the shards' outputs (docs/lint.md#linting-what-changed, #shards)."""

from __future__ import annotations

import json
import os
import shutil
import subprocess

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from lint_support import lint, write
from targetcurves.lint.selection import parse_shard, shard

pytestmark = pytest.mark.skipif(shutil.which("git") is None, reason="git is not installed")

GOOD = "c =\n{\n\tinput = { 0, 1 }\n\toutput = { 0, 1 }\n}\n"
BAD = "c =\n{\n\tinput = { 1, 0 }\n\toutput = { 0, 1 }\n}\n"


def git(root, *args: str) -> str:
    env = {
        **os.environ,
        "GIT_AUTHOR_NAME": "t",
        "GIT_AUTHOR_EMAIL": "t@example.invalid",
        "GIT_COMMITTER_NAME": "t",
        "GIT_COMMITTER_EMAIL": "t@example.invalid",
        "GIT_CONFIG_GLOBAL": os.devnull,
    }
    return subprocess.run(["git", *args], cwd=root, env=env, check=True, capture_output=True, text=True).stdout


@pytest.fixture
def repo(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    git(tmp_path, "init", "-q", "-b", "main")
    write(
        tmp_path,
        {
            "pyproject.toml": "[tool.targetcurves]\n",
            "common/shared.graphics": GOOD,
            "middle.graphics": 'include "common/shared.graphics"\n',
            "top.graphics": 'include "middle.graphics"\n',
            "alone.graphics": GOOD,
            "old-name.graphics": GOOD,
            "staged.graphics": GOOD,
        },
    )
    git(tmp_path, "add", "-A")
    git(tmp_path, "commit", "-q", "-m", "base")
    return tmp_path


def linted(capsys, *args: str) -> list[str]:
    run = lint(capsys, "--show-files", *args)
    assert run.code == 0, run.err
    return sorted(run.out.split())


def test_nothing_changed_lints_nothing(repo, capsys):
    assert linted(capsys, "--changed-since", "HEAD", ".") == []


def test_a_change_and_every_file_that_includes_it(repo, capsys):
    (repo / "common" / "shared.graphics").write_text(BAD)  # unstaged
    assert linted(capsys, "--changed-since", "HEAD", ".") == [
        "common/shared.graphics",
        "middle.graphics",
        "top.graphics",
    ]
    run = lint(capsys, "--changed-since", "HEAD", "--output-format", "json", ".")
    assert run.code == 1 and {os.path.basename(i["filename"]) for i in run.json()} == {"shared.graphics"}


def test_committed_staged_untracked_and_renamed(repo, capsys):
    (repo / "alone.graphics").write_text(BAD)
    git(repo, "commit", "-q", "-am", "committed")
    (repo / "staged.graphics").write_text(GOOD + "\n")
    git(repo, "add", "staged.graphics")
    git(repo, "mv", "old-name.graphics", "new-name.graphics")
    write(repo, {"untracked.graphics": GOOD, "ignored.graphics": GOOD, ".gitignore": "ignored.graphics\n"})
    found = linted(capsys, "--changed-since", "HEAD~1", ".")
    assert found == ["alone.graphics", "new-name.graphics", "staged.graphics", "untracked.graphics"]


def test_a_deleted_include_makes_its_includer_changed(repo, capsys):
    (repo / "common" / "shared.graphics").unlink()
    assert linted(capsys, "--changed-since", "HEAD", ".") == ["middle.graphics", "top.graphics"]


def test_errors_outside_git_and_for_an_unknown_revision(repo, capsys, tmp_path_factory, monkeypatch):
    run = lint(capsys, "--changed-since", "no-such-branch", ".")
    assert run.code == 2 and "`no-such-branch` is not a revision" in run.err
    assert lint(capsys, "--changed-since=--all", ".").code == 2
    outside = tmp_path_factory.mktemp("plain")
    (outside / "a.graphics").write_text(GOOD)
    monkeypatch.chdir(outside)
    run = lint(capsys, "--changed-since", "HEAD", ".")
    assert run.code == 2 and "is not inside a git repository" in run.err


@settings(max_examples=60, deadline=None)
@given(
    st.lists(
        st.lists(st.text("abc_-", min_size=1, max_size=4), min_size=1, max_size=3).map("/".join),
        unique=True,
        max_size=40,
    ),
    st.integers(1, 8),
)
def test_shards_partition_the_files(names, total):
    """Disjoint, together all files, none empty when there are at least N files, and adding a
    file moves at most one file across each boundary between shards."""
    from pathlib import Path

    root = Path("/project")
    paths = [str(root / name) for name in names]
    shards = [shard(paths, paths, root, k, total) for k in range(1, total + 1)]
    together = [p for s in shards for p in s]
    assert sorted(together) == sorted(paths) and len(together) == len(set(together))
    if len(paths) >= total:
        assert all(shards)
    # deterministic, and each shard keeps the order of the files given
    assert shards == [shard(paths, paths, root, k, total) for k in range(1, total + 1)]
    for s in shards:
        assert s == [p for p in paths if p in s]
    added = paths + [str(root / "zz-new")]
    after = [shard(added, added, root, k, total) for k in range(1, total + 1)]
    home = {p: k for k, s in enumerate(shards) for p in s}
    moved = [p for k, s in enumerate(after) for p in s if p in home and home[p] != k]
    assert len(moved) <= total - 1


def test_shard_option(repo, capsys):
    every = linted(capsys, ".")
    parts = [linted(capsys, "--shard", f"{k}/3", ".") for k in (1, 2, 3)]
    assert sorted(p for part in parts for p in part) == every and all(parts)
    assert lint(capsys, "--shard", "4/3", ".").code == 2
    assert lint(capsys, "--shard", "x", ".").code == 2
    assert parse_shard("2/5") == (2, 5)


def test_merge_reports_of_shards(repo, capsys):
    from targetcurves.cli import main

    (repo / "alone.graphics").write_text(BAD)
    (repo / "staged.graphics").write_text(BAD)
    for fmt in ("json", "sarif"):
        outputs = []
        for k in (1, 2, 3):
            name = f"part{k}.{fmt}"
            lint(capsys, "--shard", f"{k}/3", "--output-format", fmt, "--output-file", name, ".")
            outputs.append(name)
        lint(capsys, "--output-format", fmt, "--output-file", f"whole.{fmt}", ".")
        assert main(["merge-reports", *outputs, "-o", f"merged.{fmt}"]) == 0
        merged = json.loads((repo / f"merged.{fmt}").read_text())
        whole = json.loads((repo / f"whole.{fmt}").read_text())
        if fmt == "json":
            assert merged == whole
        else:
            assert len(merged["runs"]) == 1
            assert merged["runs"][0]["results"] == whole["runs"][0]["results"] or sorted(
                json.dumps(r, sort_keys=True) for r in merged["runs"][0]["results"]
            ) == sorted(json.dumps(r, sort_keys=True) for r in whole["runs"][0]["results"])
            assert merged["runs"][0]["tool"] == whole["runs"][0]["tool"]
    capsys.readouterr()
    assert main(["merge-reports", "part1.json", "part1.sarif"]) == 2
    assert "different formats" in capsys.readouterr().err
