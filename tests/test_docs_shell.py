"""Every shell block of README.md and docs/*.md runs as written, in a temporary copy of the
repository with this checkout's package importable and `targetcurves` on PATH.

A block runs with bash; it passes when no command in it exits with 2 or more (bad usage, a file
that cannot be read, an internal error: exit 1 is what a command with findings answers) and
nothing prints "internal error". `$ ` prompts of ```console blocks are removed. Markers, an HTML
comment on the line before the block, say what a block needs (README.md, Development):

- `<!-- docs-test: skip (REASON) -->`: not run, for REASON (it installs packages, or starts a
  process that does not end); the test reports the reason when it skips;
- `<!-- docs-test: needs MODULE ... -->`: run only when the Python modules can be imported
  (tests/oracle.py: skipped with the reason here, a failure under CI=true);
- `<!-- main-command -->` and `<!-- test-command -->` (README): the install and the whole
  test suite, which .ci/run runs itself; not run here.
"""

from __future__ import annotations

import os
import re
import shutil
import subprocess
import sys
from pathlib import Path

import pytest
from conftest import ROOT

from oracle import need_module

_BLOCK = re.compile(r"(?m)^(?P<marker><!--[^\n]*-->\n)?```(?P<lang>sh|bash|shell|console)\n(?P<body>.*?)^```", re.S)
_SKIP = re.compile(r"<!-- docs-test: skip \((?P<reason>[^)]*)\) -->")
_NEEDS = re.compile(r"<!-- docs-test: needs (?P<modules>[\w. ]+) -->")
_RUN_ELSEWHERE = {
    "<!-- main-command -->": "the install command: .ci/run runs it",
    "<!-- test-command -->": "the whole test suite: .ci/run runs it",
}
#: Copied into the temporary repository: what the docs' commands read (not caches, not .git).
_COPIED = ("README.md", "pyproject.toml", "targetcurves", "grammar", "converters", "docs", "examples", "bench")


def _all_blocks() -> list[tuple[str, str, str, str]]:
    """(where, marker, lang, body) of every shell block of README.md and docs/*.md."""
    found = []
    for path in [ROOT / "README.md", *sorted((ROOT / "docs").glob("*.md"))]:
        text = path.read_text(encoding="utf-8")
        for match in _BLOCK.finditer(text):
            line = text.count("\n", 0, match.start("lang")) + 1
            found.append((f"{path.name}:{line}", match.group("marker") or "", match.group("lang"), match.group("body")))
    return found


def _not_run(marker: str) -> str | None:
    """Why a block is not run here, or None when it is."""
    for exact, reason in _RUN_ELSEWHERE.items():
        if marker.strip() == exact:
            return reason
    skip = _SKIP.search(marker)
    return skip.group("reason") if skip else None


def _blocks() -> list:
    # Blocks marked not to run are no test cases (so a run reports no skip for them): they are
    # listed, each with its reason, by test_blocks_not_run_say_why.
    return [
        pytest.param(marker, lang, body, id=where)
        for where, marker, lang, body in _all_blocks()
        if _not_run(marker) is None
    ]


def _script(lang: str, body: str) -> str:
    if lang == "console":
        lines = [line[2:] for line in body.splitlines() if line.startswith("$ ")]
        return "\n".join(lines) + "\n"
    return body


@pytest.fixture(scope="module")
def repository(tmp_path_factory):
    """A copy of the repository, and a `targetcurves` on PATH that runs its package."""
    copy = tmp_path_factory.mktemp("repository")
    ignore = shutil.ignore_patterns("__pycache__", ".targetcurves_cache", ".hypothesis", "*.pyc")
    for name in _COPIED:
        source = ROOT / name
        if source.is_dir():
            shutil.copytree(source, copy / name, ignore=ignore, symlinks=True)
        elif source.is_file():
            shutil.copy2(source, copy / name)
    (copy / ".git").mkdir()  # the project root, as in a checkout
    bin_dir = copy / ".bin"
    bin_dir.mkdir()
    launcher = bin_dir / "targetcurves"
    launcher.write_text(f'#!/bin/sh\nexec "{sys.executable}" -m targetcurves "$@"\n')
    launcher.chmod(0o755)
    return copy


@pytest.mark.parametrize(("marker", "lang", "body"), _blocks())
def test_shell_block_runs_as_written(repository, marker, lang, body):
    needs = _NEEDS.search(marker)
    for module in needs.group("modules").split() if needs else ():
        need_module(module, "a documentation block uses it")
    work = repository / ".run"
    if work.exists():
        shutil.rmtree(work)
    shutil.copytree(repository, work, ignore=shutil.ignore_patterns(".run"), symlinks=True)
    # Each command's exit code is looked at: 2 or more (bad usage, unreadable, internal) fails.
    script = (
        "set -E\ntrap 'code=$?; if [ $code -ge 2 ]; then echo \"exit $code: $BASH_COMMAND\" >&2; exit $code; fi' ERR\n"
    )
    env = {
        **os.environ,
        "PATH": f"{work / '.bin'}{os.pathsep}{os.environ.get('PATH', '')}",
        "PYTHONPATH": str(work),
        "MPLBACKEND": "Agg",
    }
    env.pop("DISPLAY", None)
    env.pop("WAYLAND_DISPLAY", None)
    done = subprocess.run(
        ["bash", "-c", script + _script(lang, body)],
        cwd=work,
        env=env,
        capture_output=True,
        text=True,
        timeout=300,
        stdin=subprocess.DEVNULL,
    )
    output = done.stdout + done.stderr
    assert done.returncode < 2, f"exit {done.returncode}:\n{output[-3000:]}"
    assert "internal error" not in output, output[-3000:]
    assert "Traceback" not in output, output[-3000:]
    assert "bash: " not in done.stderr, done.stderr[-3000:]  # a redirection from a missing file, say


def test_blocks_not_run_say_why():
    """The blocks not run here: the README's two set-up commands (.ci/run runs them) and the
    blocks marked `skip` with a reason. Most blocks do run."""
    not_run = {where: _not_run(marker) for where, marker, _, _ in _all_blocks() if _not_run(marker) is not None}
    assert all(reason and reason.strip() for reason in not_run.values()), not_run
    assert set(_RUN_ELSEWHERE.values()) <= set(not_run.values()), not_run
    assert len(_blocks()) > 2 * len(not_run), (len(_blocks()), not_run)


def test_markers_are_the_documented_ones():
    """A marker with a typo would silently run (or skip) a block: each one must be known."""
    for path in [ROOT / "README.md", *sorted((ROOT / "docs").glob("*.md"))]:
        for marker in re.findall(r"<!-- docs-test[^>]*-->", path.read_text(encoding="utf-8")):
            assert _SKIP.fullmatch(marker) or _NEEDS.fullmatch(marker), (path.name, marker)


def test_the_launcher_runs_this_checkout(repository):
    done = subprocess.run(
        [str(repository / ".bin" / "targetcurves"), "--version"],
        env={**os.environ, "PYTHONPATH": str(repository)},
        capture_output=True,
        text=True,
        timeout=60,
    )
    assert done.returncode == 0 and done.stdout.startswith("targetcurves ")
    assert Path(repository).is_dir()
