"""Suppression comments, as ruff's `# noqa`, in the format's comment syntax.

- `-- noqa: TC101, input-order` on the line where a finding starts silences those rules there
  (codes or kebab-case names, separated by commas and/or spaces; text after the list is free);
  a bare `-- noqa` silences every rule on that line. It may follow other comment text:
  `-- handles checked by hand -- noqa: TC114`.
- `-- targetcurves: noqa: TC113` anywhere in a file silences those rules in the whole file; a
  bare `-- targetcurves: noqa` silences everything in it.
- Regions, as yamllint, ESLint and sqlfluff have them: `-- targetcurves: disable=TC114,TC115`
  silences those rules from its line on, until `-- targetcurves: enable=TC114` (that rule, on
  the line of the `enable` too) or `-- targetcurves: enable` (all open regions); `disable`
  without codes silences every rule. A region left open runs to the end of the file.
- A directive silences findings in the file that holds it, also when that file is included.
- TC901 (unused-noqa) reports, in each linted file's own comments, a directive that silenced
  nothing, and codes in it that are unknown, not enabled, given twice or unused; its fix
  removes them. Not reported: a bare file-wide directive (it is how a generated file opts out).
  Regions are reported the same way: a `disable` whose codes silenced nothing, an `enable`
  that closes no region (unmatched), unknown or repeated codes (no fix: a person decides).
- TC001 (syntax-error) and TC902 (io-error) cannot be silenced: without them nothing was linted.
"""

from __future__ import annotations

import os
import re

from ..core.diagnostics import Diagnostic, Edit, Fix
from ..core.records import Record
from ..core.source import SourceFile
from ..text.syntax import Document
from . import registry

# The directives' patterns are compiled on the first comment that may hold one (re keeps them
# then): most files have none, and compiling them is a part of every lint's start-up
# (docs/lint.md#start-up-time).
_LINE = r"(?:^|(?<=\s))--\s*noqa(?![\w-])(?:\s*:)?"
_FILE = r"(?:^|(?<=\s))--\s*targetcurves\s*:\s*noqa(?![\w-])(?:\s*:)?"
_REGION = r"(?:^|(?<=\s))--\s*targetcurves\s*:\s*(disable|enable)(?![\w-])(?:\s*=)?"
#: A region that no `enable` closes runs to the end of the file.
_END = 1 << 62
# One item of a code list: a run of letters, digits, `_` and `-` (a code, a kebab-case name, or
# a mistyped code such as `TC1O6`, `TC106x` or `TC`), after separators (commas, spaces).
_ITEM = r"([\s,]*)(\w[\w-]*)"
# A plain word (letters only, not all capitals): after the codes, it begins an explanation.
_PLAIN_WORD = r"[A-Za-z]*[a-z][A-Za-z]*"


class Directive(Record):
    __slots__ = (
        "source",
        "comment_start",
        "comment_end",
        "start",
        "end",
        "file_wide",
        "tokens",
        "used",
        "kind",
        "opens",
        "ends",
        "repeated",
        "unmatched",
    )
    source: SourceFile
    comment_start: int
    comment_end: int
    #: the directive itself: from its `--` to the end of its code list
    start: int
    end: int
    file_wide: bool
    #: (text, start, end) of each code; None for a bare directive
    tokens: list[tuple[str, int, int]] | None
    used: set[str]
    #: "noqa" (a line or file-wide `noqa`), "disable" or "enable" (a region's ends)
    kind: str
    #: a `disable`: the code of each region it opens ("*" for every rule), and the line its
    #: `enable` closes it on (absent: the end of the file)
    opens: list[str]
    ends: dict[str, int]
    #: codes this directive names again (`disable`) or closes without a region (`enable`)
    repeated: list[str]
    unmatched: list[str]

    def __init__(
        self,
        source: SourceFile,
        comment_start: int,
        comment_end: int,
        start: int,
        end: int,
        file_wide: bool,
        tokens: list[tuple[str, int, int]] | None,
        used: set[str] | None = None,
        kind: str = "noqa",
        opens: list[str] | None = None,
        ends: dict[str, int] | None = None,
        repeated: list[str] | None = None,
        unmatched: list[str] | None = None,
    ) -> None:
        self.source = source
        self.comment_start = comment_start
        self.comment_end = comment_end
        self.start = start
        self.end = end
        self.file_wide = file_wide
        self.tokens = tokens
        self.used = set() if used is None else used
        self.kind = kind
        self.opens = [] if opens is None else opens
        self.ends = {} if ends is None else ends
        self.repeated = [] if repeated is None else repeated
        self.unmatched = [] if unmatched is None else unmatched

    @property
    def line(self) -> int:
        return self.source.line_col(self.start)[0]


def parse_directives(document: Document) -> list[Directive]:
    """The noqa directives among a document's comments."""
    source = document.source
    found = []
    for comment in document.comments:
        text = comment.text
        lowered = text.lower()
        if comment.is_long or ("noqa" not in lowered and "targetcurves" not in lowered):
            continue
        region = re.compile(_REGION, re.IGNORECASE).search(text)
        tokens: list[tuple[str, int, int]] | None = None
        if region is not None:
            end = region.end()
            if region.group(0).endswith("="):
                tokens, end = _code_list(text, region.end(), comment.start)
            found.append(
                Directive(
                    source,
                    comment.start,
                    comment.end,
                    comment.start + region.start(),
                    comment.start + end,
                    False,
                    tokens,
                    kind=region.group(1).lower(),
                )
            )
            continue
        for pattern, file_wide in ((_FILE, True), (_LINE, False)):
            match = re.compile(pattern, re.IGNORECASE).search(text)
            if match is None:
                continue
            end = match.end()
            if match.group(0).endswith(":"):
                tokens, end = _code_list(text, match.end(), comment.start)
            found.append(
                Directive(
                    source,
                    comment.start,
                    comment.end,
                    comment.start + match.start(),
                    comment.start + end,
                    file_wide,
                    tokens,
                )
            )
            break
    return found


def _code_list(text: str, position: int, offset: int) -> tuple[list[tuple[str, int, int]], int]:
    """The items of the list after `noqa:` ((text, start, end) with `offset` added) and where
    the list ends. Every item is kept, valid or not: a mistyped code silences nothing and is
    reported as unknown. The list ends at the comment's end, or at a plain word (letters, not
    all capitals) that follows another item after a space only (`-- noqa: TC114 checked by
    hand`: an explanation)."""
    tokens: list[tuple[str, int, int]] = []
    end = position
    items, plain_word = re.compile(_ITEM), re.compile(_PLAIN_WORD)
    while True:
        item = items.match(text, position)
        if item is None:
            return tokens, end
        separator, word = item.group(1), item.group(2)
        if tokens and "," not in separator and plain_word.fullmatch(word):
            return tokens, end  # a plain word after the codes: the explanation begins
        tokens.append((word, offset + item.start(2), offset + item.end(2)))
        position = end = item.end()


class Suppressions:
    """The directives of every document of one load, and which of them were used."""

    def __init__(self, documents: dict[str, Document]):
        self._documents = documents  # real path -> Document
        self._parsed: dict[str, tuple[list[Directive], dict[int, list[Directive]]]] = {}
        self._real: dict[str, str] = {}
        #: per file, the directives that apply beyond their own line: file-wide, regions
        self._wide: dict[str, list[Directive]] = {}

    def directives(self, real: str) -> tuple[list[Directive], dict[int, list[Directive]]]:
        parsed = self._parsed.get(real)
        if parsed is None:
            document = self._documents.get(real)
            directives = parse_directives(document) if document is not None else []
            by_line: dict[int, list[Directive]] = {}
            for directive in directives:
                if directive.kind == "noqa" and not directive.file_wide:
                    by_line.setdefault(directive.line, []).append(directive)
            _match_regions(directives)
            self._wide[real] = [d for d in directives if d.file_wide or d.kind == "disable"]
            parsed = self._parsed[real] = (directives, by_line)
        return parsed

    def suppresses(self, diagnostic: Diagnostic) -> bool:
        """Is the finding silenced? Records which directive silenced it."""
        span = diagnostic.span
        if span is None or diagnostic.code in registry.ALWAYS_ON or diagnostic.code == registry.UNUSED_NOQA:
            return False
        real = self._real.get(span.path)
        if real is None:
            real = self._real[span.path] = os.path.realpath(span.path)
        directives, by_line = self.directives(real)
        if not directives:
            return False
        line = span.line
        wide = self._wide[real]
        for directive in wide:
            if directive.kind == "disable":
                for code in directive.opens:
                    inside = directive.line <= line <= directive.ends.get(code, _END)
                    if inside and code in ("*", diagnostic.code):
                        directive.used.add(diagnostic.code)
                        return True
        candidates = [d for d in wide if d.file_wide] + by_line.get(line, []) if wide else by_line.get(line, [])
        for directive in candidates:
            if directive.tokens is None:
                directive.used.add(diagnostic.code)
                return True
            for text, _, _ in directive.tokens:
                if registry.code_of(text) == diagnostic.code:
                    directive.used.add(diagnostic.code)
                    return True
        return False

    def used_elsewhere(self, top: str) -> list[tuple[str, int, str]]:
        """(real path, offset, code) of the directives of the other files of this load (the
        included ones) that silenced a finding: such a directive is used, even when the
        file that holds it, linted alone, has no finding there."""
        return sorted(
            (real, directive.start, code)
            for real, (directives, _) in self._parsed.items()
            if real != top
            for directive in directives
            for code in directive.used
        )

    def unused(
        self, real: str, enabled: frozenset[str], protected: frozenset[tuple[str, int, str]] = frozenset()
    ) -> list[Diagnostic]:
        """TC901 findings for the directives of one file (the linted file itself). `protected`
        holds (real path, offset, code) of directives that other files of the run used
        (`used_elsewhere`): they count as used."""
        findings = []
        for directive in self.directives(real)[0]:
            if protected:
                directive.used.update(c for p, start, c in protected if p == real and start == directive.start)
            finding = _report(directive, enabled)
            if finding is not None:
                findings.append(finding)
        return findings


def _match_regions(directives: list[Directive]) -> None:
    """Pair each `enable` with the `disable` regions it closes, in the order of the file."""
    open_regions: dict[str, Directive] = {}
    for directive in directives:
        if directive.kind == "noqa":
            continue
        if directive.tokens is None:
            codes = ["*"] if directive.kind == "disable" else list(open_regions)
            if directive.kind == "enable" and not codes:
                directive.unmatched.append("all")
        else:
            codes = [registry.code_of(text) or text for text, _, _ in directive.tokens]
        for code in codes:
            if directive.kind == "disable":
                if code in open_regions or code in directive.opens:
                    directive.repeated.append(code)
                else:
                    directive.opens.append(code)
                    open_regions[code] = directive
            else:
                region = open_regions.pop(code, None)
                if region is None:
                    directive.unmatched.append(code)
                else:
                    region.ends[code] = directive.line


def _report_region(directive: Directive) -> Diagnostic | None:
    span = directive.source.span(directive.start, directive.end)
    groups: dict[str, list[str]] = {
        "unused": [],
        "unknown": [],
        "duplicated": directive.repeated,
        "unmatched": directive.unmatched,
    }
    if directive.kind == "disable":
        for code in directive.opens:
            if code != "*" and registry.code_of(code) is None:
                groups["unknown"].append(code)
            elif (code == "*" and not directive.used) or (code != "*" and code not in directive.used):
                groups["unused"].append("all rules" if code == "*" else code)
    else:
        groups["unknown"] = [text for text, _, _ in directive.tokens or () if registry.code_of(text) is None]
        groups["unmatched"] = [c for c in directive.unmatched if c not in groups["unknown"]]
    if not any(groups.values()):
        return None
    detail = "; ".join(f"{label}: {', '.join(f'`{t}`' for t in texts)}" for label, texts in groups.items() if texts)
    what = "`disable` region" if directive.kind == "disable" else "`enable` that closes no region"
    message = f"unused {what} ({detail})" if directive.kind == "disable" else f"{what} ({detail})"
    return Diagnostic(registry.UNUSED_NOQA, message, span, severity="warning")


def _report(directive: Directive, enabled: frozenset[str]) -> Diagnostic | None:
    if directive.kind != "noqa":
        return _report_region(directive)
    kind = "file-wide `noqa` directive" if directive.file_wide else "`noqa` directive"
    source = directive.source
    span = source.span(directive.start, directive.end)
    if directive.tokens is None:
        if directive.file_wide or directive.used:
            return None
        return Diagnostic(
            registry.UNUSED_NOQA,
            f"unused blanket {kind}",
            span,
            severity="warning",
            fix=Fix("remove the unused `noqa` directive", (_remove_directive(directive),)),
        )
    if not directive.tokens:
        return Diagnostic(
            registry.UNUSED_NOQA,
            f"{kind} with an empty code list silences nothing (unknown: no code)",
            span,
            severity="warning",
            fix=Fix("remove the empty `noqa` directive", (_remove_directive(directive),)),
        )
    groups: dict[str, list[str]] = {"unused": [], "non-enabled": [], "unknown": [], "duplicated": []}
    keep: list[str] = []
    seen: set[str] = set()
    for text, _, _ in directive.tokens:
        code = registry.code_of(text)
        if code is None:
            groups["unknown"].append(text)
        elif code in seen:
            groups["duplicated"].append(text)
        elif code not in enabled:
            groups["non-enabled"].append(text)
        elif code not in directive.used:
            groups["unused"].append(text)
        else:
            keep.append(text)
        if code is not None:
            seen.add(code)
    if not any(groups.values()):
        return None
    detail = "; ".join(f"{label}: {', '.join(f'`{t}`' for t in texts)}" for label, texts in groups.items() if texts)
    if keep:
        first, last = directive.tokens[0][1], directive.tokens[-1][2]
        edit = Edit(source.path, first, last, ", ".join(keep))
        fix = Fix("remove the unused codes", (edit,))
    else:
        fix = Fix("remove the unused `noqa` directive", (_remove_directive(directive),))
    return Diagnostic(registry.UNUSED_NOQA, f"unused {kind} ({detail})", span, severity="warning", fix=fix)


def _remove_directive(directive: Directive) -> Edit:
    """The edit that takes a directive out, leaving whatever else the comment says."""
    source = directive.source
    text = source.text
    path = source.path
    rest = text[directive.end : directive.comment_end]
    if directive.start == directive.comment_start:
        if rest.strip():
            # `-- noqa: TC101 because ...`: keep the explanation, as a comment
            return Edit(path, directive.start, directive.end, "--")
        line, _ = source.line_col(directive.start)
        line_start = source.line_starts[line - 1]
        before = text[line_start : directive.start]
        if not before.strip():
            # the comment is alone on its line: remove the line with its line ending
            starts = source.line_starts
            line_end = starts[line] if line < len(starts) else len(text)
            if line_end == len(text) and line_start > 0:
                return Edit(path, _line_ending_start(text, line_start), directive.comment_end, "")
            return Edit(path, line_start, line_end, "")
        start = directive.start
        while start > line_start and text[start - 1] in " \t":
            start -= 1
        return Edit(path, start, directive.comment_end, "")
    start = directive.start
    while start > directive.comment_start and text[start - 1] in " \t":
        start -= 1
    return Edit(path, start, directive.end, "")


def _line_ending_start(text: str, line_start: int) -> int:
    """Where the line ending before `line_start` begins (for the last line of a file)."""
    if text[line_start - 1] == "\n" and line_start >= 2 and text[line_start - 2] == "\r":
        return line_start - 2
    return line_start - 1
