"""The language server: pygls wiring over the modules of this package.

Each handler finds the document, makes sure the current version is linted (one lint per
version serves diagnostics, actions, hover, symbols and folding), and hands over to the module
that answers. Lints run one at a time on a worker thread, so that the server keeps answering
while a big file is checked; a result for a version that is no longer current is dropped.
"""

from __future__ import annotations

import asyncio
import copy
import gc
import os
import sys
from concurrent.futures import ThreadPoolExecutor
from typing import Any

from lsprotocol import types
from pygls.exceptions import JsonRpcContentModified
from pygls.lsp.server import LanguageServer
from pygls.protocol import LanguageServerProtocol, lsp_method

from .. import __version__
from . import actions, completion, hover, outline, tokens
from .changes import text_edits
from .diagnostics import RulePages, dependencies, finding_range, path_uri, to_lsp
from .documents import LintSettings, LintState, OpenDocument, lint_document, same_file
from .formatting import NotFormatted, formatted, formatted_range
from .positions import UTF16, LineIndex, encoding_name

NAME = "targetcurves"
CONFIG_FILES = ("pyproject.toml", "targetcurves.toml")
#: how long typing must pause before the buffer is linted again (seconds)
DEFAULT_DEBOUNCE = 0.15
#: the custom request that reports the server's state (tests read its modules from it)
STATUS_REQUEST = "targetcurves/status"
#: what the server asks clients that can to watch for it
WATCHED = (*CONFIG_FILES, "*.graphics", "*.particles", "*.curve", "*.curves")


class Protocol(LanguageServerProtocol):
    @lsp_method(types.TEXT_DOCUMENT_DID_CHANGE)
    def lsp_text_document__did_change(self, params: types.DidChangeTextDocumentParams) -> Any:
        # pygls keeps a copy of the text too, and moves the ranges it is given while applying
        # them (to its own idea of lines): it gets a copy, our handler the ranges as sent
        for change in copy.deepcopy(params.content_changes):
            self.workspace.update_text_document(params.text_document, change)
        handler = self.fm.features.get(types.TEXT_DOCUMENT_DID_CHANGE)
        if handler is not None:
            yield handler, (params,), None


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
        if isinstance(raw.get("ruleDocsUrl"), str):
            self.docs = RulePages(raw["ruleDocsUrl"] or None)
        if isinstance(raw.get("debounce"), int | float):
            self.debounce = max(0.0, float(raw["debounce"]) / 1000)

    # ---- documents and lints ----------------------------------------------------------------

    @property
    def encoding(self) -> str:
        return encoding_name(self.workspace.position_encoding or UTF16)

    def document(self, uri: str) -> OpenDocument:
        """An open document; for one that is not open, its file as it is on disk."""
        doc = self.open.get(uri)
        if doc is None:
            text_document = self.workspace.get_text_document(uri)
            doc = OpenDocument(uri, text_document.source, text_document.version)
        return doc

    def change(self, doc: OpenDocument, params: types.DidChangeTextDocumentParams) -> None:
        """Apply the client's changes to our copy of the text. Ranges are found with our own
        line index: lines end at LF, CRLF or CR only, as LSP says (pygls's copy splits lines
        where Python's `str.splitlines` does, at form feeds and U+2028 too)."""
        text = doc.text
        for change in params.content_changes:
            if isinstance(change, types.TextDocumentContentChangePartial):
                index = LineIndex(text, self.encoding)
                start, end = index.offset(change.range.start), index.offset(change.range.end)
                text = text[:start] + change.text + text[max(start, end) :]
            else:
                text = change.text
        doc.update(text, params.text_document.version)

    async def linted(self, doc: OpenDocument) -> LintState:
        """The lint of the document's current version (linting it if need be)."""
        state = doc.current_lint()
        if state is not None:
            return state
        text, version = doc.text, doc.version
        running = doc.running
        if running is not None and running[0] == version and running[1] is text:
            # a lint of this very text is under way (a debounced check, a hover): share it
            return await asyncio.shield(running[2])
        loop = asyncio.get_running_loop()
        future = loop.run_in_executor(self.linter, lint_document, text, doc.lint_path, version, self.options)
        doc.running = (version, text, future)
        try:
            state = await asyncio.shield(future)
        finally:
            if doc.running is not None and doc.running[2] is future:
                doc.running = None
        if doc.text is text and doc.version == version:
            doc.lint = state
            doc.dependencies = dependencies(state)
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


server = TargetcurvesServer()


# ---- life cycle -----------------------------------------------------------------------------


@server.feature(types.INITIALIZE)
def initialize(ls: TargetcurvesServer, params: types.InitializeParams) -> None:
    ls.apply_settings(params.initialization_options)
    text = params.capabilities.text_document
    ls.pull = bool(text is not None and text.diagnostic is not None)
    code_action = text.code_action if text is not None else None
    resolve = code_action.resolve_support if code_action is not None else None
    ls.resolves_edits = bool(resolve is not None and "edit" in resolve.properties)


@server.feature(types.INITIALIZED)
async def initialized(ls: TargetcurvesServer, params: types.InitializedParams) -> None:
    ls.log(
        f"targetcurves {__version__} language server ready (positions in {ls.encoding}, "
        f"diagnostics {'pulled' if ls.pull else 'pushed'})"
    )
    workspace = ls.client_capabilities.workspace
    watched = workspace.did_change_watched_files if workspace is not None else None
    if watched is not None and watched.dynamic_registration:
        # configuration files and the files documents include change outside the editor
        watchers = [types.FileSystemWatcher(glob_pattern=f"**/{pattern}") for pattern in WATCHED]
        registration = types.Registration(
            id="targetcurves-watched-files",
            method=types.WORKSPACE_DID_CHANGE_WATCHED_FILES,
            register_options=types.DidChangeWatchedFilesRegistrationOptions(watchers=watchers),
        )
        try:
            await ls.client_register_capability_async(types.RegistrationParams(registrations=[registration]))
        except Exception as error:  # the client refused: it watches what it watches
            ls.log(f"could not register file watching: {error}", types.MessageType.Warning)
            return
        ls.log("watching configuration and included files for changes")


@server.feature(types.SHUTDOWN)
def shutdown(ls: TargetcurvesServer, params: None) -> None:
    for task in ls._pending.values():
        task.cancel()
    ls.linter.shutdown(wait=False, cancel_futures=True)
    ls.log("targetcurves language server shutting down")


@server.feature(STATUS_REQUEST)
def status(ls: TargetcurvesServer, params: Any) -> dict[str, Any]:
    return {
        "version": __version__,
        "positionEncoding": ls.encoding,
        "pull": ls.pull,
        "open": sorted(ls.open),
        "modules": sorted({name.split(".")[0] for name in sys.modules}),
    }


# ---- text synchronisation -------------------------------------------------------------------


@server.feature(types.TEXT_DOCUMENT_DID_OPEN)
def did_open(ls: TargetcurvesServer, params: types.DidOpenTextDocumentParams) -> None:
    item = params.text_document
    doc = ls.open[item.uri] = OpenDocument(item.uri, item.text, item.version, item.language_id)
    ls.schedule(doc, 0)


@server.feature(types.TEXT_DOCUMENT_DID_CHANGE)
def did_change(ls: TargetcurvesServer, params: types.DidChangeTextDocumentParams) -> None:
    doc = ls.open.get(params.text_document.uri)
    if doc is None:
        ls.log(f"a change to {params.text_document.uri}, which is not open: ignored", types.MessageType.Warning)
        return
    ls.change(doc, params)
    ls.schedule(doc, ls.debounce)


@server.feature(types.TEXT_DOCUMENT_DID_SAVE)
def did_save(ls: TargetcurvesServer, params: types.DidSaveTextDocumentParams) -> None:
    doc = ls.document(params.text_document.uri)
    ls.schedule(doc, 0)
    if doc.path is not None:
        ls.recheck_dependents([doc.path], everything=os.path.basename(doc.path) in CONFIG_FILES)


@server.feature(types.TEXT_DOCUMENT_DID_CLOSE)
def did_close(ls: TargetcurvesServer, params: types.DidCloseTextDocumentParams) -> None:
    uri = params.text_document.uri
    ls.open.pop(uri, None)
    pending = ls._pending.pop(uri, None)
    if pending is not None:
        pending.cancel()
    if not ls.pull:
        ls.text_document_publish_diagnostics(types.PublishDiagnosticsParams(uri=uri, diagnostics=[]))


@server.feature(types.WORKSPACE_DID_CHANGE_WATCHED_FILES)
def did_change_watched_files(ls: TargetcurvesServer, params: types.DidChangeWatchedFilesParams) -> None:
    from .documents import uri_to_path

    paths = [p for p in (uri_to_path(change.uri) for change in params.changes) if p is not None]
    ls.recheck_dependents(paths, everything=any(os.path.basename(p) in CONFIG_FILES for p in paths))


@server.feature(types.WORKSPACE_DID_CHANGE_CONFIGURATION)
def did_change_configuration(ls: TargetcurvesServer, params: types.DidChangeConfigurationParams) -> None:
    ls.apply_settings(params.settings)
    ls.recheck_dependents([], everything=True)


# ---- diagnostics, pulled --------------------------------------------------------------------


@server.feature(
    types.TEXT_DOCUMENT_DIAGNOSTIC,
    types.DiagnosticOptions(identifier=NAME, inter_file_dependencies=True, workspace_diagnostics=True),
)
async def document_diagnostic(
    ls: TargetcurvesServer, params: types.DocumentDiagnosticParams
) -> types.DocumentDiagnosticReport:
    doc = ls.document(params.text_document.uri)
    state = await ls.linted(doc)
    result_id = f"{doc.version}:{id(state)}"
    if params.previous_result_id == result_id:
        return types.RelatedUnchangedDocumentDiagnosticReport(result_id=result_id)
    return types.RelatedFullDocumentDiagnosticReport(items=ls.diagnostics_of(doc, state), result_id=result_id)


@server.feature(types.WORKSPACE_DIAGNOSTIC)
async def workspace_diagnostic(
    ls: TargetcurvesServer, params: types.WorkspaceDiagnosticParams
) -> types.WorkspaceDiagnosticReport:
    from .workspace import workspace_reports

    folders = [f.uri for f in ls.workspace.folders.values()] or (
        [ls.workspace.root_uri] if ls.workspace.root_uri else []
    )
    loop = asyncio.get_running_loop()
    open_paths = {doc.path for doc in ls.open.values() if doc.path}
    reports = await loop.run_in_executor(
        ls.linter, workspace_reports, folders, ls.options, ls.encoding, ls.docs, open_paths
    )
    return types.WorkspaceDiagnosticReport(items=reports)


# ---- code actions ---------------------------------------------------------------------------


def _overlaps(a: types.Range, b: types.Range) -> bool:
    def key(p: types.Position) -> tuple[int, int]:
        return p.line, p.character

    return key(a.start) <= key(b.end) and key(b.start) <= key(a.end)


@server.feature(
    types.TEXT_DOCUMENT_CODE_ACTION,
    types.CodeActionOptions(
        code_action_kinds=[types.CodeActionKind.QuickFix, types.CodeActionKind.SourceFixAll, actions.FIX_ALL_KIND],
        resolve_provider=True,
    ),
)
async def code_action(ls: TargetcurvesServer, params: types.CodeActionParams) -> list[types.CodeAction]:
    doc = ls.document(params.text_document.uri)
    state = await ls.linted(doc)
    if state.loaded is None:
        return []
    index = LineIndex(state.text, ls.encoding)
    only = params.context.only
    lsp_diagnostics = ls.diagnostics_of(doc, state)

    def wanted(kind: str) -> bool:
        return only is None or any(kind == k or kind.startswith(f"{k}.") for k in only)

    found: list[types.CodeAction] = []
    if wanted(types.CodeActionKind.QuickFix):
        for number, finding in enumerate(state.findings):
            if not same_file(finding.path, doc.lint_path):
                continue
            where = finding_range(finding, index, state.bom)
            if not _overlaps(where, params.range):
                continue
            diagnostic = lsp_diagnostics[number]
            if finding.fix is not None:
                unsafe = finding.fix.applicability != "safe"
                found.append(
                    types.CodeAction(
                        title=f"{finding.fix.message}{' (unsafe)' if unsafe else ''}",
                        kind=types.CodeActionKind.QuickFix,
                        diagnostics=[diagnostic],
                        is_preferred=not unsafe,
                        data={"uri": doc.uri, "version": doc.version, "action": "fix", "finding": number},
                    )
                )
            if finding.code not in actions.UNSILENCEABLE:
                found.append(
                    types.CodeAction(
                        title=f"Silence {finding.code} with `-- noqa: {finding.code}`",
                        kind=types.CodeActionKind.QuickFix,
                        diagnostics=[diagnostic],
                        data={"uri": doc.uri, "version": doc.version, "action": "noqa", "finding": number},
                    )
                )
    fixable = any(
        f.fix is not None and f.fix.applies(ls.options.unsafe_fixes) and same_file(f.path, doc.lint_path)
        for f in state.findings
    )
    if fixable:
        for kind in (types.CodeActionKind.SourceFixAll, actions.FIX_ALL_KIND, types.CodeActionKind.QuickFix):
            if wanted(kind) and (kind != types.CodeActionKind.QuickFix or found):
                found.append(
                    types.CodeAction(
                        title=actions.FIX_ALL_TITLE,
                        kind=actions.FIX_ALL_KIND
                        if kind != types.CodeActionKind.QuickFix
                        else types.CodeActionKind.QuickFix,
                        data={"uri": doc.uri, "version": doc.version, "action": "fixAll"},
                    )
                )
                break
    if not ls.resolves_edits:
        resolved = []
        for action in found:
            done = await _resolve(ls, action)
            if done.edit is not None:
                resolved.append(done)
        return resolved
    return found


@server.feature(types.CODE_ACTION_RESOLVE)
async def code_action_resolve(ls: TargetcurvesServer, action: types.CodeAction) -> types.CodeAction:
    return await _resolve(ls, action)


async def _resolve(ls: TargetcurvesServer, action: types.CodeAction) -> types.CodeAction:
    data = action.data if isinstance(action.data, dict) else {}
    uri = data.get("uri")
    if uri not in ls.open:
        return action
    doc = ls.document(uri)
    if data.get("version") != doc.version:
        raise JsonRpcContentModified(
            f"{uri} changed since the action was offered (version {data.get('version')}, now {doc.version})"
        )
    state = await ls.linted(doc)
    path = doc.lint_path
    index = LineIndex(state.text, ls.encoding)
    try:
        kind = data.get("action")
        if kind == "fixAll":
            change = actions.fix_all_change(state, path, ls.options.unsafe_fixes)
            if change is None:
                return action
            for message in change.messages:
                ls.log(message, types.MessageType.Warning)
            edits = text_edits(index, state.body, change.text, state.bom)
        else:
            finding = state.findings[int(data.get("finding", -1))]
            change = (actions.fix_change if kind == "fix" else actions.noqa_change)(state, path, finding)
            edits = [
                types.TextEdit(range=index.range(e.start + state.bom, e.end + state.bom), new_text=e.text)
                for e in change.edits
            ]
    except actions.Refused as refusal:
        ls.tell(f"{action.title}: not applied, {refusal}")
        return action
    except (IndexError, ValueError):
        return action
    action.edit = types.WorkspaceEdit(
        document_changes=[
            types.TextDocumentEdit(
                text_document=types.OptionalVersionedTextDocumentIdentifier(uri=uri, version=doc.version),
                edits=edits,
            )
        ]
    )
    return action


# ---- formatting -----------------------------------------------------------------------------


@server.feature(types.TEXT_DOCUMENT_FORMATTING)
def formatting(ls: TargetcurvesServer, params: types.DocumentFormattingParams) -> list[types.TextEdit] | None:
    doc, index = ls.state_for_request(params.text_document.uri)
    shift = 1 if doc.text.startswith("\ufeff") else 0
    body = doc.text[shift:]
    try:
        result = formatted(body, doc.lint_path, ls.options)
    except NotFormatted as reason:
        ls.tell(str(reason))
        return None
    return text_edits(index, body, result.lstrip("\ufeff"), shift)


@server.feature(types.TEXT_DOCUMENT_RANGE_FORMATTING)
def range_formatting(
    ls: TargetcurvesServer, params: types.DocumentRangeFormattingParams
) -> list[types.TextEdit] | None:
    doc, index = ls.state_for_request(params.text_document.uri)
    shift = 1 if doc.text.startswith("\ufeff") else 0
    body = doc.text[shift:]
    last = params.range.end.line - (
        1 if params.range.end.character == 0 and params.range.end.line > params.range.start.line else 0
    )
    try:
        result = formatted_range(body, doc.lint_path, ls.options, params.range.start.line, last)
    except NotFormatted as reason:
        ls.tell(str(reason))
        return None
    return text_edits(index, body, result, shift)


# ---- hover, symbols, folding, definition, completion ----------------------------------------


@server.feature(types.TEXT_DOCUMENT_HOVER)
async def on_hover(ls: TargetcurvesServer, params: types.HoverParams) -> types.Hover | None:
    doc = ls.document(params.text_document.uri)
    index = doc.index(ls.encoding)
    offset = index.offset(params.position)
    line_start = index.line_starts[params.position.line] if params.position.line < index.line_count else len(doc.text)
    line = index.line_text(params.position.line) if params.position.line < index.line_count else ""
    column = offset - line_start

    def answer(markdown: str, start: int, end: int) -> types.Hover:
        return types.Hover(
            contents=types.MarkupContent(kind=types.MarkupKind.Markdown, value=markdown),
            range=index.range(line_start + start, line_start + end),
        )

    code = hover.noqa_code_at(line, column)
    if code is not None:
        return answer(hover.rule_hover(code[2]), code[0], code[1])
    string = hover.string_at(line, column)
    state = await ls.linted(doc)
    if string is not None:
        text = hover.name_hover(string[2], line[: string[0]])
        if text:
            return answer(text, string[0], string[1])
        include = outline.include_at(state, offset - state.bom)
        if include is not None:
            target = outline.include_target(state, include, doc.lint_path)
            text = (
                f"include → `{target}`" if target else "include: no such file beside this one or in the include roots"
            )
            return answer(text, string[0], string[1])
    for key in hover.curve_keys(state):
        if key.start + state.bom <= offset <= key.end + state.bom:
            loop = asyncio.get_running_loop()
            curves = state.settings.curves if state.settings is not None else None
            declaration = curves.for_path(key.path) if curves else None
            markdown = await loop.run_in_executor(None, hover.curve_hover, key, declaration)
            return types.Hover(
                contents=types.MarkupContent(kind=types.MarkupKind.Markdown, value=markdown),
                range=index.range(key.start + state.bom, key.end + state.bom),
            )
    return None


#: at most this many inlay hints in one answer (a screen shows far fewer)
MAX_INLAY_HINTS = 500


@server.feature(types.TEXT_DOCUMENT_INLAY_HINT)
async def inlay_hint(ls: TargetcurvesServer, params: types.InlayHintParams) -> list[types.InlayHint]:
    doc = ls.document(params.text_document.uri)
    state = await ls.linted(doc)
    index = LineIndex(state.text, ls.encoding)
    first, last = index.offset(params.range.start) - state.bom, index.offset(params.range.end) - state.bom
    keys = [key for key in hover.curve_keys(state) if first <= key.end <= last][:MAX_INLAY_HINTS]

    def hints() -> list[types.InlayHint]:
        found = []
        for key in keys:
            label = hover.inlay_label(key)
            if label is not None:
                found.append(
                    types.InlayHint(
                        position=index.position(key.end + state.bom),
                        label=label,
                        padding_left=True,
                        tooltip=f"the curve {key.path}",
                    )
                )
        return found

    return await asyncio.get_running_loop().run_in_executor(None, hints)


@server.feature(types.TEXT_DOCUMENT_SEMANTIC_TOKENS_FULL, tokens.LEGEND)
async def semantic_tokens_full(ls: TargetcurvesServer, params: types.SemanticTokensParams) -> types.SemanticTokens:
    doc = ls.document(params.text_document.uri)
    state = await ls.linted(doc)
    return types.SemanticTokens(data=tokens.semantic_tokens(state, LineIndex(state.text, ls.encoding)))


@server.feature(types.TEXT_DOCUMENT_SEMANTIC_TOKENS_RANGE, tokens.LEGEND)
async def semantic_tokens_range(
    ls: TargetcurvesServer, params: types.SemanticTokensRangeParams
) -> types.SemanticTokens:
    doc = ls.document(params.text_document.uri)
    state = await ls.linted(doc)
    return types.SemanticTokens(data=tokens.semantic_tokens(state, LineIndex(state.text, ls.encoding), params.range))


@server.feature(types.TEXT_DOCUMENT_DOCUMENT_SYMBOL)
async def document_symbol(ls: TargetcurvesServer, params: types.DocumentSymbolParams) -> list[types.DocumentSymbol]:
    doc = ls.document(params.text_document.uri)
    state = await ls.linted(doc)
    return outline.symbols(state, LineIndex(state.text, ls.encoding))


@server.feature(types.TEXT_DOCUMENT_FOLDING_RANGE)
async def folding_range(ls: TargetcurvesServer, params: types.FoldingRangeParams) -> list[types.FoldingRange]:
    doc = ls.document(params.text_document.uri)
    state = await ls.linted(doc)
    return outline.folding_ranges(state, LineIndex(state.text, ls.encoding))


@server.feature(types.TEXT_DOCUMENT_DEFINITION)
async def definition(ls: TargetcurvesServer, params: types.DefinitionParams) -> types.Location | None:
    doc = ls.document(params.text_document.uri)
    state = await ls.linted(doc)
    index = LineIndex(state.text, ls.encoding)
    include = outline.include_at(state, index.offset(params.position) - state.bom)
    if include is None:
        return None
    target = outline.include_target(state, include, doc.lint_path)
    if target is None:
        return None
    start = types.Position(line=0, character=0)
    return types.Location(uri=path_uri(target), range=types.Range(start=start, end=start))


@server.feature(
    types.TEXT_DOCUMENT_COMPLETION,
    types.CompletionOptions(trigger_characters=['"']),
)
def on_completion(ls: TargetcurvesServer, params: types.CompletionParams) -> types.CompletionList:
    doc, index = ls.state_for_request(params.text_document.uri)
    # the declared curve names (docs/schema.md) of the configuration of the last lint
    settings = doc.lint.settings if doc.lint is not None else None
    declared = settings.curves if settings is not None and settings.curves else None
    items = completion.complete(index, index.offset(params.position), declared)
    return types.CompletionList(is_incomplete=False, items=items)


def serve(tcp: tuple[str, int] | None = None) -> None:
    # The thousands of classes of lsprotocol and pygls live as long as the server: out of the
    # collector's sight, a lint (which allocates a great deal) does not pay to scan them again.
    gc.freeze()
    if tcp is not None:
        server.start_tcp(*tcp)
    else:
        server.start_io()
