"""Glob patterns for `include`, `exclude`, `per-file-ignores` and `.gitignore` files.

One dialect serves them all, gitignore's: `*` and `?` stop at `/`, `**` crosses folders,
`[abc]` / `[!abc]` are classes, `{a,b}` alternatives (as ruff's globset), `\\` escapes.
A pattern without a `/` (other than a trailing one) matches a name at any depth; one with a
`/` is anchored to the folder it is relative to (the configuration's folder).

Matching takes time linear in the path, whatever the pattern: a pattern with several stars
(`**/**/**/x`, `*a*a*a*b`), which a backtracking regular expression can take exponential or
high-polynomial time on, is matched by simulating its automaton (`_Automaton`: a set of
positions in the pattern advanced one character at a time, as Thompson's construction does).
Patterns with at most one star keep the regular expression (one C call per path).

Patterns over dotted curve paths (`[curves."parts.*.rotation"]`, `--untimed`) are this dialect
with `.` where paths have `/` (`CurveGlob`): `*`, `?`, `[abc]` and `{a,b}` within one part,
`**` as a whole part for any number of parts, a quoted part (`fx."muzzle flash".*`) literal.
docs/schema.md#patterns says it for users.
"""

from __future__ import annotations

import functools
import json
import re
from collections.abc import Iterable
from typing import Any

from ..core.records import FrozenRecord
from ..core.records import set_field as _set
from ..facts.paths import parse_path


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


def glob_problem(pattern: str) -> str | None:
    """Why a glob written in a setting cannot be used, or None. (In .gitignore files an
    unclosed `[` or `{` is text, as git reads it; in settings it is a mistake to report.)"""
    if "\0" in pattern:
        return "it holds a NUL byte"
    if not pattern.strip():
        return "it is empty"
    depth = 0
    i = 0
    while i < len(pattern):
        c = pattern[i]
        if c == "\\":
            i += 2
            continue
        if c == "[":
            end = _class_end(pattern, i)
            if end < 0:
                return f"`[` at {i + 1} is never closed"
            i = end + 1
            continue
        if c == "{":
            depth += 1
            if depth > 1:
                return f"`{{` at {i + 1} is inside another `{{...}}` (alternatives do not nest)"
        elif c == "}" and depth:
            depth -= 1
        i += 1
    if depth:
        return "a `{` is never closed"
    return None


def _star_count(pattern: str) -> int:
    return len(re.findall(r"\*+", pattern))


# ---- the automaton ------------------------------------------------------------------------
# A pattern is a list of steps; a state is an index into it (len(steps): matched).
_ANY_RUN = "*"  # any run of characters but `/`
_SEGMENTS = "**/"  # any run of whole folders: empty, or anything ending with `/`
_REST = "**"  # anything at all (a trailing `**`)


def _expand_braces(pattern: str, limit: int = 256) -> list[str]:
    """`a{b,c}d` -> [abd, acd] (alternatives do not nest: see glob_problem)."""
    start = _unescaped(pattern, "{")
    if start < 0:
        return [pattern]
    end = _unescaped(pattern, "}", start)
    if end < 0:
        return [pattern]
    options = _split_commas(pattern[start + 1 : end])
    out: list[str] = []
    for option in options:
        for tail in _expand_braces(pattern[end + 1 :], limit):
            out.append(pattern[:start] + option + tail)
            if len(out) > limit:
                raise ValueError(f"more than {limit} alternatives")
    return out


def _unescaped(text: str, char: str, start: int = 0) -> int:
    i = start
    while i < len(text):
        if text[i] == "\\":
            i += 2
            continue
        if text[i] == "[":
            end = _class_end(text, i)
            if end > 0:
                i = end + 1
                continue
        if text[i] == char:
            return i
        i += 1
    return -1


def _split_commas(body: str) -> list[str]:
    parts, current, i = [], [], 0
    while i < len(body):
        if body[i] == "\\" and i + 1 < len(body):
            current.append(body[i : i + 2])
            i += 2
            continue
        if body[i] == ",":
            parts.append("".join(current))
            current = []
        else:
            current.append(body[i])
        i += 1
    parts.append("".join(current))
    return parts


class _Automaton:
    """A brace-free glob as steps: ("char", c), ("one",), ("class", regex), or a star kind."""

    __slots__ = ("steps", "separator")

    def __init__(self, pattern: str, separator: object = "/", folders: bool = True):
        """`separator`: what ends a name in the subjects (`/` in paths; a curve path's parts are
        separated by an object no key can be). `folders=False` reads `pattern` as one name:
        `/` is a plain character and `**` is `*` (curve_glob builds its `**` parts itself)."""
        self.separator = separator
        steps: list[tuple[Any, ...]] = []
        i, n = 0, len(pattern)
        while i < n:
            c = pattern[i]
            if not folders and c == "/":
                steps.append(("char", c))
                i += 1
            elif folders and pattern.startswith("**/", i) and (i == 0 or pattern[i - 1] == "/"):
                if not (steps and steps[-1][0] == _SEGMENTS):  # `**/**/` is `**/`
                    steps.append((_SEGMENTS,))
                i += 3
            elif folders and pattern.startswith("**", i) and (i == 0 or pattern[i - 1] == "/") and i + 2 == n:
                steps.append((_REST,))
                i += 2
            elif c == "*":
                while i + 1 < n and pattern[i + 1] == "*":
                    i += 1
                if not (steps and steps[-1][0] == _ANY_RUN):
                    steps.append((_ANY_RUN,))
                i += 1
            elif c == "?":
                steps.append(("one",))
                i += 1
            elif c == "[" and _class_end(pattern, i) > 0:
                end = _class_end(pattern, i)
                steps.append(("class", re.compile(glob_to_regex(pattern[i : end + 1]))))
                i = end + 1
            elif c == "\\" and i + 1 < n:
                steps.append(("char", pattern[i + 1]))
                i += 2
            else:
                steps.append(("char", c))
                i += 1
        self.steps = steps

    def _close(self, states: set[int]) -> set[int]:
        """Add the states reachable without reading (every star may match nothing). A state
        -(i + 1) is "inside the folders of `**/` step i": it reaches i + 1 only through a `/`."""
        stack = list(states)
        while stack:
            state = stack.pop()
            starred = 0 <= state < len(self.steps) and self.steps[state][0] in (_ANY_RUN, _SEGMENTS, _REST)
            if starred and state + 1 not in states:
                states.add(state + 1)
                stack.append(state + 1)
        return states

    def matches(self, text: Iterable[object]) -> bool:
        """Does the pattern match `text`: a string, or any sequence of characters and
        separators (a curve path's parts joined by its separator object)?"""
        steps = self.steps
        end = len(steps)
        separator = self.separator
        states = self._close({0})
        for c in text:
            following: set[int] = set()
            for state in states:
                if state == end:
                    continue
                if state < 0:  # inside `**/`: any character; a separator may end the folders
                    following.add(state)
                    if c == separator:
                        following.add(-state)
                    continue
                kind = steps[state][0]
                if kind == "char":
                    if steps[state][1] == c:
                        following.add(state + 1)
                elif kind == "one":
                    if c != separator:
                        following.add(state + 1)
                elif kind == "class":
                    # as the regular expression reads it; a separator object is no character
                    if c.__class__ is str and steps[state][1].fullmatch(c):
                        following.add(state + 1)
                elif kind == _ANY_RUN:
                    if c != separator:
                        following.add(state)
                elif kind == _SEGMENTS:
                    following.add(-(state + 1))
                    if c == separator:
                        following.add(state + 1)
                else:  # _REST
                    following.add(state)
            if not following:
                return False
            states = self._close(following)
        return end in states


class _LinearPattern:
    """The `match(text)` of a compiled regex, for a pattern matched by automata instead."""

    __slots__ = ("automata", "pattern")

    def __init__(self, text: str):
        self.pattern = text
        try:
            self.automata = [_Automaton(p) for p in _expand_braces(text)]
        except ValueError:
            self.automata = [_Automaton(text)]

    def match(self, subject: str) -> bool | None:
        return True if any(a.matches(subject) for a in self.automata) else None


class Glob(FrozenRecord):
    """One compiled pattern: matched against a name, or against a path relative to its base."""

    __slots__ = ("pattern", "regex", "anchored", "directory_only")
    pattern: str
    #: a compiled regular expression, or a _LinearPattern (several stars)
    regex: re.Pattern[str] | _LinearPattern
    anchored: bool
    directory_only: bool

    def __init__(
        self,
        pattern: str,
        regex: re.Pattern[str] | _LinearPattern,
        anchored: bool,
        directory_only: bool,
    ) -> None:
        _set(self, "pattern", pattern)
        _set(self, "regex", regex)
        _set(self, "anchored", anchored)
        _set(self, "directory_only", directory_only)

    @classmethod
    def compile(cls, pattern: str) -> Glob:
        text = pattern.strip()
        directory_only = text.endswith("/") and not text.endswith("\\/")
        text = text.rstrip("/") if directory_only else text
        while text.startswith("./"):
            text = text[2:]
        anchored = "/" in text
        text = text.lstrip("/")
        matcher: re.Pattern[str] | _LinearPattern = (
            _LinearPattern(text) if _star_count(text) > 1 else re.compile(f"(?s:{glob_to_regex(text)})\\Z")
        )
        return cls(pattern, matcher, anchored, directory_only)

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

    __slots__ = ("globs", "_combined", "_linear")

    def __init__(self, patterns: Iterable[str]) -> None:
        self.globs = tuple(Glob.compile(p) for p in patterns)
        groups: dict[tuple[bool, bool], list[str]] = {}
        for glob in self.globs:
            if isinstance(glob.regex, re.Pattern):
                groups.setdefault((glob.anchored, glob.directory_only), []).append(glob.regex.pattern)
        self._combined = {key: re.compile("|".join(f"(?:{p})" for p in parts)) for key, parts in groups.items()}
        self._linear = tuple(g for g in self.globs if not isinstance(g.regex, re.Pattern))

    def __bool__(self) -> bool:
        return bool(self.globs)

    def matches_entry(self, relative: str | None, name: str, is_dir: bool) -> bool:
        for (anchored, directory_only), regex in self._combined.items():
            if directory_only and not is_dir:
                continue
            subject = relative if anchored else name
            if subject is not None and regex.match(subject) is not None:
                return True
        return any(glob.matches(relative, name, is_dir) for glob in self._linear)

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


# ---- curve paths ----------------------------------------------------------------------------
class _Separator:
    """What stands between two parts of a curve path for the automaton: no key's character."""

    __slots__ = ()

    def __repr__(self) -> str:
        return "<part separator>"


_PART = _Separator()


def _split_parts(pattern: str) -> list[tuple[str, bool]]:
    """The parts of a dotted pattern as (text, quoted); raises ValueError naming the problem.
    A `.` inside a quoted part, a class `[...]` or after `\\` does not split."""
    parts: list[tuple[str, bool]] = []
    i, n = 0, len(pattern)
    while True:
        if pattern.startswith('"', i):
            try:
                key, i = json.JSONDecoder().raw_decode(pattern, i)
            except ValueError:
                raise ValueError(f"the quoted part at character {i + 1} is never closed") from None
            parts.append((key, True))
        else:
            start = i
            while i < n and pattern[i] != ".":
                if pattern[i] == "\\":
                    i += 2
                elif pattern[i] == "[" and _class_end(pattern, i) > 0:
                    i = _class_end(pattern, i) + 1
                elif pattern[i] == '"':
                    raise ValueError(f'a `"` at character {i + 1} inside a part: quote the whole part')
                else:
                    i += 1
            text = pattern[start:i]
            if not text:
                raise ValueError(f"an empty part at character {start + 1} (two dots, or a dot at an end)")
            parts.append((text, False))
        if i >= n:
            return parts
        if pattern[i] != ".":
            raise ValueError(f"expected `.` after the quoted part, at character {i + 1}")
        i += 1
        if i == n:
            raise ValueError("the pattern ends with `.`")


def curve_glob_problem(pattern: str) -> str | None:
    """Why a pattern over curve paths cannot be used, or None."""
    if "\0" in pattern:
        return "it holds a NUL byte"
    if not pattern.strip():
        return "it is empty"
    try:
        parts = _split_parts(pattern)
    except ValueError as error:
        return str(error)
    alternatives = 1
    for text, quoted in parts:
        problem = None if quoted else glob_problem(text)
        if problem is not None:
            return f"in the part `{text}`: {problem}"
        if not quoted:
            try:
                alternatives *= len(_expand_braces(text))
            except ValueError as error:
                return f"in the part `{text}`: {error}"
    if alternatives > 256:
        return f"its `{{a,b}}` alternatives make {alternatives} patterns (at most 256)"
    return None


class CurveGlob:
    """A pattern over dotted curve paths (docs/schema.md#patterns): `*` any one part (or any
    run of characters within one), `**` any number of parts, `?`, `[abc]`, `{a,b}` within a
    part, a quoted part literal. Matched by the same automaton as the path globs, over the
    path's parts with a separator no key can hold (a key may hold a `.` or a `/`)."""

    __slots__ = ("pattern", "_automata", "_memo", "last_name")

    def __init__(self, pattern: str) -> None:
        problem = curve_glob_problem(pattern)
        if problem is not None:
            raise ValueError(f"invalid curve pattern {pattern!r}: {problem}")
        self.pattern = pattern
        alternatives: list[list[tuple[Any, ...]]] = [[]]
        parts = _split_parts(pattern)
        final, final_quoted = parts[-1]
        #: the last part when it is one name, not a wildcard (what an editor can offer to type)
        self.last_name: str | None = final if final_quoted or not re.search(r"[*?\[\]{}\\]", final) else None
        for index, (text, quoted) in enumerate(parts):
            if not quoted and text == "**":
                last = index == len(parts) - 1
                # `**.` is any run of whole parts (consuming the separator after it); a last
                # `**` anything after the separator before it, as gitignore's `a/**`
                for steps in alternatives:
                    if last:
                        steps.append((_REST,))
                    elif not (steps and steps[-1][0] == _SEGMENTS):
                        steps.append((_SEGMENTS,))
                continue
            if quoted:
                options = [[("char", c) for c in text]]
            else:
                options = [_Automaton(p, _PART, folders=False).steps for p in _expand_braces(text)]
            alternatives = [[*steps, *option, ("char", _PART)] for steps in alternatives for option in options]
        automata = []
        for steps in alternatives:
            if steps and steps[-1] == ("char", _PART):
                steps = steps[:-1]  # no separator after the last part
            automaton = _Automaton("", _PART)
            automaton.steps = steps
            automata.append(automaton)
        self._automata = tuple(automata)
        self._memo: dict[str, bool] = {}

    def __repr__(self) -> str:
        return f"CurveGlob({self.pattern!r})"

    def matches(self, path: str) -> bool:
        """Does the pattern match the dotted curve path (as facts.paths.format_path writes it)?"""
        found = self._memo.get(path)
        if found is None:
            found = self.matches_keys(parse_path(path))
            if len(self._memo) < 65536:  # the same paths recur file after file
                self._memo[path] = found
        return found

    def matches_keys(self, keys: Iterable[int | str]) -> bool:
        subject: list[object] = []
        for index, key in enumerate(keys):
            if index:
                subject.append(_PART)
            subject.extend(str(key))
        return any(automaton.matches(subject) for automaton in self._automata)


@functools.lru_cache(maxsize=1024)
def curve_glob(pattern: str) -> CurveGlob:
    """The compiled pattern (compiled once per run). Raises ValueError for an invalid one."""
    return CurveGlob(pattern)
