"""targetcurves: parse, lint, evaluate and convert the curves of Targetware configuration files.

Importing the package is cheap: each name below is imported on first use (the parser with
`loads`, numpy only with curves), and the command (`targetcurves.__main__`) sets its process up
before it imports anything (docs/lint.md#start-up-time).
"""

from __future__ import annotations

import os as _os
import sys as _sys
from importlib.machinery import ModuleSpec as _ModuleSpec

TYPE_CHECKING = False  # typing.TYPE_CHECKING, without importing typing before the command's set-up
if TYPE_CHECKING:  # pragma: no cover  (what __getattr__ gives, for type checkers)
    from .core.diagnostics import Diagnostic, ParseError
    from .curves.curve import Curve
    from .curves.reader import find_curves
    from .data.loader import Loaded, Loader, load, loads
    from .data.model import Table
    from .text.parser import parse

__version__ = "0.1.0"

# In a source checkout, `converters/` sits at the top of the repository and is shipped inside
# this package by the wheel build (hatch_build.py). Make exactly `targetcurves.converters`
# importable from the checkout too, and nothing else of it: the checkout's root is never on
# this package's path (`targetcurves.tests` must not import). The grammar file is found by
# `targetcurves.text.parser.grammar_path`.
_here = _os.path.dirname(_os.path.realpath(__file__))
_checkout_converters = _os.path.join(_os.path.dirname(_here), "converters")
if (
    not _os.path.isdir(_os.path.join(_here, "converters"))
    and _os.path.isfile(_os.path.join(_os.path.dirname(_here), "pyproject.toml"))
    and _os.path.isdir(_checkout_converters)
):

    class _CheckoutConverters:
        """Finds `targetcurves.converters` in the checkout's top-level `converters/`. (A meta
        path finder needs only `find_spec`; importlib.abc's base class would import
        importlib.resources and tempfile into every process of the checkout.)"""

        def find_spec(self, name: str, path: object = None, target: object = None) -> _ModuleSpec | None:
            if name != "targetcurves.converters":
                return None
            import importlib.util

            folder = _checkout_converters
            init = _os.path.join(folder, "__init__.py")
            return importlib.util.spec_from_file_location(name, init, submodule_search_locations=[folder])

    _sys.meta_path.append(_CheckoutConverters())

_LAZY = {
    "Curve": ("targetcurves.curves.curve", "Curve"),
    "Diagnostic": ("targetcurves.core.diagnostics", "Diagnostic"),
    "Loaded": ("targetcurves.data.loader", "Loaded"),
    "Loader": ("targetcurves.data.loader", "Loader"),
    "ParseError": ("targetcurves.core.diagnostics", "ParseError"),
    "Table": ("targetcurves.data.model", "Table"),
    "find_curves": ("targetcurves.curves.reader", "find_curves"),
    "load": ("targetcurves.data.loader", "load"),
    "loads": ("targetcurves.data.loader", "loads"),
    "parse": ("targetcurves.text.parser", "parse"),
}


def __getattr__(name: str):
    # Each public name is imported on first use: Curve and friends need numpy, and the command
    # sets up its process before its modules load (targetcurves/__main__.py).
    if name in _LAZY:
        import importlib

        module, attribute = _LAZY[name]
        value = getattr(importlib.import_module(module), attribute)
        globals()[name] = value
        return value
    raise AttributeError(f"module 'targetcurves' has no attribute {name!r}")


__all__ = ["Curve", "Diagnostic", "Loaded", "Loader", "ParseError", "Table", "find_curves", "load", "loads", "parse"]


def __dir__() -> list[str]:
    return sorted({*globals(), *_LAZY})
