"""The public ways to build a `Table` in code (`Table(list)`, `Table.from_rows`, `set`, `delete`)
give the same tables as assignments in a file do."""

from __future__ import annotations

from hypothesis import given
from hypothesis import strategies as st

from targetcurves.data.loader import loads
from targetcurves.data.model import Table, same_value

numbers = st.one_of(st.integers(-1000, 1000), st.floats(allow_nan=False, allow_infinity=False))
rows = st.lists(st.lists(numbers, max_size=4), max_size=6)


@given(rows)
def test_from_rows_is_a_table_of_row_tables(matrix: list[list[float]]) -> None:
    block = Table.from_rows([list(row) for row in matrix])
    assert block.number_rows() == matrix
    plain = Table([Table(list(row)) for row in matrix])
    assert same_value(block, plain) and block.to_python() == plain.to_python()
    assert block.array_length == len(matrix)
    if matrix:
        assert same_value(block[1], plain[1])  # a row made on demand


@given(st.lists(numbers, max_size=8))
def test_a_list_makes_the_array_part(items: list[float]) -> None:
    made = Table(items)
    assert made.is_array and made.array() == items and made.keys() == list(range(1, len(items) + 1))


def test_set_and_delete_follow_assignment_in_a_file() -> None:
    table = Table()
    table.set(2, "b")
    table.set(1, "a")  # n + 1 pulls 2 into the array part, as `[2] = "b"` then `[1] = "a"` does
    table.set("k", 3)
    table.delete("k")
    assert same_value(table, loads('[2] = "b"\n[1] = "a"\nk = 3\nk = nil\n'))
    assert table.is_array and table.array() == ["a", "b"]
