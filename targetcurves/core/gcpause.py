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
    """The command's start-up, when it is the process (docs/lint.md#start-up-time). Made first
    thing, before the command's modules are imported (targetcurves/__main__.py): the collector
    is off while the modules and the argument parser are made, and what they allocated
    (modules, classes, functions: alive until the process ends) is moved to the collector's
    permanent generation (`gc.freeze`) before the command's work, so no later pass walks it
    again. A third of a small file's lint was such passes. The work then runs with the
    collector on (if it was) and its first generation collected every `COMMAND_THRESHOLD`
    allocations instead of every 700, as mypy does for its command: what a command allocates
    lives for the run or is freed by reference counting, and the parse itself pauses the
    collector (`gc_paused`)."""

    def __init__(self) -> None:
        self.enabled = gc.isenabled()
        gc.freeze()  # what the process made before: the interpreter's own start-up
        gc.disable()
        _COMMAND[:] = [self]

    def done(self) -> None:
        """Freeze what start-up made; the collector runs again (if it ran). Idempotent."""
        gc.freeze()
        if self.enabled:
            first, second, third = gc.get_threshold()
            if first:  # 0: collection off by threshold, left so
                gc.set_threshold(max(first, COMMAND_THRESHOLD), second, third)
            gc.enable()
            self.enabled = False


#: allocations between two passes of the collector's first generation during a command's work
COMMAND_THRESHOLD = 100_000


#: the start-up of the command this process runs, if it runs one (a library user's process: none)
_COMMAND: list[StartUp] = []


def loaded() -> None:
    """Called once a library imported on first use has been loaded, and what it built that lives
    as long as the process (Lark, its modules and our parser): when the process is the command,
    that joins the start-up objects in the collector's permanent generation, as they would have
    had it been imported at start-up. Without it, the first pass after the parse walks all of
    it (a few milliseconds of a small file's lint). In any other process nothing: freezing
    would keep that process's own garbage cycles for good."""
    if _COMMAND:
        gc.freeze()
