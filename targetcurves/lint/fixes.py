"""`--fix` and `--diff`: apply fixes until none is left (at most 10 passes), and prove each pass.

A pass applies every applicable fix whose edits do not overlap an earlier one's (the others
wait for the next pass, as in ruff). The result is loaded again and must:
1. load without errors (a file that does not parse is never written);
2. have the same data model as before except inside the text the fixes edited: the two models
   are compared key by key, and every value that differs (or key that comes or goes) must be
   written, before and after, where an edit touched the text;
3. no longer report the fixed findings (same code and message) at the place they were fixed.
A pass that fails is retried one fix at a time; a fix that fails alone is dropped with a
message naming the finding, and the rest goes on.

Only the edits in the linted file itself are applied: a finding inside an included file is
fixed when that file is linted (it is, when it matches `include` or is named). The file is
written once, atomically, keeping its permissions and its byte-order mark.
"""

from __future__ import annotations

import difflib
import os
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

from ..diagnostics import Diagnostic, Edit
from ..edits import apply_edits, changed_outside, shifted_offset
from ..fileio import write_atomic

MAX_PASSES = 10


@dataclass
class _Pass:
    text: str
    checked: object  # engine.Checked


def applicable(diagnostic: Diagnostic, unsafe: bool) -> bool:
    fix = diagnostic.fix
    return fix is not None and (fix.applicability == "safe" or (unsafe and fix.applicability == "unsafe"))


def fix_file(path: str, data: bytes, checked, settings, result, *, unsafe: bool, output: str = "write",
             check_text: Callable[[str, str, Any], Any]):
    """Fix one file; returns the Checked of the final text. Fills result.fixed / messages, and
    with fixes made, by `output`: "write" writes the file, "diff" fills result.diff, "text"
    result.text (standard input). `check_text` is the engine's (passed in: the engine calls
    this module, never the reverse)."""
    top = os.path.realpath(path)
    document = checked.loaded.documents.get(top)
    if document is None or checked.loaded.errors:
        return checked  # it does not load: nothing is fixed, nothing written
    original = text = document.source.text
    rejected: set[tuple[str, str, int]] = set()
    current = checked
    for number in range(MAX_PASSES + 1):
        candidates = [
            d for d in current.diagnostics
            if applicable(d, unsafe) and _in_file(d, top) and _key(d) not in rejected
        ]
        if not candidates:
            break
        if number == MAX_PASSES:
            result.messages.append(f"{path}: fixes did not settle after {MAX_PASSES} passes; the file is written as far as they went")
            break
        chosen = _non_overlapping(candidates)
        outcome = _attempt(text, chosen, current, path, settings, top, check_text)
        if isinstance(outcome, str):
            good = []
            for diagnostic in chosen:
                single = _attempt(text, [diagnostic], current, path, settings, top, check_text)
                if isinstance(single, str):
                    rejected.add(_key(diagnostic))
                    result.messages.append(
                        f"{diagnostic.concise()}: its fix was not applied ({single}); please report this"
                    )
                else:
                    good.append(diagnostic)
            if not good:
                continue
            outcome = _attempt(text, good, current, path, settings, top, check_text)
            if isinstance(outcome, str):
                good = good[:1]
                outcome = _attempt(text, good, current, path, settings, top, check_text)
            chosen = good
        text, current = outcome.text, outcome.checked
        result.fixed += len(chosen)
    if text != original:
        if output == "write":
            write_atomic(path, ("\ufeff" if document.source.has_bom else "") + text)
        elif output == "text":
            result.text = ("\ufeff" if document.source.has_bom else "") + text
        else:
            result.diff = unified_diff(path, original, text)
    return current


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


def _attempt(text: str, fixes: list[Diagnostic], before, path: str, settings, top: str, check_text):
    """Apply the fixes and check the outcome; a _Pass, or the reason it fails."""
    edits = sorted((e for d in fixes for e in _edits(d)), key=lambda e: (e.start, e.end))
    new_text, _ = apply_edits(text, edits)
    after = check_text(new_text, path, settings)
    if after.loaded.errors:
        return f"the fixed text would not load: {after.loaded.errors[0].message}"
    changed = changed_outside(before.loaded.table, after.loaded.table, edits, top)
    if changed is not None:
        return f"it would change `{changed}`, which the fix does not edit"
    for diagnostic in fixes:
        span = diagnostic.span
        if span is None or os.path.realpath(span.path) != top:
            continue
        moved = shifted_offset(span.start, edits)
        for later in after.diagnostics:
            if later.code == diagnostic.code and later.message == diagnostic.message and later.span is not None \
                    and later.span.start == moved and os.path.realpath(later.span.path) == top:
                return "the finding is still there after it"
    return _Pass(new_text, after)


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
