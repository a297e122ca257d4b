"""Files the user did not name (the lint cache, the plots in a `--plot` folder, the server's rule
pages) are written only as new regular files in a folder of targetcurves' own: what a repository
plants there (links, dangling links, FIFOs, a foreign folder) is never followed (docs/lint.md,
"How files are written" and "Cache"; docs/editors.md, "Rule pages")."""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

import pytest
from conftest import ROOT

from lint_support import BAD_ORDER, GOOD, lint, write
from oracle import need_module
from targetcurves.core import fileio

needs_links = pytest.mark.skipif(not hasattr(os, "symlink"), reason="symbolic links are needed")
needs_fifos = pytest.mark.skipif(not hasattr(os, "mkfifo"), reason="FIFOs are needed")
OUTSIDE = "the user's own file, outside the project\n"


@pytest.fixture
def project(tmp_path, monkeypatch):
    """A repository (`repo/`) beside a file of the user's outside it (`precious.txt`)."""
    repo = tmp_path / "repo"
    write(
        repo,
        {".git/HEAD": "", "a.curve": BAD_ORDER, "uses.graphics": 'include "shared.curves"\n', "shared.curves": GOOD},
    )
    (tmp_path / "precious.txt").write_text(OUTSIDE)
    monkeypatch.chdir(repo)
    return repo


def cache_lint(capsys):
    """`targetcurves lint .` with the cache as a repository's user gets it (no --cache-dir)."""
    capsys.readouterr()
    from targetcurves.cli import main

    code = main(["lint", "--output-format", "concise", "."])
    captured = capsys.readouterr()
    return code, captured.out, captured.err


def planted_cache(repo: Path, *, tag: bool) -> Path:
    folder = repo / ".targetcurves_cache"
    folder.mkdir()
    if tag:
        (folder / "CACHEDIR.TAG").write_text("Signature: 8a477f597d28d172789f06886806bc55\n# targetcurves lint cache\n")
    return folder


@needs_links
@pytest.mark.parametrize("tag", [False, True], ids=["foreign folder", "with our tag"])
def test_a_planted_cache_file_link_never_writes_the_file_it_names(project, capsys, tag):
    folder = planted_cache(project, tag=tag)
    os.symlink(project.parent / "precious.txt", folder / "lint-v2.json")
    code, out, err = cache_lint(capsys)
    assert code == 1 and "TC106" in out
    assert (project.parent / "precious.txt").read_text() == OUTSIDE
    if tag:  # our folder: the link is replaced by the cache file, never followed
        assert not (folder / "lint-v2.json").is_symlink()
        assert json.loads((folder / "lint-v2.json").read_text())["entries"]
        assert err == ""
    else:  # not our folder: refused with a message, nothing written in it
        assert "the cache folder" in err and "is not targetcurves' own" in err
        assert (folder / "lint-v2.json").is_symlink() and sorted(os.listdir(folder)) == ["lint-v2.json"]


@needs_links
@pytest.mark.parametrize("name", ["CACHEDIR.TAG", ".gitignore"])
def test_a_dangling_link_in_the_cache_folder_creates_nothing_outside(project, capsys, name):
    folder = planted_cache(project, tag=name != "CACHEDIR.TAG")
    os.symlink(project.parent / "created-outside", folder / name)
    cache_lint(capsys)
    assert not (project.parent / "created-outside").exists()
    if name == ".gitignore":  # our folder: the link is replaced by our .gitignore
        assert not (folder / name).is_symlink() and (folder / name).read_text().endswith("*\n")


@needs_links
def test_a_cache_folder_that_is_a_link_is_refused_with_a_message(project, capsys):
    elsewhere = project.parent / "elsewhere"
    elsewhere.mkdir()
    os.symlink(elsewhere, project / ".targetcurves_cache")
    code, out, err = cache_lint(capsys)
    assert code == 1 and "TC106" in out
    assert "is a symbolic link" in err and "the cache is not used" in err
    assert list(elsewhere.iterdir()) == []


def test_a_configured_cache_folder_that_is_not_ours_is_refused(project, capsys):
    foreign = project.parent / "home-config"
    write(foreign, {"settings.ini": "mine\n"})
    (project / "targetcurves.toml").write_text(f'cache-dir = "{foreign.as_posix()}"\n')
    code, _, err = cache_lint(capsys)
    assert code == 1 and "is not targetcurves' own" in err
    assert sorted(os.listdir(foreign)) == ["settings.ini"]


def test_a_cache_folder_of_another_user_is_refused(project, capsys, monkeypatch):
    planted_cache(project, tag=True)
    monkeypatch.setattr(fileio, "_EUID", lambda: os.stat(project).st_uid + 1)  # as another user sees it
    _, _, err = cache_lint(capsys)
    assert "belongs to another user" in err


def test_a_fresh_or_empty_cache_folder_is_used_and_a_named_one_may_be_a_link(project, capsys, tmp_path):
    (project / ".targetcurves_cache").mkdir()
    assert cache_lint(capsys)[2] == ""
    assert (project / ".targetcurves_cache" / "lint-v2.json").is_file()
    if hasattr(os, "symlink"):
        (tmp_path / "mine").mkdir()
        os.symlink(tmp_path / "mine", tmp_path / "named")
        assert lint(capsys, "--cache-dir", str(tmp_path / "named"), ".").err == ""
        assert (tmp_path / "mine" / "lint-v2.json").is_file()


@pytest.mark.parametrize("depth", [10**5, 10**6])
def test_a_cache_nested_deeper_than_any_parser_goes_never_fails_a_run(project, capsys, depth):
    cache_lint(capsys)
    (project / ".targetcurves_cache" / "lint-v2.json").write_text("[" * depth + "]" * depth)
    code, out, err = cache_lint(capsys)
    assert code == 1 and "TC106" in out and err == ""
    assert json.loads((project / ".targetcurves_cache" / "lint-v2.json").read_text())["format"]


def _lint_in_child(repo: Path, *, memory: int | None = None) -> subprocess.CompletedProcess:
    """`targetcurves lint .` in a child process (a hang is a timeout, far above a run's second);
    `memory`: the most bytes of address space the child may use."""
    limit = ""
    if memory is not None:
        limit = f"import resource; resource.setrlimit(resource.RLIMIT_AS, ({memory}, {memory}))\n"
    code = (
        limit
        + "import sys; from targetcurves.cli import main; sys.exit(main(['lint', '--output-format', 'concise', '.']))"
    )
    env = {**os.environ, "PYTHONPATH": str(ROOT)}
    return subprocess.run([sys.executable, "-c", code], cwd=repo, capture_output=True, text=True, timeout=120, env=env)


@needs_fifos
@pytest.mark.parametrize("kind", ["fifo", "dev_zero"])
def test_a_cache_file_that_is_a_fifo_or_dev_zero_is_ignored(project, capsys, kind):
    folder = planted_cache(project, tag=True)
    if kind == "fifo":
        os.mkfifo(folder / "lint-v2.json")
    else:
        os.symlink("/dev/zero", folder / "lint-v2.json")
    done = _lint_in_child(project)
    assert done.returncode == 1 and "TC106" in done.stdout, done.stderr
    assert "Traceback" not in done.stderr and "MemoryError" not in done.stderr


@needs_fifos
def test_an_include_that_became_a_fifo_is_a_miss_not_a_hang(project, capsys):
    cache_lint(capsys)
    (project / "shared.curves").unlink()
    os.mkfifo(project / "shared.curves")
    done = _lint_in_child(project)
    assert done.returncode == 1, done.stdout + done.stderr
    assert "uses.graphics:1:1: TC002 included `shared.curves` is not a regular file" in done.stdout


@pytest.mark.skipif(sys.platform != "linux", reason="RLIMIT_AS holds the memory bound on Linux")
def test_an_include_grown_to_2_gib_is_not_read_whole_by_the_freshness_check(project, capsys):
    cache_lint(capsys)
    with open(project / "shared.curves", "r+b") as handle:
        handle.truncate(2 << 30)  # sparse: 2 GiB that takes no disk
    done = _lint_in_child(project, memory=1 << 30)  # reading it whole would need 2 GiB
    assert "MemoryError" not in done.stderr and "Traceback" not in done.stderr, done.stderr
    assert done.returncode in (1, 2) and "larger than" in done.stdout, done.stdout


@needs_links
def test_plots_replace_a_link_planted_in_their_folder(tmp_path, monkeypatch, capsys):
    need_module("matplotlib", "lint --plot draws with matplotlib")
    monkeypatch.chdir(tmp_path)
    (tmp_path / "targetcurves.toml").write_text("")
    write(tmp_path, {"m.graphics": "a = { input = { 0, 2, 1 } output = { 0, 1, 2 } }\n"})
    (tmp_path / "plots").mkdir()
    os.symlink(tmp_path / "precious.txt", tmp_path / "plots" / "m.graphics.a.png")
    (tmp_path / "precious.txt").write_text(OUTSIDE)
    run = lint(capsys, "--plot", "plots", "m.graphics")
    assert "wrote 1 plot" in run.err
    assert (tmp_path / "precious.txt").read_text() == OUTSIDE
    written = tmp_path / "plots" / "m.graphics.a.png"
    assert not written.is_symlink() and written.read_bytes()[:4] == b"\x89PNG"


def test_plots_of_curves_with_similar_names_are_distinct_files(tmp_path, monkeypatch, capsys):
    need_module("matplotlib", "lint --plot draws with matplotlib")
    monkeypatch.chdir(tmp_path)
    (tmp_path / "targetcurves.toml").write_text("")
    bad = "{ input = { 0, 2, 1 } output = { 0, 1, 2 } }"
    names = ['["a b"]', "a_b", '["a/b"]', "A_b", '["a%20b"]']
    write(tmp_path, {"m.graphics": "".join(f"{name} = {bad}\n" for name in names)})
    run = lint(capsys, "--plot", "plots", "m.graphics")
    assert f"wrote {len(names)} plots" in run.err
    files = sorted(p.name for p in (tmp_path / "plots").iterdir())
    assert len(files) == len(names) and len({f.casefold() for f in files}) == len(names), files


@needs_links
def test_rule_pages_go_to_a_private_folder_never_through_planted_links(tmp_path, monkeypatch):
    from targetcurves import __version__
    from targetcurves.server import diagnostics

    monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path / "cache"))
    monkeypatch.setenv("TMPDIR", str(tmp_path / "tmp"))
    (tmp_path / "tmp").mkdir()
    monkeypatch.setattr(diagnostics.tempfile, "tempdir", None)
    # another user's predictable folder of old is never used
    shared = tmp_path / "tmp" / f"targetcurves-{__version__}-rules"
    shared.mkdir()
    folder = diagnostics._written_pages()
    assert folder == tmp_path / "cache" / "targetcurves" / f"rules-{__version__}"
    assert (folder / "TC106.md").is_file() and list(shared.iterdir()) == []
    # a link planted at a page is replaced; a pages folder that is a link is not used
    (folder / "TC106.md").unlink()
    os.symlink(tmp_path / "precious.txt", folder / "TC106.md")
    (tmp_path / "precious.txt").write_text(OUTSIDE)
    diagnostics._written_pages()
    assert not (folder / "TC106.md").is_symlink() and (tmp_path / "precious.txt").read_text() == OUTSIDE
    elsewhere = tmp_path / "elsewhere"
    elsewhere.mkdir()
    (tmp_path / "cache" / "other").mkdir()
    monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path / "cache" / "other"))
    os.symlink(elsewhere, tmp_path / "cache" / "other" / "targetcurves")
    private = diagnostics._written_pages()
    assert list(elsewhere.iterdir()) == []
    assert private.parent == tmp_path / "tmp" and oct(private.stat().st_mode & 0o777) == "0o700"
    assert (private / "TC106.md").is_file()
