"""core/records.py: the value classes of lint's path behave as the dataclasses they replaced
(equality, hash, repr, immutability, pickling, replace, match), without `dataclasses`."""

from __future__ import annotations

import copy
import dataclasses
import pickle

import pytest

from targetcurves.core.diagnostics import Diagnostic, Edit, Fix
from targetcurves.core.records import FrozenRecord, Record, set_field
from targetcurves.core.source import SourceFile, Span
from targetcurves.lint.findings import Finding
from targetcurves.text.codes import SyntaxErrorCode


@dataclasses.dataclass(frozen=True)
class _EditAsDataclass:
    path: str
    start: int
    end: int
    text: str


def test_a_frozen_record_is_equal_hashable_shown_and_unchanging_as_its_dataclass():
    edit, same, other = Edit("a.curve", 1, 2, "x"), Edit("a.curve", 1, 2, "x"), Edit("a.curve", 1, 3, "x")
    twin = _EditAsDataclass("a.curve", 1, 2, "x")
    assert edit == same and hash(edit) == hash(same) and edit != other and len({edit, same, other}) == 2
    assert repr(edit) == repr(twin).replace("_EditAsDataclass", "Edit")
    assert edit != twin  # another class, as between two dataclasses
    with pytest.raises(AttributeError, match="cannot assign to field 'start'"):
        edit.start = 5  # type: ignore[misc]
    with pytest.raises(AttributeError):
        del edit.text  # type: ignore[misc]
    for copied in (pickle.loads(pickle.dumps(edit)), copy.copy(edit), copy.deepcopy(edit)):
        assert copied == edit and copied is not edit
    assert edit.replaced(end=3) == other and edit == same  # a copy; the original as it was
    match edit:
        case Edit(path, start, end, text):
            assert (path, start, end, text) == ("a.curve", 1, 2, "x")
        case _:
            pytest.fail("no match")


def test_a_record_compares_its_fields_but_not_the_uncompared_and_is_not_hashable():
    span = Span(SourceFile("input = { 0 }\n", "a.curve"), 0, 5)
    code = SyntaxErrorCode.code
    one = Diagnostic(code, "unexpected `}`", span)
    two = Diagnostic(code, "unexpected `}`", span, fix_later=lambda: Fix("remove it", ()))
    assert one == two and "fix_later" not in repr(two) and one.name == SyntaxErrorCode.name
    assert one != Diagnostic(code, "another message", span)
    with pytest.raises(TypeError):
        hash(one)
    one.message = "changed"  # a Diagnostic may change, as before
    assert one != two


def test_fields_are_every_slot_of_the_class_and_its_bases_in_order():
    class Base(FrozenRecord):
        __slots__ = ("a",)

        def __init__(self, a: int) -> None:
            set_field(self, "a", a)

    class Child(Base):
        __slots__ = ("b",)

        def __init__(self, a: int, b: int) -> None:
            super().__init__(a)
            set_field(self, "b", b)

    assert Child._fields == ("a", "b") and Child(1, 2) == Child(1, 2) != Child(1, 3)
    assert repr(Child(1, 2)).endswith("Child(a=1, b=2)")
    assert Finding._fields[:3] == ("code", "name", "severity")
    assert issubclass(Finding, Record) and not dataclasses.is_dataclass(Finding)
