"""Pausing Python's cyclic garbage collector around work that allocates very many objects and
makes no reference cycles: parsing, building tables, converting them to plain Python. On a
10 MB file the collector's repeated passes over everything allocated so far cost more than a
third of the work itself; reference counting still frees everything as usual."""

from __future__ import annotations

import gc
from contextlib import contextmanager


@contextmanager
def gc_paused():
    """Within the block the collector does not run; a collector already off stays off."""
    enabled = gc.isenabled()
    gc.disable()
    try:
        yield
    finally:
        if enabled:
            gc.enable()


class StartUp:
    """The command's start-up, when it is the process (docs/lint.md#start-up-time): the
    collector is off while the modules and the argument parser are made, and what they
    allocated (modules, classes, functions: alive until the process ends) is moved to the
    collector's permanent generation (`gc.freeze`) before the command's work, so no later pass
    walks it again. A third of a small file's lint was such passes. The work itself runs with
    the collector as it was."""

    def __init__(self) -> None:
        self.enabled = gc.isenabled()
        gc.freeze()  # what importing the command's package made
        gc.disable()

    def done(self) -> None:
        """Freeze what start-up made; the collector runs again (as it was). Idempotent."""
        gc.freeze()
        if self.enabled:
            gc.enable()
            self.enabled = False
