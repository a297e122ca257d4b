"""The data model: Lua-like tables of numbers, strings, booleans and tables.

A `Table` keeps an array part (keys 1..n, in a list) and a hash part (any other int or str
key, in insertion order). Every value can lead back to the syntax it came from: `value_span`,
`key_span` and `entry` answer for any key, also for each single number of a table that the
lexer read as one token (found again from the token's text only when asked).
"""

from __future__ import annotations

import math
from collections.abc import Iterator
from typing import Any

from ..core.gcpause import gc_paused
from ..core.source import Span
from ..text.syntax import Keyed, NumberTable, Positional

Key = int | str
_MISSING = object()


class Table:
    """An ordered Lua-like table. Keys are int or str; values are None (a positional nil),
    bool, int, float, str or Table."""

    __slots__ = ("_seq", "_hash", "_origins", "node", "_row", "_rows", "_head")

    def __init__(self, items: dict[Key, Any] | list[Any] | None = None) -> None:
        self._seq: list[Any] = []
        self._hash: dict[Key, Any] = {}
        #: key -> the syntax entry it came from; None for a table read as one number token
        self._origins: dict[Key, Keyed | Positional] | None = {}
        #: the TableNode / NumberTable / Document this table was written as (None if made in code)
        self.node: Any = None
        self._row: int | None = None
        #: the rows of a number matrix whose row Tables are not made yet (see _of_matrix)
        self._rows: list[list[Any]] | None = None
        #: the NumberTable of the table's leading numbers, when read as one token
        self._head: NumberTable | None = None
        if isinstance(items, list):
            self._seq = [_plain(value) for value in items]  # keys 1..n into an empty table: what _set would build
        elif isinstance(items, dict):
            for key, value in items.items():
                self._set(_plain(key), _plain(value))

    @classmethod
    def _of_numbers(cls, values: list[Any], node: NumberTable, row: int | None) -> Table:
        table = cls.__new__(cls)
        table._seq = values
        table._hash = {}
        table._origins = None
        table.node = node
        table._row = row
        table._rows = None
        table._head = None
        return table

    @classmethod
    def _of_matrix(cls, rows: list[list[Any]], node: NumberTable | None) -> Table:
        """A table of rows of numbers. Most such tables (outputs, tangents) are only ever read
        whole, by to_python or a curve: the row Tables are made on first use of `_seq`."""
        table = cls.__new__(cls)
        table._hash = {}
        table._origins = None
        table.node = node
        table._row = None
        table._rows = rows
        table._head = None
        return table

    def __getattr__(self, name: str) -> Any:
        # Only reached for a slot never set: `_seq` of a matrix whose rows are not made yet.
        if name == "_seq" and self._rows is not None:
            node = self.node
            seq = [Table._of_numbers(row, node, r) for r, row in enumerate(self._rows)]
            self._seq = seq
            self._rows = None
            return seq
        raise AttributeError(f"{type(self).__name__!r} object has no attribute {name!r}")

    # ---- building (used by the loader, the converters, and code that makes documents) -------

    @classmethod
    def from_rows(cls, rows: list[list[Any]]) -> Table:
        """A table of rows of numbers (`{ {0, 1}, {2, 3} }`) made in code, held as one block:
        a Table per row is made only when a row is asked for (`number_rows` reads them as they
        are). The lists are kept, not copied: don't modify them."""
        return cls._of_matrix(rows, None)

    def number_rows(self) -> list[list[Any]] | None:
        """The rows of a table of rows of numbers held as one block (read as one token, or made
        by `from_rows`) as lists, without a call per row; None for any other table. Don't
        modify them."""
        if self._rows is not None:
            return self._rows
        node = self.node
        if type(node) is NumberTable and node.nested and len(node.values) == len(self._seq):
            values: list[list[Any]] = node.values
            return values
        return None

    def set(self, key: Key, value: Any, origin: Keyed | Positional | None = None) -> None:
        """Set `key` to `value`, as an assignment in a file does: an int key n+1 extends the
        array part (and pulls in n+2, n+3... from the hash part). `value` is None, bool, int,
        float, str or Table (None is a nil kept in place, as a positional `nil` is; `delete`
        removes a key). `origin`: the syntax entry it was read from (the loader's)."""
        self._set(key, value, origin)

    def delete(self, key: Key) -> None:
        """Remove `key`, as `key = nil` does in a file (see `_delete`)."""
        self._delete(key)

    def _set(self, key: Key, value: Any, origin: Keyed | Positional | None = None) -> None:
        """Set a key; an int key n+1 extends the array part and pulls in n+2, n+3... ."""
        if type(key) is bool or not isinstance(key, (int, str)):
            raise TypeError(f"table keys are int or str, not {type(key).__name__}")
        seq = self._seq
        if type(key) is int and 1 <= key <= len(seq) + 1:
            if key <= len(seq):
                seq[key - 1] = value
            else:
                seq.append(value)
                self._hash.pop(key, None)
                nxt = key + 1
                while nxt in self._hash:
                    seq.append(self._hash.pop(nxt))
                    nxt += 1
        else:
            self._hash[key] = value
        if self._origins is not None and origin is not None:
            self._origins[key] = origin

    def _delete(self, key: Key) -> None:
        """Remove a key (`key = nil`); removing from inside the array part moves the rest of
        it to the hash part, as the keys after the hole are no longer 1..n."""
        seq = self._seq
        if type(key) is int and 1 <= key <= len(seq):
            tail = seq[key:]
            del seq[key - 1 :]
            for offset, value in enumerate(tail):
                self._hash[key + 1 + offset] = value
        else:
            self._hash.pop(key, None)
        if self._origins:
            self._origins.pop(key, None)

    # ---- reading ---------------------------------------------------------------------------

    def __getitem__(self, key: Key) -> Any:
        value = self.get(key, _MISSING)
        if value is _MISSING:
            raise KeyError(key)
        return value

    def get(self, key: Key, default: Any = None) -> Any:
        if type(key) is int and 1 <= key <= len(self._seq):
            return self._seq[key - 1]
        return self._hash.get(key, default)

    def __contains__(self, key: object) -> bool:
        if type(key) is int and 1 <= key <= len(self._seq):
            return True
        return key in self._hash

    def __len__(self) -> int:
        return len(self._seq) + len(self._hash)

    def __iter__(self) -> Iterator[Key]:
        return iter(self.keys())

    def keys(self) -> list[Key]:
        """The array part's keys 1..n, then the other keys in the order they were written."""
        return [*range(1, len(self._seq) + 1), *self._hash]

    def values(self) -> list[Any]:
        return [*self._seq, *self._hash.values()]

    def items(self) -> list[tuple[Key, Any]]:
        return [*enumerate(self._seq, 1), *self._hash.items()]

    @property
    def array_length(self) -> int:
        """n, the length of the array part (keys 1..n)."""
        return len(self._rows) if self._rows is not None else len(self._seq)

    @property
    def is_array(self) -> bool:
        """True when the keys are exactly 1..n (an empty table too)."""
        return not self._hash

    def array(self) -> list[Any]:
        """The values of keys 1..n (no copy for a table read as one number token: don't modify)."""
        return self._seq

    def hash_items(self) -> list[tuple[Key, Any]]:
        return list(self._hash.items())

    # ---- positions -------------------------------------------------------------------------

    @property
    def numbers_placed(self) -> bool:
        """Whether the table was read as one token of numbers (or is a row of one): then each
        of its items 1..n has a place, and `value_span` of such a key is never None."""
        return self._origins is None and self.node is not None

    @property
    def span(self) -> Span | None:
        """Where the table is written: its braces (for a whole file, the file)."""
        node = self.node
        if node is None:
            return None
        if self._row is not None:
            row: Span = node.row_span(self._row)
            return row
        whole: Span = node.span
        return whole

    def entry(self, key: Key) -> Keyed | Positional | None:
        """The syntax entry (`Keyed` or `Positional`) that gave `key` its value, if any."""
        if self._origins is None:
            return None
        return self._origins.get(key)

    def value_span(self, key: Key) -> Span | None:
        """Where the value of `key` is written."""
        if self._origins is None:
            if type(key) is int and 1 <= key <= len(self._seq) and self.node is not None:
                node: NumberTable = self.node
                if node.nested and self._row is None:
                    return node.row_span(key - 1)
                return node.element_span(key - 1, self._row)
            return None
        entry = self._origins.get(key)
        if entry is not None:
            span: Span | None = entry.value.span
            return span
        head = self._head
        if head is not None and type(key) is int and 1 <= key <= len(head.values) and key in self:
            return head.element_span(key - 1)
        return None

    def key_span(self, key: Key) -> Span | None:
        """Where `key` itself is written (for a positional value: the value)."""
        entry = self.entry(key)
        if isinstance(entry, Keyed):
            return entry.key.span
        return self.value_span(key)

    def entry_span(self, key: Key) -> Span | None:
        entry = self.entry(key)
        if entry is not None:
            span: Span = entry.span
            return span
        return self.value_span(key)

    def value_text(self, key: Key) -> str | None:
        """A value's source text as written (a numeral keeps its spelling: `1e3`, `0x1F`)."""
        span = self.value_span(key)
        return span.text if span is not None else None

    # ---- conversion --------------------------------------------------------------------------

    def to_python(self) -> list[Any] | dict[Key, Any]:
        """Plain Python: a list when the keys are exactly 1..n (an empty table too), else a
        dict with int and str keys (array part first). A positional nil is None."""
        with gc_paused():
            return self._to_python()

    def _to_python(self) -> list[Any] | dict[Key, Any]:
        if not self._hash:
            if self._rows is not None:
                return [list(row) for row in self._rows]
            if self._origins is None and (not self._seq or type(self._seq[0]) is not Table):
                return list(self._seq)
            return [v._to_python() if type(v) is Table else v for v in self._seq]
        out: dict[Key, Any] = {}
        for key, value in self.items():
            out[key] = value._to_python() if type(value) is Table else value
        return out

    @classmethod
    def from_python(cls, value: list[Any] | dict[Key, Any]) -> Table:
        """The inverse of to_python (nested lists and dicts become Tables)."""
        table = cls()
        items = enumerate(value, 1) if isinstance(value, list) else value.items()
        for key, item in items:
            table._set(_plain(key), cls.from_python(item) if isinstance(item, (list, dict)) else _plain(item))
        return table

    def __eq__(self, other: object) -> bool:
        if not isinstance(other, Table):
            return NotImplemented
        return same_value(self, other)

    __hash__ = None  # type: ignore[assignment]

    def __repr__(self) -> str:
        span = self.span
        where = f" at {span.path}:{span.line}:{span.column}" if span is not None else ""
        return f"<Table {len(self._seq)} array + {len(self._hash)} keys{where}>"


_PLAIN_TYPES = frozenset({bool, int, float, str, type(None)})


def _plain(value: Any) -> Any:
    """A numpy scalar as the Python number it holds (a table made in code from numpy values
    holds Python values, as a loaded one does: messages never show `np.float64(0.5)`)."""
    if type(value) in _PLAIN_TYPES or type(value) is Table:
        return value
    if type(value).__module__ == "numpy" and hasattr(value, "item") and getattr(value, "ndim", None) == 0:
        return value.item()
    return value


def same_value(a: Any, b: Any) -> bool:
    """Equality of the data model: `0` is not `0.0`, `True` is not `1`, and -0.0 is not 0.0."""
    if type(a) is not type(b):
        return False
    if type(a) is Table:
        if a.array_length != b.array_length or len(a._hash) != len(b._hash):
            return False
        for x, y in zip(a._seq, b._seq, strict=True):
            if not same_value(x, y):
                return False
        hashed: dict[Key, Any] = b._hash
        return all(key in hashed and same_value(value, hashed[key]) for key, value in a._hash.items())
    if type(a) is float:
        if a == b:
            return a != 0.0 or math.copysign(1.0, a) == math.copysign(1.0, b)
        return math.isnan(a) and math.isnan(b)
    equal: bool = a == b
    return equal


__all__ = ["Table", "same_value", "Keyed", "Positional"]
