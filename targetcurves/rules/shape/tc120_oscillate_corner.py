"""TC120 `oscillate-corner`: an `oscillate` curve that turns back with a slope: a corner."""

from __future__ import annotations

from collections.abc import Iterator
from typing import TYPE_CHECKING, Any

from ...core.diagnostics import Diagnostic
from ..base import CurveRule

if TYPE_CHECKING:  # pragma: no cover
    from ...facts.curvefacts import CurveFacts


class OscillateCorner(CurveRule):
    """An `oscillate` behaviour where a smooth curve ends with a slope.

    `"oscillate"` runs the curve backwards on every other repetition (docs/curves.md): at its
    first point (`pre_behaviour`) or its last (`post_behaviour`) the curve turns back, so its
    slope there flips sign. The value goes on smoothly, the slope does not: unless the curve is
    flat at that end, it has a corner, where a swinging part jerks. The finding is at the
    behaviour, with the slope of the end segment's handle. Only a Bezier end segment is judged:
    a linear curve has a corner at every point already, and turning back at its end is the
    triangle wave it was written for (a light that sweeps back and forth); a step segment is
    flat. Flatten the end (a level handle), or use `"cycle"` if the curve's first and last
    outputs and slopes already match.

    **Failing example**

    ```lua
    curve = {
      input = { 0, 1 }
      output = { 0, 1 }
      interpolation = "bezier"
      in_tangent = { { 0, 0 }, { 0.5, 0.5 } }
      out_tangent = { { 0.5, 0 }, { 1, 1 } }
      post_behaviour = "oscillate"
    }
    ```

    **Passing example**

    ```lua
    curve = {
      input = { 0, 1 }
      output = { 0, 1 }
      interpolation = "bezier"
      in_tangent = { { 0, 0 }, { 0.5, 1 } }
      out_tangent = { { 0.5, 0 }, { 1, 1 } }
      post_behaviour = "oscillate"
    }
    ```
    """

    code = "TC120"
    name = "oscillate-corner"
    severity = "warning"
    messages = {
        "corner": '"oscillate" turns the curve back at its {end} point (input {x}) where its slope is '
        "{slope:.3g}{of_dimension}: a corner; flatten that end for a smooth turn",
    }

    def check(self, facts: CurveFacts) -> Iterator[Diagnostic]:
        n = facts.point_count
        if not n or n < 2 or not facts.geometry_ok:
            return
        for side in ("pre", "post"):
            behaviour = facts.behaviour(side)
            if behaviour.key is None or behaviour.value != "oscillate":
                continue
            slope = _end_slope(facts, side)
            if slope is None:
                continue
            d, value = slope
            point = 1 if side == "pre" else n
            yield self.at(
                facts,
                self.message(
                    "corner",
                    end="first" if side == "pre" else "last",
                    x=facts.item_text("input", point),
                    slope=value,
                    of_dimension=f" (output dimension {d + 1})" if (facts.dimension or 1) > 1 else "",
                ),
                facts.value_span(behaviour.key),
            )


def _end_slope(facts: CurveFacts, side: str) -> tuple[int, float] | None:
    """(dimension, slope) of the first output dimension with a slope at the end where the curve
    turns back; None when every dimension is flat there (or the slope cannot be told)."""
    xs: list[Any] = facts.input.items
    n = len(xs)
    segment = 0 if side == "pre" else n - 2
    method = (facts.segment_methods or [])[segment]
    if method != "bezier" or not facts.has_tangents:
        return None  # step: held flat; linear: a corner at every point, the turn is the triangle wave asked for
    scalar = facts.output.scalar
    rows: list[Any] = facts.output.items if scalar else facts.output.rows
    # geometry_ok: both tangent tables are there, or neither
    outs: list[Any] = facts.out_tangent.rows or []
    ins: list[Any] = facts.in_tangent.rows or []
    for d in range(facts.dimension or 1):
        ys = [row if scalar else row[d] for row in rows]
        if side == "pre":
            hx, hy = outs[0][2 * d : 2 * d + 2]
            dx, dy = hx - xs[0], hy - ys[0]
        else:
            hx, hy = ins[n - 1][2 * d : 2 * d + 2]
            dx, dy = xs[n - 1] - hx, ys[n - 1] - hy
        if dx <= 0:
            continue  # a handle on its point (or behind it: regressive-tangent): no slope to tell
        if dy != 0:
            return d, dy / dx
    return None
