"""The language server's pure parts, with properties: positions in each encoding (against
Python's own codecs), the curve picture (against the evaluator, and its size), completion
contexts."""

from __future__ import annotations

import re
import xml.etree.ElementTree as ET

from hypothesis import given, settings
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
    if text[offset - 1 : offset + 1] == "\r\n":
        offset -= 1  # between the two characters of one line break: no position of its own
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


# ---- the server's lint against the CLI's, on generated curve files ----------------------------

NAMES = ["constant", "cycle", "cycel", "gradient", "linear", "bezier", "lineer", "step", "oscillate"]
KEYS = [
    "input",
    "output",
    "in_tangent",
    "out_tangent",
    "interpolation",
    "pre_behaviour",
    "post_behavior",
    "post_behaviour",
    "inptu",
]


@st.composite
def curve_files(draw) -> str:
    numbers = st.lists(st.sampled_from(["0", "1", "0.5", "2", "-1", "1e3", "0x10"]), max_size=4)
    values = st.one_of(
        numbers.map(lambda xs: "{ " + ", ".join(xs) + " }"),
        st.sampled_from(NAMES).map(lambda n: f'"{n}"'),
        st.lists(numbers.map(lambda xs: "{ " + ", ".join(xs) + " }"), max_size=3).map(
            lambda r: "{ " + ", ".join(r) + " }"
        ),
    )
    lines = []
    for name in draw(st.lists(st.sampled_from(["a", "b", "ü", "c_1"]), min_size=1, max_size=3, unique=True)):
        keys = draw(st.lists(st.sampled_from(KEYS), max_size=6))
        parts = [f"{key} = {draw(values)}" for key in keys]
        separator = draw(st.sampled_from([", ", "\n\t", " ; "]))
        comment = draw(st.sampled_from(["", " -- ü😀", " -- noqa", " -- noqa: TC106", " -- noqa: TC999"]))
        prefix = draw(st.sampled_from(["", "-- 😀 ü\n", 'x = "😀"\n']))
        key = name if name.isascii() else f'["{name}"]'
        lines.append(f"{prefix}{key} = {{ {separator.join(parts)} }}{comment}")
    return "\n".join(lines) + "\n"


@settings(max_examples=40)
@given(curve_files())
def test_the_servers_findings_are_the_clis_and_fixes_are_proved(tmp_path_factory, text: str):
    from targetcurves.lint import LintOptions, lint_stdin
    from targetcurves.server import actions
    from targetcurves.server.diagnostics import RulePages, to_lsp
    from targetcurves.server.documents import LintSettings, lint_document

    folder = tmp_path_factory.mktemp("lsp")
    (folder / "targetcurves.toml").write_text("", encoding="utf-8")
    path = str(folder / "gen.graphics")
    cli = lint_stdin(text.encode("utf-8"), path, LintOptions(cache=False)).findings
    state = lint_document(text, path, 1, LintSettings())
    assert [(f.code, f.message, f.start, f.end) for f in state.findings] == [
        (f.code, f.message, f.start, f.end) for f in cli
    ]
    index = LineIndex(text, "utf-16")
    for diagnostic, finding in zip(to_lsp(state, path, "file:///gen", index, RulePages()), state.findings, strict=True):
        if finding.start >= 0:
            assert index.offset(diagnostic.range.start) == finding.start
            assert index.offset(diagnostic.range.end) == finding.end
    for finding in state.findings:
        for make in (actions.fix_change, actions.noqa_change):
            try:
                change = make(state, path, finding)
            except actions.Refused:
                continue
            after = lint_stdin(change.text.encode("utf-8"), path, LintOptions(cache=False)).findings
            same = [f for f in after if f.code == finding.code]
            assert len(same) < sum(1 for f in state.findings if f.code == finding.code), (make.__name__, change.text)


def test_rule_pages_without_a_checkout(tmp_path, monkeypatch):
    import tempfile

    from targetcurves.server import diagnostics

    monkeypatch.setattr(tempfile, "gettempdir", lambda: str(tmp_path))
    pages = diagnostics.RulePages()
    pages._folder = diagnostics._written_pages()  # as an installed wheel, which has no docs/
    assert pages.href("TC106", "input-order").endswith("/TC106.md")
    assert (pages.folder() / "TC106.md").read_text(encoding="utf-8").startswith("<!--")
    assert pages.href("TC901", "unused-noqa").endswith("/TC901.md")  # every code has its page (the catalogue)
    assert pages.href("TC999", "no-such-code").endswith("/README.md")  # an unknown one: the index
    assert diagnostics.RulePages("https://example.org/{name}").href("TC106", "input-order") == (
        "https://example.org/input-order"
    )


def test_the_picture_of_extreme_curves_has_only_numbers():
    from targetcurves import Curve

    cases = [
        ([0, 1], [0, 1e308]),
        ([0, 1], [-1e308, 1e308]),
        ([0, 1], [5e-324, 0]),
        ([0, 1e-300], [1e-300, 2e-300]),
        ([-1.7e308, 1.7e308], [0, 1]),
        ([3], [7]),
    ]
    drawn = 0
    for xs, ys in cases:
        try:
            curve = Curve(xs, ys, post="cycle")
        except ValueError:  # spans beyond the largest float are refused (docs/curves.md): no picture
            continue
        svg = draw(curve).svg
        assert "nan" not in svg and "inf" not in svg, (xs, ys)
        ET.fromstring(svg)
        drawn += 1
    assert drawn >= 4


def test_a_finished_lint_of_an_older_text_does_not_spin_the_loop(tmp_path):
    """`linted` while the document's running lint (of an older text) is done but its
    done-callback has not run yet: awaiting a done future does not yield to the loop, so the
    server must yield itself, or it spins at 100% and answers nothing (found in the suite)."""
    import asyncio

    from targetcurves.server.base import TargetcurvesServer
    from targetcurves.server.documents import OpenDocument

    server = TargetcurvesServer()
    path = tmp_path / "a.curve"
    doc = OpenDocument(path.as_uri(), "input = { 0, 1 }\noutput = { 0, 1 }\n", 2)

    async def scenario():
        loop = asyncio.get_running_loop()
        old = loop.create_future()
        doc.running = (1, "an older text", old)
        old.add_done_callback(lambda done: loop.call_soon(lambda: None))  # a callback that never clears it
        old.set_result(None)  # done; `finished` (which would clear doc.running) never ran
        return await asyncio.wait_for(server.linted(doc), timeout=60)

    state = asyncio.run(scenario())
    assert state.version == 2 and state.findings == []
