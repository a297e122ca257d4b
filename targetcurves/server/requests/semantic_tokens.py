"""The language server: `textDocument/semanticTokens/full` and `/range`."""

from __future__ import annotations

from lsprotocol import types

from .. import tokens
from ..base import TargetcurvesServer
from ..positions import LineIndex


async def semantic_tokens_full(ls: TargetcurvesServer, params: types.SemanticTokensParams) -> types.SemanticTokens:
    doc = ls.document(params.text_document.uri)
    state = await ls.linted(doc)
    return types.SemanticTokens(data=tokens.semantic_tokens(state, LineIndex(state.text, ls.encoding)))


async def semantic_tokens_range(
    ls: TargetcurvesServer, params: types.SemanticTokensRangeParams
) -> types.SemanticTokens:
    doc = ls.document(params.text_document.uri)
    state = await ls.linted(doc)
    return types.SemanticTokens(data=tokens.semantic_tokens(state, LineIndex(state.text, ls.encoding), params.range))


def register(server: TargetcurvesServer) -> None:
    server.feature(types.TEXT_DOCUMENT_SEMANTIC_TOKENS_FULL, tokens.LEGEND)(semantic_tokens_full)
    server.feature(types.TEXT_DOCUMENT_SEMANTIC_TOKENS_RANGE, tokens.LEGEND)(semantic_tokens_range)
