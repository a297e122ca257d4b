"""Regressive Bezier handles and their correction, in pure Python (one segment at a time).

The same correction `targetcurves.Curve` applies, vectorised, when it evaluates (SPEC §3): a
handle on the wrong side of its point collapses onto the point; then handles that overreach are
shortened by the rule OpenUSD's Ts library applies when it evaluates a spline, anti-regression
"Keep Ratio" (pxr/base/ts/regressionPreventer.cpp, `_AreTanWidthsRegressive` and
`_AdjustWithKeepRatio`), so that a curve and its USD export evaluate identically.
"""

from __future__ import annotations

import math
from typing import NamedTuple

# The constants of pxr/base/ts/regressionPreventer.cpp.
WRITE_PADDING = 1e-5  # kWritePadding: corrected handles end this much inside the limit
READ_PADDING = 1e-6  # kReadPadding: the margin the regression test insists on
CONTAINED_MAX = 1.0  # kContainedMax: handles within the segment never regress


class SegmentCorrection(NamedTuple):
    """How evaluation corrects the handles of one Bezier segment (one output dimension).

    Handles are absolute (input, output) positions. `out_backwards`: the start point's out
    handle lay before its point; `in_backwards`: the end point's in handle lay after its point;
    `overreach`: the handles were shortened by Keep Ratio. `width_out` / `width_in`: the handle
    widths as given, as fractions of the segment's width.
    """

    out_handle: tuple[float, float]
    in_handle: tuple[float, float]
    out_backwards: bool
    in_backwards: bool
    overreach: bool
    width_out: float
    width_in: float
    #: whether Keep Ratio moved each handle
    out_moved: bool = False
    in_moved: bool = False

    @property
    def out_changed(self) -> bool:
        return self.out_backwards or self.out_moved

    @property
    def in_changed(self) -> bool:
        return self.in_backwards or self.in_moved


def widths_regressive(width_out: float, width_in: float) -> bool:
    """Ts's `_AreTanWidthsRegressive`: do normalised handle widths make x(t) run backwards?"""
    if width_out <= CONTAINED_MAX and width_in <= CONTAINED_MAX:
        return False
    w1 = width_out + READ_PADDING
    w2 = width_in + READ_PADDING
    return (w1 * w1) + (w2 * w2) - 2 * (w1 + w2) + (w1 * w2) + 1 > 0.0


def keep_ratio(width_out: float, width_in: float) -> tuple[float, float]:
    """Ts's `_AdjustWithKeepRatio` for regressive widths: the corrected normalised widths."""
    if width_out < READ_PADDING:
        return width_out, CONTAINED_MAX - WRITE_PADDING
    if width_in < READ_PADDING:
        return CONTAINED_MAX - WRITE_PADDING, width_in
    ratio = width_out / width_in
    adjusted_in = (math.sqrt(ratio) + ratio + 1) / (ratio * ratio + ratio + 1)
    return ratio * adjusted_in - WRITE_PADDING, adjusted_in - WRITE_PADDING


def correct_segment(
    start: tuple[float, float],
    out_handle: tuple[float, float],
    in_handle: tuple[float, float],
    end: tuple[float, float],
) -> SegmentCorrection | None:
    """The correction of the segment from point `start` to point `end` (x strictly
    increasing), or None when its handles need none."""
    x0, y0 = start
    x1, y1 = end
    ox, oy = out_handle
    ix, iy = in_handle
    out_backwards = ox < x0
    in_backwards = ix > x1
    if out_backwards:
        ox, oy = x0, y0
    if in_backwards:
        ix, iy = x1, y1
    interval = x1 - x0
    width_out = (ox - x0) / interval
    width_in = (x1 - ix) / interval
    overreach = widths_regressive(width_out, width_in)
    out_moved = in_moved = False
    if overreach:
        new_out, new_in = keep_ratio(width_out, width_in)
        # As Ts's _SetActiveWidth / _SetOppositeWidth: the handle keeps its slope at the new
        # width. The arithmetic is Curve._correct_handles', operation for operation, so that
        # both give the same floats (a fix writes these: they must evaluate exactly as used).
        if new_out != width_out:
            wout = ox - x0
            slope = (oy - y0) / wout if wout else 0.0
            reach = new_out * interval
            ox, oy = x0 + reach, y0 + reach * slope
            out_moved = True
        if new_in != width_in:
            win = x1 - ix
            slope = (y1 - iy) / win if win else 0.0
            reach = new_in * interval
            ix, iy = x1 - reach, y1 - reach * slope
            in_moved = True
    if not (out_backwards or in_backwards or overreach):
        return None
    given_out = (out_handle[0] - x0) / interval
    given_in = (x1 - in_handle[0]) / interval
    return SegmentCorrection(
        (ox, oy), (ix, iy), out_backwards, in_backwards, overreach, given_out, given_in, out_moved, in_moved
    )


#: How far the written handles may be from those evaluation uses, as a fraction of the
#: segment's width (inputs) and of its extent in output (outputs); farther, no fix is offered.
SETTLE_TOLERANCE = 1e-3


def settled_handles(
    start: tuple[float, float], end: tuple[float, float], correction: SegmentCorrection
) -> tuple[tuple[float, float], tuple[float, float]] | None:
    """Handles to write so that evaluation uses them as written, as close as can be to the
    corrected ones; None when there are none close enough (a fix would change the curve).

    Where one handle is far shorter than the other (the "fringe" of Ts's ellipse) Keep
    Ratio's own result does not pass Ts's regression test (its write padding does not cover its
    read padding there), and may even put the short handle behind its point; written as is, it
    would be corrected again at each evaluation. So a handle behind its point goes onto it, and
    both are then shortened by the least factor that passes the test (typically a millionth).
    If that moves a handle by more than SETTLE_TOLERANCE (a nearly zero handle that Keep Ratio
    flipped to the wrong side, scaling its output offset with it), None.
    """
    x0, y0 = start
    x1, y1 = end
    used = correction.out_handle, correction.in_handle
    (ox, oy), (ix, iy) = used
    if ox < x0:
        ox, oy = x0, y0
    if ix > x1:
        ix, iy = x1, y1
    interval = x1 - x0

    def shortened(shrink: float) -> tuple[tuple[float, float], tuple[float, float]]:
        keep = 1.0 - shrink
        return (x0 + (ox - x0) * keep, y0 + (oy - y0) * keep), (x1 + (ix - x1) * keep, y1 + (iy - y1) * keep)

    def regressive(shrink: float) -> bool:
        out_handle, in_handle = shortened(shrink)
        return widths_regressive((out_handle[0] - x0) / interval, (x1 - in_handle[0]) / interval)

    if not widths_regressive((ox - x0) / interval, (x1 - ix) / interval):  # as evaluation tests them
        settled = (ox, oy), (ix, iy)
    else:
        low, high = 0.0, 1e-7
        while regressive(high):  # bracket the least shortening that passes, then bisect to it
            low, high = high, high * 2
            if high > SETTLE_TOLERANCE:
                return None
        for _ in range(40):
            middle = 0.5 * (low + high)
            low, high = (middle, high) if regressive(middle) else (low, middle)
        settled = shortened(high)
    extent = max(y0, y1, used[0][1], used[1][1]) - min(y0, y1, used[0][1], used[1][1])
    for (sx, sy), (ux, uy) in zip(settled, used, strict=True):
        if abs(sx - ux) > SETTLE_TOLERANCE * interval or abs(sy - uy) > SETTLE_TOLERANCE * extent:
            return None
    return settled
