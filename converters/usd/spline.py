"""The spline mapping, both ways: a curve component's knot rows and extrapolations, Ts splines
made of them, and the rows of a Ts spline (docs/usd.md#the-spline-mapping).
"""

from __future__ import annotations

from typing import Any

from targetcurves.curves.reader import CurveRecord
from targetcurves.facts.timecodes import time_code

from .layout import KnotRow

METHOD_OF_INTERP = {"Held": "step", "Linear": "linear", "Curve": "bezier"}
LOOPS = {"cycle": "LoopReset", "cycle_relative": "LoopRepeat", "oscillate": "LoopOscillate"}
BEHAVIOUR_OF_LOOP = {mode: behaviour for behaviour, mode in LOOPS.items()}


def points_of(record: CurveRecord) -> tuple[list[Any], list[Any]]:
    """The inputs and outputs of a usable record (read_curve fills both)."""
    if record.input is None or record.output is None:
        raise ValueError(f"curve `{record.path}` has no points to convert")
    return record.input, record.output


def knot_rows(record: CurveRecord, d: int, scale: float, problems: list[str] | None = None) -> list[KnotRow]:
    """The knots of component d by the mapping of docs/usd.md#the-spline-mapping. Only handles a Bezier segment
    uses are written (USD keeps no others: usda drops them). A handle behind its point
    collapses onto it (as evaluation does); a vertical handle (no width, some height) can't
    be a Ts tangent: it is written flat, and said in `problems`."""
    xs, outputs = points_of(record)
    methods = record.point_interpolation
    ys = outputs if record.is_scalar else [row[d] for row in outputs]
    tin, tout = record.in_tangent or [], record.out_tangent or []  # a Bezier segment has both
    last = len(xs) - 1
    hx_at, hy_at = 2 * d, 2 * d + 1
    rows: list[KnotRow] = []
    append = rows.append
    before = None  # the previous point's method
    for i, x in enumerate(xs):
        y, method = ys[i], methods[i]
        pre_w = pre_s = post_w = post_s = 0.0
        if method == "bezier" and i < last:
            handle = tout[i]
            hx, hy = handle[hx_at], handle[hy_at]
            width = hx - x
            if width > 0:
                post_w = width * scale
                post_s = (hy - y) / post_w
            elif width == 0 and hy != y and problems is not None:
                problems.append(f"the out handle of point {i + 1} is vertical")
        if before == "bezier":
            handle = tin[i]
            hx, hy = handle[hx_at], handle[hy_at]
            width = x - hx
            if width > 0:
                pre_w = width * scale
                pre_s = (y - hy) / pre_w
            elif width == 0 and hy != y and problems is not None:
                problems.append(f"the in handle of point {i + 1} is vertical")
        append((time_code(x, scale), float(y), method, pre_w, pre_s, post_w, post_s))
        before = method
    return rows


def used_tangents_only(rows: list[KnotRow]) -> list[KnotRow]:
    """Rows with the tangents no Bezier segment uses set to zero (as knot_rows writes them)."""
    out = []
    last = len(rows) - 1
    for i, (time, value, method, pre_w, pre_s, post_w, post_s) in enumerate(rows):
        if not (i > 0 and rows[i - 1][2] == "bezier"):
            pre_w = pre_s = 0.0
        if not (i < last and method == "bezier"):
            post_w = post_s = 0.0
        out.append((time, value, method, pre_w, pre_s, post_w, post_s))
    return out


def extrapolations(record: CurveRecord, d: int, scale: float) -> tuple[tuple[str, float], tuple[str, float]]:
    """(mode, slope) before and after the knots: docs/usd.md#the-spline-mapping."""
    xs, ys = points_of(record)
    out = []
    for side, behaviour in (("pre", record.pre), ("post", record.post)):
        if behaviour == "constant":
            out.append(("Held", 0.0))
        elif behaviour == "gradient":
            slope = 0.0
            if len(xs) > 1:
                a, b = (0, 1) if side == "pre" else (-2, -1)
                ya, yb = (ys[a], ys[b]) if record.is_scalar else (ys[a][d], ys[b][d])
                slope = (yb - ya) / ((xs[b] - xs[a]) * scale)
            out.append(("Sloped", slope))
        else:
            out.append((LOOPS[behaviour], 0.0))
    return out[0], out[1]


def loop_end(record: CurveRecord, fps: float) -> str | None:
    """What Ts can't hold of a curve that cycles after its last point (docs/usd.md#loops): at
    exactly its last input, Ts evaluates a LoopReset spline's last knot as a copy of its first,
    so where the last output differs from the first, USD gives the first there. None when not."""
    xs, ys = points_of(record)
    if record.post != "cycle" or ys[0] == ys[-1]:
        return None
    shown = (lambda y: f"{y!r}") if record.is_scalar else (lambda y: "{ " + ", ".join(map(repr, y)) + " }")
    return (
        f"it cycles after its last point and its last output differs from its first: at exactly its last input "
        f"({xs[-1]!r} s, time code {time_code(xs[-1], fps)!r}) USD gives the first output, {shown(ys[0])}, where "
        f"Targetware gives the last, {shown(ys[-1])} (Ts evaluates a looping spline's last knot as a copy of its "
        "first; everywhere else they agree); --animation samples holds Targetware's value there"
    )


def scaled_rows(rows: list[KnotRow], scale: float) -> list[KnotRow]:
    """Knot rows with the values (and slopes) times `scale`: a curve in an attribute's units."""
    if scale == 1:
        return rows
    return [(t, y * scale, m, pw, ps * scale, qw, qs * scale) for t, y, m, pw, ps, qw, qs in rows]


def scaled_extrapolations(
    sides: tuple[tuple[str, float], tuple[str, float]], scale: float
) -> tuple[tuple[str, float], tuple[str, float]]:
    (pre, pre_slope), (post, post_slope) = sides
    return (pre, pre_slope * scale), (post, post_slope * scale)


def as_stored(value: float, value_type: str) -> float:
    """`value` as an attribute (or spline) of `value_type` stores it: float and half rounded."""
    if value_type not in ("float", "half"):
        return value
    import numpy as np

    with np.errstate(over="ignore"):
        return float(np.float32(value) if value_type == "float" else np.float16(value))


def stored_row(row: KnotRow, value_type: str) -> KnotRow:
    """A knot row as a spline of `value_type` stores it (values and slopes; times are doubles)."""
    if value_type not in ("float", "half"):
        return row
    t, y, m, pw, ps, qw, qs = row
    return (t, as_stored(y, value_type), m, pw, as_stored(ps, value_type), qw, as_stored(qs, value_type))


class SplineMaker:
    """Ts splines from knot rows with little Python per knot: one `Ts.Knot` is reused (SetKnot
    copies it) through setters bound once, and the extrapolations without a slope are made once."""

    def __init__(self, value_type: str = "double") -> None:
        from pxr import Ts

        self.Ts = Ts
        self.value_type = value_type
        self.interp = {"step": Ts.InterpHeld, "linear": Ts.InterpLinear, "bezier": Ts.InterpCurve}
        knot = self.knot = Ts.Knot(typeName=value_type)
        self.setters = (
            knot.SetTime,
            knot.SetValue,
            knot.SetNextInterpolation,
            knot.SetPreTanWidth,
            knot.SetPreTanSlope,
            knot.SetPostTanWidth,
            knot.SetPostTanSlope,
        )
        self.fixed = {mode: Ts.Extrapolation(getattr(Ts, "Extrap" + mode)) for mode in ("Held", *LOOPS.values())}

    def __call__(self, rows: list[KnotRow], pre: tuple[str, float], post: tuple[str, float]) -> Any:
        Ts, interp, knot = self.Ts, self.interp, self.knot
        set_time, set_value, set_interp, set_pre_w, set_pre_s, set_post_w, set_post_s = self.setters
        spline = Ts.Spline(self.value_type)
        spline.SetCurveType(Ts.CurveTypeBezier)
        set_knot = spline.SetKnot
        for time, value, method, pre_w, pre_s, post_w, post_s in rows:
            set_time(time)
            set_value(value)
            set_interp(interp[method])
            set_pre_w(pre_w)
            set_pre_s(pre_s)
            set_post_w(post_w)
            set_post_s(post_s)
            set_knot(knot)
        for (mode, slope), setter in ((pre, spline.SetPreExtrapolation), (post, spline.SetPostExtrapolation)):
            extrapolation = self.fixed.get(mode)
            if extrapolation is None:
                extrapolation = Ts.Extrapolation(getattr(Ts, "Extrap" + mode))
                if mode == "Sloped":
                    extrapolation.slope = slope
            setter(extrapolation)
        return spline


def knot_row(knot: Any) -> KnotRow:
    return (
        knot.GetTime(),
        float(knot.GetValue()),
        METHOD_OF_INTERP.get(knot.GetNextInterpolation().name[6:], "step"),
        knot.GetPreTanWidth(),
        float(knot.GetPreTanSlope()),
        knot.GetPostTanWidth(),
        float(knot.GetPostTanSlope()),
    )


def spline_rows(spline: Any) -> list[KnotRow]:
    return [knot_row(knot) for knot in spline.GetKnots().values()]


def extrapolation_of(extrapolation: Any) -> tuple[str, float]:
    mode = extrapolation.mode.name[6:]  # ExtrapLoopReset -> LoopReset
    return (mode, float(extrapolation.slope) if mode == "Sloped" else 0.0)
