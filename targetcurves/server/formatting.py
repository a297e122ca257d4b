"""Formatting a document, or a range of it, exactly as `targetcurves format` would.

The whole document is `format.format_text` with the format options the configuration gives the
file (`[tool.targetcurves.format]`). A range takes the blocks of lines of that result which
touch the range, and only when the text they give still holds the same entries, values and
comments (`format.difference`); otherwise it declines, saying so. A file that does not parse
is left alone, with the reason.
"""

from __future__ import annotations

from pathlib import Path

from ..diagnostics import ParseError
from ..format import difference, format_text
from ..format_config import FormatConfig, FormatConfigError
from ..lint.config import ConfigError
from ..parser import parse
from .changes import line_blocks
from .documents import UNTITLED, LintSettings


class NotFormatted(Exception):
    """Why a document (or range) was left as it is."""


def formatted(body: str, path: str, options: LintSettings) -> str:
    """The canonical text of a document's text (without a byte-order mark)."""
    try:
        resolver = options.resolver()
        formats = FormatConfig(resolver)
        settings = formats.for_file(path) if path != UNTITLED else formats.for_file(Path(resolver.cwd) / UNTITLED)
        return format_text(body, None if path == UNTITLED else path, settings)
    except ParseError as error:
        first = error.diagnostics[0] if error.diagnostics else None
        where = f" (line {first.line}, column {first.column}: {first.message})" if first is not None else ""
        raise NotFormatted(f"not formatted: the file does not parse{where}") from None
    except (ConfigError, FormatConfigError) as error:
        raise NotFormatted(f"not formatted: configuration error: {error}") from None


def formatted_range(body: str, path: str, options: LintSettings, first_line: int, last_line: int) -> str:
    """The text with only the formatted blocks of lines that touch lines first..last (0-based)."""
    whole = formatted(body, path, options)
    before_lines = body.splitlines(keepends=True)
    after_lines = whole.splitlines(keepends=True)
    pieces: list[str] = []
    position = 0
    for i1, i2, j1, j2 in line_blocks(body, whole):
        touches = i1 <= last_line and (i2 - 1 >= first_line if i2 > i1 else i1 >= first_line)
        if not touches:
            continue
        pieces.extend(before_lines[position:i1])
        pieces.extend(after_lines[j1:j2])
        position = i2
    pieces.extend(before_lines[position:])
    result = "".join(pieces)
    if result != body:
        display = None if path == UNTITLED else path
        changed = difference(parse(body, display), parse(result, display)) if _parses(result, display) else "the syntax"
        if changed is not None:
            raise NotFormatted(
                f"not formatted: formatting only this range would change {changed}; format the whole document"
            )
    return result


def _parses(text: str, path: str | None) -> bool:
    try:
        parse(text, path)
    except ParseError:
        return False
    return True
