"""Lines end at LF, CRLF or CR (docs/format.md#encoding-line-endings-positions): a text without
a CR has its line starts found by looking for LF alone, and they must be the same."""

from __future__ import annotations

import re

from hypothesis import given
from hypothesis import strategies as st

from targetcurves.core.source import SourceFile

_ANY_ENDING = re.compile(r"\r\n|\r|\n")


@given(st.text(alphabet="ab \t\n\r\u2028\x0b", max_size=60))  # U+2028 and VT end no line
def test_line_starts_are_where_each_line_ending_ends(text) -> None:
    assert SourceFile(text).line_starts == [0] + [m.end() for m in _ANY_ENDING.finditer(text)]
