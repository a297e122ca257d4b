"""targetcurves: parse, lint, evaluate and convert the curves of Targetware configuration files.

Importing the package is cheap: the parser loads on first use, and numpy only with curves.
"""

from __future__ import annotations

import sys as _sys
from importlib.machinery import ModuleSpec as _ModuleSpec
from pathlib import Path as _Path

from .core.diagnostics import Diagnostic, ParseError
from .data.loader import Loaded, Loader, load, loads
from .data.model import Table

__version__ = "0.1.0"

# In a source checkout, `converters/` sits at the top of the repository and is shipped inside
# this package by the wheel build (hatch_build.py). Make exactly `targetcurves.converters`
# importable from the checkout too, and nothing else of it: the checkout's root is never on
# this package's path (`targetcurves.tests` must not import). The grammar file is found by
# `targetcurves.text.parser.grammar_path`.
_here = _Path(__file__).resolve().parent
_checkout_converters = _here.parent / "converters"
if (
    not (_here / "converters").is_dir()
    and (_here.parent / "pyproject.toml").is_file()
    and _checkout_converters.is_dir()
):
    import importlib.abc as _abc
    import importlib.util as _util

    class _CheckoutConverters(_abc.MetaPathFinder):
        """Finds `targetcurves.converters` in the checkout's top-level `converters/`."""

        def find_spec(self, name: str, path: object = None, target: object = None) -> _ModuleSpec | None:
            if name != "targetcurves.converters":
                return None
            folder = _checkout_converters
            return _util.spec_from_file_location(name, folder / "__init__.py", submodule_search_locations=[str(folder)])

    _sys.meta_path.append(_CheckoutConverters())

_LAZY = {
    "Curve": ("targetcurves.curves.curve", "Curve"),
    "find_curves": ("targetcurves.curves.reader", "find_curves"),
    "parse": ("targetcurves.text.parser", "parse"),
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
