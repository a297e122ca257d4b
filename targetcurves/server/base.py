"""The language server's state and its guards: the open documents, their lints, the settings,
and what stands between the client's bytes and the handlers (server/requests/, one module per
request family, as ruff's `ruff_server/src/server/api/requests/`).

Each handler finds the document, makes sure the current version is linted (one lint per
version serves diagnostics, actions, hover, symbols and folding), and hands over to the module
that answers. Lints run one at a time on a worker thread, so that the server keeps answering
while a big file is checked; a result for a version that is no longer current is dropped, and a
document has at most one lint under way: typing during a lint queues nothing, the newest text
is linted when it ends (docs/editors.md, "Typing").

Guards (docs/editors.md, "Robustness"): a message longer than MAX_MESSAGE_BYTES is skipped
unread (`Content-Length: 99999999999999999999` does not end the server); a request whose
parameters are not valid (a negative position) is answered InvalidParams; a request before
`initialize` is answered ServerNotInitialized (-32002); a document asked about that is not open
is read through the one reader (a FIFO or a device is refused, never read).
"""

from __future__ import annotations

import asyncio
import contextlib
import os
import re
from concurrent.futures import ThreadPoolExecutor
from typing import Any

from lsprotocol import types
from lsprotocol.types import ResponseError
from pygls.exceptions import JsonRpcException, JsonRpcServerNotInitialized
from pygls.io_ import StdinAsyncReader
from pygls.lsp.server import LanguageServer
from pygls.protocol import JsonRPCNotification, LanguageServerProtocol, lsp_method

from .. import __version__
from ..core.reading import read_text
from ..core.source import DecodeError
from .diagnostics import RulePages, dependencies, to_lsp
from .documents import LintSettings, LintState, OpenDocument, lint_document, uri_to_path
from .positions import UTF16, LineIndex, encoding_name

NAME = "targetcurves"
CONFIG_FILES = ("pyproject.toml", "targetcurves.toml")
#: how long typing must pause before the buffer is linted again (seconds)
DEFAULT_DEBOUNCE = 0.15
#: the custom request that reports the server's state (tests read its modules from it)
STATUS_REQUEST = "targetcurves/status"
#: what the server asks clients that can to watch for it
WATCHED = (*CONFIG_FILES, "*.graphics", "*.particles", "*.curve", "*.curves")


#: the longest message read (a document is at most 128 MiB, six bytes a character escaped)
MAX_MESSAGE_BYTES = 1 << 30
#: methods that may come before `initialize`
_BEFORE_INITIALIZE = frozenset({types.INITIALIZE, types.EXIT})
_HEADER = re.compile(rb"[A-Za-z-]+:[^\r\n]*\r?\n")
_CONTENT_LENGTH = b"Content-Length:"


#: LSP's RequestFailed: a request that was valid but could not be answered
REQUEST_FAILED = -32803


def _unreadable(error: Exception) -> str:
    from ..core.reading import why

    if isinstance(error, DecodeError):
        return error.message
    return why(error)  # type: ignore[arg-type]


class Protocol(LanguageServerProtocol):
    initialize_seen = False

    @lsp_method(types.TEXT_DOCUMENT_DID_OPEN)
    def lsp_text_document__did_open(self, params: types.DidOpenTextDocumentParams) -> Any:
        # the open documents are the server's own (`TargetcurvesServer.open`): pygls keeps no
        # second copy, which it would split into lines again on every keystroke
        handler = self.fm.features.get(types.TEXT_DOCUMENT_DID_OPEN)
        if handler is not None:
            yield handler, (params,), None

    @lsp_method(types.TEXT_DOCUMENT_DID_CHANGE)
    def lsp_text_document__did_change(self, params: types.DidChangeTextDocumentParams) -> Any:
        handler = self.fm.features.get(types.TEXT_DOCUMENT_DID_CHANGE)
        if handler is not None:
            yield handler, (params,), None

    @lsp_method(types.TEXT_DOCUMENT_DID_CLOSE)
    def lsp_text_document__did_close(self, params: types.DidCloseTextDocumentParams) -> Any:
        handler = self.fm.features.get(types.TEXT_DOCUMENT_DID_CLOSE)
        if handler is not None:
            yield handler, (params,), None

    def structure_message(self, data: dict[str, Any]) -> Any:
        """A message from the client, or (answered here) a refusal: parameters that are not
        valid are InvalidParams with the request's id (pygls would answer nothing), and a
        request before `initialize` is ServerNotInitialized."""
        if "jsonrpc" not in data:
            return data  # an inner object: pygls structures the message as a whole
        method = data.get("method")
        if method == types.INITIALIZE:
            self.initialize_seen = True
        elif isinstance(method, str) and not self.initialize_seen and method not in _BEFORE_INITIALIZE:
            if "id" in data:
                return self._refuse(data, JsonRpcServerNotInitialized(f"{method} before initialize"))
            return self._ignored()
        try:
            return super().structure_message(data)
        except JsonRpcException as error:
            if "id" in data and isinstance(method, str):
                detail = error.__cause__ if error.__cause__ is not None else error
                return self._refuse(data, type(error)(f"{method}: {_validation_words(detail)}"))
            raise

    def _refuse(self, data: dict[str, Any], error: JsonRpcException) -> Any:
        self._send_response(data["id"], error=ResponseError(code=error.code, message=error.message))
        return self._ignored()

    def _ignored(self) -> Any:
        """A message that does nothing (a `$/` notification nobody handles)."""
        return JsonRPCNotification(method="$/targetcurves/refused", jsonrpc=self.VERSION, params=None)


def _validation_words(error: BaseException) -> str:
    """What cattrs found wrong in the parameters, in one line (`line: must be >= 0`)."""
    if isinstance(error, ExceptionGroup):
        notes = [note for note in getattr(error, "__notes__", [])]
        inner = [_validation_words(e) for e in error.exceptions]
        return "; ".join(inner or notes) or "invalid parameters"
    notes = getattr(error, "__notes__", [])
    return f"{' '.join(notes)}: {error}".strip(": ") if notes else str(error) or "invalid parameters"


class GuardedReader(StdinAsyncReader):
    """The server's standard input, as pygls reads it, with the two guards pygls lacks: a
    `Content-Length` larger than MAX_MESSAGE_BYTES is skipped (the body is not read: it may not
    exist) and the stream finds its footing again at the next `Content-Length` header."""

    def __init__(self, stdin: Any, executor: Any, warn: Any) -> None:
        super().__init__(stdin, executor)
        self.warn = warn

    async def readline(self) -> bytes:
        line = await super().readline()
        if line.strip() and not _HEADER.fullmatch(line) and _CONTENT_LENGTH in line:
            return line[line.index(_CONTENT_LENGTH) :]  # a body that was not read, then a header
        return line

    async def readexactly(self, n: int) -> bytes:
        if n > MAX_MESSAGE_BYTES:
            self.warn(f"a message of {n:,} bytes, more than the {MAX_MESSAGE_BYTES:,} read at most: skipped")
            return b'{"jsonrpc": "2.0", "method": "$/targetcurves/skipped"}'
        return await super().readexactly(n)


class TargetcurvesServer(LanguageServer):
    def __init__(self) -> None:
        super().__init__(
            NAME, __version__, text_document_sync_kind=types.TextDocumentSyncKind.Incremental, protocol_cls=Protocol
        )
        self.open: dict[str, OpenDocument] = {}
        self.options = LintSettings()
        self.docs = RulePages()
        self.debounce = DEFAULT_DEBOUNCE
        #: the client pulls diagnostics (textDocument/diagnostic): no pushing then
        self.pull = False
        #: the client resolves code actions' edits lazily (codeAction/resolve)
        self.resolves_edits = False
        self.linter = ThreadPoolExecutor(max_workers=1, thread_name_prefix="lint")
        self._pending: dict[str, asyncio.Task[None]] = {}

    # ---- logging ----------------------------------------------------------------------------

    def log(self, message: str, level: types.MessageType = types.MessageType.Info) -> None:
        self.window_log_message(types.LogMessageParams(type=level, message=message))

    def tell(self, message: str, level: types.MessageType = types.MessageType.Warning) -> None:
        self.log(message, level)
        self.window_show_message(types.ShowMessageParams(type=level, message=message))

    # ---- settings ---------------------------------------------------------------------------

    def apply_settings(self, raw: Any) -> None:
        if not isinstance(raw, dict):
            return
        raw = raw.get("targetcurves", raw) if isinstance(raw.get("targetcurves"), dict) else raw
        overrides = {}
        for key, setting in (("select", "select"), ("extendSelect", "extend-select"), ("ignore", "ignore")):
            value = raw.get(key)
            if isinstance(value, list) and value:
                overrides[setting] = [str(v) for v in value]
        config = raw.get("config") or raw.get("configuration")
        self.options = LintSettings(
            config=str(config) if config else None,
            isolated=bool(raw.get("isolated", False)),
            overrides=overrides,
            unsafe_fixes=bool(raw.get("unsafeFixes", False)),
        )
        template = raw.get("ruleDocsUrl")
        if isinstance(template, str):
            problem = RulePages.problem(template) if template else None
            if problem is not None:  # said, and the diagnostics go on with the default pages
                self.tell(f"the setting ruleDocsUrl ({template!r}) is not used: {problem}")
                template = ""
            self.docs = RulePages(template or None)
        if isinstance(raw.get("debounce"), int | float):
            self.debounce = max(0.0, float(raw["debounce"]) / 1000)

    # ---- documents and lints ----------------------------------------------------------------

    @property
    def encoding(self) -> str:
        return encoding_name(self.workspace.position_encoding or UTF16)

    def document(self, uri: str) -> OpenDocument:
        """An open document; for one that is not open, its file as it is on disk, read by the
        one reader (a FIFO, a device or a file too large is refused unread: RequestFailed)."""
        doc = self.open.get(uri)
        if doc is None:
            path = uri_to_path(uri)
            if path is None:
                raise JsonRpcException(f"{uri} is not open, and not a file", code=REQUEST_FAILED)
            try:
                text = read_text(path)
            except (OSError, ValueError, DecodeError) as error:
                raise JsonRpcException(f"{uri} is not open: {_unreadable(error)}", code=REQUEST_FAILED) from None
            doc = OpenDocument(uri, text, None)
        return doc

    def change(self, doc: OpenDocument, params: types.DidChangeTextDocumentParams) -> None:
        """Apply the client's changes to our copy of the text, each range where it is (the cost
        of an edit is the edit, not the document: positions.EditableText). Lines end at LF, CRLF
        or CR only, as LSP says (not where `str.splitlines` splits: form feeds, U+2028)."""
        for change in params.content_changes:
            if isinstance(change, types.TextDocumentContentChangePartial):
                doc.edit(change.range.start, change.range.end, change.text, self.encoding)
            else:
                doc.update(change.text, None)
        doc.version = params.text_document.version

    async def linted(self, doc: OpenDocument) -> LintState:
        """The lint of the document's current version (linting it if need be). A document has
        at most one lint under way: one of an older text is waited for, then the newest text
        is linted (typing during a long lint queues nothing)."""
        while True:
            state = doc.current_lint()
            if state is not None:
                return state
            text, version = doc.text, doc.version
            running = doc.running
            if running is None:
                break
            if running[0] == version and running[1] is text:
                # a lint of this very text is under way (a debounced check, a hover): share it
                return await asyncio.shield(running[2])
            if running[2].done():
                # a lint of an older text finished, and its done-callback (`finished`, which
                # clears `doc.running`) is scheduled but has not run: awaiting a done future
                # does not yield, so yield once, or this loop would spin without letting it run
                await asyncio.sleep(0)
                if doc.running is running:
                    doc.running = None
                continue
            with contextlib.suppress(Exception):  # its own caller hears of its failure
                await asyncio.shield(running[2])
        loop = asyncio.get_running_loop()
        future = loop.run_in_executor(self.linter, lint_document, text, doc.lint_path, version, self.options)
        doc.running = (version, text, future)

        def finished(done: asyncio.Future[LintState]) -> None:
            # here, not in the caller: a caller cancelled by the next keystroke must not make
            # the lint under way look finished (the next one would queue behind it)
            if doc.running is not None and doc.running[2] is done:
                doc.running = None
            if done.cancelled() or done.exception() is not None:
                return
            state = done.result()
            if doc.text is text and doc.version == version:
                doc.lint = state
                doc.dependencies = dependencies(state)

        future.add_done_callback(finished)
        state = await asyncio.shield(future)
        if state.problem is not None:
            self.log(state.problem, types.MessageType.Error)
        return state

    def diagnostics_of(self, doc: OpenDocument, state: LintState) -> list[types.Diagnostic]:
        """The state's findings as LSP diagnostics (worked out once: code actions ask on every
        move of the cursor)."""
        key = f"lsp:{self.encoding}:{id(self.docs)}:{doc.uri}"
        found = state.cache.get(key)
        if not isinstance(found, list):
            found = state.cache[key] = to_lsp(
                state, doc.lint_path, doc.uri, LineIndex(state.text, self.encoding), self.docs
            )
        return found

    async def check(self, doc: OpenDocument) -> None:
        """Lint and (push model) publish; a lint overtaken by a newer version publishes nothing."""
        try:
            state = await self.linted(doc)
            if self.pull or state.version != doc.version or state.text is not doc.text:
                return
            self.text_document_publish_diagnostics(
                types.PublishDiagnosticsParams(
                    uri=doc.uri,
                    version=doc.version,
                    diagnostics=self.diagnostics_of(doc, state),
                )
            )
        except Exception as error:  # our bug: loud in the log, the server goes on
            self.log(
                f"internal error while checking {doc.uri}: {type(error).__name__}: {error}", types.MessageType.Error
            )

    def schedule(self, doc: OpenDocument, delay: float) -> None:
        pending = self._pending.pop(doc.uri, None)
        if pending is not None:
            pending.cancel()

        async def later() -> None:
            if delay:
                await asyncio.sleep(delay)
            await self.check(doc)

        self._pending[doc.uri] = asyncio.ensure_future(later())

    def recheck_dependents(self, paths: list[str], everything: bool = False) -> None:
        """Check again the open documents that include one of `paths` (all of them when a
        configuration file changed)."""
        reals = {os.path.realpath(p) for p in paths}
        for doc in list(self.open.values()):
            if everything or doc.dependencies & reals:
                doc.lint = doc.running = None
                self.schedule(doc, 0)
        if self.pull:
            self.workspace_diagnostic_refresh(None)

    def state_for_request(self, uri: str) -> tuple[OpenDocument, LineIndex]:
        doc = self.document(uri)
        return doc, doc.index(self.encoding)
