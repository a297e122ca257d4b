"""Curves in documents: finding them, naming them, and reading each into a pure-Python view.

A table that has `input` or `output` is a curve (SPEC §3), at any depth of a document; it is
named by its dotted path from the top (`curve_0`, `model.parts.3.rotation`; array positions are
1-based numbers; a key that is not an identifier is written as a JSON string: `fx."muzzle
flash".scale`; the file itself, when it is a curve, has the empty path ""). Reading a curve runs
the curve rules of `targetcurves.rules` over it: their error-level findings make a curve
unusable, warnings do not.

Pure Python at import: numpy is loaded only by `curve_from_table` / `find_curves`, which build
`targetcurves.Curve` objects.
"""

from __future__ import annotations

import json
import math
import re
from collections import Counter
from collections.abc import Iterable
from dataclasses import dataclass, field
from itertools import chain, islice
from operator import lt
from typing import TYPE_CHECKING, Any

from .diagnostics import Diagnostic, ParseError
from .model import Table
from .source import Span
from .syntax import NumberTable

if TYPE_CHECKING:  # pragma: no cover
    from .curve import Curve

INTERPOLATIONS = ("step", "linear", "bezier")
BEHAVIOURS = ("constant", "gradient", "cycle", "oscillate", "cycle_relative")
#: The keys a curve uses, canonical spellings first; `*_behavior` is accepted with a warning.
CURVE_KEYS = ("input", "output", "in_tangent", "out_tangent", "interpolation", "pre_behaviour", "post_behaviour")
ALTERNATE_SPELLINGS = {"pre_behavior": "pre_behaviour", "post_behavior": "post_behaviour"}
KNOWN_KEYS = frozenset(CURVE_KEYS) | frozenset(ALTERNATE_SPELLINGS)

_NUMBER_TYPES = frozenset((int, float))
_MISSING = object()
_IDENTIFIER = re.compile(r"[A-Za-z_][A-Za-z0-9_]*\Z")
_INTEGER = re.compile(r"-?[0-9]+\Z")


# ---- dotted paths ------------------------------------------------------------------------------


def format_path(keys: Iterable[int | str]) -> str:
    """`("model", "parts", 3, "rotation")` → `model.parts.3.rotation`. A string key that is not
    an identifier is written as a JSON string (`"odd key"`, `"3"`), so every path reads back."""
    parts = []
    for key in keys:
        if type(key) is int:
            parts.append(str(key))
        elif _IDENTIFIER.match(key):
            parts.append(key)
        else:
            parts.append(json.dumps(key, ensure_ascii=False))
    return ".".join(parts)


def parse_path(text: str) -> tuple[int | str, ...]:
    """The keys of a dotted path (the inverse of `format_path`). Raises ValueError."""
    if text == "":
        return ()
    if '"' not in text and not text.endswith(".") and ".." not in text:
        # no quoted key (most paths): the parts are names and integers
        return tuple(_plain_key(part, text) for part in text.split("."))
    keys: list[int | str] = []
    position = 0
    decoder = json.JSONDecoder()
    while True:
        if text.startswith('"', position):
            try:
                key, position = decoder.raw_decode(text, position)
            except ValueError:
                raise ValueError(f"unterminated quoted key at character {position + 1} of `{text}`") from None
            keys.append(key)
        else:
            end = text.find(".", position)
            end = len(text) if end < 0 else end
            keys.append(_plain_key(text[position:end], text))
            position = end
        if position == len(text):
            return tuple(keys)
        if text[position] != ".":
            raise ValueError(f"expected `.` at character {position + 1} of `{text}`")
        position += 1
        if position == len(text):
            raise ValueError(f"`{text}` ends with `.`")


def _plain_key(part: str, text: str) -> int | str:
    if _INTEGER.match(part):
        return int(part)
    if _IDENTIFIER.match(part):
        return part
    raise ValueError(f"`{part}` in `{text}` is neither a name nor a number; quote such keys: {json.dumps(part)}")


def is_curve_table(table: Table) -> bool:
    return "input" in table or "output" in table


def find_curve_tables(table: Table) -> list[tuple[str, Table]]:
    """Every curve of a document, in document order, with its dotted path. A curve's own
    sub-tables are its parts, not further curves: the search does not descend into curves."""
    found: list[tuple[str, Table]] = []
    # Depth-first without recursion: documents nest up to 256 levels (more across includes).
    stack: list[tuple[tuple, Table]] = [((), table)]
    while stack:
        keys, current = stack.pop()
        if is_curve_table(current):
            found.append((format_path(keys), current))
            continue
        children = [(keys + (key,), value) for key, value in current.items() if type(value) is Table]
        stack.extend(reversed(children))
    return found


# ---- what reading one curve finds ------------------------------------------------------------


@dataclass
class ItemsFacts:
    """One key of a curve whose value should be a table of items (numbers, rows or strings)."""

    key: str
    #: "missing", "wrong-type" (not a table) or "table"
    kind: str
    value: Any = None
    #: the array part (items 1..n)
    items: list = field(default_factory=list)
    #: keys of the table outside 1..n: a curve's item tables are lists
    extra_keys: list = field(default_factory=list)
    #: 1-based positions of items of the wrong type
    bad: list[int] = field(default_factory=list)
    #: (position, inner position or None) of items that are not finite numbers
    nonfinite: list[tuple[int, int | None]] = field(default_factory=list)

    @property
    def is_table(self) -> bool:
        return self.kind == "table"

    @property
    def clean(self) -> bool:
        """A table whose items all have the right type and are finite."""
        return self.kind == "table" and not self.extra_keys and not self.bad and not self.nonfinite


@dataclass
class RowsFacts(ItemsFacts):
    """An item table whose items may be rows (tables of numbers): `output`, the tangents."""

    #: True: the items are numbers (a scalar `output`)
    scalar: bool = False
    #: 1-based positions of the kind in the minority: numbers among rows or rows among numbers
    mixed: list[int] = field(default_factory=list)
    #: the number of numbers of each row item (None for a non-row)
    lengths: list = field(default_factory=list)
    #: (row, position) of row entries that are not numbers; (row, key) of rows' extra keys
    inner_bad: list[tuple[int, Any]] = field(default_factory=list)
    #: the rows' numbers as lists (None for an item that is not a row); empty when scalar
    rows: list = field(default_factory=list)

    @property
    def clean(self) -> bool:
        return super().clean and not self.mixed and not self.inner_bad


@dataclass
class BehaviourFacts:
    side: str  # "pre" or "post"
    canonical: str  # "pre_behaviour"
    #: the spellings present, in the order the curve writes them
    keys: list[str]
    #: the spelling whose value counts (the canonical one when both are present)
    key: str | None
    value: Any = None


def _finite(value) -> bool:
    try:
        return math.isfinite(value)
    except OverflowError:  # an int beyond any float
        return False


def _nonfinite_positions(numbers: list) -> list[int]:
    # One C-level pass decides the usual case: the sum of finite numbers is finite unless huge.
    if _all_finite(numbers):
        return []
    return [i for i, v in enumerate(numbers, 1) if type(v) in _NUMBER_TYPES and not _finite(v)]


def _read_table(curve: Table, key: str, facts_class=ItemsFacts):
    """The facts of a curve's table `key`, as far as its kind: missing, wrong-type, or a
    table with its items and extra keys."""
    value = curve.get(key, _MISSING)
    if value is _MISSING:
        return facts_class(key, "missing")
    if type(value) is not Table:
        return facts_class(key, "wrong-type", value)
    return facts_class(key, "table", value, value.array(), [k for k, _ in value.hash_items()])


def _read_numbers(curve: Table, key: str) -> ItemsFacts:
    facts = _read_table(curve, key)
    if facts.is_table:
        items = facts.items
        if not _NUMBER_TYPES.issuperset(map(type, items)):
            facts.bad = [i for i, v in enumerate(items, 1) if type(v) not in _NUMBER_TYPES]
        facts.nonfinite = [(i, None) for i in _nonfinite_positions(items)]
    return facts


def _read_rows(curve: Table, key: str, numbers_allowed: bool) -> RowsFacts:
    """`output` (numbers or rows; the kind most items have is the curve's, the others are
    `mixed`) or a tangent table (rows only: a number there is `bad`)."""
    facts = _read_table(curve, key, RowsFacts)
    if not facts.is_table:
        return facts
    value, items = facts.value, facts.items
    types = set(map(type, items))
    if numbers_allowed and types <= _NUMBER_TYPES:
        facts.scalar = True
        facts.nonfinite = [(i, None) for i in _nonfinite_positions(items)]
        return facts
    if types != {Table}:
        kinds = ["number" if t in _NUMBER_TYPES else "row" if t is Table else "bad" for t in map(type, items)]
        counts = Counter(k for k in kinds if k != "bad")
        scalar = numbers_allowed and counts["number"] > counts["row"]
        facts.scalar = scalar
        majority = "number" if scalar else "row"
        facts.bad = [i for i, k in enumerate(kinds, 1) if k == "bad" or (k == "number" and not numbers_allowed)]
        if numbers_allowed:
            facts.mixed = [i for i, k in enumerate(kinds, 1) if k not in ("bad", majority)]
        if scalar:
            numbers = [v if k == "number" else 0 for v, k in zip(items, kinds)]
            facts.nonfinite = [(i, None) for i in _nonfinite_positions(numbers)]
            facts.lengths = [None] * len(items)
            return facts
    lexed = _lexed_rows(value) if types == {Table} else None
    if lexed is not None:  # one token of numbers: no type to check, no extra keys
        rows = lexed
    else:
        rows = [v.array() if type(v) is Table else None for v in items]
        present = [r for r in rows if r is not None]
        if not _NUMBER_TYPES.issuperset(map(type, chain.from_iterable(present))):
            for i, row in enumerate(rows, 1):
                if row is not None:
                    facts.inner_bad.extend((i, j) for j, v in enumerate(row, 1) if type(v) not in _NUMBER_TYPES)
        for i, item in enumerate(items, 1):
            if type(item) is Table and not item.is_array:
                facts.inner_bad.extend((i, k) for k, _ in item.hash_items())
    facts.rows = rows
    facts.lengths = [len(r) if r is not None else None for r in rows] if lexed is None else list(map(len, rows))
    if not _all_finite(chain.from_iterable(r for r in rows if r is not None) if lexed is None else chain.from_iterable(rows)):
        for i, row in enumerate(rows, 1):
            if row is not None:
                facts.nonfinite.extend((i, j) for j in _nonfinite_positions(row))
    return facts


def _lexed_rows(table: Table) -> list[list] | None:
    """The rows of a table of rows that the lexer read as one token (`{ {0, 1}, {2, 3} }`):
    its lists of numbers as they are, without a call per row."""
    node = table.node
    if type(node) is NumberTable and node.nested and len(node.values) == table.array_length:
        return node.values
    return None


def _all_finite(numbers: Iterable) -> bool:
    try:
        return math.isfinite(sum(numbers))
    except (OverflowError, TypeError):
        return False


class cached_property:  # functools' without its lock (3.11 takes one on every read)
    """A property computed on first use and then kept in the instance."""

    def __init__(self, compute):
        self.compute = compute
        self.name = compute.__name__
        self.__doc__ = compute.__doc__

    def __get__(self, instance, owner=None):
        if instance is None:
            return self
        value = instance.__dict__[self.name] = self.compute(instance)
        return value


class CurveFacts:
    """What reading one curve table finds: the context every curve rule inspects.

    Each part is read once, on first use, in one pass over its items; positions (spans) are
    looked up only for findings.
    """

    def __init__(self, table: Table, path: str = ""):
        self.table = table
        self.path = path

    # ---- the parts ---------------------------------------------------------------------------

    @cached_property
    def input(self) -> ItemsFacts:
        return _read_numbers(self.table, "input")

    @cached_property
    def output(self) -> RowsFacts:
        return _read_rows(self.table, "output", numbers_allowed=True)

    @cached_property
    def in_tangent(self) -> RowsFacts:
        return _read_rows(self.table, "in_tangent", numbers_allowed=False)

    @cached_property
    def out_tangent(self) -> RowsFacts:
        return _read_rows(self.table, "out_tangent", numbers_allowed=False)

    def tangent(self, key: str) -> RowsFacts:
        return self.in_tangent if key == "in_tangent" else self.out_tangent

    @cached_property
    def interpolation(self) -> ItemsFacts:
        """kind "missing" (the default, linear), "string", "table" or "wrong-type"; `bad` are
        items that are not strings."""
        if type(self.table.get("interpolation")) is str:
            return ItemsFacts("interpolation", "string", self.table["interpolation"])
        facts = _read_table(self.table, "interpolation")
        facts.bad = [i for i, v in enumerate(facts.items, 1) if type(v) is not str]
        return facts

    @cached_property
    def unknown_interpolations(self) -> list[tuple[int | None, str]]:
        """(position or None for a curve-wide string, value) of interpolation names not known."""
        facts = self.interpolation
        if facts.kind == "string":
            return [] if facts.value in INTERPOLATIONS else [(None, facts.value)]
        if facts.kind == "table":
            return [(i, v) for i, v in enumerate(facts.items, 1) if type(v) is str and v not in INTERPOLATIONS]
        return []

    def behaviour(self, side: str) -> BehaviourFacts:
        return self.pre if side == "pre" else self.post

    @cached_property
    def pre(self) -> BehaviourFacts:
        return self._behaviour("pre")

    @cached_property
    def post(self) -> BehaviourFacts:
        return self._behaviour("post")

    def _behaviour(self, side: str) -> BehaviourFacts:
        canonical, alternate = f"{side}_behaviour", f"{side}_behavior"
        table = self.table
        keys = [k for k in table if k == canonical or k == alternate]
        key = canonical if canonical in keys else (alternate if keys else None)
        return BehaviourFacts(side, canonical, keys, key, table.get(key) if key else None)

    @cached_property
    def unknown_keys(self) -> list:
        return [k for k in self.table if k not in KNOWN_KEYS]

    # ---- derived facts -----------------------------------------------------------------------

    @property
    def point_count(self) -> int | None:
        """n, when `input` is a table (its array part); else None."""
        return len(self.input.items) if self.input.is_table else None

    @cached_property
    def dimension(self) -> int | None:
        """D: 1 for a scalar output, the row length most rows have; None when unknown."""
        output = self.output
        if not output.is_table or not output.items:
            return None
        if output.scalar:
            return 1
        lengths = [n for n in output.lengths if n is not None]
        if not lengths:
            return None
        return Counter(lengths).most_common(1)[0][0]

    @cached_property
    def methods(self) -> list[str] | None:
        """The per-point interpolation names (unknown ones included), or None when the
        interpolation is a curve-wide string, the default, or unreadable."""
        facts = self.interpolation
        return facts.items if facts.kind == "table" else None

    @cached_property
    def segment_methods(self) -> list[str] | None:
        """The interpolation of each segment when it can be told (n known); names as written."""
        n = self.point_count
        if n is None:
            return None
        facts = self.interpolation
        if facts.kind == "missing":
            return ["linear"] * max(n - 1, 0)
        if facts.kind == "string":
            return [facts.value] * max(n - 1, 0)
        if facts.kind == "table":
            return list(facts.items[: max(n - 1, 0)])
        return None

    @property
    def has_tangents(self) -> bool:
        return self.in_tangent.kind != "missing" or self.out_tangent.kind != "missing"

    @cached_property
    def geometry_ok(self) -> bool:
        """Points, outputs, tangents and per-point methods all well-formed and of one length:
        what the tangent checks need before they look at the numbers."""
        n = self.point_count
        if not n or not self.input.clean or not self.output.clean or len(self.output.items) != n:
            return False
        dimension = self.dimension
        if dimension is None or not self.output.scalar and self.output.lengths.count(dimension) != n:
            return False
        if not all(map(lt, self.input.items, islice(self.input.items, 1, None))):
            return False
        interpolation = self.interpolation
        if interpolation.kind == "wrong-type" or self.unknown_interpolations:
            return False
        if interpolation.kind == "table" and (not interpolation.clean or len(interpolation.items) != n):
            return False
        for tangent in (self.in_tangent, self.out_tangent):
            if tangent.kind == "missing":
                continue
            if not tangent.clean or len(tangent.items) != n:
                return False
            if tangent.lengths.count(2 * dimension) != n:
                return False
        return (self.in_tangent.kind == "missing") == (self.out_tangent.kind == "missing")

    # ---- positions (looked up only for findings) ----------------------------------------------

    def value_span(self, key) -> Span | None:
        """Where the curve's value of `key` is written."""
        return self.table.value_span(key)

    def key_span(self, key) -> Span | None:
        return self.table.key_span(key)

    def item_span(self, key: str, position, inner=None) -> Span | None:
        """Where item `position` (1-based) of the curve's table `key` is written, or entry
        `inner` of that item; an extra (non-list) key is found by its key."""
        table = self.table.get(key)
        if type(table) is not Table:
            return self.value_span(key)
        if inner is None:
            if type(position) is int and 1 <= position <= table.array_length:
                return table.value_span(position)
            return table.key_span(position) or table.span
        row = table.get(position)
        if type(row) is not Table:
            return table.value_span(position)
        if type(inner) is int and 1 <= inner <= row.array_length:
            return row.value_span(inner)
        return row.key_span(inner) or row.span

    def item_text(self, key: str, position, inner=None) -> str:
        """An item's source text (a numeral as written), or its Python form when unknown."""
        span = self.item_span(key, position, inner)
        if span is not None:
            return span.text
        table = self.table.get(key)
        value = table.get(position) if type(table) is Table else None
        if inner is not None and type(value) is Table:
            value = value.get(inner)
        return repr(value)

    @property
    def curve_span(self) -> Span | None:
        return self.table.span

    @property
    def notes(self) -> tuple[str, ...]:
        """The note every finding of this curve carries: which curve it is."""
        return (f"in the curve `{self.path}`",) if self.path else ()


# ---- the record ------------------------------------------------------------------------------


@dataclass
class CurveRecord:
    """A curve as read from a document: the normalised pure-Python view and what was found.

    When the curve is unusable (an error-level finding), the view holds what could be read and
    `usable` is False; `to_curve()` raises `CurveError` then.
    """

    path: str
    table: Table
    diagnostics: list[Diagnostic]
    #: the inputs x_0..x_{n-1} (None when unreadable)
    input: list | None = None
    #: n numbers (a scalar curve) or n lists of D numbers
    output: list | None = None
    dimension: int | None = None
    is_scalar: bool = True
    #: n lists of 2·D numbers: absolute handle positions (input, output) per dimension
    in_tangent: list | None = None
    out_tangent: list | None = None
    #: the curve-wide method, or one per point (the last point's is never used)
    interpolation: str | list[str] = "linear"
    pre: str = "constant"
    post: str = "constant"
    #: the key spelling each behaviour was read from (None: not given, the default applies)
    pre_key: str | None = None
    post_key: str | None = None

    @property
    def usable(self) -> bool:
        return not any(d.severity == "error" for d in self.diagnostics)

    @property
    def errors(self) -> list[Diagnostic]:
        return [d for d in self.diagnostics if d.severity == "error"]

    @property
    def warnings(self) -> list[Diagnostic]:
        return [d for d in self.diagnostics if d.severity != "error"]

    @property
    def point_count(self) -> int | None:
        return len(self.input) if self.input is not None else None

    @property
    def segment_interpolation(self) -> tuple[str, ...]:
        """The method of each of the n−1 segments."""
        n = self.point_count or 0
        if isinstance(self.interpolation, str):
            return (self.interpolation,) * max(n - 1, 0)
        return tuple(self.interpolation[: max(n - 1, 0)])

    @property
    def outputs(self) -> list[list]:
        """The outputs as n rows of D numbers (a scalar curve's too)."""
        if self.output is None:
            return []
        return [[y] for y in self.output] if self.is_scalar else self.output

    def to_curve(self) -> Curve:
        """The numeric `targetcurves.Curve` (imports numpy). Raises CurveError when unusable."""
        if not self.usable:
            raise CurveError(self.path, self.errors)
        from .curve import Curve

        return Curve(
            self.input,
            self.output,
            self.in_tangent,
            self.out_tangent,
            self.interpolation,
            self.pre,
            self.post,
            name=self.path,
        )


class CurveError(ParseError):
    """A curve that cannot be evaluated: carries its error-level findings (`diagnostics`)."""

    def __init__(self, path: str, diagnostics: list[Diagnostic]):
        self.path = path
        if not diagnostics:
            diagnostics = [Diagnostic("TC110", f"`{path}` is not a curve")]
        super().__init__(diagnostics)


def read_curve(table: Table, path: str = "") -> CurveRecord:
    """Read one curve table: run every curve rule over it and build the normalised view."""
    from .rules import check_curve

    facts = CurveFacts(table, path)
    diagnostics = check_curve(facts)
    record = CurveRecord(path, table, diagnostics)
    if facts.input.is_table:
        record.input = facts.input.items
    output = facts.output
    if output.is_table:
        record.is_scalar = output.scalar
        record.dimension = facts.dimension
        record.output = output.items if output.scalar else _rows_or_items(output)
    for key in ("in_tangent", "out_tangent"):
        tangent = facts.tangent(key)
        if tangent.is_table:
            setattr(record, key, _rows_or_items(tangent))
    interpolation = facts.interpolation
    if interpolation.kind == "string":
        record.interpolation = interpolation.value
    elif interpolation.kind == "table":
        record.interpolation = list(interpolation.items)
    for side in ("pre", "post"):
        behaviour = facts.behaviour(side)
        setattr(record, f"{side}_key", behaviour.key)
        if type(behaviour.value) is str:
            setattr(record, side, behaviour.value)
    return record


def _rows_or_items(part: RowsFacts) -> list:
    """Each item as a list of numbers where it is a row, else as it is."""
    return [row if row is not None else item for row, item in zip(part.rows, part.items)]


def read_clean_curve(table: Table, path: str = "") -> CurveRecord | None:
    """The record `read_curve` gives for a plainly well-formed curve, found without running
    the rules; None for any curve that needs their judgement (then call `read_curve`).

    Plainly well-formed is what no error-level curve rule objects to: `input` a non-empty
    list of finite, strictly increasing numbers; `output` as many finite numbers, or as many
    rows of D >= 1 finite numbers; both tangent tables or neither, each as many rows of 2·D
    finite numbers; `interpolation` missing, a known name or a list of as many known names;
    each behaviour spelled once, a known name; and tangents wherever a segment is bezier.
    Anything else (a finding, or a doubt, such as a sum of finite numbers that overflows)
    gives None. The record's fields are those `read_curve` gives; its `diagnostics` are
    empty: the warning-level rules are not run (converters refuse only errors)."""
    inputs = table.get("input")
    if type(inputs) is not Table or not inputs.is_array:
        return None
    xs = inputs.array()
    n = len(xs)
    if not n or not _NUMBER_TYPES.issuperset(map(type, xs)) or not _all_finite(xs):
        return None
    if n > 1 and not all(map(lt, xs, islice(xs, 1, None))):
        return None
    record = CurveRecord(path, table, [], input=xs)
    outputs = _clean_rows(table.get("output"), n, None)
    if outputs is None:
        return None
    record.is_scalar, record.dimension, record.output = outputs
    in_tangent, out_tangent = table.get("in_tangent", _MISSING), table.get("out_tangent", _MISSING)
    if (in_tangent is _MISSING) != (out_tangent is _MISSING):
        return None
    if in_tangent is not _MISSING:
        size = 2 * record.dimension
        in_rows, out_rows = _clean_rows(in_tangent, n, size), _clean_rows(out_tangent, n, size)
        if in_rows is None or out_rows is None:
            return None
        record.in_tangent, record.out_tangent = in_rows[2], out_rows[2]
    interpolation = table.get("interpolation", _MISSING)
    if type(interpolation) is str:
        if interpolation not in INTERPOLATIONS:
            return None
        record.interpolation = interpolation
        bezier = interpolation == "bezier" and n > 1
    elif type(interpolation) is Table:
        methods = interpolation.array()
        if not interpolation.is_array or len(methods) != n or not _STR.issuperset(map(type, methods)):
            return None
        if not _INTERPOLATION_SET.issuperset(methods):
            return None
        record.interpolation = list(methods)
        bezier = "bezier" in islice(methods, n - 1)
    elif interpolation is _MISSING:
        bezier = False
    else:
        return None
    if bezier and in_tangent is _MISSING:
        return None
    for side, canonical, alternate in _BEHAVIOUR_KEYS:
        value = table.get(canonical, _MISSING)
        key = canonical
        if alternate in table:
            if value is not _MISSING:
                return None  # both spellings: conflicting-spelling
            value, key = table[alternate], alternate
        if value is _MISSING:
            continue
        if type(value) is not str or value not in BEHAVIOURS:
            return None
        if side == "pre":
            record.pre, record.pre_key = value, key
        else:
            record.post, record.post_key = value, key
    return record


_INTERPOLATION_SET = frozenset(INTERPOLATIONS)
_STR = frozenset((str,))
_BEHAVIOUR_KEYS = (("pre", "pre_behaviour", "pre_behavior"), ("post", "post_behaviour", "post_behavior"))


def _clean_rows(value, n: int, size: int | None):
    """(scalar, D, items) of a plainly well-formed `output` (size None: numbers or rows of
    any one length D >= 1) or tangent table (rows of `size` numbers); None otherwise."""
    if type(value) is not Table or not value.is_array or value.array_length != n:
        return None
    lexed = _lexed_rows(value)
    if lexed is not None:
        rows = lexed
    else:
        items = value.array()
        types = set(map(type, items))
        if size is None and types <= _NUMBER_TYPES:
            return (True, 1, items) if _all_finite(items) else None
        if types != {Table} or not all(item.is_array for item in items):
            return None
        rows = [item.array() for item in items]
        if not _NUMBER_TYPES.issuperset(map(type, chain.from_iterable(rows))):
            return None
    lengths = set(map(len, rows))
    if len(lengths) != 1:
        return None
    (length,) = lengths
    if length == 0 or (size is not None and length != size):
        return None
    if not _all_finite(chain.from_iterable(rows)):
        return None
    return False, length, list(rows)


def read_curves(table: Table) -> list[CurveRecord]:
    """Every curve of a document, read (usable or not), in document order."""
    return [read_curve(curve, path) for path, curve in find_curve_tables(table)]


def curve_from_table(table: Table, path: str = "") -> Curve:
    """The `targetcurves.Curve` of one curve table; raises CurveError (a ValueError carrying
    the findings, like ParseError) when the curve is unusable."""
    return read_curve(table, path).to_curve()


def find_curves(table: Table) -> dict[str, Curve]:
    """Every usable curve of a document by dotted path (unusable ones are left out: lint them,
    or use `read_curves` to see why)."""
    if not isinstance(table, Table):
        raise TypeError(f"find_curves() takes a Table (from targetcurves.load or loads), not {type(table).__name__}")
    curves = {}
    for record in read_curves(table):
        if record.usable:
            curves[record.path] = record.to_curve()
    return curves


__all__ = [
    "BEHAVIOURS",
    "CURVE_KEYS",
    "INTERPOLATIONS",
    "CurveError",
    "CurveFacts",
    "CurveRecord",
    "curve_from_table",
    "find_curve_tables",
    "find_curves",
    "format_path",
    "parse_path",
    "read_clean_curve",
    "read_curve",
    "read_curves",
]
