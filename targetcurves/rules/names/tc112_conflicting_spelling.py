"""TC112 `conflicting-spelling`: both spellings of one behaviour key in one curve."""

from __future__ import annotations

from collections.abc import Iterator
from typing import TYPE_CHECKING

from ...core.diagnostics import Diagnostic
from ..base import CurveRule

if TYPE_CHECKING:  # pragma: no cover
    from ...facts.curvefacts import CurveFacts, PlainCurve


class ConflictingSpelling(CurveRule):
    """Both spellings of one behaviour key in one curve.

    `pre_behaviour` and `pre_behavior` are the same setting; a curve that gives both leaves it
    unclear which one is meant (and tools disagree about which wins). The finding is at the
    one written later; keep one of them.

    **Failing example**

    ```lua
    curve = {
      input = { 0, 1 }
      output = { 0, 1 }
      pre_behaviour = "cycle"
      pre_behavior = "constant"
    }
    ```

    **Passing example**

    ```lua
    curve = {
      input = { 0, 1 }
      output = { 0, 1 }
      pre_behaviour = "cycle"
    }
    ```
    """

    code = "TC112"
    name = "conflicting-spelling"

    messages = {"both": "both `{first}` and `{later}` are given: they are one setting, keep one"}

    def plainly_fine(self, plain: PlainCurve) -> bool:
        table = plain.table
        return not ("pre_behaviour" in table and "pre_behavior" in table) and not (
            "post_behaviour" in table and "post_behavior" in table
        )

    def check(self, facts: CurveFacts) -> Iterator[Diagnostic]:
        for side in ("pre", "post"):
            keys = facts.behaviour(side).keys
            if len(keys) == 2:
                first, later = keys
                span = facts.key_span(first)
                notes = facts.notes + (
                    (f"`{first}` is given at line {span.line}, column {span.column}",) if span else ()
                )
                yield self.finding(
                    self.message("both", first=first, later=later),
                    facts.key_span(later) or facts.curve_span,
                    notes=notes,
                )
