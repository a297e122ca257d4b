"""Linting many files on several cores: worker processes, files handed out in chunks.

Results come back in the order of the tasks, so the output does not depend on the number of
processes. One file, or `jobs=1`, is linted in this process (no pool to start: the pre-commit
case). On Linux workers are forked, so they start with the parser and rules already imported.
"""

from __future__ import annotations

import contextlib
import os
import sys
from typing import Any

from .engine import lint_file
from .findings import Finding
from .results import FileResult
from .suppressions_file import Recorded

_state: dict = {}


def default_jobs() -> int:
    try:
        return max(1, len(os.sched_getaffinity(0)))
    except (AttributeError, OSError):
        return max(1, os.cpu_count() or 1)


def _initialise(settings_table, flags) -> None:
    import signal

    # Ctrl-C reaches the whole process group: the parent stops the run (quietly, under --watch);
    # a worker that took it too would print its own traceback.
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    _state["settings"] = settings_table
    _state["flags"] = flags


def _lint_task(task) -> tuple:
    index, path = task
    return compact(lint_file(path, _state["settings"][index], **_state["flags"]))


def compact(result: FileResult) -> tuple:
    """A result as plain lists and strings, for the pipe back to the parent: pickling them
    costs a fraction of pickling a dataclass per finding, and the parent rebuilds findings
    only as it needs them."""
    return tuple(
        [f.to_record() for f in result.findings] if name == "findings" else getattr(result, name) for name in _FIELDS
    )


def expand(data: tuple) -> FileResult:
    result = FileResult.__new__(FileResult)
    fields = dict(zip(_FIELDS, data, strict=True))
    records = fields.pop("findings")
    for name, value in fields.items():
        setattr(result, name, value)
    result.findings = [Finding.from_record(record) for record in records]
    notes: dict[tuple[str, ...], tuple[str, ...]] = {}  # one tuple per curve, not per finding
    for finding in result.findings:
        finding.notes = notes.setdefault(finding.notes, finding.notes)
    return result


_FIELDS = FileResult._fields


def _warm_up() -> None:
    """Build the parser and import the rules once, here, so that forked workers start with
    them instead of each doing it again; freeze what exists, so the workers' garbage
    collector does not copy the parent's memory page by page."""
    import gc

    from ..text.parser import parse
    from .engine import _rule_check

    with contextlib.suppress(Exception):  # warming up is an optimisation only
        parse("", "<warm-up>")
    _rule_check()
    gc.freeze()


def lint_files(
    tasks,
    *,
    jobs: int,
    fix: bool = False,
    unsafe: bool = False,
    diff: bool = False,
    protected: frozenset = frozenset(),
    deferred: frozenset = frozenset(),
    fixes: bool = True,
    progress=None,
    recorded: Recorded | None = None,
    edits: bool = True,
) -> list[FileResult]:
    """Lint (path, settings) tasks; results in the same order. `protected`, `deferred`, `fixes`,
    `recorded`, `edits`: see lint_file. `progress(done, total, path)` is called after each."""
    flags: dict[str, Any] = {
        "fix": fix,
        "unsafe": unsafe,
        "diff": diff,
        "protected": protected,
        "deferred": deferred,
        "fixes": fixes,
        "recorded": recorded,
        "edits": edits,
    }
    workers = min(jobs, len(tasks))
    total = len(tasks)
    if workers <= 1:
        done = []
        for path, settings in tasks:
            done.append(lint_file(path, settings, **flags))
            if progress is not None:
                progress(len(done), total, path)
        return done
    table: list = []
    index_of: dict[int, int] = {}
    numbered = []
    for path, settings in tasks:
        index = index_of.get(id(settings))
        if index is None:
            index = index_of[id(settings)] = len(table)
            table.append(settings)
        numbered.append((index, path))
    # Chunks big enough to keep the pipes quiet, small enough to balance the load.
    chunksize = max(1, min(32, len(tasks) // (workers * 8)))
    import multiprocessing  # here, not at the top: the one-file case never needs it
    from concurrent.futures import ProcessPoolExecutor
    from concurrent.futures.process import BrokenProcessPool
    from multiprocessing.context import BaseContext

    context: BaseContext | None = None
    if not hasattr(os, "fork"):  # Windows: workers are spawned (they import what they need)
        context = multiprocessing.get_context("spawn")
    elif sys.platform.startswith("linux"):
        context = multiprocessing.get_context("fork")
        _warm_up()
    results: list[FileResult] = []
    try:
        with ProcessPoolExecutor(workers, mp_context=context, initializer=_initialise, initargs=(table, flags)) as pool:
            for data in pool.map(_lint_task, numbered, chunksize=chunksize):
                results.append(expand(data))
                if progress is not None:
                    progress(len(results), total, results[-1].path)
    except BrokenProcessPool:
        # A worker died (out of memory, killed): finish here rather than lose the run.
        for path, settings in tasks[len(results) :]:
            results.append(lint_file(path, settings, **flags))
    return results
