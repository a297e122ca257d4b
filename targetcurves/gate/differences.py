"""Where two data models differ: the one walk the rewrite gate makes (`gate.verify`), at every
level that compares data (a rewrite's data, what a file means outside its curves).

A difference may be allowed (`Allowed`): a whole subtree at a key path (`at_paths`: what a fix
meant to change), or a value written inside the text a rewrite edited (`inside_edits`: a lint
fix changes only what it edits). Pure Python.
"""

from __future__ import annotations

import os
from collections.abc import Iterable, Sequence

from ..core.diagnostics import Edit
from ..core.source import Span
from ..data.model import Table, same_value
from ..data.places import shown_place
from ..facts.paths import is_curve_table
from ..rewrite.edits import shifted_regions

#: A key of the data model: a name or an array position; a key path from the top of a file.
Key = int | str
Keys = tuple[Key, ...]

_MISSING = object()


class Allowed:
    """Where two data models may differ. The base allows nothing."""

    def subtree(self, keys: Keys) -> bool:
        """Whether everything at and below `keys` may change."""
        return False

    def value(self, before: Table, after: Table, key: Key) -> bool:
        """Whether the entry `key` of these two tables (one side may lack it) may differ."""
        return False


class _AtPaths(Allowed):
    def __init__(self, paths: Iterable[Sequence[Key]]) -> None:
        self.paths = {tuple(p) for p in paths}

    def subtree(self, keys: Keys) -> bool:
        return keys in self.paths


def at_paths(*paths: Sequence[Key]) -> Allowed:
    """The data may change at these key paths (and anything below them) and nowhere else, e.g.
    `("lights", "beacon", "intensity", "pre_behaviour")`; a key renamed is two paths."""
    return _AtPaths(paths)


class _InsideEdits(Allowed):
    def __init__(self, edits: Sequence[Edit], top: str) -> None:
        ordered = sorted(edits, key=lambda e: (e.start, e.end))
        self.old = [(e.start, e.end) for e in ordered]
        self.new = shifted_regions(ordered)
        self.top = top
        self._real: dict[str, str] = {}

    def _touches(self, span: Span | None, regions: list[tuple[int, int]]) -> bool:
        if span is None:
            return False
        real = self._real.get(span.path)
        if real is None:
            real = self._real[span.path] = os.path.realpath(span.path)
        if real != self.top:
            return False  # a value from another file (an include) is never edited
        return any(span.start <= b and a <= span.end for a, b in regions)

    def value(self, before: Table, after: Table, key: Key) -> bool:
        if key not in after:
            return self._touches(before.entry_span(key), self.old)
        if key not in before:
            return self._touches(after.entry_span(key), self.new)
        return self._touches(before.value_span(key), self.old) and self._touches(after.value_span(key), self.new)


def inside_edits(edits: Sequence[Edit], path: str | None) -> Allowed:
    """The data may change only where the edits touched the text of the file at `path`, before
    or after them (what a lint fix means: it edits the values it fixes and nothing else)."""
    return _InsideEdits(edits, os.path.realpath(path if path is not None else "<string>"))


def first_difference(
    before: Table, after: Table, allowed: Allowed | None = None, *, curves_apart: bool = False
) -> Keys | None:
    """The key path of the first difference between two data models that `allowed` does not
    allow ((): the top), or None. `curves_apart`: curve tables are not compared (what they mean
    is `gate.meaning`'s to say), only whether a table is a curve on both sides."""
    if same_value(before, after):
        return None
    allow = allowed or Allowed()
    if allow.subtree(()):  # the top allowed (a file that is itself one curve, edited): all may change
        return None
    stack: list[tuple[Table, Table, Keys]] = [(before, after, ())]
    while stack:
        x, y, keys = stack.pop()
        if curves_apart and (is_curve_table(x) or is_curve_table(y)):
            if is_curve_table(x) != is_curve_table(y):
                return keys
            continue
        for key in [*x.keys(), *(k for k in y if k not in x)]:
            inner = keys + (key,)
            if allow.subtree(inner):
                continue
            u, v = x.get(key, _MISSING), y.get(key, _MISSING)
            if u is not _MISSING and v is not _MISSING and same_value(u, v):
                continue
            if type(u) is Table and type(v) is Table:
                stack.append((u, v, inner))  # compared inside, key by key
            elif not allow.value(x, y, key):
                return inner
    return None


#: A key path in a message: `` `curve.input.2` ``, or "the top of the file" (the one spelling).
shown = shown_place


__all__ = ["Allowed", "Key", "Keys", "at_paths", "first_difference", "inside_edits", "shown"]
