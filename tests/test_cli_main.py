"""The `targetcurves` command itself: no subcommand is a usage error."""

import subprocess
import sys

from targetcurves.cli import main


def test_no_subcommand_prints_the_help_and_exits_2(capsys):
    assert main([]) == 2
    err = capsys.readouterr().err
    assert "usage: targetcurves" in err and "lint" in err


def test_the_installed_entry_point_exits_2_without_a_subcommand():
    done = subprocess.run([sys.executable, "-m", "targetcurves"], capture_output=True, text=True)
    assert done.returncode == 2
    assert "usage: targetcurves" in done.stderr
