"""The shape of a curve: its keys, its point tables, their lengths, types and order."""

from __future__ import annotations

from collections.abc import Iterator
from itertools import islice
from operator import lt
from typing import TYPE_CHECKING

from ..core.diagnostics import Diagnostic
from ..facts.curvefacts import ABSENT
from .base import CurveRule, describe, key_text, plain_parts_readable, plain_point_count

if TYPE_CHECKING:  # pragma: no cover
    from ..facts.curvefacts import CurveFacts, ItemsFacts, PlainCurve, RowsFacts


class LengthMismatch(CurveRule):
    """`input`, `output`, the tangent tables and a per-point `interpolation` differ in length.

    Entry i of each of these tables is point i of the curve, so they must all have as many
    entries as `input` has. A table with too many entries is reported at its first extra
    entry; one with too few at the table.

    **Failing example**

    ```lua
    curve = {
      input = { 0, 1, 2 }
      output = { 0, 1 }
    }
    ```

    **Passing example**

    ```lua
    curve = {
      input = { 0, 1, 2 }
      output = { 0, 1, 4 }
    }
    ```
    """

    code = "TC101"
    name = "length-mismatch"

    def plainly_fine(self, plain: PlainCurve) -> bool:
        n = plain_point_count(plain)
        if n is None or not plain_parts_readable(plain):
            return False
        outputs = plain.outputs
        assert outputs is not None  # plain_parts_readable
        parts = [outputs if outputs is ABSENT else outputs[1], plain.in_tangent, plain.out_tangent, plain.interpolation]
        return all(
            len(part) == n for part in parts if part is not ABSENT and part is not None and type(part) is not str
        )

    def check(self, facts: CurveFacts) -> Iterator[Diagnostic]:
        n = facts.point_count
        if not n:
            return  # no points to compare with (missing-key or wrong-type says why)
        parts: list[ItemsFacts] = [facts.output, facts.in_tangent, facts.out_tangent, facts.interpolation]
        for part in parts:
            if not part.is_table:
                continue
            m = len(part.items)
            if m == n:
                continue
            entries = "entry" if m == 1 else "entries"
            message = f"`{part.key}` has {m} {entries} but `input` has {n}: give one per point"
            span = facts.item_span(part.key, n + 1) if m > n else facts.value_span(part.key)
            yield self.at(facts, message, span)


class OutputDimension(CurveRule):
    """Outputs of different dimensions, or numbers mixed with tables.

    A curve's outputs are either all numbers (a scalar curve) or all tables of D numbers (a
    D-dimensional curve), with the same D for every point. The kind and the D that most points
    have are taken as meant; the finding is at each output that differs.

    **Failing example**

    ```lua
    curve = {
      input = { 0, 1, 2 }
      output = { { 0, 0 }, { 1, 1 }, { 2 } }
    }
    ```

    **Passing example**

    ```lua
    curve = {
      input = { 0, 1, 2 }
      output = { { 0, 0 }, { 1, 1 }, { 2, 2 } }
    }
    ```
    """

    code = "TC105"
    name = "output-dimension"

    def plainly_fine(self, plain: PlainCurve) -> bool:
        outputs = plain.outputs
        if outputs is ABSENT:
            return True
        return type(outputs) is tuple and (outputs[0] or not outputs[1] or bool(plain.dimension))

    def check(self, facts: CurveFacts) -> Iterator[Diagnostic]:
        output: RowsFacts = facts.output
        if not output.is_table or not output.items:
            return
        if output.scalar:
            for position in output.mixed:
                yield self.at(
                    facts,
                    f"output {position} is a table, but the other outputs are numbers (a scalar curve)",
                    facts.item_span("output", position),
                )
            return
        dimension = facts.dimension
        if dimension == 0:
            yield self.at(
                facts, "the outputs are empty tables: give each point's D numbers", facts.value_span("output")
            )
            return
        for position in output.mixed:
            yield self.at(
                facts,
                f"output {position} is a number, but the other outputs are tables of {dimension} numbers",
                facts.item_span("output", position),
            )
        if output.lengths.count(dimension) == len(output.lengths):
            return
        for position, length in enumerate(output.lengths, 1):
            if length is not None and length != dimension:
                yield self.at(
                    facts,
                    f"output {position} has {length} number{'s' if length != 1 else ''}, "
                    f"but the other outputs have {dimension}",
                    facts.item_span("output", position),
                )


class InputOrder(CurveRule):
    """Inputs that are not strictly increasing.

    A curve's points are ordered by input: each input must be greater than the one before it.
    Two points at the same input, or a point before its predecessor, leave the curve undefined
    there. The finding is at each input that is not greater than the one before it.

    **Failing example**

    ```lua
    curve = { input = { 0, 2, 1 } output = { 0, 1, 2 } }
    ```

    **Passing example**

    ```lua
    curve = { input = { 0, 1, 2 } output = { 0, 1, 2 } }
    ```
    """

    code = "TC106"
    name = "input-order"

    def plainly_fine(self, plain: PlainCurve) -> bool:
        xs = plain.inputs
        return type(xs) is list and all(map(lt, xs, islice(xs, 1, None)))

    def check(self, facts: CurveFacts) -> Iterator[Diagnostic]:
        part = facts.input
        if not part.is_table or part.bad or part.nonfinite:
            return  # wrong-type / invalid-number are reported instead
        xs = part.items
        if all(map(lt, xs, islice(xs, 1, None))):
            return
        for i in range(1, len(xs)):
            if not xs[i - 1] < xs[i]:
                this, before = facts.item_text("input", i + 1), facts.item_text("input", i)
                relation = "equals" if xs[i] == xs[i - 1] else "is less than"
                yield self.at(
                    facts,
                    f"input {i + 1} ({this}) {relation} input {i} ({before}): inputs must be strictly increasing",
                    facts.item_span("input", i + 1),
                )


class WrongType(CurveRule):
    """A value of the wrong type in a curve.

    `input` is a table of numbers; `output` a table of numbers or of tables of numbers; the
    tangents tables of tables of numbers; `interpolation` a string or a table of strings; the
    behaviours strings. Tables of points are lists (keys 1..n): a named key inside one is
    wrong too. The finding is at the offending value itself: the string among the inputs,
    the number given as a behaviour.

    **Failing example**

    ```lua
    curve = {
      input = { 0, "1", 2 }
      output = { 0, 1, 2 }
      post_behaviour = 1
    }
    ```

    **Passing example**

    ```lua
    curve = {
      input = { 0, 1, 2 }
      output = { 0, 1, 2 }
      post_behaviour = "cycle"
    }
    ```
    """

    code = "TC109"
    name = "wrong-type"

    def plainly_fine(self, plain: PlainCurve) -> bool:
        if not plain_parts_readable(plain):
            return False
        table = plain.table
        return all(
            type(table[key]) is str
            for key in ("pre_behaviour", "pre_behavior", "post_behaviour", "post_behavior")
            if key in table
        )

    def check(self, facts: CurveFacts) -> Iterator[Diagnostic]:
        yield from self._items(facts, facts.input, "a table of numbers", "a number")
        yield from self._items(
            facts, facts.output, "a table of numbers or of tables of numbers", "a number or a table of numbers"
        )
        for tangent in (facts.in_tangent, facts.out_tangent):
            yield from self._items(facts, tangent, "a table of tables of numbers", "a table of numbers")
        yield from self._items(facts, facts.interpolation, "a string or a table of strings", "a string")
        for side in ("pre", "post"):
            for key in facts.behaviour(side).keys:
                value = facts.table.get(key)
                if type(value) is not str:
                    yield self.at(
                        facts,
                        f'`{key}` must be a string (`"constant"`, `"cycle"`...), not {describe(value)}',
                        facts.value_span(key),
                    )

    def _items(self, facts: CurveFacts, part: ItemsFacts, whole: str, item: str) -> Iterator[Diagnostic]:
        key = part.key
        if part.kind == "wrong-type":
            yield self.at(facts, f"`{key}` must be {whole}, not {describe(part.value)}", facts.value_span(key))
            return
        if not part.is_table:
            return
        for extra in part.extra_keys:
            yield self.at(
                facts,
                f"`{key}` must be a list of points, but has the key `{key_text(extra)}`",
                facts.item_span(key, extra),
            )
        for position in part.bad:
            value = part.items[position - 1]
            yield self.at(facts, f"{key} {position} is {describe(value)}, not {item}", facts.item_span(key, position))
        for position, inner in getattr(part, "inner_bad", ()):
            row = part.items[position - 1]
            if type(inner) is int and 1 <= inner <= row.array_length:
                message = f"{key} {position}, entry {inner} is {describe(row[inner])}, not a number"
            else:
                message = f"{key} {position} must be a list of numbers, but has the key `{key_text(inner)}`"
            yield self.at(facts, message, facts.item_span(key, position, inner))


class MissingKey(CurveRule):
    """A curve without `input` or without `output`, or with no points.

    A table that has `input` or `output` is a curve, and a curve needs both, with at least
    one point. The finding is at the curve (a missing key has no place of its own) or at the
    empty `input`.

    **Failing example**

    ```lua
    curve = {
      input = { 0, 1, 2 }
    }
    ```

    **Passing example**

    ```lua
    curve = {
      input = { 0, 1, 2 }
      output = { 0, 1, 0 }
    }
    ```
    """

    code = "TC110"
    name = "missing-key"

    def plainly_fine(self, plain: PlainCurve) -> bool:
        return bool(plain_point_count(plain)) and plain.outputs is not ABSENT

    def check(self, facts: CurveFacts) -> Iterator[Diagnostic]:
        for part in (facts.input, facts.output):
            if part.kind == "missing":
                yield self.at(facts, f"the curve has no `{part.key}`", facts.curve_span)
        part = facts.input
        if part.is_table and not part.items and not part.extra_keys:
            yield self.at(facts, "the curve has no points: `input` is empty", facts.value_span("input"))
