"""TC119 `output-out-of-range`: outputs outside the range the curve's declaration gives, at its
points or, on a Bezier segment, between them (the segment's extremes, found exactly)."""

from __future__ import annotations

import math
from collections.abc import Iterator
from typing import TYPE_CHECKING, Any, ClassVar

from ...core.diagnostics import Diagnostic
from ...facts.declared import CurveDeclaration
from ...facts.keepratio import correct_handles
from ..base import CurveRule
from .where import declared_at

if TYPE_CHECKING:  # pragma: no cover
    from ...facts.curvefacts import CurveFacts

#: how far past a bound a segment's extreme must be to count, relative to the bounds' size:
#: a segment whose handles lie on the bound reaches it, and rounding may put it an ulp past
_SLACK = 1e-12


def _shown(value: float) -> str:
    return f"{value:.15g}"


def _number(value: Any) -> bool:
    return type(value) in (int, float) and math.isfinite(value)


def _cubic(p0: float, p1: float, p2: float, p3: float, t: float) -> float:
    s = 1.0 - t
    return s * s * s * p0 + 3.0 * s * s * t * p1 + 3.0 * s * t * t * p2 + t * t * t * p3


def _turning_points(p0: float, p1: float, p2: float, p3: float) -> list[float]:
    """The parameters t in (0, 1) where the cubic Bezier with these control values turns: the
    roots of its derivative, 3((d0 - 2 d1 + d2) t² + 2 (d1 - d0) t + d0), solved exactly."""
    d0, d1, d2 = p1 - p0, p2 - p1, p3 - p2
    a, b, c = d0 - 2.0 * d1 + d2, 2.0 * (d1 - d0), d0
    roots: list[float] = []
    if a == 0.0:
        if b != 0.0:
            roots.append(-c / b)
    else:
        discriminant = b * b - 4.0 * a * c
        if discriminant >= 0.0:
            # the stable form: no cancellation between -b and the root of the discriminant
            q = -0.5 * (b + math.copysign(math.sqrt(discriminant), b))
            roots.append(q / a)
            if q != 0.0:
                roots.append(c / q)
    return sorted(t for t in roots if 0.0 < t < 1.0)


def _within(facts: CurveFacts, declaration: CurveDeclaration) -> bool:
    """Whether every output and every handle's value lies within its component's range: then
    no point is outside, and no Bezier segment either (a segment lies within its control
    values; evaluation's correction of handles only moves them towards their points)."""
    output = facts.output
    # (rows of other lengths make fewer columns than the dimension: then the slow path)
    columns = [list(output.items)] if output.scalar else [list(c) for c in zip(*output.rows, strict=False)]
    if not output.scalar and len(columns) != facts.dimension:
        return False
    for tangent in (facts.in_tangent, facts.out_tangent):
        if tangent.kind == "missing":
            continue
        if not tangent.clean:
            return False
        rows = tangent.rows
        for component, values in enumerate(columns):
            values.extend(row[2 * component + 1] for row in rows if row is not None and len(row) > 2 * component + 1)
    for component, values in enumerate(columns):
        bounds = declaration.range_of(component)
        if bounds is not None and values and not (bounds[0] <= min(values) and max(values) <= bounds[1]):
            return False
    return True


class OutputOutOfRange(CurveRule):
    """A curve's outputs leave the range its declaration gives.

    The project declares where the outputs of its curves stay (docs/schema.md):
    `output-range = [0, 10]` for a light's intensity, one `[low, high]` per component for a
    colour or an offset. An output outside it is reported at the output; a Bezier segment whose
    handles carry the curve past a bound between two points in range is reported at the
    segment's out handle, with the value it reaches and where (the segment's extremes are found
    exactly: the roots of its derivative, with the handles as evaluation corrects them, TC114).
    What the behaviours do outside the points (`gradient`, `cycle_relative`) is not checked: a
    propeller's angle grows without end by design. The examples run under this configuration:

    ```toml
    [tool.targetcurves.curves."lights.*.intensity"]
    dimension = 1
    output-range = [0, 10]
    ```

    **Failing example**

    ```lua
    lights = {
      beacon = {
        intensity = {
          input = { 0, 1, 2 }
          output = { 0, 10, 12 }
          in_tangent = { { 0, 0 }, { 0.75, 14 }, { 1.75, 12 } }
          out_tangent = { { 0.25, 0 }, { 1.25, 10 }, { 2, 12 } }
          interpolation = "bezier"
        }
      }
    }
    ```

    **Passing example**

    ```lua
    lights = {
      beacon = {
        intensity = {
          input = { 0, 1, 2 }
          output = { 0, 10, 8 }
          in_tangent = { { 0, 0 }, { 0.75, 10 }, { 1.75, 8 } }
          out_tangent = { { 0.25, 0 }, { 1.25, 10 }, { 2, 8 } }
          interpolation = "bezier"
        }
      }
    }
    ```
    """

    code = "TC119"
    name = "output-out-of-range"
    severity = "warning"
    #: the declaration the examples run under (the TOML above)
    example_declaration: ClassVar[CurveDeclaration] = CurveDeclaration(
        "lights.*.intensity",
        dimension=1,
        output_range=((0.0, 10.0),),
        file="pyproject.toml",
        line=1,
        keys=frozenset({"dimension", "output-range"}),
    )

    messages = {
        "point": "output {point} ({text}) is {side} the declared range [{low}, {high}]",
        "component": "component {component} of output {point} ({text}) is {side} the declared range [{low}, {high}]",
        "segment": (
            "between points {start} and {end} the curve reaches {value} at input {input},"
            " {side} the declared range [{low}, {high}]"
        ),
        "segment-component": (
            "between points {start} and {end} the curve (component {component}) reaches {value} at input {input},"
            " {side} the declared range [{low}, {high}]"
        ),
    }

    def check(self, facts: CurveFacts) -> Iterator[Diagnostic]:
        declaration = facts.declaration
        if declaration is None or declaration.output_range is None:
            return
        output = facts.output
        if not output.is_table:
            return
        if output.clean and _within(facts, declaration):
            return  # every output and handle inside: nor can a segment leave (the usual case)
        notes = (*facts.notes, declared_at(declaration, "output-range"))
        yield from self._points(facts, declaration, notes)
        if facts.geometry_ok and facts.has_tangents:
            yield from self._segments(facts, declaration, notes)

    def _values(self, facts: CurveFacts, point: int) -> list[Any]:
        """The numbers of output `point` (0-based), one per component."""
        output = facts.output
        if output.scalar:
            return [output.items[point]]
        row = output.rows[point] if point < len(output.rows) else None
        return list(row) if row is not None else []

    def _points(self, facts: CurveFacts, declaration: CurveDeclaration, notes: tuple[str, ...]) -> Iterator[Diagnostic]:
        scalar = facts.output.scalar
        for point in range(len(facts.output.items)):
            for component, value in enumerate(self._values(facts, point)):
                bounds = declaration.range_of(component)
                if bounds is None or not _number(value) or bounds[0] <= value <= bounds[1]:
                    continue
                inner = None if scalar else component + 1
                message = self.message(
                    "point" if scalar else "component",
                    point=point + 1,
                    component=component + 1,
                    text=facts.item_text("output", point + 1, inner),
                    side="below" if value < bounds[0] else "above",
                    low=_shown(bounds[0]),
                    high=_shown(bounds[1]),
                )
                yield self.finding(message, facts.item_span("output", point + 1, inner), notes=notes)

    def _segments(
        self, facts: CurveFacts, declaration: CurveDeclaration, notes: tuple[str, ...]
    ) -> Iterator[Diagnostic]:
        methods = facts.segment_methods or []
        inputs = facts.input.items
        outs, ins = facts.out_tangent.rows, facts.in_tangent.rows
        for segment, method in enumerate(methods):
            if method != "bezier":
                continue
            x0, x1 = float(inputs[segment]), float(inputs[segment + 1])
            start, end = self._values(facts, segment), self._values(facts, segment + 1)
            out_row, in_row = outs[segment], ins[segment + 1]
            assert out_row is not None and in_row is not None  # geometry_ok
            for component in range(len(start)):
                bounds = declaration.range_of(component)
                if bounds is None:
                    continue
                y0, y1 = float(start[component]), float(end[component])
                handles = correct_handles(
                    x0,
                    y0,
                    x1,
                    y1,
                    float(out_row[2 * component]),
                    float(out_row[2 * component + 1]),
                    float(in_row[2 * component]),
                    float(in_row[2 * component + 1]),
                )
                ys = (y0, handles.out_y, handles.in_y, y1)
                low, high = bounds
                if low <= min(ys) and max(ys) <= high:
                    continue  # the segment lies within its control values: nothing to find
                slack = _SLACK * max(1.0, abs(low), abs(high))
                xs = (x0, handles.out_x, handles.in_x, x1)
                for t in _turning_points(*ys):
                    value = _cubic(*ys, t)
                    if value > high + slack and max(y0, y1) <= high:
                        side = "above"
                    elif value < low - slack and min(y0, y1) >= low:
                        side = "below"
                    else:
                        continue
                    message = self.message(
                        "segment" if len(start) == 1 else "segment-component",
                        start=segment + 1,
                        end=segment + 2,
                        component=component + 1,
                        value=_shown(value),
                        input=_shown(_cubic(*xs, t)),
                        side=side,
                        low=_shown(low),
                        high=_shown(high),
                    )
                    yield self.finding(message, facts.item_span("out_tangent", segment + 1), notes=notes)
