"""TC104 `tangent-size`: a tangent sub-table without exactly 2·D numbers."""

from __future__ import annotations

from collections.abc import Iterator
from typing import TYPE_CHECKING

from ...core.diagnostics import Diagnostic
from ...facts.curvefacts import ABSENT
from ..base import CurveRule

if TYPE_CHECKING:  # pragma: no cover
    from ...facts.curvefacts import CurveFacts, PlainCurve


class TangentSize(CurveRule):
    """A tangent sub-table without exactly 2·D numbers.

    Each point's handle is a table of 2·D numbers: for each output dimension d, the handle's
    absolute input and output, at positions 2d+1 and 2d+2 (so `{ x, y }` for a scalar curve,
    `{ x1, y1, x2, y2, x3, y3 }` for a 3-dimensional one). The finding is at each sub-table of
    the wrong size; when every sub-table of a table has the same wrong size (tangents written
    for another dimension), once, at the first.

    **Failing example**

    ```lua
    curve = {
      input = { 0, 1 }
      output = { 0, 1 }
      interpolation = "bezier"
      in_tangent = { { 0, 0 }, { 0.7, 1 } }
      out_tangent = { { 0.3, 0, 0 }, { 1, 1 } }
    }
    ```

    **Passing example**

    ```lua
    curve = {
      input = { 0, 1 }
      output = { 0, 1 }
      interpolation = "bezier"
      in_tangent = { { 0, 0 }, { 0.7, 1 } }
      out_tangent = { { 0.3, 0 }, { 1, 1 } }
    }
    ```
    """

    code = "TC104"
    name = "tangent-size"

    messages = {
        "every-row": "every sub-table of `{key}` has {count} number{s}, but {what}",
        "row": "{key} {point} has {count} number{s}, but {what}",
    }

    def plainly_fine(self, plain: PlainCurve) -> bool:
        dimension = plain.dimension
        if not dimension:
            return False
        size = 2 * dimension
        for rows in (plain.in_tangent, plain.out_tangent):
            if rows is None or rows is not ABSENT and not all(map(size.__eq__, map(len, rows))):
                return False
        return True

    def check(self, facts: CurveFacts) -> Iterator[Diagnostic]:
        output = facts.output
        dimension = facts.dimension
        if (
            not dimension
            or output.mixed
            or not output.scalar
            and output.lengths.count(dimension) != len(output.lengths)
        ):
            return  # the outputs' own dimension is in question: output-dimension reports it
        size = 2 * dimension
        what = (
            "a scalar curve needs 2: the handle's input and output"
            if output.scalar
            else (f"a {dimension}-dimensional curve needs {size}: an input and an output per dimension")
        )
        for key in ("in_tangent", "out_tangent"):
            tangent = facts.tangent(key)
            if not tangent.is_table or tangent.lengths.count(size) == len(tangent.lengths):
                continue
            wrong = [(i, n) for i, n in enumerate(tangent.lengths, 1) if n is not None and n != size]
            if not wrong:
                continue
            rows = [n for n in tangent.lengths if n is not None]
            if len(wrong) > 1 and len(wrong) == len(rows) and len({n for _, n in wrong}) == 1:
                n = wrong[0][1]
                yield self.at(
                    facts,
                    self.message("every-row", key=key, count=n, s="s" if n != 1 else "", what=what),
                    facts.item_span(key, wrong[0][0]),
                )
                continue
            for position, n in wrong:
                yield self.at(
                    facts,
                    self.message("row", key=key, point=position, count=n, s="s" if n != 1 else "", what=what),
                    facts.item_span(key, position),
                )
