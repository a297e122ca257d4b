"""TC107 `unknown-behaviour`: a behaviour that is not one of the five."""

from __future__ import annotations

from collections.abc import Iterator
from typing import TYPE_CHECKING

from ...core.diagnostics import Diagnostic
from ...core.didyoumean import did_you_mean, suggest
from ...facts.constants import BEHAVIOURS
from ..base import CurveRule, replace_string_fix

if TYPE_CHECKING:  # pragma: no cover
    from ...facts.curvefacts import CurveFacts, PlainCurve


class UnknownBehaviour(CurveRule):
    """A behaviour that is not one of the five.

    `pre_behaviour` and `post_behaviour` say what the curve does before its first and after
    its last input: `"constant"`, `"gradient"`, `"cycle"`, `"oscillate"` or
    `"cycle_relative"`. The finding is at the string, with the closest name; the fix writes
    that name where it is certain: the string differs only in case, blanks or `-` for `_`
    (`"Cycle-Relative"`), is an abbreviation of exactly one name (`"osc"`), is one typing slip
    (a letter added, left out, changed, or two neighbours swapped) from exactly one name
    (`"cycel"`), or is a near miss of exactly one name (difflib similarity 0.8 or more, every
    other name below 0.6). Otherwise the finding only suggests.

    **Failing example**

    ```lua
    curve = {
      input = { 0, 1 }
      output = { 0, 1 }
      post_behaviour = "cycel"
    }
    ```

    **Passing example**

    ```lua
    curve = {
      input = { 0, 1 }
      output = { 0, 1 }
      post_behaviour = "cycle"
    }
    ```
    """

    code = "TC107"
    name = "unknown-behaviour"
    fixable = True

    messages = {"unknown": 'unknown {key} `"{value}"`{did_you_mean} (known: {known})'}
    fix_titles = {"write": 'write "{name}"'}

    def plainly_fine(self, plain: PlainCurve) -> bool:
        table = plain.table
        for key in ("pre_behaviour", "pre_behavior", "post_behaviour", "post_behavior"):
            value = table.get(key)
            if type(value) is str and value not in BEHAVIOURS:
                return False
        return True

    def check(self, facts: CurveFacts) -> Iterator[Diagnostic]:
        for side in ("pre", "post"):
            for key in facts.behaviour(side).keys:
                value = facts.table.get(key)
                if type(value) is str and value not in BEHAVIOURS:
                    suggestion, certain = suggest(value, BEHAVIOURS)
                    span = facts.value_span(key)
                    fix = (
                        replace_string_fix(span, suggestion, self.fix_title("write", name=suggestion))
                        if certain and suggestion
                        else None
                    )
                    yield self.at(
                        facts,
                        self.message(
                            "unknown",
                            key=key,
                            value=value,
                            did_you_mean=did_you_mean(suggestion),
                            known=", ".join(BEHAVIOURS),
                        ),
                        span,
                        fix,
                    )
