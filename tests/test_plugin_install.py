"""End to end: the example rule plugin (examples/plugins/studio-rules) installed with pip into
a fresh virtual environment, then `lint`, `rule`, `noqa` and the language server (a real LSP
client, pytest-lsp) used from there, as a studio would.

The environment sees the system's packages (`--system-site-packages`, to save installing
lark, numpy and pygls again); the plugin is installed with `pip install --no-deps --no-index`
(its in-tree build backend needs nothing from an index). This checkout is put first on
PYTHONPATH rather than installed: its build backend (hatchling) is not available offline."""

from __future__ import annotations

import asyncio
import hashlib
import json
import os
import shutil
import subprocess
import sys
import tempfile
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
EXAMPLE = ROOT / "examples" / "plugins" / "studio-rules"
#: one environment per checkout and user, made afresh by the first test of this module
VENV = Path(tempfile.gettempdir()) / (
    f"targetcurves-plugin-venv-{os.getuid()}-{hashlib.sha1(str(ROOT).encode()).hexdigest()[:8]}"
)
PYTHON = VENV / "bin" / "python"
ENV = {**os.environ, "PYTHONPATH": str(ROOT), "TARGETCURVES_DEBUG": ""}
ENV.pop("TARGETCURVES_DEBUG")

TEXT = (
    "light = {\n"
    "  input = { 0, 1 }\n"
    "  output = { 0, 1 }\n"
    '  post_behaviour = "constant"\n'
    "}\n"
    "rotation = { input = { 0, 1 } output = { 90, 180 } } -- noqa: rotation-starts-at-zero\n"
    "arm = { rotation = { input = { 0, 2, 1 } output = { 5, 0, 1 } } }\n"
)


@pytest.fixture(scope="module", autouse=True)
def plugin_venv():
    shutil.rmtree(VENV, ignore_errors=True)
    subprocess.run([sys.executable, "-m", "venv", "--system-site-packages", "--without-pip", str(VENV)], check=True)
    done = subprocess.run(
        [
            sys.executable,
            "-m",
            "pip",
            "--python",
            str(PYTHON),
            "install",
            "--no-deps",
            "--no-index",
            "-q",
            str(EXAMPLE),
        ],
        capture_output=True,
        text=True,
        timeout=600,
    )
    assert done.returncode == 0, done.stderr
    yield VENV
    shutil.rmtree(VENV, ignore_errors=True)


def targetcurves(cwd: Path, *args: str) -> subprocess.CompletedProcess:
    return subprocess.run(
        [str(PYTHON), "-m", "targetcurves", *args], cwd=cwd, env=ENV, capture_output=True, text=True, timeout=300
    )


def test_the_installed_plugin_is_linted_and_documented(tmp_path):
    (tmp_path / "targetcurves.toml").write_text("", encoding="utf-8")
    (tmp_path / "a.graphics").write_text(TEXT, encoding="utf-8")
    run = targetcurves(tmp_path, "lint", "a.graphics", "--output-format", "json")
    assert run.returncode == 1, run.stderr  # TC106 is an error
    found = [(f["code"], f["location"]["row"], f["location"]["column"]) for f in json.loads(run.stdout)]
    # the ST102 of line 6 is silenced by its name in a noqa comment
    assert found == [("ST101", 4, 20), ("TC106", 7, 38), ("ST102", 7, 53)]
    again = targetcurves(tmp_path, "lint", "a.graphics", "--output-format", "json")  # from the cache
    assert json.loads(again.stdout) == json.loads(run.stdout)
    page = targetcurves(tmp_path, "rule", "ST101")
    assert page.returncode == 0 and page.stdout.startswith("# ST101 `light-cycles`")
    listing = json.loads(targetcurves(tmp_path, "rule", "--all", "--format", "json").stdout)
    assert {"ST101", "ST102", "TC106"} <= {entry["code"] for entry in listing}
    # without the plugin (the same checkout, no entry points): no ST findings, and a noqa naming
    # the plugin's rule is an unknown code
    plain = subprocess.run(
        [sys.executable, "-m", "targetcurves", "lint", "a.graphics", "--output-format", "json", "--no-cache"],
        cwd=tmp_path,
        env=ENV,
        capture_output=True,
        text=True,
        timeout=300,
    )
    assert {f["code"] for f in json.loads(plain.stdout)} == {"TC106", "TC901"}


def test_a_broken_plugin_stops_lint(tmp_path):
    """A second plugin whose module fails to import: exit 2, naming it and why."""
    broken = tmp_path / "broken"
    shutil.copytree(EXAMPLE, broken, ignore=shutil.ignore_patterns("cases", "__pycache__", "*.egg-info", "build"))
    pyproject = (broken / "pyproject.toml").read_text(encoding="utf-8")
    pyproject = pyproject.replace('name = "targetcurves-studio-rules"', 'name = "broken-rules"')
    pyproject = pyproject.replace('studio = "studio_rules.rules"', 'broken = "broken_rules.missing"')
    (broken / "pyproject.toml").write_text(pyproject, encoding="utf-8")
    (broken / "studio_rules").rename(broken / "broken_rules")
    done = subprocess.run(
        [sys.executable, "-m", "pip", "--python", str(PYTHON), "install", "--no-deps", "--no-index", "-q", str(broken)],
        capture_output=True,
        text=True,
        timeout=600,
    )
    assert done.returncode == 0, done.stderr
    try:
        (tmp_path / "a.graphics").write_text(TEXT, encoding="utf-8")
        run = targetcurves(tmp_path, "lint", "a.graphics")
        assert run.returncode == 2
        assert "the rule plugin `broken` (broken_rules.missing, from broken-rules 1.0.0) failed to import" in run.stderr
        assert "Traceback" not in run.stderr and run.stdout == ""
    finally:
        subprocess.run(
            [sys.executable, "-m", "pip", "--python", str(PYTHON), "uninstall", "-y", "-q", "broken-rules"],
            capture_output=True,
            timeout=600,
        )


# ---- the language server, from the environment with the plugin ----------------------------------

lsp_test = pytest.mark.asyncio(loop_scope="function")


@pytest_lsp.fixture(
    config=ClientServerConfig(server_command=[str(PYTHON), "-m", "targetcurves", "server"], server_env=ENV)
)
async def client(lsp_client: LanguageClient):
    yield lsp_client
    await lsp_client.shutdown_session()


@lsp_test
async def test_the_server_reports_hovers_and_fixes_the_plugins_rules(client: LanguageClient, tmp_path: Path):
    (tmp_path / "targetcurves.toml").write_text("", encoding="utf-8")
    capabilities = types.ClientCapabilities(
        text_document=types.TextDocumentClientCapabilities(
            code_action=types.CodeActionClientCapabilities(
                code_action_literal_support=types.ClientCodeActionLiteralOptions(
                    code_action_kind=types.ClientCodeActionKindOptions(value_set=["quickfix"])
                ),
                resolve_support=types.ClientCodeActionResolveOptions(properties=["edit"]),
                data_support=True,
            ),
            hover=types.HoverClientCapabilities(content_format=[types.MarkupKind.Markdown]),
        )
    )
    await client.initialize_session(types.InitializeParams(capabilities=capabilities, root_uri=tmp_path.as_uri()))
    uri = (tmp_path / "a.graphics").as_uri()
    client.text_document_did_open(
        types.DidOpenTextDocumentParams(
            text_document=types.TextDocumentItem(uri=uri, language_id="targetware", version=1, text=TEXT)
        )
    )
    for _ in range(3000):  # up to 60 s
        if uri in client.diagnostics:
            break
        await asyncio.sleep(0.02)
    diagnostics = client.diagnostics[uri]
    by_code = {d.code: d for d in diagnostics}
    assert set(by_code) == {"ST101", "ST102", "TC106"}
    light = by_code["ST101"]
    assert light.range.start == types.Position(line=3, character=19) and light.data["fixable"]
    assert light.severity == types.DiagnosticSeverity.Warning
    hover = await client.text_document_hover_async(
        types.HoverParams(
            text_document=types.TextDocumentIdentifier(uri=uri),
            position=types.Position(line=5, character=TEXT.splitlines()[5].index("rotation-starts") + 3),
        )
    )
    assert (
        hover is not None
        and "ST102" in hover.contents.value
        and "A rotation whose first output is not 0." in hover.contents.value
    )
    actions = await client.text_document_code_action_async(
        types.CodeActionParams(
            text_document=types.TextDocumentIdentifier(uri=uri),
            range=light.range,
            context=types.CodeActionContext(diagnostics=[light]),
        )
    )
    fix = next(a for a in actions if a.title.startswith('write "cycle"'))
    resolved = await client.code_action_resolve_async(fix)
    edits = (
        [e for change in resolved.edit.document_changes or [] for e in change.edits]
        if resolved.edit.document_changes
        else resolved.edit.changes[uri]
    )
    assert [e.new_text for e in edits] == ['"cycle"']
    assert not resolved.is_preferred  # an unsafe fix
