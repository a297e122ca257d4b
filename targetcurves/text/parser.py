"""Text to syntax tree: the Lark LALR parser over grammar/targetware.lark.

The grammar ships as a real `.lark` file; Lark's analysis of it is cached, and the transformer
runs inside the LALR parser (no intermediate parse tree). Errors are reported in the user's
words with their position, and parsing goes on after an error where that can be done reliably,
so one run reports several mistakes of one file.
"""

from __future__ import annotations

import json
import math
import os
import re
import threading
from collections.abc import Iterable
from pathlib import Path
from typing import Any, cast

from ..core.diagnostics import Diagnostic, ParseError
from ..core.gcpause import gc_paused
from ..core.source import DecodeError, SourceFile, decode, decode_replacing
from .codes import InvalidNumberCode, SyntaxErrorCode
from .lexer import MAX_DEPTH, MAX_ERRORS, Lexer, TooDeep, TooManyErrors
from .numerals import may_overflow, numeral_value
from .syntax import (
    Boolean,
    Comment,
    Document,
    Include,
    Key,
    Keyed,
    Nil,
    Number,
    NumberTable,
    Positional,
    String,
    TableNode,
)

SYNTAX_ERROR = SyntaxErrorCode.code
INVALID_NUMBER = InvalidNumberCode.code


def grammar_path() -> Path:
    """The grammar file: inside the installed package, or at the top of a source checkout."""
    package = Path(__file__).resolve().parent.parent  # targetcurves/
    installed = package / "grammar" / "targetware.lark"
    if installed.is_file():
        return installed
    checkout = package.parent
    if (checkout / "pyproject.toml").is_file():
        return checkout / "grammar" / "targetware.lark"
    return installed  # missing: the error names where it was expected


_TO_JSON = str.maketrans("{};", "[],")
_INF = float("inf")


def _shorten(text: str, limit: int = 40) -> str:
    """Source text quoted in a message: a 5000-digit numeral is shown by its start."""
    return text if len(text) <= limit else text[: limit - 1] + "…"


# ---- strings ------------------------------------------------------------------------------

_ESCAPE = re.compile(r"\\(x[0-9A-Fa-f]{2}|u\{[0-9A-Fa-f]{1,8}\}|.)")
_SIMPLE_ESCAPES = {"t": "\t", "n": "\n", "r": "\r", '"': '"', "\\": "\\"}


def _unescape(body: str, at: int, errors: list[tuple[int, int, str]]) -> str:
    """Resolve escapes of a string body; a bad escape is recorded as (start, end, message)."""
    if "\\" not in body:
        return body

    def replace(match: re.Match[str]) -> str:
        escape = match.group(1)
        simple = _SIMPLE_ESCAPES.get(escape)
        if simple is not None:
            return simple
        if escape[0] == "x" and len(escape) == 3:
            return chr(int(escape[1:], 16))
        if escape[0] == "u" and len(escape) > 1:
            code = int(escape[2:-1], 16)
            if code > 0x10FFFF or 0xD800 <= code <= 0xDFFF:
                errors.append((at + match.start(), at + match.end(), f"`{match.group(0)}` is not a Unicode character"))
                return ""
            return chr(code)
        shown = match.group(0)
        hint = " (`\\x` takes two hex digits)" if escape == "x" else ""
        if escape == "u":
            hint = " (write `\\u{XXXX}` with braces)"
        errors.append(
            (
                at + match.start(),
                at + match.end(),
                f'unknown escape `{shown}` in a string{hint}; the escapes are \\t \\n \\r \\" \\\\ \\xHH \\u{{H...}}',
            )
        )
        return escape

    return _ESCAPE.sub(replace, body)


# ---- the parse state and the transformer --------------------------------------------------

_DESCRIPTIONS = {
    "NAME": "a name",
    "NUMBER": "a number",
    "STRING": "a string",
    "EQUAL": "`=`",
    "LBRACE": "`{`",
    "RBRACE": "`}`",
    "LSQB": "`[`",
    "RSQB": "`]`",
    "_SEP": "a separator",
    "TRUE": "`true`",
    "FALSE": "`false`",
    "NIL": "`nil`",
    "INCLUDE": "`include`",
    "NUMBER_TABLE": "a table",
    "NUMBER_MATRIX": "a table",
    "NUMBER_HEAD": "a table",
    "$END": "end of file",
}
_LONG_BRACKET = re.compile(r"\[=*\[")
_VALUE_START = frozenset(
    {"NUMBER", "STRING", "LBRACE", "TRUE", "FALSE", "NIL", "NUMBER_TABLE", "NUMBER_MATRIX", "NUMBER_HEAD"}
)
_ENTRY_START = _VALUE_START | {"NAME", "LSQB", "INCLUDE"}


class ParseState:
    """What one parse collects: diagnostics, comments, open braces, the last two tokens."""

    def __init__(self, source: SourceFile):
        self.source = source
        self.errors: list[Diagnostic] = []
        self.notes: list[Diagnostic] = []
        self.comments: list[Comment] = []
        self.open_braces: list[int] = []
        #: (`{`, `}`) offsets of the first `}` indented less than the line of the `{` it closed
        #: (lexer.closes_an_outer_table): that `{` is the likely culprit of an unclosed table;
        #: looked for (`find_suspect`) only in a second pass of the lexer, after one is found
        self.unclosed_suspect: tuple[int, int] | None = None
        self.find_suspect = False
        self.lexer: Lexer | None = None
        #: the lexer's token generator (Lark resumes it after an error)
        self.tokens = None
        self.last = None
        self.prev = None
        self.error_lines: set[int] = set()
        self.closed_unopened = False
        self.last_error_line = 0
        #: each distinct string value once: real files repeat a few thousands of times
        #: (`"bezier"`, `"cycle"`), and a file of strings then costs a pointer per repeat
        self.strings: dict[str, str] = {}

    def error(self, start: int, end: int, message: str, code: str = SYNTAX_ERROR) -> None:
        line = self.source.line_col(start)[0]
        self.last_error_line = line
        if line in self.error_lines:
            return  # one syntax error a line: the next ones on it are mostly echoes
        self.error_lines.add(line)
        self.errors.append(Diagnostic(code, message, self.source.span(start, end)))

    def semantic_error(self, start: int, end: int, message: str) -> None:
        """An error in a well-formed construct (bad escape, float key): always reported."""
        self.errors.append(Diagnostic(SYNTAX_ERROR, message, self.source.span(start, end)))


class _Builder:
    """Callbacks of the LALR parser: each reduction builds one syntax node."""

    def __init__(self) -> None:
        #: the parse under way (set by `parse` for its duration)
        self.state: ParseState = cast(ParseState, None)

    # -- values
    def number(self, children: list[Any]) -> Number:
        token = children[0]
        st = self.state
        value = numeral_value(token.value)
        if type(value) is float and math.isinf(value):
            st.notes.append(
                Diagnostic(
                    INVALID_NUMBER,
                    f"numeral `{_shorten(token.value)}` overflows to infinity",
                    st.source.span(token.start_pos, token.end_pos),
                )
            )
        return Number(st.source, token.start_pos, token.end_pos, value)

    def _number_table(self, token: Any, nested: bool) -> NumberTable:
        st = self.state
        node = NumberTable(st.source, token.start_pos, token.end_pos, token.values, nested)
        if may_overflow(token.value):
            self._check_overflow(node)
        return node

    def number_table(self, children: list[Any]) -> NumberTable:
        return self._number_table(children[0], False)

    def number_matrix(self, children: list[Any]) -> NumberTable:
        return self._number_table(children[0], True)

    def _check_overflow(self, node: NumberTable) -> None:
        rows = node.values if node.nested else [node.values]
        for r, row in enumerate(rows):
            if _INF not in row and -_INF not in row:
                continue
            for i, value in enumerate(row):
                if type(value) is float and math.isinf(value):
                    span = node.element_span(i, r if node.nested else None)
                    self.state.notes.append(
                        Diagnostic(INVALID_NUMBER, f"numeral `{_shorten(span.text)}` overflows to infinity", span)
                    )

    def string(self, children: list[Any]) -> String:
        token = children[0]
        return self._string_node(token)

    def _string_node(self, token: Any) -> String:
        st = self.state
        bad: list[tuple[int, int, str]] = []
        value = _unescape(token.value[1:-1], token.start_pos + 1, bad)
        for start, end, message in bad:
            st.semantic_error(start, end, message)
        value = st.strings.setdefault(value, value)
        return String(st.source, token.start_pos, token.end_pos, value)

    def true(self, children: list[Any]) -> Boolean:
        t = children[0]
        return Boolean(self.state.source, t.start_pos, t.end_pos, True)

    def false(self, children: list[Any]) -> Boolean:
        t = children[0]
        return Boolean(self.state.source, t.start_pos, t.end_pos, False)

    def nil(self, children: list[Any]) -> Nil:
        t = children[0]
        return Nil(self.state.source, t.start_pos, t.end_pos)

    def table(self, children: list[Any]) -> TableNode:
        open_brace, close_brace = children[0], children[-1]
        head = self._head(open_brace) if open_brace.type == "NUMBER_HEAD" else None
        return TableNode(self.state.source, open_brace.start_pos, close_brace.end_pos, children[1:-1], head)

    def _head(self, token: Any) -> NumberTable:
        """The numbers of a NUMBER_HEAD token (`{ 1, 2, 3`) as a flat NumberTable."""
        text = token.value
        values = json.loads("[" + text[1:].translate(_TO_JSON) + "]")
        node = NumberTable(self.state.source, token.start_pos, token.end_pos, values, False)
        if may_overflow(text):
            self._check_overflow(node)
        return node

    # -- keys
    def name_key(self, children: list[Any]) -> Key:
        t = children[0]
        return Key(self.state.source, t.start_pos, t.end_pos, t.value, "name")

    def string_key(self, children: list[Any]) -> Key:
        t = children[0]
        node = self._string_node(t)
        return Key(self.state.source, t.start_pos, t.end_pos, node.value, "string")

    def bracket_string_key(self, children: list[Any]) -> Key:
        open_, string, close = children
        node = self._string_node(string)
        return Key(self.state.source, open_.start_pos, close.end_pos, node.value, "bracket-string")

    def bracket_number_key(self, children: list[Any]) -> Key:
        open_, number, close = children
        value = numeral_value(number.value)
        if type(value) is not int:
            self.state.semantic_error(
                number.start_pos,
                number.end_pos,
                f"a bracket key must be a string or an integer, not `{_shorten(number.value)}`",
            )
        # (a float key is an error, reported just above: the document is refused)
        return Key(self.state.source, open_.start_pos, close.end_pos, cast(int, value), "bracket-number")

    # -- entries
    def keyed(self, children: list[Any]) -> Keyed:
        key, _equal, value = children
        return Keyed(self.state.source, key.start, value.end, key, value)

    def positional(self, children: list[Any]) -> Positional:
        value = children[0]
        return Positional(self.state.source, value.start, value.end, value)

    def include(self, children: list[Any]) -> Include:
        keyword, path = children
        node = self._string_node(path)
        return Include(self.state.source, keyword.start_pos, path.end_pos, node)

    def start(self, children: list[Any]) -> list[Any]:
        return children


# ---- Lark, built once per process and reused --------------------------------------------

_lock = threading.Lock()
_idle: list[tuple[Any, _Builder, Lexer]] = []


def _cache_path() -> str | None:
    """Where Lark keeps its analysis of the grammar: the user's cache folder, not the shared
    temporary folder (a cache file is a pickle: nobody else must be able to write it)."""
    base = os.environ.get("XDG_CACHE_HOME") or os.path.join(os.path.expanduser("~"), ".cache")
    folder = os.path.join(base, "targetcurves")
    try:
        os.makedirs(folder, exist_ok=True)
    except OSError:
        return None
    if not os.access(folder, os.W_OK | os.R_OK):
        return None
    import sys

    from lark import __version__ as lark_version

    version = f"lark{lark_version}-py{sys.version_info[0]}.{sys.version_info[1]}"
    return os.path.join(folder, f"grammar-{version}.cache")


def _import_lark() -> Any:
    # Lark imports the third-party `regex` module when it is installed (11 ms) but uses it
    # only with Lark(regex=True), which we never pass: hide it while Lark is imported.
    import sys

    if "lark" in sys.modules or "regex" in sys.modules:
        import lark

        return lark
    sys.modules["regex"] = None  # type: ignore[assignment]
    try:
        import lark
    finally:
        del sys.modules["regex"]
    return lark


def _new_parser() -> tuple[Any, _Builder, Lexer]:
    lark = _import_lark()
    builder = _Builder()
    path = grammar_path()
    try:
        grammar = path.read_text(encoding="utf-8")
    except OSError as error:
        raise RuntimeError(f"targetcurves is installed without its grammar file ({path}): {error.strerror}") from None
    options = dict(parser="lalr", lexer="basic", transformer=builder, maybe_placeholders=False)
    cache = _cache_path()  # after _import_lark: it reads Lark's version
    parser = None
    if cache is not None:
        try:
            parser = lark.Lark(grammar, cache=cache, **options)
        except Exception:  # an unreadable or foreign cache file must not stop the parse
            parser = None
    if parser is None:
        parser = lark.Lark(grammar, **options)
    # Lark's basic lexer is replaced by ours, built from the same terminals (see lexer.py);
    # done after construction so that Lark's cache still holds only Lark's own objects.
    lexer = Lexer(parser.lexer_conf.terminals, parser.lexer_conf.ignore)
    parser.parser.lexer = lexer
    return parser, builder, lexer


def _acquire() -> tuple[Any, _Builder, Lexer]:
    with _lock:
        if _idle:
            return _idle.pop()
    return _new_parser()


def _release(item: tuple[Any, _Builder, Lexer]) -> None:
    with _lock:
        _idle.append(item)


# ---- errors in the user's words -----------------------------------------------------------


def _describe_token(token: Any) -> str:
    if token.type == "$END":
        return "end of file"
    text = token.value
    if len(text) > 30:
        text = text[:27] + "..."
    kind = token.type
    if kind in ("NUMBER_TABLE", "NUMBER_MATRIX", "NUMBER_HEAD"):
        return "a table"
    if kind == "NAME":
        return f"name `{text}`"
    if kind == "NUMBER":
        return f"number `{text}`"
    if kind == "STRING":
        return f"string {text}"
    return f"`{text}`"


def _describe_expected(expected: Iterable[str]) -> str:
    names = set(expected)
    parts: list[str] = []
    if names >= _ENTRY_START:
        parts.append("an entry")
        names -= _ENTRY_START
    elif names >= _VALUE_START:
        parts.append("a value")
        names -= _VALUE_START
    for name in ("EQUAL", "RBRACE", "RSQB", "STRING", "NUMBER", "NAME", "_SEP", "$END"):
        if name in names:
            parts.append(_DESCRIPTIONS[name])
            names.discard(name)
    parts.extend(sorted(_DESCRIPTIONS.get(n, n) for n in names))
    if not parts:
        return "something else"
    if len(parts) == 1:
        return parts[0]
    return ", ".join(parts[:-1]) + " or " + parts[-1]


def _token_message(state: ParseState, token: Any, expected: Iterable[str]) -> tuple[str, Any]:
    """The message for an unexpected token, and the token to mark (itself, or the one before
    when that one is the mistake: a reserved word or a number used as a key)."""
    # The lexer never sees the end of the file: there, the token before is the last one lexed.
    prev = state.last if token.type == "$END" else state.prev
    found = _describe_token(token)
    if token.type == "EQUAL" and prev is not None and prev.type in ("TRUE", "FALSE", "NIL"):
        word = prev.value
        return f'`{word}` is a reserved word: quote it to use it as a key (`"{word}" = ...`)', prev
    if token.type == "EQUAL" and prev is not None and prev.type == "NUMBER":
        before = state.source.text[max(0, prev.start_pos - 100) : prev.start_pos].rstrip()
        if not before.endswith("="):  # the number stands where a key would
            return f"a number as a key goes in brackets: `[{_shorten(prev.value)}] = ...`", prev
    if prev is not None and prev.type == "LSQB" and token.type not in ("STRING", "NUMBER"):
        return f'a bracket key must be a string or an integer (`["name"]`, `[3]`), found {found}', token
    if (
        token.type == "LSQB"
        and prev is not None
        and prev.type in ("EQUAL", "LBRACE", "_SEP")
        and _LONG_BRACKET.match(state.source.text, token.start_pos)
    ):
        return "long strings `[[...]]` are not part of the format: write a double-quoted string", token
    if token.type == "NAME" and prev is not None and prev.type == "EQUAL" and "STRING" in expected:
        name = _shorten(token.value)
        return f'expected a value after `=`, found name `{name}`: a string is written in quotes (`"{name}"`)', token
    if token.type == "LSQB" and prev is not None and prev.type == "EQUAL":
        return "expected a value after `=`, found `[`: tables are written with braces, `{ 1, 2 }`", token
    if token.type == "_SEP":
        if prev is not None and prev.type == "_SEP":
            return "two separators in a row: write one `,` or `;` between entries", token
        return f"unexpected `{token.value}`: a separator must follow an entry", token
    if token.type == "RBRACE" and state.closed_unopened and "RBRACE" not in expected:
        return "unexpected `}`: no table is open here", token
    if token.type == "$END" and "RBRACE" in expected and state.open_braces:
        line, column = state.source.line_col(state.open_braces[-1])
        return f"expected `}}` to close the table opened at line {line}, column {column}, found end of file", token
    context = ""
    if prev is not None:
        if prev.type == "INCLUDE" and "STRING" in expected:
            return f'expected the file name after `include` (`include "file.graphics"`), found {found}', token
        if "EQUAL" in expected and prev.type in ("NAME", "INCLUDE", "STRING", "RSQB"):
            key = _shorten(prev.value) if prev.type != "RSQB" else "[...]"
            if expected == {"EQUAL"} or set(expected) <= {"EQUAL"}:
                return f"expected `=` after key `{key}`, found {found}", token
            return f"expected `=` or a value after `{key}`, found {found}", token
        if prev.type == "EQUAL":
            context = " after `=`"
    return f"expected {_describe_expected(expected)}{context}, found {found}", token


def _unclosed_table(state: ParseState, end: int) -> Diagnostic:
    """A table left open at the end of the file, blamed on the `{` most likely left open (as
    Python's "'{' was never closed"): the first one a `}` indented like an outer table closed
    instead, else the innermost one still open. Says where the file ends."""
    source = state.source
    suspect = state.lexer.find_unclosed_suspect(ParseState(source)) if state.lexer is not None else None
    culprit = suspect[0] if suspect is not None else state.open_braces[-1]
    end_line, end_column = source.line_col(end)
    still_open = len(state.open_braces)
    notes = []
    if suspect is not None:
        line, column = source.line_col(suspect[1])
        opened_line = source.line_col(suspect[0])[0]
        notes.append(
            f"the `}}` at line {line}, column {column} is indented less than line {opened_line}, "
            "so it seems to close an outer table: this one needs its own `}`"
        )
    tables = "1 table is" if still_open == 1 else f"{still_open} tables are"
    notes.append(f"the file ends at line {end_line}, column {end_column}, where {tables} still open")
    return Diagnostic(
        SYNTAX_ERROR,
        "`{` was never closed: add the `}` that closes this table",
        source.span(culprit, culprit + 1),
        notes=tuple(notes),
    )


# ---- error recovery -----------------------------------------------------------------------


def _try_feed(interactive: Any, types: Iterable[str]) -> Any:
    import lark

    # No deep copy of the values built so far: that would cost the size of the file per error.
    copy = interactive.copy(deepcopy_values=False)
    try:
        for type_ in types:
            copy.feed_token(lark.Token(type_, ""))
    except lark.exceptions.UnexpectedInput:
        return None
    return copy


_COMPLETIONS = ((), ("NIL",), ("EQUAL", "NIL"), ("RSQB", "EQUAL", "NIL"))


def _recover(state: ParseState, error: Any, text: str) -> bool:
    """Called by Lark at a syntax error: record it, then put the parser back on its feet.
    (Text that is no token at all never gets here: the lexer reports and skips it.)"""
    import lark

    if len(state.errors) >= MAX_ERRORS:
        return False
    token = error.token
    interactive = error.interactive_parser
    expected = interactive.accepts()
    line_of = state.source.line_col
    if token.type == "$END":
        message, _ = _token_message(state, token, expected)
        last = state.last
        if state.open_braces and "RBRACE" in expected:  # never an echo of an error on its line
            state.errors.append(_unclosed_table(state, len(text)))
        elif state.open_braces:
            state.semantic_error(len(text), len(text), message)
        elif not (state.errors and last is not None and state.last_error_line == line_of(last.end_pos)[0]):
            # (an entry left unfinished by an error already reported on its line is no news)
            state.error(len(text), len(text), message)
        # Close whatever is open so that the parse can end with what it has.
        for prefix in _COMPLETIONS:
            fixed = _try_feed(interactive, prefix)
            while fixed is not None and "$END" not in fixed.accepts() and "RBRACE" in fixed.accepts():
                fixed.feed_token(lark.Token("RBRACE", ""))
            if fixed is not None and "$END" in fixed.accepts():
                interactive.parser_state = fixed.parser_state
                return True
        return False
    prev = state.prev
    message, marked = _token_message(state, token, expected)

    def report() -> None:
        state.error(marked.start_pos, marked.end_pos, message)

    if prev is not None and line_of(prev.end_pos)[0] < line_of(token.start_pos)[0]:
        # An entry left unfinished on its line: complete it and go on with this token. When the
        # entry is unfinished because of an error already reported on its line, say nothing more.
        echo = bool(state.errors) and state.last_error_line == line_of(prev.end_pos)[0]
        for prefix in _COMPLETIONS:
            fixed = _try_feed(interactive, prefix)
            if fixed is not None and token.type in fixed.accepts():
                if not echo:
                    report()
                interactive.parser_state = fixed.parser_state
                interactive.feed_token(token)
                return True
    report()
    return True  # drop the token


# ---- the entry point ----------------------------------------------------------------------


def parse(text: str | bytes, path: str | Path | None = None) -> Document:
    """Parse a file's text (or bytes) into a `Document`; raises ParseError with every error."""
    has_bom = False
    if isinstance(text, (bytes, bytearray)):
        data = bytes(text)
        try:
            text, has_bom = decode(data)
        except DecodeError as error:
            # Show the line anyway, undecodable bytes replaced, with the caret on the first one.
            shown = SourceFile(decode_replacing(data), path)
            offset = shown.offset(error.line, error.column)
            span = shown.span(offset, offset + 1)
            raise ParseError([Diagnostic(SYNTAX_ERROR, error.message, span)]) from None
    elif text.startswith("\ufeff"):
        text, has_bom = text[1:], True
    source = SourceFile(text, path, has_bom=has_bom)
    if "\x00" in text:
        pos = text.index("\x00")
        raise ParseError(
            [
                Diagnostic(
                    SYNTAX_ERROR, "a NUL character: this looks like a binary file, not text", source.span(pos, pos + 1)
                )
            ]
        )
    lark = _import_lark()

    parser, builder, lexer = _acquire()
    state = ParseState(source)
    builder.state = state
    lexer.state = state
    state.lexer = lexer
    entries: list[Any] = []
    try:
        with gc_paused():
            entries = parser.parse(text, on_error=lambda e: _recover(state, e, text))
    except TooDeep as deep:
        state.errors.append(
            Diagnostic(
                SYNTAX_ERROR,
                f"tables nested deeper than {MAX_DEPTH} levels",
                source.span(deep.start, deep.end),
            )
        )
    except TooManyErrors:
        pass
    except lark.exceptions.UnexpectedInput as error:
        # Recovery gave up (too many errors, or nothing left to resume with).
        if not state.errors:
            pos = getattr(error, "pos_in_stream", None) or 0
            state.error(pos, pos + 1, "syntax error")
    finally:
        builder.state = cast(ParseState, None)
        lexer.state = None
        _release((parser, builder, lexer))
    if state.errors:
        state.errors.sort(key=lambda d: d.span.start if d.span else 0)
        raise ParseError(state.errors)
    return Document(source, entries, state.comments, state.notes)
