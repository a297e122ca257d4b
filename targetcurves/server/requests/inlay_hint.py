"""The language server: `textDocument/inlayHint`: a curve's points and ranges after its key."""

from __future__ import annotations

import asyncio

from lsprotocol import types

from .. import hover
from ..base import TargetcurvesServer
from ..positions import LineIndex

#: at most this many inlay hints in one answer (a screen shows far fewer)
MAX_INLAY_HINTS = 500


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


def register(server: TargetcurvesServer) -> None:
    server.feature(types.TEXT_DOCUMENT_INLAY_HINT)(inlay_hint)
