"""The crate guard: a damaged `.usdc` that would crash usd-core is read first in another
process (docs/usd.md#hostile-and-damaged-files).
"""

from __future__ import annotations

import json
import os
import sys
from typing import Any

from targetcurves.core.reading import read_head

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


# Where there is no fork (Windows): a Python per crate file, reading it the same way; whatever
# it raises is not a crash (exit 0), so only a crash or a hang gives another status.
_READ_ONE = r"""
import os, sys
try:
    from pxr import Sdf
    layer = Sdf.Layer.OpenAsAnonymous(sys.argv[1])
    if layer is not None:
        layer.ExportToString()
except BaseException:
    pass
sys.stdout.flush()
os._exit(0)
"""


def _crash_reason(number: int) -> str:
    import signal

    try:
        return signal.Signals(number).name
    except ValueError:
        return f"signal {number}"


def _crash_in_a_process(path: str) -> str | None:
    """Why reading `path` crashed a Python started for it, or None (the fallback without fork)."""
    import subprocess

    try:
        done = subprocess.run(
            [sys.executable, "-c", _READ_ONE, os.path.abspath(path)],
            stdin=subprocess.DEVNULL,
            stdout=subprocess.DEVNULL,
            stderr=subprocess.DEVNULL,
            timeout=CRATE_CHECK_SECONDS,
        )
    except subprocess.TimeoutExpired:
        return _TOO_LONG
    if done.returncode == 0:
        return None
    # POSIX: minus the signal; Windows: the exception code (0xC0000005, an access violation)
    reason = _crash_reason(-done.returncode) if done.returncode < 0 else f"status {done.returncode & 0xFFFFFFFF:#x}"
    return f"usd-core crashes ({reason}) reading this crate file: it is damaged"


_TOO_LONG = f"usd-core did not finish reading this crate file in {CRATE_CHECK_SECONDS:g} s: it is damaged"


def crate_crashes(path: str) -> str | None:
    """Why reading the crate file at `path` would crash this process, or None. usd-core's crate
    reader can crash (SIGSEGV) on a damaged file (about 1 in 400 byte-flipped copies of ours),
    which no Python code can catch: so a crate file is first read whole in a forked child of a
    checking server started once per run (a fork per file, not a Python start), or, where
    there is no fork (Windows), in a Python started for it. Text layers and files that are not
    crates are not checked."""
    try:
        if read_head(path, 8) != b"PXR-USDC":
            return None
    except OSError:
        return None
    if not hasattr(os, "fork"):
        return _crash_in_a_process(path)
    status = _checker.status(path)
    if status is None:
        return _TOO_LONG
    if os.WIFSIGNALED(status):
        return f"usd-core crashes ({_crash_reason(os.WTERMSIG(status))}) reading this crate file: it is damaged"
    return None
