"""The editor knows what the curves mean (issue 22, docs/schema.md#in-the-editor): a real LSP
client (pytest-lsp) against `targetcurves server`: the hover on a curve shows its declaration,
completion offers the declared curve names, diagnostics include TC118 and TC119 exactly as
`targetcurves lint` reports them."""

from __future__ import annotations

from pathlib import Path

from lsprotocol import types  # noqa: E402
from pytest_lsp import LanguageClient  # noqa: E402
from test_server import _diagnostics, _lint_cli, _open, _start, client, lsp_test  # noqa: F401 - the fixture

CONFIG = """\
[curves."lights.*.intensity"]
dimension = 1
output-range = [0, 0.5]
usd = { attribute = "inputs:intensity", prim-type = "SphereLight" }
description = "A light's brightness."

[curves."lights.*.colour"]
input = "untimed"
dimension = 3
"""

TEXT = """\
lights =
{
\tbeacon =
\t{
\t\tintensity =
\t\t{
\t\t\tinput = { 0, 1 }
\t\t\toutput = { 0, 1 }
\t\t}
\t\t
\t}
}
"""


def _root(tmp_path: Path) -> Path:
    (tmp_path / "targetcurves.toml").write_text(CONFIG, encoding="utf-8")
    return tmp_path


@lsp_test
async def test_hover_completion_and_diagnostics_know_the_declarations(client: LanguageClient, tmp_path: Path):  # noqa: F811 - the fixture
    root = _root(tmp_path)
    await _start(client, root)
    path = root / "lights.graphics"
    uri = _open(client, path, TEXT)
    diagnostics = await _diagnostics(client, uri)
    # what lint says of the same text, the server says
    expected = [(f["code"], f["location"]["row"] - 1, f["message"]) for f in _lint_cli(path, TEXT, root)]
    assert [(d.code, d.range.start.line, d.message) for d in diagnostics] == expected
    assert ("TC119", 7, "output 2 (1) is above the declared range [0, 0.5]") in expected

    hover = await client.text_document_hover_async(
        types.HoverParams(
            text_document=types.TextDocumentIdentifier(uri=uri), position=types.Position(line=4, character=4)
        )
    )
    value = hover.contents.value
    assert "`lights.beacon.intensity`" in value and "A light's brightness." in value
    assert "- drives: `inputs:intensity` of a `SphereLight` in USD" in value
    assert "- input: time (seconds)" in value and "- declared range: 0 … 0.5" in value
    assert '- declared by `curves."lights.*.intensity"` (targetcurves.toml:1)' in value
    assert "points: 2" in value  # the facts as before

    names = await client.text_document_completion_async(
        types.CompletionParams(
            text_document=types.TextDocumentIdentifier(uri=uri), position=types.Position(line=9, character=2)
        )
    )
    offered = {item.label: item for item in names.items}
    # `intensity` is written already: the declared names left are offered, with what they are
    assert list(offered) == ["colour"]
    assert offered["colour"].kind == types.CompletionItemKind.Property
    assert offered["colour"].documentation == 'declared by `curves."lights.*.colour"`'


@lsp_test
async def test_a_curve_without_declaration_hovers_as_before(client: LanguageClient, tmp_path: Path):  # noqa: F811 - the fixture
    root = _root(tmp_path)
    await _start(client, root)
    text = "ramp =\n{\n\tinput = { 0, 1 }\n\toutput = { 0, 1 }\n}\n"
    uri = _open(client, root / "ramp.curves", text)
    assert await _diagnostics(client, uri) == []
    hover = await client.text_document_hover_async(
        types.HoverParams(
            text_document=types.TextDocumentIdentifier(uri=uri), position=types.Position(line=0, character=1)
        )
    )
    assert "declared" not in hover.contents.value and "points: 2" in hover.contents.value
