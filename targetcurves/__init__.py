"""targetcurves: parse, lint, evaluate and convert the curves of Targetware configuration files.

Importing the package is cheap: the parser loads on first use, and numpy only with curves.
"""

from __future__ import annotations

import sys as _sys
from pathlib import Path as _Path

from .diagnostics import Diagnostic, ParseError
from .loader import Loaded, Loader, load, loads
from .model import Table

__version__ = "0.1.0"

# In a source checkout, `converters/` sits at the top of the repository and is shipped inside
# this package by the wheel build; make `targetcurves.converters` importable from the checkout too.
_checkout = _Path(__file__).resolve().parent.parent
if not (_Path(__file__).resolve().parent / "converters").is_dir() and (_checkout / "pyproject.toml").is_file():
    __path__.append(str(_checkout))  # type: ignore[name-defined]

_LAZY = {
    "Curve": ("targetcurves.curve", "Curve"),
    "find_curves": ("targetcurves.curves", "find_curves"),
    "parse": ("targetcurves.parser", "parse"),
}


def __getattr__(name: str):
    # Curve and friends need numpy: load them on first use, so `lint` starts fast.
    if name in _LAZY:
        import importlib

        module, attribute = _LAZY[name]
        value = getattr(importlib.import_module(module), attribute)
        globals()[name] = value
        return value
    raise AttributeError(f"module 'targetcurves' has no attribute {name!r}")


__all__ = ["Curve", "Diagnostic", "Loaded", "Loader", "ParseError", "Table", "find_curves", "load", "loads", "parse"]
