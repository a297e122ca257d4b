"""The language server against what a hostile or broken client sends (docs/editors.md,
"Robustness" and "Typing"): raw bytes over stdio for what no client library would send (a
Content-Length of 20 digits, requests before `initialize`, negative positions), a real client
(pytest-lsp) for the rest, and the incremental edits as a hypothesis property against the
whole-text oracle."""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

import pytest
from hypothesis import given
from hypothesis import strategies as st

from oracle import need_module

need_module("pygls", "the language server")
need_module("pytest_lsp", "an LSP client for the tests")
need_module("pytest_asyncio", "pytest-lsp runs on it")

import pytest_lsp  # noqa: E402
from lsprotocol import types  # noqa: E402
from pytest_lsp import ClientServerConfig, LanguageClient  # noqa: E402

from targetcurves.server.positions import UTF8, UTF16, UTF32, EditableText, LineIndex  # noqa: E402

ROOT = Path(__file__).resolve().parent.parent
ENV = {**os.environ, "PYTHONPATH": os.pathsep.join([str(ROOT), os.environ.get("PYTHONPATH", "")])}
SERVER = [sys.executable, "-m", "targetcurves", "server"]
lsp_test = pytest.mark.asyncio(loop_scope="function")
GOOD = "ramp = { input = { 0, 1 }, output = { 0, 1 } }\n"


# ---- raw stdio ------------------------------------------------------------------------------


def _frame(payload: dict) -> bytes:
    body = json.dumps(payload).encode("utf-8")
    return b"Content-Length: %d\r\n\r\n" % len(body) + body


def _talk(cwd: Path, chunks: list[bytes], wanted: set[int]) -> dict[int, dict]:
    """Send the chunks to a fresh server, read until every id in `wanted` is answered, then
    shut it down; the answers by id. A server that dies or never answers fails the test."""
    process = subprocess.Popen(
        SERVER, stdin=subprocess.PIPE, stdout=subprocess.PIPE, stderr=subprocess.PIPE, cwd=cwd, env=ENV
    )
    assert process.stdin is not None and process.stdout is not None
    answers: dict[int, dict] = {}

    def read_until(idents: set[int]) -> None:
        while not idents <= answers.keys():
            length = 0
            while True:
                line = process.stdout.readline()
                assert line, "the server ended: " + (
                    process.stderr.read().decode()[-2000:] if process.poll() is not None else ""
                )
                if line in (b"\r\n", b"\n"):
                    break
                name, _, value = line.decode("ascii").partition(":")
                if name.lower() == "content-length":
                    length = int(value)
            message = json.loads(process.stdout.read(length))
            if "id" in message and "method" not in message:
                answers[message["id"]] = message

    try:
        for chunk in chunks:
            process.stdin.write(chunk)
        process.stdin.flush()
        read_until(wanted)
        process.stdin.write(_frame({"jsonrpc": "2.0", "id": 999, "method": "shutdown", "params": None}))
        process.stdin.flush()
        read_until({999})
        process.stdin.write(_frame({"jsonrpc": "2.0", "method": "exit", "params": None}))
        process.stdin.flush()
        assert process.wait(timeout=60) == 0
    finally:
        if process.poll() is None:
            process.kill()
        process.communicate(timeout=60)
    return answers


def _initialize(ident: int = 1) -> bytes:
    params = {"processId": None, "rootUri": None, "capabilities": {}}
    return _frame({"jsonrpc": "2.0", "id": ident, "method": "initialize", "params": params}) + _frame(
        {"jsonrpc": "2.0", "method": "initialized", "params": {}}
    )


def _hover(ident: int, uri: str, line: int, character: int) -> bytes:
    params = {"textDocument": {"uri": uri}, "position": {"line": line, "character": character}}
    return _frame({"jsonrpc": "2.0", "id": ident, "method": "textDocument/hover", "params": params})


def test_a_request_before_initialize_is_server_not_initialized(tmp_path):
    uri = (tmp_path / "a.curves").as_uri()
    answers = _talk(tmp_path, [_hover(5, uri, 0, 0), _initialize()], {5, 1})
    assert answers[5]["error"]["code"] == -32002 and "before initialize" in answers[5]["error"]["message"]
    assert "Traceback" not in json.dumps(answers[5])
    assert answers[1]["result"]["serverInfo"]["name"] == "targetcurves"


def test_a_negative_position_is_invalid_params(tmp_path):
    path = tmp_path / "a.curves"
    path.write_text(GOOD)
    answers = _talk(
        tmp_path, [_initialize(), _hover(7, path.as_uri(), -1, 0), _hover(8, path.as_uri(), 0, 1)], {1, 7, 8}
    )
    assert answers[7]["error"]["code"] == -32602 and "textDocument/hover" in answers[7]["error"]["message"]
    assert "result" in answers[8]  # and the server goes on answering


@pytest.mark.parametrize("length", [b"99999999999999999999", b"1099511627776"])
def test_an_absurd_content_length_is_skipped_and_the_server_goes_on(tmp_path, length):
    path = tmp_path / "a.curves"
    path.write_text(GOOD)
    bogus = b"Content-Length: " + length + b"\r\n\r\n" + b'{"jsonrpc": "2.0", "id": 3, "method": "shutdown"}'
    answers = _talk(tmp_path, [_initialize(), bogus, _hover(4, path.as_uri(), 0, 1)], {1, 4})
    assert 3 not in answers  # the body of the message skipped is never taken for a message
    assert "result" in answers[4]


@pytest.mark.skipif(not hasattr(os, "mkfifo"), reason="FIFOs are needed")
@pytest.mark.parametrize("kind", ["fifo", "dev_zero"])
def test_a_document_asked_about_that_is_not_open_is_never_read_from_a_fifo_or_device(tmp_path, kind):
    path = tmp_path / "x.graphics"
    if kind == "fifo":
        os.mkfifo(path)
    else:
        os.symlink("/dev/zero", path)
    good = tmp_path / "good.curves"
    good.write_text(GOOD)
    answers = _talk(
        tmp_path, [_initialize(), _hover(2, path.as_uri(), 0, 0), _hover(3, good.as_uri(), 0, 1)], {1, 2, 3}
    )
    assert answers[2]["error"]["code"] == -32803
    assert "not a regular file" in answers[2]["error"]["message"]
    assert "result" in answers[3]


# ---- a real client --------------------------------------------------------------------------


@pytest_lsp.fixture(config=ClientServerConfig(server_command=SERVER, server_env=ENV))
async def client(lsp_client: LanguageClient):
    yield lsp_client
    await lsp_client.shutdown_session()


async def _start(client: LanguageClient, root: Path, options: dict | None = None) -> None:
    await client.initialize_session(
        types.InitializeParams(
            capabilities=types.ClientCapabilities(),
            root_uri=root.as_uri(),
            initialization_options=options,
        )
    )


def _open(client: LanguageClient, path: Path, text: str) -> str:
    uri = path.as_uri()
    client.text_document_did_open(
        types.DidOpenTextDocumentParams(
            text_document=types.TextDocumentItem(uri=uri, language_id="targetware", version=1, text=text)
        )
    )
    return uri


async def _diagnostics(client: LanguageClient, uri: str) -> list[types.Diagnostic]:
    import asyncio

    for _ in range(3000):
        if uri in client.diagnostics:
            return list(client.diagnostics[uri])
        await asyncio.sleep(0.02)
    raise AssertionError(f"no diagnostics for {uri}")


@lsp_test
@pytest.mark.parametrize("template", ["https://x.test/{nam}.html", "https://x.test/{code", "https://x.test/{code!r}"])
async def test_a_typo_in_rule_docs_url_is_said_and_diagnostics_go_on(client: LanguageClient, tmp_path: Path, template):
    (tmp_path / "targetcurves.toml").write_text("")
    await _start(client, tmp_path, {"ruleDocsUrl": template})
    uri = _open(client, tmp_path / "a.curves", "input = { 1, 0 }\noutput = { 0, 1 }\n")
    (found,) = await _diagnostics(client, uri)
    assert found.code == "TC106" and found.code_description is not None
    assert "x.test" not in found.code_description.href  # the default pages
    said = [m.message for m in client.messages if "ruleDocsUrl" in m.message]
    assert said and template in said[0], client.messages
    if "{nam}" in template:
        assert "did you mean `name`" in said[0]


@lsp_test
async def test_hover_on_an_include_says_why_it_loads_nothing(client: LanguageClient, tmp_path: Path):
    (tmp_path / "targetcurves.toml").write_text("")
    await _start(client, tmp_path)
    names = ["self.graphics", "missing.graphics"]
    if hasattr(os, "mkfifo"):
        os.mkfifo(tmp_path / "fifo.graphics")
        names.append("fifo.graphics")
    text = "".join(f'include "{name}"\n' for name in names)
    (tmp_path / "self.graphics").write_text(text)
    uri = _open(client, tmp_path / "self.graphics", text)
    answers = []
    for line in range(len(names)):
        found = await client.text_document_hover_async(
            types.HoverParams(
                text_document=types.TextDocumentIdentifier(uri=uri), position=types.Position(line=line, character=12)
            )
        )
        assert found is not None
        answers.append(found.contents.value)
    assert "itself" in answers[0] or "cycle" in answers[0], answers
    assert "not found" in answers[1] or "no such file" in answers[1].lower(), answers
    if len(names) == 3:
        assert "not a regular file" in answers[2], answers


@lsp_test
async def test_typing_on_a_big_file_ends_in_the_lint_of_the_last_text(client: LanguageClient, tmp_path: Path):
    import asyncio

    (tmp_path / "targetcurves.toml").write_text("")
    await _start(client, tmp_path, {"debounce": 0})
    body = "".join(f"c{i} = {{ input = {{ 0, 1 }}, output = {{ 0, {i} }} }}\n" for i in range(20000))
    uri = _open(client, tmp_path / "big.graphics", body)
    assert await _diagnostics(client, uri) == []
    line, spaces = 100, 200

    def change(version: int, start: int, end: int, text: str) -> None:
        where = types.Range(
            start=types.Position(line=line, character=start), end=types.Position(line=line, character=end)
        )
        client.text_document_did_change(
            types.DidChangeTextDocumentParams(
                text_document=types.VersionedTextDocumentIdentifier(uri=uri, version=version),
                content_changes=[types.TextDocumentContentChangePartial(range=where, text=text)],
            )
        )

    for version in range(2, spaces + 2):  # one keystroke each, no pause: clean texts all
        change(version, 0, 0, " ")
    first = spaces + len("c100 = { input = { ")
    change(spaces + 2, first, first + len("0, 1"), "1, 0")  # the last one: inputs backwards
    for _ in range(3000):
        if client.diagnostics.get(uri):
            break
        await asyncio.sleep(0.02)
    got = client.diagnostics.get(uri)
    assert [(d.code, d.range.start.line, d.range.start.character) for d in got or []] == [
        ("TC106", line, first + len("1, "))
    ], got


# ---- the incremental edits, as a property ---------------------------------------------------

_TEXTS = st.text(alphabet=st.sampled_from(list("ab \t\r\n\f\u2028é😀")), max_size=40)


@given(
    _TEXTS,
    st.lists(
        st.tuples(st.integers(0, 8), st.integers(0, 12), st.integers(0, 8), st.integers(0, 12), _TEXTS), max_size=8
    ),
    st.sampled_from([UTF8, UTF16, UTF32]),
)
def test_incremental_edits_equal_edits_on_the_whole_text(text, edits, encoding):
    editable = EditableText(text)
    whole = text
    for line_a, char_a, line_b, char_b, new in edits:
        a, b = types.Position(line=line_a, character=char_a), types.Position(line=line_b, character=char_b)
        index = LineIndex(whole, encoding)  # the oracle: a new index of the whole text per edit
        start, end = index.offset(a), index.offset(b)
        assert editable.offset(a, encoding) == start and editable.offset(b, encoding) == end
        whole = whole[:start] + new + whole[max(start, end) :]
        editable.edit(start, end, new)
        assert editable.text == whole
    assert [editable.offset(types.Position(line=n, character=0), encoding) for n in range(12)] == [
        LineIndex(whole, encoding).offset(types.Position(line=n, character=0)) for n in range(12)
    ]
