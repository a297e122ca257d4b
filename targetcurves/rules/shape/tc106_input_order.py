"""TC106 `input-order`: inputs that are not strictly increasing."""

from __future__ import annotations

from collections.abc import Iterator
from itertools import islice
from operator import lt
from typing import TYPE_CHECKING

from ...core.diagnostics import Diagnostic
from ..base import CurveRule

if TYPE_CHECKING:  # pragma: no cover
    from ...facts.curvefacts import CurveFacts, PlainCurve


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

    messages = {
        "not-increasing": "input {point} ({this}) {relation} input {before_point} ({before}): "
        "inputs must be strictly increasing"
    }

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
                    self.message(
                        "not-increasing", point=i + 1, this=this, relation=relation, before_point=i, before=before
                    ),
                    facts.item_span("input", i + 1),
                )
