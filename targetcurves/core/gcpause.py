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
