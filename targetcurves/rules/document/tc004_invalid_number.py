"""TC004 `invalid-number`: a numeral that overflows to infinity."""

from __future__ import annotations

from collections.abc import Iterator
from typing import TYPE_CHECKING

from ...core.diagnostics import Diagnostic
from ...text.codes import InvalidNumberCode
from ..base import DocumentRule, plain_parts_readable

if TYPE_CHECKING:  # pragma: no cover
    from ...facts.curvefacts import CurveFacts, PlainCurve


class InvalidNumber(DocumentRule, InvalidNumberCode):
    """A numeral that overflows to infinity.

    A number too large for a double (above about 1.8e308) reads as infinity, which no curve
    can use and no JSON or USD file can hold. The finding is at the numeral. A curve holding
    such a number is unusable.

    **Failing example**

    ```lua
    curve = { input = { 0, 1e999 } output = { 0, 1 } }
    ```

    **Passing example**

    ```lua
    curve = { input = { 0, 1e99 } output = { 0, 1 } }
    ```
    """

    code = "TC004"
    name = "invalid-number"

    messages = {"not-finite": "{where} is not a finite number"}

    def plainly_fine(self, plain: PlainCurve) -> bool:
        return plain_parts_readable(plain) and plain.all_finite

    def check_curve(self, facts: CurveFacts) -> Iterator[Diagnostic]:
        """Non-finite numbers in a curve's tables: the loader reports overflowing numerals in
        files; this also covers tables made in code (`check` drops the duplicates)."""
        for part in (facts.input, facts.output, facts.in_tangent, facts.out_tangent):
            for position, inner in part.nonfinite:
                where = f"{part.key} {position}" + (f", entry {inner}" if inner is not None else "")
                yield self.finding(
                    self.message("not-finite", where=where),
                    facts.item_span(part.key, position, inner) or facts.curve_span,
                    notes=facts.notes,
                )
