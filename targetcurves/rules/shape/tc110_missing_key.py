"""TC110 `missing-key`: a curve without `input` or without `output`, or with no points."""

from __future__ import annotations

from collections.abc import Iterator
from typing import TYPE_CHECKING

from ...core.diagnostics import Diagnostic
from ...facts.curvefacts import ABSENT, MissingKeyCode
from ..base import CurveRule, plain_point_count

if TYPE_CHECKING:  # pragma: no cover
    from ...facts.curvefacts import CurveFacts, PlainCurve


class MissingKey(CurveRule, MissingKeyCode):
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

    messages = {"missing": "the curve has no `{key}`", "no-points": "the curve has no points: `input` is empty"}

    def plainly_fine(self, plain: PlainCurve) -> bool:
        return bool(plain_point_count(plain)) and plain.outputs is not ABSENT

    def check(self, facts: CurveFacts) -> Iterator[Diagnostic]:
        for part in (facts.input, facts.output):
            if part.kind == "missing":
                yield self.at(facts, self.message("missing", key=part.key), facts.curve_span)
        part = facts.input
        if part.is_table and not part.items and not part.extra_keys:
            yield self.at(facts, self.message("no-points"), facts.value_span("input"))
