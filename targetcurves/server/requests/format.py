"""The language server: `textDocument/formatting` and `textDocument/rangeFormatting`."""

from __future__ import annotations

from lsprotocol import types

from ..base import TargetcurvesServer
from ..changes import text_edits
from ..formatting import NotFormatted, formatted, formatted_range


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


def register(server: TargetcurvesServer) -> None:
    server.feature(types.TEXT_DOCUMENT_FORMATTING)(formatting)
    server.feature(types.TEXT_DOCUMENT_RANGE_FORMATTING)(range_formatting)
