"""Text to tokens, for the LALR parser: Lark's lexer interface (`Lark(..., lexer=Lexer)`).

Lark's own lexer counts lines and columns of every token and makes a separate match for every
run of whitespace; this one skips whitespace inside the same match, keeps only offsets (lines
and columns are computed when a message needs them), and does in the same loop what the parser
needs from the token stream: comments are collected, open braces are counted (nesting past
MAX_DEPTH stops the parse here, so nothing later recurses that deep), and text that is no token
at all is reported in the user's words and skipped, so that the parse goes on.

Lark gives the lexer its terminals (grammar/targetware.lark); their order and which literals
are keywords of which terminal are Lark's own (`BasicLexer`). The speed-only terminals
(SHORTCUTS) change nothing that is accepted: a table of numbers that the JSON reader does not
read is no such token, and the lexer reads `{` instead (docs/format.md#where-the-language-is-defined);
`shortcuts=False` (the plain path) never makes them, and a property test holds both paths equal.
"""

from __future__ import annotations

import re
from collections.abc import Iterator
from typing import Any

from .numerals import long_digit_runs, read_number_table
from .syntax import Comment

#: Tables nested deeper than this are an error (docs/format.md#limits): found here, never by recursion.
MAX_DEPTH = 256
#: After this many syntax errors in one file, stop: the rest is noise.
MAX_ERRORS = 50
#: A table whose leading numbers take at least this many characters (but which is not all
#: numbers) has them read as one NUMBER_HEAD token: a huge table with one odd entry, or one
#: mistake, at its end is read in seconds, not minutes.
HEAD_MIN = 1024
#: The grammar's terminals that exist only for speed: each is a run of tokens of the general
#: rules read at once (a table of numbers by the JSON reader, a table of plain strings, a name
#: and its `=`). The plain path leaves them out.
SHORTCUTS = frozenset({"NUMBER_TABLE", "NUMBER_MATRIX", "NUMBER_HEAD", "STRING_TABLE", "NAME_EQUAL"})

#: How many levels of tables each whole table read as one token opens (the nesting limit).
_TABLE_LEVELS = {"NUMBER_TABLE": 1, "NUMBER_MATRIX": 2, "STRING_TABLE": 1}

# What the grammar ignores between tokens, besides comments (which are kept).
_SPACE = "[ \t\n\r\f\v]*+"
_KEPT_IGNORED = "COMMENT"
_LINE_SPACE = frozenset(" \t\n\r")


class TooDeep(Exception):
    """Nesting past MAX_DEPTH, at [start, end) of the brace that goes too deep."""

    def __init__(self, start: int, end: int):
        super().__init__(start, end)
        self.start = start
        self.end = end


class TooManyErrors(Exception):
    """MAX_ERRORS reached: the parse stops."""


def _token_class():
    from lark import Token

    class _Token(Token):
        # Lark reads these only to copy them into messages we do not use: positions are
        # offsets (start_pos, end_pos); lines and columns come from the SourceFile on demand.
        __slots__ = ("values",)  # the numbers of a NUMBER_TABLE / NUMBER_MATRIX token
        line = column = end_line = end_column = None

    return _Token


def lark_order(conf: Any) -> tuple[list[Any], dict[str, dict[str, str]]]:
    """The terminals of Lark's lexer configuration `conf` in the order Lark's own lexer tries
    them, without the literals that are keywords of a regex terminal, and those keywords
    ({"NAME": {"true": "TRUE", ...}}): both as Lark's BasicLexer makes them."""
    from copy import copy

    from lark.lexer import BasicLexer, UnlessCallback

    terminals = BasicLexer(conf).terminals  # sorted by Lark
    # Which literal is a keyword of which terminal: asked of Lark's scanner, over the terminals
    # that can hold a keyword (the big ones of other priorities stay uncompiled: start-up time)
    literal_priorities = {t.priority for t in terminals if t.pattern.type == "str"}
    small = copy(conf)
    small.terminals = [t for t in terminals if t.priority in literal_priorities and t.name not in conf.ignore]
    small.skip_validation = True
    probe = BasicLexer(small)
    kept = {t.name for t in probe.scanner.terminals}
    keywords = {
        name: {t.pattern.value: t.name for t in callback.scanner.terminals}
        for name, callback in probe.callback.items()
        if isinstance(callback, UnlessCallback)
    }
    embedded = {t.name for t in small.terminals} - kept
    return [t for t in terminals if t.name not in embedded], keywords


#: `lark_order`'s answer (terminal names in order, keywords) per lexer class: what parser.py
#: read from beside Lark's cache before Lark makes the lexer, and what a lexer had to learn
#: itself, for parser.py to keep there.
Order = tuple[list[str], dict[str, dict[str, str]]]
KNOWN_ORDERS: dict[type, Order] = {}
LEARNT_ORDERS: dict[type, Order] = {}


class Lexer:
    """Lark's lexer interface, as in Lark's examples/advanced/custom_lexer.py: built once per
    parser from its terminals; `lex(data)` gets what `Lark.parse` was given, the `ParseState`
    of parser.py (its source, and what the parse collects).

    (It is a lark.lexer.Lexer by registration, done where lark is imported: importing this
    module does not import lark.)
    """

    #: whether the speed-only terminals are made (False: the plain path, for the property test)
    shortcuts = True

    def __init__(self, conf: Any) -> None:
        ordered, self.keywords = self._order(conf)
        ignore = set(conf.ignore)
        scanned = []
        self.head: re.Pattern[str] | None = None
        for terminal in ordered:
            if terminal.name in ignore and terminal.name != _KEPT_IGNORED:
                continue  # whitespace: skipped by _SPACE in front of every token
            if terminal.name in SHORTCUTS and not self.shortcuts:
                continue
            if terminal.name == "NUMBER_HEAD":  # tried only after `{`, see _tokens
                self.head = re.compile(terminal.pattern.to_regexp())
                continue
            scanned.append(terminal)
        alternatives = "|".join(f"(?P<{t.name}>{t.pattern.to_regexp()})" for t in scanned)
        self.pattern = re.compile(f"{_SPACE}(?:{alternatives})")
        self.space = re.compile(_SPACE)
        self.token_class = _token_class()
        self.terminals = {t.name: t for t in conf.terminals}
        self.comment: re.Pattern[str] | None = None  # compiled on the first skip_line

    def _order(self, conf: Any) -> tuple[list[Any], dict[str, dict[str, str]]]:
        # lark_order costs a few milliseconds of every start-up (it builds Lark's own lexers):
        # its answer is kept beside Lark's cache of the grammar (parser.py), under the same key
        known = KNOWN_ORDERS.get(type(self))
        if known is not None:
            names, keywords = known
            by_name = {t.name: t for t in conf.terminals}
            embedded = {terminal for words in keywords.values() for terminal in words.values()}
            if len(set(names)) == len(names) and set(names) | embedded == set(by_name):  # every terminal once
                return [by_name[name] for name in names], keywords
        ordered, keywords = lark_order(conf)
        LEARNT_ORDERS[type(self)] = ([t.name for t in ordered], keywords)
        return ordered, keywords

    def lex(self, data: Any) -> Iterator[Any]:
        # Lark calls this again to resume after a syntax error: go on from the same generator,
        # which stands just after the offending token.
        if data.tokens is None:
            data.lexer = self
            data.tokens = self._tokens(data)
        return data.tokens

    def find_unclosed_suspect(self, state) -> tuple[int, int] | None:
        """Lex the text of `state` (a fresh ParseState) once more, looking for the `{` most
        likely left open (closes_an_outer_table): done only after a table was left open."""
        state.find_suspect = True
        try:
            for _ in self._tokens(state):
                if state.unclosed_suspect is not None:
                    break
        except (TooDeep, TooManyErrors):
            pass
        return state.unclosed_suspect

    def token(self, kind: str, value: str, start: int, end: int) -> Any:
        """A token made outside the scan (by the recovery: a `{` that panic mode skipped)."""
        token = str.__new__(self.token_class, "")
        token.type = kind
        token.value = value
        token.start_pos = start
        token.end_pos = end
        token.values = None
        return token

    def split(self, state: Any, token: Any) -> None:
        """At a syntax error at a speed-only token (SHORTCUTS): make it its first token as the
        general rules read it, `{` or the name of `name =` (its `{` counted open, as `_tokens`
        counts a `{`), and go on right after it. The message, the place marked and the recovery
        are then the plain path's."""
        if token.type == "NAME_EQUAL":
            token.type = self.keywords.get("NAME", {}).get(token.value, "NAME")  # `include`
            token.end_pos = token.start_pos + len(token.value)
        else:
            if token.type != "NUMBER_HEAD":  # (NUMBER_HEAD's `{` is counted open already)
                state.open_braces.append(token.start_pos)
            token.type, token.value, token.values = "LBRACE", "{", None
            token.end_pos = token.start_pos + 1
        state.resume_at = token.end_pos
        state.resume_after_split = True

    def skip_line(self, state: Any, pos: int) -> int:
        """Panic mode after a syntax error: where the parse goes on, the start of the next line
        after `pos` (a line break inside a long comment or a string does not count), with the
        braces on the way counted in `state.open_braces` as the lexer would (none inside a
        string or comment). One search per run of braces, string or comment: linear, at C speed
        between."""
        text = state.source.text
        open_braces = state.open_braces
        search = _SKIP_STOP.search
        if self.comment is None:
            self.comment = re.compile(self.terminals["COMMENT"].pattern.to_regexp())
        comment_at = self.comment.match
        while True:
            stop = search(text, pos)
            if stop is None:
                return len(text)
            at = stop.start()
            char = text[at]
            if char == "\n" or char == "\r":
                return at
            if char == "{":  # a run of them
                pos = stop.end()
                if len(open_braces) + pos - at > MAX_DEPTH:
                    at += MAX_DEPTH - len(open_braces)
                    raise TooDeep(at, at + 1)
                open_braces.extend(range(at, pos))
            elif char == "}":  # a run of them
                pos = stop.end()
                del open_braces[max(0, len(open_braces) - (pos - at)) :]
            elif char == '"':
                closing = _STRING_END.match(text, at + 1)
                if closing is None:  # unterminated: to the end of its line
                    line_end = _LINE_END.search(text, at)
                    return line_end.start() if line_end else len(text)
                pos = closing.end()
            else:
                comment = comment_at(text, at)
                if comment is None:
                    return len(text)  # an unfinished long comment: the rest of the file
                pos = comment.end()

    def _tokens(self, state):
        text = state.source.text
        source = state.source
        length = len(text)
        match = self.pattern.match
        skip_space = self.space.match
        name_keywords = self.keywords.get("NAME", {})
        new = str.__new__
        token_class = self.token_class
        comments = state.comments
        open_braces = state.open_braces
        head_match = self.head.match if self.head is not None else None
        find_suspect = state.find_suspect
        long_integers, state.long_decimals = long_digit_runs(text)  # one pass over the file, not one per table
        pos = 0
        while True:
            found = match(text, pos)
            if found is None:
                pos = skip_space(text, pos).end()  # type: ignore[union-attr]  # _SPACE matches anywhere, if only ""
                if pos >= length:
                    return
                message, start, end, resume = character_error(text, pos)
                if len(state.errors) >= MAX_ERRORS:
                    raise TooManyErrors()
                state.error(start, end, message)
                pos = max(resume, pos + 1)
                continue
            kind: str = found.lastgroup  # type: ignore[assignment]  # one named group always matches
            start = found.start(kind)
            pos = found.end()
            if kind == "COMMENT":
                comments.append(Comment(source, start, pos))
                continue
            value = found.group(kind)
            values = None
            if kind == "NUMBER_TABLE" or kind == "NUMBER_MATRIX":
                nested = kind == "NUMBER_MATRIX"
                values = read_number_table(value, nested, long_integers)
                if values is None or (nested and not all(values)):
                    # not all JSON numerals: just `{`, and the general rules read the rest
                    kind, pos, value, values = "LBRACE", start + 1, "{", None
            levels = _TABLE_LEVELS.get(kind)
            if levels is not None and len(open_braces) + levels > MAX_DEPTH:
                raise TooDeep(start, pos)
            if kind == "NAME":
                kind = name_keywords.get(value, kind)
            elif kind == "NAME_EQUAL":
                # the token's value is the name; a reserved word (not `include`, a key like any
                # name) is its keyword, and the `=` is read next as the general rules read it
                value = value[:-1].rstrip(" \t")
                keyword = name_keywords.get(value)
                if keyword is not None and keyword != "INCLUDE":
                    kind, pos = keyword, start + len(value)
            elif kind == "LBRACE":
                if len(open_braces) >= MAX_DEPTH:
                    raise TooDeep(start, pos)
                open_braces.append(start)
                # Not a whole table of numbers (NUMBER_TABLE comes first), but maybe one that
                # starts with very many: take them as one token rather than two per number.
                if head_match is not None:
                    head = head_match(text, start)
                    if head is not None and head.end() - start >= HEAD_MIN:
                        kind = "NUMBER_HEAD"
                        pos = head.end()
                        value = head.group()
            elif kind == "RBRACE":
                state.closed_unopened = not open_braces
                if open_braces:
                    opened = open_braces.pop()
                    # (looked for only in a second pass, after a table was left open: see
                    # parser._unclosed_table; only a `}` after a line break or indentation
                    # can start its line)
                    if find_suspect and state.unclosed_suspect is None and text[start - 1] in _LINE_SPACE:
                        state.unclosed_suspect = closes_an_outer_table(text, opened, start)
            # The token's own string stays empty: its text is `value` (a large table of numbers
            # is not copied twice).
            token = new(token_class, "")
            token.type = kind
            token.value = value
            token.start_pos = start
            token.end_pos = pos
            token.values = values
            state.prev = state.last
            state.last = token
            yield token
            if state.resume_at >= 0:  # the recovery skipped ahead (skip_line), or split a token
                pos = state.resume_at
                state.resume_at = -1
                if state.resume_after_split:
                    state.resume_after_split = False
                else:
                    state.last = None


class PlainLexer(Lexer):
    """The plain path: the grammar's own tokens, no shortcuts (what the fast path must equal)."""

    shortcuts = False


# Where panic mode stops to look: a brace, a string, a comment, a line break.
_SKIP_STOP = re.compile(r'\{++|\}++|["\n\r]|--')
_LINE_END = re.compile(r"[\n\r]")


def closes_an_outer_table(text: str, opened: int, closing: int) -> tuple[int, int] | None:
    """(opened, closing) when the `}` at `closing`, first on its line, is indented less than the
    line on which the `{` it closes (at `opened`) stands: then it was most likely written for an
    outer table, and that `{` is the one left open (what an unclosed table is blamed on). Cost:
    the indentation of two lines, for a `}` that starts its line only."""
    j = closing - 1
    while j >= 0 and text[j] in " \t":
        j -= 1
    if j >= 0 and text[j] not in "\r\n":
        return None  # not the first thing on its line: no indentation to go by
    line_start = max(text.rfind("\n", 0, opened), text.rfind("\r", 0, opened)) + 1
    if line_start > j:
        return None  # opened on the same line
    k = line_start
    while k < opened and text[k] in " \t":
        k += 1
    return (opened, closing) if closing - j - 1 < k - line_start else None


# What a reader would take for one malformed numeral: `1.5.3`, `12abc`, `1e+`, `1-2`.
_MALFORMED_NUMBER = re.compile(r"-?[0-9.](?:[eE][-+]?|[0-9A-Za-z_.])*(?:-[0-9.](?:[eE][-+]?|[0-9A-Za-z_.])*)*")
# The rest of a string up to its closing quote, on one line.
_STRING_END = re.compile(r'[^"\\\n\r]*+(?:\\[^\n\r][^"\\\n\r]*+)*+"')


def character_error(text: str, pos: int) -> tuple[str, int, int, int]:
    """For text at `pos` that starts no token: (message, start, end, resume) — the message, the
    span [start, end) to mark, and where to go on reading."""
    char = text[pos]
    line_end = len(text)
    for terminator in ("\n", "\r"):
        found = text.find(terminator, pos, line_end)
        if found >= 0:
            line_end = found
    if char == '"':
        # A string that closes on the next line has a line break in it: report the break, and
        # go on after the closing quote (else that quote would start a string of its own).
        if line_end < len(text):
            next_line = line_end + (2 if text.startswith("\r\n", line_end) else 1)
            closing = _STRING_END.match(text, next_line)
            if closing is not None:
                message = (
                    "line break inside a string: a string ends on the line it starts (write `\\n` for a line break)"
                )
                return message, line_end, line_end + 1, closing.end()
        return 'unterminated string: a string must end with `"` on the line it starts', pos, line_end, line_end
    if char == "'":
        return "strings use double quotes: `\"...\"`, not `'...'`", pos, pos + 1, pos + 1
    if text.startswith("--", pos):
        message = "unfinished long comment: it needs its closing `]]` (with as many `=` as it opened with)"
        return message, pos, line_end, len(text)
    if char == "+":
        return "a number may not start with `+` (write `1`, not `+1`)", pos, pos + 1, pos + 1
    if char == "-" and not text[pos + 1 : pos + 2].isdigit() and text[pos + 1 : pos + 2] != ".":
        return "`-` must stand directly before a number", pos, pos + 1, pos + 1
    if char == "." and not text[pos + 1 : pos + 2].isdigit():
        if pos > 0 and (text[pos - 1].isalnum() or text[pos - 1] == "_"):
            message = 'a name cannot contain `.`: quote the key (`"a.b" = ...`) or use a nested table'
            return message, pos, pos + 1, pos + 1
        return "unexpected character `.`", pos, pos + 1, pos + 1
    if char.isdigit() or char in ".-":
        match = _MALFORMED_NUMBER.match(text, pos)
        end = match.end() if match else pos + 1
        numeral = text[pos:end]
        shown = numeral if len(numeral) <= 40 else numeral[:37] + "..."
        if "-" in numeral.lstrip("-").replace("e-", "").replace("E-", ""):
            message = f"malformed number `{shown}`: there is no arithmetic here; separate numbers with `,`"
            return message, pos, end, end
        return f"malformed number `{shown}`", pos, end, end
    if char.isprintable() and not char.isspace():
        return f"unexpected character `{char}`", pos, pos + 1, pos + 1
    return f"unexpected character U+{ord(char):04X}", pos, pos + 1, pos + 1
