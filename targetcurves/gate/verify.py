"""The rewrite gate: `verify(before, after, level)`, which every writer of a user's file calls
before it writes (as black's `assert_equivalent` and `assert_stable`): `format`, `lint --fix`,
`--add-noqa`, the language server's formatting and fixes, the Blender export and
`convert --to targetware`. Three levels, each keeping more than the one before it forgets:

- `layout`: the same entries, keys, values (numerals as written), includes and comments, in
  order; only the layout may change (the formatter; with `again`, its result is stable).
- `data`: the same data model (the file's own entries, includes as written and not followed),
  but where the rewrite was meant to change it (`allowed`: `inside_edits`, `at_paths`).
- `meaning`: the file means the same: the data outside the curves as at `data`, and every curve
  evaluates to the same numbers (`gate.meaning`), however its table is written. Here the
  includes are followed, as evaluation reads the file.

A rewrite that fails is refused with `RewriteRefused`, whose message says what it would
change; nothing is written then (docs/lint.md#the-rewrite-gate).
"""

from __future__ import annotations

from collections.abc import Callable, Iterable
from typing import Literal

from ..core.diagnostics import Diagnostic, Edit, ParseError
from ..core.gcpause import gc_paused
from ..data.loader import Loader
from ..data.model import Table
from ..rewrite.edits import apply_edits
from ..rewrite.format import comment_text, fingerprint
from ..text.codes import SyntaxErrorCode
from ..text.parser import parse
from ..text.syntax import Document
from .differences import Allowed, at_paths, first_difference, inside_edits, shown

Level = Literal["layout", "data", "meaning"]
LEVELS: tuple[Level, ...] = ("layout", "data", "meaning")


class RewriteRefused(ValueError):
    """A rewrite the gate refuses. `reason`: what it would change, in words ("`curve.input.2`",
    "the syntax"); `diagnostics`: the parse errors of the rewritten text, when that was it."""

    def __init__(self, reason: str, diagnostics: Iterable[Diagnostic] = ()):
        super().__init__(f"the rewrite would change {reason}")
        self.reason = reason
        self.diagnostics = list(diagnostics)


def verify(
    before: str | bytes | Table | Document,
    after: str | Table,
    level: Level,
    *,
    path: str | None = None,
    allowed: Allowed | None = None,
    again: Callable[[str], str] | None = None,
) -> None:
    """Refuse (`RewriteRefused`) a rewrite of the file at `path` from `before` to `after` that
    does not keep what `level` promises. Texts are parsed here (a Table, for a writer that
    starts from a data model: the `data` it must hold; a parsed Document, at the `layout`
    level). `again`: the rewrite itself, whose
    result must be its own fixed point (black's `assert_stable`)."""
    reason = difference(before, after, level, path=path, allowed=allowed)
    if reason is None and again is not None and isinstance(after, str) and again(after) != after:
        reason = "its own result when run again (the rewrite is not stable)"
    if reason is not None:
        raise RewriteRefused(reason, getattr(reason, "diagnostics", ()))


class _Unparsed(str):
    """A reason that is a parse failure, carrying its diagnostics."""

    diagnostics: list[Diagnostic]


def difference(
    before: str | bytes | Table | Document,
    after: str | Table,
    level: Level,
    *,
    path: str | None = None,
    allowed: Allowed | None = None,
) -> str | None:
    """What the rewrite would change that `level` keeps, in words, or None (see `verify`)."""
    if level not in LEVELS:
        raise ValueError(f"no level {level!r}: one of {', '.join(LEVELS)}")
    if level == "layout":
        if isinstance(before, Table) or isinstance(after, Table):
            raise TypeError("the layout level compares texts")
        old, new = _parsed(before, path, "the text before"), _parsed(after, path, "the syntax")
        if isinstance(old, str) or isinstance(new, str):
            return old if isinstance(old, str) else new  # type: ignore[return-value]
        return layout_difference(old, new)
    if isinstance(before, Document):
        raise TypeError("the data levels compare texts or data models")
    follow = level == "meaning"
    old_data, new_data = _data(before, path, follow, "the text before"), _data(after, path, follow, "the syntax")
    if isinstance(old_data, str):
        return old_data
    if isinstance(new_data, str):
        return new_data
    (old_table, old_includes), (new_table, new_includes) = old_data, new_data
    if old_includes is not None and new_includes is not None and old_includes != new_includes:
        return f"the includes ({old_includes} would become {new_includes})"
    # at the meaning level a curve's table may change where it evaluates the same (meaning_changed)
    changed = first_difference(old_table, new_table, allowed, curves_apart=follow)
    if changed is not None:
        return shown(changed)
    if level == "meaning":
        from .meaning import meaning_changed  # the rules and the evaluator: only for this level

        return meaning_changed(old_table, new_table)
    return None


def layout_difference(before: Document, after: Document) -> str | None:
    """What differs between two parses of one file beyond layout, in words; None when they
    hold the same entries, keys, values (numerals by their text) and comments, in order. The
    canonical style may only change layout (and spell a string's escapes, a long comment's line
    ends, trailing whitespace in its own way)."""
    with gc_paused():
        old, new = fingerprint(before.entries), fingerprint(after.entries)
    if old != new:
        at = next((i for i, (a, b) in enumerate(zip(old, new, strict=False)) if a != b), min(len(old), len(new)))

        def shown_item(items: list[object]) -> str:
            return repr(items[at]) if at < len(items) else "the end of the file"

        return f"the data: {shown_item(old)} would become {shown_item(new)}"
    old_comments = [comment_text(c) for c in before.comments]
    new_comments = [comment_text(c) for c in after.comments]
    if old_comments != new_comments:
        lost = next((a for a, b in zip(old_comments, new_comments, strict=False) if a != b), None)
        if lost is None:
            lost = (old_comments + new_comments)[min(len(old_comments), len(new_comments))]
        return f"the comments, from {lost[:60]!r} on"
    return None


def apply_verified(text: str, edits: Iterable[Edit], path: str | None = None, allowed: Allowed | None = None) -> str:
    """Apply edits to `text` and verify at the `data` level (nothing changes but where
    `allowed` allows); returns the new text. RewriteRefused when edits overlap, the result does
    not parse, or the data (or the includes) changed elsewhere."""
    edits = list(edits)
    new_text, applied = apply_edits(text, edits)
    if len(applied) != len(edits):
        skipped = next(e for e in edits if e not in applied)
        raise RewriteRefused(
            f"overlapping text (the edit at offsets {skipped.start}-{skipped.end} collides with another)"
        )
    verify(text, new_text, "data", path=path, allowed=allowed)
    return new_text


def _parsed(text: str | bytes | Document, path: str | None, what: str) -> Document | str:
    if isinstance(text, Document):
        return text  # parsed already (the formatter's input)
    try:
        return parse(text, path)
    except ParseError as error:
        return _unparsed(what, error)


def _data(
    source: str | bytes | Table, path: str | None, follow: bool, what: str
) -> tuple[Table, list[str] | None] | str:
    """The data model a text holds (its own entries, includes not followed, unless `follow`)
    and what it includes; a Table stands for itself."""
    if isinstance(source, Table):
        return source, None
    loaded = Loader(follow_includes=follow).loads(source, path)
    parse_errors = [d for d in loaded.errors if d.code == SyntaxErrorCode.code] if follow else loaded.errors
    if parse_errors:
        return _unparsed(what, ParseError(parse_errors))
    return loaded.table, loaded.includes


def _unparsed(what: str, error: ParseError) -> str:
    reason = _Unparsed(f"{what}: it would not parse ({error.diagnostics[0].concise() if error.diagnostics else error})")
    reason.diagnostics = list(error.diagnostics)
    return reason


__all__ = [
    "LEVELS",
    "Allowed",
    "Level",
    "RewriteRefused",
    "apply_verified",
    "at_paths",
    "difference",
    "inside_edits",
    "layout_difference",
    "verify",
]
