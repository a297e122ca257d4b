"""Messages are for people: no numpy repr (`np.float64(0.5)`) in any rule's message or notes, nor
in the API's errors, whatever numbers a table made in code holds; `str(Diagnostic)` is the
rendered message."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from targetcurves import Curve, loads
from targetcurves.core.diagnostics import Diagnostic
from targetcurves.data.loader import Loaded
from targetcurves.data.model import Table
from targetcurves.rules import all_rules, check

_NUMPY = (np.float64, np.float32, np.int64, np.int32)
_number = st.one_of(st.integers(-5, 5), st.floats(-5, 5, allow_nan=False, width=32), st.sampled_from([0.5, 1e-12, 2.0]))
_numpy_number = st.tuples(st.sampled_from(_NUMPY), _number).map(lambda pair: pair[0](pair[1]))
_cell = st.one_of(_numpy_number, _numpy_number, st.sampled_from(["x", True, "bezier"]))
_row = st.lists(_cell, min_size=0, max_size=4)
_curve = st.fixed_dictionaries(
    {
        "input": st.lists(_cell, min_size=0, max_size=4),
        "output": st.one_of(st.lists(_cell, max_size=4), st.lists(_row, max_size=4)),
    },
    optional={
        "in_tangent": st.lists(_row, max_size=4),
        "out_tangent": st.lists(_row, max_size=4),
        "interpolation": st.one_of(
            st.sampled_from(["bezier", "linear", "step", "cubic"]),
            st.lists(st.sampled_from(["bezier", "step", "x"]), max_size=4),
        ),
        "pre_behaviour": st.sampled_from(["cycle", "cycl", "constant"]),
        "post_behavior": st.sampled_from(["oscillate", "gradient"]),
        "extra": _numpy_number,
    },
)


def _shows_numpy(text: str) -> bool:
    return "np." in text or "numpy" in text or "float64" in text or "int64" in text


@given(st.lists(_curve, min_size=1, max_size=3))
def test_no_rule_message_shows_a_numpy_repr(curves):
    table = Table.from_python({f"c{i}": curve for i, curve in enumerate(curves)})
    codes = [rule.code for rule in all_rules()]
    for diagnostic in check(Loaded(table), codes):
        for text in (diagnostic.message, *diagnostic.notes):
            assert not _shows_numpy(text), (diagnostic.code, text)


def test_numpy_scalars_in_a_table_made_in_code_are_python_numbers():
    table = Table.from_python({"input": [np.float64(0.5), np.int64(2)], "n": np.float32(1.5)})
    assert [type(v) for v in table["input"].values()] == [float, int]
    assert type(Table([np.float64(1)])[1]) is float and type(table["n"]) is float


@pytest.mark.parametrize(
    "kwargs",
    [
        {"input": np.array([0.0, 2.0, 1.0]), "output": np.array([0.0, 1.0, 2.0])},
        {"input": np.array([0.0, 1.0]), "output": np.array([0.0, 1.0]), "pre": np.str_("cycl")},
        {"input": np.array([0.0, 1.0]), "output": np.array([0.0, np.inf])},
    ],
)
def test_curve_errors_show_no_numpy_repr(kwargs):
    with pytest.raises(ValueError) as raised:
        Curve(**kwargs)
    assert not _shows_numpy(str(raised.value)), str(raised.value)


def test_str_of_a_diagnostic_is_its_rendered_message():
    try:
        loads("a = { 1,, 2 }", path="x.graphics")
    except ValueError as error:
        diagnostic: Diagnostic = error.diagnostics[0]  # type: ignore[attr-defined]
    assert str(diagnostic) == diagnostic.render()
    assert str(diagnostic).startswith("x.graphics:1:9: TC001 two separators in a row")
    assert "^" in str(diagnostic)
