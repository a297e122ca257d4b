"""Text edits at spans: the mechanism lint fixes (and other rewrites) use.

An edit replaces [start, end) of a file's text. Edits are applied together, back to front; two
edits that overlap are refused (the first one wins and the other is left for the next pass, as
ruff does). Whether the edited text keeps what it must is the rewrite gate's to say
(`targetcurves.gate.verify`), which every writer calls.
"""

from __future__ import annotations

from collections.abc import Iterable

from ..core.diagnostics import Edit

#: A key of the data model: a name or an array position.
Key = int | str


def apply_edits(text: str, edits: Iterable[Edit]) -> tuple[str, list[Edit]]:
    """Apply non-overlapping edits; returns (new text, the edits applied). Overlapping ones
    are skipped."""
    chosen: list[Edit] = []
    last_end = -1
    for edit in sorted(edits, key=lambda e: (e.start, e.end)):
        if edit.start < last_end:
            continue
        if not (0 <= edit.start <= edit.end <= len(text)):
            raise ValueError(f"edit {edit} is outside the text")
        chosen.append(edit)
        last_end = max(last_end, edit.end)
    pieces = []
    position = 0
    for edit in chosen:
        pieces.append(text[position : edit.start])
        pieces.append(edit.text)
        position = edit.end
    pieces.append(text[position:])
    return "".join(pieces), chosen


def shifted_regions(edits: list[Edit]) -> list[tuple[int, int]]:
    """Where each edit's new text stands in the edited text (edits sorted, non-overlapping)."""
    regions = []
    delta = 0
    for edit in edits:
        start = edit.start + delta
        regions.append((start, start + len(edit.text)))
        delta += len(edit.text) - (edit.end - edit.start)
    return regions


def shifted_offset(offset: int, edits: list[Edit]) -> int:
    """Where an offset of the old text moves to in the edited text."""
    delta = 0
    for edit in edits:
        if edit.end <= offset and not (edit.start == edit.end == offset):
            delta += len(edit.text) - (edit.end - edit.start)
        elif edit.start <= offset < edit.end:
            return edit.start + delta
        else:
            break
    return offset + delta
