"""The package is a normal package in a checkout too: only `targetcurves.converters` (and the
grammar file) come from the top of the repository, never the repository root."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent


def imports(module: str) -> bool:
    code = (
        f"import importlib, sys\ntry:\n    importlib.import_module({module!r})\nexcept ImportError:\n    sys.exit(3)\n"
    )
    result = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=60)
    assert result.returncode in (0, 3), result.stderr
    return result.returncode == 0


@pytest.mark.parametrize(
    "module",
    [
        "targetcurves.targetcurves",
        "targetcurves.tests",
        "targetcurves.bench",
        "targetcurves.targetcurves.data.model",
        "targetcurves.tests.conftest",
    ],
)
def test_the_repository_root_is_not_part_of_the_package(module: str) -> None:
    assert not imports(module)


def test_the_converters_come_from_the_checkout() -> None:
    import targetcurves
    import targetcurves.converters
    import targetcurves.converters.codes

    folder = Path(targetcurves.converters.__file__).resolve().parent
    packaged = Path(targetcurves.__file__).resolve().parent / "converters"
    assert folder in (ROOT / "converters", packaged)
    assert str(ROOT) not in [str(Path(p).resolve()) for p in targetcurves.__path__]
    assert targetcurves.converters.codes.__name__ == "targetcurves.converters.codes"
    assert imports("targetcurves.converters.usd")
