"""The language server: the text synchronisation notifications: open, change, save, close, watched files, settings."""

from __future__ import annotations

import os

from lsprotocol import types

from ..base import CONFIG_FILES, TargetcurvesServer
from ..documents import OpenDocument


def did_open(ls: TargetcurvesServer, params: types.DidOpenTextDocumentParams) -> None:
    item = params.text_document
    doc = ls.open[item.uri] = OpenDocument(item.uri, item.text, item.version, item.language_id)
    ls.schedule(doc, 0)


def did_change(ls: TargetcurvesServer, params: types.DidChangeTextDocumentParams) -> None:
    doc = ls.open.get(params.text_document.uri)
    if doc is None:
        ls.log(f"a change to {params.text_document.uri}, which is not open: ignored", types.MessageType.Warning)
        return
    ls.change(doc, params)
    ls.schedule(doc, ls.debounce)


def did_save(ls: TargetcurvesServer, params: types.DidSaveTextDocumentParams) -> None:
    doc = ls.document(params.text_document.uri)
    ls.schedule(doc, 0)
    if doc.path is not None:
        ls.recheck_dependents([doc.path], everything=os.path.basename(doc.path) in CONFIG_FILES)


def did_close(ls: TargetcurvesServer, params: types.DidCloseTextDocumentParams) -> None:
    uri = params.text_document.uri
    ls.open.pop(uri, None)
    pending = ls._pending.pop(uri, None)
    if pending is not None:
        pending.cancel()
    if not ls.pull:
        ls.text_document_publish_diagnostics(types.PublishDiagnosticsParams(uri=uri, diagnostics=[]))


def did_change_watched_files(ls: TargetcurvesServer, params: types.DidChangeWatchedFilesParams) -> None:
    from ..documents import uri_to_path

    paths = [p for p in (uri_to_path(change.uri) for change in params.changes) if p is not None]
    ls.recheck_dependents(paths, everything=any(os.path.basename(p) in CONFIG_FILES for p in paths))


def did_change_configuration(ls: TargetcurvesServer, params: types.DidChangeConfigurationParams) -> None:
    ls.apply_settings(params.settings)
    ls.recheck_dependents([], everything=True)


def register(server: TargetcurvesServer) -> None:
    server.feature(types.TEXT_DOCUMENT_DID_OPEN)(did_open)
    server.feature(types.TEXT_DOCUMENT_DID_CHANGE)(did_change)
    server.feature(types.TEXT_DOCUMENT_DID_SAVE)(did_save)
    server.feature(types.TEXT_DOCUMENT_DID_CLOSE)(did_close)
    server.feature(types.WORKSPACE_DID_CHANGE_WATCHED_FILES)(did_change_watched_files)
    server.feature(types.WORKSPACE_DID_CHANGE_CONFIGURATION)(did_change_configuration)
