"""TC103 `missing-tangents`: a Bezier segment in a curve without tangents."""

from __future__ import annotations

from collections.abc import Iterator
from typing import TYPE_CHECKING

from ...core.diagnostics import Diagnostic
from ...facts.curvefacts import ABSENT
from ..base import CurveRule, plain_segment_methods

if TYPE_CHECKING:  # pragma: no cover
    from ...facts.curvefacts import CurveFacts, PlainCurve


class MissingTangents(CurveRule):
    """A Bezier segment in a curve without tangents.

    A Bezier segment is shaped by the out handle of its first point and the in handle of its
    last, so a curve with a Bezier segment needs `in_tangent` and `out_tangent`. The finding is
    at the `"bezier"` that makes the segment (the curve's interpolation, or the first point
    whose own interpolation is `"bezier"`). A single-point curve has no segment and needs none.

    **Failing example**

    ```lua
    curve = {
      input = { 0, 1 }
      output = { 0, 1 }
      interpolation = "bezier"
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

    code = "TC103"
    name = "missing-tangents"

    messages = {
        "curve": "a bezier segment needs handles, but the curve has no `in_tangent` and `out_tangent`",
        "point": "point {point} starts a bezier segment, but the curve has no `in_tangent` and `out_tangent`",
    }

    def plainly_fine(self, plain: PlainCurve) -> bool:
        if plain.in_tangent is not ABSENT or plain.out_tangent is not ABSENT:
            return True
        segments = plain_segment_methods(plain)
        return segments is not None and "bezier" not in segments

    def check(self, facts: CurveFacts) -> Iterator[Diagnostic]:
        if facts.has_tangents:
            return  # both present, or unpaired-tangent
        segments = facts.segment_methods
        if not segments or "bezier" not in segments:
            return
        if facts.interpolation.kind == "string":
            yield self.at(facts, self.message("curve"), facts.value_span("interpolation"))
            return
        point = segments.index("bezier") + 1
        yield self.at(
            facts,
            self.message("point", point=point),
            facts.item_span("interpolation", point),
        )
