"""TC102 `unpaired-tangent`: `in_tangent` without `out_tangent`, or the reverse."""

from __future__ import annotations

from collections.abc import Iterator
from typing import TYPE_CHECKING

from ...core.diagnostics import Diagnostic
from ...facts.curvefacts import ABSENT
from ..base import CurveRule

if TYPE_CHECKING:  # pragma: no cover
    from ...facts.curvefacts import CurveFacts, PlainCurve


class UnpairedTangent(CurveRule):
    """`in_tangent` without `out_tangent`, or the reverse.

    A Bezier segment uses the out handle of its first point and the in handle of its last, so
    the two tangent tables come together: give both or neither. The finding is at the key of
    the one that is there.

    **Failing example**

    ```lua
    curve = {
      input = { 0, 1 }
      output = { 0, 1 }
      interpolation = "bezier"
      out_tangent = { { 0.3, 0 }, { 1, 1 } }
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

    code = "TC102"
    name = "unpaired-tangent"

    messages = {"unpaired": "`{present}` without `{absent}`: give both tangent tables or neither"}

    def plainly_fine(self, plain: PlainCurve) -> bool:
        return (plain.in_tangent is ABSENT) == (plain.out_tangent is ABSENT)

    def check(self, facts: CurveFacts) -> Iterator[Diagnostic]:
        has_in = facts.in_tangent.kind != "missing"
        has_out = facts.out_tangent.kind != "missing"
        if has_in != has_out:
            present, absent = ("in_tangent", "out_tangent") if has_in else ("out_tangent", "in_tangent")
            yield self.at(
                facts,
                self.message("unpaired", present=present, absent=absent),
                facts.key_span(present),
            )
