"""The language server: `textDocument/hover`: curves, names, noqa codes, include paths."""

from __future__ import annotations

import asyncio

from lsprotocol import types

from .. import hover, outline
from ..base import TargetcurvesServer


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
            target, why = outline.include_resolved(state, include, doc.lint_path)
            text = f"include → `{target}`" if target else f"include: {why}"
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


def register(server: TargetcurvesServer) -> None:
    server.feature(types.TEXT_DOCUMENT_HOVER)(on_hover)
