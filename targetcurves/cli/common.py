"""What several commands share: printing diagnostics, progress on a terminal."""

from __future__ import annotations

import sys
import time
from collections.abc import Iterable

from ..core.diagnostics import Diagnostic


def print_diagnostics(diagnostics: Iterable[Diagnostic], *, full: bool = True, file=None) -> None:
    out = file or sys.stderr
    for diagnostic in diagnostics:
        print(diagnostic.render() if full else diagnostic.concise(), file=out)
        if full:
            print(file=out)


class Progress:
    """`[#####.....] 12/40 name` on the terminal's stderr, redrawn in place; silent elsewhere
    (piped, redirected). With `delay`, nothing is drawn before that many seconds: a run that
    ends quickly leaves no trace."""

    WIDTH = 24

    def __init__(self, total: int, stream=None, *, delay: float = 0.0):
        self.stream = stream or sys.stderr
        self.total = total
        try:
            self.enabled = total > 1 and self.stream.isatty()
        except (AttributeError, ValueError):
            self.enabled = False
        self._shown = 0
        self._start = time.monotonic()
        self._delay = delay
        self._last = 0.0

    def show(self, done: int, name: str) -> None:
        if not self.enabled:
            return
        now = time.monotonic()
        if now - self._start < self._delay or (now - self._last < 0.1 and done < self.total):
            return
        self._last = now
        filled = self.WIDTH * done // max(self.total, 1)
        line = f"[{'#' * filled}{'.' * (self.WIDTH - filled)}] {done}/{self.total} {name}"[:100]
        self.stream.write("\r" + line.ljust(self._shown))
        self.stream.flush()
        self._shown = len(line)

    def clear(self) -> None:
        if self.enabled and self._shown:
            self.stream.write("\r" + " " * self._shown + "\r")
            self.stream.flush()
            self._shown = 0
