"""The hostile corpus (tests/hostile/): every command over every file answers with exit 0, 1
or 2 and a message, never an internal error, a traceback or a hang.

Files anyone may add to: one hostile input each, named for what it tries (folders for inputs of
several files: include bombs, cycles). What git cannot hold is made here in a temporary copy:
a FIFO, links to a device and out of the tree, a linked folder with `..` after it. Each command
runs in one child process that takes the files one by one, each under a time limit (a hang is
a failure naming the file), so that the whole corpus costs a few interpreter start-ups.
"""

from __future__ import annotations

import json
import os
import shutil
import subprocess
import sys
from pathlib import Path

import pytest
from conftest import ROOT

from oracle import need_module

CORPUS = ROOT / "tests" / "hostile"
#: Hang guards, never speed tests (speed is bench/'s job). A command on one file may spend this
#: many seconds of its own CPU time: a loaded machine does not use it up. The slowest file
#: (`eval convert/document-deep.usda`) takes about 18 s of CPU, so this is more than 5x that.
CPU_LIMIT = 120
#: ...and this many seconds on the clock, for a hang that waits instead of working (a FIFO). The
#: same slowest file took 77 s on two cores shared by eight test runs (CPU_LIMIT would catch a
#: working hang long before): this is more than 5x that.
WALL_LIMIT = 600
SUFFIXES = (".graphics", ".particles", ".curve", ".curves", ".json", ".usda", ".usdc")

# The child: run `targetcurves` in-process on each file, each call under an alarm; print JSON.
_CHILD = r"""
import contextlib, io, json, signal, sys, time
from targetcurves.cli import main

class Hang(BaseException):
    pass

def on_alarm(signum, frame):
    raise Hang("hang: " + ("past the CPU limit" if signum == signal.SIGPROF else "past the clock limit"))

signal.signal(signal.SIGALRM, on_alarm)
signal.signal(signal.SIGPROF, on_alarm)
results = []
for argv in json.loads(sys.argv[1]):
    out, err = io.StringIO(), io.StringIO()
    signal.setitimer(signal.ITIMER_PROF, float(sys.argv[2]))
    signal.alarm(int(sys.argv[3]))
    start = time.monotonic()
    try:
        with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
            try:
                code = main(argv)
            except SystemExit as stop:  # argparse
                code = stop.code if isinstance(stop.code, int) else 2
    except Hang as hang:
        code = str(hang)
    except BaseException as error:  # what main() let through
        code = f"escaped {type(error).__name__}: {error}"
    finally:
        signal.setitimer(signal.ITIMER_PROF, 0)
        signal.alarm(0)
    results.append({"argv": argv, "code": code, "seconds": time.monotonic() - start, "out": out.getvalue()[-2000:], "err": err.getvalue()[-2000:]})
print(json.dumps(results))
"""


@pytest.fixture(scope="module")
def corpus(tmp_path_factory) -> Path:
    """A copy of the corpus, with what git cannot hold made in it."""
    root = tmp_path_factory.mktemp("hostile")
    copy = root / "hostile"
    shutil.copytree(CORPUS, copy)
    (copy / "targetcurves.toml").write_text("")  # the project root: includes stay inside
    (root / "outside.graphics").write_text('secret = "outside the project"\n')
    if hasattr(os, "mkfifo"):
        os.mkfifo(copy / "fifo.graphics")
    if hasattr(os, "symlink"):
        os.symlink("/dev/zero", copy / "dev_zero.graphics")
        os.symlink(root / "outside.graphics", copy / "link_outside.graphics")
        os.symlink(copy / "missing_target.graphics", copy / "dangling_link.graphics")
        (copy / "sub" / "deep").mkdir(parents=True)
        os.symlink(copy / "sub" / "deep", copy / "linked")
        (copy / "include_through_link.graphics").write_text('include "linked/../../../outside.graphics"\n')
        (copy / "include_dev_zero.graphics").write_text('include "dev_zero.graphics"\n')
        (copy / "include_fifo.graphics").write_text('include "fifo.graphics"\n')
    return copy


def _files(corpus: Path) -> list[Path]:
    found = []
    for path in sorted(corpus.rglob("*")):
        if path.name == "targetcurves.toml" or (path.is_dir() and not path.is_symlink()):
            continue
        found.append(path)
    return found


def _commands(path: str) -> list[list[str]]:
    return [
        ["lint", "--no-cache", path],
        ["curves", path],
        ["eval", path, "--at", "0", "0.5", "1e300"],
        ["convert", path, "--to", "json"],
    ]


def _run(argvs: list[list[str]], cwd: Path) -> list[dict]:
    done = subprocess.run(
        [sys.executable, "-c", _CHILD, json.dumps(argvs), str(CPU_LIMIT), str(WALL_LIMIT)],
        cwd=cwd,
        capture_output=True,
        text=True,
        timeout=WALL_LIMIT * len(argvs) + 60,  # a backstop only: each command has its own limits
        env={**os.environ, "MPLBACKEND": "Agg"},
    )
    assert done.returncode == 0, done.stderr[-3000:]
    return json.loads(done.stdout)


def _check(results: list[dict]) -> list[str]:
    problems = []
    for result in results:
        shown = " ".join(result["argv"])
        output = result["out"] + result["err"]
        code = result["code"]
        if code not in (0, 1, 2):
            problems.append(f"{shown}: {code}")
        elif code != 0 and not result["err"].strip() and not result["out"].strip():
            problems.append(f"{shown}: exit {code} without a message")
        for bad in ("internal error", "Traceback", "RecursionError", "MemoryError"):
            if bad in output:
                problems.append(f"{shown}: {bad}: {output[-600:]}")
    return problems


def test_every_command_answers_every_hostile_file(corpus):
    argvs = [argv for path in _files(corpus) for argv in _commands(os.path.relpath(path, corpus))]
    problems = _check(_run(argvs, corpus))
    assert not problems, "\n".join(problems)


def test_every_command_answers_the_corpus_as_a_folder(corpus, tmp_path):
    out = tmp_path / "converted"
    argvs = [["lint", "--no-cache", "."], ["format", "--check", "."], ["convert", ".", "--to", "json", "-o", str(out)]]
    problems = _check(_run(argvs, corpus))
    assert not problems, "\n".join(problems)


def test_plot_answers_every_hostile_file(corpus, tmp_path):
    need_module("matplotlib", "plot draws with it")
    argvs = [["plot", os.path.relpath(path, corpus), "-o", str(tmp_path / "p.png")] for path in _files(corpus)]
    problems = _check(_run(argvs, corpus))
    assert not problems, "\n".join(problems)


def test_nothing_outside_the_project_is_ever_shown(corpus):
    argvs = [["convert", name, "--to", "json"] for name in ("include_through_link.graphics", "link_outside.graphics")]
    argvs = [argv for argv in argvs if (corpus / argv[1]).exists() or (corpus / argv[1]).is_symlink()]
    for result in _run(argvs, corpus):
        if result["argv"][1] == "include_through_link.graphics":
            assert "outside the project" not in result["out"] + result["err"], result


def test_the_corpus_holds_files():
    assert len([p for p in CORPUS.rglob("*") if p.suffix in SUFFIXES]) >= 30


# ---- the files a project holds besides its curves (issue 20): each read by the one reader ------

_PROJECT_FILES = {
    ".gitignore": "a .gitignore",
    ".git/info/exclude": "git's own excludes",
    "base.toml": "a configuration that `extend` names",
    ".targetcurves_cache/lint-v2.json": "the lint cache",
}


@pytest.fixture(params=sorted(_PROJECT_FILES), ids=lambda name: name.replace("/", "_"))
def hostile_project(request, tmp_path) -> tuple[Path, str]:
    """A project whose `request.param` is a FIFO or a link to /dev/zero (both, in turn)."""
    if not hasattr(os, "mkfifo"):
        pytest.skip("FIFOs are needed")
    return tmp_path, request.param


@pytest.mark.parametrize("kind", ["fifo", "dev_zero"])
def test_a_fifo_or_dev_zero_among_a_projects_own_files_never_hangs(hostile_project, kind):
    root, name = hostile_project
    (root / ".git" / "info").mkdir(parents=True)
    (root / ".targetcurves_cache").mkdir()
    (root / ".targetcurves_cache" / "CACHEDIR.TAG").write_text(
        "Signature: 8a477f597d28d172789f06886806bc55\n# targetcurves\n"
    )
    (root / "targetcurves.toml").write_text('extend = "base.toml"\n' if name == "base.toml" else "")
    (root / "a.curve").write_text("input = { 1, 0 }\noutput = { 0, 1 }\n")
    if kind == "fifo":
        os.mkfifo(root / name)
    else:
        os.symlink("/dev/zero", root / name)
    argvs = [
        ["lint", "."],
        ["lint", "--no-cache", "a.curve"],
        ["format", "--check", "."],
        ["convert", "a.curve", "--to", "json"],
    ]
    results = _run(argvs, root)
    problems = _check(results)
    assert not problems, "\n".join(problems)
    if name == "base.toml":  # said as it is: not "does not exist"
        for result in results[:3]:  # the commands that read the configuration
            assert "is not a regular file" in result["err"] and "does not exist" not in result["err"], result
    else:
        assert results[0]["code"] == 1 and "TC106" in results[0]["out"], results[0]
