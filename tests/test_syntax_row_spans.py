"""The span of each number of a nested number table (what findings in tangent tables point
at) is its numeral as written, whatever order the rows are asked in: rows are scanned once,
when first asked for (syntax.NumberTable.element_offsets), not once per finding."""

from __future__ import annotations

from hypothesis import given, settings
from hypothesis import strategies as st

from targetcurves.text.parser import parse
from targetcurves.text.syntax import NumberTable

NUMERALS = st.one_of(
    st.integers(-(10**6), 10**6).map(str),
    st.floats(-1e6, 1e6, allow_nan=False, allow_infinity=False).map(lambda v: f"{v:.6g}"),
)
ROWS = st.lists(st.lists(NUMERALS, min_size=1, max_size=4), min_size=1, max_size=12)


@settings(max_examples=150, deadline=None)
@given(ROWS, st.randoms(use_true_random=False), st.sampled_from([" ", "", "\n\t"]))
def test_row_spans_are_the_numerals_as_written(rows, rng, gap):
    text = "t = {" + gap + ("," + gap).join("{ " + ", ".join(row) + " }" for row in rows) + gap + "}\n"
    table = parse(text, "t.curve").entries[0].value
    assert isinstance(table, NumberTable) and table.nested
    asked = [(r, i) for r, row in enumerate(rows) for i in range(len(row))]
    rng.shuffle(asked)
    for r, i in asked * 2:  # twice: the second time from what the first scan kept
        assert table.element_span(i, row=r).text == rows[r][i]
        assert table.element_text(i, row=r) == rows[r][i]
