"""`targetcurves lint --watch`: lint, then lint again whenever a file under the paths changes.

The watching is watchfiles' (Rust's notify underneath: inotify, FSEvents, ReadDirectoryChangesW),
not a polling loop of ours; it needs the `watch` extra. Changes that come together (an editor's
save, a checkout) are taken as one: watchfiles groups them (`debounce`) before we lint again.
Ctrl-C, while waiting or during a run, stops it quietly (no message, no traceback) with the exit
status of the last complete run; so does setting `stop` (tests).

A watched folder that is removed (a checkout that deletes and re-creates the tree, `rm -rf` then
`git clone`) takes its watch with it: each watched folder's identity (device, inode) is checked
after every batch and every second, and when one is gone the watch says so, waits for the folder
to be there again (a check a second), lints again and watches the new folder (docs/lint.md,
"Watching").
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
    stop = stop or threading.Event()
    status = 0
    try:
        status = lint_once()
        print("targetcurves: watching for changes (Ctrl-C to stop)", file=out, flush=True)
        while not stop.is_set():
            watched = {folder: _identity(folder) for folder in folders}
            for batch in changes(
                *folders,
                stop_event=stop,
                debounce=debounce_ms,
                watch_filter=lambda _c, p: relevant(p),
                raise_interrupt=True,  # ours to catch: watchfiles' own catch logs a warning
                rust_timeout=RECHECK_MS,
                yield_on_timeout=True,  # an empty batch each second: the folders are checked
            ):
                if any(_identity(folder) != identity for folder, identity in watched.items()):
                    break  # a folder removed (or replaced): its watch is gone with it
                if not batch:
                    continue
                changed = sorted({os.path.relpath(path) for _, path in batch})
                print(
                    f"targetcurves: changed: {', '.join(changed[:5])}{' ...' if len(changed) > 5 else ''}",
                    file=out,
                    flush=True,
                )
                status = lint_once()
            else:
                return status  # stopped
            gone = [folder for folder, identity in watched.items() if _identity(folder) != identity]
            print(
                f"targetcurves: {', '.join(os.path.relpath(f) for f in gone)} was removed or replaced: "
                "watching again once it is there",
                file=out,
                flush=True,
            )
            while not stop.is_set() and any(_identity(folder) is None for folder in folders):
                stop.wait(RECHECK_MS / 1000)
            if stop.is_set():
                break
            status = lint_once()
    except KeyboardInterrupt:
        pass  # how a watch ends: nothing to say
    return status


#: how often (ms) the watched folders are checked to still be the folders watched
RECHECK_MS = 1000


def _identity(folder: str) -> tuple[int, int] | None:
    """(device, inode) of a folder, or None when there is none at that path now."""
    try:
        status = os.stat(folder)
    except OSError:
        return None
    return (status.st_dev, status.st_ino) if os.path.isdir(folder) else None
