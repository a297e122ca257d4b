"""The editor set-ups of docs/editors.md, tried with real editors where one is installed:
Neovim (headless) and Emacs (batch, eglot) run their snippet against `targetcurves server` and
read the diagnostics back; Helix's `languages.toml` is checked as TOML and its command run.
The VS Code extension's grammar tests and package are `.ci/vscode.sh`."""

from __future__ import annotations

import os
import re
import subprocess
import sys
import tomllib
from pathlib import Path

import pytest

from oracle import need_executable, need_module

ROOT = Path(__file__).resolve().parent.parent
DOC = (ROOT / "docs" / "editors.md").read_text(encoding="utf-8")
FILE = "lights =\n{\n\tbeacon =\n\t{\n\t\tinput = { 0, 1, 0.5 }\n\t\toutput = { 0, 1, 0 }\n\t}\n}\n"


def snippet(name: str) -> str:
    match = re.search(rf"<!-- {name} -->\n```\w+\n(.*?)```\n<!-- /{name} -->", DOC, re.DOTALL)
    assert match, f"docs/editors.md has no {name} block"
    return match.group(1)


@pytest.fixture
def project(tmp_path: Path) -> tuple[Path, dict[str, str]]:
    """A project with a file with a finding, and an environment whose `targetcurves` on PATH
    is this checkout's."""
    need_module("pygls", "the language server")
    (tmp_path / "targetcurves.toml").write_text("", encoding="utf-8")
    (tmp_path / "lights.graphics").write_text(FILE, encoding="utf-8")
    bin_dir = tmp_path / "bin"
    bin_dir.mkdir()
    wrapper = bin_dir / "targetcurves"
    wrapper.write_text(f'#!/bin/sh\nexec "{sys.executable}" -m targetcurves "$@"\n', encoding="utf-8")
    wrapper.chmod(0o755)
    env = {
        **os.environ,
        "PATH": f"{bin_dir}{os.pathsep}{os.environ.get('PATH', '')}",
        "PYTHONPATH": os.pathsep.join([str(ROOT), os.environ.get("PYTHONPATH", "")]),
        "HOME": str(tmp_path),
    }
    return tmp_path, env


NEOVIM_DRIVER = """
vim.api.nvim_create_autocmd("VimEnter", { callback = function()
  vim.wait(60000, function() return #vim.diagnostic.get(0) > 0 end, 100)
  local out = { "filetype " .. vim.bo.filetype, "commentstring " .. vim.bo.commentstring }
  for _, d in ipairs(vim.diagnostic.get(0)) do
    table.insert(out, string.format("%d:%d %s", d.lnum + 1, d.col + 1, d.message))
  end
  vim.fn.writefile(out, "OUT")
  vim.cmd("qa!")
end })
"""


def test_neovim_snippet_gets_the_diagnostics(project: tuple[Path, dict[str, str]]):
    nvim = need_executable("nvim", "docs/editors.md's Neovim set-up")
    folder, env = project
    out = folder / "out.txt"
    init = folder / "init.lua"
    # the snippet as docs/editors.md has it, nothing before it: it runs on Neovim 0.7.2 as written
    init.write_text(snippet("neovim") + NEOVIM_DRIVER.replace("OUT", str(out)), encoding="utf-8")
    subprocess.run(
        [nvim, "--headless", "-n", "-u", str(init), "lights.graphics"],
        cwd=folder,
        env=env,
        timeout=120,
        capture_output=True,
        check=False,
    )
    lines = out.read_text(encoding="utf-8").splitlines()
    assert lines[:2] == ["filetype targetware", "commentstring -- %s"]
    assert any(line.startswith("5:19 input 3 (0.5) is less than input 2 (1)") for line in lines[2:]), lines


def test_helix_languages_toml(project: tuple[Path, dict[str, str]]):
    folder, env = project
    config = tomllib.loads(snippet("helix"))
    server = config["language-server"]["targetcurves"]
    (language,) = config["language"]
    assert language["name"] == "targetware" and language["language-servers"] == ["targetcurves"]
    assert set(language["file-types"]) == {"graphics", "particles", "curve", "curves"}
    assert language["comment-token"] == "--"
    from test_server import assert_a_clean_session

    assert_a_clean_session([server["command"], *server["args"]], folder, env)


EMACS_DRIVER = """
(require 'eglot)
(load-file "SNIPPET")
(find-file "lights.graphics")
(run-hooks 'post-command-hook)
(with-timeout (60 (princ "timeout\\n"))
  (while (null (flymake-diagnostics))
    (accept-process-output nil 0.2)))
(princ (format "mode %s\\n" major-mode))
(dolist (d (flymake-diagnostics))
  (princ (format "%d %s\\n" (line-number-at-pos (flymake-diagnostic-beg d)) (flymake-diagnostic-text d))))
(kill-emacs 0)
"""


def test_emacs_eglot_snippet_gets_the_diagnostics(project: tuple[Path, dict[str, str]]):
    emacs = need_executable("emacs", "docs/editors.md's Emacs set-up")
    folder, env = project
    (folder / "snippet.el").write_text(snippet("emacs"), encoding="utf-8")
    driver = folder / "driver.el"
    driver.write_text(EMACS_DRIVER.replace("SNIPPET", str(folder / "snippet.el")), encoding="utf-8")
    done = subprocess.run(
        [emacs, "--batch", "-l", str(driver)],
        cwd=folder,
        env=env,
        timeout=120,
        capture_output=True,
        text=True,
        check=False,
    )
    lines = done.stdout.splitlines()
    assert "mode targetware-mode" in lines, done.stdout + done.stderr
    assert any(line.startswith("5 ") and "input 3 (0.5) is less than input 2 (1)" in line for line in lines), (
        done.stdout + done.stderr
    )


def test_the_vscode_extension_claims_the_files_lint_reads():
    import json

    from targetcurves.settings.project import DEFAULT_INCLUDE

    extension = ROOT / "editors" / "vscode"
    manifest = json.loads((extension / "package.json").read_text(encoding="utf-8"))
    (language,) = manifest["contributes"]["languages"]
    assert language["id"] == "targetware"
    assert sorted(language["extensions"]) == sorted(pattern.lstrip("*") for pattern in DEFAULT_INCLUDE)
    configuration = json.loads((extension / "language-configuration.json").read_text(encoding="utf-8"))
    assert configuration["comments"]["lineComment"] == "--"
    assert (extension / "package-lock.json").is_file()  # `npm ci` needs it
    grammar = json.loads((extension / "syntaxes" / "targetware.tmLanguage.json").read_text(encoding="utf-8"))
    assert grammar["scopeName"] == manifest["contributes"]["grammars"][0]["scopeName"]
