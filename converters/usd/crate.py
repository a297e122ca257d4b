"""The crate guard: a damaged `.usdc` that would crash usd-core is read first in another
process (docs/usd.md#hostile-and-damaged-files).
"""

from __future__ import annotations

import json
import os
import sys
from typing import Any

#: seconds a crate file may take to read in the checking process
CRATE_CHECK_SECONDS = 120.0

# The checking server: a Python with pxr imported (and not used, so no worker threads yet) that
# forks a child per crate file; the child reads every value of the layer (crate values unpack
# lazily) and exits, saying nothing; the server answers with the child's wait status.
_CHECK_SERVER = r"""
import json, os, sys
from pxr import Sdf
for line in sys.stdin:
    path = json.loads(line)
    pid = os.fork()
    if pid == 0:
        try:
            quiet = os.open(os.devnull, os.O_WRONLY)
            os.dup2(quiet, 1)
            os.dup2(quiet, 2)
            layer = Sdf.Layer.OpenAsAnonymous(path)
            if layer is not None:
                layer.ExportToString()
        finally:
            os._exit(0)
    _, status = os.waitpid(pid, 0)
    sys.stdout.write(f"{status}\n")
    sys.stdout.flush()
"""


class _CrateChecker:
    """The checking server, started on first use and kept for the run."""

    def __init__(self) -> None:
        self.process: Any = None

    def _start(self) -> Any:
        import subprocess

        if self.process is None or self.process.poll() is not None:
            self.process = subprocess.Popen(
                [sys.executable, "-c", _CHECK_SERVER],
                stdin=subprocess.PIPE,
                stdout=subprocess.PIPE,
                stderr=subprocess.DEVNULL,
                text=True,
            )
        return self.process

    def status(self, path: str) -> int | None:
        """The wait status of a child that read `path`; None when it took too long."""
        import selectors

        process = self._start()
        process.stdin.write(json.dumps(os.path.abspath(path)) + "\n")
        process.stdin.flush()
        with selectors.DefaultSelector() as selector:
            selector.register(process.stdout, selectors.EVENT_READ)
            if not selector.select(CRATE_CHECK_SECONDS):
                process.kill()  # its child, stuck in the damaged file, goes with it
                process.wait()
                self.process = None
                return None
        answer = process.stdout.readline()
        if not answer:  # the server itself died: start afresh next time, and say so
            self.process = None
            raise OSError("the crate checking process ended unexpectedly")
        return int(answer)


_checker = _CrateChecker()


def crate_crashes(path: str) -> str | None:
    """Why reading the crate file at `path` would crash this process, or None. usd-core's crate
    reader can crash (SIGSEGV) on a damaged file (about 1 in 400 byte-flipped copies of ours),
    which no Python code can catch: so a crate file is first read whole in a forked child of a
    checking server started once per run (a fork per file, not a Python start). Text layers,
    files that are not crates, and systems without fork are not checked."""
    import signal

    try:
        with open(path, "rb") as handle:
            if handle.read(8) != b"PXR-USDC":
                return None
    except OSError:
        return None
    if not hasattr(os, "fork"):
        return None
    status = _checker.status(path)
    if status is None:
        return f"usd-core did not finish reading this crate file in {CRATE_CHECK_SECONDS:g} s: it is damaged"
    if os.WIFSIGNALED(status):
        number = os.WTERMSIG(status)
        try:
            reason = signal.Signals(number).name
        except ValueError:
            reason = f"signal {number}"
        return f"usd-core crashes ({reason}) reading this crate file: it is damaged"
    return None
