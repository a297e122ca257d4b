"""The `targetcurves` command itself: no subcommand is a usage error."""

import subprocess
import sys

from bare_python import bare_env, bare_python

from targetcurves.cli import main


def test_no_subcommand_prints_the_help_and_exits_2(capsys):
    assert main([]) == 2
    err = capsys.readouterr().err
    assert "usage: targetcurves" in err and "lint" in err


def test_the_installed_entry_point_exits_2_without_a_subcommand():
    done = subprocess.run([sys.executable, "-m", "targetcurves"], capture_output=True, text=True)
    assert done.returncode == 2
    assert "usage: targetcurves" in done.stderr


def test_the_command_runs_with_the_collector_on_and_start_up_frozen(tmp_path):
    """Run as the command (the console script's entry, targetcurves/__main__.py), start-up is
    frozen (docs/lint.md#start-up-time) and the command's work runs with the collector on, its
    first generation collected every COMMAND_THRESHOLD allocations; what Lark and the parser
    made once loaded is frozen too."""
    (tmp_path / "x.curve").write_text("input = { 0, 1 }\noutput = { 0, 1 }\n")
    script = (
        "import gc, sys\n"
        "import targetcurves.cli.lint as command\n"
        "real = command.run\n"
        "def run(args):\n"
        "    print('RUN', gc.isenabled(), gc.get_freeze_count() > 1000, gc.get_threshold()[0])\n"
        "    frozen = gc.get_freeze_count()\n"
        "    status = real(args)\n"
        "    print('LARK', 'lark' in sys.modules, gc.get_freeze_count() - frozen > 5000)\n"
        "    return status\n"
        "command.run = run\n"
        "sys.argv = ['targetcurves', 'lint', '--no-cache', 'x.curve']\n"
        "import atexit\n"
        "atexit.register(lambda: print('END', gc.isenabled()))\n"
        "from targetcurves.__main__ import main\n"
        "main()\n"
        "print('main() returned')\n"
    )
    done = subprocess.run([sys.executable, "-c", script], cwd=tmp_path, capture_output=True, text=True, timeout=60)
    from targetcurves.core.gcpause import COMMAND_THRESHOLD

    assert f"RUN True True {COMMAND_THRESHOLD}" in done.stdout, done.stdout + done.stderr
    assert "LARK True True" in done.stdout and "END True" in done.stdout, done.stdout + done.stderr
    # the command's process ends in main() (docs/lint.md#start-up-time), its exit functions run
    assert done.returncode == 0 and "main() returned" not in done.stdout


def test_the_command_imports_pathlib_without_ipaddress(tmp_path):
    """The command's process imports pathlib with urllib.parse's `ipaddress` left for its first
    use (targetcurves/__main__.py), which still works."""
    (tmp_path / "x.curve").write_text("input = { 0, 1 }\noutput = { 0, 1 }\n")
    script = (
        "import atexit, sys\n"
        "def report():\n"
        "    print('BEFORE', 'ipaddress' in sys.modules)\n"
        "    import urllib.parse\n"
        "    print('SPLIT', urllib.parse.urlsplit('http://[::1]:80/').hostname)\n"
        "atexit.register(report)\n"
        "sys.argv = ['targetcurves', 'lint', '--no-cache', 'x.curve']\n"
        "from targetcurves.__main__ import main\n"
        "main()\n"
    )
    done = subprocess.run(bare_python(script), cwd=tmp_path, capture_output=True, text=True, timeout=60, env=bare_env())
    assert done.returncode == 0, done.stderr
    assert "BEFORE False" in done.stdout and "SPLIT ::1" in done.stdout, done.stdout + done.stderr


def test_the_command_ends_its_process_with_its_output_and_status(tmp_path):
    """Ended without the interpreter's teardown, the process still writes all it printed
    (buffered in a pipe) and exits with the command's status."""
    text = "".join(f"c{i} = {{ input = {{ 1, 0 }}, output = {{ 0, 1 }} }}\n" for i in range(400))
    (tmp_path / "many.graphics").write_text(text)
    done = subprocess.run(
        [sys.executable, "-m", "targetcurves", "lint", "--no-cache", "--output-format", "concise", "many.graphics"],
        cwd=tmp_path,
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert done.returncode == 1
    assert done.stdout.count(" TC106 ") == 400 and done.stdout.endswith("\n"), done.stderr


def test_called_with_arguments_the_collector_is_left_alone(tmp_path, monkeypatch, capsys):
    import gc

    (tmp_path / "x.curve").write_text("input = { 0, 1 }\noutput = { 0, 1 }\n")
    monkeypatch.chdir(tmp_path)
    frozen = gc.get_freeze_count()
    assert main(["lint", "--no-cache", "x.curve"]) == 0
    # nothing frozen: the count may only fall (objects an earlier test froze, freed since)
    assert gc.isenabled() and gc.get_freeze_count() <= frozen
