"""End to end: a real LSP client (pytest-lsp) against `python -m targetcurves server` over stdio.

The oracle of every diagnostic is `targetcurves lint --stdin-filename PATH - --output-format json`
run on the same text; of formatting, `targetcurves format`; of every code action, linting the
text it gives again.
"""

from __future__ import annotations

import asyncio
import base64
import json
import os
import subprocess
import sys
import xml.etree.ElementTree as ET
from pathlib import Path

import pytest

from oracle import need_module

need_module("pygls", "the language server")
need_module("pytest_lsp", "an LSP client for the tests")
need_module("pytest_asyncio", "pytest-lsp runs on it")

import pytest_lsp  # noqa: E402
from lsprotocol import types  # noqa: E402
from pytest_lsp import ClientServerConfig, LanguageClient  # noqa: E402

ROOT = Path(__file__).resolve().parent.parent
ENV = {**os.environ, "PYTHONPATH": os.pathsep.join([str(ROOT), os.environ.get("PYTHONPATH", "")])}
SERVER = [sys.executable, "-m", "targetcurves", "server"]

#: the tests that talk to the server run in an event loop of their own
lsp_test = pytest.mark.asyncio(loop_scope="function")

CURVE = """\
lights =
{
\tbeacon =
\t{
\t\tintensity =
\t\t{
\t\t\tpost_behavior = "cycle"
\t\t\tinput = { 0, 1, 0.5 }
\t\t\toutput = { 0, 1, 0 }
\t\t\tinterpolation = "lineer"
\t\t}
\t}
}
"""

GOOD = """\
ramp =
{
\tinput = { 0, 1, 2 }
\toutput = { 0, 10, 5 }
\tinterpolation = "linear"
\tpost_behaviour = "cycle"
}
"""


def _capabilities(
    encodings: list[str] | None = None, pull: bool = False, resolve: bool = True
) -> types.ClientCapabilities:
    text = types.TextDocumentClientCapabilities(
        code_action=types.CodeActionClientCapabilities(
            code_action_literal_support=types.ClientCodeActionLiteralOptions(
                code_action_kind=types.ClientCodeActionKindOptions(value_set=["quickfix", "source.fixAll"])
            ),
            resolve_support=types.ClientCodeActionResolveOptions(properties=["edit"]) if resolve else None,
            data_support=True,
        ),
        hover=types.HoverClientCapabilities(content_format=[types.MarkupKind.Markdown]),
        document_symbol=types.DocumentSymbolClientCapabilities(hierarchical_document_symbol_support=True),
        publish_diagnostics=types.PublishDiagnosticsClientCapabilities(related_information=True, version_support=True),
        diagnostic=types.DiagnosticClientCapabilities() if pull else None,
    )
    general = types.GeneralClientCapabilities(position_encodings=encodings) if encodings else None
    return types.ClientCapabilities(text_document=text, general=general)


async def _start(client: LanguageClient, root: Path, **kwargs) -> types.InitializeResult:
    return await client.initialize_session(
        types.InitializeParams(
            capabilities=_capabilities(**kwargs),
            root_uri=root.as_uri(),
            workspace_folders=[types.WorkspaceFolder(uri=root.as_uri(), name="root")],
        )
    )


@pytest_lsp.fixture(config=ClientServerConfig(server_command=SERVER, server_env=ENV))
async def client(lsp_client: LanguageClient, tmp_path_factory):
    yield lsp_client
    await lsp_client.shutdown_session()


@pytest.fixture
def root(tmp_path: Path) -> Path:
    (tmp_path / "targetcurves.toml").write_text("", encoding="utf-8")  # the project's root: no config above
    return tmp_path


def _open(client: LanguageClient, path: Path, text: str, version: int = 1) -> str:
    uri = path.as_uri()
    client.diagnostics.pop(uri, None)
    client.text_document_did_open(
        types.DidOpenTextDocumentParams(
            text_document=types.TextDocumentItem(uri=uri, language_id="targetware", version=version, text=text)
        )
    )
    return uri


async def _diagnostics(client: LanguageClient, uri: str, timeout: float = 60) -> list[types.Diagnostic]:
    for _ in range(int(timeout / 0.02)):
        if uri in client.diagnostics:
            return list(client.diagnostics[uri])
        await asyncio.sleep(0.02)
    raise AssertionError(f"no diagnostics for {uri} within {timeout} s")


def _lint_cli(path: Path, text: str, cwd: Path) -> list[dict]:
    done = subprocess.run(
        [
            sys.executable,
            "-m",
            "targetcurves",
            "lint",
            "--stdin-filename",
            str(path),
            "-",
            "--output-format",
            "json",
            "--no-cache",
        ],
        input=text.encode("utf-8"),
        capture_output=True,
        cwd=cwd,
        env=ENV,
        check=False,
    )
    assert done.returncode in (0, 1), done.stderr.decode()
    return json.loads(done.stdout)


def _utf32(line: str, units: int, encoding: str) -> int:
    """A column in code units of `encoding` as a column in characters."""
    count = 0
    for index, char in enumerate(line):
        if count >= units:
            return index
        count += (
            1
            if encoding == "utf-32"
            else len(char.encode("utf-16-le")) // 2
            if encoding == "utf-16"
            else len(char.encode("utf-8"))
        )
    return len(line)


def _text_at(text: str, rng: types.Range, encoding: str = "utf-16") -> str:
    lines = text.splitlines(keepends=True)
    start = sum(len(x) for x in lines[: rng.start.line]) + _utf32(lines[rng.start.line], rng.start.character, encoding)
    end = sum(len(x) for x in lines[: rng.end.line]) + _utf32(lines[rng.end.line], rng.end.character, encoding)
    return text[start:end]


def _apply(text: str, edits: list[types.TextEdit], encoding: str = "utf-16") -> str:
    lines = text.splitlines(keepends=True) or [""]

    def offset(p: types.Position) -> int:
        if p.line >= len(lines):
            return len(text)
        return sum(len(x) for x in lines[: p.line]) + _utf32(lines[p.line], p.character, encoding)

    for edit in sorted(edits, key=lambda e: (e.range.start.line, e.range.start.character), reverse=True):
        text = text[: offset(edit.range.start)] + edit.new_text + text[offset(edit.range.end) :]
    return text


def _action_edits(action: types.CodeAction) -> list[types.TextEdit]:
    assert action.edit is not None and action.edit.document_changes, action
    change = action.edit.document_changes[0]
    assert isinstance(change, types.TextDocumentEdit)
    return list(change.edits)  # type: ignore[arg-type]


# ---- diagnostics --------------------------------------------------------------------------------


@lsp_test
async def test_diagnostics_are_the_findings_of_lint(client: LanguageClient, root: Path):
    result = await _start(client, root)
    assert result.capabilities.position_encoding == types.PositionEncodingKind.Utf16
    path = root / "lights.graphics"
    uri = _open(client, path, CURVE)
    got = await _diagnostics(client, uri)
    expected = _lint_cli(path, CURVE, root)
    assert len(expected) >= 3
    assert [
        (
            d.code,
            d.message,
            d.range.start.line + 1,
            d.range.start.character + 1,
            d.range.end.line + 1,
            d.range.end.character + 1,
        )
        for d in got
    ] == [
        (
            e["code"],
            e["message"],
            e["location"]["row"],
            e["location"]["column"],
            e["end_location"]["row"],
            e["end_location"]["column"],
        )
        for e in expected
    ]
    by_code = {d.code: d for d in got}
    order = by_code["TC106"]
    assert order.source == "targetcurves"
    assert order.severity == types.DiagnosticSeverity.Error
    assert order.code_description is not None and order.code_description.href.endswith("TC106.md")
    notes = [r.message for r in order.related_information or []]
    assert "in the curve `lights.beacon.intensity`" in notes
    curve_note = next(r for r in order.related_information if r.message.startswith("in the curve"))
    assert _text_at(CURVE, curve_note.location.range) == "intensity"
    assert list(by_code["TC111"].tags) == [types.DiagnosticTag.Deprecated]


@lsp_test
async def test_unsaved_change_is_linted_not_the_file_on_disk(client: LanguageClient, root: Path):
    await _start(client, root)
    path = root / "ramp.curves"
    path.write_text(GOOD, encoding="utf-8")
    uri = _open(client, path, GOOD)
    assert await _diagnostics(client, uri) == []
    client.diagnostics.pop(uri)
    broken = GOOD.replace("{ 0, 1, 2 }", "{ 0, 2, 1 }")
    client.text_document_did_change(
        types.DidChangeTextDocumentParams(
            text_document=types.VersionedTextDocumentIdentifier(uri=uri, version=2),
            content_changes=[types.TextDocumentContentChangeWholeDocument(text=broken)],
        )
    )
    got = await _diagnostics(client, uri)
    assert [d.code for d in got] == ["TC106"]
    assert _text_at(broken, got[0].range) == "1"
    assert path.read_text(encoding="utf-8") == GOOD


@pytest.mark.parametrize("encoding", ["utf-16", "utf-8", "utf-32"])
@lsp_test
async def test_positions_in_the_negotiated_encoding(client: LanguageClient, root: Path, encoding: str):
    result = await _start(client, root, encodings=[encoding])
    assert result.capabilities.position_encoding == encoding
    text = 'c = { name = "ü😀ü", input = { 0, 1 }, output = { 0, 1 }, interpolation = "bezier" }\n'
    uri = _open(client, root / "wide.curve", text)
    got = await _diagnostics(client, uri)
    tc103 = [d for d in got if d.code == "TC103"]
    assert tc103
    text_bad = 'c = { name = "ü😀ü", input = { 0, 1 }, output = { 0, 1 }, post_behaviour = "cycel" }\n'
    uri = _open(client, root / "wide2.curve", text_bad)
    got = await _diagnostics(client, uri)
    (bad,) = [d for d in got if d.code == "TC107"]
    assert _text_at(text_bad, bad.range, encoding) == '"cycel"'


@lsp_test
async def test_broken_file_gives_diagnostics_and_the_server_lives(client: LanguageClient, root: Path):
    await _start(client, root)
    text = "a = { 1, 2\nb = = 3\n"
    uri = _open(client, root / "broken.graphics", text)
    got = await _diagnostics(client, uri)
    assert got and all(d.code == "TC001" for d in got)
    symbols = await client.text_document_document_symbol_async(
        types.DocumentSymbolParams(text_document=types.TextDocumentIdentifier(uri=uri))
    )
    assert symbols == []
    formatted = await client.text_document_formatting_async(
        types.DocumentFormattingParams(
            text_document=types.TextDocumentIdentifier(uri=uri),
            options=types.FormattingOptions(tab_size=4, insert_spaces=False),
        )
    )
    assert formatted is None
    assert any("does not parse" in m.message for m in client.messages)
    uri2 = _open(client, root / "fine.graphics", GOOD)
    assert await _diagnostics(client, uri2) == []


@lsp_test
async def test_config_in_a_parent_folder_is_honoured(client: LanguageClient, tmp_path: Path):
    (tmp_path / "pyproject.toml").write_text(
        '[tool.targetcurves]\nignore = ["TC111"]\n[tool.targetcurves.severity]\nTC106 = "warning"\n', encoding="utf-8"
    )
    deep = tmp_path / "assets" / "lights"
    deep.mkdir(parents=True)
    await _start(client, tmp_path)
    path = deep / "lights.graphics"
    uri = _open(client, path, CURVE)
    got = await _diagnostics(client, uri)
    codes = {d.code: d for d in got}
    assert "TC111" not in codes
    assert codes["TC106"].severity == types.DiagnosticSeverity.Warning
    assert [d.code for d in got] == [e["code"] for e in _lint_cli(path, CURVE, tmp_path)]


@lsp_test
async def test_noqa_and_included_files(client: LanguageClient, root: Path):
    await _start(client, root)
    (root / "shared.graphics").write_text("bad = { input = { 1, 0 }, output = { 0, 1 } }\n", encoding="utf-8")
    text = (
        'include "shared.graphics"\n'
        'c = { input = { 0, 1 }, output = { 0, 1 }, post_behavior = "cycle" } -- noqa: TC111\n'
    )
    uri = _open(client, root / "top.graphics", text)
    got = await _diagnostics(client, uri)
    assert [d.code for d in got] == ["TC106"]
    (included,) = got
    assert included.range.start.line == 0 and included.message.startswith("in the included file shared.graphics:1:")
    assert any(r.location.uri == (root / "shared.graphics").as_uri() for r in included.related_information or [])
    # the included file changes on disk: the document that includes it is checked again
    client.diagnostics.pop(uri)
    (root / "shared.graphics").write_text("bad = { input = { 0, 1 }, output = { 0, 1 } }\n", encoding="utf-8")
    client.workspace_did_change_watched_files(
        types.DidChangeWatchedFilesParams(
            changes=[types.FileEvent(uri=(root / "shared.graphics").as_uri(), type=types.FileChangeType.Changed)]
        )
    )
    assert await _diagnostics(client, uri) == []


@lsp_test
async def test_pull_diagnostics_and_workspace(client: LanguageClient, root: Path):
    await _start(client, root, pull=True)
    (root / "closed.graphics").write_text(CURVE, encoding="utf-8")
    path = root / "open.curves"
    uri = _open(client, path, CURVE)
    report = await client.text_document_diagnostic_async(
        types.DocumentDiagnosticParams(text_document=types.TextDocumentIdentifier(uri=uri))
    )
    assert [d.code for d in report.items] == [e["code"] for e in _lint_cli(path, CURVE, root)]
    again = await client.text_document_diagnostic_async(
        types.DocumentDiagnosticParams(
            text_document=types.TextDocumentIdentifier(uri=uri), previous_result_id=report.result_id
        )
    )
    assert again.kind == "unchanged"
    assert uri not in client.diagnostics  # pulled, not pushed
    workspace = await client.workspace_diagnostic_async(types.WorkspaceDiagnosticParams(previous_result_ids=[]))
    uris = {item.uri: item for item in workspace.items}
    closed = uris[(root / "closed.graphics").as_uri()]
    assert sorted(d.code for d in closed.items) == sorted(
        e["code"] for e in _lint_cli(root / "closed.graphics", CURVE, root)
    )
    assert uri not in uris
    # a file the open document depends on changes: the client is asked to pull again
    (root / "targetcurves.toml").write_text('ignore = ["TC111"]\n', encoding="utf-8")
    client.workspace_did_change_watched_files(
        types.DidChangeWatchedFilesParams(
            changes=[types.FileEvent(uri=(root / "targetcurves.toml").as_uri(), type=types.FileChangeType.Changed)]
        )
    )
    for _ in range(500):
        if client.diagnostic_refresh_count:
            break
        await asyncio.sleep(0.02)
    assert client.diagnostic_refresh_count == 1
    report = await client.text_document_diagnostic_async(
        types.DocumentDiagnosticParams(
            text_document=types.TextDocumentIdentifier(uri=uri), previous_result_id=report.result_id
        )
    )
    assert "TC111" not in {d.code for d in report.items}


# ---- code actions ---------------------------------------------------------------------------------


async def _actions(client: LanguageClient, uri: str, diagnostics: list[types.Diagnostic], only=None):
    whole = types.Range(start=types.Position(line=0, character=0), end=types.Position(line=10**6, character=0))
    return await client.text_document_code_action_async(
        types.CodeActionParams(
            text_document=types.TextDocumentIdentifier(uri=uri),
            range=whole,
            context=types.CodeActionContext(diagnostics=diagnostics, only=only),
        )
    )


@lsp_test
async def test_each_quick_fix_applied_and_linted_again(client: LanguageClient, root: Path):
    await _start(client, root)
    path = root / "lights.graphics"
    uri = _open(client, path, CURVE)
    diagnostics = await _diagnostics(client, uri)
    offered = await _actions(client, uri, diagnostics)
    fixes = [a for a in offered if a.kind == "quickfix" and not a.title.startswith(("Silence", "Fix all"))]
    fixable = [d for d in diagnostics if d.data["fixable"]]
    assert sorted(a.diagnostics[0].code for a in fixes) == sorted(d.code for d in fixable)
    assert {"TC108", "TC111"} <= {d.code for d in fixable}
    for action in fixes:
        resolved = await client.code_action_resolve_async(action)
        fixed = _apply(CURVE, _action_edits(resolved))
        code = action.diagnostics[0].code
        before = [e for e in _lint_cli(path, CURVE, root) if e["code"] == code]
        after = [e for e in _lint_cli(path, fixed, root) if e["code"] == code]
        assert len(after) == len(before) - 1, (action.title, fixed)
        assert resolved.is_preferred == ("unsafe" not in resolved.title)


@lsp_test
async def test_fix_all_equals_lint_fix(client: LanguageClient, root: Path):
    await _start(client, root)
    path = root / "lights.graphics"
    uri = _open(client, path, CURVE)
    diagnostics = await _diagnostics(client, uri)
    offered = await _actions(client, uri, diagnostics, only=["source.fixAll"])
    (fix_all,) = offered
    assert fix_all.kind == "source.fixAll.targetcurves"
    resolved = await client.code_action_resolve_async(fix_all)
    fixed = _apply(CURVE, _action_edits(resolved))
    done = subprocess.run(
        [sys.executable, "-m", "targetcurves", "lint", "--fix", "--stdin-filename", str(path), "-"],
        input=CURVE.encode(),
        capture_output=True,
        cwd=root,
        env=ENV,
        check=False,
    )
    assert fixed == done.stdout.decode()
    assert fixed != CURVE


@lsp_test
async def test_noqa_insertion_silences_the_finding(client: LanguageClient, root: Path):
    await _start(client, root, resolve=False)  # a client that wants the edits at once
    path = root / "lights.graphics"
    uri = _open(client, path, CURVE)
    diagnostics = await _diagnostics(client, uri)
    offered = await _actions(client, uri, diagnostics)
    silences = [a for a in offered if a.title.startswith("Silence")]
    assert {a.diagnostics[0].code for a in silences} == {d.code for d in diagnostics}
    for action in silences:
        code = action.diagnostics[0].code
        silenced = _apply(CURVE, _action_edits(action))
        assert f"-- noqa: {code}" in silenced
        codes = [e["code"] for e in _lint_cli(path, silenced, root)]
        assert codes.count(code) == [d.code for d in diagnostics].count(code) - 1
        assert "TC901" not in codes


@lsp_test
async def test_stale_action_is_refused(client: LanguageClient, root: Path):
    await _start(client, root)
    uri = _open(client, root / "lights.graphics", CURVE)
    diagnostics = await _diagnostics(client, uri)
    action = next(a for a in await _actions(client, uri, diagnostics) if a.title.startswith("Silence"))
    client.text_document_did_change(
        types.DidChangeTextDocumentParams(
            text_document=types.VersionedTextDocumentIdentifier(uri=uri, version=2),
            content_changes=[types.TextDocumentContentChangeWholeDocument(text="-- new\n" + CURVE)],
        )
    )
    with pytest.raises(Exception, match="changed since"):
        await client.code_action_resolve_async(action)


# ---- formatting, hover, outline -----------------------------------------------------------------


@lsp_test
async def test_formatting_equals_the_cli(client: LanguageClient, root: Path):
    await _start(client, root)
    (root / "targetcurves.toml").write_text("[format]\nindent = 2\n", encoding="utf-8")
    text = "a={b=1,c={1,2,3}} -- note\nramp = { input = {0,1}, output = {0,1} }\n"
    path = root / "messy.graphics"
    path.write_text(text, encoding="utf-8")
    uri = _open(client, path, text)
    edits = await client.text_document_formatting_async(
        types.DocumentFormattingParams(
            text_document=types.TextDocumentIdentifier(uri=uri),
            options=types.FormattingOptions(tab_size=4, insert_spaces=True),
        )
    )
    subprocess.run([sys.executable, "-m", "targetcurves", "format", str(path)], cwd=root, env=ENV, check=True)
    assert _apply(text, edits) == path.read_text(encoding="utf-8") != text


@lsp_test
async def test_hover_on_a_curve_key_shows_facts_and_picture(client: LanguageClient, root: Path):
    await _start(client, root)
    text = '-- ü😀\nramp =\n{\n\tinput = { 0, 1, 2 }\n\toutput = { 0, 10, 5 }\n\tpost_behaviour = "cycle"\n}\n'
    uri = _open(client, root / "ramp.curves", text)
    await _diagnostics(client, uri)
    hover = await client.text_document_hover_async(
        types.HoverParams(
            text_document=types.TextDocumentIdentifier(uri=uri), position=types.Position(line=1, character=1)
        )
    )
    value = hover.contents.value
    assert "`ramp`" in value and "points: 3" in value and "dimension: 1" in value
    assert "input range: 0 … 2" in value and "output range: 0 … 10" in value
    assert "constant before, cycle after" in value
    uri_data = value.split("](data:image/svg+xml;base64,")[1].rstrip(")")
    assert len(uri_data) < 4096
    svg = ET.fromstring(base64.b64decode(uri_data))
    assert svg.tag.endswith("svg")
    (knots,) = [e for e in svg.iter() if e.get("class") == "knots"]
    assert knots.get("d").count("M") == 3  # a dot per knot
    from targetcurves import Curve
    from targetcurves.server.picture import draw

    picture = draw(Curve([0, 1, 2], [0, 10, 5], post="cycle"))
    assert [round(y[0], 9) for y in picture.ys] == [
        round(float(Curve([0, 1, 2], [0, 10, 5], post="cycle")(x)), 9) for x in picture.xs
    ]
    hints = await client.text_document_inlay_hint_async(
        types.InlayHintParams(
            text_document=types.TextDocumentIdentifier(uri=uri),
            range=types.Range(start=types.Position(line=0, character=0), end=types.Position(line=99, character=0)),
        )
    )
    assert [(h.position.line, h.position.character, h.label) for h in hints] == [(1, 4, "3 points · 0…2 → 0…10")]
    behaviour = await client.text_document_hover_async(
        types.HoverParams(
            text_document=types.TextDocumentIdentifier(uri=uri), position=types.Position(line=5, character=20)
        )
    )
    assert "repeats" in behaviour.contents.value


@lsp_test
async def test_hover_on_a_noqa_code(client: LanguageClient, root: Path):
    await _start(client, root)
    text = 'c = { input = { 0, 1 }, output = { 0, 1 }, post_behavior = "cycle" } -- noqa: TC111\n'
    uri = _open(client, root / "n.graphics", text)
    hover = await client.text_document_hover_async(
        types.HoverParams(
            text_document=types.TextDocumentIdentifier(uri=uri),
            position=types.Position(line=0, character=text.index("TC111") + 2),
        )
    )
    assert "behaviour-spelling" in hover.contents.value


@lsp_test
async def test_symbols_folding_definition_completion(client: LanguageClient, root: Path):
    await _start(client, root)
    (root / "common").mkdir()
    (root / "common" / "fx.graphics").write_text("fx = 1\n", encoding="utf-8")
    text = (
        'include "common/fx.graphics"\nlights =\n{\n\tbeacon =\n\t{\n\t\tinput = { 0, 1 }\n\t\toutput = { 0, 1 }\n'
        '\t\tpre_behaviour = "cy"\n\t\t\n\t}\n}\n'
    )
    uri = _open(client, root / "s.graphics", text)
    await _diagnostics(client, uri)
    symbols = await client.text_document_document_symbol_async(
        types.DocumentSymbolParams(text_document=types.TextDocumentIdentifier(uri=uri))
    )
    assert [s.name for s in symbols] == ["include common/fx.graphics", "lights"]
    beacon = symbols[1].children[0]
    assert beacon.name == "beacon" and beacon.kind == types.SymbolKind.Function and beacon.detail == "curve, 2 points"
    folds = await client.text_document_folding_range_async(
        types.FoldingRangeParams(text_document=types.TextDocumentIdentifier(uri=uri))
    )
    assert {(f.start_line, f.end_line) for f in folds} >= {(2, 9), (4, 8)}
    target = await client.text_document_definition_async(
        types.DefinitionParams(
            text_document=types.TextDocumentIdentifier(uri=uri), position=types.Position(line=0, character=12)
        )
    )
    links = target if isinstance(target, list) else [target]
    assert links[0].uri == (root / "common" / "fx.graphics").as_uri()
    names = await client.text_document_completion_async(
        types.CompletionParams(
            text_document=types.TextDocumentIdentifier(uri=uri), position=types.Position(line=7, character=20)
        )
    )
    assert [i.label for i in names.items] == ["constant", "gradient", "cycle", "oscillate", "cycle_relative"]
    keys = await client.text_document_completion_async(
        types.CompletionParams(
            text_document=types.TextDocumentIdentifier(uri=uri), position=types.Position(line=8, character=2)
        )
    )
    labels = [i.label for i in keys.items]
    assert "interpolation" in labels and "post_behaviour" in labels and "input" not in labels


# ---- robustness ----------------------------------------------------------------------------------


@lsp_test
async def test_start_up_imports_no_usd_and_no_matplotlib(client: LanguageClient, root: Path):
    await _start(client, root)
    status = await client.protocol.send_request_async("targetcurves/status", None)
    modules = set(status["modules"] if isinstance(status, dict) else status.modules)
    assert "pygls" in modules
    assert not modules & {"pxr", "matplotlib", "numpy"}  # numpy comes with the first picture
    assert any("language server ready" in m.message for m in client.log_messages)


@lsp_test
async def test_a_ten_megabyte_file_answers(client: LanguageClient, root: Path):
    await _start(client, root)
    row = 'c{0} = {{ input = {{ 0, 1, 2, 3 }}, output = {{ 0, 1, 4, 9 }}, interpolation = "linear" }}\n'
    text = "".join(row.format(i) for i in range(10 * 1024 * 1024 // len(row.format(0)) + 1))
    text += "last = { input = { 1, 0 }, output = { 0, 1 } }\n"
    assert len(text) > 10 * 1024 * 1024
    uri = _open(client, root / "huge.graphics", text)
    got = await _diagnostics(client, uri, timeout=240)
    assert [d.code for d in got] == ["TC106"]
    assert got[0].range.start.line == text.count("\n") - 1
    hover = await client.text_document_hover_async(
        types.HoverParams(
            text_document=types.TextDocumentIdentifier(uri=uri), position=types.Position(line=0, character=1)
        )
    )
    assert "points: 4" in hover.contents.value


@lsp_test
async def test_range_formatting_touches_only_the_range(client: LanguageClient, root: Path):
    await _start(client, root)
    text = "a={b=1}\nc={d=2}\n"
    uri = _open(client, root / "two.graphics", text)
    edits = await client.text_document_range_formatting_async(
        types.DocumentRangeFormattingParams(
            text_document=types.TextDocumentIdentifier(uri=uri),
            range=types.Range(start=types.Position(line=0, character=0), end=types.Position(line=0, character=3)),
            options=types.FormattingOptions(tab_size=4, insert_spaces=False),
        )
    )
    result = _apply(text, edits)
    whole = subprocess.run(
        [sys.executable, "-m", "targetcurves", "format", "-"],
        input=text.encode(),
        capture_output=True,
        cwd=root,
        env=ENV,
        check=False,
    ).stdout.decode()
    assert result.endswith("c={d=2}\n") and result != text
    assert result.replace("c={d=2}\n", "") in whole


# ---- the process: start-up, transport, exit ------------------------------------------------------


def _message(payload: dict) -> bytes:
    body = json.dumps(payload).encode("utf-8")
    return b"Content-Length: %d\r\n\r\n" % len(body) + body


def _read_message(stream) -> dict:
    length = 0
    while True:
        line = stream.readline()
        assert line, "the server closed the connection"
        if line in (b"\r\n", b"\n"):
            break
        name, _, value = line.decode("ascii").partition(":")
        if name.lower() == "content-length":
            length = int(value)
    return json.loads(stream.read(length))


def _session(write, stream) -> dict:
    """initialize, initialized, shutdown, exit; the initialize result."""
    write(
        _message(
            {
                "jsonrpc": "2.0",
                "id": 1,
                "method": "initialize",
                "params": {"processId": None, "rootUri": None, "capabilities": {}},
            }
        )
    )
    result = None
    while result is None:
        message = _read_message(stream)
        if message.get("id") == 1:
            result = message["result"]
    write(_message({"jsonrpc": "2.0", "method": "initialized", "params": {}}))
    write(_message({"jsonrpc": "2.0", "id": 2, "method": "shutdown", "params": None}))
    while _read_message(stream).get("id") != 2:
        pass
    write(_message({"jsonrpc": "2.0", "method": "exit", "params": None}))
    return result


def test_shutdown_and_exit_end_the_process_cleanly(tmp_path: Path):
    assert_a_clean_session(SERVER, tmp_path, ENV)


def assert_a_clean_session(command: list[str], cwd: Path, env: dict[str, str]) -> None:
    """initialize, initialized, shutdown, exit over stdio: the server answers and exits 0."""
    process = subprocess.Popen(
        command, stdin=subprocess.PIPE, stdout=subprocess.PIPE, stderr=subprocess.PIPE, cwd=cwd, env=env
    )
    assert process.stdin is not None and process.stdout is not None

    def write(data: bytes) -> None:
        process.stdin.write(data)
        process.stdin.flush()

    try:
        result = _session(write, process.stdout)
        assert result["serverInfo"]["name"] == "targetcurves"
        assert process.wait(timeout=30) == 0
    finally:
        if process.poll() is None:
            process.kill()
        process.communicate(timeout=30)


def test_tcp_transport(tmp_path: Path):
    import socket

    with socket.socket() as probe:
        probe.bind(("127.0.0.1", 0))
        port = probe.getsockname()[1]
    process = subprocess.Popen(
        [*SERVER, "--tcp", f"127.0.0.1:{port}"],
        stdout=subprocess.DEVNULL,
        stderr=subprocess.DEVNULL,
        cwd=tmp_path,
        env=ENV,
    )
    try:
        for _ in range(300):
            try:
                connection = socket.create_connection(("127.0.0.1", port), timeout=30)
                break
            except OSError:
                assert process.poll() is None, "the server ended"
                import time

                time.sleep(0.05)
        else:
            raise AssertionError("the server did not listen")
        with connection, connection.makefile("rb") as stream:
            result = _session(connection.sendall, stream)
        assert "hoverProvider" in result["capabilities"]
    finally:
        process.kill()
        process.wait(timeout=30)


def test_without_pygls_the_command_says_what_to_install():
    script = "import sys\nsys.modules['pygls'] = None\nfrom targetcurves.cli import main\nsys.exit(main(['server']))\n"
    done = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True, env=ENV, check=False)
    assert done.returncode == 2
    assert "pip install 'targetcurves[lsp]'" in done.stderr
    ready = subprocess.run([*SERVER, "--check"], capture_output=True, text=True, env=ENV, check=False)
    assert ready.returncode == 0 and ready.stdout.startswith("targetcurves server: ready (pygls 2.")


def test_lint_and_format_never_import_pygls():
    script = (
        "import sys, json\nfrom targetcurves.cli import main\n"
        "for argv in (['lint', '--no-cache', 'examples/'], ['format', '--check', 'examples/']):\n"
        "    try:\n        main(argv)\n    except SystemExit:\n        pass\n"
        "print('\\n@@' + json.dumps(sorted({m.split('.')[0] for m in sys.modules})))\n"
    )
    done = subprocess.run(
        [sys.executable, "-c", script], capture_output=True, text=True, cwd=ROOT, env=ENV, check=False
    )
    modules = set(json.loads(done.stdout.rsplit("@@", 1)[1]))
    assert not modules & {"pygls", "lsprotocol"}


@lsp_test
async def test_watched_files_registered_when_the_client_can(client: LanguageClient, root: Path):
    registered: list[types.RegistrationParams] = []

    @client.feature(types.CLIENT_REGISTER_CAPABILITY)
    def register(params: types.RegistrationParams) -> None:
        registered.append(params)

    capabilities = _capabilities()
    capabilities.workspace = types.WorkspaceClientCapabilities(
        did_change_watched_files=types.DidChangeWatchedFilesClientCapabilities(dynamic_registration=True)
    )
    await client.initialize_session(types.InitializeParams(capabilities=capabilities, root_uri=root.as_uri()))
    for _ in range(500):
        if any("watching configuration" in m.message for m in client.log_messages):
            break
        await asyncio.sleep(0.02)
    else:
        raise AssertionError([m.message for m in client.log_messages])
    (registration,) = registered[0].registrations
    assert registration.method == "workspace/didChangeWatchedFiles"
    # a configuration file changing on disk checks the open documents again, with it
    path = root / "lights.graphics"
    uri = _open(client, path, CURVE)
    assert "TC111" in {d.code for d in await _diagnostics(client, uri)}
    client.diagnostics.pop(uri)
    (root / "targetcurves.toml").write_text('ignore = ["TC111"]\n', encoding="utf-8")
    client.workspace_did_change_watched_files(
        types.DidChangeWatchedFilesParams(
            changes=[types.FileEvent(uri=(root / "targetcurves.toml").as_uri(), type=types.FileChangeType.Changed)]
        )
    )
    assert "TC111" not in {d.code for d in await _diagnostics(client, uri)}


@lsp_test
async def test_byte_order_mark_and_crlf_lines(client: LanguageClient, root: Path):
    await _start(client, root)
    text = "\ufeff" + GOOD.replace("{ 0, 1, 2 }", "{ 0, 2, 1 }").replace("\n", "\r\n")
    uri = _open(client, root / "bom.curves", text)
    (order,) = await _diagnostics(client, uri)
    assert order.code == "TC106" and order.range.start.line == 2
    assert _text_at(text.replace("\r\n", "\n"), order.range) == "1"
    diagnostics = await _diagnostics(client, uri)
    silence = next(a for a in await _actions(client, uri, diagnostics) if a.title.startswith("Silence"))
    resolved = await client.code_action_resolve_async(silence)
    silenced = _apply(text.replace("\r\n", "\n"), _action_edits(resolved))
    assert silenced.splitlines()[2].endswith("-- noqa: TC106") and silenced.startswith("\ufeff")


@lsp_test
async def test_incremental_changes_after_a_form_feed_and_a_line_separator(client: LanguageClient, root: Path):
    await _start(client, root)
    text = "-- a\fb\u2028c\n" + GOOD
    uri = _open(client, root / "ff.curves", text)
    assert await _diagnostics(client, uri) == []
    client.diagnostics.pop(uri)
    line = 3  # `\tinput = { 0, 1, 2 }`: LSP counts no line break at \f or U+2028
    assert text.split("\n")[line] == "\tinput = { 0, 1, 2 }"
    start, end = types.Position(line=line, character=14), types.Position(line=line, character=15)
    client.text_document_did_change(
        types.DidChangeTextDocumentParams(
            text_document=types.VersionedTextDocumentIdentifier(uri=uri, version=2),
            content_changes=[types.TextDocumentContentChangePartial(range=types.Range(start=start, end=end), text="5")],
        )
    )
    got = await _diagnostics(client, uri)
    assert [(d.code, d.range.start.line, d.range.start.character) for d in got] == [("TC106", line, 17)], got


@lsp_test
async def test_semantic_tokens(client: LanguageClient, root: Path):
    result = await _start(client, root)
    legend = result.capabilities.semantic_tokens_provider.legend.token_types
    text = '-- 😀\n["ü😀"] = { post_behaviour = "cycle", name = "cycle", input = { 0, 1 } }\n'
    uri = _open(client, root / "tokens.curves", text)
    got = await client.text_document_semantic_tokens_full_async(
        types.SemanticTokensParams(text_document=types.TextDocumentIdentifier(uri=uri))
    )
    line = char = 0
    seen = []
    for i in range(0, len(got.data), 5):
        delta_line, delta_char, length, kind, _ = got.data[i : i + 5]
        line += delta_line
        char = delta_char if delta_line else char + delta_char
        start = types.Position(line=line, character=char)
        end = types.Position(line=line, character=char + length)
        seen.append((legend[kind], _text_at(text, types.Range(start=start, end=end))))
    assert seen == [
        ("comment", "-- 😀"),
        ("property", '["ü😀"]'),
        ("property", "post_behaviour"),
        ("enumMember", '"cycle"'),
        ("property", "name"),
        ("string", '"cycle"'),
        ("property", "input"),
        ("number", "0"),
        ("number", "1"),
    ]


@lsp_test
async def test_hover_on_quoted_curve_keys_include_paths_and_names_in_place(client: LanguageClient, root: Path):
    await _start(client, root)
    (root / "fx.graphics").write_text("fx = 1\n", encoding="utf-8")
    text = (
        'include "fx.graphics"\n["my curve"] = { input = { 0, 1 }, output = { 0, 1 }, '
        'interpolation = { "linear", "step" } }\nname = "linear"\n'
    )
    uri = _open(client, root / "q.graphics", text)

    async def hover_at(line: int, character: int) -> str | None:
        found = await client.text_document_hover_async(
            types.HoverParams(
                text_document=types.TextDocumentIdentifier(uri=uri),
                position=types.Position(line=line, character=character),
            )
        )
        return found.contents.value if found is not None else None

    assert '`"my curve"`' in await hover_at(1, 3)  # the path as lint's notes spell it
    assert "fx.graphics" in await hover_at(0, 12)
    assert "straight line" in await hover_at(1, text.splitlines()[1].index('"linear"') + 2)
    assert await hover_at(2, 10) is None  # "linear", but not an interpolation


@lsp_test
async def test_an_unsaved_untitled_buffer(client: LanguageClient, root: Path):
    await _start(client, root)
    uri = "untitled:Untitled-1"
    client.text_document_did_open(
        types.DidOpenTextDocumentParams(
            text_document=types.TextDocumentItem(uri=uri, language_id="targetware", version=1, text=CURVE)
        )
    )
    got = await _diagnostics(client, uri)
    assert {d.code for d in got} >= {"TC106", "TC108"}
    related = [r for d in got for r in d.related_information or []]
    assert related and all(r.location.uri == uri for r in related)
    edits = await client.text_document_formatting_async(
        types.DocumentFormattingParams(
            text_document=types.TextDocumentIdentifier(uri=uri),
            options=types.FormattingOptions(tab_size=4, insert_spaces=False),
        )
    )
    assert edits is not None


@lsp_test
async def test_a_configuration_that_cannot_be_used_is_a_diagnostic(client: LanguageClient, tmp_path: Path):
    (tmp_path / "targetcurves.toml").write_text('selct = ["TC1"]\n', encoding="utf-8")
    await _start(client, tmp_path)
    path = tmp_path / "c.graphics"
    uri = _open(client, path, GOOD)
    (problem,) = await _diagnostics(client, uri)
    cli = subprocess.run(
        [sys.executable, "-m", "targetcurves", "lint", str(path)],
        capture_output=True,
        text=True,
        cwd=tmp_path,
        env=ENV,
        check=False,
    )
    assert cli.returncode == 2
    assert problem.severity == types.DiagnosticSeverity.Error and problem.message.startswith("configuration error: ")
    assert "selct" in problem.message and "selct" in cli.stderr
    assert any("configuration error" in m.message for m in client.log_messages)


@lsp_test
async def test_the_suppressions_file_applies_in_the_editor(client: LanguageClient, root: Path):
    """A finding recorded in targetcurves-suppressions.json is not shown; one beyond it is."""
    await _start(client, root)
    bad = "bad =\n{\n\tinput = { 1, 0 }\n\toutput = { 0, 1 }\n}\n"
    path = root / "legacy.graphics"
    path.write_text(bad, encoding="utf-8")
    done = subprocess.run(
        [sys.executable, "-m", "targetcurves", "lint", "--no-cache", "--suppress-all", "."],
        cwd=root,
        capture_output=True,
        text=True,
        env=ENV,
    )
    assert done.returncode == 0 and (root / "targetcurves-suppressions.json").is_file(), done.stderr
    uri = _open(client, path, bad)
    assert await _diagnostics(client, uri) == []
    more = bad + "worse =\n{\n\tinput = { 1, 0 }\n\toutput = { 0, 1 }\n}\n"
    client.diagnostics.pop(uri)
    client.text_document_did_change(
        types.DidChangeTextDocumentParams(
            text_document=types.VersionedTextDocumentIdentifier(uri=uri, version=2),
            content_changes=[types.TextDocumentContentChangeWholeDocument(text=more)],
        )
    )
    assert [d.code for d in await _diagnostics(client, uri)] == ["TC106"]
