"""The language server: `textDocument/completion`: behaviour and interpolation names, curve keys."""

from __future__ import annotations

from lsprotocol import types

from .. import completion
from ..base import TargetcurvesServer


def on_completion(ls: TargetcurvesServer, params: types.CompletionParams) -> types.CompletionList:
    doc, index = ls.state_for_request(params.text_document.uri)
    # the declared curve names (docs/schema.md) of the configuration of the last lint
    settings = doc.lint.settings if doc.lint is not None else None
    declared = settings.curves if settings is not None and settings.curves else None
    items = completion.complete(index, index.offset(params.position), declared)
    return types.CompletionList(is_incomplete=False, items=items)


def register(server: TargetcurvesServer) -> None:
    server.feature(
        types.TEXT_DOCUMENT_COMPLETION,
        types.CompletionOptions(trigger_characters=['"']),
    )(on_completion)
