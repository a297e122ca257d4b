"""Text to syntax tree: the Lark LALR parser over grammar/targetware.lark.

The grammar ships as a real `.lark` file; Lark's analysis of it is cached, and the transformer
runs inside the LALR parser (no intermediate parse tree). Errors are reported in the user's
words with their position, and parsing goes on after an error where that can be done reliably,
so one run reports several mistakes of one file.
"""

from __future__ import annotations

import _thread
import contextlib
import json
import math
import os
import re
from collections.abc import Iterable
from pathlib import Path
from typing import Any, cast

from ..core.deferred import deferred
from ..core.diagnostics import Diagnostic, ParseError
from ..core.digest import digest
from ..core.fileio import write_unnamed
from ..core.gcpause import gc_paused, loaded
from ..core.reading import read_bytes
from ..core.source import DecodeError, SourceFile, decode, decode_replacing
from .codes import InvalidNumberCode, SyntaxErrorCode
from .lexer import (
    KNOWN_ORDERS,
    LEARNT_ORDERS,
    MAX_DEPTH,
    MAX_ERRORS,
    SHORTCUTS,
    Lexer,
    Order,
    PlainLexer,
    TooDeep,
    TooManyErrors,
)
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

#: How a message names the grammar's terminals that are not one literal (a literal one, `=`, is
#: named by its text; one missing here by its name in lower case: LONG_STRING, "a long string").
_DESCRIPTIONS = {
    "NAME": "a name",
    "NUMBER": "a number",
    "STRING": "a string",
    "SEP": "a separator",
    "NUMBER_TABLE": "a table",
    "NUMBER_MATRIX": "a table",
    "NUMBER_HEAD": "a table",
    "STRING_TABLE": "a table",
    "NAME_EQUAL": "a name",
    "$END": "end of file",
}
_LONG_BRACKET = re.compile(r"\[=*\[")
# A string of a STRING_TABLE token (no escapes, by the terminal's definition).
_PLAIN_STRING = re.compile(r'"([^"]*)"')


class _Starts:
    """What the grammar says can start an entry and a value (the rules `entry` and `value`),
    and how each terminal is named: learnt from Lark's rules and terminals, once, at the
    first message that needs them."""

    def __init__(self, parser: Any) -> None:
        first: dict[str, set[str]] = {}
        nullable: set[str] = set()
        changed = True
        while changed:  # the FIRST sets, to a fixed point
            changed = False
            for rule in parser.rules:
                origin = rule.origin.name
                found = first.setdefault(origin, set())
                before = (len(found), origin in nullable)
                for symbol in rule.expansion:
                    if symbol.is_term:
                        found.add(symbol.name)
                        break
                    found |= first.get(symbol.name, set())
                    if symbol.name not in nullable:
                        break
                else:
                    nullable.add(origin)
                changed |= before != (len(found), origin in nullable)
        self.entry = frozenset(first["entry"])
        self.value = frozenset(first["value"])
        self.names = {
            t.name: f"`{t.pattern.value}`" if t.pattern.type == "str" else "a " + t.name.lower().replace("_", " ")
            for t in parser.terminals
        }
        self.names.update(_DESCRIPTIONS)


_starts: _Starts | None = None


def _grammar_starts(parser: Any) -> _Starts:
    global _starts
    if _starts is None:
        _starts = _Starts(parser)
    return _starts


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
        #: the lexer reading this text, and its token generator (Lark resumes it after an error)
        self.lexer: Lexer | None = None
        self.tokens = None
        #: where the token generator goes on after panic mode skipped ahead (-1: no skip)
        self.resume_at = -1
        #: the skip ahead is to the rest of a speed-only token split at an error (Lexer.split):
        #: the token before is its first part (not, as after panic mode, nothing)
        self.resume_after_split = False
        #: whether the text has a run of 309 digits (numerals.long_digit_runs, set by the lexer)
        self.long_decimals = True
        self.last = None
        self.prev = None
        self.error_lines: set[int] = set()
        self.closed_unopened = False
        self.last_error_line = 0
        #: what the grammar says starts an entry or a value (set by `parse`, read by messages)
        self.grammar: Any = None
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
        if may_overflow(token.value, st.long_decimals):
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

    def string_table(self, children: list[Any]) -> TableNode:
        # Each string is the STRING the general rules would read: no escapes to resolve.
        token = children[0]
        st = self.state
        source = st.source
        intern = st.strings.setdefault
        entries: list[Any] = []
        values: list[str] = []
        for found in _PLAIN_STRING.finditer(source.text, token.start_pos, token.end_pos):
            start, end = found.span()
            value = intern(found.group(1), found.group(1))
            values.append(value)
            entries.append(Positional(source, start, end, String(source, start, end, value)))
        return TableNode(source, token.start_pos, token.end_pos, entries, strings=values)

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
        return TableNode(self.state.source, open_brace.start_pos, close_brace.end_pos, children[-2], head)

    def _head(self, token: Any) -> NumberTable:
        """The numbers of a NUMBER_HEAD token (`{ 1, 2, 3`) as a flat NumberTable."""
        text = token.value
        values = json.loads("[" + text[1:].translate(_TO_JSON) + "]")
        node = NumberTable(self.state.source, token.start_pos, token.end_pos, values, False)
        if may_overflow(text):
            self._check_overflow(node)
        return node

    # -- keys
    # (a name is kept once however often it is a key, as strings are: see ParseState.strings)
    def name_keyed(self, children: list[Any]) -> Keyed:
        name, _equal, value = children
        st = self.state
        key = Key(st.source, name.start_pos, name.end_pos, st.strings.setdefault(name.value, name.value), "name")
        return Keyed(st.source, key.start, value.end, key, value)

    def name_equal_keyed(self, children: list[Any]) -> Keyed:
        name_equal, value = children  # a NAME_EQUAL token: its value is the name
        st = self.state
        start, name = name_equal.start_pos, name_equal.value
        key = Key(st.source, start, start + len(name), st.strings.setdefault(name, name), "name")
        return Keyed(st.source, start, value.end, key, value)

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

    # -- lists of entries (left-recursive: the list is made by the first step, then grown)
    def first_entry(self, children: list[Any]) -> list[Any]:
        return []

    def more_entries(self, children: list[Any]) -> list[Any]:
        entries: list[Any] = children[0]
        entries.append(children[1])
        return entries

    first_field = first_entry
    more_fields = more_entries


# ---- Lark, built once per process and reused --------------------------------------------

_lock = _thread.allocate_lock()  # threading.Lock, without importing threading (start-up)
_idle: dict[type, list[tuple[Any, _Builder]]] = {Lexer: [], PlainLexer: []}


def _cache_path(lexer_class: type, grammar: str) -> str | None:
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

    # (the grammar's digest in the name: two versions of targetcurves, in two pre-commit
    # environments say, would otherwise overwrite each other's file at every run)
    # (BLAKE2b, CPython's own: no OpenSSL loaded for it, docs/lint.md#start-up-time)
    grammar_digest = digest(grammar.encode("utf-8"))[:16]
    version = f"lark{lark_version}-py{sys.version_info[0]}.{sys.version_info[1]}"
    return os.path.join(folder, f"grammar-{lexer_class.__name__}-{version}-{grammar_digest}.cache")


#: What Lark imports when it can but a parse of ours never uses, hidden while Lark is imported
#: (it then does as where they are absent; start-up time, docs/lint.md#start-up-time):
#: `regex` (only for Lark(regex=True), 11 ms), `interegular` (terminal collision checks while
#: a lexer is built), `atomicwrites` (writing its cache file, which it writes once), and
#: OpenSSL's `_hashlib`: Lark's grammar digest is SHA-256, which CPython also has built in, and
#: loading OpenSSL is 2-4 ms. A later `import hashlib` gets the whole module.
_HIDDEN_FROM_LARK = ("regex", "interegular", "atomicwrites", "_hashlib")

#: What Lark's import binds and calls only in what our parse never runs, imported on first use
#: (core/deferred.py): `tempfile` and `getpass` (its default cache file's place and name; ours
#: is named, _cache_path), `pkgutil` (grammars imported from packages; ours imports none),
#: `unicodedata` (checks while a grammar is compiled), `traceback`, which logging binds for
#: reporting a failed log handler, and `tokenize`, `token` and `linecache`, which inspect binds
#: for reading source code. Together about 6% of the instructions of a just-edited file's lint.
_DEFERRED_FOR_LARK = ("tempfile", "getpass", "pkgutil", "traceback", "unicodedata", "tokenize", "token", "linecache")


def _import_lark() -> Any:
    import sys

    if "lark" in sys.modules:
        import lark
    else:
        hidden = [name for name in _HIDDEN_FROM_LARK if name not in sys.modules]
        had_hashlib = "hashlib" in sys.modules
        for name in hidden:
            sys.modules[name] = None  # type: ignore[assignment]
        try:
            with deferred(_DEFERRED_FOR_LARK):
                import lark
        finally:
            for name in hidden:
                del sys.modules[name]
            if "_hashlib" in hidden and not had_hashlib:
                sys.modules.pop("hashlib", None)  # Lark keeps the one it imported
    import lark.lexer

    # Our lexer implements Lark's interface (lex(data)) without importing lark at import time.
    lark.lexer.Lexer.register(Lexer)
    return lark


def _new_parser(lexer_class: type) -> tuple[Any, _Builder]:
    lark = _import_lark()
    builder = _Builder()
    path = grammar_path()
    try:
        grammar = path.read_text(encoding="utf-8")
    except OSError as error:
        raise RuntimeError(f"targetcurves is installed without its grammar file ({path}): {error.strerror}") from None
    options = dict(parser="lalr", lexer=lexer_class, transformer=builder, maybe_placeholders=False)
    cache = _cache_path(lexer_class, grammar)  # after _import_lark: it reads Lark's version
    parser = None
    if cache is not None:
        order = _read_order(cache + ".order")
        if order is not None:
            KNOWN_ORDERS[lexer_class] = order
        try:
            parser = lark.Lark(grammar, cache=cache, **options)
        except Exception:  # an unreadable or foreign cache file must not stop the parse
            parser = None
    if parser is None:
        parser = lark.Lark(grammar, **options)
    learnt = LEARNT_ORDERS.pop(lexer_class, None)
    if learnt is not None and cache is not None:
        with contextlib.suppress(OSError):  # (else learnt again by the next process)
            write_unnamed(cache + ".order", json.dumps(learnt), durable=False)
    loaded()  # Lark and the parser live as long as the process (core/gcpause.py)
    return parser, builder


def _read_order(path: str) -> Order | None:
    """The lexer's terminal order kept beside Lark's cache (Lexer._order), or None when there is
    none that reads as one."""
    try:
        names, keywords = json.loads(read_bytes(path))
    except (OSError, ValueError, TypeError):
        return None
    if not (isinstance(names, list) and all(isinstance(name, str) for name in names)):
        return None
    if not (
        isinstance(keywords, dict)
        and all(
            isinstance(words, dict) and all(isinstance(w, str) and isinstance(t, str) for w, t in words.items())
            for words in keywords.values()
        )
    ):
        return None
    return names, keywords


def _acquire(lexer_class: type) -> tuple[Any, _Builder]:
    with _lock:
        if _idle[lexer_class]:
            return _idle[lexer_class].pop()
    return _new_parser(lexer_class)


def _release(lexer_class: type, item: tuple[Any, _Builder]) -> None:
    with _lock:
        _idle[lexer_class].append(item)


# ---- errors in the user's words -----------------------------------------------------------


def _describe_token(token: Any) -> str:
    if token.type == "$END":
        return "end of file"
    text = token.value
    if len(text) > 30:
        text = text[:27] + "..."
    kind = token.type
    if kind == "NAME":
        return f"name `{text}`"
    if kind == "NUMBER":
        return f"number `{text}`"
    if kind == "STRING":
        return f"string {text}"
    return f"`{text}`"


def _describe_expected(state: ParseState, expected: Iterable[str]) -> str:
    starts = _grammar_starts(state.grammar)
    names = set(expected)
    parts: list[str] = []
    if names >= starts.entry:
        parts.append("an entry")
        names -= starts.entry
    elif names >= starts.value:
        parts.append("a value")
        names -= starts.value
    for name in ("EQUAL", "RBRACE", "RSQB", "STRING", "NUMBER", "NAME", "SEP", "$END"):
        if name in names:
            parts.append(starts.names[name])
            names.discard(name)
    parts.extend(sorted({starts.names.get(n, n) for n in names} - set(parts)))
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
    if prev is not None and prev.type == "NAME_EQUAL" and state.lexer is not None:
        # the token before, as the general rules read it: the `=` that ends `name =`
        at = state.source.text.index("=", prev.start_pos + len(prev.value))
        prev = state.lexer.token("EQUAL", "=", at, at + 1)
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
        and prev.type in ("EQUAL", "LBRACE", "SEP")
        and _LONG_BRACKET.match(state.source.text, token.start_pos)
    ):
        return "long strings `[[...]]` are not part of the format: write a double-quoted string", token
    if token.type == "NAME" and prev is not None and prev.type == "EQUAL" and "STRING" in expected:
        name = _shorten(token.value)
        return f'expected a value after `=`, found name `{name}`: a string is written in quotes (`"{name}"`)', token
    if token.type == "LSQB" and prev is not None and prev.type == "EQUAL":
        return "expected a value after `=`, found `[`: tables are written with braces, `{ 1, 2 }`", token
    if token.type == "SEP":
        if prev is not None and prev.type == "SEP":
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
    return f"expected {_describe_expected(state, expected)}{context}, found {found}", token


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


# ---- error recovery: panic mode -----------------------------------------------------------
#
# At a syntax error the message is made once (Lark's `accepts()`, a copy of the parser per
# terminal: done only for an error that is reported), then the parse skips to the next line
# (Lexer.skip_line, braces counted on the way) and the parser is set back to the innermost table
# still open there: no work per skipped token. Only one error a line is reported, so nothing the
# skip passes over would have been shown.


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
_OPENING = ("LBRACE", "NUMBER_HEAD")


def _open_tables(parser_state: Any) -> list[int]:
    """Indexes in the parser's value stack of the `{` of each table it has open."""
    return [
        i
        for i, value in enumerate(parser_state.value_stack)
        if isinstance(value, str) and getattr(value, "type", None) in _OPENING
    ]


def _resync(state: ParseState, parser_state: Any) -> bool:
    """Set the parser back to the innermost table open where the skip ended: keep the tables
    that the lexer still has open, drop the rest (the unfinished entry too), and open the
    tables that the skipped text opened (each as a positional value, at its own `{`)."""
    import lark

    opened = state.open_braces
    values, states = parser_state.value_stack, parser_state.state_stack
    cut = kept = 0
    for index in _open_tables(parser_state):
        if kept < len(opened) and values[index].start_pos == opened[kept]:
            kept += 1
            cut = index + 1
        else:
            break
    del values[cut:]
    del states[cut + 1 :]
    assert state.lexer is not None  # set when the lexer started
    try:
        for start in opened[kept:]:
            parser_state.feed_token(state.lexer.token("LBRACE", "{", start, start + 1))
    except lark.exceptions.UnexpectedInput:
        return False
    return True


def _report(state: ParseState, interactive: Any, token: Any) -> None:
    """Record the error at `token`, unless its line has one already (then the message, which
    costs a copy of the parser per terminal, is not even made)."""
    line_of = state.source.line_col
    prev = state.prev
    line = line_of(token.start_pos)[0]
    if line in state.error_lines and (prev is None or line_of(prev.start_pos)[0] in state.error_lines):
        state.last_error_line = line
        return
    message, marked = _token_message(state, token, interactive.accepts())
    state.error(marked.start_pos, marked.end_pos, message)


def _recover(state: ParseState, error: Any) -> bool:
    """Called by Lark at a syntax error: record it, then put the parser back on its feet.
    (Text that is no token at all never gets here: the lexer reports and skips it.)"""
    import lark

    if len(state.errors) >= MAX_ERRORS or not isinstance(error, lark.exceptions.UnexpectedToken):
        return False
    token = error.token
    if token.type in SHORTCUTS:
        assert state.lexer is not None  # it made the token
        state.lexer.split(state, token)
    interactive: Any = error.interactive_parser
    text = state.source.text
    line_of = state.source.line_col
    if token.type == "$END":
        expected = interactive.accepts()
        message, _ = _token_message(state, token, expected)
        last = state.last
        if state.open_braces and "RBRACE" in expected:  # never an echo of an error on its line
            state.errors.append(_unclosed_table(state, len(text)))
        elif state.open_braces:
            state.semantic_error(len(text), len(text), message)
        elif not (state.errors and last is not None and state.last_error_line == line_of(last.end_pos)[0]):
            # (an entry left unfinished by an error already reported on its line is no news)
            state.error(len(text), len(text), message)
        # Close whatever is open, so that the last entries are built (and their own errors
        # found: a bad escape in the last string) and the parse ends.
        closing = ("RBRACE",) * len(_open_tables(interactive.parser_state))
        for prefix in _COMPLETIONS:
            fixed = _try_feed(interactive, prefix + closing)
            if fixed is not None and "$END" in fixed.accepts():
                interactive.parser_state = fixed.parser_state
                return True
        return False
    prev = state.prev
    if prev is not None and line_of(prev.end_pos)[0] < line_of(token.start_pos)[0]:
        # An entry left unfinished on its line: complete it and go on with this token. When the
        # entry is unfinished because of an error already reported on its line, say nothing more.
        echo = bool(state.errors) and state.last_error_line == line_of(prev.end_pos)[0]
        for prefix in _COMPLETIONS:
            fixed = _try_feed(interactive, prefix)
            if fixed is not None and token.type in fixed.accepts():
                if not echo:
                    _report(state, interactive, token)
                interactive.parser_state = fixed.parser_state
                interactive.feed_token(token)
                return True
    _report(state, interactive, token)
    # Panic mode: on to the next line.
    assert state.lexer is not None  # it made the token
    state.resume_at = state.lexer.skip_line(state, token.end_pos)
    return _resync(state, interactive.parser_state)


# ---- the entry point ----------------------------------------------------------------------


def parse(text: str | bytes, path: str | Path | None = None, *, shortcuts: bool = True) -> Document:
    """Parse a file's text (or bytes) into a `Document`; raises ParseError with every error.

    `shortcuts=False` reads with the grammar's own tokens only (no table of numbers read at
    once): slower, the same result (the property test that holds the fast path to it)."""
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

    lexer_class = Lexer if shortcuts else PlainLexer
    parser, builder = _acquire(lexer_class)
    state = ParseState(source)
    state.grammar = parser
    builder.state = state
    entries: list[Any] = []
    try:
        with gc_paused():
            # (Lark hands `state` to the lexer: Lark(..., lexer=Lexer) takes any input)
            entries = parser.parse(state, on_error=lambda e: _recover(state, e))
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
        _release(lexer_class, (parser, builder))
    if state.errors:
        state.errors.sort(key=lambda d: d.span.start if d.span else 0)
        raise ParseError(state.errors)
    return Document(source, entries, state.comments, state.notes)
