"""Text edits at spans: the mechanism lint fixes (and other rewrites) use.

An edit replaces [start, end) of a file's text. Edits are applied together, back to front; two
edits that overlap are refused (the first one wins and the other is left for the next pass, as
ruff does). After applying, the text is parsed again and its data model compared with what the
edit was meant to change, so that a fix can never silently alter anything else.

What a lint fix must keep beyond that (the curves as evaluated) is proven by `meaning.py`.
"""

from __future__ import annotations

import os
from collections.abc import Callable, Iterable, Sequence

from ..core.diagnostics import Diagnostic, Edit, ParseError
from ..core.source import Span
from ..data.loader import Loader
from ..data.model import Table, same_value
from ..data.places import shown_place

#: A key of the data model: a name or an array position.
Key = int | str


def apply_edits(text: str, edits: Iterable[Edit]) -> tuple[str, list[Edit]]:
    """Apply non-overlapping edits; returns (new text, the edits applied). Overlapping ones
    are skipped."""
    chosen: list[Edit] = []
    last_end = -1
    for edit in sorted(edits, key=lambda e: (e.start, e.end)):
        if edit.start < last_end:
            continue
        if not (0 <= edit.start <= edit.end <= len(text)):
            raise ValueError(f"edit {edit} is outside the text")
        chosen.append(edit)
        last_end = max(last_end, edit.end)
    pieces = []
    position = 0
    for edit in chosen:
        pieces.append(text[position : edit.start])
        pieces.append(edit.text)
        position = edit.end
    pieces.append(text[position:])
    return "".join(pieces), chosen


# ---- applying with a check -----------------------------------------------------------------

#: What `apply_and_verify` asks about a change: given the data before and after, the change
#: nobody meant, in words (None when the change is as meant).
Expectation = Callable[[Table, Table], "str | None"]


class EditError(ValueError):
    """Edits that would leave a file unparseable or change data they were not meant to;
    `diagnostics` holds the parse errors of the edited text, if that was the trouble."""

    def __init__(self, message: str, diagnostics: Iterable[Diagnostic] = ()):
        super().__init__(message)
        self.diagnostics = list(diagnostics)


def apply_and_verify(
    text: str, edits: Iterable[Edit], path: str | None = None, expect: Expectation | None = None
) -> str:
    """Apply edits to `text` (offsets into it, as the parser's spans give them: a BOM is not
    part of the text), parse the result, and check that its data model (the file's own
    entries; includes are compared as written, not followed) changed only as meant.

    `expect` says what was meant: None for an edit that must not change the data at all (a
    layout change), `only_at(...)` for changes at some key paths, or any callable
    `(before, after) -> str | None`. Returns the new text; raises EditError when the edits
    overlap, when the result does not parse, or when the data changed elsewhere.
    """
    edits = list(edits)
    new_text, applied = apply_edits(text, edits)
    if len(applied) != len(edits):
        skipped = next(e for e in edits if e not in applied)
        raise EditError(f"edits overlap (the one at offsets {skipped.start}-{skipped.end} collides with another)")
    before, before_includes = _own_data(text, path, "the text before the edits")
    after, after_includes = _own_data(new_text, path, "the edited text")
    if before_includes != after_includes:
        where = path or "the file"
        raise EditError(f"the edits change the includes of {where}: {before_includes} became {after_includes}")
    problem = (expect or _unchanged)(before, after)
    if problem:
        raise EditError(f"the edits change {problem} in {path or 'the file'}, which they were not meant to")
    return new_text


def only_at(*paths: Sequence[Key]) -> Expectation:
    """An expectation: the data may change at these key paths (and anything below them) and
    nowhere else. A path is a sequence of keys from the top of the file, e.g.
    `("lights", "beacon", "intensity", "pre_behaviour")`; a key renamed is two paths (the old
    key and the new one)."""
    allowed = {tuple(p) for p in paths}

    def check(before: Table, after: Table) -> str | None:
        return _difference(before, after, (), allowed)

    return check


def within_edits(edits: Sequence[Edit], path: str | None) -> Expectation:
    """An expectation: the data may change only where the edits touched the text (what a lint
    fix means: it edits the values it fixes and nothing else)."""
    top = os.path.realpath(path if path is not None else "<string>")

    def check(before: Table, after: Table) -> str | None:
        changed = changed_outside(before, after, list(edits), top)
        return f"`{changed}`" if changed is not None else None

    return check


def shifted_regions(edits: list[Edit]) -> list[tuple[int, int]]:
    """Where each edit's new text stands in the edited text (edits sorted, non-overlapping)."""
    regions = []
    delta = 0
    for edit in edits:
        start = edit.start + delta
        regions.append((start, start + len(edit.text)))
        delta += len(edit.text) - (edit.end - edit.start)
    return regions


def shifted_offset(offset: int, edits: list[Edit]) -> int:
    """Where an offset of the old text moves to in the edited text."""
    delta = 0
    for edit in edits:
        if edit.end <= offset and not (edit.start == edit.end == offset):
            delta += len(edit.text) - (edit.end - edit.start)
        elif edit.start <= offset < edit.end:
            return edit.start + delta
        else:
            break
    return offset + delta


def changed_outside(old: Table, new: Table, edits: list[Edit], top: str, where: str = "") -> str | None:
    """The dotted path of the first difference between two loads of a file that is not written
    inside a region the edits touched (before or after them), or None. `top` is the real path
    of the edited file: a value from another file (an include) never counts as edited."""
    edits = sorted(edits, key=lambda e: (e.start, e.end))
    old_regions = [(e.start, e.end) for e in edits]
    new_regions = shifted_regions(edits)
    if same_value(old, new):
        return None
    real: dict[str, str] = {}

    def touches(span: Span | None, regions: list[tuple[int, int]]) -> bool:
        if span is None:
            return False
        path = real.get(span.path)
        if path is None:
            path = real[span.path] = os.path.realpath(span.path)
        if path != top:
            return False
        return any(span.start <= b and a <= span.end for a, b in regions)

    stack = [(old, new, where)]
    while stack:
        a, b, prefix = stack.pop()
        keys = list(a.keys()) + [k for k in b if k not in a]
        for key in keys:
            dotted = f"{prefix}.{key}" if prefix else str(key)
            if key not in b:
                if not touches(a.entry_span(key), old_regions):
                    return dotted
            elif key not in a:
                if not touches(b.entry_span(key), new_regions):
                    return dotted
            else:
                x, y = a.get(key), b.get(key)
                if same_value(x, y):
                    continue
                if type(x) is Table and type(y) is Table:
                    stack.append((x, y, dotted))  # compared inside, key by key
                elif not (touches(a.value_span(key), old_regions) and touches(b.value_span(key), new_regions)):
                    return dotted
    return None


def _unchanged(before: Table, after: Table) -> str | None:
    return None if before == after else _difference(before, after, (), set())


def _difference(a: object, b: object, path: tuple[Key, ...], allowed: set[tuple[Key, ...]]) -> str | None:
    """The first path (shown dotted, in backticks) where a and b differ outside `allowed`."""
    if path in allowed:
        return None
    if type(a) is not Table or type(b) is not Table:
        return None if same_value(a, b) else shown_place(path)
    missing = object()
    for key in [*a.keys(), *(k for k in b if k not in a)]:
        inner = path + (key,)
        x, y = a.get(key, missing), b.get(key, missing)
        if x is missing or y is missing:
            if inner not in allowed:
                return shown_place(inner)
        else:
            found = _difference(x, y, inner, allowed)
            if found:
                return found
    return None


def _own_data(text: str, path: str | None, what: str) -> tuple[Table, list[str]]:
    """A file's own entries (its includes noted, not followed) and the paths it includes."""
    loaded = Loader(follow_includes=False).loads(text, path)
    if loaded.errors:
        error = ParseError(loaded.errors)
        raise EditError(f"{what} does not parse:\n{error.render()}", error.diagnostics)
    return loaded.table, loaded.includes
