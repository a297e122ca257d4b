"""TC117 `value-overflow`: values beyond the largest float within one period of the curve's range."""

from __future__ import annotations

import functools
import sys
from collections.abc import Iterator
from typing import TYPE_CHECKING, Any

from ...core.diagnostics import Diagnostic
from ..base import CurveRule, plain_point_count

if TYPE_CHECKING:  # pragma: no cover
    from fractions import Fraction

    from ...facts.curvefacts import CurveFacts, PlainCurve

# fractions and decimal are imported when a curve has an unbounded behaviour, not with the
# rules: a lint run of files without one never loads them (docs/lint.md#start-up-time).

_MAX = sys.float_info.max


@functools.cache
def _limit() -> Fraction:
    """The largest value a curve may reach in its range, a hair below the largest float: the
    evaluator's rounding there (a few ulps) must not take a value past it."""
    from fractions import Fraction

    return Fraction(_MAX) * (1 - Fraction(1, 2**40))


def __getattr__(name: str) -> Any:
    if name == "LIMIT":  # the module's constant, computed on first use
        return _limit()
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")


#: Below this (2^1000) no behaviour's value within one period can leave the floats, whatever the
#: slopes: the cheap test of `plainly_fine`.
_PLAINLY_SMALL = 2.0**1000
#: the behaviours whose values can go beyond the curve's own numbers
_UNBOUNDED = frozenset({"gradient", "cycle_relative"})


class ValueOverflow(CurveRule):
    """Values beyond the largest float within one period of the curve's range.

    Inside its range a curve stays within its points and handles, so its values are always
    numbers (the evaluator rescales curves near the float limits internally:
    [docs/curves.md](../curves.md#near-the-float-limits)). Outside, `gradient` continues the
    slope of the end segment and `cycle_relative` adds y_(n-1) - y_0 at each period: these can
    leave the floats (about ±1.8e308). Every command shows a curve over its range and one
    period before and after (`plot`, the editor's picture), so a curve whose values there are
    beyond the largest float cannot be shown or converted: the finding is at the behaviour
    that takes it there. Scale the outputs down, or choose another behaviour.

    **Failing example**

    ```lua
    curve = {
      input = { 0, 1 }
      output = { 0, 1e308 }
      post_behaviour = "gradient"
    }
    ```

    **Passing example**

    ```lua
    curve = {
      input = { 0, 1 }
      output = { 0, 1e307 }
      post_behaviour = "gradient"
    }
    ```
    """

    code = "TC117"
    name = "value-overflow"

    messages = {
        "overflow": '`{key} = "{behaviour}"` takes the curve{of_dimension} beyond the largest float within one '
        "period {where} (to about {value} at x = {at}): scale its outputs down, or choose another behaviour"
    }

    def plainly_fine(self, plain: PlainCurve) -> bool:
        if not any(_unbounded(plain.behaviour(side)[1]) for side in ("pre", "post")):
            return True
        if plain_point_count(plain) is None or not plain.all_finite:
            return False
        xs = plain.inputs
        outputs = plain.outputs
        if type(xs) is not list or type(outputs) is not tuple:
            return False
        if len(xs) < 2:
            return True  # one point: constant
        scalar, items = outputs
        rows = [[y] for y in items] if scalar else items
        if len(rows) != len(xs):
            return False
        # Every number below 2^1000 and every end segment at least 2^-20 of the range wide: a
        # period's slope times the range, or twice the largest value, stays far below the limit.
        numbers = [abs(v) for row in rows for v in row] + [abs(x) for x in xs]
        for part in (plain.in_tangent, plain.out_tangent):
            if type(part) is list:
                numbers += [abs(v) for row in part for v in row]
        if max(numbers) >= _PLAINLY_SMALL:
            return False
        span = xs[-1] - xs[0]
        return min(xs[1] - xs[0], xs[-1] - xs[-2]) >= span * 2.0**-20

    def check(self, facts: CurveFacts) -> Iterator[Diagnostic]:
        sides = [side for side in ("pre", "post") if _unbounded(facts.behaviour(side).value)]
        if not sides or not facts.geometry_ok:
            return
        xs: list[Any] = facts.input.items
        if len(xs) < 2:
            return  # one point: constant (behaviour-without-effect says so)
        dimension = facts.dimension
        assert dimension is not None  # geometry_ok
        output = facts.output
        rows: list[Any] = [[y] for y in output.items] if output.scalar else list(output.rows)  # geometry_ok: all rows
        for side in sides:
            behaviour = facts.behaviour(side)
            for d in range(dimension):
                reach = _reach(facts, xs, rows, d, side, behaviour.value)
                if reach is None:
                    continue
                value, at = reach
                of_dimension = f" (output dimension {d + 1})" if dimension > 1 else ""
                where = "before its first point" if side == "pre" else "after its last point"
                message = self.message(
                    "overflow",
                    key=behaviour.key,
                    behaviour=behaviour.value,
                    of_dimension=of_dimension,
                    where=where,
                    value=_approximately(value),
                    at=repr(float(at)),
                )
                yield self.at(facts, message, facts.value_span(behaviour.key) if behaviour.key else None)
                break


def _unbounded(behaviour: object) -> bool:
    return type(behaviour) is str and behaviour in _UNBOUNDED


def range_ends(xs: list[Any]) -> tuple[Fraction, Fraction]:
    """The inputs a curve is shown over, exactly: its range and one period before and after,
    within the floats (docs/curves.md#near-the-float-limits)."""
    from fractions import Fraction

    x0, x1 = Fraction(xs[0]), Fraction(xs[-1])
    period = x1 - x0
    return max(x0 - period, Fraction(-_MAX)), min(x1 + period, Fraction(_MAX))


def _reach(
    facts: CurveFacts, xs: list[Any], rows: list[Any], d: int, side: str, behaviour: str
) -> tuple[Fraction, Fraction] | None:
    """(the value beyond the limit, and its input) that `behaviour` on `side` takes dimension d
    to within the shown range, or None when it stays within. Exact (fractions)."""
    from fractions import Fraction

    limit = _limit()
    low, high = range_ends(xs)
    if behaviour == "gradient":
        # the line through the two end points, at the far end of the shown range
        a, b = (0, 1) if side == "pre" else (-2, -1)
        xa, xb = Fraction(xs[a]), Fraction(xs[b])
        ya, yb = Fraction(rows[a][d]), Fraction(rows[b][d])
        at = low if side == "pre" else high
        value = ya + (yb - ya) * (at - xa) / (xb - xa)
        return (value, at) if abs(value) > limit else None
    # cycle_relative: one period away, the curve's values offset by -/+ (y_(n-1) - y_0); the
    # curve's values lie within its points and the handles of its Bezier segments
    delta = Fraction(rows[-1][d]) - Fraction(rows[0][d])
    if side == "pre":
        delta = -delta
    lowest, highest = _hull(facts, rows, d)
    if highest + max(delta, Fraction(0)) > limit:
        return highest + delta, low if side == "pre" else high
    if lowest + min(delta, Fraction(0)) < -limit:
        return lowest + delta, low if side == "pre" else high
    return None


def _hull(facts: CurveFacts, rows: list[Any], d: int) -> tuple[Fraction, Fraction]:
    """The lowest and highest of dimension d's outputs and its Bezier segments' handles."""
    from fractions import Fraction

    values = [row[d] for row in rows]
    methods = facts.segment_methods or []
    if "bezier" in methods and facts.has_tangents:
        outs: list[Any] = facts.out_tangent.rows
        ins: list[Any] = facts.in_tangent.rows
        for i, method in enumerate(methods):
            if method == "bezier":
                values += [outs[i][2 * d + 1], ins[i + 1][2 * d + 1]]
    return Fraction(min(values)), Fraction(max(values))


def _approximately(value: Fraction) -> str:
    """A number beyond the floats in three digits (`2e+308`)."""
    from decimal import Decimal, localcontext

    with localcontext() as context:
        context.prec = 3
        return f"{(Decimal(value.numerator) / Decimal(value.denominator)).normalize():g}"
