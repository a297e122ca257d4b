"""TC116 `behaviour-without-effect`: a cycle, oscillate, cycle_relative or gradient behaviour on a single-point curve."""

from __future__ import annotations

from collections.abc import Iterator
from typing import TYPE_CHECKING

from ...core.diagnostics import Diagnostic
from ..base import CurveRule

if TYPE_CHECKING:  # pragma: no cover
    from ...facts.curvefacts import CurveFacts


class BehaviourWithoutEffect(CurveRule):
    """A cycle, oscillate, cycle_relative or gradient behaviour on a single-point curve.

    A curve with one point is constant everywhere: there is no range to repeat and no two
    points to take a gradient from, so these behaviours do nothing. Usually the curve was
    meant to have more points, or the behaviour is left over. The finding is at the behaviour.

    **Failing example**

    ```lua
    curve = {
      input = { 0 }
      output = { 1 }
      post_behaviour = "cycle"
    }
    ```

    **Passing example**

    ```lua
    curve = {
      input = { 0, 1 }
      output = { 1, 2 }
      post_behaviour = "cycle"
    }
    ```
    """

    code = "TC116"
    name = "behaviour-without-effect"
    severity = "warning"

    tags = frozenset({"unnecessary"})
    messages = {"no-effect": '"{value}" has no effect on a curve with one point: it is constant everywhere'}

    def check(self, facts: CurveFacts) -> Iterator[Diagnostic]:
        if facts.point_count != 1 or not facts.input.clean:
            return
        for side in ("pre", "post"):
            for key in facts.behaviour(side).keys:
                value = facts.table.get(key)
                if value in ("gradient", "cycle", "oscillate", "cycle_relative"):
                    yield self.at(
                        facts,
                        self.message("no-effect", value=value),
                        facts.value_span(key),
                    )
