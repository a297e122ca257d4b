"""Which files `targetcurves lint` looks at: folders searched with include / exclude globs,
.gitignore respected, files named on the command line always linted unless --force-exclude."""

from __future__ import annotations

import fnmatch
import os

import pytest
from hypothesis import given
from hypothesis import strategies as st

from lint_support import GOOD, lint, write
from targetcurves.lint.config import ConfigResolver
from targetcurves.settings.files import discover
from targetcurves.settings.globs import Glob, GlobSet


def found(root, *paths, **kwargs) -> list[str]:
    resolver = ConfigResolver(cwd=root, overrides=kwargs.pop("overrides", None))
    result = discover(list(paths) or ["."], resolver, **kwargs)
    assert not result.problems
    return sorted(p for p, _ in result.files)


@pytest.fixture
def tree(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    write(
        tmp_path,
        {
            "a.graphics": GOOD,
            "b.particles": GOOD,
            "c.curve": GOOD,
            "d.curves": GOOD,
            "notes.txt": "not a curve file",
            "e.lua": GOOD,
            "sub/deep/f.curve": GOOD,
            "build/g.curve": GOOD,
            ".git/h.curve": GOOD,
            "node_modules/i.curve": GOOD,
        },
    )
    return tmp_path


def test_default_include_and_exclude(tree):
    assert found(tree) == ["a.graphics", "b.particles", "c.curve", "d.curves", "sub/deep/f.curve"]


def test_include_setting_replaces_and_extend_include_adds(tree):
    write(tree, {"targetcurves.toml": 'include = ["*.lua"]\n'})
    assert found(tree) == ["e.lua"]
    write(tree, {"targetcurves.toml": 'extend-include = ["*.lua"]\n'})
    assert "e.lua" in found(tree) and "a.graphics" in found(tree)


def test_exclude_globs(tree):
    write(tree, {"targetcurves.toml": 'extend-exclude = ["sub/deep", "*.particles"]\n'})
    assert found(tree) == ["a.graphics", "c.curve", "d.curves"]
    # exclude replaces the defaults: build/ is linted again, .git never by default
    write(tree, {"targetcurves.toml": 'exclude = ["d.curves"]\n'})
    assert "build/g.curve" in found(tree) and "d.curves" not in found(tree)


def test_anchored_exclude_is_relative_to_the_configuration(tree):
    write(tree, {"targetcurves.toml": 'extend-exclude = ["/f.curve", "deep/f.curve"]\n'})
    assert "sub/deep/f.curve" in found(tree)  # neither pattern names its path from the top
    write(tree, {"targetcurves.toml": 'extend-exclude = ["sub/**/f.curve"]\n'})
    assert "sub/deep/f.curve" not in found(tree)


def test_a_file_named_is_linted_even_when_excluded_unless_force_exclude(tree):
    write(tree, {"targetcurves.toml": 'extend-exclude = ["c.curve", "sub"]\n', "notes.cfg": GOOD})
    assert found(tree, "c.curve", "sub/deep/f.curve", "notes.cfg") == ["c.curve", "notes.cfg", "sub/deep/f.curve"]
    assert found(tree, "c.curve", "sub/deep/f.curve", "notes.cfg", force_exclude=True) == ["notes.cfg"]
    write(tree, {"targetcurves.toml": 'extend-exclude = ["c.curve"]\nforce-exclude = true\n'})
    assert found(tree, "c.curve") == []


def test_each_file_once_in_a_stable_order(tree):
    assert found(tree, "c.curve", ".", "./c.curve") == [
        "a.graphics",
        "b.particles",
        "c.curve",
        "d.curves",
        "sub/deep/f.curve",
    ]


def test_command_line_exclude(tree, capsys):
    run = lint(capsys, "--show-files", "--extend-exclude", "sub", "--exclude", "a.graphics")
    # --exclude replaces the default list (build/, node_modules/ ...); .git is never searched
    assert run.out.split() == ["b.particles", "build/g.curve", "c.curve", "d.curves", "node_modules/i.curve"]


# ---- .gitignore --------------------------------------------------------------------------------


def test_gitignore_is_respected_in_a_work_tree(tree):
    write(
        tree,
        {
            ".gitignore": "# generated\n*.particles\n/c.curve\nsub/\n!keep.particles\n",
            "keep.particles": GOOD,
            "x/c.curve": GOOD,
        },
    )
    assert found(tree) == ["a.graphics", "d.curves", "keep.particles", "x/c.curve"]
    assert found(tree, respect_gitignore=False) == [
        "a.graphics",
        "b.particles",
        "c.curve",
        "d.curves",
        "keep.particles",
        "sub/deep/f.curve",
        "x/c.curve",
    ]


def test_nested_gitignore_and_info_exclude(tree):
    write(
        tree,
        {
            "sub/.gitignore": "*.curve\n!f.curve\n",
            "sub/deep/.gitignore": "f.curve\n",
            "sub/other.curve": GOOD,
            ".git/info/exclude": "d.curves\n",
        },
    )
    assert found(tree) == ["a.graphics", "b.particles", "c.curve"]


def test_gitignore_above_the_folder_searched(tree):
    write(tree, {".gitignore": "deep/\n"})
    assert found(tree, "sub") == []
    assert found(tree, "sub/deep/f.curve") == ["sub/deep/f.curve"]  # named: linted


def test_gitignore_outside_a_work_tree_is_not_read(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    write(tmp_path, {".gitignore": "*.curve\n", "a.curve": GOOD})
    assert found(tmp_path) == ["a.curve"]


def test_respect_gitignore_setting(tree):
    write(tree, {".gitignore": "*.curve\n", "targetcurves.toml": "respect-gitignore = false\n"})
    assert "c.curve" in found(tree)


# ---- odd entries ---------------------------------------------------------------------------


def test_missing_path_and_fifo_are_problems(tree):
    os.mkfifo(tree / "pipe.curve")
    resolver = ConfigResolver(cwd=tree)
    result = discover(["nope.curve", "pipe.curve", "c.curve"], resolver)
    assert [p for p, _ in result.files] == ["c.curve"]
    assert result.problems == [
        ("nope.curve", "cannot read the file: No such file or directory"),
        ("pipe.curve", "cannot read the file: not a regular file (a FIFO, socket or device)"),
    ]
    # found while searching a folder, a FIFO is passed over (it is not a file to lint)
    assert "pipe.curve" not in found(tree)


def test_symlinked_folders_are_not_followed_but_files_are(tree):
    os.symlink(tree / "sub", tree / "loop")
    os.symlink(tree / "sub" / "deep" / "f.curve", tree / "link.curve")
    assert found(tree) == ["a.graphics", "b.particles", "c.curve", "d.curves", "link.curve", "sub/deep/f.curve"]


# ---- globs -----------------------------------------------------------------------------------


@pytest.mark.parametrize(
    "pattern, path, expected",
    [
        ("*.curve", "a/b/x.curve", True),
        ("x.curve", "a/x.curve", True),
        ("/x.curve", "a/x.curve", False),
        ("/x.curve", "x.curve", True),
        ("a/*.curve", "a/x.curve", True),
        ("a/*.curve", "a/b/x.curve", False),
        ("a/**/x.curve", "a/x.curve", True),
        ("a/**/x.curve", "a/b/c/x.curve", True),
        ("**/x.curve", "a/b/x.curve", True),
        ("a/**", "a/b/c", True),
        ("{a,b}/*.curve", "b/x.curve", True),
        ("{a,b}/*.curve", "c/x.curve", False),
        ("x[0-9].curve", "x5.curve", True),
        ("x[!0-9].curve", "x5.curve", False),
        ("x?.curve", "x/.curve", False),
        ("\\*.curve", "*.curve", True),
        ("\\*.curve", "a.curve", False),
    ],
)
def test_glob_semantics(pattern, path, expected):
    parts = path.split("/")
    assert Glob.compile(pattern).matches(path, parts[-1]) is expected


def test_directory_only_patterns_and_ancestors():
    globs = GlobSet(["gen/"])
    assert globs.matches_path(["a", "gen", "x.curve"], True)
    assert not globs.matches_path(["a", "gen"], True, is_dir=False)
    assert GlobSet(["build"]).matches_path(["tmp", "build", "x.curve"], False)


@given(
    st.text(alphabet="ab*?.[]!", min_size=1, max_size=8),
    st.text(alphabet="ab.", min_size=0, max_size=8),
)
def test_name_globs_agree_with_fnmatch(pattern, name):
    # Without `/`, `**`, braces or escapes our dialect is fnmatch's on a single name.
    assert Glob.compile(pattern).matches(None, name) == fnmatch.fnmatchcase(name, pattern)
