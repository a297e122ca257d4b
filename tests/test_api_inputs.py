"""The Python API refuses what it cannot mean with a TypeError or ValueError and a message: never
an AttributeError from inside, a number made up from a string, or a NaN or infinity returned."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

import targetcurves
from targetcurves import Curve


@pytest.mark.parametrize("text", [None, 123, 1.5, ["a = 1"], {"a": 1}])
def test_loads_of_what_is_not_text_is_a_type_error(text):
    with pytest.raises(TypeError, match="loads\\(\\) takes the text of a file as str or bytes"):
        targetcurves.loads(text)


@pytest.mark.parametrize("path", [None, 123, ["x"]])
def test_load_of_what_is_not_a_path_is_a_type_error(path):
    with pytest.raises(TypeError, match="load\\(\\) takes a path"):
        targetcurves.load(path)


@pytest.mark.parametrize("table", [[1, 2], {"a": 1}, None, "a = 1"])
def test_find_curves_of_what_is_not_a_table_is_a_type_error(table):
    with pytest.raises(TypeError, match="find_curves\\(\\) takes a Table"):
        targetcurves.find_curves(table)


@pytest.mark.parametrize("x", [None, "0.5", b"0.5", ["0.5"], [None], [1.0, None], True, [True, False]])
def test_a_curve_evaluated_at_what_is_not_numbers_is_a_type_error(x):
    curve = Curve([0, 1], [0, 1])
    with pytest.raises(TypeError, match="x must be"):
        curve(x)


def test_inputs_beyond_any_float_are_a_value_error():
    # the rules refuse it as input validation (TC004), a CurveError, which is a ValueError
    with pytest.raises(ValueError, match="input 2 is not a finite number"):
        Curve([0, 10**400], [0, 1])
    with pytest.raises(ValueError, match="too large for a float"):
        Curve([0, 1], [0, 1])(10**400)


@pytest.mark.parametrize(
    "kwargs",
    [
        {"input": [-1e308, 1e308], "output": [0, 1], "pre": "cycle", "post": "cycle"},
        {"input": [-1e308, 1e308], "output": [0, 1]},
        {"input": [0, 1], "output": [-1e308, 1e308]},
        {"input": [0, 1], "output": [[0, -1e308], [1, 1e308]]},
    ],
)
def test_spans_beyond_the_largest_float_evaluate_within_their_points(kwargs):
    curve = Curve(**kwargs)  # rescaled internally (docs/curves.md#near-the-float-limits)
    x0, x1 = curve.domain
    inside = np.array([x0, x0 / 2 + x1 / 2, x1])
    values = np.asarray(curve(inside))
    assert np.isfinite(values).all()
    assert np.array_equal(values[[0, -1]], np.asarray(curve.output)[[0, -1]])


_huge = st.floats(-1.7e308, 1.7e308, allow_nan=False, allow_infinity=False)


@pytest.mark.filterwarnings("ignore::RuntimeWarning")  # numpy's overflow warning; the ValueError is checked
@given(
    st.lists(_huge, min_size=2, max_size=4, unique=True).map(sorted),
    st.data(),
    st.sampled_from(["constant", "gradient", "cycle", "oscillate", "cycle_relative"]),
    st.sampled_from(["constant", "gradient", "cycle", "oscillate", "cycle_relative"]),
    st.lists(_huge, min_size=6, max_size=6),
)
def test_huge_curves_compute_or_refuse_never_a_silent_nan_or_infinity(xs, data, pre, post, at):
    ys = data.draw(st.lists(_huge, min_size=len(xs), max_size=len(xs)))
    try:
        curve = Curve(xs, ys, pre=pre, post=post)
    except ValueError:
        return
    for x in at + xs:
        try:
            value = curve(x)
        except ValueError:
            continue
        assert np.isfinite(value), (x, value)


def test_load_of_a_path_with_a_nul_is_an_os_error_carrying_tc902():
    with pytest.raises(OSError) as raised:
        targetcurves.load("a\x00b.graphics")
    assert raised.value.diagnostics[0].code == "TC902"  # type: ignore[attr-defined]
    assert "the path contains a NUL character" in str(raised.value)
