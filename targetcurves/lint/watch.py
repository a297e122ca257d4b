"""`targetcurves lint --watch`: lint, then lint again whenever a file under the paths changes.

The watching is watchfiles' (Rust's notify underneath: inotify, FSEvents, ReadDirectoryChangesW),
not a polling loop of ours; it needs the `watch` extra. Changes that come together (an editor's
save, a checkout) are taken as one: watchfiles groups them (`debounce`) before we lint again.
Ctrl-C, while waiting or during a run, stops it quietly (no message, no traceback) with the exit
status of the last complete run; so does setting `stop` (tests).
"""

from __future__ import annotations

import os
import sys
import threading
from collections.abc import Callable, Iterable
from typing import TextIO

from ..settings.globs import GlobSet
from ..settings.project import CONFIG_NAMES, DEFAULT_INCLUDE

_RELEVANT = GlobSet([*DEFAULT_INCLUDE, *CONFIG_NAMES, ".gitignore"])


def relevant(path: str) -> bool:
    """Is a changed path one that can change the findings (an asset, a configuration)?"""
    name = os.path.basename(path)
    return _RELEVANT.matches_entry(None, name, False)


def watch(
    paths: Iterable[str],
    lint_once: Callable[[], int],
    *,
    stop: threading.Event | None = None,
    out: TextIO | None = None,
    debounce_ms: int = 200,
) -> int:
    """Run `lint_once` now and after each relevant change; the last exit status is returned."""
    from watchfiles import watch as changes  # the watch extra; the command checks it is there

    out = out or sys.stderr
    folders = sorted({os.path.abspath(p) if os.path.isdir(p) else os.path.dirname(os.path.abspath(p)) for p in paths})
    status = 0
    try:
        status = lint_once()
        print("targetcurves: watching for changes (Ctrl-C to stop)", file=out, flush=True)
        for batch in changes(
            *folders,
            stop_event=stop,
            debounce=debounce_ms,
            watch_filter=lambda _c, p: relevant(p),
            raise_interrupt=True,  # ours to catch: watchfiles' own catch logs a warning
        ):
            changed = sorted({os.path.relpath(path) for _, path in batch})
            print(
                f"targetcurves: changed: {', '.join(changed[:5])}{' ...' if len(changed) > 5 else ''}",
                file=out,
                flush=True,
            )
            status = lint_once()
    except KeyboardInterrupt:
        pass  # how a watch ends: nothing to say
    return status
