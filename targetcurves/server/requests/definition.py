"""The language server: `textDocument/definition`: go to the file an include loads."""

from __future__ import annotations

from lsprotocol import types

from .. import outline
from ..base import TargetcurvesServer
from ..diagnostics import path_uri
from ..positions import LineIndex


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


def register(server: TargetcurvesServer) -> None:
    server.feature(types.TEXT_DOCUMENT_DEFINITION)(definition)
