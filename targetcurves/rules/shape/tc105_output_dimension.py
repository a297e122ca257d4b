"""TC105 `output-dimension`: outputs of different dimensions, or numbers mixed with tables."""

from __future__ import annotations

from collections.abc import Iterator
from typing import TYPE_CHECKING

from ...core.diagnostics import Diagnostic
from ...facts.curvefacts import ABSENT
from ..base import CurveRule

if TYPE_CHECKING:  # pragma: no cover
    from ...facts.curvefacts import CurveFacts, PlainCurve, RowsFacts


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

    messages = {
        "table-among-numbers": "output {point} is a table, but the other outputs are numbers (a scalar curve)",
        "empty-tables": "the outputs are empty tables: give each point's D numbers",
        "number-among-tables": "output {point} is a number, but the other outputs are tables of {dimension} numbers",
        "other-dimension": "output {point} has {length} number{s}, but the other outputs have {dimension}",
    }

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
                    self.message("table-among-numbers", point=position),
                    facts.item_span("output", position),
                )
            return
        dimension = facts.dimension
        if dimension == 0:
            yield self.at(facts, self.message("empty-tables"), facts.value_span("output"))
            return
        for position in output.mixed:
            yield self.at(
                facts,
                self.message("number-among-tables", point=position, dimension=dimension),
                facts.item_span("output", position),
            )
        if output.lengths.count(dimension) == len(output.lengths):
            return
        for position, length in enumerate(output.lengths, 1):
            if length is not None and length != dimension:
                yield self.at(
                    facts,
                    self.message(
                        "other-dimension",
                        point=position,
                        length=length,
                        s="s" if length != 1 else "",
                        dimension=dimension,
                    ),
                    facts.item_span("output", position),
                )
