"""Regressive Bezier handles, one segment at a time, for lint rule TC114 and its fix.

The correction itself is `targetcurves.facts.keepratio` (the one implementation, which
`targetcurves.Curve` applies to all segments at once when it evaluates;
docs/curves.md#handles-that-run-backwards-the-regression-rule): a handle on the wrong side of
its point collapses onto the point; then handles that overreach are shortened by OpenUSD Ts's
anti-regression "Keep Ratio". Here: what was corrected, and handles a fix can write so that
evaluation uses them as written.
"""

from __future__ import annotations

from ..core.records import FrozenRecord, set_field
from ..facts.keepratio import correct_handles, widths_regressive


class SegmentCorrection(FrozenRecord):
    """How evaluation corrects the handles of one Bezier segment (one output dimension).

    Handles are absolute (input, output) positions. `out_backwards`: the start point's out
    handle lay before its point; `in_backwards`: the end point's in handle lay after its point;
    `overreach`: the handles were shortened by Keep Ratio. `width_out` / `width_in`: the handle
    widths as given, as fractions of the segment's width. `out_moved` / `in_moved`: whether
    Keep Ratio moved each handle. (A record, not a NamedTuple: start-up time,
    docs/lint.md#start-up-time.)
    """

    __slots__ = (
        "out_handle",
        "in_handle",
        "out_backwards",
        "in_backwards",
        "overreach",
        "width_out",
        "width_in",
        "out_moved",
        "in_moved",
    )
    out_handle: tuple[float, float]
    in_handle: tuple[float, float]
    out_backwards: bool
    in_backwards: bool
    overreach: bool
    width_out: float
    width_in: float
    out_moved: bool
    in_moved: bool

    def __init__(
        self,
        out_handle: tuple[float, float],
        in_handle: tuple[float, float],
        out_backwards: bool,
        in_backwards: bool,
        overreach: bool,
        width_out: float,
        width_in: float,
        out_moved: bool = False,
        in_moved: bool = False,
    ) -> None:
        set_field(self, "out_handle", out_handle)
        set_field(self, "in_handle", in_handle)
        set_field(self, "out_backwards", out_backwards)
        set_field(self, "in_backwards", in_backwards)
        set_field(self, "overreach", overreach)
        set_field(self, "width_out", width_out)
        set_field(self, "width_in", width_in)
        set_field(self, "out_moved", out_moved)
        set_field(self, "in_moved", in_moved)

    @property
    def out_changed(self) -> bool:
        return self.out_backwards or self.out_moved

    @property
    def in_changed(self) -> bool:
        return self.in_backwards or self.in_moved


def correct_segment(
    start: tuple[float, float],
    out_handle: tuple[float, float],
    in_handle: tuple[float, float],
    end: tuple[float, float],
) -> SegmentCorrection | None:
    """The correction of the segment from point `start` to point `end` (x strictly
    increasing), or None when its handles need none (`targetcurves.facts.keepratio`, as evaluation)."""
    x0, y0 = start
    x1, y1 = end
    done = correct_handles(x0, y0, x1, y1, *out_handle, *in_handle)
    if not (done.out_backwards or done.in_backwards or done.regressive):
        return None
    interval = x1 - x0
    given_out = (out_handle[0] - x0) / interval
    given_in = (x1 - in_handle[0]) / interval
    return SegmentCorrection(
        (done.out_x, done.out_y),
        (done.in_x, done.in_y),
        done.out_backwards,
        done.in_backwards,
        done.regressive,
        given_out,
        given_in,
        done.out_moved,
        done.in_moved,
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
    if not widths_regressive((ox - x0) / interval, (x1 - ix) / interval):  # as evaluation tests them
        settled = (ox, oy), (ix, iy)
    else:
        segment = (x0, y0, x1, y1, ox, oy, ix, iy)
        low, high = 0.0, 1e-7
        while _regressive(segment, high):  # bracket the least shortening that passes, then bisect to it
            low, high = high, high * 2
            if high > SETTLE_TOLERANCE:
                return None
        for _ in range(40):
            middle = 0.5 * (low + high)
            low, high = (middle, high) if _regressive(segment, middle) else (low, middle)
        settled = _shortened(segment, high)
    extent = max(y0, y1, used[0][1], used[1][1]) - min(y0, y1, used[0][1], used[1][1])
    for (sx, sy), (ux, uy) in zip(settled, used, strict=True):
        if abs(sx - ux) > SETTLE_TOLERANCE * interval or abs(sy - uy) > SETTLE_TOLERANCE * extent:
            return None
    return settled


# (module functions, not closures in settled_handles: most calls take no bisection, and a
# closure would make each of them build two functions and reach its numbers through cells)
def _shortened(segment: tuple[float, ...], shrink: float) -> tuple[tuple[float, float], tuple[float, float]]:
    """Both handles of the segment (x0, y0, x1, y1, out x, out y, in x, in y) shortened by
    the fraction `shrink`."""
    x0, y0, x1, y1, ox, oy, ix, iy = segment
    keep = 1.0 - shrink
    return (x0 + (ox - x0) * keep, y0 + (oy - y0) * keep), (x1 + (ix - x1) * keep, y1 + (iy - y1) * keep)


def _regressive(segment: tuple[float, ...], shrink: float) -> bool:
    """Whether evaluation finds the handles shortened by `shrink` regressive."""
    x0, x1 = segment[0], segment[2]
    out_handle, in_handle = _shortened(segment, shrink)
    interval = x1 - x0
    return widths_regressive((out_handle[0] - x0) / interval, (x1 - in_handle[0]) / interval)
