"""TC115 `unused-tangents`: tangents on a curve with no Bezier interpolation."""

from __future__ import annotations

from collections.abc import Iterator
from typing import TYPE_CHECKING

from ...core.diagnostics import Diagnostic
from ..base import CurveRule

if TYPE_CHECKING:  # pragma: no cover
    from ...facts.curvefacts import CurveFacts


class UnusedTangents(CurveRule):
    """Tangents on a curve with no Bezier interpolation.

    Handles shape Bezier segments only; on a step or linear curve `in_tangent` and
    `out_tangent` have no effect, which usually means the interpolation was meant to be
    `"bezier"`, or the tangents are left over. A single-point curve whose interpolation is
    `"bezier"` keeps its tangents without a finding: editors write them so, and they take
    effect as soon as a second point is added. The finding is at the first tangent key.

    **Failing example**

    ```lua
    curve = {
      input = { 0, 1 }
      output = { 0, 1 }
      in_tangent = { { 0, 0 }, { 0.7, 1 } }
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

    code = "TC115"
    name = "unused-tangents"
    severity = "warning"

    tags = frozenset({"unnecessary"})
    messages = {"no-effect": "the tangents have no effect: {why}"}

    def check(self, facts: CurveFacts) -> Iterator[Diagnostic]:
        if facts.in_tangent.kind == "missing" or facts.out_tangent.kind == "missing":
            return
        interpolation = facts.interpolation
        if interpolation.kind == "wrong-type" or facts.unknown_interpolations:
            return  # what was meant is unclear: wrong-type / unknown-interpolation say so
        if interpolation.kind == "string":
            if interpolation.value == "bezier":
                return
            why = f"the curve's interpolation is {interpolation.value}"
        elif interpolation.kind == "table":
            if "bezier" in interpolation.items:
                return
            why = "no point's interpolation is bezier"
        else:
            why = "the curve's interpolation is linear (the default)"
        first = next(k for k in facts.table if k in ("in_tangent", "out_tangent"))
        yield self.at(facts, self.message("no-effect", why=why), facts.key_span(first))
