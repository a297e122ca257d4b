"""Value classes without `dataclasses`: equality, hash and repr over a class's `__slots__`.

`@dataclass` writes each class's `__init__`, `__eq__`, `__repr__`... as source text and compiles
it at every import: about a millisecond a class, a fifth of what `lint` of one small file spends
on its own modules (docs/lint.md#start-up-time). A `Record` lists its fields in `__slots__`
(bases' first, in order) and writes its own `__init__`, compiled once into the bytecode cache
like any code; what `@dataclass` would add comes from here, computed over those fields:

- `==` between two instances of the same class compares the fields (others: NotImplemented);
- `repr` is `Name(field=value, ...)`, as a dataclass shows itself; `replaced(**changes)` is
  `dataclasses.replace`; the fields are the class's `__match_args__`;
- a `FrozenRecord` refuses assignment after `__init__` (which sets its fields with
  `object.__setattr__`), hashes its fields, and pickles and copies through its fields.

Fields named in a class's `_uncompared` are left out of equality, hash and repr (a cache, a
callback). A subclass without `__slots__` (a plugin's) works: its own attributes are not fields.
"""

from __future__ import annotations

from operator import attrgetter
from typing import Any, ClassVar, NoReturn, Self


def _no_fields(_: object) -> tuple[()]:
    return ()


class Record:
    """A value of named fields: equal to another of its class with equal fields."""

    __slots__ = ()
    #: every field, in order: the `__slots__` of the class and its bases (set for each class)
    _fields: ClassVar[tuple[str, ...]] = ()
    #: fields not compared, hashed nor shown
    _uncompared: ClassVar[tuple[str, ...]] = ()
    #: the fields compared, in order, and their values of an instance (set for each class)
    _compared: ClassVar[tuple[str, ...]] = ()
    _key: ClassVar[Any] = _no_fields
    __match_args__: ClassVar[tuple[str, ...]] = ()

    def __init_subclass__(cls, **kwargs: Any) -> None:
        super().__init_subclass__(**kwargs)
        fields: list[str] = []
        for klass in reversed(cls.__mro__):
            slots = klass.__dict__.get("__slots__", ())
            for name in (slots,) if isinstance(slots, str) else slots:
                if name not in fields and name not in ("__dict__", "__weakref__"):
                    fields.append(name)
        cls._fields = tuple(fields)
        if "__match_args__" not in cls.__dict__:  # `case Span(source, start, end)`, as a dataclass
            cls.__match_args__ = cls._fields  # type: ignore[misc]  # set once, as a dataclass does
        cls._compared = tuple(name for name in fields if name not in cls._uncompared)
        # attrgetter of one name gives the value itself, of several a tuple: either compares
        cls._key = attrgetter(*cls._compared) if cls._compared else _no_fields

    def __eq__(self, other: object) -> bool:
        if other.__class__ is self.__class__:
            return bool(self._key(self) == self._key(other))
        return NotImplemented

    def replaced(self, **changes: Any) -> Self:
        """A copy with some fields changed (what `dataclasses.replace` does): the class's
        `__init__` takes every field by its name."""
        return type(self)(**{name: getattr(self, name) for name in self._fields} | changes)

    def __repr__(self) -> str:
        shown = ", ".join(f"{name}={getattr(self, name)!r}" for name in self._compared)
        return f"{type(self).__qualname__}({shown})"


class FrozenRecord(Record):
    """A Record that does not change once made: hashable, assignment refused."""

    __slots__ = ()

    def __setattr__(self, name: str, value: object) -> NoReturn:
        raise AttributeError(f"cannot assign to field {name!r}: {type(self).__name__} values do not change")

    def __delattr__(self, name: str) -> NoReturn:
        raise AttributeError(f"cannot delete field {name!r}: {type(self).__name__} values do not change")

    def __hash__(self) -> int:
        return hash(self._key(self))

    def __getstate__(self) -> tuple[Any, ...]:
        return tuple(getattr(self, name) for name in self._fields)

    def __setstate__(self, state: tuple[Any, ...]) -> None:
        for name, value in zip(self._fields, state, strict=True):
            object.__setattr__(self, name, value)


#: how a FrozenRecord's `__init__` sets its fields (its own `__setattr__` refuses)
set_field = object.__setattr__
