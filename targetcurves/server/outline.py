"""The document's outline (symbols), its folding ranges, and where an `include` leads.

All three read the syntax tree of the document itself (what is written there, not what its
includes bring in). A table whose numbers the lexer read as one token is not descended into:
its numbers are values, not symbols, and a 10 MB table of them must not cost a node each.
"""

from __future__ import annotations

import os

from lsprotocol import types

from ..data.loader import Loader
from ..text.syntax import Entry, Include, Keyed, Node, NumberTable, Positional, TableNode
from .diagnostics import includes_of
from .documents import LintState
from .positions import LineIndex

#: an outline longer than this is cut (an editor does not show more usefully)
MAX_SYMBOLS = 20000


def _children(table: TableNode) -> list[Entry]:
    return table.entries_after_head if table.head is not None else table.entries


def _members(table: TableNode) -> tuple[list[Entry], int]:
    """The entries to outline, and how many positional values come before them."""
    return table.entries_after_head, len(table.head.values) if table.head is not None else 0


def is_curve_node(table: TableNode) -> bool:
    return any(isinstance(e, Keyed) and e.key.value in ("input", "output") for e in _children(table))


def point_count(table: TableNode) -> int | None:
    for entry in _children(table):
        if isinstance(entry, Keyed) and entry.key.value == "input":
            value = entry.value
            if isinstance(value, NumberTable):
                return len(value.values)
            if isinstance(value, TableNode):
                return len(value.entries)
    return None


def _short(text: str, limit: int = 40) -> str:
    text = " ".join(text.split())
    return text if len(text) <= limit else text[: limit - 1] + "…"


def symbols(state: LintState, index: LineIndex) -> list[types.DocumentSymbol]:
    document = state.document
    if document is None:
        return []
    shift = state.bom
    budget = [MAX_SYMBOLS]

    def rng(node: Node) -> types.Range:
        return index.range(node.start + shift, node.end + shift)

    def walk(entries: list[Entry], position: int = 0) -> list[types.DocumentSymbol]:
        out = []
        for entry in entries:
            if budget[0] <= 0:
                break
            if isinstance(entry, Include):
                budget[0] -= 1
                out.append(
                    types.DocumentSymbol(
                        name=f"include {entry.path.value}",
                        kind=types.SymbolKind.File,
                        range=rng(entry),
                        selection_range=rng(entry.path),
                    )
                )
                continue
            selection: Node
            if isinstance(entry, Positional):
                position += 1
                name, selection = f"[{position}]", entry
            else:
                name, selection = str(entry.key.value), entry.key
            value = entry.value
            if isinstance(value, TableNode):
                budget[0] -= 1
                if is_curve_node(value):
                    count = point_count(value)
                    detail = f"curve, {count} point{'s' if count != 1 else ''}" if count is not None else "curve"
                    out.append(
                        types.DocumentSymbol(
                            name=name,
                            kind=types.SymbolKind.Function,
                            detail=detail,
                            range=rng(entry),
                            selection_range=rng(selection),
                            children=walk(*_members(value)),
                        )
                    )
                else:
                    out.append(
                        types.DocumentSymbol(
                            name=name,
                            kind=types.SymbolKind.Object,
                            range=rng(entry),
                            selection_range=rng(selection),
                            children=walk(*_members(value)),
                        )
                    )
            elif isinstance(entry, Keyed):
                budget[0] -= 1
                kind = types.SymbolKind.Array if isinstance(value, NumberTable) else types.SymbolKind.Property
                if isinstance(value, NumberTable):
                    detail = f"{len(value.values)} numbers" if not value.nested else f"{len(value.values)} rows"
                else:
                    detail = _short(value.text)
                out.append(
                    types.DocumentSymbol(
                        name=name,
                        kind=kind,
                        detail=detail,
                        range=rng(entry),
                        selection_range=rng(selection),
                    )
                )
        return out

    return walk(document.entries)


def folding_ranges(state: LintState, index: LineIndex) -> list[types.FoldingRange]:
    document = state.document
    if document is None:
        return []
    shift = state.bom
    out = []
    stack = [iter(document.entries)]
    while stack:
        entry = next(stack[-1], None)
        if entry is None:
            stack.pop()
            continue
        value = getattr(entry, "value", None)
        if isinstance(value, TableNode | NumberTable):
            first, last = index.line_of(value.start + shift), index.line_of(value.end + shift)
            if last > first:
                out.append(
                    types.FoldingRange(
                        start_line=first,
                        end_line=last - 1 if last - 1 > first else last,
                        kind=types.FoldingRangeKind.Region,
                    )
                )
            if isinstance(value, TableNode):
                stack.append(iter(_children(value)))
    for comment in document.comments:
        first, last = index.line_of(comment.start + shift), index.line_of(comment.end + shift)
        if last > first:
            out.append(types.FoldingRange(start_line=first, end_line=last, kind=types.FoldingRangeKind.Comment))
    return out


def include_at(state: LintState, offset: int) -> Include | None:
    """The `include` statement whose path string is under an offset (library offsets)."""
    document = state.document
    if document is None:
        return None
    for include in includes_of(document.entries):
        if include.path.start <= offset <= include.path.end:
            return include
    return None


def include_target(state: LintState, include: Include, path: str) -> str | None:
    """The file an `include` loads, resolved as the loader resolves it; None when not found."""
    return include_resolved(state, include, path)[0]


def include_resolved(state: LintState, include: Include, path: str) -> tuple[str | None, str]:
    """(the file an `include` loads, or None; when None, why not, in the loader's words: not
    found, not a regular file (a FIFO), the file itself, outside the roots...)."""
    settings = state.settings
    if settings is None:
        return None, "the configuration could not be read"
    loader = Loader(settings.include_roots, None, settings.allow_outside_roots)
    loaded = loader.loads(f"include {include.path.text}\n", path)
    reached = list(loaded.documents)[1:]
    if reached and os.path.isfile(reached[0]):
        return reached[0], ""
    why = loaded.errors[0].message if loaded.errors else "no such file beside this one or in the include roots"
    return None, why


__all__ = ["folding_ranges", "include_at", "include_resolved", "include_target", "is_curve_node", "symbols"]
