"""What every command shares: its configuration, printing findings, progress on a terminal.

The contract of the command line (README, "Exit codes"; `targetcurves.cli.exit_status`) is kept
here for the commands that are not `lint`: they read the same configuration as `lint` (the
closest configuration file, `--config FILE`, `--isolated`; an unknown setting is an error, exit
2; its `include-roots` resolve includes, `--include-root` adding to them as in `lint`), and print
findings sorted by file and position, each once however many files include its file.
"""

from __future__ import annotations

import argparse
import sys
import time
from collections.abc import Iterable
from typing import TYPE_CHECKING

from ..core.diagnostics import Diagnostic
from . import UsageError

if TYPE_CHECKING:  # pragma: no cover
    from ..lint.config import ConfigResolver, Settings


def ordered(diagnostics: Iterable[Diagnostic]) -> list[Diagnostic]:
    """Findings sorted by file, position and code, each once (an included file's finding comes
    once however many curves or files lead to it): the order of every command's report."""
    unique = {(d.filename, d.line, d.column, d.code, d.message): d for d in reversed(list(diagnostics))}
    return sorted(unique.values(), key=lambda d: (d.filename, d.line, d.column, d.code, d.message))


def print_diagnostics(
    diagnostics: Iterable[Diagnostic], *, full: bool = True, file=None, seen: set | None = None
) -> None:
    """Print findings in the order of every command (`ordered`); with `seen` (one set for a
    run), a finding printed before in the run is not printed again."""
    out = file or sys.stderr
    for diagnostic in ordered(diagnostics):
        if seen is not None:
            key = (diagnostic.filename, diagnostic.line, diagnostic.column, diagnostic.code, diagnostic.message)
            if key in seen:
                continue
            seen.add(key)
        print(diagnostic.render() if full else diagnostic.concise(), file=out)
        if full:
            print(file=out)


def add_configuration(parser: argparse.ArgumentParser) -> None:
    """`--config FILE` and `--isolated`, as `lint` and `format` have them."""
    group = parser.add_argument_group("configuration")
    group.add_argument(
        "--config", metavar="FILE", help="the configuration file to use (default: the closest one upward)"
    )
    group.add_argument("--isolated", action="store_true", help="read no configuration file")


def configuration(args: argparse.Namespace, path: str | None, resolver: ConfigResolver | None = None) -> Settings:
    """The settings that govern `path` (None: the current folder), read as `lint` reads them:
    every setting checked (an unknown one is a UsageError, exit 2), `--include-root` added to
    the configuration's `include-roots`. `resolver` (from `resolver_for`): one for a run of
    several files, so each configuration file is read once."""
    from ..lint.config import ConfigError

    try:
        found = resolver or resolver_for(args)
        return found.for_file(path) if path is not None else found.root
    except ConfigError as error:
        raise UsageError(str(error)) from None


def resolver_for(args: argparse.Namespace) -> ConfigResolver:
    """lint's resolver for the command's `--config`, `--isolated` and `--include-root`."""
    from ..lint.config import ConfigError, ConfigResolver

    roots = getattr(args, "include_root", None)
    overrides = {"include-roots": list(roots)} if roots else {}
    try:
        return ConfigResolver(
            config=getattr(args, "config", None), isolated=getattr(args, "isolated", False), overrides=overrides
        )
    except ConfigError as error:
        raise UsageError(str(error)) from None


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
