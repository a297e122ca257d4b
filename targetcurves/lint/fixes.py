"""`--fix` and `--diff`: apply fixes until none is left (at most 10 passes), and prove each pass.

A pass applies every applicable fix whose edits do not overlap an earlier one's (the others
wait for the next pass, as in ruff). The result is loaded again (with its includes) and must:
1. load with the same errors as before (none, or the same include errors): a file that does
   not parse is never written;
2. have the same data model as before except inside the text the fixes edited: the two models
   are compared key by key, and every value that differs (or key that comes or goes) must be
   written, before and after, where an edit touched the text;
3. mean the same (`meaning.meaning_changed`, for safe fixes): every curve evaluates to exactly
   the same numbers, on a grid and at every knot, and the data outside the curves is equal;
4. no longer report the fixed findings (same code and message) at the place they were fixed.
A pass that fails is retried one fix at a time; a fix that fails alone is not applied, with a
message naming the finding and the reason, and the rest goes on.

A file with an include error (an included file missing, say) is fixed where that can be proven:
a fix inside a curve that holds the failed include (or, when the failure is deeper, in an
included file, any curve) is reported, not applied, since what the include would add is unknown.

Only the edits in the linted file itself are applied: a finding inside an included file is
fixed when that file is linted (it is, when it matches `include` or is named). The file is
written once, atomically, keeping its permissions and its byte-order mark, and only if it still
holds the bytes that were linted (`fileio.write_atomic(expected=...)`).
"""

from __future__ import annotations

import difflib
import os
from collections.abc import Callable
from dataclasses import dataclass
from typing import TYPE_CHECKING

from ..core.diagnostics import Diagnostic, Edit
from ..core.fileio import ChangedError, write_atomic
from ..data.loader import INCLUDE_ERROR
from ..data.model import Table
from ..facts.paths import find_curve_tables
from ..gate.verify import difference, inside_edits
from ..rewrite.edits import apply_edits, shifted_offset
from ..text.syntax import Entry, Include, TableNode
from . import registry
from .findings import Finding
from .results import Checked, FileResult

if TYPE_CHECKING:
    from ..text.syntax import Document
    from .config import Settings

MAX_PASSES = 10

#: How a pass is checked: the text, as the file at the path, with its settings.
Check = Callable[[str, str, "Settings"], "Checked"]


@dataclass
class _Pass:
    text: str
    checked: Checked


def applicable(diagnostic: Diagnostic, unsafe: bool) -> bool:
    fix = diagnostic.fix
    return fix is not None and (fix.applicability == "safe" or (unsafe and fix.applicability == "unsafe"))


def fix_file(
    path: str,
    data: bytes,
    checked: Checked,
    settings: Settings,
    result: FileResult,
    *,
    unsafe: bool,
    output: str = "write",
    protected: frozenset[tuple[str, int, str]] = frozenset(),
    check_any: Callable[[str, str, Settings, frozenset[tuple[str, int, str]]], Checked],
    deferred: frozenset[str] = frozenset(),
) -> Checked:
    """Fix one file; returns the Checked of the final text. Fills result.fixed / messages, and
    with fixes made, by `output`: "write" writes the file, "diff" fills result.diff, "text"
    result.text (standard input). `check_any` is the engine's check (passed in: the engine
    calls this module, never the reverse); `protected`: noqa directives other files of the run
    used; `deferred`: codes whose fixes wait (the runner makes them once every file was seen)."""

    def check_text(text: str, path: str, settings: Settings) -> Checked:
        return check_any(text, path, settings, protected)

    top = os.path.realpath(path)
    document = checked.loaded.documents.get(top)
    if document is None:
        return checked
    rejected: set[tuple[str, str, int]] = set()
    told: set[str] = set()

    def refuse(diagnostic: Diagnostic, reason: str) -> None:
        rejected.add(_key(diagnostic))
        message = f"{diagnostic.concise()}: its fix was not applied ({reason})"
        if message not in told:
            told.add(message)
            result.messages.append(message)

    original = text = document.source.text
    current = checked
    for number in range(MAX_PASSES + 1):
        blocked = _blocked_regions(current, top) if current.loaded.errors else []
        candidates = []
        for d in current.diagnostics:
            if not applicable(d, unsafe) or not _in_file(d, top) or _key(d) in rejected or d.code in deferred:
                continue
            reason = "the file does not parse" if blocked is None else _blocking(d, blocked)
            if reason is not None:
                refuse(d, reason)
            else:
                candidates.append(d)
        if not candidates:
            break
        if number == MAX_PASSES:
            result.messages.append(
                f"{path}: fixes did not settle after {MAX_PASSES} passes; the file is written as far as they went"
            )
            break
        chosen = _non_overlapping(candidates)
        outcome = _attempt(text, chosen, current, path, settings, top, check_text)
        if isinstance(outcome, str):
            good = []
            for diagnostic in chosen:
                single = _attempt(text, [diagnostic], current, path, settings, top, check_text)
                if isinstance(single, str):
                    refuse(diagnostic, single)
                else:
                    good.append(diagnostic)
            if not good:
                continue
            outcome = _attempt(text, good, current, path, settings, top, check_text)
            if isinstance(outcome, str):  # each passes alone, not together: one per pass
                good = good[:1]
                outcome = _attempt(text, good, current, path, settings, top, check_text)
            if isinstance(outcome, str):
                refuse(good[0], outcome)
                continue
            chosen = good
        text, current = outcome.text, outcome.checked
        result.fixed += len(chosen)
    if text != original:
        new = ("\ufeff" if document.source.has_bom else "") + text
        if output == "write":
            try:
                write_atomic(path, new, expected=data)
            except OSError as error:
                result.fixed = 0
                return _not_written(checked, path, error)
        elif output == "text":
            result.text = new
        else:
            result.diff = unified_diff(path, original, text)
    return current


def _not_written(checked: Checked, path: str, error: OSError) -> Checked:
    """The findings before the fixes, and a TC902 saying the file was not written."""

    what = str(error) if isinstance(error, ChangedError) else f"cannot write the file: {error.strerror or error}"
    finding = Finding.for_path(registry.IO_ERROR, "io-error", path, f"{what}; no fix was applied")
    return Checked(
        checked.loaded,
        checked.diagnostics,
        sorted([*checked.findings, finding], key=Finding.sort_key),
        checked.noqa_used_elsewhere,
        checked.suppression_tally,
        checked.suppressed,
    )


def _blocked_regions(checked: Checked, top: str) -> list[tuple[int, int, str]] | None:
    """With load errors: None when the file does not parse (no fix can be made); otherwise the
    regions of the file (curve tables) that a failed include may change, and why."""
    errors = checked.loaded.errors
    if any(e.code != INCLUDE_ERROR for e in errors):
        return None
    here = [e.span for e in errors if e.span is not None and os.path.realpath(e.span.path) == top]
    # a failure inside an included file: any include of this file may be the way to it
    deeper = _include_spans(checked.loaded.documents[top]) if len(here) < len(errors) else []
    blocked = []
    for path, table in find_curve_tables(checked.loaded.table):
        span = table.span
        if span is None or os.path.realpath(span.path) != top:
            continue
        for failed in here:
            if span.start <= failed.start and failed.end <= span.end:
                reason = f"the include at line {failed.line} inside the curve `{path}` could not be loaded"
                blocked.append((span.start, span.end, reason))
                break
        else:
            for start, line in deeper:
                if span.start <= start < span.end:
                    reason = f"a file included at line {line} inside the curve `{path}` could not be loaded completely"
                    blocked.append((span.start, span.end, reason))
                    break
    return blocked


def _blocking(diagnostic: Diagnostic, blocked: list[tuple[int, int, str]]) -> str | None:
    """Why a fix cannot be proven (its edits are in a region a failed include may change)."""
    for start, end, reason in blocked:
        if any(start <= e.start and e.end <= end for e in _edits(diagnostic)):
            return reason
    return None


def _include_spans(document: Document) -> list[tuple[int, int]]:
    """(offset, line) of every `include` of a syntax document, at any depth."""
    found = []
    stack: list[Entry] = list(document.entries)
    while stack:
        entry = stack.pop()
        if isinstance(entry, Include):
            found.append((entry.start, entry.source.line_col(entry.start)[0]))
        elif isinstance(entry.value, TableNode):
            stack.extend(entry.value.entries_after_head)
    return found


def _key(diagnostic: Diagnostic) -> tuple[str, str, int]:
    return (diagnostic.code, diagnostic.message, diagnostic.span.start if diagnostic.span else -1)


def _edits(diagnostic: Diagnostic) -> tuple[Edit, ...]:
    """The edits of a diagnostic's fix (only those with one are offered here)."""
    return diagnostic.fix.edits if diagnostic.fix is not None else ()


def _in_file(diagnostic: Diagnostic, top: str) -> bool:
    return all(os.path.realpath(edit.path) == top for edit in _edits(diagnostic))


def _non_overlapping(diagnostics: list[Diagnostic]) -> list[Diagnostic]:
    chosen: list[Diagnostic] = []
    taken: list[tuple[int, int]] = []
    for diagnostic in sorted(diagnostics, key=lambda d: min((e.start for e in _edits(d)), default=0)):
        edits = _edits(diagnostic)
        if any(_overlap(e.start, e.end, a, b) for e in edits for a, b in taken):
            continue
        chosen.append(diagnostic)
        taken += [(e.start, e.end) for e in edits]
    return chosen


def _overlap(start: int, end: int, a: int, b: int) -> bool:
    if start == end or a == b:  # insertions: the same place, or inside the other edit
        return a <= start <= b if start == end else start <= a <= end
    return start < b and a < end


def _attempt(
    text: str, fixes: list[Diagnostic], before: Checked, path: str, settings: Settings, top: str, check_text: Check
) -> _Pass | str:
    """Apply the fixes and check the outcome; a _Pass, or the reason it fails."""
    edits = sorted((e for d in fixes for e in _edits(d)), key=lambda e: (e.start, e.end))
    new_text, _ = apply_edits(text, edits)
    after = check_text(new_text, path, settings)
    if _error_kinds(after.loaded.errors) != _error_kinds(before.loaded.errors):
        new = [e for e in after.loaded.errors if (e.code, e.message) not in _error_kinds(before.loaded.errors)]
        shown = new[0].message if new else "an error it had is gone"
        return f"the fixed text would not load as before: {shown}"
    safe = all(d.fix is not None and d.fix.applicability == "safe" for d in fixes)
    changed = what_edits_change(before.loaded.table, after.loaded.table, edits, top, safe=safe)
    if changed is not None:
        return changed
    for diagnostic in fixes:
        span = diagnostic.span
        if span is None or os.path.realpath(span.path) != top:
            continue
        moved = shifted_offset(span.start, edits)
        for later in after.diagnostics:
            if (
                later.code == diagnostic.code
                and later.message == diagnostic.message
                and later.span is not None
                and later.span.start == moved
                and os.path.realpath(later.span.path) == top
            ):
                return "the finding is still there after it"
    return _Pass(new_text, after)


def what_edits_change(before: Table, after: Table, edits: list[Edit], top: str, *, safe: bool) -> str | None:
    """Why edits may not be applied, in words, or None: the data must change only inside the
    edited text, and a safe edit must keep what the file means (every curve evaluates to the
    same numbers: `meaning.meaning_changed`). The one proof of `lint --fix` and of the
    language server's quick fixes."""
    allowed = inside_edits(edits, top)
    changed = difference(before, after, "data", allowed=allowed)
    if changed is not None:
        return f"it would change {changed}, which the fix does not edit"
    if safe:
        meaning = difference(before, after, "meaning", allowed=allowed)
        if meaning is not None:
            return f"it would change {meaning}"
    return None


def _error_kinds(errors: list[Diagnostic]) -> list[tuple[str, str]]:
    return sorted((e.code, e.message) for e in errors)


def unified_diff(path: str, before: str, after: str) -> str:
    """A unified diff, as `git diff` and ruff print it (marking a missing final newline)."""
    lines = []
    for line in difflib.unified_diff(
        before.splitlines(keepends=True), after.splitlines(keepends=True), fromfile=path, tofile=path
    ):
        if not line.endswith(("\n", "\r")):
            line += "\n\\ No newline at end of file\n"
        lines.append(line)
    return "".join(lines)
