"""`targetcurves lint` as a command: exit codes, bad input of every kind, parallel runs that
print what serial runs print, internal errors, start-up imports, --plot."""

from __future__ import annotations

import contextlib
import io
import json
import os
import shutil
import subprocess
import sys
import tempfile
from pathlib import Path

import pytest
from users import as_unprivileged

from lint_support import BAD_ORDER, GOOD, MISSPELT, lint, write
from oracle import need_module
from targetcurves.cli import main
from targetcurves.lint import engine, runner
from targetcurves.settings import files

ROOT = Path(__file__).resolve().parent.parent


@pytest.fixture
def here(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    return tmp_path


# ---- exit codes ----------------------------------------------------------------------------


def test_exit_0_when_clean_or_warnings_only(here, capsys):
    write(here, {"ok.curve": GOOD, "warn.curve": MISSPELT})
    assert lint(capsys, "ok.curve").code == 0
    run = lint(capsys, "warn.curve")
    assert run.code == 0 and "Found 1 warning" in run.out


def test_exit_1_on_an_error(here, capsys):
    write(here, {"bad.curve": BAD_ORDER})
    assert lint(capsys, "bad.curve").code == 1
    assert lint(capsys, "--exit-zero", "bad.curve").code == 0


def test_max_warnings(here, capsys):
    write(here, {"a.curve": MISSPELT, "b.curve": MISSPELT})
    assert lint(capsys, "--max-warnings", "2", ".").code == 0
    run = lint(capsys, "--max-warnings", "1", ".")
    assert run.code == 1 and "too many warnings (2; at most 1 allowed)" in run.err
    assert lint(capsys, "--max-warnings", "0", "--exit-zero", ".").code == 0


def test_usage_errors_exit_2(here, capsys):
    assert lint(capsys, "--jobs", "0").code == 2
    assert lint(capsys, "--max-warnings", "-1").code == 2
    with pytest.raises(SystemExit) as raised:
        lint(capsys, "--output-format", "xml")
    assert raised.value.code == 2


def test_default_path_is_the_current_folder(here, capsys):
    write(here, {"sub/bad.curve": BAD_ORDER})
    run = lint(capsys, "--output-format", "concise")
    assert run.out.startswith("sub/bad.curve:1:14: TC106 ")


# ---- bad input ---------------------------------------------------------------------------------


def _concise(run) -> list[str]:
    return [line for line in run.out.splitlines() if not line.startswith(("Found", "All checks"))]


def test_binary_and_non_utf8_files_are_findings_and_others_still_linted(here, capsys):
    write(
        here,
        {
            "binary.curve": b"input = {\x00\x01\x02}",
            "latin1.curve": "input = { 0, 1 }\n-- caf\xe9\noutput = { 0, 1 }\n".encode("latin-1"),
            "bad.curve": BAD_ORDER,
        },
    )
    run = lint(capsys, "--output-format", "concise", ".")
    lines = _concise(run)
    assert lines[:2] == [
        "bad.curve:1:14: TC106 input 2 (0) is less than input 1 (1): inputs must be strictly increasing",
        "binary.curve:1:10: TC001 a NUL byte at byte offset 9: this looks like a binary file, not text",
    ]
    assert lines[2].startswith("latin1.curve:2:7: TC001 invalid UTF-8 (byte 0xe9 at byte offset 23)")
    assert len(lines) == 3
    assert run.code == 1  # they were read: findings, not read errors


def test_a_missing_file_is_reported_and_exits_2(here, capsys):
    write(here, {"bad.curve": BAD_ORDER})
    run = lint(capsys, "--output-format", "concise", "nope.curve", "bad.curve")
    assert _concise(run) == [
        "bad.curve:1:14: TC106 input 2 (0) is less than input 1 (1): inputs must be strictly increasing",
        "nope.curve:1:1: TC902 cannot read the file: No such file or directory",
    ]
    assert run.code == 2
    assert lint(capsys, "--exit-zero", "nope.curve").code == 2


def test_a_fifo_is_not_read(here, capsys):
    os.mkfifo(here / "pipe.curve")
    write(here, {"ok.curve": GOOD})
    run = lint(capsys, "--output-format", "concise", "pipe.curve", "ok.curve")
    assert _concise(run) == [
        "pipe.curve:1:1: TC902 cannot read the file: not a regular file (a FIFO, socket or device)"
    ]
    assert run.code == 2


def test_an_unreadable_file_simulated(here, capsys, monkeypatch):
    # Tests run as root, for whom chmod 000 changes nothing: the read itself fails here.
    write(here, {"locked.curve": GOOD, "bad.curve": BAD_ORDER})
    from targetcurves.core import reading

    real_open = reading.os.open

    def guarded(path, *args, **kwargs):
        if str(path).endswith("locked.curve"):
            raise PermissionError(13, "Permission denied", str(path))
        return real_open(path, *args, **kwargs)

    monkeypatch.setattr(reading.os, "open", guarded)  # the one reader opens every file
    run = lint(capsys, "--output-format", "concise", ".")
    assert _concise(run) == [
        "bad.curve:1:14: TC106 input 2 (0) is less than input 1 (1): inputs must be strictly increasing",
        "locked.curve:1:1: TC902 cannot read the file: Permission denied",
    ]
    assert run.code == 2


def test_an_unreadable_file_for_real(capsys):
    """A mode-000 file really is unreadable: for a normal user directly, and for root (CI's
    machines) as `nobody` (tests/users.py). Never skipped."""
    folder = Path(tempfile.mkdtemp(prefix="tc-unreadable-", dir="/tmp"))
    try:
        os.chmod(folder, 0o755)
        write(folder, {"locked.curve": GOOD, "bad.curve": BAD_ORDER})
        os.chmod(folder / "locked.curve", 0)
        os.chmod(folder / "bad.curve", 0o644)
        main(["lint", "--no-cache", "-q", str(folder / "bad.curve")])  # import everything first
        capsys.readouterr()

        def lint_there() -> tuple[int, str]:
            out = io.StringIO()
            here = os.getcwd()
            try:
                os.chdir(folder)
                with contextlib.redirect_stdout(out), contextlib.redirect_stderr(out):
                    code = main(["lint", "--no-cache", "--output-format", "concise", "."])
            finally:
                os.chdir(here)
            return code, out.getvalue()

        code, text = as_unprivileged(lint_there)
        assert code == 2, text
        assert text.splitlines()[:2] == [
            "bad.curve:1:14: TC106 input 2 (0) is less than input 1 (1): inputs must be strictly increasing",
            "locked.curve:1:1: TC902 cannot read the file: Permission denied",
        ]
    finally:
        shutil.rmtree(folder, ignore_errors=True)


def test_a_folder_that_vanishes_during_the_run(here, capsys, monkeypatch):
    write(here, {"gone/a.curve": GOOD, "kept/bad.curve": BAD_ORDER})
    real_scandir = os.scandir

    def vanishing(path):
        if str(path).endswith("gone"):
            shutil.rmtree(path)  # removed between being listed and being searched
        return real_scandir(path)

    monkeypatch.setattr(files.os, "scandir", vanishing)
    run = lint(capsys, "--output-format", "concise", ".")
    monkeypatch.undo()
    assert _concise(run) == [
        "gone:1:1: TC902 cannot read the folder: No such file or directory",
        "kept/bad.curve:1:14: TC106 input 2 (0) is less than input 1 (1): inputs must be strictly increasing",
    ]
    assert run.code == 2


def test_a_file_that_vanishes_after_it_was_found(here, capsys, monkeypatch):
    write(here, {"a.curve": GOOD, "b.curve": BAD_ORDER})
    real_discover = runner.discover

    def then_delete(*args, **kwargs):
        found = real_discover(*args, **kwargs)
        (here / "a.curve").unlink()
        return found

    monkeypatch.setattr(runner, "discover", then_delete)
    run = lint(capsys, "--output-format", "concise", ".")
    assert _concise(run) == [
        "a.curve:1:1: TC902 cannot read the file: No such file or directory",
        "b.curve:1:14: TC106 input 2 (0) is less than input 1 (1): inputs must be strictly increasing",
    ]
    assert run.code == 2


def test_an_internal_error_names_the_file_and_the_rest_is_linted(here, capsys, monkeypatch):
    write(here, {"boom.curve": GOOD, "bad.curve": BAD_ORDER})
    real = engine._rule_check

    def exploding():
        check, known = real()

        def wrapped(loaded, rules=None, **options):
            if "boom" in next(iter(loaded.documents)):
                raise RuntimeError("a rule fell over")
            return check(loaded, rules, **options)

        return wrapped, known

    monkeypatch.setattr(engine, "_rule_check", exploding)
    run = lint(capsys, "--output-format", "concise", ".")
    assert run.code == 2
    assert "bad.curve:1:14: TC106" in run.out
    assert "internal error while linting boom.curve: RuntimeError: a rule fell over" in run.err
    assert "Traceback" not in run.err


# ---- parallel ------------------------------------------------------------------------------


def _variety(root: Path, count: int) -> None:
    texts = [
        GOOD,
        BAD_ORDER,
        MISSPELT,
        "a = 1\na = 2\n",
        "input = {\n",
        'input = { 0, 1, 2 }\noutput = { 0, 1 }\npost_behaviour = "cycl"\n',
        'fx = {\n  include "shared.curves"\n}\n',
    ]
    write(root, {"shared.curves": "input = { 0, 2, 1 }\noutput = { 0, 1, 2 }\n"})
    for index in range(count):
        write(root, {f"d{index % 5}/f{index:03}.graphics": texts[index % len(texts)]})


@pytest.mark.parametrize("output_format", ["json", "full"])
def test_parallel_prints_what_serial_prints(here, capsys, output_format):
    _variety(here, 70)
    serial = lint(capsys, "--jobs", "1", "--output-format", output_format, ".")
    parallel = lint(capsys, "--jobs", "2", "--output-format", output_format, ".")
    assert serial.code == parallel.code == 1
    assert serial.out == parallel.out
    assert serial.out.count("TC106") > 10


def test_a_file_included_by_several_is_reported_once(here, capsys):
    _variety(here, 21)  # three files include shared.curves, which is also linted itself
    run = lint(capsys, "--output-format", "json", ".")
    shared = [i for i in run.json() if i["filename"].endswith("shared.curves")]
    assert [i["code"] for i in shared] == ["TC106"]


def test_parallel_pool_really_runs_in_other_processes(here):
    _variety(here, 20)
    from targetcurves.lint.config import ConfigResolver
    from targetcurves.lint.parallel import lint_files

    resolver = ConfigResolver(cwd=here)
    tasks = [(str(p.relative_to(here)), resolver.for_file(p)) for p in sorted(here.rglob("*.graphics"))]
    serial = lint_files(tasks, jobs=1)
    pooled = lint_files(tasks, jobs=2)
    assert [r.findings for r in serial] == [r.findings for r in pooled]
    assert [r.path for r in pooled] == [t[0] for t in tasks]


# ---- start-up ---------------------------------------------------------------------------------


def test_lint_imports_no_heavy_module(tmp_path):
    write(tmp_path, {"bad.curve": BAD_ORDER})
    script = (
        "import sys; from targetcurves.cli import main; code = main(['lint', '--no-cache', '-q', 'bad.curve']);"
        "print('MODULES', ' '.join(sorted(sys.modules)))"
    )
    done = subprocess.run([sys.executable, "-c", script], cwd=tmp_path, capture_output=True, text=True, timeout=60)
    modules = set(done.stdout.split("MODULES", 1)[1].split())
    assert "targetcurves.lint.engine" in modules and "targetcurves.rules" in modules
    for heavy in ("numpy", "matplotlib", "scipy", "pxr", "multiprocessing", "concurrent.futures"):
        assert heavy not in modules, heavy


def test_lint_of_a_clean_file_loads_only_what_it_uses(tmp_path):
    """Start-up time (docs/lint.md#start-up-time): a clean curve without an unbounded behaviour
    needs no exact arithmetic (TC117), no fuzzy matching (did-you-mean), no other command's
    module and nothing of the server or the converters."""
    write(tmp_path, {"clean.curve": GOOD})
    script = (
        "import sys; from targetcurves.cli import main; code = main(['lint', '--no-cache', 'clean.curve']);"
        "print('MODULES', code, ' '.join(sorted(sys.modules)))"
    )
    done = subprocess.run([sys.executable, "-c", script], cwd=tmp_path, capture_output=True, text=True, timeout=60)
    code, *names = done.stdout.split("MODULES", 1)[1].split()
    modules = set(names)
    assert code == "0" and "targetcurves.rules.limits.tc117_value_overflow" in modules
    for unused in (
        "fractions",
        "decimal",
        "difflib",
        "pygls",
        "lsprotocol",
        "targetcurves.cli.format",
        "targetcurves.server",
    ):
        assert unused not in modules, unused
    assert not any(m.startswith("targetcurves.converters") for m in modules)


_MODULES_AND_DATACLASSES = (
    "import sys; from targetcurves.cli import main; code = main(['lint', 'clean.curve']);"
    "ours = [m for n, m in list(sys.modules.items()) if n.startswith('targetcurves')];"
    "data = [f'{m.__name__}.{k}' for m in ours for k, v in vars(m).items()"
    " if isinstance(v, type) and v.__module__ == m.__name__ and '__dataclass_fields__' in vars(v)];"
    "print('MODULES', code, ' '.join(sorted(sys.modules)), 'DATACLASSES', ' '.join(data))"
)


def test_a_cached_lint_loads_neither_lark_nor_what_only_writing_or_a_bug_needs(tmp_path):
    """Start-up time (docs/lint.md#start-up-time): no class on lint's path is a dataclass (each
    costs a compile at every import; core/records.py instead), and a file found in the cache is
    not parsed: no Lark, no dataclasses or inspect, no OpenSSL (the digests are BLAKE2b from
    core/digest.py), no tempfile or shutil (core/fileio.py, cli's help formatter), no traceback.
    A file parsed loads none of Lark's optional imports (regex...) nor OpenSSL."""
    write(tmp_path, {"clean.curve": GOOD})
    runs = []
    for _ in range(2):  # the first fills the cache, the second finds the file there
        done = subprocess.run(
            [sys.executable, "-c", _MODULES_AND_DATACLASSES], cwd=tmp_path, capture_output=True, text=True, timeout=60
        )
        modules, _, dataclasses = done.stdout.split("MODULES", 1)[1].partition("DATACLASSES")
        code, *names = modules.split()
        assert code == "0", done.stderr
        assert dataclasses.split() == []
        runs.append(set(names))
    assert "lark" in runs[0] and "targetcurves.rules" in runs[1]
    # what the interpreter loads before any code of ours (a site-packages .pth may load some)
    bare = subprocess.run([sys.executable, "-c", "import sys; print(*sys.modules)"], capture_output=True, text=True)
    before = set(bare.stdout.split())
    for unused in {
        "lark",
        "dataclasses",
        "inspect",
        "_hashlib",
        "tempfile",
        "shutil",
        "traceback",
        "threading",
    } - before:
        assert unused not in runs[1], unused
    # parsed: what Lark imports when it can and our parse never uses stays out (text/parser.py)
    for unused in {"regex", "interegular", "atomicwrites", "_hashlib"} - before:
        assert unused not in runs[0], unused


def test_the_top_help_lists_every_command_even_before_a_command(capsys):
    """Only the given command's parser is made when the arguments start with it; `-h lint`
    is the top help, which lists them all."""
    from targetcurves.cli import COMMANDS

    with pytest.raises(SystemExit):
        main(["-h", "lint"])
    said = capsys.readouterr().out
    assert all(name in said for name in COMMANDS)


def test_plot_option(here, capsys):
    need_module("matplotlib", "lint --plot draws with it")
    write(here, {"bad.curve": "curve = {\n  input = { 0, 2, 1 }\n  output = { 0, 1, 2 }\n}\n"})
    run = lint(capsys, "--plot", "plots", "bad.curve")
    assert run.code == 1
    written = sorted(p.name for p in (here / "plots").iterdir())
    assert written and all(name.endswith(".png") for name in written)
    assert "wrote 1 plot to plots" in run.err


def test_plot_without_matplotlib_says_how_to_install(here, capsys, monkeypatch):
    import importlib.util

    real = importlib.util.find_spec
    monkeypatch.setattr(importlib.util, "find_spec", lambda name, *a: None if name == "matplotlib" else real(name, *a))
    write(here, {"bad.curve": BAD_ORDER})
    run = lint(capsys, "--plot", "plots", "bad.curve")
    assert "pip install 'targetcurves[plot]'" in run.err
    assert run.code == 1 and not (here / "plots").exists()


def test_python_dash_m_entry_point(tmp_path):
    write(tmp_path, {"bad.curve": BAD_ORDER})
    done = subprocess.run(
        [sys.executable, "-m", "targetcurves", "lint", "--no-cache", "--output-format", "json", "bad.curve"],
        cwd=tmp_path,
        capture_output=True,
        text=True,
        timeout=60,
    )
    assert done.returncode == 1
    assert [i["code"] for i in json.loads(done.stdout)] == ["TC106"]
