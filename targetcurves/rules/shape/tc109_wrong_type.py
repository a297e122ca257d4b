"""TC109 `wrong-type`: a value of the wrong type in a curve."""

from __future__ import annotations

from collections.abc import Iterator
from typing import TYPE_CHECKING

from ...core.diagnostics import Diagnostic
from ..base import CurveRule, describe, key_text, plain_parts_readable

if TYPE_CHECKING:  # pragma: no cover
    from ...facts.curvefacts import CurveFacts, ItemsFacts, PlainCurve


class WrongType(CurveRule):
    """A value of the wrong type in a curve.

    `input` is a table of numbers; `output` a table of numbers or of tables of numbers; the
    tangents tables of tables of numbers; `interpolation` a string or a table of strings; the
    behaviours strings. Tables of points are lists (keys 1..n): a named key inside one is
    wrong too. The finding is at the offending value itself: the string among the inputs,
    the number given as a behaviour.

    **Failing example**

    ```lua
    curve = {
      input = { 0, "1", 2 }
      output = { 0, 1, 2 }
      post_behaviour = 1
    }
    ```

    **Passing example**

    ```lua
    curve = {
      input = { 0, 1, 2 }
      output = { 0, 1, 2 }
      post_behaviour = "cycle"
    }
    ```
    """

    code = "TC109"
    name = "wrong-type"

    messages = {
        "behaviour": '`{key}` must be a string (`"constant"`, `"cycle"`...), not {what}',
        "whole": "`{key}` must be {whole}, not {what}",
        "named-key": "`{key}` must be a list of points, but has the key `{extra}`",
        "item": "{key} {point} is {what}, not {item}",
        "entry": "{key} {point}, entry {entry} is {what}, not a number",
        "row-named-key": "{key} {point} must be a list of numbers, but has the key `{extra}`",
    }

    def plainly_fine(self, plain: PlainCurve) -> bool:
        if not plain_parts_readable(plain):
            return False
        table = plain.table
        return all(
            type(table[key]) is str
            for key in ("pre_behaviour", "pre_behavior", "post_behaviour", "post_behavior")
            if key in table
        )

    def check(self, facts: CurveFacts) -> Iterator[Diagnostic]:
        yield from self._items(facts, facts.input, "a table of numbers", "a number")
        yield from self._items(
            facts, facts.output, "a table of numbers or of tables of numbers", "a number or a table of numbers"
        )
        for tangent in (facts.in_tangent, facts.out_tangent):
            yield from self._items(facts, tangent, "a table of tables of numbers", "a table of numbers")
        yield from self._items(facts, facts.interpolation, "a string or a table of strings", "a string")
        for side in ("pre", "post"):
            for key in facts.behaviour(side).keys:
                value = facts.table.get(key)
                if type(value) is not str:
                    yield self.at(
                        facts,
                        self.message("behaviour", key=key, what=describe(value)),
                        facts.value_span(key),
                    )

    def _items(self, facts: CurveFacts, part: ItemsFacts, whole: str, item: str) -> Iterator[Diagnostic]:
        key = part.key
        if part.kind == "wrong-type":
            yield self.at(
                facts, self.message("whole", key=key, whole=whole, what=describe(part.value)), facts.value_span(key)
            )
            return
        if not part.is_table:
            return
        for extra in part.extra_keys:
            yield self.at(
                facts,
                self.message("named-key", key=key, extra=key_text(extra)),
                facts.item_span(key, extra),
            )
        for position in part.bad:
            value = part.items[position - 1]
            yield self.at(
                facts,
                self.message("item", key=key, point=position, what=describe(value), item=item),
                facts.item_span(key, position),
            )
        for position, inner in getattr(part, "inner_bad", ()):
            row = part.items[position - 1]
            if type(inner) is int and 1 <= inner <= row.array_length:
                message = self.message("entry", key=key, point=position, entry=inner, what=describe(row[inner]))
            else:
                message = self.message("row-named-key", key=key, point=position, extra=key_text(inner))
            yield self.at(facts, message, facts.item_span(key, position, inner))
