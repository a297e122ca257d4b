"""The language server's pure parts, with properties: positions in each encoding (against
Python's own codecs), the curve picture (against the evaluator, and its size), completion
contexts."""

from __future__ import annotations

import re
import xml.etree.ElementTree as ET

from hypothesis import given
from hypothesis import strategies as st
from oracle import need_module

need_module("lsprotocol", "the language server's types")

from lsprotocol import types  # noqa: E402

from targetcurves.server.completion import complete  # noqa: E402
from targetcurves.server.picture import MAX_BYTES, draw  # noqa: E402
from targetcurves.server.positions import LineIndex  # noqa: E402

CODECS = {"utf-8": ("utf-8", 1), "utf-16": ("utf-16-le", 2), "utf-32": ("utf-32-le", 4)}
texts = st.text(alphabet=st.sampled_from(list("ab ü😀\t\r\n€𝄞=")), max_size=60)


@given(texts, st.data(), st.sampled_from(sorted(CODECS)))
def test_positions_agree_with_the_codecs(text: str, data: st.DataObject, encoding: str):
    index = LineIndex(text, encoding)
    offset = data.draw(st.integers(0, len(text)))
    position = index.position(offset)
    line_start = index.line_starts[position.line]
    codec, width = CODECS[encoding]
    assert position.character == len(text[line_start:offset].encode(codec)) // width
    assert index.offset(position) == offset
    # lines end at LF, CRLF or CR, as the library (and LSP) count them
    assert position.line == len(re.findall(r"\r\n|\r|\n", text[:offset]))


def test_a_position_inside_a_surrogate_pair_or_past_the_line_end():
    index = LineIndex("😀x\nab", "utf-16")
    assert index.offset(types.Position(line=0, character=1)) == 1  # inside 😀: after it
    assert index.offset(types.Position(line=0, character=99)) == 2  # the end of the line
    assert index.offset(types.Position(line=9, character=0)) == len(index.text)


curves = st.integers(1, 300).flatmap(
    lambda n: st.tuples(
        st.just(n),
        st.integers(1, 3),
        st.sampled_from(["linear", "step", "bezier"]),
        st.sampled_from(["constant", "cycle", "oscillate", "gradient", "cycle_relative"]),
        st.lists(st.floats(-1e6, 1e6), min_size=n * 3, max_size=n * 3),
    )
)


@given(curves)
def test_the_picture_is_the_evaluator_and_small(spec):
    from targetcurves import Curve

    n, dims, method, post, numbers = spec
    xs = [float(i) + 0.5 * (i % 2) for i in range(n)]
    ys = [numbers[i * dims : (i + 1) * dims] for i in range(n)] if dims > 1 else numbers[:n]
    tangents = {}
    if method == "bezier":
        tangents = {
            "in_tangent": [[x - 0.1, *([0.0] * (2 * dims - 1))] for x in xs],
            "out_tangent": [[x + 0.1, *([0.0] * (2 * dims - 1))] for x in xs],
        }
    curve = Curve(xs, ys, interpolation=method, post=post, **tangents)
    picture = draw(curve)
    assert len(picture.svg.encode()) <= MAX_BYTES
    assert ET.fromstring(picture.svg).tag.endswith("svg")
    values = curve(picture.xs)
    for got, row in zip(picture.ys, values.reshape(len(picture.xs), -1).tolist(), strict=True):
        assert got == row


def _complete(text: str) -> list[str]:
    offset = text.index("|")
    return [item.label for item in complete(LineIndex(text.replace("|", "")), offset)]


def test_completion_contexts():
    assert _complete('c = { input = { 0 }, output = { 1 }, post_behaviour = "|" }') == [
        "constant",
        "gradient",
        "cycle",
        "oscillate",
        "cycle_relative",
    ]
    assert _complete('c = { interpolation = { "linear", "b|" } }') == ["step", "linear", "bezier"]
    assert _complete('c = { name = "|" }') == []
    keys = _complete('c = {\n input = { 0 },\n pre_behavior = "cycle",\n in|\n}')
    assert "in_tangent" in keys and "output" in keys
    assert "input" not in keys and "pre_behaviour" not in keys
    assert _complete("c = {\n name = 1,\n |\n}") == []  # not a curve
    assert _complete('-- { input = "|"\nx = 1') == []  # in a comment
