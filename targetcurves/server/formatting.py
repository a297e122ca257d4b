"""Formatting a document, or a range of it, exactly as `targetcurves format` would.

The whole document is `format.format_text` with the format options the configuration gives the
file (`[tool.targetcurves.format]`). A range formats the top-level entries it touches (each
replaced by its text in the formatted whole). Either passes the rewrite gate at the `layout`
level (`gate.verify`, as `targetcurves format`: the same entries, values and comments, and the
whole document formatted again unchanged); otherwise it declines, saying so. A file that does
not parse is left alone, with the reason.
"""

from __future__ import annotations

from pathlib import Path

from ..core.diagnostics import Edit, ParseError
from ..gate.verify import RewriteRefused, verify
from ..lint.config import ConfigError
from ..rewrite.edits import apply_edits
from ..rewrite.format import format_text
from ..settings.format import FormatConfig, FormatConfigError
from ..text.parser import parse
from .documents import BOM, UNTITLED, LintSettings
from .positions import LineIndex


class NotFormatted(Exception):
    """Why a document (or range) was left as it is."""


def formatted(body: str, path: str, options: LintSettings) -> str:
    """The canonical text of a document's text (without a byte-order mark)."""
    try:
        resolver = options.resolver()
        formats = FormatConfig(resolver)
        settings = formats.for_file(path) if path != UNTITLED else formats.for_file(Path(resolver.cwd) / UNTITLED)
        display = None if path == UNTITLED else path
        result = format_text(body, display, settings)
        verify(body, result, "layout", path=display, again=lambda text: format_text(text, display, settings))
        return result
    except RewriteRefused as refused:
        raise NotFormatted(f"not formatted: formatting would change {refused.reason} (please report it)") from None
    except ParseError as error:
        first = error.diagnostics[0] if error.diagnostics else None
        where = f" (line {first.line}, column {first.column}: {first.message})" if first is not None else ""
        raise NotFormatted(f"not formatted: the file does not parse{where}") from None
    except (ConfigError, FormatConfigError) as error:
        raise NotFormatted(f"not formatted: configuration error: {error}") from None


def formatted_range(body: str, path: str, options: LintSettings, first_line: int, last_line: int) -> str:
    """The text with the top-level entries that touch lines first..last (0-based) formatted,
    and everything else as it was."""
    whole = formatted(body, path, options)
    display = None if path == UNTITLED else path
    before, after = parse(body, display), parse(whole.lstrip(BOM), display)
    if len(before.entries) != len(after.entries):
        raise NotFormatted("not formatted: the entries could not be matched; format the whole document")
    lines = LineIndex(body)
    edits = []
    for old, new in zip(before.entries, after.entries, strict=True):
        if lines.line_of(old.start) <= last_line and lines.line_of(max(old.start, old.end - 1)) >= first_line:
            edits.append(Edit(path, old.start, old.end, new.source.text[new.start : new.end]))
    result, _ = apply_edits(body, edits)
    if result != body:
        try:
            verify(before, result, "layout", path=display)
        except RewriteRefused as refused:
            raise NotFormatted(
                f"not formatted: formatting only this range would change {refused.reason}; format the whole document"
            ) from None
    return result
