"""A small picture of a curve for hovers: an SVG drawn from the exact evaluator's values.

The curve (`targetcurves.Curve`) is evaluated over its input range and a margin either side
(wider where a behaviour other than `constant` continues it), with the knots added so that
every key-frame value is on the line, and the places just before each knot of a step segment so
that steps show as steps. Knots are dots, Bezier handles short lines ending in squares, the
input range is marked by dashed lines; a curve too big for all that in MAX_BYTES loses the
handles, then the dots, then line points (evenly). No matplotlib: the SVG is written by hand, a few KB at
most, and travels as a data URI in the hover's markdown.
"""

from __future__ import annotations

import base64
import math
import sys
from dataclasses import dataclass
from typing import TYPE_CHECKING

if TYPE_CHECKING:
    from ..curves.curve import Curve

WIDTH, HEIGHT, PAD = 240, 120, 8
#: the SVG stays under this many bytes (the data URI under 4/3 of it)
MAX_BYTES = 3000
_COLOURS = ("#1f77b4", "#d62728", "#2ca02c", "#9467bd", "#ff7f0e", "#8c564b")


@dataclass
class Picture:
    svg: str
    #: the sampled inputs and the values the evaluator gave (one row per input)
    xs: list[float]
    ys: list[list[float]]

    def data_uri(self) -> str:
        return "data:image/svg+xml;base64," + base64.b64encode(self.svg.encode("utf-8")).decode("ascii")


def _number(value: float) -> str:
    text = f"{value:.1f}"
    return text[:-2] if text.endswith(".0") else text


def sample_inputs(curve: Curve, count: int, limit: int) -> list[float]:
    """Inputs over the range and its margins, with every knot and the step edges (at most
    `limit` of them, evenly chosen, the ends kept, when a curve has more knots than that)."""
    x0, x1 = (float(v) for v in curve.domain)
    span = 2 * (x1 / 2 - x0 / 2) if x1 > x0 else 1.0  # halves first: ±1e308 do not overflow
    before = 0.35 * span if curve.pre != "constant" else 0.1 * span
    after = 0.35 * span if curve.post != "constant" else 0.1 * span
    lo, hi = _clamp(x0 - before), _clamp(x1 + after)
    xs = {lo * (1 - i / (count - 1)) + hi * (i / (count - 1)) for i in range(count)}
    knots = [float(v) for v in curve.input]
    xs.update(knots)
    methods = curve.segment_interpolation
    for i, method in enumerate(methods):
        if method == "step":
            xs.add(knots[i + 1] - 1e-9 * span)
    ordered = sorted(xs)
    if len(ordered) > limit:
        step = (len(ordered) - 1) / (limit - 1)
        ordered = [ordered[round(i * step)] for i in range(limit)]
    return ordered


#: (samples, at most this many line points, what is marked) from the richest picture down;
#: the first that fits in MAX_BYTES is drawn
_LEVELS = (
    (96, 400, "handles"),
    (48, 400, "handles"),
    (96, 400, "knots"),
    (48, 200, "knots"),
    (48, 200, "line"),
    (24, 100, "line"),
)


def draw(curve: Curve) -> Picture:
    """The picture of a curve (a `targetcurves.Curve`), as rich as fits in MAX_BYTES."""
    picture = None
    for samples, limit, marks in _LEVELS:
        picture = _draw(curve, max(12, samples // curve.dim), max(24, limit // curve.dim), marks)
        if len(picture.svg.encode("utf-8")) <= MAX_BYTES:
            break
    assert picture is not None
    return picture


def _draw(curve: Curve, count: int, limit: int, marks: str) -> Picture:
    import numpy as np

    dims = curve.dim
    xs = sample_inputs(curve, count, limit)
    values = np.asarray(curve(np.asarray(xs, dtype=float)), dtype=float).reshape(len(xs), dims)
    knots_x = [float(v) for v in curve.input]
    knots_y = np.asarray(curve.output, dtype=float).reshape(len(knots_x), dims)
    handles = _handles(curve, dims) if marks == "handles" else []
    finite = values[np.isfinite(values)]
    extra = [hy for *_, hy in handles]
    lo_y = float(min(finite.min(initial=math.inf), *extra, knots_y.min())) if finite.size else float(knots_y.min())
    hi_y = float(max(finite.max(initial=-math.inf), *extra, knots_y.max())) if finite.size else float(knots_y.max())
    if not hi_y > lo_y:
        lo_y, hi_y = lo_y - 1.0, hi_y + 1.0
    margin = 0.12 * (hi_y / 2 - lo_y / 2)
    lo_y, hi_y = _clamp(lo_y - margin), _clamp(hi_y + margin)
    lo_x, hi_x = xs[0], xs[-1]
    if not hi_x > lo_x:
        lo_x, hi_x = lo_x - 1.0, hi_x + 1.0

    def at(x: float, y: float) -> str:
        sx = PAD + _fraction(x, lo_x, hi_x) * (WIDTH - 2 * PAD)
        sy = HEIGHT - PAD - _fraction(y, lo_y, hi_y) * (HEIGHT - 2 * PAD)
        return f"{_number(sx)} {_number(sy)}"

    parts = [
        f'<svg xmlns="http://www.w3.org/2000/svg" width="{WIDTH}" height="{HEIGHT}" viewBox="0 0 {WIDTH} {HEIGHT}">',
        f'<rect width="{WIDTH}" height="{HEIGHT}" fill="#fff" stroke="#ccc"/>',
    ]
    edges = "".join(f"M{at(x, lo_y)}V{_number(PAD / 2)}" for x in sorted({knots_x[0], knots_x[-1]}))
    parts.append(f'<path class="range" d="{edges}" stroke="#999" stroke-dasharray="3 3"/>')
    for d in range(dims):
        colour = _COLOURS[d % len(_COLOURS)]
        line = "L".join(at(x, y) for x, y in zip(xs, values[:, d], strict=True) if math.isfinite(y))
        parts.append(f'<path class="curve" d="M{line}" fill="none" stroke="{colour}" stroke-width="1.5"/>')
    if handles:
        for d in range(dims):
            colour = _COLOURS[d % len(_COLOURS)]
            mine = [(i, kx, hx, hy) for (dim, i), kx, hx, hy in handles if dim == d]
            sticks = "".join(f"M{at(kx, float(knots_y[i, d]))}L{at(hx, hy)}" for i, kx, hx, hy in mine)
            ends = "".join(f"M{at(hx, hy)}h0" for _, _, hx, hy in mine)
            parts.append(f'<path class="handles" d="{sticks}" stroke="{colour}" stroke-opacity=".5"/>')
            parts.append(
                f'<path class="handle-ends" d="{ends}" stroke="{colour}" stroke-width="4" stroke-linecap="square"/>'
            )
    if marks in ("handles", "knots"):
        for d in range(dims):
            colour = _COLOURS[d % len(_COLOURS)]
            dots = "".join(f"M{at(x, float(y))}h0" for x, y in zip(knots_x, knots_y[:, d], strict=True))
            parts.append(f'<path class="knots" d="{dots}" stroke="{colour}" stroke-width="5" stroke-linecap="round"/>')
    parts.append("</svg>")
    return Picture("".join(parts), xs, values.tolist())


def _clamp(value: float) -> float:
    return max(-sys.float_info.max, min(sys.float_info.max, value))


def _fraction(value: float, low: float, high: float) -> float:
    """Where `value` is between `low` and `high` (0 to 1), without overflow: halves first."""
    width = high / 2 - low / 2
    if width <= 0 or not math.isfinite(width):
        return 0.5
    fraction = (_clamp(value) / 2 - low / 2) / width
    return fraction if math.isfinite(fraction) else 0.5


def _handles(curve: Curve, dims: int) -> list[tuple[tuple[int, int], float, float, float]]:
    """((dimension, knot), knot x, handle x, handle y) of every handle of a Bezier segment."""
    if curve.in_tangent is None or "bezier" not in curve.segment_interpolation:
        return []
    import numpy as np

    knots_x = [float(v) for v in curve.input]
    found = []
    ins = np.asarray(curve.in_tangent, dtype=float).reshape(len(knots_x), 2 * dims)
    outs = np.asarray(curve.out_tangent, dtype=float).reshape(len(knots_x), 2 * dims)
    for i, method in enumerate(curve.segment_interpolation):
        if method != "bezier":
            continue
        for d in range(dims):
            found.append(((d, i), knots_x[i], float(outs[i, 2 * d]), float(outs[i, 2 * d + 1])))
            found.append(((d, i + 1), knots_x[i + 1], float(ins[i + 1, 2 * d]), float(ins[i + 1, 2 * d + 1])))
    return found
