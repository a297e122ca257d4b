"""The language server: `textDocument/documentSymbol` and `textDocument/foldingRange`."""

from __future__ import annotations

from lsprotocol import types

from .. import outline
from ..base import TargetcurvesServer
from ..positions import LineIndex


async def document_symbol(ls: TargetcurvesServer, params: types.DocumentSymbolParams) -> list[types.DocumentSymbol]:
    doc = ls.document(params.text_document.uri)
    state = await ls.linted(doc)
    return outline.symbols(state, LineIndex(state.text, ls.encoding))


async def folding_range(ls: TargetcurvesServer, params: types.FoldingRangeParams) -> list[types.FoldingRange]:
    doc = ls.document(params.text_document.uri)
    state = await ls.linted(doc)
    return outline.folding_ranges(state, LineIndex(state.text, ls.encoding))


def register(server: TargetcurvesServer) -> None:
    server.feature(types.TEXT_DOCUMENT_DOCUMENT_SYMBOL)(document_symbol)
    server.feature(types.TEXT_DOCUMENT_FOLDING_RANGE)(folding_range)
