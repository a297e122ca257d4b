"""One answer to each question the commands share (issue 18): the method of each point and
segment, the spelling of a place, the time of a knot. Each is decided in one module; these
tests hold the readers of a curve to it."""

from __future__ import annotations

from hypothesis import given
from hypothesis import strategies as st

import targetcurves
from targetcurves.curves.reader import read_curve
from targetcurves.facts.curvefacts import CurveFacts
from targetcurves.facts.methods import point_methods, segment_methods

METHODS = st.sampled_from(["step", "linear", "bezier"])


def test_point_and_segment_methods():
    assert point_methods("step", 3) == ["step"] * 3 and segment_methods("step", 3) == ["step"] * 2
    assert point_methods(None, 2) == ["linear", "linear"] and segment_methods(None, 1) == []
    assert segment_methods(["step", "bezier", "linear"], 3) == ["step", "bezier"]
    assert segment_methods("bezier", 0) == []


@given(
    st.integers(1, 6).flatmap(
        lambda n: st.tuples(st.just(n), st.one_of(METHODS, st.lists(METHODS, min_size=n, max_size=n)))
    )
)
def test_every_reader_of_a_curve_tells_the_same_segments(case):
    n, interpolation = case
    written = (
        f'"{interpolation}"'
        if isinstance(interpolation, str)
        else "{ " + ", ".join(f'"{m}"' for m in interpolation) + " }"
    )
    rows = ", ".join(f"{{ {i}, {i} }}" for i in range(n))
    text = (
        f"input = {{ {', '.join(str(i) for i in range(n))} }}\noutput = {{ {', '.join('0' for _ in range(n))} }}\n"
        f"in_tangent = {{ {rows} }}\nout_tangent = {{ {rows} }}\ninterpolation = {written}\n"
    )
    table = targetcurves.loads(text)
    record = read_curve(table, "")
    expected = tuple(segment_methods(interpolation, n))
    assert record.segment_interpolation == expected
    assert record.point_interpolation == tuple(point_methods(interpolation, n))
    assert tuple(CurveFacts(table, "").segment_methods or ()) == expected
    assert record.to_curve().segment_interpolation == expected


# ---- one time conversion: USD's time codes are Blender's frames ----------------------------------

FINITE = st.floats(-1e6, 1e6, allow_nan=False, allow_infinity=False)


@given(st.lists(FINITE, min_size=1, max_size=5, unique=True), st.sampled_from([24.0, 25.0, 30.0, 29.97, 60.0, 1000.0]))
def test_usd_and_blender_put_a_knot_at_the_same_time(inputs, fps):
    from targetcurves.blender.mapping import fcurves_of
    from targetcurves.converters.usd.spline import knot_rows
    from targetcurves.facts.timecodes import seconds, time_code

    xs = sorted(inputs)
    text = f"input = {{ {', '.join(repr(x) for x in xs)} }}\noutput = {{ {', '.join('0' for _ in xs)} }}\n"
    record = read_curve(targetcurves.loads(text), "")
    frames = [key.frame for key in fcurves_of(record, fps)[0].keys]
    codes = [row[0] for row in knot_rows(record, 0, fps)]
    assert frames[: len(xs)] == codes == [time_code(x, fps) for x in xs]
    for code, x in zip(codes, xs, strict=True):  # and back: the input, within a few ulps
        assert abs(seconds(code, fps) - x) <= 1e-15 * max(1.0, abs(x))


def test_the_conversion_keeps_the_numbers_as_written():
    from targetcurves.facts.timecodes import seconds, time_code

    assert time_code(0.1, 24) == 2.4 and seconds(2.4, 24) == 0.1  # not 2.4000000000000004


# ---- one spelling of a place ------------------------------------------------------------------

KEYS = st.lists(st.one_of(st.integers(1, 40), st.text(min_size=0, max_size=8)), min_size=1, max_size=4)


@given(KEYS)
def test_a_place_reads_back_from_its_spelling(keys):
    from targetcurves.data.places import at_place, format_path, parse_path, shown_place

    assert parse_path(format_path(keys)) == tuple(keys)
    assert shown_place(keys) == f"`{format_path(keys)}`" and at_place(keys) == f"at `{format_path(keys)}`"
    assert shown_place(()) == "the top of the file"


def test_the_writer_the_json_form_and_the_edits_name_a_place_alike():
    import math

    import pytest

    from targetcurves.data.jsonform import to_json_value
    from targetcurves.data.model import Table
    from targetcurves.gate.differences import first_difference, shown
    from targetcurves.rewrite.writer import WriteError, write_table

    place = '`fx."muzzle flash".2`'
    table = Table.from_python({"fx": {"muzzle flash": [0.0, math.inf]}})
    with pytest.raises(WriteError, match=place.replace(".", r"\.")):
        write_table(table)
    text = 'fx = { ["muzzle flash"] = { 0, 1e999 } }\n'
    problems = []
    try:
        to_json_value(targetcurves.loads(text))
    except Exception as error:  # ParseError: the TC004 finding names the place
        problems = [d.message for d in error.diagnostics]  # type: ignore[attr-defined]
    assert any(place in message for message in problems), problems
    before, after = (targetcurves.loads(f'fx = {{ ["muzzle flash"] = {{ 0, {y} }} }}\n') for y in (1, 2))
    assert shown(first_difference(before, after) or ()) == place  # as the rewrite gate names it
