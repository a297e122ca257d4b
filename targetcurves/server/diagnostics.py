"""Lint findings as LSP diagnostics.

A finding in the document itself is placed at its span. A finding in a file the document
includes (lint reports those too) is placed on the `include` statement that brings that file in,
as clangd does for headers, with the real place as related information. Each finding's notes
(the curve it is in, the include chain, where a duplicate key was first given) become related
information pointing at that place.
"""

from __future__ import annotations

import atexit
import os
import re
import shutil
import string
import tempfile
from collections.abc import Iterable
from pathlib import Path

from lsprotocol import types

from ..core.didyoumean import did_you_mean, suggest
from ..core.source import Span
from ..data.loader import Loader
from ..data.model import Table
from ..facts.paths import parse_path
from ..lint import registry
from ..lint.config import Settings
from ..lint.findings import NO_OFFSET, Finding
from ..text.syntax import Entry, Include, Keyed, Positional, TableNode
from .documents import LintState, same_file
from .positions import LineIndex, offset_of_line_column

SOURCE = "targetcurves"

_SEVERITY = {"error": types.DiagnosticSeverity.Error, "warning": types.DiagnosticSeverity.Warning}

#: the editor tags a code declares (`Code.tags`)
_TAGS = {"unnecessary": types.DiagnosticTag.Unnecessary, "deprecated": types.DiagnosticTag.Deprecated}

_CURVE_NOTE = re.compile(r"in the curve `(?P<path>.+)`\Z")
_INCLUDED_AT = re.compile(r"in the file included at (?P<path>.+):(?P<line>\d+):(?P<column>\d+)\Z")
_SAME_FILE_AT = re.compile(r"line (?P<line>\d+), column (?P<column>\d+)")


class RulePages:
    """Where each rule's page is, for `codeDescription.href`: a URL template given by the client
    (`{code}`, `{name}`), else the checkout's docs/rules/, else the pages written once (by the
    generator of docs/rules, `catalogue.pages`) into a folder of the temporary directory. A
    code without a page (one the catalogue does not know) links to the index of the rules."""

    def __init__(self, template: str | None = None):
        self.template = template
        self._folder: Path | None = None

    @staticmethod
    def problem(template: str) -> str | None:
        """What is wrong with a `ruleDocsUrl` template, in words, or None: only `{code}` and
        `{name}` may be replaced (no format spec, no conversion, no attribute); `{{` and `}}`
        are a brace."""
        try:
            fields = [(name, spec, conversion) for _, name, spec, conversion in string.Formatter().parse(template)]
        except ValueError as error:  # a stray `{` or `}`
            return f"{error} (write {{{{ or }}}} for a brace)"
        for name, spec, conversion in fields:
            if name is None:
                continue
            if name not in ("code", "name") or spec or conversion:
                field = "{" + name + (f"!{conversion}" if conversion else "") + (f":{spec}" if spec else "") + "}"
                suggestion = did_you_mean(suggest(name, ("code", "name"))[0])
                return f"`{field}` is not a field: only {{code}} and {{name}} are replaced{suggestion}"
        return None

    def folder(self) -> Path:
        if self._folder is None:
            checkout = Path(__file__).resolve().parents[2] / "docs" / "rules"
            self._folder = checkout if (checkout / "README.md").is_file() else _written_pages()
        return self._folder

    def href(self, code: str, name: str) -> str:
        if self.template:
            return self.template.format(code=code, name=name)
        folder = self.folder()
        page = folder / f"{code}.md"
        return (page if page.is_file() else folder / "README.md").as_uri()


def _written_pages() -> Path:
    """The rule pages written into a folder of this user only (docs/editors.md, "Rule pages"):
    `rules-VERSION` in the user's cache folder when that is a real folder of this user, else a
    new private temporary folder (never a predictable shared one: another user could choose
    what is written where). A page is written as a new file (`write_unnamed`) unless the one
    there, read without following a link, already holds its text."""
    from .. import __version__
    from ..catalogue import pages
    from ..core.fileio import WriteError, ensure_folder, user_cache_folder, write_unnamed
    from ..core.reading import read_bytes

    try:
        folder = ensure_folder(user_cache_folder() / f"rules-{__version__}")
    except WriteError:
        folder = Path(tempfile.mkdtemp(prefix="targetcurves-rules-"))
        atexit.register(shutil.rmtree, folder, True)
    for name, text in pages().items():
        try:
            if read_bytes(folder / name, follow_symlinks=False) == text.encode("utf-8"):
                continue
        except OSError:
            pass
        write_unnamed(folder / name, text)
    return folder


def path_uri(path: str) -> str:
    return Path(os.path.abspath(path)).as_uri()


class _Places:
    """Locations in the files a lint read (their texts are in the `Loaded`), in the client's
    encoding; the document itself by its own URI and text (an unsaved buffer, a BOM)."""

    def __init__(self, state: LintState, index: LineIndex, top_path: str, top_uri: str):
        self.state = state
        self.index = index
        self.top_path, self.top_uri = top_path, top_uri
        self._indexes: dict[str, LineIndex | None] = {}

    def index_of(self, path: str) -> LineIndex | None:
        real = os.path.realpath(path)
        if real not in self._indexes:
            loaded = self.state.loaded
            document = loaded.documents.get(real) if loaded is not None else None
            self._indexes[real] = LineIndex(document.source.text, self.index.encoding) if document else None
        return self._indexes[real]

    def _target(self, path: str) -> tuple[str, LineIndex | None, int]:
        """(URI, line index, shift of library offsets into it) of a file."""
        if same_file(path, self.top_path):
            return self.top_uri, self.index, self.state.bom
        return path_uri(path), self.index_of(path), 0

    def location(self, path: str, start: int, end: int) -> types.Location | None:
        uri, index, shift = self._target(path)
        if index is None:
            return None
        return types.Location(uri=uri, range=index.range(start + shift, end + shift))

    def at_line_column(self, path: str, line: int, column: int) -> types.Location | None:
        uri, index, shift = self._target(path)
        if index is None:
            return None
        offset = offset_of_line_column(index, line, column)
        return types.Location(uri=uri, range=index.range(offset, offset))


def finding_range(finding: Finding, index: LineIndex, bom: int = 0) -> types.Range:
    """Where a finding of the document itself is, in the client's positions."""
    if finding.start == NO_OFFSET:
        start = offset_of_line_column(index, finding.line, finding.column)
        return index.range(start, start)
    return index.range(finding.start + bom, finding.end + bom)


def to_lsp(state: LintState, path: str, uri: str, index: LineIndex, docs: RulePages) -> list[types.Diagnostic]:
    """The LSP diagnostics of a lint of the document `uri`, linted as `path` (`index`: its text)."""
    if state.problem is not None:
        return [
            types.Diagnostic(
                range=types.Range(start=types.Position(line=0, character=0), end=types.Position(line=0, character=0)),
                message=state.problem,
                severity=types.DiagnosticSeverity.Error,
                source=SOURCE,
            )
        ]
    places = _Places(state, index, path, uri)
    includes: _IncludeMap | None = None
    out = []
    for number, finding in enumerate(state.findings):
        if same_file(finding.path, path):
            where = finding_range(finding, index, state.bom)
            message = finding.message
        else:
            if includes is None:
                includes = _IncludeMap(state, path)
            where = includes.range_of(finding.path, index, state.bom)
            message = (
                f"in the included file {_shown(finding.path, path)}:{finding.line}:{finding.column}: {finding.message}"
            )
        here = types.Location(uri=uri, range=where)
        out.append(_diagnostic(finding, number, where, here, message, places, state, docs))
    return out


def _shown(path: str, relative_to: str) -> str:
    try:
        return os.path.relpath(path, os.path.dirname(os.path.abspath(relative_to)))
    except ValueError:
        return path


def _diagnostic(
    finding: Finding,
    number: int,
    where: types.Range,
    here: types.Location,
    message: str,
    places: _Places,
    state: LintState,
    docs: RulePages,
) -> types.Diagnostic:
    related = []
    own = places.location(finding.path, finding.start, finding.end) if finding.start != NO_OFFSET else None
    if own is not None and message != finding.message:
        related.append(types.DiagnosticRelatedInformation(location=own, message=finding.message))
    for note in finding.notes:
        location = _note_location(note, finding, places, state) or own or here
        related.append(types.DiagnosticRelatedInformation(location=location, message=note))
    tags = [_TAGS[tag] for tag in sorted(registry.info(finding.code).tags)]
    return types.Diagnostic(
        range=where,
        message=message,
        severity=_SEVERITY.get(finding.severity, types.DiagnosticSeverity.Information),
        code=finding.code,
        code_description=types.CodeDescription(href=docs.href(finding.code, finding.name)),
        source=SOURCE,
        related_information=related or None,
        tags=tags or None,
        data={"name": finding.name, "fixable": finding.fix is not None, "index": number, "version": state.version},
    )


def _note_location(note: str, finding: Finding, places: _Places, state: LintState) -> types.Location | None:
    match = _CURVE_NOTE.match(note)
    if match:
        span = curve_key_span(state, match["path"])
        return places.location(span.path, span.start, span.end) if span is not None else None
    match = _INCLUDED_AT.match(note)
    if match:
        return places.at_line_column(match["path"], int(match["line"]), int(match["column"]))
    match = _SAME_FILE_AT.search(note)
    if match:
        return places.at_line_column(finding.path, int(match["line"]), int(match["column"]))
    return None


def curve_key_span(state: LintState, dotted: str) -> Span | None:
    """The span of the key a curve is written under (None for the top of the file)."""
    if state.loaded is None:
        return None
    try:
        keys = parse_path(dotted)
    except ValueError:
        return None
    table = state.loaded.table
    for key in keys[:-1]:
        table = table.get(key)
        if type(table) is not Table:
            return None
    if not keys:
        return None
    return table.key_span(keys[-1]) or table.entry_span(keys[-1])


class _IncludeMap:
    """Which `include` statement of the document brings in which files (for findings in them)."""

    def __init__(self, state: LintState, path: str):
        self.entries: list[tuple[int, int, frozenset[str]]] = []
        document = state.document
        settings = state.settings
        if document is None or settings is None:
            return
        for include in includes_of(document.entries):
            reached = files_reached(include, path, settings)
            self.entries.append((include.start, include.end, reached))

    def range_of(self, path: str, index: LineIndex, bom: int) -> types.Range:
        real = os.path.realpath(path)
        for start, end, reached in self.entries:
            if real in reached:
                return index.range(start + bom, end + bom)
        return index.range(0, 0)


def includes_of(entries: Iterable[Entry]) -> list[Include]:
    """Every `include` statement, at any depth, in source order."""
    found: list[Include] = []
    stack = [iter(entries)]
    while stack:
        entry = next(stack[-1], None)
        if entry is None:
            stack.pop()
            continue
        if isinstance(entry, Include):
            found.append(entry)
        elif isinstance(entry, Keyed | Positional) and isinstance(entry.value, TableNode):
            stack.append(iter(entry.value.entries_after_head))
    return found


def files_reached(include: Include, path: str, settings: Settings) -> frozenset[str]:
    """The real paths of the files one `include` statement loads (it and what it includes),
    resolved as the loader resolves them (beside the file, then the include roots)."""
    loader = Loader(settings.include_roots, None, settings.allow_outside_roots)
    loaded = loader.loads(f"include {include.path.text}\n", path)
    return frozenset(list(loaded.documents)[1:])


def dependencies(state: LintState) -> frozenset[str]:
    """Every file the lint read besides the document itself (real paths)."""
    if state.loaded is None:
        return frozenset()
    return frozenset(list(state.loaded.documents)[1:])


__all__ = ["SOURCE", "curve_key_span", "RulePages", "dependencies", "finding_range", "includes_of", "to_lsp"]
