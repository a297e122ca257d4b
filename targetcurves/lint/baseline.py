"""`lint --add-noqa`: a baseline, as ruff's `--add-noqa`: a `-- noqa: CODES` comment for every
current finding, so that a legacy repository starts from zero findings and new ones show.

Each finding's codes go on the line where it starts: appended to the `noqa` directive already
there (merged, never repeated), or as ` -- noqa: CODE[, CODE]` at the end of the line (after
any comment there). Findings that cannot be silenced (TC001, TC902, TC901 itself) or that have
no place are left. A file is written only when the new text parses, holds the same data and
the same includes (`gate.verify` at the `data` level) and has each new
directive where it was meant to be: a line that ends inside a long comment
gets none (reported), and the rest of the file is still done. Written atomically, and only if
the file still holds the bytes read (`fileio.write_atomic(expected=...)`).
"""

from __future__ import annotations

import os
from collections import defaultdict
from dataclasses import dataclass, field

from ..core.diagnostics import Edit
from ..core.fileio import write_atomic
from ..core.reading import read_bytes, why
from ..core.source import DecodeError, SourceFile, decode
from ..gate.verify import RewriteRefused, apply_verified
from ..text.parser import parse
from . import registry
from .findings import Finding
from .noqa import Directive, parse_directives


@dataclass
class Baseline:
    """What `add_noqa` did: directives added (codes written), files written, and problems."""

    added: int = 0
    files: int = 0
    messages: list[str] = field(default_factory=list)
    #: files that could not be read or written (exit status 2)
    failed: int = 0


def add_noqa(findings: list[Finding]) -> Baseline:
    """Add a `noqa` for every finding that can be silenced, file by file."""
    outcome = Baseline()
    wanted: dict[str, dict[int, set[str]]] = defaultdict(lambda: defaultdict(set))
    shown: dict[str, str] = {}
    for finding in findings:
        if finding.start < 0 or finding.code in registry.ALWAYS_ON or finding.code == registry.UNUSED_NOQA:
            continue
        real = os.path.realpath(finding.path)
        shown.setdefault(real, finding.path)
        wanted[real][finding.line].add(finding.code)
    for real, lines in wanted.items():
        _add_to_file(shown[real], lines, outcome)
    return outcome


def _add_to_file(path: str, lines: dict[int, set[str]], outcome: Baseline) -> None:
    try:
        data = read_bytes(path)
        text, has_bom = decode(data)
    except (OSError, DecodeError) as error:
        outcome.failed += 1
        reason = why(error) if isinstance(error, OSError) else str(error)
        outcome.messages.append(f"{path}: cannot add noqa comments: {reason}")
        return
    document = parse(text, path)
    source = document.source
    existing: dict[int, Directive] = {}
    for directive in parse_directives(document):
        if directive.kind == "noqa" and not directive.file_wide and directive.tokens is not None:
            existing.setdefault(directive.line, directive)
    edits = {line: _edit(source, line, sorted(codes), existing.get(line)) for line, codes in sorted(lines.items())}
    # a line that ends inside a long comment has no place for a directive: left out at once
    # (the proof below would find it too, one line at a time)
    long_comments = [(c.start, c.end) for c in document.comments if c.is_long]
    if long_comments:
        edits = {line: edit for line, edit in edits.items() if not any(a < edit.start < b for a, b in long_comments)}
    new_text, kept = _verified(text, path, edits, lines)
    for line in sorted(set(lines) - set(kept)):
        outcome.messages.append(f"{path}:{line}: no `noqa` added (the line ends inside a long comment)")
    if not kept:
        return
    try:
        write_atomic(path, ("\ufeff" if has_bom else "") + new_text, expected=data)
    except OSError as error:
        outcome.failed += 1
        outcome.messages.append(f"{path}: cannot write the file: {error}; no noqa was added")
        return
    outcome.files += 1
    outcome.added += sum(len(lines[line]) for line in kept)


def _edit(source: SourceFile, line: int, codes: list[str], directive: Directive | None) -> Edit:
    """The edit that silences `codes` on `line`: merged into its directive, or a new one."""
    if directive is not None:
        have = {registry.code_of(text) for text, _, _ in directive.tokens or ()}
        codes = [code for code in codes if code not in have]
        if directive.tokens:
            end = directive.tokens[-1][2]
            return Edit(source.path, end, end, "".join(f", {code}" for code in codes))
        return Edit(source.path, directive.end, directive.end, " " + ", ".join(codes))
    end = _line_end(source, line)
    before = source.text[source.line_starts[line - 1] : end]
    space = "" if not before or before[-1] in " \t" else " "
    return Edit(source.path, end, end, f"{space}-- noqa: {', '.join(codes)}")


def _line_end(source: SourceFile, line: int) -> int:
    """Where the line's text ends (before its line ending)."""
    starts = source.line_starts
    text = source.text
    end = starts[line] if line < len(starts) else len(text)
    while end > starts[line - 1] and text[end - 1] in "\r\n":
        end -= 1
    return end


def _verified(text: str, path: str, edits: dict[int, Edit], lines: dict[int, set[str]]) -> tuple[str, list[int]]:
    """The text with the edits that pass (all at once, else line by line), and their lines."""
    chosen = sorted(edits)
    while chosen:
        new_text = _attempt(text, path, {line: edits[line] for line in chosen}, lines)
        if new_text is not None:
            return new_text, chosen
        chosen = [line for line in chosen if _attempt(text, path, {line: edits[line]}, lines) is not None]
        if chosen and _attempt(text, path, {line: edits[line] for line in chosen}, lines) is None:
            chosen = chosen[:1]
    return text, []


def _attempt(text: str, path: str, edits: dict[int, Edit], lines: dict[int, set[str]]) -> str | None:
    """The edited text when it keeps the data and each line gets its codes, else None."""
    real_edits = [edit for edit in edits.values() if edit.text]
    try:
        new_text = apply_verified(text, real_edits, path) if real_edits else text
    except RewriteRefused:
        return None
    covered: dict[int, set[str]] = defaultdict(set)
    for directive in parse_directives(parse(new_text, path)):
        if directive.kind == "noqa" and not directive.file_wide:
            covered[directive.line] |= {registry.code_of(t) for t, _, _ in directive.tokens or ()} - {None}  # type: ignore[arg-type]
    if all(lines[line] <= covered[line] for line in edits):
        return new_text
    return None
