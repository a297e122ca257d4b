"""Outside tools the tests compare against (OpenUSD, Lua, pre-commit, Blender, an LSP client, npm).

A test that needs one asks here. Outside CI a missing tool skips the test with the reason printed;
under `CI=true` it fails instead: CI must never report green while an oracle did not run.
"""

from __future__ import annotations

import importlib
import os
import shutil
from types import ModuleType

import pytest

IN_CI = os.environ.get("CI", "").lower() == "true"


def missing(reason: str) -> None:
    """Skip with `reason`, or fail under CI."""
    if IN_CI:
        pytest.fail(f"CI=true and an oracle is missing: {reason}", pytrace=False)
    pytest.skip(reason, allow_module_level=True)


def need_module(name: str, why: str = "") -> ModuleType:
    """Import `name` or skip (fail under CI) saying what is missing."""
    try:
        return importlib.import_module(name)
    except ImportError as error:
        missing(f"needs the Python module {name!r}{' (' + why + ')' if why else ''}: {error}")
        raise  # unreachable: missing() raises


def need_executable(name: str, why: str = "") -> str:
    """The path of the program `name` on PATH, or skip (fail under CI)."""
    path = shutil.which(name)
    if path is None:
        missing(f"needs the program {name!r} on PATH{' (' + why + ')' if why else ''}")
        raise AssertionError("unreachable")
    return path
