"""A piece of a test run as a user who is not root.

Root reads and writes anything, so the tests of unreadable files, read-only folders and files
of another owner would prove nothing as root (CI's machines run as root). `as_unprivileged`
runs the piece directly for a normal user, and as root in a forked child with the ids of
`nobody`: no test of these skips for either.
"""

from __future__ import annotations

import os
import pickle
from collections.abc import Callable
from typing import TypeVar

T = TypeVar("T")

IS_ROOT = hasattr(os, "geteuid") and os.geteuid() == 0
NOBODY = 65534


def as_unprivileged(action: Callable[[], T]) -> T:
    """`action()` as a user who is not root; its value, or its exception raised here. As root
    the child cannot import from root's folders: import what `action` needs before calling."""
    if not IS_ROOT:
        return action()
    read, write = os.pipe()
    pid = os.fork()
    if pid == 0:  # pragma: no cover - the child: never returns into pytest
        os.close(read)
        try:
            os.setgid(NOBODY)
            os.setuid(NOBODY)
            try:
                answer: tuple[bool, object] = (True, action())
            except BaseException as error:  # sent to the parent, raised there
                answer = (False, error)
            try:
                payload = pickle.dumps(answer)
            except Exception:  # an exception that does not pickle: its words
                payload = pickle.dumps((False, RuntimeError(repr(answer[1]))))
            with os.fdopen(write, "wb") as out:
                out.write(payload)
        finally:
            os._exit(0)
    os.close(write)
    with os.fdopen(read, "rb") as source:
        data = source.read()
    os.waitpid(pid, 0)
    if not data:
        raise RuntimeError("the unprivileged child died without an answer")
    ok, value = pickle.loads(data)
    if not ok:
        assert isinstance(value, BaseException)
        raise value
    return value  # type: ignore[return-value]  # what action() returned
