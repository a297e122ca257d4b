"""The language server's handlers, one module per request family (as ruff's
`crates/ruff_server/src/server/api/requests/`): each has `register(server)`, which declares its
handlers on the server. `FAMILIES` is the order they are registered in."""

from __future__ import annotations

from ..base import TargetcurvesServer
from . import (
    code_action,
    completion,
    definition,
    diagnostic,
    format,
    hover,
    inlay_hint,
    lifecycle,
    semantic_tokens,
    symbols,
    sync,
)

FAMILIES = (
    lifecycle,
    sync,
    diagnostic,
    code_action,
    format,
    hover,
    inlay_hint,
    semantic_tokens,
    symbols,
    definition,
    completion,
)


def register_all(server: TargetcurvesServer) -> None:
    for family in FAMILIES:
        family.register(server)
