"""Which of the files found a run lints: those a change touched (`--changed-since REV`), and
one shard of them (`--shard K/N`). docs/lint.md#linting-what-changed.

`--changed-since REV` asks git for the files changed since REV: committed since, staged,
unstaged and untracked (not ignored), a renamed file by its new name; and keeps the files
found that are one of those, or include one of those (directly or through other files, a
deleted one included). Nothing else is linted.

`--shard K/N` orders the files by a hash of their path relative to the project's root and
takes the K-th of N runs of that order: the shards are disjoint, together they are all the
files, none is empty when there are at least N files, and adding a file moves only files
next to a boundary (the order of the others does not change, on any machine).
"""

from __future__ import annotations

import os
from collections.abc import Sequence
from pathlib import Path
from typing import TYPE_CHECKING, TypeVar

from ..core.reading import read_bytes
from ..data.loader import Loader
from .config import ConfigError, Settings

if TYPE_CHECKING:  # pragma: no cover
    import subprocess

T = TypeVar("T")


class SelectionError(ConfigError):
    """git cannot say what changed (no repository, an unknown revision): exit 2."""


def _git(folder: str, *args: str) -> subprocess.CompletedProcess[bytes]:
    import subprocess  # only with --changed-since: not part of every lint's start-up

    try:
        return subprocess.run(["git", *args], cwd=folder, capture_output=True, check=False, timeout=600)
    except FileNotFoundError:
        raise SelectionError("--changed-since needs git, which is not installed (or not on PATH)") from None
    except subprocess.TimeoutExpired:
        raise SelectionError("--changed-since: git did not answer within 10 minutes") from None


def changed_files(revision: str, folder: str = ".") -> set[str]:
    """The real paths of the files changed since `revision` in the git repository holding
    `folder` (deleted and renamed-away paths included: a file including them has changed too)."""
    if revision.startswith("-"):
        raise SelectionError(f"--changed-since: `{revision}` is not a revision")
    top = _git(folder, "rev-parse", "--show-toplevel")
    if top.returncode != 0:
        raise SelectionError(f"--changed-since: {os.path.abspath(folder)} is not inside a git repository")
    root = os.fsdecode(top.stdout.rstrip(b"\n"))
    known = _git(root, "rev-parse", "--verify", "--quiet", f"{revision}^{{commit}}")
    if known.returncode != 0:
        raise SelectionError(f"--changed-since: `{revision}` is not a revision of the repository at {root}")
    diff = _git(root, "diff", "--name-status", "-z", "-M", "--no-ext-diff", "--no-textconv", revision, "--")
    untracked = _git(root, "ls-files", "--others", "--exclude-standard", "-z")
    for done in (diff, untracked):
        if done.returncode != 0:
            message = done.stderr.decode("utf-8", "replace").strip() or f"exit status {done.returncode}"
            raise SelectionError(f"--changed-since: git failed: {message}")
    names: list[bytes] = []
    fields = diff.stdout.split(b"\0")
    index = 0
    while index < len(fields) and fields[index]:
        status = fields[index]
        count = 2 if status[:1] in (b"R", b"C") else 1  # renames and copies: old, then new
        names.extend(fields[index + 1 : index + 1 + count])
        index += 1 + count
    names.extend(name for name in untracked.stdout.split(b"\0") if name)
    return {os.path.realpath(os.path.join(root, os.fsdecode(name))) for name in names}


def touched_by(files: Sequence[tuple[str, Settings]], changed: set[str]) -> list[tuple[str, Settings]]:
    """The files that are changed, or include a changed file (directly or through others)."""
    kept = []
    for path, settings in files:
        real = os.path.realpath(path)
        if real in changed or _includes_changed(path, settings, changed):
            kept.append((path, settings))
    return kept


def _includes_changed(path: str, settings: Settings, changed: set[str]) -> bool:
    try:
        head = read_bytes(path)
    except (OSError, ValueError):
        return False  # linting it would report it; it is not changed, so it is not linted
    if b"include" not in head:  # no include statement: the common case costs one read
        return False
    loaded = Loader(settings.include_roots, None, settings.allow_outside_roots).loads(head, path)
    included = list(loaded.documents)[1:]
    return any(real in changed for real in included) or any(
        os.path.realpath(probe) in changed for probe in loaded.probes
    )


def parse_shard(text: str) -> tuple[int, int]:
    """`K/N` with 1 <= K <= N."""
    try:
        number, total = (int(part) for part in text.split("/"))
    except ValueError:
        raise ValueError(f"--shard takes K/N (the K-th of N shards, from 1), not `{text}`") from None
    if not 1 <= number <= total:
        raise ValueError(f"--shard {text}: K must be from 1 to N")
    return number, total


def shard(files: Sequence[T], paths: Sequence[str], root: Path, number: int, total: int) -> list[T]:
    """The `number`-th (from 1) of `total` shards of `files` (`paths`: their paths)."""

    import hashlib  # only --shard needs it (docs/lint.md#start-up-time)

    def rank(item: tuple[int, str]) -> tuple[str, str]:
        relative = os.path.relpath(os.path.abspath(item[1]), root).replace(os.sep, "/")
        return hashlib.sha256(relative.encode("utf-8", "surrogateescape")).hexdigest(), relative

    order = sorted(enumerate(paths), key=rank)
    start = len(order) * (number - 1) // total
    end = len(order) * number // total
    chosen = sorted(index for index, _ in order[start:end])
    return [files[index] for index in chosen]
