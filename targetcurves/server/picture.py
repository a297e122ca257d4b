"""A small picture of a curve for hovers: an SVG drawn from the exact evaluator's values.

The curve (`targetcurves.Curve`) is evaluated over its input range and a margin either side
(wider where a behaviour other than `constant` continues it), with the knots added so that
every key-frame value is on the line, and the places just before each knot of a step segment so
that steps show as steps. Knots are dots, Bezier handles short lines ending in squares, the
input range is marked by dashed lines. No matplotlib: the SVG is written by hand, a few KB at
most, and travels as a data URI in the hover's markdown.
"""

from __future__ import annotations

import base64
import math
from dataclasses import dataclass
from typing import TYPE_CHECKING

if TYPE_CHECKING:
    from ..curve import Curve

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


def sample_inputs(curve: Curve, count: int) -> list[float]:
    """Inputs over the range and its margins, with every knot and the step edges."""
    x0, x1 = (float(v) for v in curve.domain)
    span = x1 - x0 if x1 > x0 else 1.0
    before = 0.35 * span if curve.pre != "constant" else 0.1 * span
    after = 0.35 * span if curve.post != "constant" else 0.1 * span
    lo, hi = x0 - before, x1 + after
    xs = {lo + (hi - lo) * i / (count - 1) for i in range(count)}
    knots = [float(v) for v in curve.input]
    xs.update(knots)
    methods = curve.segment_interpolation
    for i, method in enumerate(methods):
        if method == "step":
            xs.add(knots[i + 1] - 1e-9 * span)
    return sorted(xs)


def draw(curve: Curve, count: int = 96) -> Picture:
    """The picture of a curve (a `targetcurves.Curve`)."""
    while True:
        picture = _draw(curve, count)
        if len(picture.svg.encode("utf-8")) <= MAX_BYTES or count <= 12:
            return picture
        count = max(12, count * 2 // 3)


def _draw(curve: Curve, count: int) -> Picture:
    import numpy as np

    dims = curve.dim
    xs = sample_inputs(curve, max(12, count // dims))
    values = np.asarray(curve(np.asarray(xs, dtype=float)), dtype=float).reshape(len(xs), dims)
    knots_x = [float(v) for v in curve.input]
    knots_y = np.asarray(curve.output, dtype=float).reshape(len(knots_x), dims)
    handles = _handles(curve, dims)
    finite = values[np.isfinite(values)]
    extra = [hy for *_, hy in handles]
    lo_y = float(min(finite.min(initial=math.inf), *extra, knots_y.min())) if finite.size else float(knots_y.min())
    hi_y = float(max(finite.max(initial=-math.inf), *extra, knots_y.max())) if finite.size else float(knots_y.max())
    if not hi_y > lo_y:
        lo_y, hi_y = lo_y - 1.0, hi_y + 1.0
    margin = 0.06 * (hi_y - lo_y)
    lo_y, hi_y = lo_y - margin, hi_y + margin
    lo_x, hi_x = xs[0], xs[-1]
    if not hi_x > lo_x:
        lo_x, hi_x = lo_x - 1.0, hi_x + 1.0

    def px(x: float) -> str:
        return _number(PAD + (x - lo_x) / (hi_x - lo_x) * (WIDTH - 2 * PAD))

    def py(y: float) -> str:
        return _number(HEIGHT - PAD - (y - lo_y) / (hi_y - lo_y) * (HEIGHT - 2 * PAD))

    parts = [
        f'<svg xmlns="http://www.w3.org/2000/svg" width="{WIDTH}" height="{HEIGHT}" viewBox="0 0 {WIDTH} {HEIGHT}">',
        f'<rect width="{WIDTH}" height="{HEIGHT}" fill="#fff" stroke="#ccc"/>',
    ]
    top, bottom = _number(PAD / 2), _number(HEIGHT - PAD / 2)
    for x in {knots_x[0], knots_x[-1]}:
        parts.append(f'<line x1="{px(x)}" y1="{top}" x2="{px(x)}" y2="{bottom}" stroke="#999" stroke-dasharray="3 3"/>')
    for d in range(dims):
        colour = _COLOURS[d % len(_COLOURS)]
        points = " ".join(f"{px(x)},{py(y)}" for x, y in zip(xs, values[:, d], strict=True) if math.isfinite(y))
        parts.append(f'<polyline fill="none" stroke="{colour}" stroke-width="1.5" points="{points}"/>')
    for d_handle, kx, hx, hy in handles:
        colour = _COLOURS[d_handle[0] % len(_COLOURS)]
        ky = float(knots_y[d_handle[1], d_handle[0]])
        parts.append(
            f'<line x1="{px(kx)}" y1="{py(ky)}" x2="{px(hx)}" y2="{py(hy)}" stroke="{colour}" stroke-opacity=".5"/>'
        )
        parts.append(
            f'<rect x="{_number(float(px(hx)) - 2)}" y="{_number(float(py(hy)) - 2)}" '
            f'width="4" height="4" fill="{colour}"/>'
        )
    for d in range(dims):
        colour = _COLOURS[d % len(_COLOURS)]
        for x, y in zip(knots_x, knots_y[:, d], strict=True):
            parts.append(f'<circle cx="{px(x)}" cy="{py(float(y))}" r="2.5" fill="{colour}"/>')
    parts.append("</svg>")
    return Picture("".join(parts), xs, values.tolist())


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
