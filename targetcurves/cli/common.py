"""What several commands share: printing diagnostics and writing outputs."""

from __future__ import annotations

import sys
from collections.abc import Iterable

from ..diagnostics import Diagnostic


def print_diagnostics(diagnostics: Iterable[Diagnostic], *, full: bool = True, file=None) -> None:
    out = file or sys.stderr
    for diagnostic in diagnostics:
        print(diagnostic.render() if full else diagnostic.concise(), file=out)
        if full:
            print(file=out)
