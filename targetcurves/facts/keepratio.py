"""The correction of regressive Bezier handles, written once for numbers and for numpy arrays.

A handle on the wrong side of its point collapses onto the point; then handles that overreach
(x(t) would run backwards) are shortened by the rule OpenUSD's Ts library applies when it
evaluates a spline, anti-regression "Keep Ratio" (pxr/base/ts/regressionPreventer.cpp,
`_AreTanWidthsRegressive` and `_AdjustWithKeepRatio`; docs/curves.md#handles-that-run-backwards-the-regression-rule).

`correct_handles` works element-wise: given floats (with `SCALARS`) it corrects one segment, as
lint rule TC114 does; given numpy arrays (with the `numpy` module as `xp`) every Bezier segment
and output dimension at once, as `targetcurves.curves.curve.Curve` does. Both are this one function, so
the rule and evaluation cannot drift apart. Pure Python: numpy is passed in, never imported.
"""

from __future__ import annotations

import math
from typing import Any

from ..core.records import FrozenRecord, set_field
from .constants import TS_CONTAINED_MAX, TS_READ_PADDING, TS_WRITE_PADDING


class _Scalars:
    """The three array operations `correct_handles` needs, for plain floats (numpy's
    `where`, `sqrt` and `logical_not` have the same meaning element-wise)."""

    @staticmethod
    def where(condition: Any, if_true: Any, if_false: Any) -> Any:
        return if_true if condition else if_false

    sqrt = staticmethod(math.sqrt)

    @staticmethod
    def logical_not(value: Any) -> bool:
        return not value


SCALARS: Any = _Scalars()


class Corrected(FrozenRecord):
    """The handles as evaluation uses them, and what was done to them (element-wise).

    `out_backwards`: the out handle of the segment's start point lay before its point
    (collapsed onto it); `in_backwards`: the in handle of its end point lay after its point;
    `regressive`: the handles overreached and Keep Ratio shortened them; `out_moved` /
    `in_moved`: Keep Ratio moved the out handle / the in handle. (A record, not a NamedTuple:
    making a NamedTuple class compiles its methods at every import; start-up time,
    docs/lint.md#start-up-time.)"""

    __slots__ = (
        "out_x",
        "out_y",
        "in_x",
        "in_y",
        "out_backwards",
        "in_backwards",
        "regressive",
        "out_moved",
        "in_moved",
    )
    out_x: Any
    out_y: Any
    in_x: Any
    in_y: Any
    out_backwards: Any
    in_backwards: Any
    regressive: Any
    out_moved: Any
    in_moved: Any

    def __init__(
        self,
        out_x: Any,
        out_y: Any,
        in_x: Any,
        in_y: Any,
        out_backwards: Any,
        in_backwards: Any,
        regressive: Any,
        out_moved: Any,
        in_moved: Any,
    ) -> None:
        set_field(self, "out_x", out_x)
        set_field(self, "out_y", out_y)
        set_field(self, "in_x", in_x)
        set_field(self, "in_y", in_y)
        set_field(self, "out_backwards", out_backwards)
        set_field(self, "in_backwards", in_backwards)
        set_field(self, "regressive", regressive)
        set_field(self, "out_moved", out_moved)
        set_field(self, "in_moved", in_moved)


def widths_regressive(width_out: Any, width_in: Any, xp: Any = SCALARS) -> Any:
    """Ts's `_AreTanWidthsRegressive`: do normalised handle widths make x(t) run backwards?"""
    contained = (width_out <= TS_CONTAINED_MAX) & (width_in <= TS_CONTAINED_MAX)
    w1 = width_out + TS_READ_PADDING
    w2 = width_in + TS_READ_PADDING
    return xp.logical_not(contained) & ((w1 * w1) + (w2 * w2) - 2 * (w1 + w2) + (w1 * w2) + 1 > 0.0)


def keep_ratio(width_out: Any, width_in: Any, xp: Any = SCALARS) -> tuple[Any, Any]:
    """Ts's `_AdjustWithKeepRatio` for regressive widths: the corrected normalised widths
    (moved along the line of constant ratio onto Ts's ellipse, less the write padding)."""
    short_out = width_out < TS_READ_PADDING
    short_in = xp.logical_not(short_out) & (width_in < TS_READ_PADDING)
    # the ratio is used only when neither handle is short: a safe divisor elsewhere
    ratio = width_out / xp.where(short_out | short_in, 1.0, width_in)
    adjusted_in = (xp.sqrt(ratio) + ratio + 1) / (ratio * ratio + ratio + 1)
    limit = TS_CONTAINED_MAX - TS_WRITE_PADDING
    new_out = xp.where(short_out, width_out, xp.where(short_in, limit, ratio * adjusted_in - TS_WRITE_PADDING))
    new_in = xp.where(short_out, limit, xp.where(short_in, width_in, adjusted_in - TS_WRITE_PADDING))
    return new_out, new_in


def correct_handles(
    x0: Any, y0: Any, x1: Any, y1: Any, out_x: Any, out_y: Any, in_x: Any, in_y: Any, xp: Any = SCALARS
) -> Corrected:
    """The handles of the segment(s) from (x0, y0) to (x1, y1) (x1 > x0) as Ts evaluates them:
    `out_*` is the start point's out handle, `in_*` the end point's in handle, all absolute."""
    width_out = out_x - x0
    width_in = x1 - in_x
    out_backwards = width_out < 0
    in_backwards = width_in < 0
    out_x = xp.where(out_backwards, x0, out_x)
    out_y = xp.where(out_backwards, y0, out_y)
    in_x = xp.where(in_backwards, x1, in_x)
    in_y = xp.where(in_backwards, y1, in_y)
    width_out = xp.where(out_backwards, 0.0, width_out)
    width_in = xp.where(in_backwards, 0.0, width_in)
    interval = x1 - x0
    w1 = width_out / interval
    w2 = width_in / interval
    regressive = widths_regressive(w1, w2, xp)
    new_w1, new_w2 = keep_ratio(w1, w2, xp)
    out_moved = regressive & (new_w1 != w1)
    in_moved = regressive & (new_w2 != w2)
    # As Ts's _SetActiveWidth / _SetOppositeWidth: the handle keeps its slope at its new width.
    # (A moved handle has a width > 0: the divisors are replaced only where they are unused.)
    slope_out = (out_y - y0) / xp.where(width_out == 0, 1.0, width_out)
    slope_in = (y1 - in_y) / xp.where(width_in == 0, 1.0, width_in)
    new_width_out = new_w1 * interval
    new_width_in = new_w2 * interval
    out_x = xp.where(out_moved, x0 + new_width_out, out_x)
    out_y = xp.where(out_moved, y0 + new_width_out * slope_out, out_y)
    in_x = xp.where(in_moved, x1 - new_width_in, in_x)
    in_y = xp.where(in_moved, y1 - new_width_in * slope_in, in_y)
    return Corrected(out_x, out_y, in_x, in_y, out_backwards, in_backwards, regressive, out_moved, in_moved)


__all__ = ["SCALARS", "Corrected", "correct_handles", "keep_ratio", "widths_regressive"]
