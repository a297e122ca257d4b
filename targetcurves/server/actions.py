"""Code actions: each finding's fix, "fix all", and a `-- noqa: CODE` comment per finding.

Every edit is proved the way `lint --fix` proves a pass (targetcurves/lint/fixes.py): the edited
text is linted again and must load without errors, its data model must differ from the
original only where the edits touched the text (the rewrite gate, `gate.verify`), and the finding must be
gone. "Fix all" runs the lint engine's own `--fix` on the buffer (`engine.lint_text(fix=True)`).
A proof that fails gives no edit and a message saying why; nothing is ever applied unproved.
"""

from __future__ import annotations

import os
import re
from dataclasses import dataclass

from ..core.diagnostics import Edit
from ..lint import registry
from ..lint.engine import check_text, lint_text
from ..lint.findings import NO_OFFSET, Finding
from ..lint.fixes import what_edits_change
from ..rewrite.edits import apply_edits, shifted_offset
from .documents import LintState, same_file
from .positions import LineIndex

FIX_ALL_KIND = "source.fixAll.targetcurves"
FIX_ALL_TITLE = "Fix all targetcurves problems"
#: codes a `noqa` comment cannot silence (docs/lint.md): a syntax error, an unreadable file,
#: an unused `noqa` itself
UNSILENCEABLE = registry.ALWAYS_ON | {registry.UNUSED_NOQA}

#: a line's `-- noqa: A, B` (not the file-wide `-- targetcurves: noqa`), to add a code to
_NOQA = re.compile(r"(?:^|(?<=\s))--\s*noqa(?![\w-])\s*:(?P<codes>\s*[\w-]+(?:[\s,]+[\w-]+)*)", re.IGNORECASE)
_BLANKET = re.compile(r"(?:^|(?<=\s))--\s*(?:targetcurves\s*:\s*)?noqa(?![\w-])(?!\s*:)", re.IGNORECASE)


class Refused(Exception):
    """An edit that failed its proof; the message says why."""


@dataclass(frozen=True)
class Change:
    """A proved change of the document's text (offsets into the library's text, no BOM)."""

    edits: tuple[Edit, ...]
    text: str
    messages: tuple[str, ...] = ()


def _prove(state: LintState, path: str, edits: list[Edit], finding: Finding | None) -> str:
    """The edited text, when it passes `lint --fix`'s checks; raises Refused."""
    if state.settings is None or state.loaded is None or state.loaded.errors:
        raise Refused("the file does not load")
    edits = sorted(edits, key=lambda e: (e.start, e.end))
    new_text, applied = apply_edits(state.body, edits)
    if len(applied) != len(edits):
        raise Refused("its edits overlap")
    after = check_text(new_text, path, state.settings)
    if after.loaded.errors:
        raise Refused(f"the fixed text would not load: {after.loaded.errors[0].message}")
    top = os.path.realpath(path)
    safe = finding is None or finding.fix is None or finding.fix.applicability == "safe"
    changed = what_edits_change(state.loaded.table, after.loaded.table, edits, top, safe=safe)
    if changed is not None:
        raise Refused(changed)
    if finding is not None and finding.start != NO_OFFSET:
        moved = shifted_offset(finding.start, edits)
        for later in after.findings:
            if (
                later.code == finding.code
                and later.message == finding.message
                and later.start == moved
                and same_file(later.path, path)
            ):
                raise Refused("the finding is still there after it")
    return new_text


def fix_change(state: LintState, path: str, finding: Finding) -> Change:
    """The change one finding's fix makes, proved."""
    fix = finding.fix
    if fix is None:
        raise Refused("the finding has no fix")
    edits = [Edit(e.path, e.start, e.end, e.content) for e in fix.edits]
    if not all(same_file(e.path, path) for e in edits):
        raise Refused("its fix edits another file: fix it there")
    return Change(tuple(edits), _prove(state, path, edits, finding))


def noqa_change(state: LintState, path: str, finding: Finding) -> Change:
    """Add `-- noqa: CODE` to the line the finding starts on (or the code to its noqa)."""
    if not same_file(finding.path, path):
        raise Refused("the finding is in another file")
    if finding.code in UNSILENCEABLE:
        raise Refused(f"a `noqa` comment cannot silence {finding.code}")
    lines = LineIndex(state.body)
    row = min(max(finding.line, 1), lines.line_count) - 1
    line_start, line_end = lines.line_starts[row], lines.line_end(row)
    line = lines.text[line_start:line_end]
    existing = _NOQA.search(line)
    if existing is not None:
        at = line_start + existing.end("codes")
        edit = Edit(path, at, at, f", {finding.code}")
    elif _BLANKET.search(line):
        raise Refused("the line's `-- noqa` already silences everything")
    else:
        padding = "" if not line or line[-1] in " \t" else " "
        edit = Edit(path, line_end, line_end, f"{padding}-- noqa: {finding.code}")
    return Change((edit,), _prove(state, path, [edit], finding))


def fix_all_change(state: LintState, path: str, unsafe: bool) -> Change | None:
    """Every applicable fix, applied and proved by the lint engine's `--fix`; None when there
    is nothing to fix."""
    if state.settings is None:
        raise Refused("no configuration")
    result = lint_text(state.body.encode("utf-8"), path, state.settings, fix=True, unsafe=unsafe)
    if result.internal_error:
        raise Refused(result.internal_error)
    if result.text is None:
        if result.messages:
            raise Refused("; ".join(result.messages))
        return None
    return Change((), result.text, tuple(result.messages))
