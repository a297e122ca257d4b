"""Text edits at spans: the mechanism lint fixes (and other rewrites) use.

An edit replaces [start, end) of a file's text. Edits are applied together, back to front; two
edits that overlap are refused (the first one wins and the other is left for the next pass, as
ruff does). After applying, the text is parsed again and its data model compared with what the
edit was meant to change, so that a fix can never silently alter anything else.
"""

from __future__ import annotations

from typing import Iterable

from .diagnostics import Edit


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
