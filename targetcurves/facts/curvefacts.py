"""What reading one curve table finds: `CurveFacts`, the view every curve rule inspects.

Each part of a curve (its inputs, outputs, tangents, interpolation, behaviours) is read once, on
first use, in one pass over its items, into plain facts (kinds, items, the positions of items of
the wrong type or not finite); positions in the text are looked up only for findings. The rules
(`targetcurves.rules`) judge these facts; nothing here decides what is valid. Pure Python.
"""

from __future__ import annotations

import math
from collections import Counter
from collections.abc import Callable, Iterable, Sequence
from itertools import chain, islice
from operator import lt
from typing import Any, Generic, TypeVar, cast, overload

from ..core.codes import Code
from ..core.diagnostics import Diagnostic, ParseError
from ..core.records import Record
from ..core.source import Span
from ..data.model import Key, Table
from .constants import INTERPOLATIONS, KNOWN_KEYS
from .declared import CurveDeclaration
from .methods import segment_methods

_NUMBER_TYPES = frozenset((int, float))
_T = TypeVar("_T")


class MissingKeyCode(Code):
    """A curve without the keys a curve must have (docs/curves.md); the rule of this code
    (`targetcurves.rules`, TC110) refines this class."""

    code = "TC110"
    name = "missing-key"


class CurveError(ParseError):
    """A curve that cannot be evaluated: carries its error-level findings (`diagnostics`)."""

    def __init__(self, path: str, diagnostics: list[Diagnostic]):
        self.path = path
        if not diagnostics:
            diagnostics = [Diagnostic(MissingKeyCode.code, f"`{path}` is not a curve")]
        super().__init__(diagnostics)
        if all(d.span is None and d.path is None for d in self.diagnostics):
            # a curve made in code (`Curve(...)`): no file to point at, the findings say it all
            where = f"curve `{path}`: " if path else ""
            self.args = ("; ".join(f"{where}{d.code} {d.message}" for d in self.diagnostics),)


_MISSING = object()


class ItemsFacts(Record):
    """One key of a curve whose value should be a table of items (numbers, rows or strings)."""

    __slots__ = ("key", "kind", "value", "items", "extra_keys", "bad", "nonfinite")
    key: str
    #: "missing", "wrong-type" (not a table) or "table"
    kind: str
    value: Any
    #: the array part (items 1..n)
    items: list[Any]
    #: keys of the table outside 1..n: a curve's item tables are lists
    extra_keys: list[Key]
    #: 1-based positions of items of the wrong type
    bad: list[int]
    #: (position, inner position or None) of items that are not finite numbers
    nonfinite: list[tuple[int, int | None]]

    def __init__(
        self,
        key: str,
        kind: str,
        value: Any = None,
        items: list[Any] | None = None,
        extra_keys: list[Key] | None = None,
        bad: list[int] | None = None,
        nonfinite: list[tuple[int, int | None]] | None = None,
    ) -> None:
        self.key = key
        self.kind = kind
        self.value = value
        self.items = [] if items is None else items
        self.extra_keys = [] if extra_keys is None else extra_keys
        self.bad = [] if bad is None else bad
        self.nonfinite = [] if nonfinite is None else nonfinite

    @property
    def is_table(self) -> bool:
        return self.kind == "table"

    @property
    def clean(self) -> bool:
        """A table whose items all have the right type and are finite."""
        return self.kind == "table" and not self.extra_keys and not self.bad and not self.nonfinite


class RowsFacts(ItemsFacts):
    """An item table whose items may be rows (tables of numbers): `output`, the tangents."""

    __slots__ = ("scalar", "mixed", "lengths", "inner_bad", "rows")
    #: True: the items are numbers (a scalar `output`)
    scalar: bool
    #: 1-based positions of the kind in the minority: numbers among rows or rows among numbers
    mixed: list[int]
    #: the number of numbers of each row item (None for a non-row)
    lengths: list[int | None]
    #: (row, position) of row entries that are not numbers; (row, key) of rows' extra keys
    inner_bad: list[tuple[int, Any]]
    #: the rows' numbers as lists (None for an item that is not a row); empty when scalar
    rows: list[list[Any] | None]

    def __init__(self, key: str, kind: str, value: Any = None, items: list[Any] | None = None, *more: Any) -> None:
        # the rows' facts start empty: _read_rows fills them in
        super().__init__(key, kind, value, items, *more)
        self.scalar = False
        self.mixed = []
        self.lengths = []
        self.inner_bad = []
        self.rows = []

    @property
    def clean(self) -> bool:
        return super().clean and not self.mixed and not self.inner_bad


class BehaviourFacts(Record):
    __slots__ = ("side", "canonical", "keys", "key", "value")
    side: str  # "pre" or "post"
    canonical: str  # "pre_behaviour"
    #: the spellings present, in the order the curve writes them
    keys: list[str]
    #: the spelling whose value counts (the canonical one when both are present)
    key: str | None
    value: Any

    def __init__(self, side: str, canonical: str, keys: list[str], key: str | None, value: Any = None) -> None:
        self.side = side
        self.canonical = canonical
        self.keys = keys
        self.key = key
        self.value = value


def _finite(value: Any) -> bool:
    try:
        return math.isfinite(value)
    except OverflowError:  # an int beyond any float
        return False


def _nonfinite_positions(numbers: list[Any]) -> list[int]:
    # One C-level pass decides the usual case: the sum of finite numbers is finite unless huge.
    if _all_finite(numbers):
        return []
    return [i for i, v in enumerate(numbers, 1) if type(v) in _NUMBER_TYPES and not _finite(v)]


_Facts = TypeVar("_Facts", bound=ItemsFacts)


def _read_table(curve: Table, key: str, facts_class: type[_Facts]) -> _Facts:
    """The facts of a curve's table `key`, as far as its kind: missing, wrong-type, or a
    table with its items and extra keys."""
    value = curve.get(key, _MISSING)
    if value is _MISSING:
        return facts_class(key, "missing")
    if type(value) is not Table:
        return facts_class(key, "wrong-type", value)
    return facts_class(key, "table", value, value.array(), [k for k, _ in value.hash_items()])


def _read_numbers(curve: Table, key: str) -> ItemsFacts:
    facts = _read_table(curve, key, ItemsFacts)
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
            numbers = [v if k == "number" else 0 for v, k in zip(items, kinds, strict=True)]
            facts.nonfinite = [(i, None) for i in _nonfinite_positions(numbers)]
            facts.lengths = [None] * len(items)
            return facts
    lexed = _lexed_rows(value) if types == {Table} else None
    rows: list[list[Any] | None]
    if lexed is not None:  # one token of numbers: no type to check, no extra keys
        rows = cast("list[list[Any] | None]", lexed)  # rows of numbers, none missing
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
    facts.lengths = [len(r) if r is not None else None for r in rows] if lexed is None else list(map(len, lexed))
    if not _all_finite(
        chain.from_iterable(r for r in rows if r is not None) if lexed is None else chain.from_iterable(lexed)
    ):
        for i, row in enumerate(rows, 1):
            if row is not None:
                facts.nonfinite.extend((i, j) for j in _nonfinite_positions(row))
    return facts


def _lexed_rows(table: Table) -> list[list[Any]] | None:
    """The rows of a table of rows held as one block (read as one token, `{ {0, 1}, {2, 3} }`,
    or made by `Table.from_rows`): its lists of numbers as they are, without a call per row."""
    return table.number_rows()


def _all_finite(numbers: Iterable[Any]) -> bool:
    try:
        return math.isfinite(sum(numbers))
    except (OverflowError, TypeError):
        return False


class cached_property(Generic[_T]):  # functools' without its lock (3.11 takes one on every read)
    """A property computed on first use and then kept in the instance."""

    def __init__(self, compute: Callable[[Any], _T]) -> None:
        self.compute = compute
        self.name = compute.__name__
        self.__doc__ = compute.__doc__

    @overload
    def __get__(self, instance: None, owner: type | None = None) -> cached_property[_T]: ...
    @overload
    def __get__(self, instance: object, owner: type | None = None) -> _T: ...
    def __get__(self, instance: object, owner: type | None = None) -> _T | cached_property[_T]:
        if instance is None:
            return self
        value = instance.__dict__[self.name] = self.compute(instance)
        return value


class CurveFacts:
    """What reading one curve table finds: the context every curve rule inspects.

    Each part is read once, on first use, in one pass over its items; positions (spans) are
    looked up only for findings.
    """

    def __init__(self, table: Table, path: str = "", declaration: CurveDeclaration | None = None):
        self.table = table
        self.path = path
        #: what the project declares the curve means (docs/schema.md), when the caller knows
        #: it (the lint engine does; the readers do not: validity never depends on it)
        self.declaration = declaration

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
        facts = _read_table(self.table, "interpolation", ItemsFacts)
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
        keys = [k for k in table if k in (canonical, alternate)]
        key = canonical if canonical in keys else (alternate if keys else None)
        return BehaviourFacts(side, canonical, keys, key, table.get(key) if key else None)

    @cached_property
    def unknown_keys(self) -> list[Key]:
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
        most: int = Counter(lengths).most_common(1)[0][0]
        return most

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
            return segment_methods(None, n)
        if facts.kind == "string":
            return segment_methods(facts.value, n)
        if facts.kind == "table":
            return segment_methods(facts.items, n)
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

    def value_span(self, key: Key) -> Span | None:
        """Where the curve's value of `key` is written."""
        return self.table.value_span(key)

    def key_span(self, key: Key) -> Span | None:
        return self.table.key_span(key)

    def item_span(self, key: str, position: Key, inner: Key | None = None) -> Span | None:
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

    def item_spans(self, key: str, position: Key, inners: Sequence[Key]) -> list[Span | None]:
        """`item_span(key, position, inner)` for each of `inners`, the item looked up once: a
        finding that names several numbers of one row (TC114's handle and its fix) asks for them
        together."""
        table = self.table.get(key)
        if type(table) is not Table:
            return [self.value_span(key)] * len(inners)
        row = table.get(position)
        if type(row) is not Table:
            return [table.value_span(position)] * len(inners)
        length = row.array_length
        return [
            row.value_span(inner) if type(inner) is int and 1 <= inner <= length else row.key_span(inner) or row.span
            for inner in inners
        ]

    def items_placed(self, key: str, position: Key, inners: Sequence[Key]) -> bool:
        """Whether `item_spans(key, position, inners)` holds no None, told without finding
        the spans when the row was read as one token of numbers (a fix that only asks whether
        it could be written, docs/lint.md#parallel-runs)."""
        table = self.table.get(key)
        row = table.get(position) if type(table) is Table else None
        if type(row) is Table and row.numbers_placed:
            length = row.array_length
            for inner in inners:
                if type(inner) is not int or not 1 <= inner <= length:
                    break
            else:
                return True
        return all(span is not None for span in self.item_spans(key, position, inners))

    def item_text(self, key: str, position: Key, inner: Key | None = None) -> str:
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

    @cached_property
    def notes(self) -> tuple[str, ...]:
        """The note every finding of this curve carries: which curve it is (one tuple a curve)."""
        return (f"in the curve `{self.path}`",) if self.path else ()


# ---- the cheap view: plainly readable parts ------------------------------------------------

#: A part of a curve that the curve does not have (distinct from None: not plainly readable).
ABSENT: Any = _MISSING


class PlainCurve:
    """A curve's parts as plain Python values, read in a few C-level passes without building
    `CurveFacts`; a part that is not plainly readable (an item of an unexpected type, a table with
    keys outside 1..n) is None, and one the curve does not have is `ABSENT`.

    It decides nothing: each error-level rule has a `plainly_fine(plain)` predicate over this
    view (True only when its `check` certainly finds nothing), and `targetcurves.curves.reader` builds a
    curve's record from it when every one of them says fine. Anything in doubt is left to the
    rules themselves.
    """

    def __init__(self, table: Table):
        self.table = table

    @cached_property
    def inputs(self) -> list[Any] | None:
        value = self.table.get("input", _MISSING)
        if value is _MISSING:
            return ABSENT  # type: ignore[no-any-return]
        if type(value) is not Table or not value.is_array:
            return None
        items = value.array()
        return items if _NUMBER_TYPES.issuperset(map(type, items)) else None

    @cached_property
    def outputs(self) -> tuple[bool, list[Any]] | None:
        """(scalar, the numbers or the rows of numbers)."""
        value = self.table.get("output", _MISSING)
        if value is _MISSING:
            return ABSENT  # type: ignore[no-any-return]
        rows = _plain_rows(value, numbers_allowed=True)
        if rows is None:
            return None
        return rows

    @cached_property
    def dimension(self) -> int | None:
        """D: 1 for scalar outputs, the rows' one length; None when unknown or not one."""
        outputs = self.outputs
        if outputs is None or outputs is ABSENT:
            return None
        scalar, items = outputs
        if scalar:
            return 1
        lengths = set(map(len, items))
        return lengths.pop() if len(lengths) == 1 else None

    def tangent(self, key: str) -> list[list[Any]] | None:
        return self.in_tangent if key == "in_tangent" else self.out_tangent

    @cached_property
    def in_tangent(self) -> list[list[Any]] | None:
        return self._tangent("in_tangent")

    @cached_property
    def out_tangent(self) -> list[list[Any]] | None:
        return self._tangent("out_tangent")

    def _tangent(self, key: str) -> list[list[Any]] | None:
        value = self.table.get(key, _MISSING)
        if value is _MISSING:
            return ABSENT  # type: ignore[no-any-return]
        rows = _plain_rows(value, numbers_allowed=False)
        return None if rows is None else rows[1]

    @cached_property
    def interpolation(self) -> str | list[str] | None:
        """The curve-wide name, the per-point names, `ABSENT`, or None."""
        value = self.table.get("interpolation", _MISSING)
        if value is _MISSING:
            return ABSENT  # type: ignore[no-any-return]
        if type(value) is str:
            return value
        if type(value) is not Table or not value.is_array:
            return None
        names = value.array()
        return names if _STR.issuperset(map(type, names)) else None

    def behaviour(self, side: str) -> tuple[str | None, Any]:
        """(the key the behaviour is read from, or None when not given; its value)."""
        canonical = f"{side}_behaviour"
        table = self.table
        if canonical in table:
            return canonical, table[canonical]
        alternate = f"{side}_behavior"
        if alternate in table:
            return alternate, table[alternate]
        return None, None

    @cached_property
    def all_finite(self) -> bool:
        """Every number of the readable numeric parts is finite (one summing pass; a sum that
        overflows is a doubt: False)."""
        numbers: list[Iterable[Any]] = []
        if type(self.inputs) is list:
            numbers.append(self.inputs)
        outputs = self.outputs
        if type(outputs) is tuple:
            numbers.append(outputs[1] if outputs[0] else chain.from_iterable(outputs[1]))
        for rows in (self.in_tangent, self.out_tangent):
            if type(rows) is list:
                numbers.append(chain.from_iterable(rows))
        return all(_all_finite(part) for part in numbers)


_STR = frozenset((str,))


def _plain_rows(value: Any, numbers_allowed: bool) -> tuple[bool, list[Any]] | None:
    """(scalar, items) of an array table of numbers (if allowed) or of array tables of numbers;
    None for anything else."""
    if type(value) is not Table or not value.is_array:
        return None
    lexed = _lexed_rows(value)
    if lexed is not None:
        return False, lexed
    items = value.array()
    types = set(map(type, items))
    if numbers_allowed and types <= _NUMBER_TYPES:
        return True, items
    if types != {Table} or not all(item.is_array for item in items):
        return None
    rows = [item.array() for item in items]
    if not _NUMBER_TYPES.issuperset(map(type, chain.from_iterable(rows))):
        return None
    return False, rows


__all__ = ["ABSENT", "BehaviourFacts", "CurveError", "CurveFacts", "ItemsFacts", "PlainCurve", "RowsFacts"]
