"""Diagnostics: one problem at one place, and how it is shown to a person.

The parser, the include resolver, the curve reader and the linter all speak in `Diagnostic`s, so
that every message a user sees has the same shape: file, line, column, code, message, and in the
full view the source line with a caret under the offending text.
"""

from __future__ import annotations

from collections.abc import Callable

from .codes import code_of
from .records import FrozenRecord, Record
from .records import set_field as _set
from .source import MAX_SHOWN_LINE, SourceFile, Span


class Edit(FrozenRecord):
    """Replace [start, end) of a file's text with `text` (character offsets)."""

    __slots__ = ("path", "start", "end", "text")
    path: str
    start: int
    end: int
    text: str

    def __init__(self, path: str, start: int, end: int, text: str) -> None:
        _set(self, "path", path)
        _set(self, "start", start)
        _set(self, "end", end)
        _set(self, "text", text)


class Fix(FrozenRecord):
    """What a fix does, in words, and the edits that do it."""

    __slots__ = ("message", "edits", "applicability")
    message: str
    edits: tuple[Edit, ...]
    applicability: str

    def __init__(self, message: str, edits: tuple[Edit, ...], applicability: str = "safe") -> None:
        _set(self, "message", message)
        _set(self, "edits", edits)
        _set(self, "applicability", applicability)


class Diagnostic(Record):
    """One problem at one place: its code, message and where (a span, or a path and position)."""

    __slots__ = ("code", "message", "span", "severity", "notes", "fix", "path", "position", "name", "fix_later")
    _uncompared = ("fix_later",)
    code: str
    message: str
    span: Span | None
    severity: str
    #: Extra lines shown under the message: the chain of includes, a hint.
    notes: tuple[str, ...]
    fix: Fix | None
    #: The file to name when there is no span (an unreadable file, say).
    path: str | None
    #: 1-based position when there is no span (a decoding error knows only these).
    position: tuple[int, int] | None
    name: str
    #: how to build `fix` when someone asks (`resolve_fix`): a rule whose fixes cost more than
    #: finding the problem (TC114) builds them only for the runs that use them (docs/lint.md).
    #: Called as `fix_later(edits)`: with `edits` False only whether there is a fix, its title and
    #: its applicability are asked (the full view, the summary line), and its edits may be left
    #: out; neither compared nor shown
    fix_later: Callable[[bool], Fix | None] | None

    def __init__(
        self,
        code: str,
        message: str,
        span: Span | None = None,
        severity: str = "error",
        notes: tuple[str, ...] = (),
        fix: Fix | None = None,
        path: str | None = None,
        position: tuple[int, int] | None = None,
        name: str = "",
        fix_later: Callable[[bool], Fix | None] | None = None,
    ) -> None:
        # only a declared code (a `core.codes.Code` class, a rule) makes a Diagnostic: a code
        # nobody declared would have no page, no name and no place in `select`
        declared = code_of(code)
        self.code = code
        self.message = message
        self.span = span
        self.severity = severity
        self.notes = notes
        self.fix = fix
        self.path = path
        self.position = position
        self.name = name or declared.name
        self.fix_later = fix_later

    def resolve_fix(self, edits: bool = True) -> Fix | None:
        """`fix`, built now if it was left for later. Without `edits`, a fix left for later may
        come without its edits (`fix_later`); asked again with them, it is built whole."""
        later = self.fix_later
        if later is not None:
            self.fix = later(edits)
            if edits:
                self.fix_later = None
        return self.fix

    @property
    def filename(self) -> str:
        if self.span is not None:
            return self.span.path
        return self.path or "<unknown>"

    @property
    def line(self) -> int:
        if self.span is not None:
            return self.span.line
        return self.position[0] if self.position else 1

    @property
    def column(self) -> int:
        if self.span is not None:
            return self.span.column
        return self.position[1] if self.position else 1

    @property
    def end_line(self) -> int:
        return self.span.end_line if self.span is not None else self.line

    @property
    def end_column(self) -> int:
        return self.span.end_column if self.span is not None else self.column

    def concise(self) -> str:
        """`path:line:col: CODE message`, as ruff's concise output."""
        return f"{self.filename}:{self.line}:{self.column}: {self.code} {self.message}"

    def render(self) -> str:
        """The full view: the concise line, the source line with a caret, then the notes."""
        lines = [self.concise()]
        if self.span is not None:
            lines.extend(render_excerpt(self.span))
        lines.extend(f"  = {note}" for note in self.notes)
        return "\n".join(lines)

    def sort_key(self) -> tuple[str, int, int, str]:
        return (self.filename, self.line, self.column, self.code)

    def __str__(self) -> str:
        return self.render()


_VISIBLE: dict[int, int | str] = {**{code: 0x2400 + code for code in range(32)}, 9: " ", 0x7F: 0x2421}


def render_excerpt(span: Span) -> list[str]:
    """The source line of a span with `^^^` under it, cut to a window around the caret."""
    return excerpt_of(span.source, span.start, span.end)


def excerpt_of(source: SourceFile, start: int, end: int) -> list[str]:
    """`render_excerpt` of [start, end) of `source`, without making the Span (the full view
    shows one for each of a legacy file's findings)."""
    line, column = source.line_col(start)
    text = source.line_text(line)
    end_line, end_column = source.line_col(end)
    width = (end_column - column) if end_line == line else len(text) - column + 1
    width = max(1, width)
    left = 0
    if len(text) > MAX_SHOWN_LINE:
        # Show a window around the caret, marked with ellipses, instead of the whole line.
        left = max(0, column - 1 - MAX_SHOWN_LINE // 3)
        shown = text[left : left + MAX_SHOWN_LINE]
        prefix = "…" if left > 0 else ""
        suffix = "…" if left + MAX_SHOWN_LINE < len(text) else ""
        text = prefix + shown + suffix
        left -= len(prefix)
    caret_column = column - 1 - left
    width = min(width, max(1, len(text) - caret_column))
    # One character for one: a tab as a space, other control characters as their visible
    # symbols (a NUL byte must not reach the terminal), so the caret stays in its column.
    shown_text = text if text.isprintable() else text.translate(_VISIBLE)  # most lines: nothing to map
    gutter = str(line)
    pad = " " * len(gutter)
    return [
        f"{pad} |",
        f"{gutter} | {shown_text}",
        f"{pad} | {' ' * caret_column}{'^' * width}",
    ]


class ParseError(ValueError):
    """A file that could not be read into the data model: carries every diagnostic found."""

    def __init__(self, diagnostics: list[Diagnostic]):
        self.diagnostics = list(diagnostics)
        first = self.diagnostics[0] if self.diagnostics else None
        summary = first.concise() if first else "parse error"
        more = len(self.diagnostics) - 1
        if more > 0:
            summary += f" (and {more} more)"
        super().__init__(summary)

    def render(self) -> str:
        return "\n\n".join(d.render() for d in self.diagnostics)


class UnreadableFileError(OSError, ParseError):
    """A file that could not be read at all (TC902): an OSError (a FileNotFoundError,
    PermissionError, IsADirectoryError... as the system said) that is also a ParseError, so
    that both ways of catching a failed load see it; `diagnostics` holds the TC902 diagnostic."""

    def __init__(self, error: OSError, diagnostics: list[Diagnostic]):
        OSError.__init__(self, error.errno, error.strerror or str(error), error.filename)
        self.diagnostics = list(diagnostics)

    def __str__(self) -> str:
        return self.diagnostics[0].concise() if self.diagnostics else OSError.__str__(self)


_UNREADABLE_KINDS: dict[type[OSError], type[UnreadableFileError]] = {
    kind: type(kind.__name__, (UnreadableFileError, kind), {"__module__": __name__})
    for kind in (FileNotFoundError, PermissionError, IsADirectoryError, NotADirectoryError)
}


def unreadable_file_error(error: OSError, diagnostics: list[Diagnostic]) -> UnreadableFileError:
    """The UnreadableFileError for a system error: of the same kind (FileNotFoundError...)."""
    for kind, ours in _UNREADABLE_KINDS.items():
        if isinstance(error, kind):
            return ours(error, diagnostics)
    return UnreadableFileError(error, diagnostics)
