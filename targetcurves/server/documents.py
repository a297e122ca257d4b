"""The server's view of one open document: its text and version, and what linting it found.

Linting goes through the lint engine's in-process API for text (`engine.check_text`, what
`targetcurves lint --stdin-filename PATH -` runs): the same configuration (the closest
pyproject.toml / targetcurves.toml above the file), the same selection, per-file-ignores,
severities, noqa comments and include roots. The `Loaded` it returns (syntax tree and data
model, includes spliced) also serves hover, symbols, folding and definition, so one parse per
version answers everything.
"""

from __future__ import annotations

import asyncio
import os
import traceback
from dataclasses import dataclass, field
from urllib.parse import unquote, urlparse

from lsprotocol import types

from ..data.loader import Loaded
from ..lint import suppressions_file
from ..lint.config import ConfigError, ConfigResolver, Settings
from ..lint.engine import check_text
from ..lint.findings import Finding
from ..rules.plugins import PluginError
from ..settings.files import is_excluded
from ..text.syntax import Document
from .positions import UTF16, EditableText, LineIndex, encoding_name

BOM = "\ufeff"
#: the name findings carry for a document that is not a file (as `lint -` names standard input)
UNTITLED = "-"


def uri_to_path(uri: str) -> str | None:
    """The local path of a `file:` URI; None for any other scheme (an unsaved buffer)."""
    parsed = urlparse(uri)
    if parsed.scheme != "file":
        return None
    path = unquote(parsed.path)
    if os.name == "nt" and path.startswith("/") and len(path) > 2 and path[2] == ":":
        path = path[1:]
    return os.path.normpath(path)


@dataclass
class LintSettings:
    """What the client's settings add to the configuration files (all optional)."""

    #: a configuration file for every document (`lint --config`)
    config: str | None = None
    #: read no configuration file (`lint --isolated`)
    isolated: bool = False
    #: select / extend-select / ignore, as on the command line (kebab-case keys)
    overrides: dict[str, list[str]] = field(default_factory=dict)
    #: offer and apply unsafe fixes in "fix all" (quick fixes always show them, marked)
    unsafe_fixes: bool = False

    def resolver(self) -> ConfigResolver:
        """A resolver made afresh: a configuration file edited since is read again."""
        return ConfigResolver(config=self.config, isolated=self.isolated, overrides=self.overrides)


@dataclass
class LintState:
    """What linting one version of a document found."""

    version: int | None
    text: str
    #: the findings, exactly those of `targetcurves lint` (positions: offsets into `body`)
    findings: list[Finding]
    loaded: Loaded | None
    settings: Settings | None
    #: a configuration that cannot be used, or a failure of our own code, in words
    problem: str | None = None
    excluded: bool = False
    #: what requests worked out from this version (the curves and their keys, ...), kept
    cache: dict[str, object] = field(default_factory=dict)

    @property
    def bom(self) -> int:
        """1 when the client's text starts with a byte-order mark: library offsets, which never
        count it, are one less than offsets into `text`."""
        return 1 if self.text.startswith(BOM) else 0

    @property
    def body(self) -> str:
        return self.text[self.bom :]

    @property
    def document(self) -> Document | None:
        """The syntax tree of the document itself (None when it does not parse)."""
        if self.loaded is None:
            return None
        return next(iter(self.loaded.documents.values()), None)


class OpenDocument:
    """One document the client has open."""

    def __init__(self, uri: str, text: str, version: int | None, language_id: str = ""):
        self.uri = uri
        self.path = uri_to_path(uri)
        #: the text as the client edits it (incremental changes cost the edit, not the text)
        self.editable = EditableText(text)
        self.version = version
        self.language_id = language_id
        self.lint: LintState | None = None
        #: real paths of the files this document includes (directly or not), at its last lint
        self.dependencies: frozenset[str] = frozenset()
        #: (version, text, future) of a lint under way
        self.running: tuple[int | None, str, asyncio.Future[LintState]] | None = None
        self._index: LineIndex | None = None

    @property
    def lint_path(self) -> str:
        return self.path if self.path is not None else UNTITLED

    @property
    def text(self) -> str:
        return self.editable.text

    def update(self, text: str, version: int | None) -> None:
        """The whole new text (a change without a range)."""
        self.editable, self.version, self._index = EditableText(text), version, None

    def edit(self, start: types.Position, end: types.Position, new: str, encoding: str) -> None:
        """One incremental change of the client, its range in the negotiated encoding."""
        first, last = self.editable.offset(start, encoding), self.editable.offset(end, encoding)
        self.editable.edit(first, last, new)
        self._index = None

    def index(self, encoding: str = UTF16) -> LineIndex:
        if self._index is None or self._index.encoding != encoding_name(encoding) or self._index.text is not self.text:
            self._index = LineIndex(self.text, encoding)
        return self._index

    def current_lint(self) -> LintState | None:
        """The lint of the current version, if it was linted."""
        state = self.lint
        return state if state is not None and state.version == self.version and state.text is self.text else None


def lint_document(text: str, path: str, version: int | None, options: LintSettings) -> LintState:
    """Lint a document's text as the file at `path`. Never raises: a configuration that cannot
    be used, or a bug, is the state's `problem`."""
    body = text[1:] if text.startswith(BOM) else text
    try:
        resolver = options.resolver()
        settings = resolver.for_file(path) if path != UNTITLED else resolver.for_folder(resolver.cwd)
    except ConfigError as error:
        return LintState(version, text, [], None, None, problem=f"configuration error: {error}")
    except PluginError as error:  # as `lint`: never a lint without the rules the user installed
        return LintState(version, text, [], None, None, problem=f"rule plugin error: {error}")
    if path != UNTITLED and settings.force_exclude and is_excluded(os.path.abspath(path), settings):
        # as `lint --stdin-filename PATH` with force-exclude: an excluded file is not linted
        return LintState(version, text, [], None, settings, excluded=True)
    try:
        # the suppressions file that `targetcurves lint` reads (docs/lint.md#suppressions-file)
        recorded = suppressions_file.for_file(settings.config, path) if path != UNTITLED else None
    except suppressions_file.SuppressionsError as error:
        return LintState(version, text, [], None, settings, problem=f"configuration error: {error}")
    try:
        checked = check_text(body, path, settings, recorded=recorded)
    except PluginError as error:
        return LintState(version, text, [], None, settings, problem=f"rule plugin error: {error}")
    except Exception as error:  # a bug of ours: loud, and the server goes on
        detail = traceback.format_exc() if os.environ.get("TARGETCURVES_DEBUG") else f"{type(error).__name__}: {error}"
        return LintState(version, text, [], None, settings, problem=f"internal error while linting {path}: {detail}")
    return LintState(version, text, list(checked.findings), checked.loaded, settings)


def same_file(a: str, b: str) -> bool:
    return a == b or os.path.realpath(a) == os.path.realpath(b)
