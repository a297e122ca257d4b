"""TC108 `unknown-interpolation`: an interpolation that is not one of the three."""

from __future__ import annotations

from collections.abc import Iterator
from typing import TYPE_CHECKING

from ...core.diagnostics import Diagnostic
from ...core.didyoumean import did_you_mean, suggest
from ...facts.constants import INTERPOLATIONS
from ...facts.curvefacts import ABSENT
from ..base import CurveRule, replace_string_fix

if TYPE_CHECKING:  # pragma: no cover
    from ...facts.curvefacts import CurveFacts, PlainCurve


class UnknownInterpolation(CurveRule):
    """An interpolation that is not one of the three.

    `interpolation` is `"step"`, `"linear"` or `"bezier"`, for the whole curve or, in a table,
    for each point. The finding is at the string, with the closest name; the fix writes that
    name where it is certain, as for unknown-behaviour (TC107): `"Linear"`, `"lin"`, `"linaer"`,
    `"stpe"`.

    **Failing example**

    ```lua
    curve = {
      input = { 0, 1 }
      output = { 0, 1 }
      interpolation = "linaer"
    }
    ```

    **Passing example**

    ```lua
    curve = {
      input = { 0, 1 }
      output = { 0, 1 }
      interpolation = "linear"
    }
    ```
    """

    code = "TC108"
    name = "unknown-interpolation"
    fixable = True

    messages = {
        "unknown": 'unknown interpolation `"{value}"`{did_you_mean} (known: {known})',
        "unknown-at-point": 'unknown interpolation of point {point} `"{value}"`{did_you_mean} (known: {known})',
    }
    fix_titles = {"write": 'write "{name}"'}

    def plainly_fine(self, plain: PlainCurve) -> bool:
        interpolation = plain.interpolation
        if interpolation is ABSENT:
            return True
        if type(interpolation) is str:
            return interpolation in INTERPOLATIONS
        return type(interpolation) is list and _KNOWN_INTERPOLATIONS.issuperset(interpolation)

    def check(self, facts: CurveFacts) -> Iterator[Diagnostic]:
        for position, value in facts.unknown_interpolations:
            suggestion, certain = suggest(value, INTERPOLATIONS)
            if position is None:
                span = facts.value_span("interpolation")
                key = "unknown"
            else:
                span = facts.item_span("interpolation", position)
                key = "unknown-at-point"
            fix = (
                replace_string_fix(span, suggestion, self.fix_title("write", name=suggestion))
                if certain and suggestion
                else None
            )
            yield self.at(
                facts,
                self.message(
                    key,
                    point=position,
                    value=value,
                    did_you_mean=did_you_mean(suggestion),
                    known=", ".join(INTERPOLATIONS),
                ),
                span,
                fix,
            )


_KNOWN_INTERPOLATIONS = frozenset(INTERPOLATIONS)
