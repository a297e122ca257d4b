"""The span of each number of a nested number table (what findings in tangent tables point
at) is its numeral as written, whatever order the rows are asked in: rows are scanned once,
when first asked for (syntax.NumberTable.element_offsets), not once per finding; a row is found
by where it opens, since the token holds no other braces, and must be the text's own row."""

from __future__ import annotations

import re

from hypothesis import given, settings
from hypothesis import strategies as st

from targetcurves.data.loader import Loader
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


_ROW = re.compile(r"\{[^{}]*\}")
_SPACE = st.sampled_from(["", " ", "  ", "\n", "\t", " \r\n "])
#: the numerals above, and some in other spellings JSON reads
_NUMERAL = st.one_of(
    NUMERALS, st.floats(-1e6, 1e6, allow_nan=False).map(repr), st.sampled_from(["-1e-05", "2E+3", "10.25e1"])
)


@st.composite
def matrices(draw) -> str:
    rows = draw(st.lists(st.lists(_NUMERAL, min_size=1, max_size=4), min_size=1, max_size=8))
    parts = []
    for row in rows:
        inner = draw(st.sampled_from([",", ";"])).join(f"{draw(_SPACE)}{n}{draw(_SPACE)}" for n in row)
        parts.append(f"{{{draw(_SPACE)}{inner}{draw(_SPACE)}}}")
    glue = [f"{draw(_SPACE)}{draw(st.sampled_from([',', ';', '']))}{draw(_SPACE)}" for _ in parts]
    return "{" + draw(_SPACE) + "".join(p + g for p, g in zip(parts, glue, strict=True)) + "}"


@given(matrices())
def test_rows_and_numbers_are_found_where_the_text_writes_them(matrix) -> None:
    text = f"m = {matrix}\n"
    loaded = Loader().loads(text, "m.curves")
    table = loaded.table["m"]
    node = table.node
    if type(node) is not NumberTable or not node.nested:  # not read as one token: other code
        return
    start = text.index("{")
    rows = [m.span() for m in _ROW.finditer(text, start + 1, len(text.rstrip()) - 1)]
    assert node.row_offsets() == rows
    for r, (row_start, row_end) in enumerate(rows):
        assert (node.row_span(r).start, node.row_span(r).end) == (row_start, row_end)
        numerals = re.findall(r"[-+.0-9eE]+", text[row_start:row_end])
        assert [text[a:b] for a, b in node.element_offsets(r)] == numerals
        assert len(numerals) == len(table.get(r + 1).array())
