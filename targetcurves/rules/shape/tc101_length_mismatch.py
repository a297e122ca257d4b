"""TC101 `length-mismatch`: `input`, `output`, the tangent tables and a per-point `interpolation` differ in length."""

from __future__ import annotations

from collections.abc import Iterator
from typing import TYPE_CHECKING

from ...core.diagnostics import Diagnostic
from ...facts.curvefacts import ABSENT
from ..base import CurveRule, plain_parts_readable, plain_point_count

if TYPE_CHECKING:  # pragma: no cover
    from ...facts.curvefacts import CurveFacts, ItemsFacts, PlainCurve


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

    messages = {"length": "`{key}` has {count} {entries} but `input` has {points}: give one per point"}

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
            message = self.message("length", key=part.key, count=m, entries=entries, points=n)
            span = facts.item_span(part.key, n + 1) if m > n else facts.value_span(part.key)
            yield self.at(facts, message, span)
