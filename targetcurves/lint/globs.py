"""Glob patterns for `include`, `exclude`, `per-file-ignores` and `.gitignore` files.

One dialect serves them all, gitignore's: `*` and `?` stop at `/`, `**` crosses folders,
`[abc]` / `[!abc]` are classes, `{a,b}` alternatives (as ruff's globset), `\\` escapes.
A pattern without a `/` (other than a trailing one) matches a name at any depth; one with a
`/` is anchored to the folder it is relative to (the configuration's folder).
"""

from __future__ import annotations

import re
from dataclasses import dataclass


def glob_to_regex(pattern: str) -> str:
    """The regular expression (no anchors) for a glob matched against a `/`-joined path."""
    out: list[str] = []
    i, n = 0, len(pattern)
    depth = 0  # inside `{...}`
    while i < n:
        c = pattern[i]
        if pattern.startswith("**/", i) and (i == 0 or pattern[i - 1] == "/"):
            out.append("(?:.*/)?")
            i += 3
        elif pattern.startswith("**", i) and (i == 0 or pattern[i - 1] == "/") and i + 2 == n:
            out.append(".*")
            i += 2
        elif c == "*":
            while i + 1 < n and pattern[i + 1] == "*":  # `a**b` is two stars, as in git
                i += 1
            out.append("[^/]*")
            i += 1
        elif c == "?":
            out.append("[^/]")
            i += 1
        elif c == "[":
            end = _class_end(pattern, i)
            if end < 0:
                out.append(re.escape(c))
                i += 1
            else:
                body = pattern[i + 1 : end]
                negate = body[:1] in ("!", "^")
                if negate:
                    body = body[1:]
                body = re.sub(r"([\\\[&~|])", r"\\\1", body)  # literal inside a class
                out.append(f"[{'^' if negate else ''}{body}]")
                i = end + 1
        elif c == "{":
            depth += 1
            out.append("(?:")
            i += 1
        elif c == "}" and depth:
            depth -= 1
            out.append(")")
            i += 1
        elif c == "," and depth:
            out.append("|")
            i += 1
        elif c == "\\" and i + 1 < n:
            out.append(re.escape(pattern[i + 1]))
            i += 2
        else:
            out.append(re.escape(c))
            i += 1
    if depth:  # an unclosed `{` is text, like an unclosed `[`
        return re.escape(pattern)
    return "".join(out)


def _class_end(pattern: str, start: int) -> int:
    i = start + 1
    if i < len(pattern) and pattern[i] in "!^":
        i += 1
    if i < len(pattern) and pattern[i] == "]":
        i += 1
    while i < len(pattern):
        if pattern[i] == "]":
            return i
        i += 1
    return -1


@dataclass(frozen=True, slots=True)
class Glob:
    """One compiled pattern: matched against a name, or against a path relative to its base."""

    pattern: str
    regex: re.Pattern
    anchored: bool
    directory_only: bool

    @classmethod
    def compile(cls, pattern: str) -> Glob:
        text = pattern.strip()
        directory_only = text.endswith("/") and not text.endswith("\\/")
        text = text.rstrip("/") if directory_only else text
        while text.startswith("./"):
            text = text[2:]
        anchored = "/" in text
        text = text.lstrip("/")
        return cls(pattern, re.compile(f"(?s:{glob_to_regex(text)})\\Z"), anchored, directory_only)

    def matches(self, relative: str | None, name: str, is_dir: bool = False) -> bool:
        """Does the pattern match this entry? `relative` is its `/`-joined path from the base
        (None when the entry is outside the base: then only name patterns can match)."""
        if self.directory_only and not is_dir:
            return False
        if self.anchored:
            return relative is not None and self.regex.match(relative) is not None
        return self.regex.match(name) is not None


class GlobSet:
    """Several patterns; a path matches when any pattern matches it or one of its folders.

    The patterns are joined into one regular expression per kind (name or anchored, any entry
    or folders only): a folder search asks this once per entry, thousands of times."""

    __slots__ = ("globs", "_combined")

    def __init__(self, patterns):
        self.globs = tuple(Glob.compile(p) for p in patterns)
        groups: dict[tuple[bool, bool], list[str]] = {}
        for glob in self.globs:
            groups.setdefault((glob.anchored, glob.directory_only), []).append(glob.regex.pattern)
        self._combined = {key: re.compile("|".join(f"(?:{p})" for p in parts)) for key, parts in groups.items()}

    def __bool__(self) -> bool:
        return bool(self.globs)

    def matches_entry(self, relative: str | None, name: str, is_dir: bool) -> bool:
        for (anchored, directory_only), regex in self._combined.items():
            if directory_only and not is_dir:
                continue
            subject = relative if anchored else name
            if subject is not None and regex.match(subject) is not None:
                return True
        return False

    def matches_path(self, parts: list[str], inside: bool, is_dir: bool = False) -> bool:
        """The entry or any folder above it matches. `parts`: the names from the base down to
        the entry when it is `inside` the base; else all the names of its path (then only
        name patterns can match)."""
        for index, name in enumerate(parts):
            folder = is_dir or index < len(parts) - 1
            relative = "/".join(parts[: index + 1]) if inside else None
            if self.matches_entry(relative, name, folder):
                return True
        return False
