"""Which files to lint: the paths given, folders searched with `include` / `exclude`, and
`.gitignore` respected.

- A folder is searched for files whose name (or path relative to the configuration's folder)
  matches `include`, skipping entries that match `exclude` (an excluded folder is not entered).
- A file given by name is linted whatever its name, even when excluded, unless
  `--force-exclude` (which the pre-commit hooks pass) applies the excludes to it too.
- `.gitignore`: inside a git work tree (a `.git` found upward), the `.gitignore` files from
  the top of the work tree down, and `.git/info/exclude`, are honoured while searching folders
  (not for files given by name), as ruff does. We read them ourselves instead of asking git:
  no process to start, and the same answer outside a repository's index. Not read: the
  global `core.excludesFile`.
- Symbolic links to files are followed; links to folders are not (no loops).
- Version-control folders and our cache (`.git`, `.hg`, `.svn`, `.targetcurves_cache`) are
  never searched, even when `exclude` replaces the default list.
"""

from __future__ import annotations

import errno
import os

from ..core.reading import NOT_REGULAR, cannot_read, read_bytes
from ..core.records import Record
from ..core.source import decode_replacing
from .globs import Glob
from .project import ConfigResolver, ProjectSettings

NEVER_SEARCHED = frozenset({".git", ".hg", ".svn", ".targetcurves_cache"})


class Discovered(Record):
    __slots__ = ("files", "problems")
    #: (path as shown, its settings), in a stable order, each file once
    files: list[tuple[str, ProjectSettings]]
    #: (path, message) of paths that could not be read
    problems: list[tuple[str, str]]

    def __init__(
        self,
        files: list[tuple[str, ProjectSettings]] | None = None,
        problems: list[tuple[str, str]] | None = None,
    ) -> None:
        self.files = [] if files is None else files
        self.problems = [] if problems is None else problems


def read_ignore_file(path: str) -> list[tuple[Glob, bool]]:
    """The patterns of a .gitignore-style file as (glob, negated), in order."""
    try:  # by the one reader: a FIFO or /dev/zero planted as .gitignore is not read
        lines = decode_replacing(read_bytes(path)).splitlines()
    except OSError:
        return []
    rules = []
    for line in lines:
        if not line or line.startswith("#"):
            continue
        stripped = line.rstrip(" ")
        if stripped.endswith("\\") and len(stripped) < len(line):
            stripped += " "  # `\ ` keeps one trailing space
        if not stripped.strip():
            continue
        negated = stripped.startswith("!")
        if negated or stripped.startswith("\\!") or stripped.startswith("\\#"):
            stripped = stripped[1:]
        rules.append((Glob.compile(stripped), negated))
    return rules


class GitIgnore:
    """The ignore rules in force in one folder: a stack of (folder, rules), deepest last."""

    def __init__(self, frames: list[tuple[str, list]]):
        self.frames = frames

    @classmethod
    def for_folder(cls, folder: str) -> GitIgnore | None:
        """The rules in force at `folder` (an absolute path), or None outside a work tree."""
        top = _work_tree(folder)
        if top is None:
            return None
        frames = []
        exclude = read_ignore_file(os.path.join(top, ".git", "info", "exclude"))
        if exclude:
            frames.append((top, exclude))
        chain = [folder]
        while chain[-1] != top:
            chain.append(os.path.dirname(chain[-1]))
        for directory in reversed(chain):
            rules = read_ignore_file(os.path.join(directory, ".gitignore"))
            if rules:
                frames.append((directory, rules))
        return cls(frames)

    def entering(self, folder: str) -> GitIgnore:
        rules = read_ignore_file(os.path.join(folder, ".gitignore"))
        return GitIgnore(self.frames + [(folder, rules)]) if rules else self

    def ignored(self, path: str, name: str, is_dir: bool) -> bool:
        for base, rules in reversed(self.frames):
            relative = path[len(base) + 1 :] if path.startswith(base + os.sep) else None
            if relative is None:
                continue
            relative = relative.replace(os.sep, "/")
            for glob, negated in reversed(rules):
                if glob.matches(relative, name, is_dir):
                    return not negated
        return False


def _work_tree(folder: str) -> str | None:
    current = folder
    while True:
        if os.path.exists(os.path.join(current, ".git")):
            return current
        parent = os.path.dirname(current)
        if parent == current:
            return None
        current = parent


def _relative(path: str, settings: ProjectSettings) -> str | None:
    base = str(settings.base)
    if path.startswith(base + os.sep):
        return path[len(base) + 1 :].replace(os.sep, "/")
    return None


def is_excluded(path: str, settings: ProjectSettings) -> bool:
    """Is a path, or a folder above it, excluded by the settings (for `--force-exclude`)?"""
    parts, inside = settings.relative_parts(path)
    return settings.globs("exclude").matches_path(parts, inside, os.path.isdir(path))


def discover(
    paths, resolver: ConfigResolver, *, force_exclude: bool | None = None, respect_gitignore: bool | None = None
) -> Discovered:
    """The files to lint for the paths given (files and folders)."""
    found = Discovered()
    seen: set[str] = set()
    cwd = str(resolver.cwd)

    def shown(absolute: str, given: str) -> str:
        if absolute == cwd:
            return "."
        if absolute.startswith(cwd + os.sep):
            return absolute[len(cwd) + 1 :]
        return absolute if os.path.isabs(given) else os.path.normpath(given)

    def add(absolute: str, display: str, settings: ProjectSettings) -> None:
        if absolute not in seen:
            seen.add(absolute)
            found.files.append((display, settings))

    for given in paths:
        absolute = os.path.abspath(given)
        display = shown(absolute, str(given))
        if not os.path.exists(absolute):
            found.problems.append((display, cannot_read(FileNotFoundError(errno.ENOENT, "no such file"))))
            continue
        settings = resolver.for_file(absolute) if not os.path.isdir(absolute) else resolver.for_folder(absolute)
        forced = settings.force_exclude if force_exclude is None else force_exclude
        if forced and is_excluded(absolute, settings):
            continue
        if not os.path.isdir(absolute):
            if not os.path.isfile(absolute):
                found.problems.append((display, cannot_read(OSError(errno.EINVAL, NOT_REGULAR))))
            else:
                add(absolute, display, settings)
            continue
        gitignore = None
        respect = settings.respect_gitignore if respect_gitignore is None else respect_gitignore
        if respect:
            gitignore = GitIgnore.for_folder(absolute)
        _walk(absolute, display, resolver, gitignore, respect_gitignore, found, add)
    return found


def _walk(top: str, top_display: str, resolver, gitignore, respect, found: Discovered, add) -> None:
    # An explicit stack, not recursion: asset trees can be deep.
    stack = [(top, top_display, gitignore)]
    while stack:
        folder, display, ignore = stack.pop()
        settings = resolver.for_folder(folder)
        use_gitignore = settings.respect_gitignore if respect is None else respect
        if ignore is not None and use_gitignore and folder != top:
            ignore = ignore.entering(folder)
        try:
            with os.scandir(folder) as listing:
                entries = sorted(listing, key=lambda e: e.name)
        except OSError as error:
            found.problems.append((display, cannot_read(error, "the folder")))
            continue
        excludes = settings.globs("exclude")
        includes = settings.globs("include")
        folders = []
        for entry in entries:
            name = entry.name
            path = entry.path
            try:
                is_dir = entry.is_dir(follow_symlinks=False)
            except OSError:
                is_dir = False
            if is_dir and name in NEVER_SEARCHED:
                continue
            relative = _relative(path, settings)
            if excludes.matches_entry(relative, name, is_dir):
                continue
            if ignore is not None and use_gitignore and ignore.ignored(path, name, is_dir):
                continue
            child = name if display == "." else os.path.join(display, name)
            if is_dir:
                folders.append((path, child, ignore))
            elif includes.matches_entry(relative, name, False):
                try:
                    if not entry.is_file():
                        continue  # a FIFO, a socket, a dangling link
                except OSError:
                    pass
                add(path, child, settings)
        stack.extend(reversed(folders))
