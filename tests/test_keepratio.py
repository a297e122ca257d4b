"""One Keep Ratio implementation (`targetcurves.facts.keepratio`), used on numbers by lint rule TC114
and on numpy arrays by `Curve`: both uses give bit-identical handles and flags."""

from __future__ import annotations

import numpy as np
from hypothesis import given
from hypothesis import strategies as st

from targetcurves.curves.curve import Curve
from targetcurves.facts.keepratio import correct_handles
from targetcurves.rules.regression import correct_segment

coordinates = st.floats(-10.0, 10.0, allow_nan=False)
widths = st.floats(-3.0, 4.0, allow_nan=False)


@st.composite
def segments(draw: st.DrawFn) -> tuple[float, ...]:
    x0 = draw(coordinates)
    x1 = x0 + draw(st.floats(1e-3, 10.0))
    y0, y1 = draw(coordinates), draw(coordinates)
    interval = x1 - x0
    ox = x0 + draw(widths) * interval
    ix = x1 - draw(widths) * interval
    return x0, y0, x1, y1, ox, draw(coordinates), ix, draw(coordinates)


@given(st.lists(segments(), min_size=1, max_size=8))
def test_numbers_and_arrays_agree_bit_for_bit(many: list[tuple[float, ...]]) -> None:
    columns = [np.array(column) for column in zip(*many, strict=True)]
    with np.errstate(all="ignore"):
        arrays = correct_handles(*columns, np)
    for i, segment in enumerate(many):
        numbers = correct_handles(*segment)
        for field in numbers._fields:
            one, vector = getattr(numbers, field), getattr(arrays, field)
            assert repr(one) == repr(vector[i].item()), field


@given(segments())
def test_the_rule_and_evaluation_correct_alike(segment: tuple[float, ...]) -> None:
    x0, y0, x1, y1, ox, oy, ix, iy = segment
    curve = Curve([x0, x1], [y0, y1], [[x0, y0], [ix, iy]], [[ox, oy], [x1, y1]], "bezier")
    corrected = correct_segment((x0, y0), (ox, oy), (ix, iy), (x1, y1))
    handles = curve.corrected_handles()
    assert handles is not None
    tin, tout = handles
    if corrected is None:
        assert curve.regressive_segments() == ()
        assert (tout[0, 0], tout[0, 1], tin[1, 0], tin[1, 1]) == (ox, oy, ix, iy)
        return
    assert (tout[0, 0], tout[0, 1]) == corrected.out_handle
    assert (tin[1, 0], tin[1, 1]) == corrected.in_handle
    (only,) = curve.regressive_segments()
    assert (only.out_backwards, only.in_backwards, only.overreach) == (
        corrected.out_backwards,
        corrected.in_backwards,
        corrected.overreach,
    )
